"""Strict JSON of results: numpy arrays and scalars as plain numbers, NaN and inf as ``null``.

Example
-------
>>> import numpy as np
>>> dumps({"a": np.array([1.0, np.nan]), "n": np.int64(3), "ok": np.bool_(True)})
'{"a": [1.0, null], "n": 3, "ok": true}'
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

__all__ = ["dumps", "jsonable"]


def jsonable(v: Any) -> Any:
    """``v`` with arrays, tuples and lists as lists, numpy scalars as Python numbers and
    non-finite floats as ``None`` (dicts recursively); other values unchanged."""
    if isinstance(v, dict):
        return {k: jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [jsonable(x) for x in v]
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if np.isfinite(v) else None
    return v


def dumps(v: Any, **kw: Any) -> str:
    """``json.dumps`` of :func:`jsonable` ``(v)``, refusing NaN (``kw`` as ``json.dumps``)."""
    return json.dumps(jsonable(v), allow_nan=False, **kw)
