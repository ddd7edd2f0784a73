"""Deflection maps over a workspace grid, computed through the batched API of any robot.

A deflection map is the platform's small displacement (twist) under one load at every
point of a grid, with a per-point flag from the core (see :mod:`parastiff.pose_status`):
``"ok"``, ``"singular"`` (a leg folds), ``"unreachable"`` (SPEC §4), ``"invalid"`` or
``"failed"``. Flagged points carry NaN values: they are never computed silently and are
left out of colour scales.

The robot is anything with the batch API (``ps.Tripteron``, ``ps.Model``): ``deflection``,
``worst_case``, ``inverse_kinematics`` (or ``status``), with ``on_error="status"``. A model's
platform orientation is the ``orientation=`` keyword ((3, 3), (N, 3, 3) or a scipy
``Rotation``); ``None`` is the robot's default.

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

import json
import math
import operator
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ._errors import InvalidParameterError
from .grids import Grid, as_points, grid, paper_grid
from .pose_status import (
    FLAGS,
    OK,
    call_batched,
    codes_of,
    orientation_kwargs,
    orientation_rows,
    pose_flags,
    row_codes,
    take_rows,
)

__all__ = [
    "BYTES_PER_POINT",
    "FLAGS",
    "LEG_NAMES",
    "DeflectionMap",
    "Grid",
    "deflection_map",
    "grid",
    "leg_distances",
    "map_eigenvalues",
    "map_matrices",
    "paper_claims",
    "paper_grid",
    "pose_flags",
    "vtk_available",
    "worst_case_map",
]

#: Legs in the order of :func:`leg_distances` (and of the core's checks).
LEG_NAMES: tuple[str, str, str] = ("X", "Y", "Z")
#: The CSV header of every map file: each column named with its unit (the point, the twist's
#: translation and rotation, the deflection ``‖[dx, dy, dz]‖``), then the flag.
CSV_HEADER = "x_m,y_m,z_m,dx_m,dy_m,dz_m,rx_rad,ry_rad,rz_rad,deflection_m,flag"
#: The per-point 6×6 matrices :func:`map_matrices` returns, by ``quantity``: their units.
MATRIX_UNITS: dict[str, str] = {
    "stiffness": "w = K t; rows/columns [x, y, z, rx, ry, rz]; blocks N/m, N/rad (rows of "
    "forces), N*m/m, N*m/rad (rows of moments)",
    "compliance": "t = C w, C = K^-1; rows/columns [x, y, z, rx, ry, rz]; blocks m/N, m/(N*m) "
    "(rows of translations), rad/N, rad/(N*m) (rows of rotations)",
}
#: What to install for :meth:`DeflectionMap.to_vtk`.
VTK_HINT = "pip install 'parastiff[vtk]' (or: pip install 'meshio>=5')"
#: The flags every map reports a count of; ``"invalid"`` and ``"failed"`` are counted when
#: they occur.
MAP_FLAGS: tuple[str, str, str] = ("ok", "singular", "unreachable")
#: Peak memory of one map per grid point, bytes, used to refuse grids that do not fit before
#: allocating them. Measured with ``/usr/bin/time -v parastiff map --grid 100`` (10⁶ points,
#: worst case): 0.31 GB peak without ``--out``, 0.87 GB with it (the 3-D scatter dominates);
#: rounded up.
BYTES_PER_POINT = 1000

ProgressFn = Callable[[int], None]


# --------------------------------------------------------------------------------------
# Geometry of the Tripteron (the paper's claims): distances to the actuator lines
# --------------------------------------------------------------------------------------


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
        ``"ok"``, ``"singular"``, ``"unreachable"``, ``"invalid"`` or ``"failed"`` (the core's
        status of the point, see :mod:`parastiff.pose_status`).
    method, solver : str
        How the stiffness was computed (``solver`` ``None`` for VJM or the default).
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
    extra : dict
        JSON-friendly metadata written with the map (e.g. the model's record, see
        ``parastiff map``), in :meth:`describe` and in :meth:`to_npz`'s ``metadata``.
    orientation : ndarray (3, 3) or (N, 3, 3), or None
        The platform orientation passed to the robot (``None``: the robot's default).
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
    orientation: np.ndarray | None = None

    # ---- basic views -----------------------------------------------------------------
    @property
    def valid(self) -> np.ndarray:
        """Boolean mask of regular points (``flags == "ok"``), shape ``(N,)``."""
        return self.flags == "ok"

    @property
    def counts(self) -> dict[str, int]:
        """Number of points per flag: always ``ok``, ``singular``, ``unreachable``; also
        ``invalid`` and ``failed`` when some point has them."""
        n = {f: int(np.count_nonzero(self.flags == f)) for f in FLAGS}
        return {f: k for f, k in n.items() if f in MAP_FLAGS or k}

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
            **self.extra,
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
        """Writes :data:`CSV_HEADER`, ``x_m,y_m,z_m,dx_m,dy_m,dz_m,rx_rad,ry_rad,rz_rad,
        deflection_m,flag``: the point (m), the twist (m, rad, global frame at the platform
        point), the deflection ``‖[dx, dy, dz]‖`` (m) and the flag; full precision, ``nan`` at
        flagged points."""
        path = Path(path)
        data = np.column_stack([self.points, self.twists, self.deflection])
        lines = [CSV_HEADER]
        fmt = ",".join(["%.17g"] * 10)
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

    def to_npz(self, path: str | Path, extra_arrays: dict[str, Any] | None = None) -> Path:
        """Writes the arrays (see :meth:`arrays`) plus the grid axes to a ``.npz`` file.

        ``extra_arrays`` are added under their keys (e.g. ``{"stiffness": map_matrices(robot,
        m)}``, what ``parastiff map --save-stiffness K`` writes).
        """
        path = Path(path)
        arrays: dict[str, Any] = self.arrays()
        own = {*arrays, "method", "load", "orientation", "metadata", "grid_x", "grid_y", "grid_z"}
        clash = set(extra_arrays or ()) & own
        if clash:
            raise ValueError(f"extra_arrays would replace the map's own {sorted(clash)}")
        arrays["method"] = np.asarray(self.method)
        arrays["load"] = np.asarray(self.load)
        if self.orientation is not None:
            arrays["orientation"] = np.asarray(self.orientation, dtype=float)
        if self.extra:
            arrays["metadata"] = np.asarray(json.dumps(self.extra, sort_keys=True))
        if self.grid is not None:
            arrays.update(grid_x=self.grid.x, grid_y=self.grid.y, grid_z=self.grid.z)
        arrays.update(extra_arrays or {})
        np.savez_compressed(path, **arrays)
        return path

    def to_vtk(self, path: str | Path, eigenvalues: Any = None) -> Path:
        """Writes the map as a VTK unstructured grid (``.vtu``, for ParaView) with meshio.

        One vertex cell per point (coordinates in m, global frame) and the point data

        * ``deflection_m`` (N, 3): the translation ``[dx, dy, dz]``, m;
        * ``rotation_rad`` (N, 3): the rotation vector ``[rx, ry, rz]``, rad;
        * ``deflection_norm_m`` (N,): ``‖[dx, dy, dz]‖``, m;
        * ``status`` (N,): the flag's code, an index into :data:`FLAGS` (0 ok, 1 singular,
          2 unreachable, 3 invalid, 4 failed);
        * ``stiffness_eigenvalues`` (N, 6), only if ``eigenvalues`` is given: the eigenvalues
          of K per point, ascending (K mixes N/m and N*m/rad, see :data:`MATRIX_UNITS`), as
          :func:`map_eigenvalues` gives them (the core's ``robot.eigenvalues``).

        Vectors and eigenvalues are NaN at flagged points. Needs the optional dependency
        meshio (``pip install 'parastiff[vtk]'``); without it raises ``ImportError`` saying so.
        """
        meshio = _meshio()
        path = Path(path)
        n = self.points.shape[0]
        data: dict[str, np.ndarray] = {
            "deflection_m": np.ascontiguousarray(self.twists[:, :3], dtype=float),
            "rotation_rad": np.ascontiguousarray(self.twists[:, 3:], dtype=float),
            "deflection_norm_m": np.asarray(self.deflection, dtype=float),
            "status": codes_of(self.flags).astype(np.int32),
        }
        if eigenvalues is not None:
            ev = np.asarray(eigenvalues, dtype=float)
            if ev.shape != (n, 6):
                raise ValueError(f"eigenvalues must have shape ({n}, 6), got {ev.shape}")
            data["stiffness_eigenvalues"] = np.ascontiguousarray(ev)
        cells = [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))]
        mesh = meshio.Mesh(np.asarray(self.points, dtype=float), cells, point_data=data)
        meshio.write(path, mesh, file_format="vtu")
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


def _meshio() -> Any:
    """The meshio module, or an ``ImportError`` that says how to install it."""
    try:
        import meshio
    except ImportError as e:
        raise ImportError(f"writing VTK files needs the package meshio: {VTK_HINT}") from e
    return meshio


def vtk_available() -> bool:
    """Whether :meth:`DeflectionMap.to_vtk` can write (meshio is importable)."""
    try:
        _meshio()
    except ImportError:
        return False
    return True


# --------------------------------------------------------------------------------------
# Computing maps
# --------------------------------------------------------------------------------------
def _chunks(n: int, chunk_size: int | None) -> list[slice]:
    """Row slices of ``chunk_size`` (``None``: all rows at once)."""
    if chunk_size is None:
        size = max(n, 1)
    else:
        bad = isinstance(chunk_size, (bool, np.bool_))
        try:
            size = operator.index(chunk_size)
        except TypeError:
            bad = True
        if bad or size < 1:
            raise InvalidParameterError(
                f"invalid parameter chunk_size = {chunk_size!r}: must be None or an integer >= 1",
                name="chunk_size",
                value=chunk_size,
                reason="must be None or an integer >= 1",
            )
    return [slice(i, min(i + size, n)) for i in range(0, n, size)]


def _takes_solver(method: str) -> bool:
    return not method.startswith("vjm")


def _method_kwargs(method: str, solver: str | None) -> dict[str, Any]:
    # VJM takes no solver and the maps document that they ignore it (so one solver can be
    # given for a VJM and an MSA map alike); for every MSA method the solver is passed and
    # the core rejects a conflicting one (msa-dense with solver="sparse").
    kw: dict[str, Any] = {"method": method}
    if solver is not None and _takes_solver(method):
        kw["solver"] = solver
    return kw


def _check_arguments(robot: Any, kw: dict[str, Any], orientation: np.ndarray | None) -> None:
    """Lets the core reject the method, solver and orientation before any work (0 rows).

    Of per-point orientations only the first is checked here (it stands for the argument's
    type). The others are checked by the core in the map's first batch call (the pose flags),
    which checks every rotation of a call before computing any row: one that is not a
    rotation makes the whole map raise :class:`InvalidParameterError` (``name ==
    "orientation"``); no point is flagged for it.
    """
    if orientation is not None and orientation.ndim == 3:
        orientation = orientation[0] if orientation.shape[0] else None
    robot.stiffness(np.empty((0, 3)), **kw, **orientation_kwargs(orientation))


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


def _flag_names(codes: np.ndarray) -> np.ndarray:
    return np.asarray(FLAGS, dtype="U11")[codes]


def _setup(robot: Any, where: Any, orientation: Any, method: str, solver: str | None) -> Any:
    pts, g = as_points(where)
    orient = orientation_rows(orientation, pts.shape[0])
    kw = _method_kwargs(method, solver)
    _check_arguments(robot, kw, orient)
    return pts, g, orient, kw


def deflection_map(
    robot: Any,
    grid: Grid | Any,
    wrench: Sequence[float] | np.ndarray,
    *,
    method: str = "vjm",
    solver: str | None = None,
    orientation: Any = None,
    chunk_size: int | None = None,
    progress: ProgressFn | None = None,
    name: str = "map",
) -> DeflectionMap:
    """The deflection map of ``robot`` under one wrench over a grid.

    Parameters
    ----------
    robot : parastiff.Tripteron or parastiff.Model
        Anything with the batch API.
    grid : Grid or array_like, shape (N, 3)
        The points, m.
    wrench : array_like, shape (6,)
        ``[fx, fy, fz, mx, my, mz]`` in N and N·m, global frame, at the platform point.
    method : str
        Stiffness model (one of ``ps.METHODS``).
    solver : str, optional
        MSA linear solver (one of ``ps.SOLVERS``); ``None`` uses the library default. Ignored
        by the VJM methods; the core rejects one that conflicts with the method
        (``"msa-dense"`` with ``"sparse"``).
    orientation : (3, 3), (N, 3, 3) or scipy Rotation, optional
        Platform orientation (models only); ``None`` is the robot's default.
    chunk_size : int, optional
        Poses per batched call (``None``: all at once; else an integer ``>= 1``). Smaller
        chunks let ``progress`` report.
    progress : callable, optional
        Called with the number of poses finished after each chunk.
    name : str
        Short name of the map (used in file names).

    Returns
    -------
    DeflectionMap
        Twists, deflections and flags; flagged points are NaN.
    """
    w = np.asarray(wrench, dtype=float).reshape(-1)
    if w.shape != (6,) or not np.all(np.isfinite(w)):
        raise InvalidParameterError(
            "wrench must be 6 finite numbers [fx, fy, fz, mx, my, mz], got "
            f"{np.asarray(wrench).tolist()}",
            name="wrench",
            value=np.asarray(wrench).tolist(),
            reason="must be 6 finite numbers",
        )
    pts, g, orient, kw = _setup(robot, grid, orientation, method, solver)
    slices = _chunks(pts.shape[0], chunk_size)
    t0 = time.perf_counter()
    codes = pose_flags(robot, pts, orient)

    def call(p: np.ndarray, on_error: str = "raise", **o: Any) -> Any:
        return robot.deflection(p, w, **kw, on_error=on_error, **o)

    twists = np.full((pts.shape[0], 6), np.nan)
    for s in slices:
        sub = codes[s]  # a view: call_batched updates the flags of rows the core rejects
        twists[s] = call_batched(call, pts[s], take_rows(orient, s), sub, 6)
        if progress is not None:
            progress(s.stop - s.start)
    return DeflectionMap(
        points=pts,
        twists=twists,
        deflection=np.linalg.norm(twists[:, :3], axis=1),
        flags=_flag_names(codes),
        method=method,
        solver=solver if _takes_solver(method) else None,
        load=_describe_wrench(w),
        wrench=w,
        time_s=time.perf_counter() - t0,
        grid=g,
        name=name,
        orientation=orient,
    )


def worst_case_map(
    robot: Any,
    grid: Grid | Any,
    force: float = 1000.0,
    *,
    method: str = "vjm",
    solver: str | None = None,
    orientation: Any = None,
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
    force = float(force)
    if not (math.isfinite(force) and force > 0):
        raise InvalidParameterError(
            f"invalid parameter force = {force:g}: force must be finite and > 0 N",
            name="force",
            value=force,
            reason="must be finite and > 0 N",
        )
    pts, g, orient, kw = _setup(robot, grid, orientation, method, solver)
    slices = _chunks(pts.shape[0], chunk_size)
    t0 = time.perf_counter()
    codes = pose_flags(robot, pts, orient)
    n = pts.shape[0]
    twists = np.full((n, 6), np.nan)
    defl = np.full(n, np.nan)
    dirs = np.full((n, 3), np.nan)

    def worst(p: np.ndarray, on_error: str = "raise", **o: Any) -> Any:
        # The core's worst case, (deflection, direction[, status]) packed as ((n, 4)[, status]).
        r = robot.worst_case(p, force, **kw, on_error=on_error, **o)
        packed = np.column_stack([np.atleast_1d(r[0]), np.reshape(r[1], (-1, 3))])
        return packed if on_error == "raise" else (packed, r[2])

    for s in slices:
        sub = codes[s]
        o = take_rows(orient, s)
        dv = call_batched(worst, pts[s], o, sub, 4)
        ok = np.flatnonzero(sub == 0)
        if ok.size:
            v = dv[ok, 1:]
            big = np.take_along_axis(v, np.argmax(np.abs(v), axis=1)[:, None], axis=1)
            v = v * np.where(big < 0, -1.0, 1.0)
            wr = np.zeros((ok.size, 6))
            wr[:, :3] = force * v
            # The twist under that force; a row the core rejects here takes the core's reason.
            res = robot.deflection(
                pts[s][ok], wr, **kw, on_error="status", **orientation_kwargs(take_rows(o, ok))
            )
            tw = np.asarray(res[0], dtype=float).reshape(ok.size, 6)
            got = row_codes(res[-1], tw)
            good = got == OK
            sub[ok[~good]] = got[~good]
            idx = ok[good] + s.start
            twists[idx] = tw[good]
            defl[idx] = dv[ok[good], 0]
            dirs[idx] = v[good]
        if progress is not None:
            progress(s.stop - s.start)
    return DeflectionMap(
        points=pts,
        twists=twists,
        deflection=defl,
        flags=_flag_names(codes),
        method=method,
        solver=solver if _takes_solver(method) else None,
        load=f"worst case of |F| = {force:g} N over all directions",
        force=force,
        directions=dirs,
        time_s=time.perf_counter() - t0,
        grid=g,
        name=name,
        orientation=orient,
    )


def map_matrices(robot: Any, m: DeflectionMap, quantity: str = "stiffness") -> np.ndarray:
    """The core's 6×6 stiffness ``K`` (or compliance ``C = K⁻¹``) at every point of ``m``.

    Computed by ``robot.stiffness`` (or ``robot.compliance``) with the map's method, solver
    and orientation, at the map's regular points; shape ``(N, 6, 6)``, NaN at flagged points
    (and at a point whose matrix the core could not compute). Global frame at the platform
    point, rows/columns ``[x, y, z, rx, ry, rz]``; units in :data:`MATRIX_UNITS`.
    """
    if quantity not in MATRIX_UNITS:
        raise InvalidParameterError(
            f"invalid parameter quantity = {quantity!r}: must be one of {sorted(MATRIX_UNITS)}",
            name="quantity",
            value=quantity,
            reason=f"must be one of {sorted(MATRIX_UNITS)}",
        )
    return _per_point(robot, m, quantity, 36).reshape(-1, 6, 6)


def map_eigenvalues(robot: Any, m: DeflectionMap) -> np.ndarray:
    """The core's eigenvalues of K (``robot.eigenvalues``, the map's method, solver and
    orientation) at every point of ``m``, ascending, ``(N, 6)``; NaN rows at flagged points.
    K mixes N/m and N*m/rad (:data:`MATRIX_UNITS`)."""
    return np.sort(_per_point(robot, m, "eigenvalues", 6), axis=1)


def _per_point(robot: Any, m: DeflectionMap, quantity: str, width: int) -> np.ndarray:
    """``robot.<quantity>`` at the map's regular points, ``(N, width)``, NaN rows elsewhere."""
    fn = getattr(robot, quantity)
    kw = _method_kwargs(m.method, m.solver)

    def call(p: np.ndarray, on_error: str = "raise", **o: Any) -> Any:
        return fn(p, **kw, on_error=on_error, **o)

    codes = codes_of(m.flags)  # a copy: the map's flags are not changed
    return call_batched(call, m.points, m.orientation, codes, width)


# The Tripteron-specific geometry and the paper's claims live in parastiff.paper; re-exported
# here so `parastiff.maps.leg_distances` / `paper_claims` keep working. Imported last because
# parastiff.paper imports this module.
from .paper import leg_distances, paper_claims  # noqa: E402
