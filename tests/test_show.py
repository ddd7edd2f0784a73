"""Drawing a posed mechanism (parastiff.show) from a robot's posed legs.

Two kinds of robots. A fake robot supplies ``posed_legs`` and ``deflection`` in the bindings'
contract (attachment points, joint types, rigid roles), so what is drawn can be asserted
element by element. The shipped models, through the core, check that the drawing puts each
thing where the API says it is: the platform polygon's vertices are the legs' attachment
points (which match the model file's attachment frames), the joints sit where the posed legs
put them and are named by their model-file type, the prismatic travel is as long as the
inverse kinematics' joint value, the deflected platform moves by the core's twist.
"""

from __future__ import annotations

import numpy as np
import pytest

import parastiff as ps
from parastiff import cli, show
from parastiff.show import VIEWS, plot_mechanism

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
ELASTIC = "elastic: actuator or compliant"
needs_models = pytest.mark.skipif(not hasattr(ps, "Model"), reason="needs ps.Model")


def _joint(kind: str, elastic: bool, at, joint_type=None, index=0, axis=(0.0, 0.0, 1.0)) -> dict:
    return {
        "kind": "joint",
        "joint": kind,
        "joint_type": joint_type or kind,
        "joint_index": index,
        "elastic": elastic,
        "start": np.asarray(at, float),
        "end": np.asarray(at, float),
        "axis": np.asarray(axis, float),
    }


def _segment(kind: str, start, end, role=None) -> dict:
    e = {
        "kind": kind,
        "joint": None,
        "elastic": kind == "beam",
        "start": np.asarray(start, float),
        "end": np.asarray(end, float),
        "axis": None,
    }
    if role is not None:
        e["role"] = role
    return e


class FakeRobot:
    """Three legs: a universal joint, an elastic prismatic actuator and its travel, a beam, a
    rigid offset, a beam, a spherical joint at the attachment point, the platform element."""

    name = "fake"

    def __init__(self, twist=(1e-3, 0.0, 2e-3, 0.0, 0.0, 0.01)):
        self.twist = np.asarray(twist, float)
        self.calls: list[tuple] = []

    def geometry(self, p):
        """Per leg: base, slider end, elbow, offset end, attachment point."""
        out = []
        for base in np.eye(3):
            slider = base + 0.2 * np.roll(base, 1)
            attach = p + 0.1 * (base - p)
            elbow = (slider + attach) / 2 + 0.1
            out.append((base, slider, elbow, elbow + np.array([0.0, 0.0, 0.05]), attach))
        return out

    def posed_legs(self, point, orientation=None):
        self.calls.append(("posed_legs", np.asarray(point).tolist(), orientation))
        p = np.asarray(point, float)
        legs = []
        for i, (base, slider, elbow, offset, attach) in enumerate(self.geometry(p)):
            legs.append(
                {
                    "name": "XYZ"[i],
                    "attachment": attach,
                    "elements": [
                        _joint("revolute", False, base, "universal", 0, (1, 0, 0)),
                        _joint("revolute", False, base, "universal", 0, (0, 1, 0)),
                        _joint("prismatic", True, base, index=1),
                        _segment("rigid", base, slider, "travel"),
                        _segment("beam", slider, elbow),
                        _segment("rigid", elbow, offset, "offset"),
                        _segment("beam", offset, attach),
                        *(_joint("revolute", False, attach, "spherical", 2) for _ in range(3)),
                        _segment("rigid", attach, p, "platform"),
                    ],
                }
            )
        return legs

    def deflection(self, points, wrench, method="vjm", **kw):
        self.calls.append(("deflection", np.asarray(points).tolist(), list(wrench), method, kw))
        return self.twist.copy()


P = np.array([0.5, 0.5, 0.5])


def _lines(ax, label=None):
    return [ln for ln in ax.lines if label is None or ln.get_label() == label]


def _xyz(line) -> np.ndarray:
    return np.column_stack(line.get_data_3d())


def _legend(ax) -> list[str]:
    return [t.get_text() for t in ax.get_legend().get_texts()]


