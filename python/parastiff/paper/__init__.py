"""The paper's reproduction: ``parastiff paper``, its summary and the claims of §VI.

Everything specific to the reproduced paper (the Tripteron of its §II, the loads of its
Figs. 4–6, its qualitative claims and the numbers it printed) lives in this subpackage; the
generic maps and grids are in :mod:`parastiff.maps` and :mod:`parastiff.grids`, the figures
in :mod:`parastiff.plotting`.

* :mod:`.reference` — the paper's loads, files and numbers (:data:`PAPER_FILES`,
  :data:`PAPER_SOLVER`, :data:`AGREEMENT_THRESHOLD`, ...);
* :mod:`.reproduction` — :func:`run_paper`, the whole run into an output folder;
* :mod:`.comparison` — VJM against MSA and the other measures a run reports;
* :mod:`.claims` — :func:`paper_claims` and :func:`leg_distances`;
* :mod:`.figures` — the run's PNGs (the only module that draws);
* :mod:`.summary` — :func:`summary_markdown`, ``summary.md``.

Example
-------
>>> import parastiff as ps
>>> from parastiff import paper
>>> paper.leg_distances([0.5, 0.5, 0.5]).round(4).tolist()
[[0.7071, 0.7071, 0.7071]]
>>> paper.PAPER_SOLVER in ps.SOLVERS
True
"""

from .claims import leg_distances, paper_claims
from .comparison import reference_ranges, rotation_rows, stiffness_agreement
from .reference import (
    AGREEMENT_NOTE,
    AGREEMENT_THRESHOLD,
    PAPER_FILES,
    PAPER_LOADS,
    PAPER_REFERENCE,
    PAPER_SOLVER,
    paper_files,
)
from .reproduction import TIMED_MAPS, PaperProgress, run_paper
from .summary import summary_markdown

__all__ = [
    "AGREEMENT_NOTE",
    "AGREEMENT_THRESHOLD",
    "PAPER_FILES",
    "PAPER_LOADS",
    "PAPER_REFERENCE",
    "PAPER_SOLVER",
    "TIMED_MAPS",
    "PaperProgress",
    "leg_distances",
    "paper_claims",
    "paper_files",
    "reference_ranges",
    "rotation_rows",
    "run_paper",
    "stiffness_agreement",
    "summary_markdown",
]
