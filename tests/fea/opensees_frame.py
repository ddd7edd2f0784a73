"""The Cartesian stiffness of a posed parallel mechanism, computed by OpenSees as a 3-D frame.

:func:`stiffness_by_opensees` models every leg as a chain of OpenSees nodes from its own fixed
ground node to one platform node shared by all legs, applies the six unit wrenches at the
platform node (six linear static analyses), collects the six twists as the columns of the
compliance ``C`` and returns ``K = C⁻¹`` (6×6; global frame at the platform point; twists
``[dx, dy, dz, rx, ry, rz]``, wrenches ``[fx, fy, fz, mx, my, mz]``; ``w = K t``). Nothing here
uses parastiff.

Input layout (plain Python; sequences may be tuples, lists or numpy arrays)::

    legs = [{"name": str, "elements": [e, ...]}, ...]

Each leg's elements are in chain order from the ground (the first element's start is fixed) to
the platform point (the last element's end must be ``platform_point``); each element's start is
the previous element's end. An element ``e`` is one of

- ``{"kind": "joint", "joint": "revolute" | "prismatic", "axis": (3,), "point": (3,),
  "stiffness": float | None}`` — a one-DOF joint at ``point`` (its two nodes coincide);
  ``None`` is passive (free about / along ``axis``), a float an elastic spring (N/m, N·m/rad);
- ``{"kind": "beam", "start": (3,), "end": (3,), "rotation": (3, 3), "ea": float,
  "ei_y": float, "ei_z": float, "gj": float, "elements": int}`` — an Euler–Bernoulli beam;
  ``rotation``'s columns are its local x (along the beam), y, z in the global frame;
  ``elements`` sub-elements of equal length;
- ``{"kind": "rigid", "start": (3,), "end": (3,)}`` — a rigid offset.

How each piece is modelled, and how exact it is:

- **Beams**: ``elasticBeamColumn`` with a ``Linear`` transformation whose ``vecxz`` is the local
  z, ``E = G = 1`` and ``A, J, I_y, I_z`` set to ``EA, GJ, EI_y, EI_z``, so the element
  rigidities are the given ones exactly.
- **Rigid offsets**: ``rigidLink beam`` (an exact multi-point constraint); a zero-length offset
  joins its two ends into one node.
- **Joints**: consecutive passive joints at one point are merged into one joint group (a
  universal or spherical joint), whose relative motions are the span of the joint axes —
  translations (prismatic) and rotations (revolute) separately. For each of the two parts:
  no free direction, all three directions free, or free directions along global axes →
  ``equalDOF`` on the constrained global DOFs: **exact**. An elastic joint along a global axis
  adds a ``zeroLength`` spring on that global DOF: exact too.
- **Penalty springs, where OpenSees has no exact way**: (1) a part whose free directions are
  *not* global axes (a revolute, universal or prismatic joint on an oblique axis) becomes a
  ``zeroLength`` element in a local frame (``-orient``): the joint's spring (if elastic) on
  the free local DOF, a penalty stiffness on each constrained one; (2) every third edge of a
  run of consecutive constraints becomes penalty springs on its global DOFs, because the
  ``Transformation`` handler gets chained constraints **silently wrong** (a node constrained
  by one ``equalDOF`` and retained by another, or behind a ``rigidLink``, moves wrongly;
  measured on OpenSees 3.7.1), see ``_orient_constraints``. The ``Lagrange`` handler is no
  way out: it aborts on every partial constraint (``LagrangeMP_FE ... ConstrainedDOFs size
  != Lagrange size``). A penalty ``p`` costs a modelling error (a power series in ``1/p``
  where the constraint carries load) and a rounding error ``~ ε p / k`` (``ε = 2.2e-16``,
  ``k`` the stiffness it competes with). So the compliance is computed at three penalties
  and **extrapolated to an infinite penalty** (Richardson, see
  :func:`stiffness_by_opensees`), starting from ``p`` = the model's largest stiffness and
  growing ×10 only until the extrapolation has converged. Measured (the tests): the
  Tripteron rotated so that every axis is oblique agrees with the closed form to 5e-11, a
  Gough–Stewart frame with oblique U and prismatic joints to 1e-11.

Analysis: ``Transformation`` constraints, ``RCM`` numbering, the ``UmfPack`` direct solver,
``Linear`` algorithm, ``LoadControl 1``. Each analysis is checked (return code, finite twist),
and so is ``C``: symmetric (Maxwell–Betti) and positive definite. (A reaction-based
equilibrium check does not work here: with the ``Transformation`` handler OpenSees leaves the
multi-point constraint forces out of ``nodeReaction``.) Errors are typed:
:class:`FrameModelError` for a bad description, :class:`FrameAnalysisError` when OpenSees fails
or the result does not check.
"""