def _same_points(a, b, atol=1e-12) -> None:
    """``a`` and ``b`` hold the same points, in any order."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    order = lambda x: x[np.lexsort(np.round(x, 9).T[::-1])]  # noqa: E731
    np.testing.assert_allclose(order(a), order(b), atol=atol, rtol=0)


def test_each_joint_is_drawn_once_by_its_type():
    robot = FakeRobot()
    ax = plot_mechanism(robot, P)
    geo = robot.geometry(P)
    universal = _lines(ax, "universal joint (passive)")[0]
    spherical = _lines(ax, "spherical joint (passive)")[0]
    prismatic = _lines(ax, f"prismatic joint ({ELASTIC})")[0]
    assert {universal.get_marker(), spherical.get_marker(), prismatic.get_marker()} == {
        show.JOINT_MARKERS[k] for k in ("universal", "spherical", "prismatic")
    }
    _same_points(_xyz(universal), [g[0] for g in geo])  # one marker per joint, not per DOF
    _same_points(_xyz(spherical), [g[4] for g in geo])
    _same_points(_xyz(prismatic), [g[0] for g in geo])
    assert universal.get_markerfacecolor() == spherical.get_markerfacecolor() == "white"
    assert prismatic.get_markerfacecolor() != "white"
    assert not [t for t in _legend(ax) if t.startswith("revolute joint")]
    # the universal joints' two axes, as short segments through their centres
    axes = [ln for ln in ax.lines if ln.get_color() == "black" and len(ln.get_xdata()) == 2]
    axes = [_xyz(ln) for ln in axes if np.allclose(_xyz(ln).mean(axis=0), geo[0][0])]
    dirs = sorted(
        tuple(np.round(np.abs(a[1] - a[0]) / np.linalg.norm(a[1] - a[0]), 12)) for a in axes
    )
    assert dirs == [(0.0, 1.0, 0.0), (1.0, 0.0, 0.0)]


def test_travel_offsets_beams_and_platform_are_drawn_by_role():
    robot = FakeRobot()
    ax = plot_mechanism(robot, P)
    geo = robot.geometry(P)
    beams = [ln for ln in ax.lines if ln.get_linewidth() >= 4]
    assert len(beams) == 6  # two beams per leg, thick
    assert {ln.get_color() for ln in beams} == {"C0", "C1", "C2"}  # one colour per leg
    travel = [ln for ln in ax.lines if ln.get_linestyle() == "--"]
    _same_points(np.vstack([_xyz(ln) for ln in travel]), [x for g in geo for x in g[:2]])
    assert "prismatic travel" in _legend(ax)
    assert all(ln.get_color() in ("C0", "C1", "C2") for ln in travel)
    offsets = [ln for ln in ax.lines if ln.get_color() == "0.45"]
    _same_points(np.vstack([_xyz(ln) for ln in offsets]), [x for g in geo for x in g[2:4]])
    assert "rigid offset" in _legend(ax)
    ring = _xyz(_lines(ax, "platform")[0])
    assert ring.shape == (4, 3)  # a closed triangle through the three attachment points
    np.testing.assert_array_equal(ring[0], ring[-1])
    _same_points(ring[:3], [g[4] for g in geo])
    legend = _legend(ax)
    assert {"leg X (beams)", "leg Y (beams)", "leg Z (beams)", "platform point"} <= set(legend)
    assert "platform body (attachment → platform point)" in legend
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("x [m]", "y [m]", "z [m]")
    assert not [t for t in legend if "deflect" in t]  # no deflection without a wrench


def test_wrench_draws_the_exaggerated_deflection_with_its_scale():
    robot = FakeRobot()
    ax = plot_mechanism(robot, P, wrench=[0, 0, 1000, 0, 0, 0], scale=50.0)
    assert robot.calls[-1][0] == "deflection"
    assert robot.calls[-1][2] == [0, 0, 1000, 0, 0, 0]
    d = np.linalg.norm(robot.twist[:3])
    assert f"platform deflection ×50 (|d| = {d * 1e3:.4g} mm)" in _legend(ax)
    moved = _xyz(_lines(ax, "deflected platform ×50")[0])
    base = _xyz(_lines(ax, "platform")[0])
    # every attachment point moves by scale·(d + θ × (a − p)), the small-rotation rigid motion
    expected = base + 50.0 * (robot.twist[:3] + np.cross(robot.twist[3:], base - P))
    np.testing.assert_allclose(moved, expected, atol=1e-12)
    assert _lines(ax, "deflected platform ×50")[0].get_linestyle() == "--"


def test_default_scale_makes_the_arrow_a_fifth_of_the_drawing():
    robot = FakeRobot()
    ax = plot_mechanism(robot, P, wrench=[1, 0, 0, 0, 0, 0])
    label = next(t for t in _legend(ax) if "deflection ×" in t)
    scale = float(label.split("×")[1].split()[0])
    pts = np.array(
        [e[k] for leg in robot.posed_legs(P) for e in leg["elements"] for k in ("start", "end")]
        + [P]
    )
    size = np.max(pts.max(axis=0) - pts.min(axis=0))
    assert scale * np.linalg.norm(robot.twist[:3]) == pytest.approx(0.2 * size, rel=1e-3)


def test_orientation_is_passed_to_the_robot():
    robot = FakeRobot()
    r = np.eye(3)
    plot_mechanism(robot, P, orientation=r, wrench=[1, 0, 0, 0, 0, 0])
    assert robot.calls[0][2] is r
    assert robot.calls[-1][4]["orientation"] is r


@pytest.mark.parametrize(("view", "ortho"), [(name, name != "iso") for name in VIEWS])
def test_named_views(view, ortho):
    ax = plot_mechanism(FakeRobot(), P, view=view)
    assert (ax.azim, ax.elev) == pytest.approx(VIEWS[view])
    assert (ax.name, ax._focal_length == np.inf) == ("3d", ortho)  # orthographic or not


def test_views_by_angles():
    ax = plot_mechanism(FakeRobot(), P, view=(30.0, -20.0))
    assert (ax.azim, ax.elev) == (30.0, -20.0)
    assert show.view_angles("-60, 30") == (-60.0, 30.0)
    assert show.view_angles(" TOP ") == VIEWS["top"]
    assert VIEWS["top"][1] == 90 and VIEWS["front"] == (-90.0, 0.0) and VIEWS["side"] == (0, 0)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"point": [0.5, 0.5]}, "point"),
        ({"point": [np.nan, 0.5, 0.5]}, "point"),
        ({"point": None}, "point"),
        ({"wrench": [1, 2, 3]}, "wrench"),
        ({"scale": -1.0}, "scale"),
        ({"view": "bottom"}, "view"),
        ({"view": (0.0, 91.0)}, "view"),
        ({"view": (np.inf, 0.0)}, "view"),
        ({"view": "10"}, "view"),
        ({"view": 3}, "view"),
    ],
)
def test_bad_arguments_raise_invalid_parameter(kwargs, name):
    args = {"point": P, **kwargs}
    with pytest.raises(ps.InvalidParameterError) as e:
        plot_mechanism(FakeRobot(), **args)
    assert e.value.name == name


def test_a_robot_without_posed_legs_is_a_typed_error():
    with pytest.raises(ps.InvalidParameterError, match="posed_legs"):
        plot_mechanism(object(), P)


def _cli_show(monkeypatch, robot, record, *args):
    """Runs ``parastiff show`` on ``robot``; returns the exit code and the drawn axes."""
    from parastiff.cli import robot_args

    drawn = []

    def keep(*a, **kw):
        drawn.append(plot_mechanism(*a, **kw))
        return drawn[-1]

    monkeypatch.setattr(robot_args, "load_model_source", lambda spec, kw: (robot, record))
    monkeypatch.setattr(show, "plot_mechanism", keep)
    code = cli.main(["show", "--model", "fake.toml", "--at", "0.5,0.5,0.5", *args])
    return code, (drawn[0] if drawn else None)


RECORD = {"name": "fake", "source": "file", "path": "/x/fake.toml", "sha256": "0" * 64}


def test_show_command_writes_a_valid_png(tmp_path, monkeypatch, capsys):
    import matplotlib.image

    robot = FakeRobot()
    out = tmp_path / "sub" / "robot.png"
    args = ("--wrench", "0,0,-1000,0,0,0", "--view", "-60,20", "--out", str(out))
    code, ax = _cli_show(monkeypatch, robot, RECORD, *args)
    assert code == 0, capsys.readouterr().err
    assert out.read_bytes()[:8] == PNG_SIGNATURE
    img = matplotlib.image.imread(out)
    assert min(img.shape[:2]) > 300
    assert float(np.std(img)) > 0.01
    assert robot.calls[-1][2] == [0, 0, -1000, 0, 0, 0]  # the negative value was accepted
    assert (ax.azim, ax.elev) == (-60.0, 20.0)  # so was the negative azimuth
    from PIL import Image

    assert "/x/fake.toml" in Image.open(out).info["Description"]  # the model is recorded


def test_show_title_gives_the_orientation(tmp_path, monkeypatch):
    code, ax = _cli_show(
        monkeypatch, FakeRobot(), RECORD, "--rpy", "0.1,0,-0.2", "--out", str(tmp_path / "a.png")
    )
    assert code == 0
    assert ax.get_title() == "fake [/x/fake.toml] at (0.5, 0.5, 0.5) m, rpy = (0.1, 0, -0.2) rad"
    code, ax = _cli_show(monkeypatch, FakeRobot(), RECORD, "--out", str(tmp_path / "b.png"))
    assert code == 0
    assert ax.get_title().endswith(", rpy = (0, 0, 0) rad (model default)")


@pytest.mark.parametrize("view", ["bottom", "0,91", "1,2,3", "nan,0", ""])
def test_show_refuses_a_bad_view_in_one_line(tmp_path, monkeypatch, capsys, view):
    out = tmp_path / "r.png"
    code, ax = _cli_show(monkeypatch, FakeRobot(), RECORD, f"--view={view}", "--out", str(out))
    err = capsys.readouterr().err
    assert (code, ax) == (2, None)
    assert "--view" in err and "Traceback" not in err
    assert err.count("\n") == 1  # one line
    assert not out.exists()


def test_show_help_lists_the_views(capsys):
    assert cli.main(["show", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "--view" in text and all(name in text for name in VIEWS)


class Hexapod:
    """Six straight legs whose attachment points, in leg order, zig-zag around a hexagon; no
    ``attachment`` key: a third-party robot whose platform is at its legs' last ends."""

    ANGLES = np.radians([0, 180, 60, 240, 120, 300])

    def posed_legs(self, point, orientation=None):
        p = np.asarray(point, float)
        legs = []
        for k, a in enumerate(self.ANGLES):
            attach = p + 0.2 * np.array([np.cos(a), np.sin(a), 0.0])
            base = 0.5 * np.array([np.cos(a + 0.3), np.sin(a + 0.3), 0.0])
            legs.append(
                {
                    "name": f"L{k}",
                    "elements": [
                        {**_joint("revolute", False, base), "joint_type": None},
                        _segment("beam", base, attach),
                        {**_joint("revolute", True, attach), "joint_type": None},
                    ],
                }
            )
        return legs


