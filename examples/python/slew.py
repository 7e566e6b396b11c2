"""Rest-to-rest attitude slew of a rigid body with three body torques, by multiple shooting.

The dynamics are a declaration with control inputs (the torques are the force of the
Euler-Poincare equation, the attitude R is the group element in the state), exported by ep as
C behind CasADi's external-function interface (`ep.casadi`: the derived rhs and its exact
Jacobian, compiled and loaded with `casadi.external`). The same NLP is then solved with the
dynamics written in CasADi's own SX algebra, side by side: both must reach the same optimum.

    pip install ./ep-python casadi && python examples/python/slew.py

Minimize the control effort h * sum |u_k|^2 over K shooting intervals of RK4 (in CasADi, over
the continuous dynamics), from rest at R = I to rest at R = R_target, with IPOPT.
"""

import sys
import time

import casadi as ca
import numpy as np

import ep

DECLARATION = """
algebra = so3,
velocity = [w1, w2, w3],
momentum = [p1, p2, p3],
group = [r11, r12, r13, r21, r22, r23, r31, r32, r33],
input = [u1, u2, u3],
lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
force = [u1, u2, u3],
"""

INERTIA = np.array([1.0, 2.0, 3.0])  # i1, i2, i3: the parameters, in order of first use
T, K = 8.0, 40                        # horizon and shooting intervals
AXIS = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)
ANGLE = 1.2                           # the slew: 1.2 rad about AXIS


def hat(w):
    return ca.vertcat(
        ca.horzcat(0, -w[2], w[1]),
        ca.horzcat(w[2], 0, -w[0]),
        ca.horzcat(-w[1], w[0], 0),
    )


def rotation(axis, angle):
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def casadi_dynamics():
    """The same equations in CasADi's SX: dPi/dt = Pi x Omega + u, dR/dt = R hat(Omega)
    (ep's conventions), R's entries row by row after Pi."""
    x, u, p = ca.SX.sym("x", 12), ca.SX.sym("u", 3), ca.SX.sym("p", 3)
    mu = x[0:3]
    r = ca.reshape(x[3:12], 3, 3).T
    w = mu / p
    dmu = ca.cross(mu, w) + u
    dr = r @ hat(w)
    return ca.Function("sx_rhs", [x, u, p], [ca.vertcat(dmu, ca.reshape(dr.T, 9, 1))])


def rk4(f, x, u, p, h):
    k1 = f(x, u, p)
    k2 = f(x + h / 2 * k1, u, p)
    k3 = f(x + h / 2 * k2, u, p)
    k4 = f(x + h * k3, u, p)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def slew(f, label):
    """Solve the slew with dynamics `f(x, u, p)`; the solution and IPOPT's wall time."""
    target = rotation(AXIS, ANGLE)
    h = T / K
    opti = ca.Opti()
    X = opti.variable(12, K + 1)
    U = opti.variable(3, K)
    p = ca.DM(INERTIA)
    x0 = np.concatenate([np.zeros(3), np.eye(3).reshape(9)])
    for k in range(K):
        opti.subject_to(X[:, k + 1] == rk4(f, X[:, k], U[:, k], p, h))
    opti.subject_to(X[:, 0] == x0)
    opti.subject_to(X[0:3, K] == 0)  # at rest
    r_end = ca.reshape(X[3:12, K], 3, 3).T
    e = ca.DM(target).T @ r_end
    opti.subject_to(ca.vertcat(e[2, 1] - e[1, 2], e[0, 2] - e[2, 0], e[1, 0] - e[0, 1]) == 0)
    opti.minimize(h * ca.sumsqr(U))
    for k in range(K + 1):  # initial guess: the attitude along the slew's axis, at rest
        opti.set_initial(X[3:12, k], rotation(AXIS, ANGLE * k / K).reshape(9))
    opti.solver(
        "ipopt",
        {"print_time": False, "record_time": True},
        # Quasi-Newton Hessians for both dynamics alike: ep's export gives exact first
        # derivatives (the Jacobian), not second ones.
        {
            "print_level": 0,
            "sb": "yes",
            "tol": 1e-12,
            "constr_viol_tol": 1e-12,
            "hessian_approximation": "limited-memory",
        },
    )
    # CPU time (this machine is shared: wall time would count the waits), of the whole solve
    # (CasADi building the derivative functions, then IPOPT) and of IPOPT's iterations alone.
    start = time.process_time()
    sol = opti.solve()
    elapsed = time.process_time() - start
    stats = opti.stats()
    ipopt = stats["t_proc_total"]
    xs, us = sol.value(X), sol.value(U)
    rates = xs[0:3, K] / INERTIA
    r = xs[3:12, K].reshape(3, 3)
    cos_err = (np.trace(target.T @ r) - 1) / 2
    angle_err = float(np.arccos(np.clip(cos_err, -1, 1)))
    print(
        f"{label:>22}: cost {sol.value(opti.f):.12f}, {stats['iter_count']} iterations, "
        f"CPU {elapsed * 1e3:.0f} ms (IPOPT {ipopt * 1e3:.1f} ms); "
        f"final |rates| {np.abs(rates).max():.1e}, attitude error {angle_err:.1e} rad"
    )
    return sol.value(opti.f), xs, us, rates, elapsed


def main():
    exported = ep.casadi(DECLARATION, options={"enable_fd": True})
    print(f"ep's exported dynamics: {exported}")
    cost_ep, x_ep, u_ep, rates_ep, t_ep = slew(exported, "ep export (C, casadi)")
    cost_sx, x_sx, u_sx, rates_sx, t_sx = slew(casadi_dynamics(), "CasADi SX")
    du = np.abs(u_ep - u_sx).max()
    print(f"same optimum: |cost difference| {abs(cost_ep - cost_sx):.1e}, max |u difference| {du:.1e}")
    ok = (
        np.abs(rates_ep).max() < 1e-8
        and np.abs(rates_sx).max() < 1e-8
        and abs(cost_ep - cost_sx) < 1e-9 * cost_sx
        and du < 1e-6
    )
    if not ok:
        print("the two solutions disagree or did not converge", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
