"""Vectorised pure-NumPy VJM stiffness model of the Tripteron -- a speed baseline.

This module is *not* part of the ``parastiff`` library.  It re-implements the
virtual-joint model (VJM) of the paper (sections II-IV) with the corrected eq. 13 of
``docs/paper.md`` (section 1) in plain NumPy, vectorised over poses, so that the
benchmark report can compare the Rust implementation against a reasonable
"best effort" Python baseline rather than against the paper's per-pose loop.

Model (``docs/conventions.md``, "The legs"): three legs X, Y, Z, each an elastic
prismatic actuator (stiffness ``ka``) followed by a planar 2R chain whose three
passive revolute axes are parallel to the actuator axis ``a``.  Virtual joints per
leg (13): the actuator spring, and a 6-DOF spring at the end of each link with the
Euler-Bernoulli tip compliance ``inv(K22)`` expressed in the link's local frame
(x along the link, z = a, y = z x x).

Conventions: twist ``t = [dx, dy, dz, rx, ry, rz]`` and wrench
``w = [fx, fy, fz, mx, my, mz]``, both in the global frame at the platform point;
``w = K t``.

Per leg::

    C0 = J_theta K_theta^-1 J_theta^T          (sum of spring compliances)
    K0 = inv(C0)
    Kc = K0 - K0 Jq (Jq^T K0 Jq)^-1 Jq^T K0   (docs/paper.md section 1, corrected eq. 13)

and the robot stiffness is the sum over the three legs.  The only Python loops
are over the 3 legs and the 2 link springs; every pose-dependent quantity is a
stacked ``(N, ...)`` array processed with batched ``matmul``/``inv``/``solve``.

Usage as a benchmark::

    python benches/python/vjm_numpy.py --n 100000
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

__all__ = ["FOLD_TOL", "LEGS", "deflection", "stiffness", "tip_compliance"]

#: A pose whose distance to a leg's actuator line is at most this (m) is treated as
#: folded (q2 = +-pi, q1 undetermined) and rejected.
FOLD_TOL = 1e-9


def _rx(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rz(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


#: Leg base frames (``docs/conventions.md``, "The legs", first table): name -> (origin,
#: rotation).  The third column of the rotation is the actuator axis ``a``.
LEGS: dict[str, tuple[np.ndarray, np.ndarray]] = {
    "X": (np.array([0.0, 1.0, 0.0]), _ry(np.pi / 2) @ _rz(np.pi)),
    "Y": (np.array([0.0, 0.0, 1.0]), _rx(-np.pi / 2)),
    "Z": (np.zeros(3), np.eye(3)),
}


def tip_compliance(length: float, diameter: float, E: float, G: float) -> np.ndarray:
    """Cantilever tip compliance ``inv(K22)`` of a solid circular beam, local frame.

    Order ``[u, v, w, rx, ry, rz]`` with local x along the beam.
    """
    area = np.pi * diameter**2 / 4.0
    inertia = np.pi * diameter**4 / 64.0  # I_y = I_z
    polar = 2.0 * inertia  # J = I_y + I_z
    L = length
    ei = E * inertia
    c = np.zeros((6, 6))
    c[0, 0] = L / (E * area)
    c[1, 1] = L**3 / (3.0 * ei)
    c[1, 5] = c[5, 1] = L**2 / (2.0 * ei)
    c[2, 2] = L**3 / (3.0 * ei)
    c[2, 4] = c[4, 2] = -(L**2) / (2.0 * ei)
    c[3, 3] = L / (G * polar)
    c[4, 4] = L / ei
    c[5, 5] = L / ei
    return c


def _skew(v: np.ndarray) -> np.ndarray:
    """Stacked skew matrices ``[v x]`` for ``v`` of shape (N, 3) -> (N, 3, 3)."""
    s = np.zeros((*v.shape[:-1], 3, 3))
    s[..., 0, 1] = -v[..., 2]
    s[..., 0, 2] = v[..., 1]
    s[..., 1, 0] = v[..., 2]
    s[..., 1, 2] = -v[..., 0]
    s[..., 2, 0] = -v[..., 1]
    s[..., 2, 1] = v[..., 0]
    return s


def _spring_compliance(
    p: np.ndarray, e: np.ndarray, x_axis: np.ndarray, a: np.ndarray, c_local: np.ndarray
) -> np.ndarray:
    """Compliance at P of a 6-DOF spring at E in the link frame (x_axis, a x x_axis, a).

    Returns ``T c_local T^T`` with ``T = Ad(P, E) blockdiag(R, R)``, shape (N, 6, 6).
    """
    n = p.shape[0]
    rot = np.empty((n, 3, 3))
    rot[:, :, 0] = x_axis
    rot[:, :, 1] = np.cross(a, x_axis)
    rot[:, :, 2] = a
    t = np.zeros((n, 6, 6))
    t[:, :3, :3] = rot
    t[:, 3:, 3:] = rot
    # v_P = v_E + w x (P - E) = v_E - [P - E]x w
    t[:, :3, 3:] = -_skew(p - e) @ rot
    return t @ c_local @ t.transpose(0, 2, 1)


def _leg_stiffness(
    name: str,
    p: np.ndarray,
    l1: float,
    l2: float,
    c1: np.ndarray,
    c2: np.ndarray,
    ka: float,
    elbow: int,
) -> np.ndarray:
    """Cartesian stiffness (N, 6, 6) of one leg at platform points ``p`` (N, 3)."""
    origin, rot = LEGS[name]
    a = rot[:, 2]
    local = (p - origin) @ rot  # R^T (P - origin), row-wise
    lx, ly, d = local[:, 0], local[:, 1], local[:, 2]

    r = np.hypot(lx, ly)
    if np.any(r > l1 + l2) or np.any(r < abs(l1 - l2)):
        bad = np.flatnonzero((r > l1 + l2) | (r < abs(l1 - l2)))[0]
        raise ValueError(
            f"point {p[bad].tolist()} unreachable by leg {name}: distance "
            f"{r[bad]:.6g} m to its actuator line is outside "
            f"[{abs(l1 - l2):.6g}, {l1 + l2:.6g}] m"
        )
    if np.any(r <= FOLD_TOL):
        bad = np.flatnonzero(r <= FOLD_TOL)[0]
        raise ValueError(
            f"point {p[bad].tolist()} is on the actuator line of leg {name} "
            f"(folded leg, distance {r[bad]:.3g} m <= {FOLD_TOL:g} m)"
        )

    # Planar 2R inverse kinematics in the leg's local frame (paper eqs. 3-6).
    cos_q2 = np.clip((r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0)
    sin_q2 = elbow * np.sqrt(1.0 - cos_q2 * cos_q2)
    q1 = np.arctan2(ly, lx) - np.arctan2(l2 * sin_q2, l1 + l2 * cos_q2)

    carriage = origin + d[:, None] * a
    x1 = np.cos(q1)[:, None] * rot[:, 0] + np.sin(q1)[:, None] * rot[:, 1]
    elbow_pt = carriage + l1 * x1
    link2 = p - elbow_pt
    x2 = link2 / np.linalg.norm(link2, axis=1, keepdims=True)

    # Compliance sum C0 = J_theta K_theta^-1 J_theta^T.
    c0 = _spring_compliance(p, elbow_pt, x1, a, c1)
    c0 += _spring_compliance(p, p, x2, a, c2)
    c0[:, :3, :3] += np.outer(a, a) / ka
    k0 = np.linalg.inv(c0)

    # Passive joints: rotations about a through C, B, P -> columns [a x (P - Q); a].
    n = p.shape[0]
    jq = np.zeros((n, 6, 3))
    jq[:, :3, 0] = np.cross(a, p - carriage)
    jq[:, :3, 1] = np.cross(a, link2)
    jq[:, 3:, :] = a[None, :, None]

    k0jq = k0 @ jq  # (N, 6, 3)
    m = jq.transpose(0, 2, 1) @ k0jq  # (N, 3, 3)
    return k0 - k0jq @ np.linalg.solve(m, k0jq.transpose(0, 2, 1))


def leg_stiffnesses(
    points: np.ndarray,
    l1: float = 0.75,
    l2: float = 0.75,
    diameter: float = 0.15,
    E: float = 7e10,
    G: float = 2.55e10,
    ka: float = 1e6,
    elbow: int = +1,
) -> dict[str, np.ndarray]:
    """Per-leg Cartesian stiffness matrices, name -> (N, 6, 6)."""
    p = np.atleast_2d(np.asarray(points, dtype=float))
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"points must have shape (N, 3), got {p.shape}")
    if elbow not in (1, -1):
        raise ValueError("elbow must be +1 or -1")
    c1 = tip_compliance(l1, diameter, E, G)
    c2 = tip_compliance(l2, diameter, E, G)
    return {name: _leg_stiffness(name, p, l1, l2, c1, c2, ka, elbow) for name in LEGS}


def stiffness(
    points: np.ndarray,
    l1: float = 0.75,
    l2: float = 0.75,
    diameter: float = 0.15,
    E: float = 7e10,
    G: float = 2.55e10,
    ka: float = 1e6,
    elbow: int = +1,
) -> np.ndarray:
    """Robot Cartesian stiffness ``K`` (N, 6, 6) at platform points (N, 3)."""
    legs = leg_stiffnesses(points, l1, l2, diameter, E, G, ka, elbow)
    return legs["X"] + legs["Y"] + legs["Z"]


def deflection(points: np.ndarray, wrench: np.ndarray, **params) -> np.ndarray:
    """Platform twist (N, 6) under ``wrench`` (6,) or (N, 6): solves ``K t = w``."""
    k = stiffness(points, **params)
    w = np.broadcast_to(np.asarray(wrench, dtype=float), (k.shape[0], 6))
    return np.linalg.solve(k, w[..., None])[..., 0]


def _main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=100_000, help="number of poses")
    parser.add_argument("--repeats", type=int, default=5, help="timed repeats")
    parser.add_argument("--seed", type=int, default=12345, help="RNG seed")
    args = parser.parse_args()

    rng = np.random.default_rng(args.seed)
    points = rng.uniform(0.05, 0.95, size=(args.n, 3))
    stiffness(points[: min(args.n, 1000)])  # warm-up
    times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        stiffness(points)
        times.append(time.perf_counter() - t0)
    median = float(np.median(times))
    print(json.dumps({"n": args.n, "median_s": median, "poses_per_s": args.n / median}))


if __name__ == "__main__":
    _main()