def test_the_platform_polygon_goes_round_not_across():
    ax = plot_mechanism(Hexapod(), [0.0, 0.0, 1.0])
    ring = _xyz(_lines(ax, "platform")[0])
    assert ring.shape == (7, 3)
    sides = np.linalg.norm(np.diff(ring, axis=0), axis=1)
    np.testing.assert_allclose(sides, 0.2, rtol=1e-12)  # the hexagon's sides, never a diagonal
    assert _lines(ax, f"revolute joint ({ELASTIC})")[0].get_markerfacecolor() != "white"


def test_a_point_platform_has_no_polygon():
    class PointPlatform(FakeRobot):
        def posed_legs(self, point, orientation=None):
            legs = super().posed_legs(point, orientation)
            for leg in legs:  # every leg attaches at the platform point itself
                leg["attachment"] = np.asarray(point, float)
            return legs

    ax = plot_mechanism(PointPlatform(), P, wrench=[0, 0, 1, 0, 0, 0])
    assert not _lines(ax, "platform")
    assert not [ln for ln in ax.lines if ln.get_label().startswith("deflected platform")]
    np.testing.assert_allclose(_xyz(_lines(ax, "platform point")[0]), [P])
    assert any(t.startswith("platform deflection") for t in _legend(ax))


# ------------------------------------------------------- the shipped models, through the core
def _centre(robot) -> np.ndarray:
    from parastiff.model_source import model_workspace

    ws = model_workspace(robot)
    if ws is None:
        return np.array([0.5, 0.5, 0.5])
    return (np.array(ws["min"]) + np.array(ws["max"])) / 2


