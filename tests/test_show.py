"""Drawing a posed mechanism (parastiff.show) from a robot's posed legs.

A fake robot supplies ``posed_legs`` and ``deflection`` (the bindings' contract), so what is
drawn can be asserted element by element: one thick line per beam, one thin line per rigid
offset, one marker group per joint kind and elasticity, the platform polygon, the labels.
"""

from __future__ import annotations

import numpy as np
import pytest

import parastiff as ps
from parastiff import cli
from parastiff.show import plot_mechanism

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _joint(kind: str, elastic: bool, start, end=None) -> dict:
    end = start if end is None else end
    return {
        "kind": "joint",
        "joint": kind,
        "elastic": elastic,
        "start": np.asarray(start, float),
        "end": np.asarray(end, float),
        "axis": np.array([0.0, 0.0, 1.0]),
    }


def _segment(kind: str, start, end) -> dict:
    return {
        "kind": kind,
        "joint": None,
        "elastic": False,
        "start": np.asarray(start, float),
        "end": np.asarray(end, float),
        "axis": None,
    }


class FakeRobot:
    """Three legs: elastic prismatic actuator, passive revolute, beam, revolute, beam, rigid."""

    name = "fake"

    def __init__(self, twist=(1e-3, 0.0, 2e-3, 0.0, 0.0, 0.01)):
        self.twist = np.asarray(twist, float)
        self.calls: list[tuple] = []

    def posed_legs(self, point, orientation=None):
        self.calls.append(("posed_legs", np.asarray(point).tolist(), orientation))
        p = np.asarray(point, float)
        legs = []
        for i, base in enumerate(np.eye(3)):
            rail = base + 0.2 * np.roll(base, 1)
            attach = p + 0.1 * (base - p)
            elbow = (rail + attach) / 2 + 0.1
            legs.append(
                {
                    "name": "XYZ"[i],
                    "elements": [
                        _joint("prismatic", True, base, rail),
                        _joint("revolute", False, rail),
                        _segment("beam", rail, elbow),
                        _joint("revolute", False, elbow),
                        _segment("beam", elbow, attach - 0.02),
                        _segment("rigid", attach - 0.02, attach),
                    ],
                }
            )
        return legs

    def deflection(self, points, wrench, method="vjm", **kw):
        self.calls.append(("deflection", np.asarray(points).tolist(), list(wrench), method, kw))
        return self.twist.copy()


def _lines(ax, label=None):
    return [ln for ln in ax.lines if label is None or ln.get_label() == label]


def test_draws_beams_rigid_joints_and_platform():
    robot = FakeRobot()
    ax = plot_mechanism(robot, [0.5, 0.5, 0.5])
    beams = [ln for ln in ax.lines if ln.get_linewidth() >= 4]
    assert len(beams) == 6  # two beams per leg, thick
    assert {ln.get_color() for ln in beams} == {"C0", "C1", "C2"}  # one colour per leg
    rigid = [ln for ln in ax.lines if ln.get_color() == "0.45"]
    assert len(rigid) == 3
    revolute = _lines(ax, "revolute joint (passive)")[0]
    assert revolute.get_marker() == "o"
    assert revolute.get_markerfacecolor() == "white"
    assert len(revolute.get_data_3d()[0]) == 6  # two revolutes per leg
    prismatic = _lines(ax, "prismatic joint (elastic)")[0]
    assert prismatic.get_marker() == "s"
    assert prismatic.get_markerfacecolor() != "white"  # elastic joints are distinct
    # the actuators sit at the end of their travel, which is drawn dotted
    np.testing.assert_allclose(
        np.column_stack(prismatic.get_data_3d()),
        [leg["elements"][0]["end"] for leg in robot.posed_legs([0.5, 0.5, 0.5])],
    )
    assert len([ln for ln in ax.lines if ln.get_linestyle() == ":"]) == 3
    platform = _lines(ax, "platform")[0]
    ring = np.column_stack(platform.get_data_3d())
    assert ring.shape == (4, 3)  # a closed triangle through the three attachment points
    np.testing.assert_allclose(ring[0], ring[-1])
    attach = [leg["elements"][-1]["end"] for leg in robot.posed_legs([0.5, 0.5, 0.5])]
    assert sorted(map(tuple, np.round(ring[:3], 12))) == sorted(map(tuple, np.round(attach, 12)))
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"leg X (beams)", "leg Y (beams)", "leg Z (beams)", "platform point"} <= set(legend)
    assert ax.get_xlabel() == "x [m]"
    assert ax.get_ylabel() == "y [m]"
    assert ax.get_zlabel() == "z [m]"
    assert not ax.collections  # no deflection without a wrench


