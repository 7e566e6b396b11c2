"""The CasADi anchor of bench/anchors.sh: the heavy top's right-hand side and Jacobian as
CasADi SX expressions, generated as C with CodeGenerator, for harness.c to time per call.

Functions (each takes x[6] and the parameters p[8] = (i1, i2, i3, m, g, chi1, chi2, chi3) as
inputs, like ep's generated code, which reads them from the struct at run time):
  ht_rhs        dx/dt
  ht_jac        d rhs / dx with CasADi's sparse output (its default: only the structural
                nonzeros are written)
  ht_jac_dense  the same, densified (all 36 entries written, as ep's SMatrix<f64, 6, 6>)
  ht_rhs_const, ht_jac_const
                the parameters baked in as constants (information only: CasADi can fold them,
                ep's generated code cannot, since they are struct fields)

Usage: casadi_codegen.py OUTDIR   (writes OUTDIR/anchors_casadi.c, .h and casadi_meta.json)
"""

import json
import os
import sys

import casadi as ca

PARAMS = [1.0, 1.5, 2.5, 1.0, 1.0, 0.1, 0.2, 0.9]


def heavy_top(x, p):
    i1, i2, i3, m, g, chi1, chi2, chi3 = (p[k] for k in range(8))
    Pi, Gam = x[0:3], x[3:6]
    Om = ca.vertcat(Pi[0] / i1, Pi[1] / i2, Pi[2] / i3)
    chi = ca.vertcat(chi1, chi2, chi3)
    return ca.vertcat(ca.cross(Pi, Om) + m * g * ca.cross(Gam, chi), ca.cross(Gam, Om))


def main():
    if len(sys.argv) != 2:
        raise SystemExit("usage: casadi_codegen.py OUTDIR")
    outdir = sys.argv[1]
    os.makedirs(outdir, exist_ok=True)

    x = ca.SX.sym("x", 6)
    p = ca.SX.sym("p", 8)
    rhs = heavy_top(x, p)
    jac = ca.jacobian(rhs, x)
    pc = ca.DM(PARAMS)
    rhs_c = heavy_top(x, pc)
    jac_c = ca.jacobian(rhs_c, x)

    gen = ca.CodeGenerator("anchors_casadi.c", {"with_header": True})
    gen.add(ca.Function("ht_rhs", [x, p], [rhs]))
    gen.add(ca.Function("ht_jac", [x, p], [jac]))
    gen.add(ca.Function("ht_jac_dense", [x, p], [ca.densify(jac)]))
    gen.add(ca.Function("ht_rhs_const", [x], [rhs_c]))
    gen.add(ca.Function("ht_jac_const", [x], [jac_c]))
    cwd = os.getcwd()
    try:
        os.chdir(outdir)
        gen.generate()
    finally:
        os.chdir(cwd)
    with open(os.path.join(outdir, "casadi_meta.json"), "w") as f:
        json.dump({"casadi": ca.__version__, "jacobian_nnz": int(jac.nnz())}, f)
    print(f"casadi {ca.__version__}: generated {os.path.join(outdir, 'anchors_casadi.c')} "
          f"(jacobian nnz {jac.nnz()} of 36)", file=sys.stderr)


if __name__ == "__main__":
    main()