from __future__ import annotations

import ctypes
import importlib.util
import pathlib
from collections.abc import Sequence
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any

import numpy as np

#: Largest deviation of a unit axis from a global axis for it to count as that axis.
GLOBAL_AXIS_TOLERANCE = 1e-12
#: Relative singular value below which joint axes count as linearly dependent.
RANK_TOLERANCE = 1e-9
#: Relative distance (to the model's size) within which two points coincide.
POINT_TOLERANCE = 1e-9
#: First penalty factor tried (multiplies the model's largest stiffness); see the module doc.
DEFAULT_PENALTY = 1.0
#: Largest relative gap between the two first-order penalty extrapolations that is accepted.
EXTRAPOLATION_TOLERANCE = 1e-7


class FrameModelError(ValueError):
    """A leg description that cannot be modelled: missing keys, bad numbers, broken chain."""


class FrameAnalysisError(RuntimeError):
    """OpenSees failed, or its result did not pass the checks (singular, unbalanced)."""


def load_opensees() -> ModuleType:
    """``openseespy.opensees``, preloading the wheel's bundled ``libblas.so.3`` if needed.

    The Linux wheel links ``libblas.so.3`` but its loader path misses the copy it bundles in
    ``openseespylinux/lib/``; loading that copy into the global namespace first fixes it.
    """
    try:
        import openseespy.opensees as ops

        return ops
    except (ImportError, RuntimeError):
        pass
    spec = importlib.util.find_spec("openseespylinux")
    if spec is None or spec.origin is None:
        raise ImportError("openseespy is not installed (pip install openseespy)")
    blas = pathlib.Path(spec.origin).parent / "lib" / "libblas.so.3"
    if not blas.is_file():
        raise ImportError(f"openseespy failed to import and has no bundled {blas}")
    ctypes.CDLL(str(blas), mode=ctypes.RTLD_GLOBAL)
    import openseespy.opensees as ops

    return ops


@dataclass
class _ZeroLength:
    """A ``zeroLength`` element: stiffness ``k[i]`` on DOF ``dofs[i]`` (1–6), in the global
    frame when ``orient`` is None, else in the local frame ``(x, yp)``. Where
    ``penalty[i]``, ``k[i]`` is a stiffness scale that the penalty factor multiplies."""

    dofs: tuple[int, ...]
    k: tuple[float, ...]
    penalty: tuple[bool, ...]
    orient: tuple[np.ndarray, np.ndarray] | None = None


@dataclass
class _Edge:
    """What joins two consecutive nodes of a leg: an exact constraint (``equalDOF`` on
    ``dofs``, or a ``rigidLink`` when ``rigid``), elements, or both."""

    dofs: tuple[int, ...] = ()
    rigid: bool = False
    springs: list[_ZeroLength] = field(default_factory=list)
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
        self.springs.append(_ZeroLength(self.dofs, ks, (True,) * len(ks)))
        self.dofs = ()


@dataclass
class _LegPlan:
    """A leg as nodes (``points[0]`` the ground, ``points[-1]`` the platform) and edges."""

    name: str
    points: list[np.ndarray]
    edges: list[_Edge]
    mps: list[tuple[int, int, _Edge]] = field(default_factory=list)
    fixes: dict[int, _Edge] = field(default_factory=dict)


