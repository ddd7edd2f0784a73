"""The type stubs give each batch method its precise return type for each ``on_error``.

Regression: ``Model``'s batch methods were typed ``-> Any`` in ``_parastiff.pyi`` while
``Tripteron``'s had ``@overload``s on ``on_error``. mypy checks a snippet of
``typing.assert_type`` calls for both classes against the installed stubs, so a method back to
``Any``, or an overload with a wrong return type, fails here. The expected types are the ones
the runtime returns (``tests/test_row_status.py`` checks the runtime side: the shapes, the
mask and the status names of each policy).
"""

from __future__ import annotations

import re
import subprocess
import sys
import textwrap
from pathlib import Path

HEADER = """\
from typing import Literal, Union, assert_type

import numpy as np
from numpy.typing import NDArray

import parastiff as ps

F = NDArray[np.float64]
Mask = Union[NDArray[np.bool_], bool]
Status = Union[NDArray[np.str_], Literal["ok", "unreachable", "singular", "invalid", "failed"]]
Scalar = Union[NDArray[np.float64], float]


class Rot:
    def as_matrix(self) -> NDArray[np.float64]:
        return np.eye(3)


p = np.full((4, 3), 0.5)
w = np.zeros(6)
"""

# Each batch method's return types under "raise", "nan" and "status", written once for
# both classes: `{r}` is the robot, `{o}` the extra keywords (`orientation=` for a Model).
CHECKS = """\
assert_type({r}.stiffness(p{o}), F)
assert_type({r}.stiffness(p, "msa"{o}, on_error="nan"), tuple[F, Mask])
assert_type({r}.stiffness(p{o}, on_error="status"), tuple[F, Status])
assert_type({r}.compliance(p{o}), F)
assert_type({r}.compliance(p{o}, on_error="nan"), tuple[F, Mask])
assert_type({r}.compliance(p{o}, on_error="status"), tuple[F, Status])
assert_type({r}.eigenvalues(p{o}), F)
assert_type({r}.eigenvalues(p{o}, on_error="nan"), tuple[F, Mask])
assert_type({r}.eigenvalues(p{o}, on_error="status"), tuple[F, Status])
assert_type({r}.condition_number(p{o}), Scalar)
assert_type({r}.condition_number(p{o}, on_error="nan"), tuple[Scalar, Mask])
assert_type({r}.condition_number(p{o}, on_error="status"), tuple[Scalar, Status])
assert_type({r}.deflection(p, w{o}), F)
assert_type({r}.deflection(p, w{o}, on_error="nan"), tuple[F, Mask])
assert_type({r}.deflection(p, w{o}, on_error="status"), tuple[F, Status])
assert_type({r}.max_deflection(p{o}), Scalar)
assert_type({r}.max_deflection(p, 500.0{o}, on_error="nan"), tuple[Scalar, Mask])
assert_type({r}.max_deflection(p{o}, on_error="status"), tuple[Scalar, Status])
assert_type({r}.worst_case(p{o}), tuple[Scalar, F])
assert_type({r}.worst_case(p{o}, on_error="nan"), tuple[Scalar, F, Mask])
assert_type({r}.worst_case(p{o}, on_error="status"), tuple[Scalar, F, Status])
assert_type({r}.inverse_kinematics(p{o}), F)
assert_type({r}.inverse_kinematics(p{o}, on_error="nan"), tuple[F, Mask])
assert_type({r}.inverse_kinematics(p{o}, on_error="status"), tuple[F, Status])
"""

ORIENTATIONS = """\
m = ps.Model.preset("tripteron")
assert_type(m.stiffness(p, orientation=None), F)
assert_type(m.stiffness(p, orientation=np.eye(3)), F)
assert_type(m.stiffness(p, orientation=[np.eye(3)] * 4), F)
assert_type(m.stiffness(p, orientation=Rot()), F)
assert_type(m.status(p, orientation=Rot()), Status)
"""

# Lines mypy must reject: not an orientation (no `.as_matrix()`, not array-like), and an
# unknown policy.
REJECTED = [
    "m.stiffness(p, orientation=object())",
    'm.stiffness(p, on_error="mask")',
    't.inverse_kinematics(p, on_error="ignore")',
]


def _snippet() -> str:
    checks = [
        "t = ps.Tripteron()",
        CHECKS.format(r="t", o=""),
        'm = ps.Model.preset("tripteron")',
        CHECKS.format(r="m", o=""),
        CHECKS.format(r="m", o=", orientation=Rot()"),
        ORIENTATIONS,
    ]
    return HEADER + "\n".join(checks) + "\n"


def _mypy(tmp_path: Path, source: str) -> subprocess.CompletedProcess[str]:
    """mypy on `source`, run in `tmp_path` so that it reads the installed package (its
    ``py.typed`` stubs), not the checkout, and no project configuration."""
    path = tmp_path / "snippet.py"
    path.write_text(source)
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "mypy",
            "--strict",
            "--python-version=3.11",
            "--no-error-summary",
            "--cache-dir",
            str(tmp_path / ".mypy_cache"),
            path.name,
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_batch_methods_have_precise_return_types(tmp_path: Path) -> None:
    source = _snippet()
    assert source.count("assert_type(") == 3 * 24 + 5
    run = _mypy(tmp_path, source)
    assert run.returncode == 0, run.stdout + run.stderr
    assert run.stdout.strip() == "", run.stdout


def test_wrong_types_are_rejected(tmp_path: Path) -> None:
    """The check above can fail: a wrong expected type, a non-orientation and an unknown
    policy are each an error on their own line."""
    wrong = [
        'assert_type(m.stiffness(p, on_error="nan"), F)',  # the tuple, not the array
        "assert_type(m.worst_case(p), tuple[Scalar, F, Mask])",
        *REJECTED,
    ]
    lines = [HEADER, "t = ps.Tripteron()", 'm = ps.Model.preset("tripteron")', *wrong]
    source = "\n".join(lines) + "\n"
    run = _mypy(tmp_path, source)
    assert run.returncode == 1, run.stdout + run.stderr
    first = source.splitlines().index(wrong[0]) + 1
    flagged = {int(n) for n in re.findall(r"^snippet\.py:(\d+): error", run.stdout, re.M)}
    assert flagged == set(range(first, first + len(wrong))), textwrap.indent(run.stdout, "  ")
