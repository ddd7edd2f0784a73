"""Deflection maps over a workspace grid, computed through the batched API.

A deflection map is the platform's small displacement (twist) under one load at every
point of a grid, with a per-point flag telling regular (``"ok"``) poses from the ones where
a leg folds (``"singular"``) or cannot reach (``"unreachable"``, SPEC §4). Flagged points
carry NaN values: they are never computed silently and are left out of colour scales.

Example
-------
>>> import parastiff as ps
>>> robot = ps.Tripteron()
>>> m = ps.deflection_map(robot, ps.grid(5), [0.0, 0.0, 1000.0, 0.0, 0.0, 0.0])
>>> m.deflection.shape, int(m.valid.sum())
((125,), 111)
>>> w = ps.worst_case_map(robot, ps.paper_grid(), force=1000.0, method="msa")
>>> fig = w.plot()                      # matplotlib Figure (3-D scatter, mm)

Units are SI: points and translations in m, rotations in rad, forces in N, moments in N·m;
twists ``[dx, dy, dz, rx, ry, rz]`` and wrenches ``[fx, fy, fz, mx, my, mz]`` are in the
global frame, at the platform point.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "FLAGS",
    "LEG_NAMES",
    "METHODS",
    "SOLVERS",
    "DeflectionMap",
    "Grid",
    "deflection_map",
    "grid",
    "leg_distances",
    "paper_claims",
    "paper_grid",
    "pose_flags",
    "worst_case_map",
]

#: Per-point flags, in the order of the integer codes returned by :func:`pose_flags`.
FLAGS: tuple[str, str, str] = ("ok", "singular", "unreachable")
#: Legs in the order of :func:`leg_distances` (and of the core's checks).
LEG_NAMES: tuple[str, str, str] = ("X", "Y", "Z")
#: The stable CSV header of every map file.
CSV_HEADER = "x,y,z,dx,dy,dz,deflection,flag"

#: Stiffness models accepted by the maps (as ``Tripteron.stiffness``'s ``method``).
METHODS: tuple[str, ...] = ("vjm", "msa", "vjm-fd", "msa-dense", "msa-sparse", "msa-chain")
#: MSA linear solvers (``solver`` argument; VJM takes none).
SOLVERS: tuple[str, ...] = ("dense", "sparse", "chain")

ProgressFn = Callable[[int], None]


# --------------------------------------------------------------------------------------
# Grids
# --------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Grid:
    """A rectilinear grid of platform points (m).

    Points are ordered ``x`` slowest, ``z`` fastest (as the core's ``workspace::grid``),
    so a per-point array of length ``N`` reshapes to ``shape = (nx, ny, nz)``.

    Attributes
    ----------
    x, y, z : ndarray
        The 1-D coordinates along each axis, m.
    """

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray

    def __post_init__(self) -> None:
        for name in ("x", "y", "z"):
            a = np.asarray(getattr(self, name), dtype=float).reshape(-1)
            if a.size == 0 or not np.all(np.isfinite(a)):
                raise ValueError(f"grid axis {name} must be a non-empty array of finite numbers")
            object.__setattr__(self, name, a)

    @classmethod
    def cube(
        cls,
        n: int | Sequence[int] = 21,
        lo: float | Sequence[float] = 0.0,
        hi: float | Sequence[float] = 1.0,
    ) -> Grid:
        """``n`` points per axis (or ``(nx, ny, nz)``) from ``lo`` to ``hi`` inclusive.

        ``lo`` and ``hi`` are scalars (the same for every axis) or 3 values, m.
        """
        ns = _three(n, "n", int)
        los = _three(lo, "lo", float)
        his = _three(hi, "hi", float)
        axes = []
        for k, (nk, a, b) in enumerate(zip(ns, los, his)):
            if nk < 1:
                raise ValueError(f"grid needs at least 1 point per axis, got {nk} along {'xyz'[k]}")
            if not (math.isfinite(a) and math.isfinite(b)) or b < a:
                raise ValueError(
                    f"grid range along {'xyz'[k]} must be finite with lo <= hi, got {a}..{b}"
                )
            axes.append(np.linspace(a, b, nk) if nk > 1 else np.array([a]))
        return cls(*axes)

    @classmethod
    def paper(cls) -> Grid:
        """The authors' interior grid: 0.1 … 0.9 m, 9 points per axis (729 points)."""
        return cls.cube(9, 0.1, 0.9)

    @property
    def shape(self) -> tuple[int, int, int]:
        """``(nx, ny, nz)``."""
        return (self.x.size, self.y.size, self.z.size)

    @property
    def size(self) -> int:
        """Number of points ``N = nx·ny·nz``."""
        return self.x.size * self.y.size * self.z.size

    @property
    def points(self) -> np.ndarray:
        """All points, shape ``(N, 3)``, m; ``x`` slowest, ``z`` fastest."""
        gx, gy, gz = np.meshgrid(self.x, self.y, self.z, indexing="ij")
        return np.stack([gx.ravel(), gy.ravel(), gz.ravel()], axis=1)

    def describe(self) -> dict[str, Any]:
        """JSON-friendly description (shape, ranges and steps)."""
        out: dict[str, Any] = {"shape": list(self.shape), "points": self.size}
        for name in ("x", "y", "z"):
            a = getattr(self, name)
            out[name] = {"min": float(a.min()), "max": float(a.max()), "n": int(a.size)}
        return out

    def __repr__(self) -> str:
        parts = ", ".join(
            f"{n}=[{getattr(self, n).min():g}..{getattr(self, n).max():g}]×{getattr(self, n).size}"
            for n in ("x", "y", "z")
        )
        return f"Grid({parts})"


def grid(
    n: int | Sequence[int] = 21,
    lo: float | Sequence[float] = 0.0,
    hi: float | Sequence[float] = 1.0,
) -> Grid:
    """The grid of ``n`` points per axis over ``[lo, hi]`` (m), boundary included.

    The default is the paper's workspace, the 1 m cube, at 21 points per axis (9261 points).
    See :meth:`Grid.cube`.
    """
    return Grid.cube(n, lo, hi)


def paper_grid() -> Grid:
    """The authors' interior grid 0.1 … 0.9 m with 9 points per axis (see :meth:`Grid.paper`)."""
    return Grid.paper()


def _three(v: Any, name: str, kind: type) -> tuple[Any, Any, Any]:
    if np.ndim(v) == 0:
        return (kind(v),) * 3  # type: ignore[return-value]
    vals = [kind(a) for a in v]
    if len(vals) != 3:
        raise ValueError(f"{name} must be a scalar or 3 values, got {len(vals)}")
    return (vals[0], vals[1], vals[2])


def _as_points(where: Grid | Any) -> tuple[np.ndarray, Grid | None]:
    if isinstance(where, Grid):
        return where.points, where
    p = np.asarray(where, dtype=float)
    if p.ndim == 1 and p.shape == (3,):
        p = p[None, :]
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"points must be a Grid or an array of shape (N, 3), got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError("points must be finite (no NaN or inf)")
    return p, None


# --------------------------------------------------------------------------------------
# Geometry: distances to the actuator lines, singular / unreachable flags
# --------------------------------------------------------------------------------------
def pose_flags(robot: Any, points: Any) -> np.ndarray:
    """Per-point status code (``0`` ok, ``1`` singular, ``2`` unreachable), shape ``(N,)``.

    Mirrors the core's inverse kinematics without computing any stiffness: for each leg in
    the order X, Y, Z, a point is *unreachable* if its distance ``r`` from the leg's actuator
    line is outside ``[|l1 − l2|, l1 + l2]`` and *singular* (leg folded or stretched) if
    ``|sin q2| ≤ robot.singularity_tolerance`` (default 1e-6), with
    ``cos q2 = (r² − l1² − l2²) / (2 l1 l2)``. The first failing leg decides, as in the core.
    ``FLAGS[code]`` gives the flag's name.
    """
    l1, l2 = (float(v) for v in getattr(robot, "link_lengths", (0.75, 0.75)))
    tol = float(getattr(robot, "singularity_tolerance", 1e-6))
    r = leg_distances(points)
    codes = np.zeros(r.shape[0], dtype=np.int8)
    for leg in range(3):
        rl = r[:, leg]
        out = (rl > l1 + l2) | (rl < abs(l1 - l2))
        c2 = np.clip((rl * rl - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0)
        sing = ~out & (np.sqrt(np.maximum(1.0 - c2 * c2, 0.0)) <= tol)
        undecided = codes == 0
        codes[undecided & out] = 2
        codes[undecided & sing] = 1
    return codes


# --------------------------------------------------------------------------------------
# The result object
# --------------------------------------------------------------------------------------
@dataclass(eq=False)
class DeflectionMap:
    """A deflection map: one load, one method, many points.

    Attributes
    ----------
    points : ndarray, shape (N, 3)
        Platform points, m, global frame.
    twists : ndarray, shape (N, 6)
        Platform twists ``[dx, dy, dz, rx, ry, rz]`` (m, rad) under the load; NaN rows at
        flagged points. For a worst-case map, the twist under the worst-direction force
        (whose sign is arbitrary; it is normalised so its largest component is positive).
    deflection : ndarray, shape (N,)
        ``‖[dx, dy, dz]‖``, m; NaN at flagged points.
    flags : ndarray of str, shape (N,)
        ``"ok"``, ``"singular"`` or ``"unreachable"``.
    method, solver : str
        How the stiffness was computed (``solver`` is ``None`` for VJM).
    load : str
        Human-readable load, e.g. ``"F = 1000 N along +X"``.
    wrench : ndarray (6,) or None
        The applied wrench (N, N·m); ``None`` for a worst-case map.
    force : float or None
        Force magnitude of a worst-case map (N), else ``None``.
    directions : ndarray (N, 3) or None
        Worst force direction per point (unit vectors, sign arbitrary); worst-case maps only.
    time_s : float
        Wall time of the computation (s).
    grid : Grid or None
        The grid the points come from (needed for :meth:`plot_slices`).
    name : str
        Short name used in file names (``"fx"``, ``"worst"``, …).
    """

    points: np.ndarray
    twists: np.ndarray
    deflection: np.ndarray
    flags: np.ndarray
    method: str
    solver: str | None
    load: str
    wrench: np.ndarray | None = None
    force: float | None = None
    directions: np.ndarray | None = None
    time_s: float = 0.0
    grid: Grid | None = None
    name: str = "map"
    extra: dict[str, Any] = field(default_factory=dict)

    # ---- basic views -----------------------------------------------------------------
    @property
    def valid(self) -> np.ndarray:
        """Boolean mask of regular points (``flags == "ok"``), shape ``(N,)``."""
        return self.flags == "ok"

    @property
    def counts(self) -> dict[str, int]:
        """Number of points per flag."""
        return {f: int(np.count_nonzero(self.flags == f)) for f in FLAGS}

    def _extreme(self, fn: Callable[[np.ndarray], Any]) -> dict[str, Any]:
        v = self.valid
        if not v.any():
            return {"value_m": None, "at": None}
        idx = np.flatnonzero(v)[fn(self.deflection[v])]
        return {"value_m": float(self.deflection[idx]), "at": [float(c) for c in self.points[idx]]}

    def min(self) -> dict[str, Any]:
        """Smallest deflection over regular points: ``{"value_m": .., "at": [x, y, z]}``."""
        return self._extreme(np.argmin)

    def max(self) -> dict[str, Any]:
        """Largest deflection over regular points: ``{"value_m": .., "at": [x, y, z]}``."""
        return self._extreme(np.argmax)

    def describe(self) -> dict[str, Any]:
        """JSON-friendly summary: load, method, counts, min/max with locations, time."""
        v = self.valid
        return {
            "name": self.name,
            "load": self.load,
            "method": self.method,
            "solver": self.solver,
            "points": int(self.flags.size),
            "flags": self.counts,
            "min": self.min(),
            "max": self.max(),
            "mean_m": float(np.mean(self.deflection[v])) if v.any() else None,
            "time_s": self.time_s,
        }

    def __repr__(self) -> str:
        c = self.counts
        mx = self.max()["value_m"]
        mxs = "n/a" if mx is None else f"{mx * 1e3:.4g} mm"
        return (
            f"DeflectionMap({self.name!r}, {self.load}, method={self.method!r}, "
            f"points={self.flags.size} (ok {c['ok']}, singular {c['singular']}, "
            f"unreachable {c['unreachable']}), max={mxs})"
        )

    def difference(self, other: DeflectionMap) -> DeflectionMap:
        """Point-wise difference ``self − other`` of two maps of the same points and load.

        For wrench maps ``deflection`` is ``‖Δ[dx, dy, dz]‖``; for worst-case maps (whose
        directions are sign-arbitrary and not unique at repeated eigenvalues) it is
        ``|Δ deflection|`` and the twists are NaN. Flags are the union of both (a point is
        ``ok`` only if it is ``ok`` in both).
        """
        if self.points.shape != other.points.shape or not np.array_equal(self.points, other.points):
            raise ValueError("maps must share the same points")
        flags = np.where(
            self.valid & other.valid, "ok", np.where(self.valid, other.flags, self.flags)
        )
        if self.wrench is not None and other.wrench is not None:
            tw = self.twists - other.twists
            d = np.linalg.norm(tw[:, :3], axis=1)
        else:
            tw = np.full_like(self.twists, np.nan)
            d = np.abs(self.deflection - other.deflection)
        return DeflectionMap(
            points=self.points,
            twists=tw,
            deflection=d,
            flags=flags,
            method=f"{self.method}-{other.method}",
            solver=None,
            load=self.load,
            wrench=self.wrench,
            force=self.force,
            grid=self.grid,
            name=f"{self.name}_diff",
        )

    # ---- output ----------------------------------------------------------------------
    def to_csv(self, path: str | Path) -> Path:
        """Writes ``x,y,z,dx,dy,dz,deflection,flag`` (m, full precision; ``nan`` if flagged)."""
        path = Path(path)
        data = np.column_stack([self.points, self.twists[:, :3], self.deflection])
        lines = [CSV_HEADER]
        fmt = ",".join(["%.17g"] * 7)
        lines.extend(
            f"{fmt % tuple(row)},{flag}" for row, flag in zip(data.tolist(), self.flags.tolist())
        )
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")
        return path

    def arrays(self, prefix: str = "") -> dict[str, np.ndarray]:
        """The map's arrays keyed ``{prefix}points``, ``twists``, ``deflection``, ``flags``, … ."""
        out = {
            f"{prefix}points": self.points,
            f"{prefix}twists": self.twists,
            f"{prefix}deflection": self.deflection,
            f"{prefix}flags": self.flags.astype("U11"),
        }
        if self.wrench is not None:
            out[f"{prefix}wrench"] = np.asarray(self.wrench, dtype=float)
        if self.force is not None:
            out[f"{prefix}force"] = np.asarray(self.force, dtype=float)
        if self.directions is not None:
            out[f"{prefix}directions"] = self.directions
        return out

    def to_npz(self, path: str | Path) -> Path:
        """Writes the arrays (see :meth:`arrays`) plus the grid axes to a ``.npz`` file."""
        path = Path(path)
        arrays: dict[str, Any] = self.arrays()
        arrays["method"] = np.asarray(self.method)
        arrays["load"] = np.asarray(self.load)
        if self.grid is not None:
            arrays.update(grid_x=self.grid.x, grid_y=self.grid.y, grid_z=self.grid.z)
        np.savez_compressed(path, **arrays)
        return path

    def plot(
        self, path: str | Path | None = None, *, title: str | None = None, ax: Any = None, **kw: Any
    ) -> Any:
        """3-D scatter of the regular points coloured by deflection (mm); flagged points grey.

        Returns the matplotlib ``Figure``; writes it to ``path`` if given (PNG by suffix).
        """
        from . import plotting

        return plotting.scatter3d(self, path=path, title=title, ax=ax, **kw)

    def plot_slices(
        self, path: str | Path | None = None, *, title: str | None = None, **kw: Any
    ) -> Any:
        """Heat maps of the deflection on z-slices of the grid (needs :attr:`grid`)."""
        from . import plotting

        return plotting.slices(self, path=path, title=title, **kw)


# --------------------------------------------------------------------------------------
# Computing maps
# --------------------------------------------------------------------------------------
def _chunks(n: int, chunk_size: int | None) -> list[slice]:
    if n == 0:
        return []
    size = n if not chunk_size or chunk_size <= 0 else int(chunk_size)
    return [slice(i, min(i + size, n)) for i in range(0, n, size)]


def _method_kwargs(method: str, solver: str | None) -> dict[str, Any]:
    kw: dict[str, Any] = {"method": method}
    if solver is not None and method == "msa":
        kw["solver"] = solver
    return kw


def _first_array(result: Any) -> np.ndarray:
    # on_error="nan" may return the values alone or (values, mask, ...).
    if isinstance(result, tuple):
        result = result[0]
    return np.asarray(result, dtype=float)


def _call_batched(
    fn: Callable[..., Any],
    pts: np.ndarray,
    codes: np.ndarray,
    out_shape: tuple[int, ...],
    kwargs: dict[str, Any],
    *args: Any,
) -> np.ndarray:
    """``fn(pts[ok], *args, **kwargs)`` at the regular points; NaN elsewhere.

    Points the geometric pre-check found regular but the core still rejects (a tolerance
    edge case) are re-run with ``on_error="nan"`` and flagged singular in ``codes``.
    """
    import parastiff as ps

    out = np.full((pts.shape[0], *out_shape), np.nan)
    ok = codes == 0
    if not ok.any():
        return out
    try:
        out[ok] = np.asarray(fn(pts[ok], *args, **kwargs), dtype=float).reshape(-1, *out_shape)
    except ps.ParastiffError:
        vals = _first_array(fn(pts[ok], *args, on_error="nan", **kwargs)).reshape(-1, *out_shape)
        bad = ~np.all(np.isfinite(vals.reshape(vals.shape[0], -1)), axis=1)
        idx = np.flatnonzero(ok)
        codes[idx[bad]] = 1
        vals[bad] = np.nan
        out[ok] = vals
    return out


def _check_method(method: str, solver: str | None) -> None:
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}: expected one of {', '.join(METHODS)}")
    if solver is not None and solver not in SOLVERS:
        raise ValueError(f"unknown solver {solver!r}: expected one of {', '.join(SOLVERS)}")


def _describe_wrench(w: np.ndarray) -> str:
    f, m = w[:3], w[3:]
    nz = np.flatnonzero(w)
    if nz.size == 1 and nz[0] < 3:
        sign = "+" if w[nz[0]] > 0 else "-"
        return f"F = {abs(w[nz[0]]):g} N along {sign}{'XYZ'[nz[0]]}"
    parts = []
    if np.any(f):
        parts.append(f"F = ({f[0]:g}, {f[1]:g}, {f[2]:g}) N")
    if np.any(m):
        parts.append(f"M = ({m[0]:g}, {m[1]:g}, {m[2]:g}) N·m")
    return ", ".join(parts) or "no load"


def deflection_map(
    robot: Any,
    grid: Grid | Any,
    wrench: Sequence[float] | np.ndarray,
    *,
    method: str = "vjm",
    solver: str | None = None,
    chunk_size: int | None = None,
    progress: ProgressFn | None = None,
    name: str = "map",
) -> DeflectionMap:
    """The deflection map of ``robot`` under one wrench over a grid.

    Parameters
    ----------
    robot : parastiff.Tripteron
        The robot.
    grid : Grid or array_like, shape (N, 3)
        The points, m.
    wrench : array_like, shape (6,)
        ``[fx, fy, fz, mx, my, mz]`` in N and N·m, global frame, at the platform point.
    method : {"vjm", "msa"}
        Stiffness model.
    solver : {"dense", "sparse", "chain"}, optional
        MSA linear solver (ignored by VJM); ``None`` uses the library default.
    chunk_size : int, optional
        Poses per batched call (default: all at once). Smaller chunks let ``progress`` report.
    progress : callable, optional
        Called with the number of poses finished after each chunk.
    name : str
        Short name of the map (used in file names).

    Returns
    -------
    DeflectionMap
        Twists, deflections and flags; singular and unreachable points are NaN and flagged.
    """
    _check_method(method, solver)
    w = np.asarray(wrench, dtype=float).reshape(-1)
    if w.shape != (6,) or not np.all(np.isfinite(w)):
        raise ValueError(
            "wrench must be 6 finite numbers [fx, fy, fz, mx, my, mz], got "
            f"{np.asarray(wrench).tolist()}"
        )
    pts, g = _as_points(grid)
    kw = _method_kwargs(method, solver)
    t0 = time.perf_counter()
    codes = pose_flags(robot, pts)
    twists = np.full((pts.shape[0], 6), np.nan)
    for s in _chunks(pts.shape[0], chunk_size):
        sub = codes[s]
        twists[s] = _call_batched(robot.deflection, pts[s], sub, (6,), kw, w)
        codes[s] = sub
        if progress is not None:
            progress(s.stop - s.start)
    defl = np.linalg.norm(twists[:, :3], axis=1)
    elapsed = time.perf_counter() - t0
    return DeflectionMap(
        points=pts,
        twists=twists,
        deflection=defl,
        flags=np.asarray(FLAGS, dtype="U11")[codes],
        method=method,
        solver=solver if method == "msa" else None,
        load=_describe_wrench(w),
        wrench=w,
        time_s=elapsed,
        grid=g,
        name=name,
    )


def worst_case_map(
    robot: Any,
    grid: Grid | Any,
    force: float = 1000.0,
    *,
    method: str = "vjm",
    solver: str | None = None,
    chunk_size: int | None = None,
    progress: ProgressFn | None = None,
    name: str = "worst",
) -> DeflectionMap:
    """The worst-case deflection map over all force directions of magnitude ``force`` (N).

    The deflection is ``force · λ_max(C_tt)`` (``C_tt`` the translational block of
    ``C = K⁻¹``), the same number as ``robot.max_deflection``; the twist is the one under
    the force ``force · v`` along the top eigenvector ``v`` of ``C_tt`` (sign arbitrary,
    normalised so that the largest component of ``v`` is positive). Both come from the
    core (``robot.worst_case`` and ``robot.deflection``). Parameters as in
    :func:`deflection_map`.
    """
    _check_method(method, solver)
    force = float(force)
    if not (math.isfinite(force) and force > 0):
        raise ValueError(f"force must be finite and > 0 N, got {force}")
    pts, g = _as_points(grid)
    kw = _method_kwargs(method, solver)
    t0 = time.perf_counter()
    codes = pose_flags(robot, pts)
    n = pts.shape[0]
    twists = np.full((n, 6), np.nan)
    defl = np.full(n, np.nan)
    dirs = np.full((n, 3), np.nan)

    def worst(p: np.ndarray, f: float, **kwargs: Any) -> np.ndarray:
        # The core's worst case: (deflection, direction) packed as (N, 4).
        d, v = robot.worst_case(p, f, **kwargs)[:2]
        return np.column_stack([np.atleast_1d(d), np.reshape(v, (-1, 3))])

    for s in _chunks(n, chunk_size):
        sub = codes[s]
        dv = _call_batched(worst, pts[s], sub, (4,), kw, force)
        codes[s] = sub
        ok = sub == 0
        if ok.any():
            v = dv[ok, 1:]
            big = np.take_along_axis(v, np.argmax(np.abs(v), axis=1)[:, None], axis=1)
            v = v * np.where(big < 0, -1.0, 1.0)
            wr = np.zeros((v.shape[0], 6))
            wr[:, :3] = force * v
            idx = np.flatnonzero(ok) + s.start
            twists[idx] = np.reshape(robot.deflection(pts[idx], wr, **kw), (-1, 6))
            defl[idx] = dv[ok, 0]
            dirs[idx] = v
        if progress is not None:
            progress(s.stop - s.start)
    elapsed = time.perf_counter() - t0
    return DeflectionMap(
        points=pts,
        twists=twists,
        deflection=defl,
        flags=np.asarray(FLAGS, dtype="U11")[codes],
        method=method,
        solver=solver if method == "msa" else None,
        load=f"worst case of |F| = {force:g} N over all directions",
        force=force,
        directions=dirs,
        time_s=elapsed,
        grid=g,
        name=name,
    )


# The Tripteron-specific geometry and the paper's claims live in parastiff.paper; re-exported
# here so `parastiff.maps.leg_distances` / `paper_claims` keep working. Imported last because
# parastiff.paper imports this module.
from .paper import leg_distances, paper_claims  # noqa: E402
