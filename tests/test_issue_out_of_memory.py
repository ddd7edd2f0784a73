"""Out of memory inside ``msa-dense`` / ``msa-sparse`` (issue 24, item C3).

Under an address-space limit (``ulimit -v``, 300-400 MB with 30 elements per link) a dense or
sparse MSA solve killed the process: Rust aborts (SIGABRT, exit 134) when an infallible
allocation fails, so ``parastiff map`` and the Python interpreter died, whatever the caller's
``try``; faer's ``Mat::zeros`` panicked instead on the dense path, which the bindings reported
as ``InternalError`` ("internal error ... please report it"). The solvers now allocate their
matrices, factors and scratch fallibly, and find room for faer's per-thread workspace of its
product kernels (32 MB here, allocated infallibly by faer) before they make it: Python raises
``OutOfMemoryError``, both a ``ParastiffError`` and a builtin ``MemoryError``, and a batch
stops at the first row out of memory whatever ``on_error``; the CLI prints one line
``parastiff: error: out of memory: ...`` and exits 1.

Every case runs in a subprocess under a limit set relative to a baseline measured on this
machine (the interpreter, numpy and the worker threads keep their room), with a solve that
needs several times the headroom, so the outcome does not depend on the machine: each process
takes under a second.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
from pathlib import Path

import pytest

import parastiff as ps

pytestmark = pytest.mark.skipif(
    sys.platform != "linux", reason="the address-space limit (RLIMIT_AS) and /proc are Linux's"
)

MB = 1 << 20

#: Headroom over the baseline: room for every small allocation of a run, a quarter of what the
#: big models' solves need (the dense system alone is 425 MB, the sparse solve about 400 MB).
HEADROOM = 100 * MB

#: Headroom for the paper's robot at 30 elements per link: below its dense system (5.2 MB) and,
#: for the sparse solver, whose own buffers fit, below the room the solvers ask for faer's
#: product workspace before a thread's first product (at least 5 MB; 42 MB on a 16 MB L3).
TIGHT = 2 * MB

#: Runs one solve under RLIMIT_AS = VmSize + headroom, set after the interpreter, numpy and the
#: worker threads (started by a VJM batch, which allocates nothing of faer's) are up; prints
#: what happened as JSON.
PYTHON_RUN = r"""
import json, resource, sys
import parastiff as ps

model, solver, headroom, rows = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
robot = ps.Model.from_file(model) if model.endswith(".toml") else ps.Tripteron(elements_per_link=30)
robot.stiffness([[0.5, 0.5, 0.5]] * 64)  # the worker threads, by VJM
size = next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmSize:"))
hard = resource.getrlimit(resource.RLIMIT_AS)[1]
resource.setrlimit(resource.RLIMIT_AS, (size * 1024 + headroom, hard))
try:
    k, status = robot.stiffness(
        [[0.5, 0.5, 0.5]] * rows, method="msa", solver=solver, on_error="status"
    )
    out = {"class": None, "status": sorted(set(status.tolist()))}
except Exception as e:
    out = {
        "class": type(e).__name__,
        "memory": isinstance(e, MemoryError),
        "parastiff": isinstance(e, ps.ParastiffError),
        "message": str(e),
        "method": getattr(e, "method", None),
        "bytes": getattr(e, "bytes", None),
        "index": getattr(e, "index", None),
    }
resource.setrlimit(resource.RLIMIT_AS, (hard, hard))
print(json.dumps(out))
"""

#: The peak address space of a CLI run on the paper's robot, for the CLI's limit.
CLI_BASELINE = r"""
import contextlib, io
from parastiff.cli import main

with contextlib.redirect_stdout(io.StringIO()):
    main(["stiffness", "0.5", "0.5", "0.5"])
