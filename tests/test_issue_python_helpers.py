"""Issue 10, item 12 (and issue 9): the Python map helpers on hostile input.

Before: ``pose_flags(r, [[nan, 0, 0]])`` said "ok"; ``pose_flags(r, None)`` and shape (3, 2)
raised ``IndexError``; ``grid(1.5)`` silently became 1; ``deflection_map(..., chunk_size=0)``
or ``-5`` were accepted; ``pose_flags`` re-derived the Tripteron's geometry in Python (with a
fallback to 0.75 m links for a robot without ``link_lengths``) and ``_call_batched`` labelled
every failure of the core "singular". Now: typed errors, and every flag comes from the core.
"""

from __future__ import annotations

import numpy as np
import pytest

import parastiff as ps
from parastiff.pose_status import FLAGS, pose_flags

FX = [1000.0, 0, 0, 0, 0, 0]


class Delegate:
    """A robot with only the batch API (no ``link_lengths`` attribute, no geometry)."""

    def __init__(self, robot):
        self._r = robot

    def stiffness(self, *a, **kw):
        return self._r.stiffness(*a, **kw)

    def deflection(self, *a, **kw):
        return self._r.deflection(*a, **kw)

    def worst_case(self, *a, **kw):
        return self._r.worst_case(*a, **kw)

    def inverse_kinematics(self, *a, **kw):
        return self._r.inverse_kinematics(*a, **kw)


@pytest.mark.parametrize("bad", [[np.nan, 0.0, 0.0], [0.5, np.inf, 0.5], [0.5, 0.5, -np.inf]])
def test_non_finite_points_are_invalid_not_ok(robot, bad):
    codes = pose_flags(robot, [[0.5, 0.5, 0.5], bad, [0.0, 0.0, 0.5]])
    assert [FLAGS[c] for c in codes] == ["ok", "invalid", "singular"]


@pytest.mark.parametrize(
    "points", [None, np.zeros((3, 2)), np.zeros((2, 3, 3)), "abc", [[0.5, 0.5]], np.zeros(4)]
)
def test_bad_points_raise_invalid_parameter(robot, points):
    with pytest.raises(ps.InvalidParameterError) as e:
        pose_flags(robot, points)
    assert isinstance(e.value, ps.ParastiffError)
    assert e.value.name == "points"
    with pytest.raises(ps.InvalidParameterError):
        ps.deflection_map(robot, points, FX)


@pytest.mark.parametrize("n", [1.5, 2.0, "3", True, (2, 2.5, 2), 0, -3, None])
def test_grid_counts_must_be_integers(n):
    with pytest.raises(ps.InvalidParameterError, match=r"integer|at least 1|3 values"):
        ps.grid(n)


def test_grid_accepts_numpy_integers():
    assert ps.grid(np.int64(3)).size == 27
    assert ps.Grid.cube((np.int32(2), 3, 1)).shape == (2, 3, 1)


@pytest.mark.parametrize("chunk", [0, -5, 1.5, True, "10"])
def test_chunk_size_must_be_a_positive_integer(robot, chunk):
    with pytest.raises(ps.InvalidParameterError, match="chunk_size"):
        ps.deflection_map(robot, ps.grid(2), FX, chunk_size=chunk)
    with pytest.raises(ps.InvalidParameterError, match="chunk_size"):
        ps.worst_case_map(robot, ps.grid(2), chunk_size=chunk)


@pytest.mark.parametrize("links", [(0.4, 0.4), (0.75, 0.5), (0.3, 0.9)])
def test_flags_come_from_the_core_not_from_python_geometry(links):
    """A robot without ``link_lengths``: the flags are still the core's (no 0.75 m fallback)."""
    core = ps.Tripteron(link_lengths=links)
    pts = ps.grid(7).points
    codes = pose_flags(Delegate(core), pts)
    assert np.count_nonzero(codes) > 0
    for i in range(pts.shape[0]):
        try:
            core.inverse_kinematics(pts[i])
            expected = "ok"
        except ps.SingularPoseError:
            expected = "singular"
        except ps.UnreachablePoseError:
            expected = "unreachable"
        assert FLAGS[codes[i]] == expected, (pts[i], links)


def test_status_method_is_used_when_present():
    class WithStatus(Delegate):
        def status(self, points, orientation=None):
            n = np.asarray(points).shape[0]
            return np.array(["ok", "unreachable", "singular", "invalid"] * n)[:n]

        def inverse_kinematics(self, *a, **kw):
            raise AssertionError("the status is the core's: no IK pass when status exists")

    codes = pose_flags(WithStatus(ps.Tripteron()), np.full((6, 3), 0.5))
    assert [FLAGS[c] for c in codes] == [
        "ok",
        "unreachable",
        "singular",
        "invalid",
        "ok",
        "unreachable",
    ]


def test_an_unknown_status_is_an_error_not_a_flag():
    class Odd(Delegate):
        def status(self, points, orientation=None):
            return np.array(["maybe"] * np.asarray(points).shape[0])

    with pytest.raises(ps.ParastiffError, match="unknown pose status"):
        pose_flags(Odd(ps.Tripteron()), [[0.5, 0.5, 0.5]])


class FailsAt(Delegate):
    """The core's stiffness fails (SingularSystemError) at x > 0.6 though the IK succeeds."""

    def deflection(self, points, wrench, *a, on_error="raise", **kw):
        p = np.atleast_2d(points)
        bad = p[:, 0] > 0.6
        if on_error == "raise":
            if bad.any():
                raise ps.SingularSystemError("assembled structure is singular", method="vjm")
            return self._r.deflection(points, wrench, *a, **kw)
        vals, why = self._r.deflection(p, wrench, *a, on_error=on_error, **kw)
        vals[bad] = np.nan
        if on_error == "status":  # the core names the reason of each row
            return vals, np.where(bad & (why == "ok"), "failed", why)
        if on_error == "code":  # the same as codes, as the maps ask for them
            ok, failed = FLAGS.index("ok"), FLAGS.index("failed")
            return vals, np.where(bad & (why == ok), failed, why).astype(np.uint8)
        return vals, why & ~bad


def test_a_failing_solve_is_flagged_failed_not_singular():
    robot = FailsAt(ps.Tripteron())
    g = ps.grid(6)
    m = ps.deflection_map(robot, g, FX, chunk_size=50)
    p = g.points
    kinematic = np.array([FLAGS[c] for c in pose_flags(ps.Tripteron(), p)])
    expected = np.where((kinematic == "ok") & (p[:, 0] > 0.6), "failed", kinematic)
    np.testing.assert_array_equal(m.flags, expected)
    assert m.counts["failed"] == np.count_nonzero(expected == "failed") > 0
    assert np.all(np.isnan(m.twists[m.flags == "failed"]))
    ok = m.valid
    np.testing.assert_array_equal(m.twists[ok], ps.Tripteron().deflection(p[ok], FX))


def test_counts_keep_their_keys_and_add_rare_flags_only_when_present(robot):
    m = ps.deflection_map(robot, ps.grid(3), FX)
    assert list(m.counts) == ["ok", "singular", "unreachable"]
    f = ps.deflection_map(FailsAt(robot), ps.grid(3), FX)
    assert list(f.counts) == ["ok", "singular", "unreachable", "failed"]


def test_vjm_ignores_a_solver_and_msa_checks_it_in_the_core(robot):
    a = ps.deflection_map(robot, ps.grid(3), FX, method="vjm", solver="dense")
    assert a.solver is None
    with pytest.raises(ps.InvalidParameterError, match="solver"):
        ps.deflection_map(robot, ps.grid(3), FX, method="msa-dense", solver="sparse")
