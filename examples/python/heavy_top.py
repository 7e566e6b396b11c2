"""The heavy top from Python, notebook style: a built-in system, then the same top declared at
run time, its equations, a run with every invariant kept, and a picture.

    pip install ./ep-python          # from the repository root; needs a Rust toolchain
    python examples/python/heavy_top.py

Each `# %%` cell can be pasted into a Jupyter notebook as it is (there the equations render
as LaTeX). The figure needs matplotlib (`pip install matplotlib`); without it the script
prints the numbers and skips the picture.
"""

# %% The built-in systems, as `ep list` shows them.
import math

import numpy as np

import ep

for system in ep.systems():
    print(f"{system['name']:<26} {system['algebra']:<16} conserved: energy, {', '.join(system['conserved'])}")

# %% A heavy top: Gauss6 keeps both Casimirs (quadratic invariants) to round-off, and here
# the energy too.
params = {"i1": 1.0, "i2": 1.5, "i3": 2.5, "m": 1.0, "g": 1.0, "chi1": 0.1, "chi2": 0.2, "chi3": 0.9}
x0 = [0.4, -0.3, 2.0, 0.1, 0.2, math.sqrt(1.0 - 0.05)]
run = ep.simulate("heavy-top", params=params, state=x0, method="gauss6", dt=0.01, t_end=50.0)
print(run)
print("energy drift:", np.max(np.abs(run.energy - run.energy[0])))
for name, values in run.conserved.items():
    print(f"{name} drift:", np.max(np.abs(values - values[0])))
print("cost:", run.stats["steps"], "steps in", f"{run.stats['wall_time_s'] * 1e3:.1f} ms")

# %% The same top declared at run time: the inside of #[euler_poincare(...)] as a string.
# The engine proves both invariants before anything runs; a false one is refused.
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
top = ep.declare(TOP, params, state=x0)
top.equations  # in a notebook, this cell's output is the derived equations, typeset
print(top.equations.unicode)
print("rhs at x0:", top.rhs(x0))
print("Jacobian at x0:\n", top.jacobian(x0))

try:
    # p3 is conserved by the symmetric (Lagrange) top only, not by this one.
    ep.declare(TOP.replace("conserved(", "conserved(axial_spin = p3,"), params)
except ValueError as refusal:
    print("refused:", refusal)

declared = ep.simulate(top, method="gauss6", dt=0.01, t_end=50.0)
print("declared vs built-in, largest difference:", np.max(np.abs(declared.x - run.x)))

# %% A picture: the body angular momentum and the drift of the invariants.
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no figure (pip install matplotlib)")
else:
    fig, (top_axes, drift_axes) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for k, name in enumerate(run.state_names[:3]):
        top_axes.plot(run.t, run.x[:, k], label=name)
    top_axes.set_ylabel("body angular momentum")
    top_axes.legend()
    # The largest deviation so far (the raw one flickers at round-off).
    series = {"energy": run.energy, **run.conserved}
    for name, values in series.items():
        drift_axes.semilogy(run.t[1:], np.maximum.accumulate(np.abs(values - values[0]))[1:] + 1e-18, label=name)
    drift_axes.set_xlabel("t")
    drift_axes.set_ylabel("max |q(s) - q(0)|, s <= t")
    drift_axes.legend()
    fig.suptitle("heavy top, Gauss6, h = 0.01")
    fig.savefig("heavy_top.png", dpi=100)
    print("wrote heavy_top.png")
