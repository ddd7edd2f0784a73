"""A leg as OpenSees will see it: nodes, and between consecutive nodes an edge made of exact
constraints, springs and beams (see :mod:`fea.opensees_frame` for what is exact and why).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .leg_layout import FrameModelError

#: Largest deviation of a unit axis from a global axis for it to count as that axis.
GLOBAL_AXIS_TOLERANCE = 1e-12
#: Relative singular value below which joint axes count as linearly dependent.
RANK_TOLERANCE = 1e-9


@dataclass
class ZeroLength:
    """A ``zeroLength`` element: stiffness ``k[i]`` on DOF ``dofs[i]`` (1–6), in the global
    frame when ``orient`` is None, else in the local frame ``(x, yp)``. Where
    ``penalty[i]``, ``k[i]`` is a stiffness scale that the penalty factor multiplies."""

    dofs: tuple[int, ...]
    k: tuple[float, ...]
    penalty: tuple[bool, ...]
    orient: tuple[np.ndarray, np.ndarray] | None = None


@dataclass
class Edge:
    """What joins two consecutive nodes of a leg: an exact constraint (``equalDOF`` on
    ``dofs``, or a ``rigidLink`` when ``rigid``), elements, or both."""

    dofs: tuple[int, ...] = ()
    rigid: bool = False
    springs: list[ZeroLength] = field(default_factory=list)
    beam: dict[str, Any] | None = None

    @property
    def constrained(self) -> bool:
        return self.rigid or bool(self.dofs)

    def to_penalty(self, scales: tuple[float, float], leg: str) -> None:
        """Replaces the exact ``equalDOF`` by penalty springs on the same global DOFs (used
        where the ``Transformation`` handler would need a chain of constraints)."""
        if self.rigid:
            raise FrameModelError(
                f"leg {leg!r}: a rigid offset between two other constraints cannot be modelled "
                "(OpenSees' Transformation handler gets chained constraints wrong)"
            )
        ks = tuple(scales[0] if d <= 3 else scales[1] for d in self.dofs)
        self.springs.append(ZeroLength(self.dofs, ks, (True,) * len(ks)))
        self.dofs = ()


@dataclass
class LegPlan:
    """A leg as nodes (``points[0]`` the ground, ``points[-1]`` the platform) and edges."""

    name: str
    points: list[np.ndarray]
    edges: list[Edge]
    mps: list[tuple[int, int, Edge]] = field(default_factory=list)
    fixes: dict[int, Edge] = field(default_factory=dict)


def _orthonormal_frame(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(x, yp)``: ``x`` and a unit vector perpendicular to it (for ``-orient``)."""
    e = np.eye(3)[int(np.argmin(np.abs(x)))]
    yp = e - (e @ x) * x
    return x, yp / np.linalg.norm(yp)


def _split_part(dirs: list[np.ndarray]) -> tuple[tuple[int, ...], np.ndarray | None, int]:
    """Classifies the free directions of one part (translations or rotations).

    Returns ``(exact, x, rank)``: ``exact`` the global DOFs (0–2) to tie exactly; when the
    free directions are not global axes, ``x`` is the local x of a penalty element (the axis
    for one free direction, the normal for two) and ``exact`` is empty.
    """
    if not dirs:
        return (0, 1, 2), None, 0
    _, s, vt = np.linalg.svd(np.array(dirs))
    rank = int(np.sum(s > RANK_TOLERANCE * s[0]))
    if rank == 3:
        return (), None, 3
    basis = vt[:rank].T
    projector = basis @ basis.T
    diagonal = np.round(np.diag(projector))
    if np.max(np.abs(projector - np.diag(diagonal))) <= GLOBAL_AXIS_TOLERANCE:
        return tuple(d for d in range(3) if diagonal[d] == 0.0), None, rank
    x = basis[:, 0] if rank == 1 else np.cross(basis[:, 0], basis[:, 1])
    return (), x / np.linalg.norm(x), rank


def _joint_edge(joints: list[dict[str, Any]], p_t: float, p_r: float) -> Edge:
    """The edge of one elastic joint, or of a group of passive joints at one point."""
    elastic = joints[0]["stiffness"] is not None
    parts = {"prismatic": [], "revolute": []}
    for j in joints:
        parts[j["joint"]].append(j["axis"])
    edge = Edge()
    dofs: list[int] = []
    for offset, dirs, penalty in ((0, parts["prismatic"], p_t), (3, parts["revolute"], p_r)):
        exact, x, rank = _split_part(dirs)
        dofs.extend(offset + d + 1 for d in exact)
        spring = joints[0]["stiffness"] if elastic and dirs else None
        if x is None:
            if spring is not None:
                axis = int(np.argmax(np.abs(dirs[0])))
                edge.springs.append(ZeroLength((offset + axis + 1,), (spring,), (False,)))
            continue
        # Free along x (rank 1: constrain local y, z) or normal to x (rank 2: constrain x).
        locals_ = (1, 2) if rank == 1 else (0,)
        ks = [penalty] * len(locals_)
        lds = [offset + d + 1 for d in locals_]
        flags = [True] * len(locals_)
        if spring is not None:
            lds.insert(0, offset + 1)
            ks.insert(0, spring)
            flags.insert(0, False)
        frame = _orthonormal_frame(x)
        edge.springs.append(ZeroLength(tuple(lds), tuple(ks), tuple(flags), frame))
    edge.dofs = tuple(dofs)
    return edge


