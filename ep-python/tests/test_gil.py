"""ep.simulate releases the GIL while it integrates: a Python thread keeps running during a
long run in another thread. (With the GIL held, the counting thread could not execute a single
bytecode between the run's start and end.)"""

import threading
import time

import ep


def test_python_threads_run_while_ep_simulates():
    window = {}

    def long_run():
        window["start"] = time.perf_counter()
        # About a million RK4 steps of the rigid body, recording every thousandth.
        ep.simulate("free-rigid-body", method="rk4", dt=1e-4, t_end=100.0, record_every=1000)
        window["end"] = time.perf_counter()

    ticks = []
    worker = threading.Thread(target=long_run)
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    start, end = window["start"], window["end"]
    duration = end - start
    assert duration > 0.05, f"the run was too short ({duration:.3f} s) to tell"
    # Ticks strictly inside the run, away from its edges (where a thread switch may fall).
    inside = [t for t in ticks if start + 0.1 * duration < t < end - 0.1 * duration]
    assert len(inside) > 100, f"{len(inside)} ticks of {len(ticks)} during a {duration:.3f} s run"
    # The main thread made progress across the run, not in one burst.
    assert max(inside) - min(inside) > 0.5 * duration
