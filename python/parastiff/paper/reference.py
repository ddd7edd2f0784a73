"""What the reproduced paper specifies and reports: its loads, its files, its numbers.

Everything here is a constant of the paper (or of ``parastiff paper``'s interface): the
loads of Figs. 4a–c, the files a run writes, the MSA solver of the paper's formulation,
the VJM–MSA agreement bound, and the timings and colour-bar ranges the paper printed.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = [
    "AGREEMENT_NOTE",
    "AGREEMENT_THRESHOLD",
    "PAPER_FILES",
    "PAPER_LOADS",
    "PAPER_REFERENCE",
    "PAPER_SOLVER",
    "paper_files",
]

#: The files ``parastiff paper`` writes (a stable interface).
PAPER_FILES: tuple[str, ...] = (
    "fig4a.png",
    "fig4b.png",
    "fig4c.png",
    "fig5.png",
    "fig6.png",
    "slices_fx.png",
    "slices_fy.png",
    "slices_fz.png",
    "slices_worst.png",
    "slices_diff.png",
    "rotation.png",
    "ellipsoids.png",
    "maps.npz",
    "map_fx.csv",
    "map_fy.csv",
    "map_fz.csv",
    "map_worst.csv",
    "summary.md",
    "summary.json",
)

#: The loads of Figs. 4a–c: map name -> (figure file stem, wrench at 1000 N).
PAPER_LOADS: dict[str, tuple[str, np.ndarray]] = {
    "fx": ("fig4a", np.array([1000.0, 0, 0, 0, 0, 0])),
    "fy": ("fig4b", np.array([0, 1000.0, 0, 0, 0, 0])),
    "fz": ("fig4c", np.array([0, 0, 1000.0, 0, 0, 0])),
}

#: The MSA solver of ``parastiff paper`` (``--solver``'s default): the sparse LU of each leg's
#: aggregated system, the paper's formulation. The serial-chain condensation ("chain") is the
#: same algebra as VJM and, with one element per link, the same arithmetic: comparing VJM
#: with it would show 0.
PAPER_SOLVER = "sparse"

#: The agreement of VJM and MSA: their stiffness matrices differ by less than this, relative,
#: at every regular pose — ``max|K_MSA − K_VJM| / max|K_VJM|`` over the 36 entries of one
#: pose (docs/paper.md, "How VJM and MSA are compared"; what the tests hold every method to).
#: It is a bound on K, not on the deflections: ``t = K⁻¹ w`` amplifies K's relative difference
#: by up to about K's condition number, so the relative deflection difference of Fig. 6 may
#: exceed it.
AGREEMENT_THRESHOLD = 1e-11

#: What the agreement figures of summary.json measure (the explanation is docs/paper.md's).
AGREEMENT_NOTE = (
    "max_vjm_msa_stiffness_relative_difference: per regular point max|K_MSA - K_VJM| / "
    "max|K_VJM| over the 36 entries of K, largest over the grid; the threshold "
    "agreement_threshold applies to it. max_vjm_msa_difference_m: |d_VJM - d_MSA| in m, d = "
    "[dx, dy, dz], the paper's Fig. 6 measure (largest over the grid and the four loads). "
    "max_vjm_msa_relative_difference: |d_VJM - d_MSA| / |d_VJM| per point (fig6.png), larger "
    "than K's by up to about cond(K); no threshold. See docs/paper.md, 'How VJM and MSA are "
    "compared'"
)

#: What the paper (§VII, Fig. 6) and the maps published with the authors' code report.
PAPER_REFERENCE: dict[str, Any] = {
    "time_s": {"vjm": 97.0, "msa": 4.5},
    "time_note": "the authors' Python code over the whole workspace, average of 100 runs; "
    "§VII: '1 minute and 37 seconds' for VJM, '4.5 seconds' for MSA",
    "msa_time_relative_to_vjm": 4.5 / 97.0,
    "max_vjm_msa_difference_m": 1e-15,
    "map_ranges_mm": {"axis_1000N": [1.10, 1.40], "fxyz_1000N": [2.0, 2.6]},
    "map_ranges_note": "colour bars of the maps published with the authors' code, 9³ grid "
    "0.1…0.9 m: 1000 N along one axis, and the force (1000, 1000, 1000) N",
}


def paper_files(figures: bool = True) -> tuple[str, ...]:
    """The files one ``parastiff paper`` run writes (without the PNGs if not ``figures``)."""
    return tuple(f for f in PAPER_FILES if figures or not f.endswith(".png"))