def _file_legs(robot) -> list[dict]:
    tomllib = pytest.importorskip("tomllib", reason="reading the model file needs Python >= 3.11")
    return tomllib.loads(robot.to_toml())["legs"]


@needs_models
@pytest.mark.parametrize("rpy", [(0.0, 0.0, 0.0), (0.05, -0.08, 0.3)])
def test_gough_stewart_platform_is_the_attachment_points(rpy):
    from parastiff.model_source import rpy_matrix

    robot = ps.Model.preset("gough-stewart")
    p = _centre(robot) + np.array([0.02, -0.01, 0.03])
    r = rpy_matrix(rpy)
    legs = robot.posed_legs(p, orientation=r)
    attach = np.array([leg["attachment"] for leg in legs])
    # the core's attachment points are the model file's attachment frames, carried by the pose
    file_attach = np.array([leg["attach"]["xyz"] for leg in _file_legs(robot)])
    np.testing.assert_allclose(attach, p + file_attach @ r.T, atol=1e-12)
    assert np.min(np.linalg.norm(attach - p, axis=1)) > 0.1  # not the platform point
    ax = plot_mechanism(robot, p, orientation=r)
    ring = _xyz(_lines(ax, "platform")[0])
    assert ring.shape == (7, 3)
    np.testing.assert_array_equal(ring[0], ring[-1])
    _same_points(ring[:-1], attach, atol=1e-12)
    # round the hexagon, never across it: the sides join angular neighbours on the platform
    local = (attach - p) @ r  # in the platform frame, where the attachments lie in z = 0
    ordered = attach[np.argsort(np.arctan2(local[:, 1], local[:, 0]))]
    expected = np.linalg.norm(ordered - np.roll(ordered, 1, axis=0), axis=1)
    sides = np.linalg.norm(np.diff(ring, axis=0), axis=1)
    np.testing.assert_allclose(sorted(sides), sorted(expected), rtol=1e-12)


