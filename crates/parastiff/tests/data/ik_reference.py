"""High-precision reference for tests/issue_ik_accuracy.rs (issue 10, item 4).

For platform points near the folded and the stretched configuration of the Tripteron's Z leg
(whose base frame is the global frame, so the leg-local coordinates are the point's own,
exactly), computes with 60 significant digits (mpmath), from the exact binary values of the
point's coordinates:

- the planar 2R solution: sin q2, cos q1, sin q1 (paper eqs. 3-7);
- the Z leg's VJM Cartesian stiffness K_c (docs/paper.md section 1: K0 = C^-1 with C the sum of the
  transported spring compliances, K_c = K0 - K0 Jq (Jq^T K0 Jq)^-1 Jq^T K0), for the paper's
  robot (l1 = l2 = 0.75 m, solid circle 0.15 m, E = 7e10 Pa, G = 2.55e10 Pa, k_a = 1e6 N/m).

This is an independent implementation (eq. 13 in its textbook form, matrix inverses in
high precision), not a transcription of the Rust code. Run: `python3 ik_reference.py >
ik_reference.csv`. Columns: x, y, z, sin_q2, cos_q1, sin_q1, then K_c row by row (36).
"""

import mpmath as mp

mp.mp.dps = 60

L1 = L2 = mp.mpf("0.75")
E, G = mp.mpf(7e10), mp.mpf(2.55e10)
KA = mp.mpf(1e6)
D = mp.mpf(0.15)
AREA = mp.pi * D**2 / 4
INERTIA = mp.pi * D**4 / 64
TORSION = 2 * INERTIA


def planar(x, y):
    """sin q2, cos q1, sin q1 of the elbow-positive solution, from the exact point."""
    r2 = x * x + y * y
    c2 = (r2 - L1**2 - L2**2) / (2 * L1 * L2)
    s2 = mp.sqrt(1 - c2 * c2)
    q1 = mp.atan2(y, x) - mp.atan2(L2 * s2, L1 + L2 * c2)
    return s2, mp.cos(q1), mp.sin(q1)


def skew(r):
    return mp.matrix([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def transport(r):
    """D(r): a twist [v; w] at a point a, moved to a + r: v' = v + w x r."""
    d = mp.eye(6)
    s = skew(r)
    for i in range(3):
        for j in range(3):
            d[i, 3 + j] = -s[i, j]
    return d


def rot6(rm):
    m = mp.zeros(6, 6)
    for i in range(3):
        for j in range(3):
            m[i, j] = rm[i, j]
            m[3 + i, 3 + j] = rm[i, j]
    return m


def tip_compliance(length):
    """Cantilever tip compliance (local frame: x along the beam, z the actuator axis)."""
    ei, ea, gj = E * INERTIA, E * AREA, G * TORSION
    c = mp.zeros(6, 6)
    c[0, 0] = length / ea
    c[1, 1] = c[2, 2] = length**3 / (3 * ei)
    c[3, 3] = length / gj
    c[4, 4] = c[5, 5] = length / ei
    c[1, 5] = c[5, 1] = length**2 / (2 * ei)
    c[2, 4] = c[4, 2] = -(length**2) / (2 * ei)
    return c


def beam_block(start, end, p):
    """The spring Jacobian block D(p - end) R6 of a beam from start to end (axis z)."""
    x = [(end[i] - start[i]) / L1 for i in range(3)]
    y = [-x[1], x[0], mp.mpf(0)]  # z cross x
    rm = mp.matrix([[x[0], y[0], 0], [x[1], y[1], 0], [x[2], y[2], 1]])
    return transport([p[i] - end[i] for i in range(3)]) * rot6(rm)


def revolute(point, p):
    """Unit rotation about z through point, as a twist at p: [z x (p - point); z]."""
    r = [p[i] - point[i] for i in range(3)]
    return mp.matrix([-r[1], r[0], 0, 0, 0, 1])


def leg_stiffness(x, y, z):
    s2, c1, s1 = planar(x, y)
    p = [x, y, z]
    carriage = [mp.mpf(0), mp.mpf(0), z]
    elbow = [L1 * c1, L1 * s1, z]
    act = mp.matrix([0, 0, 1, 0, 0, 0])
    c = act * act.T / KA
    for start, end in ((carriage, elbow), (elbow, p)):
        j = beam_block(start, end, p)
        c += j * tip_compliance(L1) * j.T
    k0 = mp.inverse(c)
    jq = mp.zeros(6, 3)
    for col, point in enumerate((carriage, elbow, p)):
        t = revolute(point, p)
        for i in range(6):
            jq[i, col] = t[i]
    k = k0 - k0 * jq * mp.inverse(jq.T * k0 * jq) * jq.T * k0
    return (s2, c1, s1), k


def points():
    """(x, y, z) doubles at distance delta from the folded (r = 0) and the stretched
    (r = l1 + l2) configuration, on the diagonal x = y."""
    z = 0.5
    for delta in (1e-6, 1e-8, 1e-10, 1e-12):
        for r in (delta, 1.5 - delta):
            x = float(mp.mpf(r) / mp.sqrt(2))
            yield x, x, z


def main():
    for x, y, z in points():
        (s2, c1, s1), k = leg_stiffness(mp.mpf(x), mp.mpf(y), mp.mpf(z))
        values = [repr(x), repr(y), repr(z)]
        values += [mp.nstr(v, 20, min_fixed=1, max_fixed=0) for v in (s2, c1, s1)]
        values += [mp.nstr(k[i, j], 20, min_fixed=1, max_fixed=0) for i in range(6) for j in range(6)]
        print(",".join(values))


if __name__ == "__main__":
    main()
