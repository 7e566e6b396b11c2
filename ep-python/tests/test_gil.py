"""ep.simulate releases the GIL while it integrates: a Python thread keeps running during a
long run in another thread. With the GIL held, the counting thread cannot execute a single
bytecode between the run's start and end, in any attempt; on a machine loaded by other
processes one attempt may still be starved by the OS scheduler, so up to three are made."""

import threading
import time

import ep


def ticks_during_a_long_run():
    """(ticks of the main thread well inside the run, their spread / the run's duration,
    the run's duration)."""
    window = {}

    def long_run():
        window["start"] = time.perf_counter()
        # About three million RK4 steps of the rigid body, recording every thousandth.
        ep.simulate("free-rigid-body", method="rk4", dt=1e-4, t_end=300.0, record_every=1000)
        window["end"] = time.perf_counter()

    ticks = []
    worker = threading.Thread(target=long_run)
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    start, end = window["start"], window["end"]
    duration = end - start
    # Ticks strictly inside the run, away from its edges (where a thread switch may fall).
    inside = [t for t in ticks if start + 0.1 * duration < t < end - 0.1 * duration]
    spread = (max(inside) - min(inside)) / duration if inside else 0.0
    return len(inside), spread, duration


def test_python_threads_run_while_ep_simulates():
    attempts = []
    for _ in range(3):
        count, spread, duration = ticks_during_a_long_run()
        attempts.append((count, round(spread, 3), round(duration, 3)))
        assert duration > 0.05, f"the run was too short ({duration:.3f} s) to tell"
        # Progress across the run, not in one burst.
        if count > 100 and spread > 0.5:
            return
    raise AssertionError(f"no Python progress during the runs (ticks, spread, seconds): {attempts}")
