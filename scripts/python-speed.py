"""The run-time declaration path's speed from Python, on the anchors' problem (bench/anchors.sh:
the heavy top with I = (1, 1.5, 2.5), chi = (0.1, 0.2, 0.9), m g = 1, x0 as there, t in
[0, 100]): the same top declared at run time (register tapes) against the built-in one (the
macro's compiled code) through `ep.simulate`, and against SymPy + SciPy (bench/anchors/
sympy_scipy.py's derivation, lambdify `math+cse`, solve_ivp DOP853) when SymPy and SciPy are
installed. Prints a markdown table.

    python scripts/python-speed.py [--runs N]

ep's times are its own wall time of the integration (`stats["wall_time_s"]`) and the whole
`ep.simulate` call seen from Python (conversion to NumPy included); SciPy's is CPU time, as in
bench/anchors.sh. Best of N runs each.
"""

import argparse
import pathlib
import sys
import time

import numpy as np

import ep

ROOT = pathlib.Path(__file__).resolve().parents[1]
X0 = [0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]
PARAMS = {"i1": 1.0, "i2": 1.5, "i3": 2.5, "m": 1.0, "g": 1.0, "chi1": 0.1, "chi2": 0.2, "chi3": 0.9}
TOP = """
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        - m * g * (chi1 * g1 + chi2 * g2 + chi3 * g3),
    conserved(
        gravity_norm = g1 * g1 + g2 * g2 + g3 * g3,
        spin_along_gravity = p1 * g1 + p2 * g2 + p3 * g3,
    ),
"""
RUNS = {
    "dop853, rtol 1e-10": dict(method="dop853", dt=None, rtol=1e-10, atol=1e-12, t_end=100.0),
    "gauss6, h = 0.01": dict(method="gauss6", dt=0.01, t_end=100.0),
}


def best_of(runs, system, settings):
    """(best ep wall time, best Python-call time, last result) of `runs` runs."""
    inner, outer, result = [], [], None
    for _ in range(runs):
        start = time.perf_counter()
        result = ep.simulate(system, params=PARAMS if isinstance(system, str) else None, state=X0, **settings)
        outer.append(time.perf_counter() - start)
        inner.append(result.stats["wall_time_s"])
    return min(inner), min(outer), result


def scipy_anchor(runs):
    """(best CPU time, evaluations, final state) of the SymPy + SciPy anchor, or None."""
    try:
        import scipy  # noqa: F401
        import sympy  # noqa: F401
    except ImportError:
        return None
    sys.path.insert(0, str(ROOT / "bench" / "anchors"))
    import sympy_scipy as anchor

    state, params, rhs, _, _ = anchor.derive()
    fun = anchor.candidates(state, params, rhs)["math+cse"]
    cpus, sol = [], None
    for _ in range(runs):
        sol, _, cpu = anchor.integrate(fun, anchor.RTOL, anchor.ATOL)
        cpus.append(cpu)
    return min(cpus), int(sol.nfev), sol.y[:, -1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7)
    args = ap.parse_args()
    start = time.perf_counter()
    declared = ep.declare(TOP, PARAMS)
    declare_s = time.perf_counter() - start
    print(f"ep.declare (parse, check, prove, derive, compile the tapes): {declare_s * 1e3:.1f} ms\n")
    print("| run (t in [0, 100]) | compiled (built-in) | declared (tapes) | declared / compiled | evaluations |")
    print("|---|---|---|---|---|")
    dop853 = None
    for label, settings in RUNS.items():
        c_in, c_out, c = best_of(args.runs, "heavy-top", settings)
        d_in, d_out, d = best_of(args.runs, declared, settings)
        difference = np.max(np.abs(c.final_state - d.final_state))
        print(
            f"| {label} | {c_in * 1e3:.3f} ms ({c_out * 1e3:.3f} ms call) | {d_in * 1e3:.3f} ms "
            f"({d_out * 1e3:.3f} ms call) | {d_in / c_in:.2f} | {c.stats['evaluations']} / "
            f"{d.stats['evaluations']} (final states differ by {difference:.1e}) |"
        )
        if label.startswith("dop853"):
            dop853 = (c_in, d_in, d.final_state)
    anchor = scipy_anchor(max(1, args.runs // 2))
    if anchor is None:
        print("\nSymPy + SciPy: not installed (pip install sympy scipy), no comparison")
        return
    cpu, nfev, final = anchor
    c_in, d_in, d_final = dop853
    print(
        f"\nSymPy + SciPy (lambdify math+cse, solve_ivp DOP853, rtol 1e-10): {cpu * 1e3:.1f} ms CPU, "
        f"{nfev} evaluations; SciPy / ep declared = {cpu / d_in:.0f}x, SciPy / ep compiled = "
        f"{cpu / c_in:.0f}x; final states differ by {np.max(np.abs(final - d_final)):.1e}"
    )


if __name__ == "__main__":
    main()
