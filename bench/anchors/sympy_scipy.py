"""The SymPy + SciPy anchor of bench/anchors.sh: what a user without ep would write.

1. Derive the heavy top's Euler-Poincare equations in SymPy from the reduced Lagrangian
   l = 1/2 Omega.I Omega - m g chi.Gamma with ep's conventions (docs/ARCHITECTURE.md, "Conventions"):
   Legendre map mu = dl/dxi and its inverse, ad*_xi mu with so(3)'s structure constants
   c_ij^k = eps_ijk, the diamond (b <> a)_i = -b^T rho(e_i) a with rho(e_i) = hat(e_i), the
   advection da/dt = -xi.a; check the result against the closed form
   dPi/dt = Pi x Omega + m g Gamma x chi, dGamma/dt = Gamma x Omega.
2. lambdify the right-hand side (numpy and math backends, with and without SymPy's cse), time
   each per call, and integrate with the fastest through scipy.integrate.solve_ivp(DOP853,
   rtol 1e-10, atol 1e-12) over t in [0, 100]: wall and CPU time (best of --runs each; on a
   shared machine the CPU time is the steadier of the two), evaluations, the
   drift of the energy and both Casimirs at every accepted step, the final state.
3. A tight DOP853 run (rtol 1e-13, atol 1e-15) as a second, independent reference.

Prints one JSON object on stdout.
"""

import argparse
import json
import sys
import time
import timeit

import numpy as np
import scipy
import sympy as sp
from scipy.integrate import solve_ivp

X0 = [0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]
PARAMS = {"i1": 1.0, "i2": 1.5, "i3": 2.5, "m": 1.0, "g": 1.0, "chi1": 0.1, "chi2": 0.2, "chi3": 0.9}
T_END = 100.0
RTOL, ATOL = 1e-10, 1e-12
TIGHT_RTOL, TIGHT_ATOL = 1e-13, 1e-15


def derive():
    """The EP derivation; returns (state symbols, parameter symbols, rhs, energy, casimirs)."""
    w = sp.symbols("w1:4")
    p = sp.symbols("p1:4")
    gam = sp.symbols("g1:4")
    i1, i2, i3, m, g, chi1, chi2, chi3 = sp.symbols("i1 i2 i3 m g chi1 chi2 chi3", positive=True)
    inertia, chi = (i1, i2, i3), (chi1, chi2, chi3)
    lag = sp.Rational(1, 2) * sum(inertia[k] * w[k] ** 2 for k in range(3)) - m * g * sum(
        chi[k] * gam[k] for k in range(3)
    )

    # Legendre map mu = dl/dxi and its inverse xi(mu, a).
    mu = [sp.diff(lag, wk) for wk in w]
    (inverse,) = sp.solve([mu[k] - p[k] for k in range(3)], w, dict=True)
    xi = [inverse[wk] for wk in w]

    eps = sp.LeviCivita
    # (ad*_xi mu)_j = sum_{i,k} xi^i c_ij^k mu_k, c_ij^k = eps_ijk.
    adstar = [sum(xi[i] * eps(i, j, k) * p[k] for i in range(3) for k in range(3)) for j in range(3)]
    # rho(e_i) = hat(e_i), hat(v)_ab = -eps_abc v_c.
    rho = [sp.Matrix(3, 3, lambda a, b, i=i: -eps(a, b, i)) for i in range(3)]
    a = sp.Matrix(gam)
    dl_da = sp.Matrix([sp.diff(lag, gk) for gk in gam])
    diamond = [-(dl_da.T * rho[i] * a)[0, 0] for i in range(3)]
    xi_dot_a = sum((xi[i] * rho[i] for i in range(3)), sp.zeros(3, 3)) * a
    rhs = [sp.expand(adstar[j] + diamond[j]) for j in range(3)] + [sp.expand(-xi_dot_a[j]) for j in range(3)]

    # Energy h = <mu, xi> - l at xi = xi(mu, a).
    energy = sp.expand(sum(p[k] * xi[k] for k in range(3)) - lag.subs(inverse))
    casimirs = {
        "gravity_norm": sum(gk**2 for gk in gam),
        "spin_along_gravity": sum(p[k] * gam[k] for k in range(3)),
    }

    # The check of docs/ARCHITECTURE.md ("Conventions"): the closed form.
    Pi, Gam, Chi = sp.Matrix(p), sp.Matrix(gam), sp.Matrix(chi)
    Om = sp.Matrix(xi)
    closed = list(Pi.cross(Om) + m * g * Gam.cross(Chi)) + list(Gam.cross(Om))
    mismatch = [sp.simplify(r - c) for r, c in zip(rhs, closed)]
    if any(d != 0 for d in mismatch):
        raise SystemExit(f"sympy_scipy: derived rhs differs from the closed form: {mismatch}")
    # And the invariants are invariants: their derivative along the flow vanishes identically.
    state = list(p) + list(gam)
    for name, c in [("energy", energy)] + list(casimirs.items()):
        d = sp.simplify(sum(sp.diff(c, s) * r for s, r in zip(state, rhs)))
        if d != 0:
            raise SystemExit(f"sympy_scipy: {name} is not conserved by the derived flow: d/dt = {d}")

    params = (i1, i2, i3, m, g, chi1, chi2, chi3)
    return state, params, rhs, energy, casimirs


