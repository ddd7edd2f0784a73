"""Deflection maps (parastiff.maps) against the batched API and the paper's claims."""

from __future__ import annotations

import numpy as np
import pytest

import parastiff as ps
from parastiff.map_result import CSV_HEADER
from parastiff.pose_status import FLAGS, pose_flags

FX = np.array([1000.0, 0, 0, 0, 0, 0])
FZ = np.array([0, 0, 1000.0, 0, 0, 0])


@pytest.fixture(scope="module")
def robot():
    return ps.Tripteron()


# ---------------------------------------------------------------- grids
def test_grid_order_shape_and_boundary():
    g = ps.grid(3)
    assert g.shape == (3, 3, 3)
    assert g.size == 27
    p = g.points
    assert p.shape == (27, 3)
    np.testing.assert_array_equal(p[0], [0, 0, 0])
    np.testing.assert_array_equal(p[1], [0, 0, 0.5])  # z fastest, like the core's workspace::grid
    np.testing.assert_array_equal(p[3], [0, 0.5, 0])
    np.testing.assert_array_equal(p[-1], [1, 1, 1])  # the boundary is included
    assert ps.grid(21).size == 9261


def test_paper_grid_is_the_interior_grid():
    g = ps.paper_grid()
    assert g.shape == (9, 9, 9)
    np.testing.assert_allclose(g.x, np.linspace(0.1, 0.9, 9))
    assert ps.Grid.paper().size == 729


def test_grid_ranges_and_errors():
    g = ps.Grid.cube((2, 3, 1), lo=(0.1, 0.2, 0.5), hi=(0.3, 0.4, 0.5))
    assert g.shape == (2, 3, 1)
    np.testing.assert_allclose(g.y, [0.2, 0.3, 0.4])
    for bad in (dict(n=0), dict(lo=1.0, hi=0.0), dict(lo=(0, 0), hi=1.0), dict(lo=float("nan"))):
        with pytest.raises(ValueError, match=r"grid|lo"):
            ps.Grid.cube(**bad)


# ---------------------------------------------------------------- geometry and flags
def test_flags_mark_the_folding_edges(robot):
    g = ps.grid(5)
    codes = pose_flags(robot, g.points)
    p = g.points
    on_edge = (
        ((p[:, 0] == 0) & (p[:, 1] == 0))
        | ((p[:, 0] == 0) & (p[:, 2] == 1))
        | ((p[:, 1] == 1) & (p[:, 2] == 0))
    )
    np.testing.assert_array_equal(codes != 0, on_edge)
    assert {FLAGS[c] for c in codes} == {"ok", "singular"}


@pytest.mark.parametrize(
    "params",
    [
        dict(),
        dict(link_lengths=(0.4, 0.4)),
        dict(link_lengths=(0.75, 0.5)),
        dict(link_lengths=(0.5, 0.7)),
    ],
)
def test_flags_agree_with_the_core(params):
    """The Python pre-check classifies exactly the poses the core rejects, with the same error."""
    robot = ps.Tripteron(**params)
    pts = ps.grid(7).points
    codes = pose_flags(robot, pts)
    _, ok = robot.stiffness(pts, method="vjm", on_error="nan")
    np.testing.assert_array_equal(np.asarray(ok, dtype=bool), codes == 0)
    for name, exc in (("singular", ps.SingularPoseError), ("unreachable", ps.UnreachablePoseError)):
        for i in np.flatnonzero(codes == FLAGS.index(name))[:5]:
            with pytest.raises(exc):
                robot.stiffness(pts[i], method="vjm")


# ---------------------------------------------------------------- maps vs the API
def test_deflection_map_matches_the_api(robot):
    g = ps.grid(6)
    m = ps.deflection_map(robot, g, FX, method="vjm")
    assert m.points.shape == (216, 3)
    assert m.twists.shape == (216, 6)
    assert m.deflection.shape == (216,)
    v = m.valid
    assert v.sum() == 216 - 17  # 3 edges of 6 points; (0, 0, 1) is on two of them
    assert np.all(np.isnan(m.twists[~v]))
    assert np.all(np.isnan(m.deflection[~v]))
    t = robot.deflection(g.points[v], FX, method="vjm")
    np.testing.assert_allclose(m.twists[v], t, rtol=1e-13, atol=0)
    np.testing.assert_allclose(m.deflection[v], np.linalg.norm(t[:, :3], axis=1), rtol=1e-13)
    assert set(m.flags.tolist()) == {"ok", "singular"}
    assert m.load == "F = 1000 N along +X"