def test_wrench_draws_the_exaggerated_deflection_with_its_scale():
    robot = FakeRobot()
    ax = plot_mechanism(robot, [0.5, 0.5, 0.5], wrench=[0, 0, 1000, 0, 0, 0], scale=50.0)
    assert robot.calls[-1][0] == "deflection"
    assert robot.calls[-1][2] == [0, 0, 1000, 0, 0, 0]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    d = np.linalg.norm(robot.twist[:3])
    assert f"platform deflection ×50 (|d| = {d * 1e3:.4g} mm)" in legend
    moved = np.column_stack(_lines(ax, "deflected platform ×50")[0].get_data_3d())
    base = np.column_stack(_lines(ax, "platform")[0].get_data_3d())
    # every attachment point moves by scale·(d + θ × (a − p)), the small-rotation rigid motion
    p = np.array([0.5, 0.5, 0.5])
    expected = base + 50.0 * (robot.twist[:3] + np.cross(robot.twist[3:], base - p))
    np.testing.assert_allclose(moved, expected, atol=1e-12)
    assert len(ax.collections) == 1  # the arrow


def test_default_scale_makes_the_arrow_a_fifth_of_the_drawing():
    robot = FakeRobot()
    ax = plot_mechanism(robot, [0.5, 0.5, 0.5], wrench=[1, 0, 0, 0, 0, 0])
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    label = next(t for t in texts if "deflection ×" in t)
    scale = float(label.split("×")[1].split()[0])
    pts = np.array(
        [
            e[k]
            for leg in robot.posed_legs([0.5] * 3)
            for e in leg["elements"]
            for k in ("start", "end")
        ]
        + [[0.5, 0.5, 0.5]]
    )
    size = np.max(pts.max(axis=0) - pts.min(axis=0))
    assert scale * np.linalg.norm(robot.twist[:3]) == pytest.approx(0.2 * size, rel=1e-3)


def test_orientation_is_passed_to_the_robot():
    robot = FakeRobot()
    r = np.eye(3)
    plot_mechanism(robot, [0.5, 0.5, 0.5], orientation=r, wrench=[1, 0, 0, 0, 0, 0])
    assert robot.calls[0][2] is r
    assert robot.calls[-1][4]["orientation"] is r


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"point": [0.5, 0.5]}, "point"),
        ({"point": [np.nan, 0.5, 0.5]}, "point"),
        ({"point": None}, "point"),
        ({"wrench": [1, 2, 3]}, "wrench"),
        ({"scale": -1.0}, "scale"),
    ],
)
def test_bad_arguments_raise_invalid_parameter(kwargs, name):
    args = {"point": [0.5, 0.5, 0.5], **kwargs}
    with pytest.raises(ps.InvalidParameterError) as e:
        plot_mechanism(FakeRobot(), **args)
    assert e.value.name == name


def test_a_robot_without_posed_legs_is_a_typed_error():
    with pytest.raises(ps.InvalidParameterError, match="posed_legs"):
        plot_mechanism(object(), [0.5, 0.5, 0.5])


