"""Drawing a posed mechanism in 3-D (matplotlib), from the core's posed legs only.

:func:`plot_mechanism` draws what ``robot.posed_legs(point, orientation=...)`` returns — per
leg, its ``"attachment"`` point and its elements in chain order, each ``{"kind": "joint" |
"beam" | "rigid", "joint": "revolute" | "prismatic" | None, "elastic": bool, "start": (3,),
"end": (3,), "axis": (3,) | None}`` in the world frame, m, a joint with its ``"joint_type"``
(``"revolute"``, ``"prismatic"``, ``"universal"``, ``"spherical"``: the joint of the model
file it is a DOF of) and ``"joint_index"``, a rigid element with its ``"role"`` (``"travel"``,
``"offset"``, ``"platform"``) — and nothing it computes itself:

* beams as thick lines, one colour per leg (the legend names the legs);
* each joint once, by its type: revolute ``o``, prismatic ``s``, universal ``D``, spherical
  ``H``; elastic joints (actuators, compliant joints) filled red, passive ones hollow; the
  axes of revolute and universal joints as short black segments;
* a prismatic joint's travel (its displacement, the rigid element after it) dashed in the
  leg's colour; other non-zero rigid offsets thin grey;
* the platform: the polygon through the legs' attachment points (in angular order), lightly
  filled, and thin lines from the attachment points to the platform point;
* with ``wrench``, the platform deflection ``robot.deflection(point, wrench)`` as an arrow and
  the deflected platform (the attachment points moved by the small rigid motion) dashed, both
  exaggerated by ``scale`` (in the legend);
* ``view``: a named view of :data:`VIEWS` or ``(azimuth, elevation)`` in degrees.

Legs without the keys above (a third-party ``posed_legs``) draw with the platform at each
leg's last element end, every joint as its 1-DOF kind and every rigid element as an offset.

Example
-------
>>> import parastiff as ps
>>> robot = ps.Model.preset("gough-stewart")                  # doctest: +SKIP
>>> ax = robot.plot([0.0, 0.0, 0.8], view="iso")              # doctest: +SKIP
>>> ax.figure.savefig("robot.png")                            # doctest: +SKIP
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from ._errors import InvalidParameterError

if TYPE_CHECKING:
    from ._parastiff import Mechanism

__all__ = ["JOINT_MARKERS", "VIEWS", "plot_mechanism", "view_angles"]

#: Marker of each joint type.
JOINT_MARKERS: dict[str, str] = {
    "revolute": "o",
    "prismatic": "s",
    "universal": "D",
    "spherical": "H",
}
#: Named views: ``(azimuth, elevation)`` in degrees (matplotlib's ``view_init``); ``top``,
#: ``front`` (from −y) and ``side`` (from +x) are drawn in orthographic projection.
VIEWS: dict[str, tuple[float, float]] = {
    "iso": (-45.0, math.degrees(math.atan(1 / math.sqrt(2)))),
    "top": (-90.0, 90.0),
    "front": (-90.0, 0.0),
    "side": (0.0, 0.0),
}
#: The named views drawn in orthographic projection (the axis-aligned ones).
ORTHOGRAPHIC = ("top", "front", "side")
ELASTIC_COLOUR = "tab:red"
BEAM_WIDTH = 5.0
#: Half-length of a drawn joint axis, as a fraction of the drawing's size.
AXIS_TICK = 0.04


def _invalid(name: str, value: Any, reason: str) -> InvalidParameterError:
    return InvalidParameterError(
        f"invalid parameter {name} = {value!r}: {reason}", name=name, value=value, reason=reason
    )


def _vector(v: Any, n: int, name: str) -> np.ndarray:
    try:
        a = np.asarray(v, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise _invalid(name, v, f"must be {n} finite numbers") from None
    if a.shape != (n,) or not np.all(np.isfinite(a)):
        raise _invalid(name, np.asarray(v).tolist(), f"must be {n} finite numbers")
    return a


def view_angles(view: Any) -> tuple[float, float]:
    """``(azimuth, elevation)`` in degrees of ``view``: a name of :data:`VIEWS`, the text
    ``"AZ,EL"`` or a pair; the azimuth finite, the elevation in [−90, 90]."""
    reason = f"must be one of {', '.join(VIEWS)} or AZIMUTH,ELEVATION in degrees"
    if isinstance(view, str):
        if view.strip().lower() in VIEWS:
            return VIEWS[view.strip().lower()]
        try:
            view = [float(t) for t in view.split(",")]
        except ValueError:
            raise _invalid("view", view, reason) from None
    try:
        az, el = (float(v) for v in view)
    except (TypeError, ValueError):
        raise _invalid("view", view, reason) from None
    if not (math.isfinite(az) and math.isfinite(el) and -90.0 <= el <= 90.0):
        raise _invalid("view", [az, el], "the azimuth must be finite, the elevation in [-90, 90]")
    return az, el


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9.0, 6.4), layout="constrained")
    FigureCanvasAgg(fig)
    return fig.add_subplot(projection="3d")


class _Labels:
    """Each legend label once: the first artist drawn with it keeps it."""

    def __init__(self) -> None:
        self.seen: set[str] = set()

    def __call__(self, label: str) -> str:
        if label in self.seen:
            return "_nolegend_"
        self.seen.add(label)
        return label


def _line(ax: Any, s: Any, t: Any, **style: Any) -> None:
    xs, ys, zs = zip(np.asarray(s, float), np.asarray(t, float))
    ax.plot(xs, ys, zs, **style)


def _draw_segments(ax: Any, legs: list[dict[str, Any]], label: _Labels) -> None:
    for i, leg in enumerate(legs):
        colour = f"C{i % 10}"
        for e in leg["elements"]:
            s, t = np.asarray(e["start"], float), np.asarray(e["end"], float)
            role = e.get("role", "offset")
            if e["kind"] == "beam":
                lab = label(f"leg {leg.get('name', i)} (beams)")
                _line(ax, s, t, color=colour, lw=BEAM_WIDTH, solid_capstyle="round", label=lab)
            elif e["kind"] != "rigid" or not np.any(s != t):  # zero offsets draw nothing
                continue
            elif role == "travel":
                _line(ax, s, t, color=colour, lw=2.5, ls="--", label=label("prismatic travel"))
            elif role == "platform":
                lab = label("platform body (attachment → platform point)")
                _line(ax, s, t, color="black", lw=0.8, label=lab)
            else:
                _line(ax, s, t, color="0.45", lw=1.5, label=label("rigid offset"))


def _joints(legs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One entry per joint of the model: its type, elasticity, point and DOF axes."""
    out: list[dict[str, Any]] = []
    for leg in legs:
        key = None
        for n, e in enumerate(e for e in leg["elements"] if e["kind"] == "joint"):
            index = e.get("joint_index", n)
            axis = None if e.get("axis") is None else np.asarray(e["axis"], float)
            if index != key:
                key = index
                out.append(
                    {
                        "type": e.get("joint_type") or e["joint"],
                        "elastic": bool(e["elastic"]),
                        "point": np.asarray(e["start"], float),
                        "axes": [],
                    }
                )
            out[-1]["elastic"] |= bool(e["elastic"])
            if axis is not None:
                out[-1]["axes"].append(axis)
    return out


