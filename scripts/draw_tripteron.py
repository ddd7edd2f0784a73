#!/usr/bin/env python3
"""Draw the Tripteron of docs/conventions.md into ``docs/tripteron.png``.

Run: ``.venv/bin/python scripts/draw_tripteron.py [OUT.png]`` (needs the installed package;
``scripts/regen_docs.py`` runs it). The leg
frames are the ones of docs/conventions.md; the joint angles drawn are the library's own
(``Tripteron.inverse_kinematics``), and the script stops if its geometry disagrees with them.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import parastiff as ps

OUT = Path(__file__).resolve().parent.parent / "docs" / "tripteron.png"
P = np.array([0.6, 0.4, 0.3])  # the platform point drawn (m)
COLOURS = {"X": "tab:red", "Y": "tab:green", "Z": "tab:blue"}
# Leg base frames (origin, columns = local x, y, z in the global frame), docs/conventions.md.
BASES = {
    "X": (np.array([0.0, 1, 0]), np.array([[0.0, 0, 1], [0, -1, 0], [1, 0, 0]]).T),
    "Y": (np.array([0.0, 0, 1]), np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]]).T),
    "Z": (np.zeros(3), np.eye(3)),
}


def leg_points(robot: ps.Tripteron, joints: np.ndarray, leg: str) -> np.ndarray:
    """Carriage C, elbow B and platform point of one leg (rows), from its joint values."""
    origin, rot = BASES[leg]
    d, q1, q2, _ = joints
    l1, l2 = robot.link_lengths
    local = np.array(
        [
            [0.0, 0.0, d],
            [l1 * np.cos(q1), l1 * np.sin(q1), d],
            [l1 * np.cos(q1) + l2 * np.cos(q1 + q2), l1 * np.sin(q1) + l2 * np.sin(q1 + q2), d],
        ]
    )
    return origin + local @ rot.T


def draw_cube(ax) -> None:
    for a in range(3):
        for u in (0, 1):
            for v in (0, 1):
                e = np.zeros((2, 3))
                e[:, a] = [0, 1]
                e[:, (a + 1) % 3], e[:, (a + 2) % 3] = u, v
                ax.plot(*e.T, color="0.8", lw=0.8)


def draw_frame(ax, origin, rot, leg: str, scale: float = 0.18) -> None:
    for k, name in enumerate("xyz"):
        ax.quiver(
            *origin, *(scale * rot[:, k]), color=COLOURS[leg], lw=1.2, arrow_length_ratio=0.25
        )
        ax.text(
            *(origin + 1.25 * scale * rot[:, k]), f"{name}$_{leg}$", color=COLOURS[leg], fontsize=8
        )


def draw_robot(ax, robot: ps.Tripteron) -> None:
    ik = robot.inverse_kinematics(P)
    draw_cube(ax)
    for row, leg in enumerate(ps.LEGS):
        origin, rot = BASES[leg]
        line = origin + np.outer([-0.05, 1.05], rot[:, 2])
        ax.plot(*line.T, color=COLOURS[leg], lw=4, alpha=0.35)
        ax.text(*(origin + 1.08 * rot[:, 2]), f"actuator {leg}", color=COLOURS[leg], fontsize=9)
        pts = leg_points(robot, ik[row], leg)
        if not np.allclose(pts[-1], P, atol=1e-9):
            sys.exit(f"leg {leg}: the drawn chain ends at {pts[-1]}, not at {P}")
        ax.plot(*pts.T, "-o", color=COLOURS[leg], lw=2.5, ms=4)
        ax.text(*pts[1], f" B$_{leg}$", color=COLOURS[leg], fontsize=8)
        draw_frame(ax, origin, rot, leg)
    ax.scatter(*P, color="k", s=40, zorder=5)
    ax.text(*(P + 0.03), "P (platform point)", fontsize=9)
    ax.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)", xlim=(0, 1), ylim=(0, 1), zlim=(0, 1))
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=22, azim=-58)
    ax.set_title(f"legs at P = {tuple(P.tolist())} m; global frame = frame of leg Z", fontsize=10)


def draw_branches(ax, robot: ps.Tripteron) -> None:
    """Leg Z in its plane z = P_z: the default elbow branch and the other one."""
    for elbow, style in ((1, "-"), (-1, "--")):
        joints = ps.Tripteron(elbow=elbow).inverse_kinematics(P)[2]
        pts = leg_points(robot, joints, "Z")[:, :2]
        label = "elbow=+1 (default): sin q₂ > 0" if elbow == 1 else "elbow=−1: sin q₂ < 0"
        ax.plot(
            *pts.T,
            style + "o",
            color=COLOURS["Z"],
            lw=2,
            label=label,
            alpha=1 if elbow == 1 else 0.6,
        )
    ax.annotate("C (carriage)", (0, 0), (0.05, -0.12), fontsize=9)
    ax.annotate("P", P[:2], P[:2] + 0.03, fontsize=9)
    ax.set(aspect="equal", xlabel="x (m)", ylabel="y (m)")
    ax.margins(0.15)
    ax.set_title("leg Z seen from +z: the two elbow branches", fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)


def main() -> None:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else OUT
    robot = ps.Tripteron()
    fig = plt.figure(figsize=(12, 5.5))
    draw_robot(fig.add_subplot(1, 2, 1, projection="3d"), robot)
    draw_branches(fig.add_subplot(1, 2, 2), robot)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