def test_worst_case_map_matches_the_api(robot):
    g = ps.grid(5)
    for method in ("vjm", "msa"):
        m = ps.worst_case_map(robot, g, 1000.0, method=method)
        v = m.valid
        ref = robot.max_deflection(g.points[v], force=1000.0, method=method)
        np.testing.assert_allclose(m.deflection[v], ref, rtol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(m.directions[v], axis=1), 1.0, rtol=1e-12)
        # the twist is the one under the worst-direction force, and its size is the deflection
        t = robot.deflection(
            g.points[v],
            np.hstack([1000.0 * m.directions[v], np.zeros((v.sum(), 3))]),
            method=method,
        )
        np.testing.assert_allclose(m.twists[v], t, rtol=1e-9, atol=1e-15)
        np.testing.assert_allclose(
            np.linalg.norm(m.twists[v, :3], axis=1), m.deflection[v], rtol=1e-12
        )


def test_vjm_equals_msa_on_maps(robot):
    g = ps.grid(5)
    for wrench in (FX, FZ, [100.0, -200.0, 300.0, 10.0, -20.0, 5.0]):
        a = ps.deflection_map(robot, g, wrench, method="vjm")
        for solver in ("dense", "sparse", "chain"):
            b = ps.deflection_map(robot, g, wrench, method="msa", solver=solver)
            d = a.difference(b)
            assert np.nanmax(d.deflection) <= 1e-11 * np.nanmax(a.deflection)
    w = ps.worst_case_map(robot, g, method="vjm").difference(
        ps.worst_case_map(robot, g, method="msa")
    )
    assert np.nanmax(w.deflection) <= 1e-11 * 2e-3


def test_chunks_and_progress_give_the_same_map(robot):
    g = ps.grid(6)
    seen = []
    a = ps.deflection_map(robot, g, FZ)
    b = ps.deflection_map(robot, g, FZ, chunk_size=37, progress=seen.append)
    np.testing.assert_array_equal(a.twists, b.twists)
    np.testing.assert_array_equal(a.flags, b.flags)
    assert sum(seen) == g.size
    assert len(seen) == -(-g.size // 37)


def test_cube_centre_and_parameters(robot):
    m = ps.deflection_map(robot, ps.grid(3), FX)
    centre = np.flatnonzero(np.all(m.points == 0.5, axis=1))[0]
    assert m.deflection[centre] == pytest.approx(1000 * 1.203e-6, rel=1e-3)  # conventions.md
    stiff = ps.deflection_map(ps.Tripteron(actuator_stiffness=1e7), ps.grid(3), FX)
    assert stiff.deflection[centre] < 0.5 * m.deflection[centre]


def test_points_array_and_single_point(robot):
    m = ps.deflection_map(robot, [0.5, 0.5, 0.5], FZ)
    assert m.points.shape == (1, 3)
    assert m.grid is None
    assert m.valid.all()
    with pytest.raises(ValueError, match="Grid"):
        m.plot_slices()


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda r: ps.deflection_map(r, ps.grid(2), [1.0, 2.0, 3.0]), "wrench"),
        (lambda r: ps.deflection_map(r, ps.grid(2), [np.nan, 0, 0, 0, 0, 0]), "wrench"),
        (lambda r: ps.deflection_map(r, ps.grid(2), FX, method="fem"), "method"),
        (lambda r: ps.deflection_map(r, ps.grid(2), FX, method="msa", solver="magic"), "solver"),
        (lambda r: ps.deflection_map(r, [[0.5, np.inf, 0.5]], FX), "finite"),
        (lambda r: ps.deflection_map(r, np.zeros((4, 2)), FX), "shape"),
        (lambda r: ps.worst_case_map(r, ps.grid(2), force=-1.0), "force"),
    ],
)
def test_bad_input_raises_value_error(robot, call, match):
    with pytest.raises(ValueError, match=match):
        call(robot)