def _vector(e: dict[str, Any], key: str, where: str, shape: tuple[int, ...]) -> np.ndarray:
    if key not in e:
        raise FrameModelError(f"{where}: missing key {key!r}")
    try:
        v = np.asarray(e[key], dtype=float)
    except (TypeError, ValueError) as err:
        raise FrameModelError(f"{where}.{key}: not numbers ({err})") from None
    if v.shape != shape or not np.all(np.isfinite(v)):
        raise FrameModelError(f"{where}.{key}: expected {shape} finite numbers, got {e[key]!r}")
    return v


def _positive(e: dict[str, Any], key: str, where: str) -> float:
    v = e.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)):
        raise FrameModelError(f"{where}.{key}: expected a number, got {v!r}")
    if not (np.isfinite(v) and v > 0):
        raise FrameModelError(f"{where}.{key}: must be finite and > 0, got {v!r}")
    return float(v)


def _unit_axis(e: dict[str, Any], where: str) -> np.ndarray:
    a = _vector(e, "axis", where, (3,))
    if abs(np.linalg.norm(a) - 1.0) > 1e-9:
        raise FrameModelError(f"{where}.axis: must be a unit vector, got {a.tolist()}")
    return a / np.linalg.norm(a)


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


def _joint_edge(joints: list[dict[str, Any]], p_t: float, p_r: float) -> _Edge:
    """The edge of one elastic joint, or of a group of passive joints at one point."""
    elastic = joints[0]["stiffness"] is not None
    parts = {"prismatic": [], "revolute": []}
    for j in joints:
        parts[j["joint"]].append(j["axis"])
    edge = _Edge()
    dofs: list[int] = []
    for offset, dirs, penalty in ((0, parts["prismatic"], p_t), (3, parts["revolute"], p_r)):
        exact, x, rank = _split_part(dirs)
        dofs.extend(offset + d + 1 for d in exact)
        spring = joints[0]["stiffness"] if elastic and dirs else None
        if x is None:
            if spring is not None:
                axis = int(np.argmax(np.abs(dirs[0])))
                edge.springs.append(_ZeroLength((offset + axis + 1,), (spring,), (False,)))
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
        edge.springs.append(_ZeroLength(tuple(lds), tuple(ks), tuple(flags), frame))
    edge.dofs = tuple(dofs)
    return edge


def _parse_joint(e: dict[str, Any], where: str) -> dict[str, Any]:
    kind = e.get("joint")
    if kind not in ("revolute", "prismatic"):
        raise FrameModelError(f"{where}.joint: expected 'revolute' or 'prismatic', got {kind!r}")
    k = e.get("stiffness")
    return {
        "joint": kind,
        "axis": _unit_axis(e, where),
        "point": _vector(e, "point", where, (3,)),
        "stiffness": None if k is None else _positive(e, "stiffness", where),
    }


def _parse_beam(e: dict[str, Any], where: str, tol: float) -> dict[str, Any]:
    start, end = _vector(e, "start", where, (3,)), _vector(e, "end", where, (3,))
    rot = _vector(e, "rotation", where, (3, 3))
    length = float(np.linalg.norm(end - start))
    if length <= tol:
        raise FrameModelError(f"{where}: zero-length beam")
    if np.max(np.abs(rot.T @ rot - np.eye(3))) > 1e-9 or np.linalg.det(rot) < 0:
        raise FrameModelError(f"{where}.rotation: not a rotation matrix")
    if np.max(np.abs(rot[:, 0] - (end - start) / length)) > 1e-9:
        raise FrameModelError(f"{where}.rotation: local x is not along the beam")
    n = e.get("elements")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise FrameModelError(f"{where}.elements: expected an integer >= 1, got {n!r}")
    rig = {k: _positive(e, k, where) for k in ("ea", "ei_y", "ei_z", "gj")}
    return {"start": start, "end": end, "rotation": rot, "elements": int(n), **rig}


def _model_size(legs: Sequence[dict[str, Any]], platform: np.ndarray) -> float:
    pts = [platform]
    for leg in legs:
        for e in leg.get("elements", []) if isinstance(leg, dict) else []:
            for key in ("point", "start", "end"):
                if isinstance(e, dict) and key in e:
                    pts.append(np.asarray(e[key], dtype=float).reshape(-1)[:3])
    spread = np.ptp(np.array(pts), axis=0) if len(pts) > 1 else np.zeros(3)
    return float(max(np.max(np.abs(spread)), 1.0))


