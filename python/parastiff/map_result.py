"""The result of a deflection map, :class:`DeflectionMap`: its points, twists, deflections and
per-point flags, their summary, files (CSV, npz, VTK) and figures.

Flagged points (``"singular"``, ``"unreachable"``, ``"invalid"``, ``"failed"``, see
:mod:`parastiff.pose_status`) carry NaN values: they are never computed silently and are
left out of colour scales. Maps are computed by :mod:`parastiff.maps`.

Units are SI: points and translations in m, rotations in rad, forces in N, moments in N·m;
twists ``[dx, dy, dz, rx, ry, rz]`` and wrenches ``[fx, fy, fz, mx, my, mz]`` are in the
global frame, at the platform point.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .grids import Grid
from .pose_status import FLAGS, OK, codes_of

__all__ = ["CSV_HEADER", "MAP_FLAGS", "VTK_HINT", "DeflectionMap", "vtk_available"]

#: The CSV header of every map file: each column named with its unit (the point, the twist's
#: translation and rotation, the deflection ``‖[dx, dy, dz]‖``), then the flag.
CSV_HEADER = "x_m,y_m,z_m,dx_m,dy_m,dz_m,rx_rad,ry_rad,rz_rad,deflection_m,flag"
#: What to install for :meth:`DeflectionMap.to_vtk`.
VTK_HINT = "pip install 'parastiff[vtk]' (or: pip install 'meshio>=5')"
#: The flags every map reports a count of; ``"invalid"`` and ``"failed"`` are counted when
#: they occur.
MAP_FLAGS: tuple[str, str, str] = ("ok", "singular", "unreachable")


@dataclass(eq=False)
class DeflectionMap:
    """A deflection map: one load, one method, many points.

    Attributes
    ----------
    points : ndarray, shape (N, 3)
        Platform points, m, global frame.
    twists : ndarray, shape (N, 6)
        Platform twists ``[dx, dy, dz, rx, ry, rz]`` (m, rad) under the load; NaN rows at
        flagged points. For a worst-case map, the twist under the worst-direction force (of
        the two opposite directions, the one whose largest component is positive).
    deflection : ndarray, shape (N,)
        ``‖[dx, dy, dz]‖``, m; NaN at flagged points.
    status : ndarray of uint8, shape (N,)
        The core's status code of each point, an index into :data:`parastiff.STATUSES`
        (``0`` ok, ``1`` unreachable, ``2`` singular, ``3`` invalid, ``4`` failed; see
        :mod:`parastiff.pose_status`), as the batch call that computed the point returned it.
        Given as names (a str array), it is converted to their codes. :attr:`flags` holds
        the names.
    method, solver : str
        How the stiffness was computed (``solver`` ``None`` for VJM or the default).
    load : str
        Human-readable load, e.g. ``"F = 1000 N along +X"``.
    wrench : ndarray (6,) or None
        The applied wrench (N, N·m); ``None`` for a worst-case map.
    force : float or None
        Force magnitude of a worst-case map (N), else ``None``.
    directions : ndarray (N, 3) or None
        Worst force direction per point (unit vectors, signed as the twists'); worst-case
        maps only.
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
    status: np.ndarray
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

    def __post_init__(self) -> None:
        status = np.asarray(self.status)
        if status.dtype.kind in "USO":
            status = codes_of(status)
        elif status.size and (status.dtype.kind not in "iu" or status.max() >= len(FLAGS)):
            raise ValueError(f"status codes must be integers below {len(FLAGS)} (FLAGS)")
        self.status = status.astype(np.uint8, copy=False).reshape(-1)

    # ---- basic views -----------------------------------------------------------------
    @property
    def flags(self) -> np.ndarray:
        """The status name of each point (``FLAGS[status]``), a str array of shape ``(N,)``:
        ``"ok"``, ``"unreachable"``, ``"singular"``, ``"invalid"`` or ``"failed"``."""
        return np.asarray(FLAGS, dtype="U11")[self.status]

    @property
    def valid(self) -> np.ndarray:
        """Boolean mask of regular points (status ``"ok"``), shape ``(N,)``."""
        return self.status == OK

    @property
    def counts(self) -> dict[str, int]:
        """Number of points per flag: always ``ok``, ``singular``, ``unreachable``; also
        ``invalid`` and ``failed`` when some point has them."""
        per_code = np.bincount(self.status, minlength=len(FLAGS))
        n = {f: int(per_code[c]) for c, f in enumerate(FLAGS)}
        return {f: n[f] for f in (*MAP_FLAGS, *FLAGS) if f in MAP_FLAGS or n[f]}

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
            "points": int(self.status.size),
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
            f"points={self.status.size} (ok {c['ok']}, singular {c['singular']}, "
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
        status = np.where(
            self.valid & other.valid, OK, np.where(self.valid, other.status, self.status)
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
            status=status,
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
        """The map's arrays keyed ``{prefix}points``, ``twists``, ``deflection``, ``flags``
        (the status names), ``status`` (their codes), … ."""
        out = {
            f"{prefix}points": self.points,
            f"{prefix}twists": self.twists,
            f"{prefix}deflection": self.deflection,
            f"{prefix}flags": self.flags,
            f"{prefix}status": self.status,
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
        * ``status`` (N,): the status code, an index into :data:`parastiff.STATUSES` (0 ok,
          1 unreachable, 2 singular, 3 invalid, 4 failed);
        * ``stiffness_eigenvalues`` (N, 6), only if ``eigenvalues`` is given: the eigenvalues
          of K per point, ascending (K mixes N/m and N*m/rad, see
          :data:`parastiff.maps.MATRIX_UNITS`), as :func:`parastiff.maps.map_eigenvalues`
          gives them (the core's ``robot.eigenvalues``).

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
            "status": self.status.astype(np.int32),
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
        from .plotting import map_figures

        return map_figures.scatter3d(self, path=path, title=title, ax=ax, **kw)

    def plot_slices(
        self, path: str | Path | None = None, *, title: str | None = None, **kw: Any
    ) -> Any:
        """Heat maps of the deflection on z-slices of the grid (needs :attr:`grid`)."""
        from .plotting import map_figures

        return map_figures.slices(self, path=path, title=title, **kw)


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