@needs_models
def test_gough_stewart_joints_travel_and_deflected_platform():
    robot = ps.Model.preset("gough-stewart")
    p = _centre(robot)
    legs = robot.posed_legs(p)
    ax = plot_mechanism(robot, p, wrench=[0, 0, -1000, 0, 0, 20], scale=100.0)
    legend = _legend(ax)
    assert not [t for t in legend if t.startswith("revolute joint")]
    bases = [np.asarray(leg["elements"][0]["start"]) for leg in legs]
    np.testing.assert_allclose(bases, [leg["base"]["xyz"] for leg in _file_legs(robot)], atol=1e-12)
    _same_points(_xyz(_lines(ax, "universal joint (passive)")[0]), bases)
    _same_points(
        _xyz(_lines(ax, "spherical joint (passive)")[0]), [leg["attachment"] for leg in legs]
    )
    actuators = _xyz(_lines(ax, f"prismatic joint ({ELASTIC})")[0])
    assert actuators.shape == (6, 3)
    # each strut's travel: dashed, from the actuator, as long as its IK joint value
    q = robot.inverse_kinematics(p)
    travel = [_xyz(ln) for ln in ax.lines if ln.get_linestyle() == "--"]
    travel = [t for t in travel if t.shape == (2, 3)]  # not the 7-point deflected platform
    lengths = sorted(np.linalg.norm(t[1] - t[0]) for t in travel)
    np.testing.assert_allclose(lengths, sorted(abs(np.asarray(q).reshape(6, 6)[:, 2])), atol=1e-12)
    _same_points([t[0] for t in travel], actuators)
    assert "rigid offset" not in legend  # the stroke is not drawn as an offset
    # the deflected platform: the attachment points moved by the core's twist, exaggerated
    t = np.asarray(robot.deflection(p, [0, 0, -1000, 0, 0, 20]), float).reshape(6)
    ring = _xyz(_lines(ax, "platform")[0])
    moved = _xyz(_lines(ax, "deflected platform ×100")[0])
    np.testing.assert_allclose(
        moved, ring + 100.0 * (t[:3] + np.cross(t[3:], ring - p)), atol=1e-12
    )