def _stiffness_scales(legs: list[list[tuple[str, dict[str, Any]]]]) -> tuple[float, float]:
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


def _parse_legs(
    legs: Sequence[dict[str, Any]], tol: float
) -> list[tuple[str, list[tuple[str, dict[str, Any]]]]]:
    if not isinstance(legs, Sequence) or isinstance(legs, (str, bytes)) or not legs:
        raise FrameModelError("legs: expected a non-empty list of leg dictionaries")
    parsed = []
    for il, leg in enumerate(legs):
        if not isinstance(leg, dict) or not isinstance(leg.get("elements"), Sequence):
            raise FrameModelError(f"legs[{il}]: expected {{'name', 'elements': [...]}}")
        name = str(leg.get("name", il))
        items = []
        if not leg["elements"]:
            raise FrameModelError(f"leg {name!r}: no elements")
        for ie, e in enumerate(leg["elements"]):
            where = f"leg {name!r}.elements[{ie}]"
            kind = e.get("kind") if isinstance(e, dict) else None
            if kind == "joint":
                items.append(("joint", _parse_joint(e, where)))
            elif kind == "beam":
                items.append(("beam", _parse_beam(e, where, tol)))
            elif kind == "rigid":
                start, end = _vector(e, "start", where, (3,)), _vector(e, "end", where, (3,))
                items.append(("rigid", {"start": start, "end": end}))
            else:
                raise FrameModelError(f"{where}.kind: expected joint, beam or rigid, got {kind!r}")
        parsed.append((name, items))
    return parsed


def _plan_leg(
    name: str,
    items: list[tuple[str, dict[str, Any]]],
    platform: np.ndarray,
    tol: float,
    scales: tuple[float, float],
) -> _LegPlan:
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
        flush()
        if kind == "joint":
            points.append(current)
            edges.append(_joint_edge([e], *scales))
        elif kind == "rigid" and np.linalg.norm(e["end"] - start) > tol:
            current = e["end"]
            points.append(current)
            edges.append(_Edge(rigid=True))
        elif kind == "beam":
            current = e["end"]
            points.append(current)
            edges.append(_Edge(beam=e))
    flush()
    if np.linalg.norm(current - platform) > tol or not edges:
        raise FrameModelError(
            f"leg {name!r}: ends at {current.tolist()}, not at the platform point "
            f"{platform.tolist()}"
        )
    return _LegPlan(name, points, edges)


