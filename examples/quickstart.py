"""The README's Python example: stiffness, VJM == MSA, deflections (runs in about a second).

Run: ``python examples/quickstart.py`` (after ``pip install .``). ``scripts/regen_docs.py``
copies this code and its output into the README; ``tests/test_readme.py`` runs it there.
"""

import numpy as np

import parastiff as ps

robot = ps.Tripteron()  # the paper's robot (SI units)
K = robot.stiffness([0.5, 0.5, 0.5], method="vjm")  # (6, 6): w = K t, global frame at the platform
C_tt = np.linalg.inv(K)[:3, :3]  # translational compliance, m/N
print(np.diag(C_tt))  # equal at the cube centre

points = np.random.default_rng(0).uniform(0.05, 0.95, (100_000, 3))  # m
K_vjm = robot.stiffness(points, method="vjm")  # (100000, 6, 6), in parallel in Rust
# MSA as the paper formulates it: each leg's aggregated system, sparse LU (slower; 2000 poses)
K_msa = robot.stiffness(points[:2000], method="msa", solver="sparse")
# per pose, max|K_MSA - K_VJM| / max|K_VJM| over the 36 entries (docs/paper.md, section 7)
rel = np.abs(K_msa - K_vjm[:2000]).max(axis=(1, 2)) / np.abs(K_vjm[:2000]).max(axis=(1, 2))
print(rel.max() < 1e-11)  # two independent models agree to round-off at every pose

t = robot.deflection(points, [1000.0, 0, 0, 0, 0, 0])  # (100000, 6) twists (m, rad) under +X
print(t[0, :3])
worst = robot.max_deflection([0.5, 0.5, 0.5], force=1000.0)  # m, the worst direction of 1000 N
print(f"{worst * 1e3:.6f} mm")  # printed to 7 digits: the last bits of a float vary by build