# ---------------------------------------------------------------- output
def test_csv_and_npz(robot, tmp_path):
    m = ps.deflection_map(robot, ps.grid(4), FZ, name="fz")
    path = m.to_csv(tmp_path / "m.csv")
    lines = path.read_text().splitlines()
    # every column named with its unit; the rotations too (issue 25)
    assert (
        lines[0]
        == CSV_HEADER
        == ("x_m,y_m,z_m,dx_m,dy_m,dz_m,rx_rad,ry_rad,rz_rad,deflection_m,flag")
    )
    assert len(lines) == 1 + 64
    rows = [line.split(",") for line in lines[1:]]
    assert {r[-1] for r in rows} <= set(FLAGS)
    data = np.array([[float(c) for c in r[:-1]] for r in rows])
    np.testing.assert_array_equal(data[:, :3], m.points)
    np.testing.assert_array_equal(data[:, 3:9], m.twists)  # full precision round trip
    np.testing.assert_array_equal(data[:, 9], m.deflection)
    ok = m.valid
    t = robot.deflection(m.points[ok], FZ)  # the rotations are the core's, not recomputed
    np.testing.assert_array_equal(data[ok, 6:9], t[:, 3:])
    assert np.isnan(data[~ok, 3:10]).all()
    z = np.load(m.to_npz(tmp_path / "m.npz"), allow_pickle=False)
    np.testing.assert_array_equal(z["twists"], m.twists)
    np.testing.assert_array_equal(z["flags"], m.flags)
    np.testing.assert_array_equal(z["grid_z"], m.grid.z)


def test_describe_min_max(robot):
    m = ps.worst_case_map(robot, ps.paper_grid())
    d = m.describe()
    assert d["flags"] == {"ok": 729, "singular": 0, "unreachable": 0}
    assert d["max"]["value_m"] == pytest.approx(np.max(m.deflection))
    i = int(np.argmax(m.deflection))
    assert d["max"]["at"] == pytest.approx(m.points[i].tolist())
    assert "DeflectionMap('worst'" in repr(m)


