"""Why a row failed comes from the core: ``on_error="status"`` and the map helpers over it.

Before: with ``on_error="nan"`` the bindings returned only a yes/no mask, so
``pose_status._classify`` re-ran every failing row alone in Python to recover its typed error.
Now each batch method takes ``on_error="status"`` and returns the core's status name of every
row (the names of ``ps.STATUSES``), and the map helpers never re-run a row.

The reference for each row's reason is independent of the status path: the typed exception
the same row raises alone with ``on_error="raise"``, and the geometry of the points (a folded
leg, a point beyond the reach ``l1 + l2`` of leg X, a non-finite coordinate).
"""

from __future__ import annotations

import numpy as np
import pytest

import parastiff as ps
from parastiff.pose_status import FLAGS, pose_flags

OK_POINT = [0.5, 0.5, 0.5]
SINGULAR_POINT = [0.0, 0.0, 0.5]  # on leg Z's actuator line x = y = 0: Z folds (conventions.md)
UNREACHABLE_POINT = [1.6, 0.5, 0.5]  # 1.68 m from legs Y's and Z's lines > l1 + l2 = 1.5 m
INVALID_POINT = [np.nan, 0.0, 0.0]
POINTS = np.array([OK_POINT, SINGULAR_POINT, UNREACHABLE_POINT, INVALID_POINT])
EXPECTED = ["ok", "singular", "unreachable", "invalid"]
FZ = [0.0, 0.0, 1000.0, 0.0, 0.0, 0.0]

# Each batch method as (name, extra positional arguments).
METHODS = [
    ("stiffness", ()),
    ("compliance", ()),
    ("eigenvalues", ()),
    ("condition_number", ()),
    ("deflection", (FZ,)),
    ("max_deflection", (1000.0,)),
    ("worst_case", (1000.0,)),
    ("inverse_kinematics", ()),
]

ERROR_STATUS = {
    ps.SingularPoseError: "singular",
    ps.UnreachablePoseError: "unreachable",
    ps.InvalidParameterError: "invalid",
}


def _robots():
    return [ps.Tripteron(), ps.Model.preset("tripteron")]


def _alone(robot, name, args, point):
    """The reason a row fails when called alone: the class of the error it raises."""
    try:
        getattr(robot, name)(point, *args)
    except ps.ParastiffError as e:
        return ERROR_STATUS.get(type(e), "failed")
    return "ok"


def _line_distances(p):
    """Distances of ``p`` to the actuator lines of legs X (y = 1, z = 0), Y (x = 0, z = 1) and
    Z (x = y = 0), docs/conventions.md "The legs"."""
    x, y, z = p
    return np.array([np.hypot(y - 1, z), np.hypot(x, z - 1), np.hypot(x, y)])


def test_the_geometry_of_the_reference_points():
    reach = sum(ps.Tripteron().link_lengths)
    assert np.all(_line_distances(OK_POINT) < reach) and np.all(_line_distances(OK_POINT) > 0)
    assert _line_distances(SINGULAR_POINT)[2] == 0  # folded leg Z
    assert np.all(_line_distances(SINGULAR_POINT) < reach)
    assert _line_distances(UNREACHABLE_POINT).max() > reach
    assert np.all(_line_distances(UNREACHABLE_POINT) > 0)


@pytest.mark.parametrize("robot", _robots(), ids=["tripteron", "model"])
@pytest.mark.parametrize(("name", "args"), METHODS, ids=[m for m, _ in METHODS])
def test_status_policy_names_each_rows_reason(robot, name, args):
    out = getattr(robot, name)(POINTS, *args, on_error="status")
    status = out[-1]
    assert status.shape == (len(POINTS),)
    assert status.tolist() == EXPECTED
    assert status.tolist() == [_alone(robot, name, args, p) for p in POINTS]
    assert set(status.tolist()) <= set(ps.STATUSES)
    # Failing rows are NaN in every output; the valid row is the raise-policy value.
    raised = getattr(robot, name)(POINTS[:1], *args)
    raised = raised if isinstance(raised, tuple) else (raised,)
    for values, exact in zip(out[:-1], raised):
        values = np.asarray(values).reshape(len(POINTS), -1)
        assert np.all(np.isnan(values[1:]))
        np.testing.assert_array_equal(values[0], np.asarray(exact).reshape(-1))


@pytest.mark.parametrize("robot", _robots(), ids=["tripteron", "model"])
def test_one_point_gets_one_status_name(robot):
    values, status = robot.max_deflection(SINGULAR_POINT, on_error="status")
    assert status == "singular" and np.isnan(values)
    values, status = robot.stiffness(OK_POINT, on_error="status")
    assert status == "ok" and values.shape == (6, 6)
    np.testing.assert_array_equal(values, robot.stiffness(OK_POINT))


