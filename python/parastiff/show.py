"""Drawing a posed mechanism in 3-D (matplotlib), from the core's posed legs only.

:func:`plot_mechanism` draws what ``robot.posed_legs(point, orientation=...)`` returns — per
leg, its elements in chain order, each ``{"kind": "joint" | "beam" | "rigid", "joint":
"revolute" | "prismatic" | None, "elastic": bool, "start": (3,), "end": (3,), "axis": (3,) |
None}`` in the world frame, m — and nothing it computes itself:

* beams as thick lines, one colour per leg (the legend names the legs);
* rigid offsets as thin grey lines (zero offsets are not drawn);
* joints as markers by kind (revolute ``o``, prismatic ``s``) at the joint's end frame;
  elastic joints (actuators, compliant joints) filled red, passive ones hollow; a prismatic
  joint's travel (``start`` → ``end``) dotted;
* the platform polygon through the attachment points (the end of each leg's chain) and the
  platform point;
* with ``wrench``, the platform deflection ``robot.deflection(point, wrench)`` as an arrow and
  the deflected platform dashed, both exaggerated by ``scale`` (in the legend).

Example
-------
>>> import parastiff as ps
>>> robot = ps.Model.preset("gough-stewart")                  # doctest: +SKIP
>>> ax = robot.plot([0.0, 0.0, 1.0])                          # doctest: +SKIP
>>> ax.figure.savefig("robot.png")                            # doctest: +SKIP
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._errors import InvalidParameterError

__all__ = ["plot_mechanism"]

#: Marker of each joint kind.
JOINT_MARKERS: dict[str, str] = {"revolute": "o", "prismatic": "s"}
ELASTIC_COLOUR = "tab:red"
BEAM_WIDTH = 5.0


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


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9.0, 6.4), layout="constrained")
    FigureCanvasAgg(fig)
    return fig.add_subplot(projection="3d")


def _draw_segments(ax: Any, legs: list[dict[str, Any]]) -> None:
    rigid_label = "rigid offset"
    for i, leg in enumerate(legs):
        colour = f"C{i % 10}"
        beam_label = f"leg {leg.get('name', i)} (beams)"
        for e in leg["elements"]:
            s, t = np.asarray(e["start"], float), np.asarray(e["end"], float)
            xs, ys, zs = zip(s, t)
            if e["kind"] == "beam":
                ax.plot(
                    xs,
                    ys,
                    zs,
                    color=colour,
                    lw=BEAM_WIDTH,
                    solid_capstyle="round",
                    label=beam_label,
                )
                beam_label = "_nolegend_"
            elif e["kind"] == "rigid" and np.any(s != t):  # a zero offset draws nothing
                ax.plot(xs, ys, zs, color="0.45", lw=1.5, label=rigid_label)
                rigid_label = "_nolegend_"


def _draw_joints(ax: Any, legs: list[dict[str, Any]]) -> None:
    joints = [e for leg in legs for e in leg["elements"] if e["kind"] == "joint"]
    travel_label = "prismatic travel"
    for e in joints:
        s, t = np.asarray(e["start"], float), np.asarray(e["end"], float)
        if e.get("joint") == "prismatic" and np.linalg.norm(t - s) > 0:
            xs, ys, zs = zip(s, t)
            ax.plot(xs, ys, zs, color="0.3", lw=1.0, ls=":", label=travel_label)
            travel_label = "_nolegend_"
    for kind, marker in JOINT_MARKERS.items():
        for elastic in (True, False):
            group = [e for e in joints if e.get("joint") == kind and bool(e["elastic"]) == elastic]
            if not group:
                continue
            at = np.array([e["end"] for e in group], dtype=float)
            ax.plot(
                at[:, 0],
                at[:, 1],
                at[:, 2],
                ls="none",
                marker=marker,
                ms=8,
                mec="black",
                mfc=ELASTIC_COLOUR if elastic else "white",
                label=f"{kind} joint ({'elastic' if elastic else 'passive'})",
            )


def _ordered_polygon(pts: np.ndarray) -> np.ndarray:
    """The distinct attachment points in angular order around their centroid, closed."""
    uniq = np.unique(np.round(pts, 12), axis=0)
    if uniq.shape[0] < 3:
        return uniq
    c = uniq.mean(axis=0)
    # In-plane axes: the two principal directions of the points (a polygon's plane).
    _, _, vt = np.linalg.svd(uniq - c)
    ang = np.arctan2((uniq - c) @ vt[1], (uniq - c) @ vt[0])
    ring = uniq[np.argsort(ang)]
    return np.vstack([ring, ring[:1]])


def _draw_platform(ax: Any, attach: np.ndarray, **style: Any) -> np.ndarray:
    ring = _ordered_polygon(attach)
    if ring.shape[0] >= 2:
        ax.plot(ring[:, 0], ring[:, 1], ring[:, 2], **{"color": "black", "lw": 2.0, **style})
    return ring


def _deflection(robot: Any, point: np.ndarray, wrench: np.ndarray, kw: dict[str, Any]) -> Any:
    t = np.asarray(robot.deflection(point, wrench, **kw), dtype=float).reshape(6)
    return t[:3], t[3:]


def _extent(legs: list[dict[str, Any]], point: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    pts = [point] + [
        np.asarray(e[k], float) for leg in legs for e in leg["elements"] for k in ("start", "end")
    ]
    a = np.array(pts)
    return a.min(axis=0), a.max(axis=0)


def _draw_deflection(
    ax: Any,
    robot: Any,
    point: np.ndarray,
    ring: np.ndarray,
    wrench: np.ndarray,
    scale: float | None,
    size: float,
    kw: dict[str, Any],
) -> np.ndarray:
    """Draws the exaggerated deflection; returns the points it drew (for the limits)."""
    d, theta = _deflection(robot, point, wrench, kw)
    norm = float(np.linalg.norm(d))
    if scale is None:
        scale = 0.2 * size / norm if norm > 0 else 1.0
    label = f"platform deflection ×{scale:.3g} (|d| = {norm * 1e3:.4g} mm)"
    ax.quiver(*point, *(scale * d), color=ELASTIC_COLOUR, lw=2.0, label=label)
    # The attachment points under the small rigid motion (d, θ), in the platform ring's order.
    moved = ring + scale * (d + np.cross(theta, ring - point))
    if ring.shape[0] < 2:  # a point platform: the arrow says it all
        return np.vstack([moved, point + scale * d])
    ax.plot(
        moved[:, 0],
        moved[:, 1],
        moved[:, 2],
        color=ELASTIC_COLOUR,
        lw=1.5,
        ls="--",
        label=f"deflected platform ×{scale:.3g}",
    )
    return np.vstack([moved, point + scale * d])


def plot_mechanism(
    robot: Any,
    point: Any,
    orientation: Any = None,
    ax: Any = None,
    wrench: Any = None,
    scale: float | None = None,
    *,
    method: str = "vjm",
    solver: str | None = None,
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
    """
    if not hasattr(robot, "posed_legs"):
        raise _invalid("robot", type(robot).__name__, "has no posed_legs(): cannot be drawn")
    p = _vector(point, 3, "point")
    okw = {} if orientation is None else {"orientation": orientation}
    legs = list(robot.posed_legs(p, **okw))
    if not legs:
        raise _invalid("robot", type(robot).__name__, "posed_legs() returned no leg")
    w = None if wrench is None else _vector(wrench, 6, "wrench")
    if scale is not None and not (np.isfinite(scale) and scale > 0):
        raise _invalid("scale", scale, "must be finite and > 0")
    ax = _axes(ax)
    _draw_segments(ax, legs)
    _draw_joints(ax, legs)
    attach = np.array([leg["elements"][-1]["end"] for leg in legs], dtype=float)
    ring = _draw_platform(ax, attach, label="platform")
    ax.plot(
        [p[0]], [p[1]], [p[2]], ls="none", marker="X", ms=10, color="black", label="platform point"
    )
    lo, hi = _extent(legs, p)
    size = float(np.max(hi - lo)) or 1.0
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
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small")
    return ax