def _draw_joints(ax: Any, legs: list[dict[str, Any]], size: float, label: _Labels) -> None:
    joints = _joints(legs)
    for j in joints:
        if j["type"] in ("revolute", "universal"):
            for a in j["axes"]:
                h = AXIS_TICK * size * a
                lab = label("joint axes (revolute, universal)")
                _line(ax, j["point"] - h, j["point"] + h, color="black", lw=1.2, label=lab)
    kinds = list(JOINT_MARKERS) + sorted({j["type"] for j in joints} - set(JOINT_MARKERS))
    for kind in kinds:
        for elastic in (True, False):
            group = [j for j in joints if j["type"] == kind and j["elastic"] == elastic]
            if not group:
                continue
            at = np.array([j["point"] for j in group])
            what = "elastic: actuator or compliant" if elastic else "passive"
            ax.plot(
                at[:, 0],
                at[:, 1],
                at[:, 2],
                ls="none",
                marker=JOINT_MARKERS.get(kind, "P"),
                ms=8,
                mec="black",
                mfc=ELASTIC_COLOUR if elastic else "white",
                label=f"{kind} joint ({what})",
            )


def _attachments(legs: list[dict[str, Any]]) -> np.ndarray:
    return np.array(
        [np.asarray(leg.get("attachment", leg["elements"][-1]["end"]), float) for leg in legs]
    )