def stiffness_scales(legs: list[list[tuple[str, dict[str, Any]]]]) -> tuple[float, float]:
    """The largest translational (N/m) and rotational (N·m/rad) stiffness of the model."""
    kt, kr = 0.0, 0.0
    for leg in legs:
        for kind, e in leg:
            if kind == "beam":
                ell = np.linalg.norm(e["end"] - e["start"]) / e["elements"]
                ei = max(e["ei_y"], e["ei_z"])
                kt = max(kt, e["ea"] / ell, 12 * ei / ell**3)
                kr = max(kr, e["gj"] / ell, 4 * ei / ell)
            elif kind == "joint" and e["stiffness"] is not None:
                if e["joint"] == "prismatic":
                    kt = max(kt, e["stiffness"])
                else:
                    kr = max(kr, e["stiffness"])
    return kt or kr or 1.0, kr or kt or 1.0


def plan_leg(
    name: str,
    items: list[tuple[str, dict[str, Any]]],
    platform: np.ndarray,
    tol: float,
    scales: tuple[float, float],
) -> LegPlan:
    """Nodes and edges of one leg; consecutive passive joints at one point form one edge."""
    first = items[0][1]
    current = first["point"] if items[0][0] == "joint" else first["start"]
    points, edges = [current], []
    group: list[dict[str, Any]] = []

    def flush() -> None:
        if group:
            points.append(current)
            edges.append(_joint_edge(list(group), *scales))
            group.clear()

    for ie, (kind, e) in enumerate(items):
        start = e["point"] if kind == "joint" else e["start"]
        if np.linalg.norm(start - current) > tol:
            raise FrameModelError(
                f"leg {name!r}.elements[{ie}]: starts at {start.tolist()}, "
                f"not at the previous end {current.tolist()}"
            )
        if kind == "joint" and e["stiffness"] is None:
            group.append(e)
            continue
        if kind == "rigid" and np.linalg.norm(e["end"] - start) <= tol:
            continue  # a zero-length offset: the same node (and the joint group goes on)
        flush()
        if kind == "joint":
            points.append(current)
            edges.append(_joint_edge([e], *scales))
        elif kind == "rigid" and edges and edges[-1].rigid:
            current = points[-1] = e["end"]  # two rigid offsets in a row are one
        elif kind == "rigid":
            current = e["end"]
            points.append(current)
            edges.append(Edge(rigid=True))
        elif kind == "beam":
            current = e["end"]
            points.append(current)
            edges.append(Edge(beam=e))
    flush()
    if np.linalg.norm(current - platform) > tol or not edges:
        raise FrameModelError(
            f"leg {name!r}: ends at {current.tolist()}, not at the platform point "
            f"{platform.tolist()}"
        )
    return LegPlan(name, points, edges)


def orient_constraints(plan: LegPlan, scales: tuple[float, float]) -> None:
    """Directs the leg's exact constraints for the ``Transformation`` handler, in place.

    That handler takes one retained node per constrained node, and it gets *chains* wrong
    without a warning (a node constrained by one ``equalDOF`` and retained by another, even
    behind a ``rigidLink``, moves wrongly; measured on OpenSees 3.7.1). So no node may be both:
    in a run of consecutive constrained edges, two edges share their middle node as the
    retained one, and every third edge becomes penalty springs on the same global DOFs
    (:meth:`Edge.to_penalty`). The platform node is shared by all legs, so it is always
    retained; a run from the ground fixes the DOFs of its first node instead of constraining
    it (a fixed node may be retained), and rigid offsets from the ground are ground (fixed).
    Fills ``plan.mps`` with ``(retained, constrained, edge)`` (leg node indices; edge ``e``
    joins nodes ``e`` and ``e + 1``) and ``plan.fixes``.
    """
    edges, n = plan.edges, len(plan.edges)
    mps, k = plan.mps, 0
    while k < n:
        if not edges[k].constrained:
            k += 1
            continue
        lo = k
        while k < n and edges[k].constrained:
            k += 1
        hi = k
        if hi == n:  # the platform end: retained by the platform node
            if n == 1:
                edges[0].to_penalty(scales, plan.name)
                continue
            mps.append((n, n - 1, edges[n - 1]))
            hi -= 1
            if hi > lo:
                edges[hi - 1].to_penalty(scales, plan.name)
                hi -= 1
        e = lo
        if e == 0 and e < hi:
            while e < hi - 1 and edges[e].rigid:  # a rigid offset from the ground is ground
                plan.fixes[e + 1] = edges[e]
                e += 1
            plan.fixes[e + 1] = edges[e]
            e += 1
            if e < hi:
                mps.append((e, e + 1, edges[e]))
                e += 1
            if e < hi:
                edges[e].to_penalty(scales, plan.name)
                e += 1
        while e < hi:
            mps.append((e + 1, e, edges[e]))
            if e + 1 < hi:
                mps.append((e + 1, e + 2, edges[e + 1]))
            if e + 2 < hi:
                edges[e + 2].to_penalty(scales, plan.name)
            e += 3
