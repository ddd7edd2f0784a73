"""The paper's qualitative claims (§VI), measured on computed maps; the Tripteron's geometry.

* :func:`leg_distances` — the distance of points from each leg's actuator line.
* :func:`paper_claims` — claim 1 (the deflection under a force along axis j depends only on
  the distance from leg j's actuator line), claim 2 (the worst-case point is the one farthest
  from the Y and Z actuator lines) and the remark on three points of equal worst case.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._parastiff import Tripteron
from ..map_result import DeflectionMap
from ..methods import method_kwargs
from ..pose_status import FLAGS, pose_flags
from ..tripteron import LEGS

__all__ = ["leg_distances", "paper_claims"]


def leg_distances(points: Any) -> np.ndarray:
    """Distance (m) of each point from each leg's actuator line, shape ``(N, 3)``, legs X, Y, Z.

    Actuator lines of the Tripteron (``docs/conventions.md``, "The legs"): X: ``y = 1, z = 0``;
    Y: ``x = 0, z = 1``; Z: ``x = 0, y = 0``.
    """
    p = np.atleast_2d(np.asarray(points, dtype=float))
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    return np.stack([np.hypot(y - 1.0, z), np.hypot(x, z - 1.0), np.hypot(x, y)], axis=1)


def _ranks(a: np.ndarray) -> np.ndarray:
    order = np.argsort(a, kind="stable")
    r = np.empty(a.size)
    r[order] = np.arange(a.size, dtype=float)
    # average ranks over ties
    _, inv, cnt = np.unique(a, return_inverse=True, return_counts=True)
    sums = np.bincount(inv, weights=r)
    return (sums / cnt)[inv]


def _distance_dependence(defl: np.ndarray, dist: np.ndarray) -> dict[str, Any]:
    """How much of the variation of ``defl`` a function of ``dist`` alone explains."""
    key = np.round(dist, 9)
    _, inv, cnt = np.unique(key, return_inverse=True, return_counts=True)
    means = np.bincount(inv, weights=defl) / cnt
    resid = defl - means[inv]
    ss_tot = float(np.sum((defl - defl.mean()) ** 2))
    eta2 = 1.0 - float(np.sum(resid**2)) / ss_tot if ss_tot > 0 else 1.0
    spread = np.zeros(cnt.size)
    np.maximum.at(spread, inv, np.abs(resid))
    rd, rv = _ranks(dist), _ranks(defl)
    rho = float(np.corrcoef(rd, rv)[0, 1]) if rd.std() > 0 and rv.std() > 0 else float("nan")
    return {
        "variance_explained_by_distance": eta2,
        "spearman_rho": rho,
        "distance_groups": int(cnt.size),
        "max_abs_deviation_within_equal_distance_m": float(spread.max()),
        "mean_deflection_m": float(defl.mean()),
    }


def paper_claims(
    robot: Tripteron,
    maps: dict[str, DeflectionMap],
    *,
    method: str | None = None,
    threshold: float = 0.9,
    gap_tolerance: float = 1e-3,
) -> dict[str, Any]:
    """Checks the paper's §VI claims on measured maps.

    ``maps`` holds ``"fx"``, ``"fy"``, ``"fz"`` (1000 N along +X, +Y, +Z) and ``"worst"``
    maps of the same points. Returns a JSON-friendly dict:

    * ``claim1`` — "for a force along axis j the deflection depends only on the distance from
      leg j's actuator line": per axis, the share of the deflection's variance explained by
      that distance (the correlation ratio η² over groups of equal distance), the Spearman
      rank correlation with the distance and the largest deviation among points of equal
      distance. It ``holds`` if η² ≥ ``threshold`` for every axis.
    * ``claim2`` — "the worst-case point is the one farthest from the Y and Z actuator lines":
      the arg-max of the worst-case map against the regular point(s) maximising
      ``r_Y² + r_Z²``. ``exact`` if the arg-max is such a point; it ``holds`` if it is exact
      or the deflection there is within ``gap_tolerance`` (relative) of the maximum (the
      farthest point of the cube, (1, 1, 0), is on leg X's actuator line, hence singular, so
      on the boundary grid the maximum sits next to it).
    * ``equal_points`` — the remark that (1,0,0), (1,0,1) and (1,1,1) (each 1 m from two
      actuator lines and √2 m from the third) have equal worst-case deflection, evaluated
      through ``robot.max_deflection`` when the points are regular.
    """
    out: dict[str, Any] = {}
    per_axis = {}
    for j, key in enumerate(("fx", "fy", "fz")):
        m = maps[key]
        v = m.valid
        dist = leg_distances(m.points[v])[:, j]
        res = _distance_dependence(m.deflection[v], dist)
        imax = int(np.argmax(m.deflection[v]))
        res["max_at"] = [float(c) for c in m.points[v][imax]]
        res["distance_at_max_m"] = float(dist[imax])
        res["largest_distance_m"] = float(dist.max())
        res["leg"] = LEGS[j]
        res["holds"] = bool(res["variance_explained_by_distance"] >= threshold)
        per_axis[key] = res
    out["claim1"] = {
        "statement": (
            "for a force along axis j the deflection depends only on the distance "
            "from leg j's actuator line"
        ),
        "threshold_variance_explained": threshold,
        "per_axis": per_axis,
        "holds": all(r["holds"] for r in per_axis.values()),
    }

    w = maps["worst"]
    v = w.valid
    pv = w.points[v]
    d = leg_distances(pv)
    score = d[:, 1] ** 2 + d[:, 2] ** 2
    far = np.flatnonzero(score >= score.max() - 1e-9)
    imax = int(np.argmax(w.deflection[v]))
    worst_max = float(w.deflection[v][imax])
    far_defl = w.deflection[v][far]
    best_far = far[int(np.argmax(far_defl))]
    rank = int(np.count_nonzero(score > score[imax] + 1e-12))
    far_max = float(w.deflection[v][best_far])
    gap = (worst_max - far_max) / worst_max
    exact = bool(imax in set(far.tolist()) or gap <= 1e-12)
    out["claim2"] = {
        "statement": "the worst-case point is the one farthest from the Y and Z actuator lines",
        "worst_point": [float(c) for c in pv[imax]],
        "worst_deflection_m": worst_max,
        "worst_point_distances_m": {
            "X": float(d[imax, 0]),
            "Y": float(d[imax, 1]),
            "Z": float(d[imax, 2]),
        },
        "farthest_points": [[float(c) for c in pv[i]] for i in far],
        "farthest_point_deflection_m": far_max,
        "points_farther_than_worst_point": rank,
        "distance_worst_to_farthest_m": float(np.min(np.linalg.norm(pv[far] - pv[imax], axis=1))),
        "relative_gap": gap,
        "gap_tolerance": gap_tolerance,
        "exact": exact,
        "holds": bool(exact or gap <= gap_tolerance),
    }

    pts = np.array([[1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [1.0, 1.0, 1.0]])
    codes = pose_flags(robot, pts)
    eq: dict[str, Any] = {
        "statement": "(1,0,0), (1,0,1) and (1,1,1) have equal worst-case deflection",
        "points": pts.tolist(),
        "flags": [FLAGS[c] for c in codes],
        "distances_m": leg_distances(pts).tolist(),
    }
    if np.all(codes == 0):
        force = float(w.force if w.force is not None else 1000.0)
        kw = method_kwargs(method or w.method, w.solver)
        vals = np.asarray(robot.max_deflection(pts, force=force, **kw), dtype=float).reshape(-1)
        spread = float((vals.max() - vals.min()) / vals.max())
        eq.update(
            deflection_m=vals.tolist(),
            relative_spread=spread,
            holds=bool(spread <= 1e-9),
        )
    else:
        eq.update(deflection_m=None, relative_spread=None, holds=None)
    out["equal_points"] = eq
    return out