def test_plots_are_figures(robot, tmp_path):
    from matplotlib.figure import Figure

    m = ps.worst_case_map(robot, ps.grid(4))
    fig = m.plot(tmp_path / "a.png")
    assert isinstance(fig, Figure)
    assert (tmp_path / "a.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    fig2 = m.plot_slices(tmp_path / "b.png")
    assert isinstance(fig2, Figure)
    assert len([a for a in fig2.axes if a.get_visible()]) >= 4
    assert (tmp_path / "b.png").stat().st_size > 1000


# ---------------------------------------------------------------- any robot, any orientation
class Oriented:
    """A Tripteron that takes ``orientation=`` and checks it row by row.

    Row ``i``'s orientation must be the rotation about z by the angle ``x_i`` (rad) of its
    own point, so a map that slices the orientations wrongly (chunks, regular subsets, the
    worst-case pass) fails loudly; the values are the Tripteron's.
    """

    def __init__(self):
        self.r = ps.Tripteron()
        self.seen = 0

    @staticmethod
    def rotation(angle):
        c, s = np.cos(angle), np.sin(angle)
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

    def _check(self, points, orientation):
        p = np.atleast_2d(points)
        o = np.asarray(orientation, dtype=float)
        o = np.broadcast_to(o, (p.shape[0], 3, 3)) if o.ndim == 2 else o
        assert o.shape == (p.shape[0], 3, 3)
        for pi, oi in zip(p, o):
            np.testing.assert_allclose(oi, self.rotation(pi[0]), atol=1e-15)
        self.seen += p.shape[0]

    def stiffness(self, points, method="vjm", *, orientation=None, **kw):
        # the maps' zero-row argument check passes one (3, 3) orientation, as the core takes
        assert np.size(points) or orientation is None or np.shape(orientation) == (3, 3)
        if np.size(points):
            self._check(points, orientation)
        return self.r.stiffness(points, method, **kw)

    def inverse_kinematics(self, points, *, orientation=None, **kw):
        self._check(points, orientation)
        return self.r.inverse_kinematics(points, **kw)

    def deflection(self, points, wrench, method="vjm", *, orientation=None, **kw):
        self._check(points, orientation)
        return self.r.deflection(points, wrench, method, **kw)

    def worst_case(self, points, force=1000.0, method="vjm", *, orientation=None, **kw):
        self._check(points, orientation)
        return self.r.worst_case(points, force, method, **kw)


def test_per_point_orientations_follow_their_points_through_chunks():
    robot = Oriented()
    g = ps.grid(5)
    rots = np.array([Oriented.rotation(x) for x in g.points[:, 0]])
    m = ps.deflection_map(robot, g, FX, orientation=rots, chunk_size=7)
    ref = ps.deflection_map(ps.Tripteron(), g, FX)
    np.testing.assert_array_equal(m.flags, ref.flags)
    np.testing.assert_array_equal(m.twists, ref.twists)
    np.testing.assert_array_equal(m.orientation, rots)
    w = ps.worst_case_map(robot, g, orientation=rots, chunk_size=11)
    np.testing.assert_array_equal(w.deflection, ps.worst_case_map(ps.Tripteron(), g).deflection)
    # One native call per chunk, each point posed once by each map (no status pre-pass).
    assert robot.seen == 2 * g.size


def test_one_orientation_for_every_point_and_rotation_objects():
    class AsMatrix:
        def as_matrix(self):
            return Oriented.rotation(0.5)

    robot = Oriented()
    pts = np.column_stack([np.full(4, 0.5), np.linspace(0.2, 0.8, 4), np.full(4, 0.4)])
    m = ps.deflection_map(robot, pts, FZ, orientation=AsMatrix())
    np.testing.assert_array_equal(m.twists, ps.Tripteron().deflection(pts, FZ))
    np.testing.assert_array_equal(m.orientation, Oriented.rotation(0.5))


@pytest.mark.parametrize("bad", [np.eye(2), np.zeros((3, 3, 3)), "up"])
def test_bad_orientation_shapes_raise(robot, bad):
    with pytest.raises(ps.InvalidParameterError, match="orientation"):
        ps.deflection_map(Oriented(), ps.grid(2), FX, orientation=bad)


@pytest.mark.skipif(not hasattr(ps, "Model"), reason="needs ps.Model (bindings)")
@pytest.mark.parametrize("preset", ["gough-stewart", "tripteron", "tripteron-platform"])
def test_maps_of_every_preset_match_its_batch_api(preset):
    from parastiff.model_source import model_workspace

    robot = ps.Model.preset(preset)
    ws = model_workspace(robot)
    g = ps.grid(4, ws["min"], ws["max"]) if ws else ps.grid(4)
    m = ps.deflection_map(robot, g, FZ, chunk_size=9)
    status = np.asarray(robot.status(g.points))
    np.testing.assert_array_equal(m.flags, status)
    ok = m.valid
    assert ok.any()
    np.testing.assert_array_equal(m.twists[ok], robot.deflection(g.points[ok], FZ))
    w = ps.worst_case_map(robot, g)
    np.testing.assert_allclose(w.deflection[ok], robot.max_deflection(g.points[ok]), rtol=1e-12)


# ---------------------------------------------------------------- one native call
@pytest.mark.parametrize("name", ["tripteron", "gough-stewart"])
def test_a_map_is_its_batch_call_to_the_bit(name):
    """A map is the numbers and status codes of one batch call over its points (no posing
    pass before it, no second stiffness for the worst case's twist)."""
    if name == "tripteron":
        robot, g = ps.Tripteron(), ps.grid(7)
    else:
        robot, g = ps.Model.preset(name), ps.Grid.cube(5, lo=(-0.1, -0.1, 0.75), hi=(0.1, 0.1, 0.9))
    pts = g.points
    w = np.array([100.0, -50.0, 1000.0, 5.0, 0.0, -3.0])
    m = ps.deflection_map(robot, g, w)
    t, codes = robot.deflection(pts, w, on_error="code")
    np.testing.assert_array_equal(m.twists, t)
    np.testing.assert_array_equal(m.status, codes)
    assert m.status.dtype == np.uint8
    np.testing.assert_array_equal(m.deflection, np.linalg.norm(t[:, :3], axis=1))
    worst = ps.worst_case_map(robot, g, 500.0, method="msa")
    d, u, codes = robot.worst_case(pts, 500.0, method="msa", on_error="code")
    np.testing.assert_array_equal(worst.deflection, d)
    np.testing.assert_array_equal(worst.directions, u)
    np.testing.assert_array_equal(worst.status, codes)
    ok = codes == 0
    wr = np.zeros((ok.sum(), 6))
    wr[:, :3] = 500.0 * u[ok]
    np.testing.assert_array_equal(worst.twists[ok], robot.deflection(pts[ok], wr, method="msa"))


def test_a_finite_twist_never_shows_an_infinite_deflection():
    """Issue 24, A7: under a 1e300 N load the twists are finite but ``‖[dx, dy, dz]‖`` of
    their squares overflowed, and the map showed ``inf`` on ``ok`` rows."""
    robot = ps.Tripteron()
    g = ps.grid(4)
    w = np.array([1e300, 1e300, 1e300, 0.0, 0.0, 0.0])
    m = ps.deflection_map(robot, g, w)
    ok = m.valid
    assert ok.any() and np.all(np.isfinite(m.twists[ok]))
    import math

    reference = [math.hypot(*row[:3]) for row in m.twists[ok]]  # overflow-free
    np.testing.assert_allclose(m.deflection[ok], reference, rtol=1e-15)
