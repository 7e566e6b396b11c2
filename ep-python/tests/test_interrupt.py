"""Ctrl-C: a SIGINT sent to a Python process in the middle of a 60-second `ep.simulate` (or
`ep.ensemble`) ends the run with KeyboardInterrupt within half a second, and the interpreter
stays usable (the next run works). The runs check for signals while the GIL is released."""

import os
import signal
import subprocess
import sys
import time

import pytest

SCRIPT = r"""
import signal, sys, time
import numpy as np
import ep
# Python raises KeyboardInterrupt on SIGINT only if SIGINT was not ignored when it started; a
# process started in the background by a shell without job control (as some CI runners start
# their jobs) inherits it ignored. A terminal's Ctrl-C finds the default handler: install it.
signal.signal(signal.SIGINT, signal.default_int_handler)
# Warm up (the module's first use), then tell the parent the long run starts.
ep.simulate("free-rigid-body", t_end=0.1)
print("start", flush=True)
try:
    {call}
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", time.monotonic(), flush=True)
r = ep.simulate("free-rigid-body", t_end=1.0)
print("usable", r.t[-1], flush=True)
"""

# About 60 s of work each: the free rigid body with RK4 at a tiny step (a few 1e7 steps per
# second), recording sparsely; 2,000 heavy tops to t = 3000 on two threads.
LONG_RUN = 'ep.simulate("free-rigid-body", method="rk4", dt=1e-6, t_end=6000.0, record_every=100000, max_steps=10**10)'
LONG_ENSEMBLE = (
    'ep.ensemble("heavy-top", np.tile([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964], (2000, 1)), '
    'method="dop853", t_end=3000.0, threads=2)'
)


@pytest.mark.parametrize("call", [LONG_RUN, LONG_ENSEMBLE], ids=["simulate", "ensemble"])
def test_sigint_stops_a_long_run_within_half_a_second(call):
    proc = subprocess.Popen(
        [sys.executable, "-c", SCRIPT.replace("{call}", call)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout.readline().strip() == "start"
        time.sleep(1.0)  # well inside the run
        sent = time.monotonic()
        proc.send_signal(signal.SIGINT)
        line = proc.stdout.readline().split()
        assert line and line[0] == "interrupted", (line, proc.stderr.read())
        latency = float(line[1]) - sent
        assert latency <= 0.5, f"KeyboardInterrupt {latency:.3f} s after SIGINT"
        usable = proc.stdout.readline().split()
        assert usable[0] == "usable" and float(usable[1]) == 1.0
        assert proc.wait(timeout=30) == 0
    finally:
        if proc.poll() is None:
            proc.kill()


def test_progress_shows_on_stderr_or_tqdm(capfd):
    import ep

    r = ep.simulate("free-rigid-body", method="rk4", dt=1e-5, t_end=20.0, record_every=10000, progress=True)
    assert r.t[-1] == 20.0
    err = capfd.readouterr().err
    # tqdm draws "100%" at the end; the plain bar ends at "100.0 %".
    assert "100" in err, err
