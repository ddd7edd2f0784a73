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
  ``zeroLength`` element in a local frame (``-orient``): the joint's spring (if elastic) on the
  free local DOF, a penalty stiffness on each constrained one; (2) every third edge of a run of
  consecutive constraints becomes penalty springs on its global DOFs, because the
  ``Transformation`` handler gets chained constraints **silently wrong** (a node constrained by
  one ``equalDOF`` and retained by another, or behind a ``rigidLink``, moves wrongly; measured
  on OpenSees 3.7.1), see ``fea.frame_plan.orient_constraints``. The ``Lagrange`` handler is no
  way out: it aborts on every partial constraint (``LagrangeMP_FE ... ConstrainedDOFs size !=
  Lagrange size``). A penalty ``p`` costs a modelling error (a power series in ``1/p`` where the
  constraint carries load) and a rounding error ``~ ε p / k`` (``ε = 2.2e-16``, ``k`` the
  stiffness it competes with). So the compliance is computed at three penalties and
  **extrapolated to an infinite penalty** (Richardson, see :func:`stiffness_by_opensees`),
  starting from ``p`` = the model's largest stiffness and growing ×10 only until the
  extrapolation has converged. Measured (the tests): the Tripteron rotated so that every axis is
  oblique agrees with parastiff's Tripteron to 6e-11, the Tripteron seen from an offset point
  (its last revolutes as penalty springs behind rigid offsets) to 7e-10, a Gough–Stewart frame
  with oblique U and prismatic joints with the closed form to 5e-13; exact paths to 1e-12.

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
from types import ModuleType
from typing import Any

import numpy as np

from .frame_plan import LegPlan, ZeroLength, orient_constraints, plan_leg, stiffness_scales
from .leg_layout import POINT_TOLERANCE, FrameModelError, model_size, parse_legs

__all__ = ["FrameAnalysisError", "FrameModelError", "load_opensees", "stiffness_by_opensees"]


class FrameAnalysisError(RuntimeError):
    """OpenSees failed, or its result did not pass the checks (singular, unbalanced)."""


#: First penalty factor tried (multiplies the model's largest stiffness); see the module doc.
DEFAULT_PENALTY = 1.0
#: Largest relative gap between the two first-order penalty extrapolations that is accepted.
EXTRAPOLATION_TOLERANCE = 1e-7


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

    def leg(self, plan: LegPlan) -> None:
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

    def zero_length(self, i: int, j: int, s: ZeroLength) -> None:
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
    tol = POINT_TOLERANCE * model_size(legs, platform)
    parsed = parse_legs(legs, tol)
    scales = stiffness_scales([items for _, items in parsed])
    plans = [plan_leg(name, items, platform, tol, scales) for name, items in parsed]
    for plan in plans:
        orient_constraints(plan, scales)
    ops = load_opensees()
    if not any(any(s.penalty) for plan in plans for e in plan.edges for s in e.springs):
        return np.linalg.inv(_checked_compliance(_compliance(ops, plans, platform, 1.0)))
    return np.linalg.inv(_checked_compliance(_extrapolated(ops, plans, platform, penalty)))


def _extrapolated(
    ops: ModuleType, plans: list[LegPlan], platform: np.ndarray, penalty: float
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
    ops: ModuleType, plans: list[LegPlan], platform: np.ndarray, factor: float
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
