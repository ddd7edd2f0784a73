"""What the command-line tests share: running ``parastiff`` as a user does, and reading what
it writes (its CSV maps, its PNG figures)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from parastiff.map_result import CSV_HEADER

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
CSV_NAMES = ("map_fx.csv", "map_fy.csv", "map_fz.csv", "map_worst.csv")
WRENCHES = {
    "fx": [1000.0, 0, 0, 0, 0, 0],
    "fy": [0, 1000.0, 0, 0, 0, 0],
    "fz": [0, 0, 1000.0, 0, 0, 0],
}

ROOT = Path(__file__).resolve().parent.parent


def run(
    *args: str, exe: list[str] | None = None, timeout: float = 300
) -> subprocess.CompletedProcess:
    cmd = (exe or [sys.executable, "-m", "parastiff"]) + list(args)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)


#: The CSV columns these tests read, by name (the header names each with its unit).
CSV_COLUMNS = ("x_m", "y_m", "z_m", "dx_m", "dy_m", "dz_m", "deflection_m")


def read_csv(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(x, y, z, dx, dy, dz, deflection) per row, picked by header name, and the flags."""
    lines = path.read_text().splitlines()
    assert lines[0] == CSV_HEADER
    names = lines[0].split(",")
    cols = [names.index(c) for c in CSV_COLUMNS]
    rows = [line.split(",") for line in lines[1:]]
    data = np.array([[float(r[i]) for i in cols] for r in rows])
    return data, np.array([r[names.index("flag")] for r in rows])


def assert_png(path: Path) -> None:
    import matplotlib.image

    assert path.read_bytes()[:8] == PNG_SIGNATURE, path
    img = matplotlib.image.imread(path)
    assert img.ndim == 3, path
    assert min(img.shape[:2]) > 200, path
    assert float(np.std(img)) > 0.01, f"{path} looks blank"
