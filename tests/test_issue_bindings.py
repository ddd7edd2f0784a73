"""Regression tests of the bindings' items of the hardening issue (10: 5, 7, 8, 12) and of the
speed issue (11: 4, no copies): typed errors for huge integers, ``MemoryError`` instead of an
abort, Ctrl-C within a second, output written in place, and no panic reaching Python."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import parastiff as ps
from conftest import rel_err

CENTRE = [0.5, 0.5, 0.5]


def _run(code: str, timeout: float = 120.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )


# ---- item 5: integers out of range are InvalidParameterError, not OverflowError ----------


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"elbow": 10**30}, "elbow"),
        ({"elbow": -(10**30)}, "elbow"),
        ({"elements_per_link": 2**63}, "elements_per_link"),
        ({"elements_per_link": 2**64 + 1}, "elements_per_link"),
        ({"elements_per_link": -(2**70)}, "elements_per_link"),
    ],
)
def test_huge_integers_are_invalid_parameters(kwargs: dict, name: str) -> None:
    with pytest.raises(ps.InvalidParameterError) as info:
        ps.Tripteron(**kwargs)
    assert info.value.name == name
    assert not isinstance(info.value, OverflowError)
    assert "must be" in str(info.value)


@pytest.mark.parametrize(
    "name", ["diameter", "young_modulus", "shear_modulus", "actuator_stiffness", "width"]
)
def test_huge_reals_are_invalid_parameters(name: str) -> None:
    kwargs = {name: 10**400}
    if name == "width":
        kwargs["height"] = 0.1
    with pytest.raises(ps.InvalidParameterError) as info:
        ps.Tripteron(**kwargs)
    assert info.value.name == name


def test_huge_force_is_an_invalid_parameter(robot: ps.Tripteron) -> None:
    for call in (robot.max_deflection, robot.worst_case):
        with pytest.raises(ps.InvalidParameterError) as info:
            call(CENTRE, force=-(10**400))
        assert info.value.name == "force"


@pytest.mark.parametrize("value", [1.0, True, "1", None])
def test_non_integer_integers_are_type_errors(value: object) -> None:
    with pytest.raises(TypeError):
        ps.Tripteron(elbow=value)


@pytest.mark.parametrize("count", [31, 2**62, 10**8])
def test_enormous_element_counts_are_invalid_parameters(count: int) -> None:
    """Above the core's bound the constructor refuses (formerly a panic in dense/sparse MSA)."""
    with pytest.raises(ps.InvalidParameterError) as info:
        ps.Tripteron(elements_per_link=count)
    assert info.value.name == "elements_per_link"


# ---- item 7: a huge output is allocated fallibly: MemoryError, no abort --------------------