@needs_models
def test_the_tripteron_model_draws_revolutes_travel_and_a_point_platform():
    robot = ps.Model.preset("tripteron")
    p = np.array([0.5, 0.4, 0.6])
    legs = robot.posed_legs(p)
    ax = plot_mechanism(robot, p)
    revolute = _xyz(_lines(ax, "revolute joint (passive)")[0])
    assert revolute.shape == (9, 3)  # three per leg
    q = np.asarray(robot.inverse_kinematics(p)).reshape(3, -1)
    travel = [_xyz(ln) for ln in ax.lines if ln.get_linestyle() == "--"]
    np.testing.assert_allclose(
        sorted(np.linalg.norm(t[1] - t[0]) for t in travel), sorted(abs(q[:, 0])), atol=1e-12
    )
    np.testing.assert_allclose([leg["attachment"] for leg in legs], [p] * 3, atol=1e-12)
    assert not _lines(ax, "platform")  # the legs attach at the platform point


@needs_models
def test_tripteron_platform_preset_has_a_platform_polygon():
    robot = ps.Model.preset("tripteron-platform")
    p = _centre(robot)
    legs = robot.posed_legs(p)
    attach = np.array([leg["attachment"] for leg in legs])
    ax = plot_mechanism(robot, p)
    ring = _xyz(_lines(ax, "platform")[0])
    distinct = np.unique(np.round(attach, 9), axis=0)
    assert ring.shape == (len(distinct) + 1, 3) and len(distinct) >= 3
    _same_points(ring[:-1], distinct, atol=1e-9)
    for leg in legs:  # the attachment point is where the platform element starts
        last = leg["elements"][-1]
        assert last["role"] == "platform"
        np.testing.assert_array_equal(last["start"], leg["attachment"])
        np.testing.assert_allclose(last["end"], p, atol=1e-12)


@needs_models
@pytest.mark.parametrize("preset", ["gough-stewart", "tripteron", "tripteron-platform"])
def test_every_preset_draws(preset, tmp_path):
    robot = ps.Model.preset(preset)
    point = _centre(robot)
    legs = robot.posed_legs(point)
    ax = plot_mechanism(robot, point, view="iso")
    beams = sum(e["kind"] == "beam" for leg in legs for e in leg["elements"])
    assert len([ln for ln in ax.lines if ln.get_linewidth() >= 4]) == beams
    ax.figure.savefig(tmp_path / "r.png")
    assert (tmp_path / "r.png").read_bytes()[:8] == PNG_SIGNATURE


@pytest.mark.skipif(
    not hasattr(ps.Tripteron(), "posed_legs"), reason="needs Tripteron.posed_legs (bindings)"
)
def test_the_builtin_tripteron_draws_from_the_core(tmp_path):
    robot = ps.Tripteron()
    p = [0.5, 0.4, 0.6]
    legs = robot.posed_legs(p)
    ax = plot_mechanism(robot, p, wrench=[0, 0, -1000, 0, 0, 0])
    beams = [ln for ln in ax.lines if ln.get_linewidth() >= 4]
    assert len(beams) == sum(e["kind"] == "beam" for leg in legs for e in leg["elements"]) == 6
    # the beams end where the core's posed legs say, the last one at the platform point
    for leg in legs:
        assert np.allclose([e for e in leg["elements"] if e["kind"] == "beam"][-1]["end"], p)
    actuators = _lines(ax, f"prismatic joint ({ELASTIC})")[0]
    assert len(actuators.get_data_3d()[0]) == 3
    assert len(_lines(ax, "revolute joint (passive)")[0].get_data_3d()[0]) == 9
    d = np.linalg.norm(robot.deflection(p, [0, 0, -1000, 0, 0, 0])[:3])
    assert any(f"(|d| = {d * 1e3:.4g} mm)" in t for t in _legend(ax))
    out = tmp_path / "t.png"
    assert cli.main(["show", "--at", "0.5,0.4,0.6", "--view", "top", "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == PNG_SIGNATURE