def ns_per_call(f, *args, number=20000, repeat=5):
    return min(timeit.repeat(lambda: f(*args), number=number, repeat=repeat)) / number * 1e9


def candidates(state, params, rhs):
    """lambdify variants, each wrapped as solve_ivp's fun(t, y)."""
    pvals = tuple(PARAMS[str(s)] for s in params)
    out = {}
    for backend in ("numpy", "math"):
        for cse in (False, True):
            f = sp.lambdify([state, params], rhs, modules=backend, cse=cse)
            name = f"{backend}{'+cse' if cse else ''}"
            if backend == "numpy":
                out[name] = lambda t, y, f=f: f(y, pvals)
            else:
                # math works on Python floats; unpacking a numpy array would hand it np.float64.
                out[name] = lambda t, y, f=f: f(y.tolist(), pvals)
    return out


def integrate(fun, rtol, atol):
    start, cpu_start = time.perf_counter(), time.process_time()
    sol = solve_ivp(fun, (0.0, T_END), X0, method="DOP853", rtol=rtol, atol=atol)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    if not sol.success:
        raise SystemExit(f"sympy_scipy: solve_ivp failed: {sol.message}")
    return sol, wall, cpu


def drift(sol, state, params, energy, casimirs):
    pvals = tuple(PARAMS[str(s)] for s in params)
    out = {}
    for name, expr in [("energy", energy)] + list(casimirs.items()):
        f = sp.lambdify([state, params], expr, modules="numpy")
        values = np.asarray(f(sol.y, pvals), dtype=float) * np.ones(sol.y.shape[1])
        out[name] = float(np.max(np.abs(values - values[0])))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5, help="timed solve_ivp runs (best reported)")
    args = ap.parse_args()

    t0 = time.perf_counter()
    state, params, rhs, energy, casimirs = derive()
    derive_s = time.perf_counter() - t0

    y0 = np.array(X0)
    funs = candidates(state, params, rhs)
    per_call = {name: ns_per_call(f, 0.0, y0) for name, f in funs.items()}
    # solve_ivp converts fun's result with np.asarray; time that too, as solve_ivp pays it.
    per_call_asarray = {name: ns_per_call(lambda f=f: np.asarray(f(0.0, y0), dtype=float)) for name, f in funs.items()}
    best = min(per_call_asarray, key=per_call_asarray.get)
    fun = funs[best]

    walls, cpus = [], []
    for _ in range(max(1, args.runs)):
        sol, wall, cpu = integrate(fun, RTOL, ATOL)
        walls.append(wall)
        cpus.append(cpu)
    tight, tight_wall, tight_cpu = integrate(fun, TIGHT_RTOL, TIGHT_ATOL)

    json.dump(
        {
            "versions": {"python": sys.version.split()[0], "sympy": sp.__version__, "scipy": scipy.__version__, "numpy": np.__version__},
            "derivation_s": derive_s,
            "derived_rhs": [str(r) for r in rhs],
            "rhs_at_x0": [float(v) for v in np.asarray(fun(0.0, y0), dtype=float)],
            "lambdify_ns_per_call": per_call,
            "lambdify_ns_per_call_with_asarray": per_call_asarray,
            "lambdify_backend": best,
            "dop853": {
                "rtol": RTOL,
                "atol": ATOL,
                "wall_time_s": min(walls),
                "wall_times_s": walls,
                "cpu_time_s": min(cpus),
                "cpu_times_s": cpus,
                "evaluations": int(sol.nfev),
                "steps": int(sol.t.size - 1),
                "t_end": float(sol.t[-1]),
                "final_state": [float(v) for v in sol.y[:, -1]],
                "drift": drift(sol, state, params, energy, casimirs),
            },
            "dop853_tight": {
                "rtol": TIGHT_RTOL,
                "atol": TIGHT_ATOL,
                "wall_time_s": tight_wall,
                "cpu_time_s": tight_cpu,
                "evaluations": int(tight.nfev),
                "steps": int(tight.t.size - 1),
                "final_state": [float(v) for v in tight.y[:, -1]],
                "drift": drift(tight, state, params, energy, casimirs),
            },
        },
        sys.stdout,
        indent=1,
    )
    print()


if __name__ == "__main__":
    main()