def _orient_constraints(plan: _LegPlan, scales: tuple[float, float]) -> None:
    """Directs the leg's exact constraints for the ``Transformation`` handler, in place.

    That handler takes one retained node per constrained node, and it gets *chains* wrong
    without a warning (a node constrained by one ``equalDOF`` and retained by another, even
    behind a ``rigidLink``, moves wrongly; measured on OpenSees 3.7.1). So no node may be both:
    in a run of consecutive constrained edges, two edges share their middle node as the
    retained one, and every third edge becomes penalty springs on the same global DOFs
    (:meth:`_Edge.to_penalty`). The platform node is shared by all legs, so it is always
    retained; a run from the ground fixes node 1's DOFs instead of constraining it (a fixed
    node may be retained). Fills ``plan.mps`` with ``(retained, constrained, edge)`` (leg node
    indices; edge ``e`` joins nodes ``e`` and ``e + 1``) and ``plan.fixes``.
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
            plan.fixes[1] = edges[0]
            e = 1
            if e < hi:
                mps.append((1, 2, edges[1]))
                e = 2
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


class _Frame:
    """Emits leg plans into the OpenSees domain, numbering nodes, materials and elements."""

    def __init__(self, ops: ModuleType, platform: np.ndarray, factor: float) -> None:
        self.ops = ops
        self.factor = factor
        self.tags = {"node": 0, "ele": 0, "transf": 0}
        self.materials: dict[float, int] = {}
        ops.wipe()
        ops.model("basic", "-ndm", 3, "-ndf", 6)
        self.platform = self.node(platform)

    def next(self, kind: str) -> int:
        self.tags[kind] += 1
        return self.tags[kind]

    def node(self, xyz: np.ndarray) -> int:
        tag = self.next("node")
        self.ops.node(tag, *map(float, xyz))
        return tag

    def material(self, k: float) -> int:
        if k not in self.materials:
            self.materials[k] = len(self.materials) + 1
            self.ops.uniaxialMaterial("Elastic", self.materials[k], k)
        return self.materials[k]

    def leg(self, plan: _LegPlan) -> None:
        ground = self.node(plan.points[0])
        self.ops.fix(ground, 1, 1, 1, 1, 1, 1)
        tags = [ground, *(self.node(p) for p in plan.points[1:-1]), self.platform]
        for i, edge in plan.fixes.items():
            flags = [1] * 6 if edge.rigid else [int(d in edge.dofs) for d in range(1, 7)]
            self.ops.fix(tags[i], *flags)
        for retained, constrained, edge in plan.mps:
            if edge.rigid:
                self.ops.rigidLink("beam", tags[retained], tags[constrained])
            else:
                self.ops.equalDOF(tags[retained], tags[constrained], *edge.dofs)
        for e, edge in enumerate(plan.edges):
            for spring in edge.springs:
                self.zero_length(tags[e], tags[e + 1], spring)
            if edge.beam is not None:
                self.beam(tags[e], tags[e + 1], edge.beam)

    def zero_length(self, i: int, j: int, s: _ZeroLength) -> None:
        mats = [self.material(k * self.factor if p else k) for k, p in zip(s.k, s.penalty)]
        args: list[Any] = ["-mat", *mats, "-dir", *s.dofs]
        if s.orient is not None:
            args += ["-orient", *map(float, s.orient[0]), *map(float, s.orient[1])]
        self.ops.element("zeroLength", self.next("ele"), i, j, *args)

    def beam(self, i: int, j: int, b: dict[str, Any]) -> None:
        transf = self.next("transf")
        self.ops.geomTransf("Linear", transf, *map(float, b["rotation"][:, 2]))
        n = b["elements"]
        inner = [self.node(b["start"] + (b["end"] - b["start"]) * s / n) for s in range(1, n)]
        ends = [i, *inner, j]
        for a, c in zip(ends[:-1], ends[1:]):
            # E = G = 1 with A, J, Iy, Iz set to the rigidities: EA, GJ, EI_y, EI_z exactly.
            self.ops.element(
                "elasticBeamColumn", self.next("ele"), a, c,
                b["ea"], 1.0, 1.0, b["gj"], b["ei_y"], b["ei_z"], transf,
            )  # fmt: skip

    def twist(self, wrench: np.ndarray, pattern: int) -> np.ndarray:
        """The platform twist under ``wrench`` (one linear static analysis), checked."""
        ops = self.ops
        ops.reset()
        ops.pattern("Plain", pattern, 1)
        ops.load(self.platform, *map(float, wrench))
        code = ops.analyze(1)
        if code != 0:
            raise FrameAnalysisError(f"OpenSees analyze returned {code} (singular frame?)")
        t = np.array(ops.nodeDisp(self.platform), dtype=float)
        if t.shape != (6,) or not np.all(np.isfinite(t)):
            raise FrameAnalysisError(f"OpenSees returned a non-finite twist {t.tolist()}")
        ops.remove("loadPattern", pattern)
        return t


def stiffness_by_opensees(
    legs: Sequence[dict[str, Any]],
    platform_point: Sequence[float],
    *,
    penalty: float = DEFAULT_PENALTY,
) -> np.ndarray:
    """The 6×6 Cartesian stiffness ``K`` of the posed mechanism at ``platform_point``.

    ``legs`` is described in the module docstring. ``K = C⁻¹`` with ``C``'s column ``i`` the
    platform twist under the unit wrench ``eᵢ`` (six OpenSees linear static analyses). When
    the model needs penalty springs, ``C`` is computed for the penalty factors ``f, 2f, 4f``
    and extrapolated to ``f → ∞`` (Richardson, in ``h = 1/f``):
    ``C∞ = (8 C(4f) − 6 C(2f) + C(f)) / 3 + O(h³)``, with ``f`` the smallest of
    ``penalty × 10ᵏ`` (``k = 0…6``) at which the two first-order estimates ``2C(2f) − C(f)``
    and ``2C(4f) − C(2f)`` agree to :data:`EXTRAPOLATION_TOLERANCE`.

    Raises :class:`FrameModelError` for a bad description, :class:`FrameAnalysisError` when
    OpenSees fails, ``C`` is not symmetric positive definite or the extrapolation does not
    converge.
    """
    platform = np.asarray(platform_point, dtype=float)
    if platform.shape != (3,) or not np.all(np.isfinite(platform)):
        raise FrameModelError(f"platform_point: expected 3 finite numbers, got {platform_point!r}")
    if not (np.isfinite(penalty) and penalty > 0):
        raise FrameModelError(f"penalty: must be finite and > 0, got {penalty!r}")
    tol = POINT_TOLERANCE * _model_size(legs, platform)
    parsed = _parse_legs(legs, tol)
    scales = _stiffness_scales([items for _, items in parsed])
    plans = [_plan_leg(name, items, platform, tol, scales) for name, items in parsed]
    for plan in plans:
        _orient_constraints(plan, scales)
    ops = load_opensees()
    if not any(any(s.penalty) for plan in plans for e in plan.edges for s in e.springs):
        return np.linalg.inv(_checked_compliance(_compliance(ops, plans, platform, 1.0)))
    return np.linalg.inv(_checked_compliance(_extrapolated(ops, plans, platform, penalty)))


def _extrapolated(
    ops: ModuleType, plans: list[_LegPlan], platform: np.ndarray, penalty: float
) -> np.ndarray:
    """``C`` extrapolated to an infinite penalty, from the smallest factor ``f`` (``penalty``,
    then ×10 up to 1e6 times it) whose two first-order estimates agree to
    :data:`EXTRAPOLATION_TOLERANCE` — small ``f`` keeps the rounding error ``~ ε f`` small."""
    gap = np.inf
    for f in penalty * 10.0 ** np.arange(7):
        c1, c2, c4 = (_compliance(ops, plans, platform, m * f) for m in (1, 2, 4))
        r1, r2 = 2 * c2 - c1, 2 * c4 - c2
        gap = float(np.max(np.abs(r2 - r1)) / np.max(np.abs(r2)))
        if gap <= EXTRAPOLATION_TOLERANCE:
            return (4 * r2 - r1) / 3
    raise FrameAnalysisError(
        f"the penalty extrapolation has not converged up to the factor {f:g} "
        f"(first-order estimates differ by {gap:.1e})"
    )


def _compliance(
    ops: ModuleType, plans: list[_LegPlan], platform: np.ndarray, factor: float
) -> np.ndarray:
    """``C`` (6×6) of the frame with penalty factor ``factor``: six analyses."""
    frame = _Frame(ops, platform, factor)
    for plan in plans:
        frame.leg(plan)
    ops.timeSeries("Constant", 1)
    ops.constraints("Transformation")
    ops.numberer("RCM")
    ops.system("UmfPack")
    ops.algorithm("Linear")
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    try:
        return np.column_stack([frame.twist(w, 10 + i) for i, w in enumerate(np.eye(6))])
    finally:
        ops.wipe()


def _checked_compliance(c: np.ndarray) -> np.ndarray:
    """``c`` if it is symmetric (Maxwell–Betti, to 1e-8) and positive definite with a
    condition number below 1e11. A mechanism's frame is singular, but the direct solver
    still returns twists of ``~ 1 / (ε k)`` along the free motion: a condition number of
    ``1e13`` and more, far beyond that of a regular pose."""
    scale = float(np.max(np.abs(c)))
    if not scale > 0 or np.max(np.abs(c - c.T)) > 1e-8 * scale:
        raise FrameAnalysisError(f"the compliance is not symmetric:\n{c}")
    eig = np.linalg.eigvalsh((c + c.T) / 2)
    if eig[0] <= 1e-11 * eig[-1]:
        raise FrameAnalysisError(f"the compliance is singular (eigenvalues {eig.tolist()})")
    return c