def _ordered_polygon(pts: np.ndarray, size: float) -> np.ndarray:
    """The distinct points (unchanged) in angular order around their centroid, closed."""
    distinct: list[np.ndarray] = []
    for q in pts:
        if all(np.max(np.abs(q - d)) > 1e-12 * size for d in distinct):
            distinct.append(q)
    uniq = np.array(distinct)
    if uniq.shape[0] < 3:
        return uniq
    c = uniq.mean(axis=0)
    # In-plane axes: the two principal directions of the points (a polygon's plane).
    _, _, vt = np.linalg.svd(uniq - c)
    ang = np.arctan2((uniq - c) @ vt[1], (uniq - c) @ vt[0])
    ring = uniq[np.argsort(ang)]
    return np.vstack([ring, ring[:1]])


def _draw_platform(ax: Any, ring: np.ndarray) -> None:
    if ring.shape[0] < 2:
        return  # a point platform: the platform point marker says it all
    ax.plot(ring[:, 0], ring[:, 1], ring[:, 2], color="black", lw=2.0, label="platform")
    if ring.shape[0] >= 4:
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection

        ax.add_collection3d(
            Poly3DCollection([ring[:-1]], facecolor="0.5", alpha=0.2, edgecolor="none")
        )


def _extent(legs: list[dict[str, Any]], point: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    pts = [point] + [
        np.asarray(e[k], float) for leg in legs for e in leg["elements"] for k in ("start", "end")
    ]
    a = np.array(pts)
    return a.min(axis=0), a.max(axis=0)


#: The largest exaggerated deflection :func:`plot_mechanism` draws, in units of the
#: mechanism's size (the default scale draws 0.2).
MAX_DRAWN_DEFLECTION = 1e3


def _draw_deflection(
    ax: Any,
    robot: Mechanism,
    point: np.ndarray,
    ring: np.ndarray,
    wrench: np.ndarray,
    scale: float | None,
    size: float,
    kw: dict[str, Any],
) -> np.ndarray:
    """Draws the exaggerated deflection; returns the points it drew (for the limits)."""
    t = np.asarray(robot.deflection(point, wrench, **kw), dtype=float).reshape(6)
    d, theta = t[:3], t[3:]
    norm = float(np.linalg.norm(d))
    if scale is None:
        scale = 0.2 * size / norm if norm > 0 else 1.0
    # The exaggerated motion of the platform ring, in units of the mechanism's size: past
    # MAX_DRAWN_DEFLECTION the figure shows nothing but the arrow (and past the float range
    # matplotlib's projection fails with "Singular matrix").
    reach = max(norm, float(np.linalg.norm(theta)) * size)
    drawn = scale * reach / size
    if not drawn <= MAX_DRAWN_DEFLECTION:
        raise _invalid(
            "scale",
            scale,
            f"draws the deflection {drawn:.3g} times the mechanism's size; at most "
            f"{MAX_DRAWN_DEFLECTION:g} (omit --scale for 20 %)",
        )
    label = f"platform deflection ×{scale:.3g} (|d| = {norm * 1e3:.4g} mm)"
    ax.quiver(*point, *(scale * d), color=ELASTIC_COLOUR, lw=2.0, label=label)
    tip = point + scale * d
    if ring.shape[0] < 2:  # a point platform: the arrow says it all
        return tip[None]
    # The attachment points under the small rigid motion (d, θ), in the platform ring's order.
    moved = ring + scale * (d + np.cross(theta, ring - point))
    ax.plot(
        moved[:, 0],
        moved[:, 1],
        moved[:, 2],
        color=ELASTIC_COLOUR,
        lw=1.5,
        ls="--",
        label=f"deflected platform ×{scale:.3g}",
    )
    return np.vstack([moved, tip])


def plot_mechanism(
    robot: Mechanism,
    point: Any,
    orientation: Any = None,
    ax: Any = None,
    wrench: Any = None,
    scale: float | None = None,
    *,
    method: str = "vjm",
    solver: str | None = None,
    view: Any = None,
) -> Any:
    """Draws ``robot`` posed at ``point`` (m); returns the matplotlib 3-D ``Axes``.

    Parameters
    ----------
    robot
        Anything with ``posed_legs(point, orientation=...)`` (``ps.Model``, ``ps.Tripteron``);
        with ``wrench``, also ``deflection``.
    point : (3,)
        Platform point, m.
    orientation : (3, 3) or scipy Rotation, optional
        Platform orientation (models); ``None`` is the robot's default.
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        Draw into these axes (default: a new figure, no pyplot state).
    wrench : (6,), optional
        ``[fx, fy, fz, mx, my, mz]`` (N, N·m): draw the platform's deflection under it.
    scale : float, optional
        Exaggeration of the deflection (default: the arrow is 20 % of the drawing's size).
    method, solver
        How the deflection is computed (as in ``robot.deflection``).
    view : str or (float, float), optional
        A name of :data:`VIEWS` (``"top"``, ``"front"``, ``"side"``, ``"iso"``) or
        ``(azimuth, elevation)`` in degrees (default: matplotlib's).
    """
    if not hasattr(robot, "posed_legs"):
        raise _invalid("robot", type(robot).__name__, "has no posed_legs(): cannot be drawn")
    p = _vector(point, 3, "point")
    okw = {} if orientation is None else {"orientation": orientation}
    w = None if wrench is None else _vector(wrench, 6, "wrench")
    if scale is not None and not (np.isfinite(scale) and scale > 0):
        raise _invalid("scale", scale, "must be finite and > 0")
    angles = None if view is None else view_angles(view)
    legs = list(robot.posed_legs(p, **okw))
    if not legs:
        raise _invalid("robot", type(robot).__name__, "posed_legs() returned no leg")
    ax = _axes(ax)
    lo, hi = _extent(legs, p)
    size = float(np.max(hi - lo)) or 1.0
    label = _Labels()
    _draw_segments(ax, legs, label)
    _draw_joints(ax, legs, size, label)
    ring = _ordered_polygon(_attachments(legs), size)
    _draw_platform(ax, ring)
    ax.plot(
        [p[0]], [p[1]], [p[2]], ls="none", marker="X", ms=10, color="black", label="platform point"
    )
    if w is not None:
        kw: dict[str, Any] = {"method": method, **okw}
        if solver is not None:
            kw["solver"] = solver
        drawn = _draw_deflection(ax, robot, p, ring, w, scale, size, kw)
        lo, hi = np.minimum(lo, drawn.min(axis=0)), np.maximum(hi, drawn.max(axis=0))
    pad = 0.05 * size
    for setter, a, b in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), lo - pad, hi + pad):
        setter(a, b)
    ax.set_box_aspect(tuple(np.maximum(hi - lo + 2 * pad, 1e-3 * size)))
    if angles is not None:
        ax.view_init(elev=angles[1], azim=angles[0])
        if isinstance(view, str) and view.strip().lower() in ORTHOGRAPHIC:
            ax.set_proj_type("ortho")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small")
    return ax
