"""Where a robot comes from: ``--model PATH_OR_PRESET`` or the built-in Tripteron, and its record.

Every output of the command line records the robot it was computed for (:func:`load_robot`'s
record): its name, where it came from (``"builtin"``, ``"preset"`` or ``"file"`` with the
file's path and SHA-256) and its parameters (the Tripteron's keywords, or the model file as
the core re-writes it, ``model.to_toml()``), so results of different robots can be told apart.

The adapters below are the only places that know the shape of ``ps.Model``'s API.

Example
-------
>>> from parastiff.model_source import load_robot
>>> robot, record = load_robot(None, {"actuator_stiffness": 2e6})
>>> record["source"], record["parameters"]["actuator_stiffness"]
('builtin', 2000000.0)
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import Any, Union

import numpy as np

from ._errors import InvalidParameterError
from ._parastiff import (
    Model,
    Tripteron,
    rpy_matrix,  # the core's roll-pitch-yaw rotation (URDF convention)
)

__all__ = ["Robot", "load_robot", "model_workspace", "preset", "presets", "rpy_matrix"]

#: A robot of a model source: the built-in Tripteron or a model (file or preset).
Robot = Union[Tripteron, Model]

#: The built-in robot's name in records.
BUILTIN_NAME = "tripteron (the paper's robot, built in)"


def _invalid(name: str, value: Any, reason: str) -> InvalidParameterError:
    return InvalidParameterError(
        f"invalid parameter {name} = {value!r}: {reason}", name=name, value=value, reason=reason
    )


def presets() -> tuple[str, ...]:
    """The names of the shipped model presets (``ps.Model.presets()``)."""
    return tuple(Model.presets())


def preset(name: str) -> Model:
    """The shipped preset ``name`` (``ps.Model.preset``)."""
    return Model.preset(name)


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as f:
        for block in iter(lambda: f.read(1 << 16), b""):
            h.update(block)
    return h.hexdigest()


def _plain(v: Any) -> Any:
    """A parameter value as JSON (numbers, strings, lists of them)."""
    if isinstance(v, (tuple, list, np.ndarray)):
        return [_plain(a) for a in v]
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(v) else None
    if v is None or isinstance(v, str):
        return v
    return str(v)


def _tripteron_parameters(robot: Tripteron) -> dict[str, Any]:
    params = getattr(robot, "params", None)
    if isinstance(params, dict):
        return {k: _plain(v) for k, v in params.items()}
    return {}


def _leg_name(leg: Any) -> Any:
    if isinstance(leg, dict):
        return leg.get("name")
    return _plain(getattr(leg, "name", leg))


def _model_record(model: Model, source: str, **where: Any) -> dict[str, Any]:
    legs = getattr(model, "legs", ())
    return {
        "name": getattr(model, "name", None) or where.get("preset") or where.get("path"),
        "source": source,
        **where,
        "legs": [_leg_name(leg) for leg in legs],
        "parameters": {"toml": model.to_toml()},
    }


def load_robot(spec: str | None, tripteron_kwargs: dict[str, Any]) -> tuple[Robot, dict[str, Any]]:
    """The robot for ``--model spec`` and its record.

    ``spec`` ``None`` is the built-in ``ps.Tripteron(**tripteron_kwargs)``; otherwise an
    existing file is read with ``ps.Model.from_file`` (recording its path and SHA-256), and a
    preset name with ``ps.Model.preset``. The Tripteron's keyword options apply to the
    built-in robot only (a model file holds its own parameters). Raises
    :class:`InvalidParameterError` for an unknown name, or ``InvalidModelError`` (from the
    core, naming the key) for a bad file.
    """
    if spec is None:
        robot = Tripteron(**tripteron_kwargs)
        record = {
            "name": BUILTIN_NAME,
            "source": "builtin",
            "parameters": _tripteron_parameters(robot),
        }
        return robot, record
    if tripteron_kwargs:
        keys = ", ".join("--" + k.replace("_", "-") for k in sorted(tripteron_kwargs))
        raise _invalid(
            "--model", spec, f"{keys} apply to the built-in Tripteron only; edit the model instead"
        )
    if not spec.strip():
        raise _invalid("--model", spec, "must be a model file or a preset name")
    path = Path(spec)
    if path.is_file():
        model = Model.from_file(str(path))
        return model, _model_record(model, "file", path=str(path.resolve()), sha256=_sha256(path))
    names = presets()
    if spec in names:
        model = Model.preset(spec)
        return model, _model_record(model, "preset", preset=spec)
    if path.exists():  # stat only, never opened: opening a FIFO would block
        raise _invalid(
            "--model",
            spec,
            "is not a regular file (a folder, a FIFO or a device): a model file is read whole",
        )
    raise _invalid(
        "--model", spec, f"no such model file, and not a preset (presets: {', '.join(names)})"
    )


def model_workspace(robot: Robot) -> dict[str, list[float]] | None:
    """The model's ``[workspace]`` box ``{"min", "max", "rpy"}`` (m, rad), or ``None``.

    Accepts what the bindings expose as ``robot.workspace``: a dict with ``min``/``max``
    (and optionally ``rpy``) or an object with those attributes; ``None`` if absent.
    """
    ws = getattr(robot, "workspace", None)
    if callable(ws):
        ws = ws()
    if ws is None:
        return None

    def part(key: str) -> Any:
        return ws.get(key) if isinstance(ws, dict) else getattr(ws, key, None)

    lo, hi, rpy = part("min"), part("max"), part("rpy")
    if lo is None or hi is None:
        return None
    return {
        "min": [float(v) for v in lo],
        "max": [float(v) for v in hi],
        "rpy": [float(v) for v in (rpy if rpy is not None else (0.0, 0.0, 0.0))],
    }
