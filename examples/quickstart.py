"""The README's Python example: stiffness, VJM == MSA, deflections.

Run: ``python examples/quickstart.py`` (after ``pip install .``).
"""

import numpy as np

import parastiff as ps

robot = ps.Tripteron()                                   # the paper's robot (SI units)
K = robot.stiffness([0.5, 0.5, 0.5], method="vjm")       # (6, 6), global frame at the platform
C_tt = np.linalg.inv(K)[:3, :3]
print(np.diag(C_tt))                                     # m/N: equal at the cube centre
points = np.random.default_rng(0).uniform(0.05, 0.95, (100_000, 3))
K_msa = robot.stiffness(points, method="msa", solver="sparse")  # (100000, 6, 6)
K_vjm = robot.stiffness(points, method="vjm")
print(np.abs(K_msa - K_vjm).max() / np.abs(K_vjm).max())  # VJM == MSA
t = robot.deflection(points, [1000.0, 0, 0, 0, 0, 0])     # (100000, 6) twists, m and rad
print(t[0, :3])
print(robot.max_deflection([0.5, 0.5, 0.5], force=1000.0))  # m, worst force direction
