"""The ensemble's speed from Python: 2,000 heavy-top runs (Dop853, rtol 1e-10, t = 10, from
scattered states) by `ep.ensemble` on 1 and 2 threads, side by side in one process, against
the same runs' own integration time inside Rust (the sum of each run's
`stats["wall_time_s"]`, which ep-core measures around `Simulation::run`), and against a loop
of `ep.simulate`. Prints a markdown table: wall times, the overhead of the Python layer over
the Rust integrations, and the parallel efficiency T1 / (2 T2). Best of N.

    python scripts/python-ensemble-speed.py [--runs N] [--count M]
"""

import argparse
import time

import numpy as np

import ep

X0 = [0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]


def states(m):
    rng = np.random.default_rng(3)
    x = np.tile(X0, (m, 1))
    x[:, :3] += 0.1 * rng.normal(size=(m, 3))
    return x


def best(f, runs):
    times = []
    out = None
    for _ in range(runs):
        start = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - start)
    return min(times), out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--count", type=int, default=2000)
    args = parser.parse_args()
    x = states(args.count)
    settings = dict(method="dop853", rtol=1e-10, t_end=10.0)
    t1, e1 = best(lambda: ep.ensemble("heavy-top", x, threads=1, **settings), args.runs)
    t2, e2 = best(lambda: ep.ensemble("heavy-top", x, threads=2, **settings), args.runs)
    assert np.array_equal(e1.final_states, e2.final_states)
    rust = sum(s["wall_time_s"] for s in e1.stats)
    loop, _ = best(lambda: [ep.simulate("heavy-top", state=row, **settings) for row in x], max(1, args.runs // 2))
    print(f"| {args.count} heavy tops, Dop853 rtol 1e-10, t = 10 | seconds |")
    print("|---|---|")
    print(f"| the runs' integrations in Rust (sum of stats wall_time_s, 1 thread) | {rust:.4f} |")
    print(f"| ep.ensemble, threads=1 | {t1:.4f} ({t1 / rust:.3f} x the integrations) |")
    print(f"| ep.ensemble, threads=2 | {t2:.4f} (parallel efficiency {t1 / (2 * t2):.1%}) |")
    print(f"| a loop of ep.simulate | {loop:.4f} |")


if __name__ == "__main__":
    main()
