"""How a ``method=`` / ``solver=`` pair reads, from the core's tables of names.

The core lists the accepted names (:data:`parastiff.METHODS`, :data:`parastiff.SOLVERS`): a
VJM method (``"vjm"``, ``"vjm-fd"``) takes no solver; ``"msa"`` takes any solver, ``None``
being the core's default (``"auto"``, the chain condensation for serial legs, not the
dense LU); ``"msa-<solver>"`` names its solver. Whether a pair is consistent is the core's
check; this module only reads the names.

Example
-------
>>> msa_solver("msa-dense", None), msa_solver("msa", None), msa_solver("vjm", "dense")
('dense', 'auto', None)
"""

from __future__ import annotations

from typing import Any

from ._parastiff import METHODS, SOLVERS

__all__ = ["DEFAULT_SOLVER", "MSA_METHODS", "method_kwargs", "msa_solver", "takes_solver"]

#: The solver of ``method="msa"`` without ``solver=``: the first of the core's table.
DEFAULT_SOLVER: str = SOLVERS[0]
#: The MSA methods of the core's table: ``"msa"`` and ``"msa-<solver>"``.
MSA_METHODS: tuple[str, ...] = tuple(m for m in METHODS if m.split("-", 1)[0] == "msa")


def takes_solver(method: str) -> bool:
    """Whether ``method`` is an MSA method (one that takes ``solver=``)."""
    return method in MSA_METHODS


def msa_solver(method: str, solver: str | None) -> str | None:
    """The MSA solver name the pair runs: ``"msa-<s>"`` gives ``s``, ``"msa"`` gives
    ``solver`` (``None``: :data:`DEFAULT_SOLVER`); ``None`` for a VJM method."""
    if not takes_solver(method):
        return None
    named = method.split("-", 1)[1] if "-" in method else None
    return named or solver or DEFAULT_SOLVER


def method_kwargs(method: str, solver: str | None) -> dict[str, Any]:
    """``{"method": method}`` plus ``solver`` for an MSA method (VJM ignores it).

    The maps document that VJM ignores the solver, so one solver can be given for a VJM and
    an MSA map alike; an MSA method gets it as given, and the core rejects a conflicting one
    (``"msa-dense"`` with ``"sparse"``).
    """
    kw: dict[str, Any] = {"method": method}
    if solver is not None and takes_solver(method):
        kw["solver"] = solver
    return kw