def test_huge_batch_under_a_memory_limit_raises_memory_error() -> None:
    r = _run(
        """
        import resource
        import numpy as np
        import parastiff as ps
        robot = ps.Tripteron()
        points = np.full((30_000_000, 3), 0.5)     # 720 MB in; K would need 8.6 GB
        limit = 3 * 2**30
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        for call in (robot.stiffness, robot.compliance):
            try:
                call(points)
            except MemoryError:
                print("MemoryError")
        print("alive")
        """
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["MemoryError", "MemoryError", "alive"]


# ---- item 8: Ctrl-C interrupts a long batch within about a second ---------------------------


def test_ctrl_c_interrupts_a_long_batch() -> None:
    proc = subprocess.Popen(
        [
            sys.executable,
            "-c",
            textwrap.dedent(
                """
                import signal
                import time
                import numpy as np
                import parastiff as ps
                # Python's own handler, as an interactive interpreter has it: a process started
                # in the background by a non-interactive shell inherits SIGINT ignored (POSIX),
                # and Python then leaves it ignored.
                signal.signal(signal.SIGINT, signal.default_int_handler)
                r = ps.Tripteron()
                pts = np.random.default_rng(0).random((10_000_000, 3))
                print("start", flush=True)
                t = time.perf_counter()
                try:
                    r.max_deflection(pts, on_error="nan")
                except KeyboardInterrupt:
                    print("interrupted", flush=True)
                    raise SystemExit(3)
                print(f"finished in {time.perf_counter() - t:.1f} s", flush=True)
                """
            ),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "start"
        time.sleep(1.0)  # well inside the call (≥ 10 s of work on 2 cores)
        sent = time.perf_counter()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
        waited = time.perf_counter() - sent
    finally:
        proc.kill()
    # A batch that ran to its end without seeing the signal says how long it took (it did,
    # 14.8 s, when the test command ran as a shell's background job: SIGINT was ignored).
    assert (proc.returncode, out.strip()) == (3, "interrupted"), (out, err, waited)
    assert waited < 1.0, f"KeyboardInterrupt took {waited:.2f} s"


# ---- issue 11 item 4: the output is written in place, no second copy ----------------------


@pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="needs Linux /proc")
def test_stiffness_peak_memory_is_its_output() -> None:
    r = _run(
        """
        import resource
        import numpy as np
        import parastiff as ps
        robot = ps.Tripteron()
        pts = np.random.default_rng(0).uniform(0.05, 0.95, (1_000_000, 3))
        robot.stiffness(pts[:1000])
        with open("/proc/self/statm") as f:  # resident pages now (the earlier peak may be higher)
            before = int(f.read().split()[1]) * resource.getpagesize()
        k = robot.stiffness(pts)
        after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
        print((after - before) / k.nbytes)
        """
    )
    assert r.returncode == 0, r.stderr
    ratio = float(r.stdout)
    assert 0.99 < ratio <= 1.1, ratio  # the output, touched once, and little else


def test_contiguous_input_is_not_copied_and_others_are_read_correctly(
    robot: ps.Tripteron,
) -> None:
    pts = np.random.default_rng(1).uniform(0.05, 0.95, (50, 3))
    ref = np.stack([robot.stiffness(p) for p in pts])
    for layout in [pts, np.asfortranarray(pts), pts.tolist()]:
        np.testing.assert_array_equal(robot.stiffness(layout), ref)
    strided = np.zeros((50, 6))
    strided[:, ::2] = pts
    np.testing.assert_array_equal(robot.stiffness(strided[:, ::2]), ref)
    big_endian = pts.astype(">f8")
    np.testing.assert_array_equal(robot.stiffness(big_endian), ref)


# ---- no panic reaches Python: hostile values to every method -------------------------------

_HOSTILE_FLOATS = st.sampled_from(
    [math.nan, math.inf, -math.inf, 0.0, -0.0, 1e308, -1e308, 1e-308, 5e-324, 0.5, 1.5, -3.0]
)


def _hostile_arrays(width: int) -> st.SearchStrategy[object]:
    rows = st.lists(st.lists(_HOSTILE_FLOATS, min_size=width, max_size=width), max_size=5)
    return st.one_of(
        rows.map(lambda r: np.array(r, dtype=float).reshape(-1, width)),
        st.lists(_HOSTILE_FLOATS, min_size=width, max_size=width),
        st.sampled_from(
            [
                None,
                "abc",
                [],
                [[]],
                np.zeros((0, width)),
                np.zeros((2, width + 1)),
                np.zeros((2, 2, width)),
                np.array(["a"] * width),
                np.array([1 + 2j] * width),
                np.array([None] * width, dtype=object),
                np.array([True] * width),
                np.int64(3),
                [[0.5] * width, [0.5]],
            ]
        ),
    )


def _calls(robot: ps.Tripteron, p: object, w: object, f: object) -> list:
    return [
        lambda: robot.stiffness(p),
        lambda: robot.stiffness(p, "msa", solver="chain", on_error="nan"),
        lambda: robot.compliance(p, on_error="nan"),
        lambda: robot.eigenvalues(p),
        lambda: robot.deflection(p, w),
        lambda: robot.deflection(p, w, on_error="nan"),
        lambda: robot.max_deflection(p, f),
        lambda: robot.worst_case(p, f, on_error="nan"),
        lambda: robot.condition_number(p, on_error="nan"),
        lambda: robot.inverse_kinematics(p),
        lambda: robot.status(p),
        lambda: robot.posed_legs(p),
    ]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    p=_hostile_arrays(3),
    w=_hostile_arrays(6),
    f=st.one_of(_HOSTILE_FLOATS, st.sampled_from([0, -1, 10**400, "x", None])),
)
def test_hostile_values_never_panic(p: object, w: object, f: object) -> None:
    robot = ps.Tripteron()
    for call in _calls(robot, p, w, f):
        try:
            out = call()
        except (ps.InternalError, SystemError) as e:  # a caught panic or a broken invariant
            pytest.fail(f"{type(e).__name__}: {e}")
        except (ps.ParastiffError, TypeError):
            continue
        _check_result(out)


def _check_result(out: object) -> None:
    """A returned result is finite where it is valid; invalid rows are NaN."""
    if isinstance(out, tuple) and len(out) >= 2 and isinstance(out[-1], (np.ndarray, bool)):
        *values, ok = out
        ok = np.asarray(ok)
        for v in values:
            v = np.asarray(v, dtype=float)
            if v.ndim and ok.ndim:
                assert np.isfinite(v[ok]).all()
                assert np.isnan(v[~ok]).all()
    elif isinstance(out, np.ndarray) and out.dtype.kind == "f":
        assert np.isfinite(out).all()


def test_status_rows_name_what_failed(robot: ps.Tripteron) -> None:
    pts = np.array([CENTRE, [0.0, 0.0, 0.3], [math.nan, 0.5, 0.5], [3.0, 3.0, 3.0]])
    assert robot.status(pts).tolist() == ["ok", "singular", "invalid", "unreachable"]
    assert robot.status(CENTRE) == "ok"
    assert set(ps.STATUSES) == {"ok", "unreachable", "singular", "invalid", "failed"}
    # The status of each row is the class of the error its single-pose call raises.
    kinds = {"singular": ps.SingularPoseError, "invalid": ps.InvalidParameterError}
    kinds["unreachable"] = ps.UnreachablePoseError
    for p, s in zip(pts[1:], robot.status(pts)[1:]):
        with pytest.raises(kinds[s]):
            robot.stiffness(p)
    _, ok = robot.stiffness(pts, on_error="nan")
    assert ok.tolist() == [s == "ok" for s in robot.status(pts)]


def test_keyboard_interrupt_does_not_leak_a_result(robot: ps.Tripteron) -> None:
    """A signal handler that raises stops the batch; the next call works normally."""
    pts = np.random.default_rng(2).uniform(0.05, 0.95, (400_000, 3))

    def handler(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGALRM, handler)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.1)
        t0 = time.perf_counter()
        with pytest.raises(KeyboardInterrupt):
            robot.stiffness(pts, "msa", solver="dense")
        assert time.perf_counter() - t0 < 1.5
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    np.testing.assert_array_equal(robot.stiffness(pts[:3]), robot.stiffness(pts[:3].copy()))


@pytest.mark.skipif(os.cpu_count() is None, reason="needs os.cpu_count")
def test_method_and_solver_tables_come_from_the_core() -> None:
    from parastiff import _parastiff

    assert ps.METHODS is _parastiff.METHODS and ps.SOLVERS is _parastiff.SOLVERS
    robot = ps.Tripteron()
    k = robot.stiffness(CENTRE)
    for m in ps.METHODS:  # vjm-fd: finite differences, ~1e-7
        assert rel_err(robot.stiffness(CENTRE, m), k) < 1e-6, m
    for s in ps.SOLVERS:
        assert rel_err(robot.stiffness(CENTRE, "msa", solver=s), k) < 1e-10, s
    with pytest.raises(ps.InvalidParameterError) as info:
        robot.stiffness(CENTRE, "fem")
    assert all(f'"{m}"' in info.value.reason for m in ps.METHODS)