print(next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmPeak:")))
"""


def split_links(path: Path, pieces: int) -> Path:
    """The paper's Tripteron as a model file whose links are each ``pieces`` links of 30
    elements: a leg of ``2 * pieces * 30`` beam elements (the dense system of 10 pieces has
    7302 unknowns, under the dense solver's 8000; its matrix is 425 MB)."""
    text = ps.Model.preset("tripteron").to_toml().replace("elements = 1", "elements = 30")
    link = "  { link = [0.75, 0.0, 0.0] },\n"
    assert link in text
    piece = f"  {{ link = [{0.75 / pieces!r}, 0.0, 0.0] }},\n"
    path.write_text(text.replace(link, piece * pieces))
    return path


@pytest.fixture(scope="module")
def models(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("out_of_memory")
    return {
        "dense": split_links(folder / "dense.toml", 10),
        "sparse": split_links(folder / "sparse.toml", 300),
    }


def room_for(headroom: int) -> None:
    hard = resource.getrlimit(resource.RLIMIT_AS)[1]
    if hard != resource.RLIM_INFINITY and hard < 2048 * MB + headroom:
        pytest.skip(f"the address space is already limited to {hard} bytes")


def python_run(model: str, solver: str, headroom: int, rows: int = 4) -> dict:
    room_for(headroom)
    args = [model, solver, str(headroom), str(rows)]
    done = subprocess.run(
        [sys.executable, "-c", PYTHON_RUN, *args], capture_output=True, text=True, timeout=60
    )
    # A negative code is the signal that killed it (-6: SIGABRT, the abort of the issue).
    assert done.returncode == 0, (done.returncode, done.stderr[-2000:])
    return json.loads(done.stdout.splitlines()[-1])


def assert_out_of_memory(out: dict, method: str) -> None:
    assert out["class"] == "OutOfMemoryError", out
    assert out["memory"] and out["parastiff"], out
    assert out["message"].startswith(f"out of memory: {method} could not allocate "), out
    assert out["method"] == method, out
    # A batch stops as a whole: no row is named.
    assert out["index"] is None, out


@pytest.mark.parametrize("solver", ["dense", "sparse"])
def test_a_solve_larger_than_the_memory_left_raises_memory_error(
    models: dict[str, Path], solver: str
) -> None:
    """Python: ``MemoryError`` (also a ``ParastiffError``), whatever ``on_error``, with the bytes
    asked for where the allocation was the solver's."""
    out = python_run(str(models[solver]), solver, HEADROOM)
    assert_out_of_memory(out, f"msa-{solver}")
    if solver == "dense":
        # The first allocation, the dense system of a leg: n × n doubles, n = 12 N = 7284 for
        # N = 607 nodes, its columns padded to 64 bytes (7288 rows).
        assert out["bytes"] == 7284 * 7288 * 8, out
        assert "for the dense aggregated system of a leg (424686336 bytes)" in out["message"]


@pytest.mark.parametrize("solver", ["dense", "sparse"])
def test_the_reported_case_30_elements_per_link_raises_memory_error(solver: str) -> None:
    """The issue's own case: the paper's robot at 30 elements per link. The dense system
    (5.2 MB) does not fit (faer's ``Mat::zeros`` panicked: ``InternalError``); the sparse
    solver's buffers fit, but not the product kernels' workspace that faer allocates on a
    thread's first product (the abort, of either solver at larger limits)."""
    out = python_run("tripteron", solver, TIGHT, rows=64)
    assert_out_of_memory(out, f"msa-{solver}")


def test_with_room_the_same_solve_is_unchanged() -> None:
    """The same subprocess with room: the solve succeeds (the limit itself does not fail it)."""
    out = python_run("tripteron", "dense", 1024 * MB, rows=2)
    assert out == {"class": None, "status": ["ok"]}


@pytest.fixture(scope="module")
def cli_limit() -> int:
    """The CLI's address-space limit: its peak on the paper's robot plus ``HEADROOM``."""
    room_for(HEADROOM)
    done = subprocess.run(
        [sys.executable, "-c", CLI_BASELINE], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0, done.stderr
    return int(done.stdout.split()[-1]) * 1024 + HEADROOM


@pytest.mark.parametrize(
    ("command", "solver"),
    [
        (["map", "--method", "msa", "--solver", "dense", "--grid", "2", "--quiet"], "dense"),
        (["stiffness", "--method", "msa-sparse", "0.5", "0.5", "0.5"], "sparse"),
    ],
)
def test_the_cli_prints_one_line_and_exits_1(
    models: dict[str, Path], cli_limit: int, command: list[str], solver: str
) -> None:
    """``parastiff map`` / ``stiffness`` under ``ulimit -v``: exit 1 and one line "out of
    memory: ..." on stderr, no traceback, nothing on stdout."""

    def limit() -> None:
        hard = resource.getrlimit(resource.RLIMIT_AS)[1]
        resource.setrlimit(resource.RLIMIT_AS, (cli_limit, hard))

    argv = [command[0], "--model", str(models[solver]), *command[1:]]
    done = subprocess.run(
        [sys.executable, "-m", "parastiff", *argv],
        capture_output=True,
        text=True,
        timeout=120,
        preexec_fn=limit,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )
    assert done.returncode == 1, (done.returncode, done.stderr[-2000:])
    lines = done.stderr.splitlines()
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith(f"parastiff: error: out of memory: msa-{solver} could not allocate")
    assert "Traceback" not in done.stderr
    assert done.stdout == ""


def test_out_of_memory_error_is_both_classes() -> None:
    """The class itself: caught by ``except MemoryError`` and by ``except ParastiffError``."""
    e = ps.OutOfMemoryError("out of memory: x", method="msa-dense", bytes=8, detail="d")
    assert isinstance(e, MemoryError)
    assert isinstance(e, ps.ParastiffError)
    assert isinstance(e, ValueError)
    assert (e.method, e.bytes, e.detail, e.index, e.status) == ("msa-dense", 8, "d", None, None)
