"""The free rigid body's closed form, written here in pure Python as an oracle for ep.

Euler's equations dPi/dt = Pi x Omega, Omega_i = Pi_i / I_i, are solved by Jacobi elliptic
functions (Landau & Lifshitz, *Mechanics*, section 37, eqs. 37.8-37.10). The special functions
are computed here, not taken from ep or SciPy:

- K(m) by the arithmetic-geometric mean, Abramowitz & Stegun 17.6.1-17.6.4;
- sn, cn, dn by the descending Landen (AGM) scale, A&S 16.4;
- the incomplete integral F(phi | m) (the inverse of the amplitude, for the initial phase) by
  Carlson's symmetric integral R_F and its duplication algorithm, DLMF 19.25.5 and 19.36.1.

The parameter is m = k^2 throughout. test_rigid_body.py checks these against SciPy when SciPy
is installed, and the closed form against Euler's equations by finite differences either way.
"""

import math


def complete_k(m):
    """K(m) = pi / (2 AGM(1, sqrt(1 - m))), 0 <= m < 1."""
    a, b = 1.0, math.sqrt(1.0 - m)
    for _ in range(64):
        if abs(a - b) <= 1e-16 * a:
            break
        a, b = 0.5 * (a + b), math.sqrt(a * b)
    return math.pi / (2.0 * a)


def jacobi(u, m):
    """(sn, cn, dn) of u for the parameter 0 <= m < 1 (A&S 16.4)."""
    a = [1.0]
    c = [math.sqrt(m)]
    b = math.sqrt(1.0 - m)
    while abs(c[-1]) > 1e-16 * a[-1] and len(a) < 40:
        a_prev = a[-1]
        a.append(0.5 * (a_prev + b))
        c.append(0.5 * (a_prev - b))
        b = math.sqrt(a_prev * b)
    n = len(a) - 1
    phi = 2.0**n * a[n] * u
    for j in range(n, 0, -1):
        phi = 0.5 * (phi + math.asin(c[j] / a[j] * math.sin(phi)))
    sn = math.sin(phi)
    return sn, math.cos(phi), math.sqrt(1.0 - m * sn * sn)


def carlson_rf(x, y, z):
    """Carlson's R_F(x, y, z) by duplication (DLMF 19.36.1), relative error below 1e-20."""
    while True:
        a = (x + y + z) / 3.0
        dx, dy, dz = 1.0 - x / a, 1.0 - y / a, 1.0 - z / a
        if max(abs(dx), abs(dy), abs(dz)) < 1e-4:
            break
        lam = math.sqrt(x * y) + math.sqrt(y * z) + math.sqrt(z * x)
        x, y, z = 0.25 * (x + lam), 0.25 * (y + lam), 0.25 * (z + lam)
    e2 = dx * dy - dz * dz
    e3 = dx * dy * dz
    return (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0) / math.sqrt(a)


def incomplete_f(phi, m):
    """F(phi | m): phi reduced to [-pi/2, pi/2] (F(phi + j pi) = F(phi) + 2 j K), then
    F = sin(phi) R_F(cos^2 phi, 1 - m sin^2 phi, 1) (DLMF 19.25.5)."""
    j = round(phi / math.pi)
    r = phi - j * math.pi
    s, c = math.sin(r), math.cos(r)
    return s * carlson_rf(c * c, 1.0 - m * s * s, 1.0) + 2.0 * j * complete_k(m)


class FreeBody:
    """The motion Pi(t) through pi0 at t = 0 of a body with distinct principal moments
    `inertia` (any order; the axes are sorted so that I1 < I2 < I3 for the formulas)."""

    def __init__(self, inertia, pi0):
        self.order = sorted(range(3), key=lambda k: inertia[k])
        # A reordering of the axes that is an odd permutation reverses orientation (and with it
        # the sign of Pi x Omega): flipping the middle sorted axis makes it a rotation again.
        odd = sum(1 for a in range(3) for b in range(a + 1, 3) if self.order[a] > self.order[b]) % 2
        self.flip = (1.0, -1.0 if odd else 1.0, 1.0)
        i1, i2, i3 = (inertia[k] for k in self.order)
        p = [self.flip[k] * pi0[axis] for k, axis in enumerate(self.order)]
        if not (0 < i1 < i2 < i3):
            raise ValueError("need three distinct positive moments of inertia")
        m2 = sum(v * v for v in p)
        e2 = p[0] ** 2 / i1 + p[1] ** 2 / i2 + p[2] ** 2 / i3
        w = [p[0] / i1, p[1] / i2, p[2] / i3]
        self.inertia = (i1, i2, i3)
        # L&L 37.8-37.10: which axis the motion goes round decides the roles of cn and dn.
        self.about_third_axis = m2 > e2 * i2
        if self.about_third_axis:
            self.amplitude = (
                math.sqrt((e2 * i3 - m2) / (i1 * (i3 - i1))),
                math.sqrt((e2 * i3 - m2) / (i2 * (i3 - i2))),
                math.sqrt((m2 - e2 * i1) / (i3 * (i3 - i1))),
            )
            self.rate = math.sqrt((i3 - i2) * (m2 - e2 * i1) / (i1 * i2 * i3))
            self.m = (i2 - i1) * (e2 * i3 - m2) / ((i3 - i2) * (m2 - e2 * i1))
            self.sign = math.copysign(1.0, w[2])
            sn0 = self.sign * w[1] / self.amplitude[1]
            cn0 = w[0] / self.amplitude[0]
        else:
            self.amplitude = (
                math.sqrt((e2 * i3 - m2) / (i1 * (i3 - i1))),
                math.sqrt((m2 - e2 * i1) / (i2 * (i2 - i1))),
                math.sqrt((m2 - e2 * i1) / (i3 * (i3 - i1))),
            )
            self.rate = math.sqrt((i2 - i1) * (e2 * i3 - m2) / (i1 * i2 * i3))
            self.m = (i3 - i2) * (m2 - e2 * i1) / ((i2 - i1) * (e2 * i3 - m2))
            self.sign = math.copysign(1.0, w[0])
            sn0 = self.sign * w[1] / self.amplitude[1]
            cn0 = w[2] / self.amplitude[2]
        self.u0 = incomplete_f(math.atan2(sn0, cn0), self.m)

    def period(self):
        """T = 4 K(m) / lambda."""
        return 4.0 * complete_k(self.m) / self.rate

    def pi(self, t):
        """Pi(t), in the axes' original order."""
        sn, cn, dn = jacobi(self.u0 + self.rate * t, self.m)
        a1, a2, a3 = self.amplitude
        s = self.sign
        if self.about_third_axis:
            w = (a1 * cn, s * a2 * sn, s * a3 * dn)
        else:
            w = (s * a1 * dn, s * a2 * sn, a3 * cn)
        out = [0.0, 0.0, 0.0]
        for k, axis in enumerate(self.order):
            out[axis] = self.flip[k] * self.inertia[k] * w[k]
        return out