def test_status_policy_agrees_with_the_nan_mask():
    r = ps.Tripteron()
    g = np.random.default_rng(1).uniform(-0.6, 1.6, (300, 3))  # the cube and beyond reach
    g[:3] = [SINGULAR_POINT, [0.0, 0.3, 1.0], [0.7, 1.0, 0.0]]  # on each actuator line
    _, ok = r.deflection(g, FZ, on_error="nan")
    _, status = r.deflection(g, FZ, on_error="status")
    np.testing.assert_array_equal(ok, status == "ok")
    assert {"singular", "unreachable"} <= set(status.tolist())


def test_a_bad_rotation_row_rejects_the_whole_call():
    """A per-row orientation that is no rotation is an argument error of the call (whatever
    ``on_error``), naming the orientation and why: no row is computed, none is mislabelled."""
    m = ps.Model.preset("tripteron")
    rotations = np.stack([np.eye(3)] * 3)
    rotations[1] = np.diag([1.0, 1.0, -1.0])  # a mirror: orthonormal, det = -1
    points = np.array([OK_POINT, OK_POINT, SINGULAR_POINT])
    for on_error in ("raise", "nan", "status"):
        with pytest.raises(ps.InvalidParameterError) as e:
            m.stiffness(points, orientation=rotations, on_error=on_error)
        assert e.value.name == "orientation"
        assert "det" in e.value.reason and e.value.value == pytest.approx(-1.0)
    rotations[1] = 2 * np.eye(3)  # not orthonormal
    with pytest.raises(ps.InvalidParameterError, match="orthonormal") as e:
        pose_flags(m, points, rotations)
    assert e.value.name == "orientation"
    for bad_row in range(3):  # wherever it is, the whole map raises (maps._check_arguments)
        rotations = np.stack([np.eye(3)] * 3)
        rotations[bad_row] = 2 * np.eye(3)
        with pytest.raises(ps.InvalidParameterError, match="orthonormal") as e:
            ps.deflection_map(m, points, FZ, orientation=rotations)
        assert e.value.name == "orientation"
        with pytest.raises(ps.InvalidParameterError, match="orthonormal"):
            ps.worst_case_map(m, points, orientation=rotations)


def test_pose_flags_take_the_reasons_from_one_core_call():
    """A robot without ``status``: one inverse-kinematics call gives every reason."""
    r = ps.Tripteron()
    calls = []

    class IkOnly:
        def inverse_kinematics(self, points, **kw):
            calls.append(kw.get("on_error"))
            return r.inverse_kinematics(points, **kw)

    codes = pose_flags(IkOnly(), POINTS)
    assert [FLAGS[c] for c in codes] == EXPECTED
    assert calls == ["status"]  # finite rows only, once; no row re-run alone


def test_maps_do_not_rerun_failing_rows():
    """Every batch call of a map covers a whole chunk, and the reasons come with the values
    (as codes): a row the stiffness rejects (here "failed" beyond x = 0.6, as the core reports
    a SingularSystemError) is not re-run alone to find out why, and no row is posed first to
    find its status."""
    r = ps.Tripteron()
    sizes = []

    class Counting:
        def status(self, points, **kw):
            return r.status(points, **kw)

        def stiffness(self, points, *a, **kw):
            return r.stiffness(points, *a, **kw)

        def deflection(self, points, wrench, *a, on_error="raise", **kw):
            sizes.append(np.atleast_2d(points).shape[0])
            assert on_error == "code"
            vals, why = r.deflection(points, wrench, *a, on_error="code", **kw)
            bad = np.atleast_2d(points)[:, 0] > 0.6
            vals[bad] = np.nan
            ok, failed = FLAGS.index("ok"), FLAGS.index("failed")
            return vals, np.where(bad & (why == ok), failed, why).astype(np.uint8)

    g = ps.grid(5)
    m = ps.deflection_map(Counting(), g, FZ, chunk_size=40)
    kinematic = r.status(g.points)
    assert sum(sizes) == g.size and len(sizes) == 4  # 125 / 40
    expected = np.where((kinematic == "ok") & (g.points[:, 0] > 0.6), "failed", kinematic)
    assert np.count_nonzero(expected == "failed") > 0
    np.testing.assert_array_equal(m.flags, expected)


def test_an_unknown_on_error_names_the_four_policies():
    with pytest.raises(ps.InvalidParameterError, match='"raise", "nan", "status" or "code"'):
        ps.Tripteron().stiffness(OK_POINT, on_error="mask")