def test_show_command_writes_a_valid_png(tmp_path, monkeypatch, capsys):
    import matplotlib.image

    from parastiff import cli_commands

    robot = FakeRobot()
    record = {"name": "fake", "source": "file", "path": "/x/fake.toml", "sha256": "0" * 64}
    monkeypatch.setattr(cli_commands, "load_robot", lambda spec, kw: (robot, record))
    out = tmp_path / "sub" / "robot.png"
    code = cli.main(
        [
            "show",
            "--model",
            "fake.toml",
            "--at",
            "0.5,0.5,0.5",
            "--wrench",
            "0,0,-1000,0,0,0",
            "--out",
            str(out),
        ]
    )
    assert code == 0, capsys.readouterr().err
    assert out.read_bytes()[:8] == PNG_SIGNATURE
    img = matplotlib.image.imread(out)
    assert min(img.shape[:2]) > 300
    assert float(np.std(img)) > 0.01
    assert robot.calls[-1][2] == [0, 0, -1000, 0, 0, 0]  # the negative value was accepted
    from PIL import Image

    assert "/x/fake.toml" in Image.open(out).info["Description"]  # the model is recorded


def test_show_without_posed_legs_exits_2(tmp_path, capsys):
    if hasattr(ps.Tripteron(), "posed_legs"):
        pytest.skip("this build can draw the built-in Tripteron")
    code = cli.main(["show", "--at", "0.5,0.5,0.5", "--out", str(tmp_path / "r.png")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "posed_legs" in err
    assert not (tmp_path / "r.png").exists()


@pytest.mark.skipif(not hasattr(ps, "Model"), reason="needs ps.Model (the bindings' models)")
@pytest.mark.parametrize("preset", ["gough-stewart", "tripteron", "tripteron-platform"])
def test_every_preset_draws(preset, tmp_path):
    robot = ps.Model.preset(preset)
    point = _centre(robot)
    legs = robot.posed_legs(point)
    ax = plot_mechanism(robot, point)
    beams = sum(e["kind"] == "beam" for leg in legs for e in leg["elements"])
    assert len([ln for ln in ax.lines if ln.get_linewidth() >= 4]) == beams
    ax.figure.savefig(tmp_path / "r.png")
    assert (tmp_path / "r.png").read_bytes()[:8] == PNG_SIGNATURE


def _centre(robot) -> np.ndarray:
    from parastiff.model_source import model_workspace

    ws = model_workspace(robot)
    if ws is None:
        return np.array([0.5, 0.5, 0.5])
    return (np.array(ws["min"]) + np.array(ws["max"])) / 2


class Hexapod:
    """Six straight legs whose attachment points, in leg order, zig-zag around a hexagon."""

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
                        _joint("revolute", False, base),
                        _segment("beam", base, attach),
                        _joint("revolute", True, attach),
                    ],
                }
            )
        return legs


def test_the_platform_polygon_goes_round_not_across():
    ax = plot_mechanism(Hexapod(), [0.0, 0.0, 1.0])
    ring = np.column_stack(_lines(ax, "platform")[0].get_data_3d())
    assert ring.shape == (7, 3)
    sides = np.linalg.norm(np.diff(ring, axis=0), axis=1)
    np.testing.assert_allclose(sides, 0.2, rtol=1e-12)  # the hexagon's sides, never a diagonal
    assert _lines(ax, "revolute joint (elastic)")[0].get_markerfacecolor() != "white"


def test_a_point_platform_has_no_polygon():
    class PointPlatform(FakeRobot):
        def posed_legs(self, point, orientation=None):
            legs = super().posed_legs(point, orientation)
            for leg in legs:  # every leg ends at the platform point itself
                leg["elements"][-1]["end"] = np.asarray(point, float)
            return legs

    ax = plot_mechanism(PointPlatform(), [0.5, 0.5, 0.5], wrench=[0, 0, 1, 0, 0, 0])
    assert not _lines(ax, "platform")
    assert not [ln for ln in ax.lines if ln.get_label().startswith("deflected platform")]
    np.testing.assert_allclose(
        np.column_stack(_lines(ax, "platform point")[0].get_data_3d()), [[0.5, 0.5, 0.5]]
    )
    assert len(ax.collections) == 1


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
    actuators = _lines(ax, "prismatic joint (elastic)")[0]
    assert len(actuators.get_data_3d()[0]) == 3
    d = np.linalg.norm(robot.deflection(p, [0, 0, -1000, 0, 0, 0])[:3])
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(f"(|d| = {d * 1e3:.4g} mm)" in t for t in legend)
    out = tmp_path / "t.png"
    assert cli.main(["show", "--at", "0.5,0.4,0.6", "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == PNG_SIGNATURE
