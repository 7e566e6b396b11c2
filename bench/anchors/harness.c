/* The CasADi timing harness of bench/anchors.sh.
 *
 * Times each function CasADi generated (anchors_casadi.c, from casadi_codegen.py) per call, with
 * the loop anchor_ep uses for ep's generated code: `calls` evaluations at the heavy top's x0
 * with x[0] set to x0[0] + (i mod 1024) * 1e-12 before call i, so no call can be hoisted or
 * folded (the functions live in another translation unit, and the input changes every call)
 * while no call waits for the previous one; the best of `repeats` passes is reported, in
 * nanoseconds per call. It also prints each function's output at x0,
 * densified row-major, so table.py can check CasADi and ep agree before comparing their speed.
 *
 * Usage: harness CALLS REPEATS "COMPILER FLAGS"   (prints one JSON object on stdout)
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "anchors_casadi.h"

typedef int (*eval_fn)(const casadi_real **, casadi_real **, casadi_int *, casadi_real *, int);
typedef int (*work_fn)(casadi_int *, casadi_int *, casadi_int *, casadi_int *);
typedef const casadi_int *(*sparsity_fn)(casadi_int);

struct entry {
    const char *name;
    eval_fn eval;
    work_fn work;
    sparsity_fn sparsity_out;
    int takes_params;
};

static const double X0[6] = {0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964};
/* (i1, i2, i3, m, g, chi1, chi2, chi3): ep_systems::HeavyTop::default(). */
static const double PARAMS[8] = {1.0, 1.5, 2.5, 1.0, 1.0, 0.1, 0.2, 0.9};

/* Keeps the outputs observable. */
static volatile double sink;

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int run(const struct entry *e, long calls, int repeats, int first) {
    casadi_int sz_arg, sz_res, sz_iw, sz_w;
    if (e->work(&sz_arg, &sz_res, &sz_iw, &sz_w) != 0) return 1;
    const casadi_real **arg = calloc((size_t)(sz_arg > 2 ? sz_arg : 2), sizeof *arg);
    casadi_real **res = calloc((size_t)(sz_res > 1 ? sz_res : 1), sizeof *res);
    casadi_int *iw = calloc((size_t)(sz_iw > 0 ? sz_iw : 1), sizeof *iw);
    casadi_real *w = calloc((size_t)(sz_w > 0 ? sz_w : 1), sizeof *w);
    const casadi_int *sp = e->sparsity_out(0);
    casadi_int nrow = sp[0], ncol = sp[1];
    /* CasADi's compact sparsity: (nrow, ncol, 1) for a dense pattern (a general pattern has
     * colind[0] = 0 there), otherwise (nrow, ncol, colind[ncol + 1], row[nnz]). */
    int dense_out = sp[2] == 1;
    const casadi_int *colind = sp + 2, *row = sp + 2 + ncol + 1;
    casadi_int nnz = dense_out ? nrow * ncol : colind[ncol];
    casadi_real *out = calloc((size_t)nnz, sizeof *out);
    double x[6], p[8];
    if (!arg || !res || !iw || !w || !out) return 1;
    memcpy(p, PARAMS, sizeof p);
    arg[0] = x;
    arg[1] = e->takes_params ? p : NULL;
    res[0] = out;

    double best = 1e300;
    for (int r = 0; r < repeats; r++) {
        memcpy(x, X0, sizeof x);
        double t0 = now_s();
        for (long i = 0; i < calls; i++) {
            x[0] = X0[0] + (double)(i & 1023) * 1e-12; /* as anchor_ep: no chain between calls */
            e->eval(arg, res, iw, w, 0);
        }
        double ns = (now_s() - t0) * 1e9 / (double)calls;
        if (ns < best) best = ns;
        sink += out[0];
    }

    /* The value at x0, densified row-major. */
    memcpy(x, X0, sizeof x);
    e->eval(arg, res, iw, w, 0);
    double *dense = calloc((size_t)(nrow * ncol), sizeof *dense);
    if (!dense) return 1;
    for (casadi_int c = 0; c < ncol; c++) {
        if (dense_out) {
            for (casadi_int r = 0; r < nrow; r++) dense[r * ncol + c] = out[c * nrow + r];
        } else {
            for (casadi_int k = colind[c]; k < colind[c + 1]; k++) dense[row[k] * ncol + c] = out[k];
        }
    }

    printf("%s\n  \"%s\": {\"ns_per_call\": %.6g, \"nnz_out\": %lld, \"rows\": %lld, \"cols\": %lld, \"at_x0_row_major\": [",
           first ? "" : ",", e->name, best, (long long)nnz, (long long)nrow, (long long)ncol);
    for (casadi_int k = 0; k < nrow * ncol; k++) printf("%s%.17g", k ? ", " : "", dense[k]);
    printf("]}");
    free(dense);
    free(out);
    free(w);
    free(iw);
    free(res);
    free(arg);
    return 0;
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: %s CALLS REPEATS \"COMPILER FLAGS\"\n", argv[0]);
        return 2;
    }
    long calls = strtol(argv[1], NULL, 10);
    int repeats = (int)strtol(argv[2], NULL, 10);
    if (calls <= 0 || repeats <= 0) {
        fprintf(stderr, "harness: CALLS and REPEATS must be positive integers\n");
        return 2;
    }
    const struct entry entries[] = {
        {"rhs", ht_rhs, ht_rhs_work, ht_rhs_sparsity_out, 1},
        {"jacobian", ht_jac, ht_jac_work, ht_jac_sparsity_out, 1},
        {"jacobian_dense", ht_jac_dense, ht_jac_dense_work, ht_jac_dense_sparsity_out, 1},
        {"rhs_const", ht_rhs_const, ht_rhs_const_work, ht_rhs_const_sparsity_out, 0},
        {"jacobian_const", ht_jac_const, ht_jac_const_work, ht_jac_const_sparsity_out, 0},
    };
    printf("{\"compiler\": \"%s\", \"calls\": %ld, \"repeats\": %d, \"functions\": {", argv[3], calls, repeats);
    for (size_t i = 0; i < sizeof entries / sizeof entries[0]; i++) {
        if (run(&entries[i], calls, repeats, i == 0) != 0) {
            fprintf(stderr, "harness: %s failed (work sizes or allocation)\n", entries[i].name);
            return 1;
        }
    }
    printf("\n}}\n");
    return 0;
}
