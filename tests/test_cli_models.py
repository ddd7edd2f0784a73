"""The ``parastiff`` command line with models (``--model``, ``presets``): end to end with the
shipped presets and model files, and the plumbing with a stand-in ``Model``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest

import parastiff as ps
from cli_support import assert_png, read_csv, run
from parastiff import cli

# ---------------------------------------------------------------- --model (needs ps.Model)
needs_model = pytest.mark.skipif(not hasattr(ps, "Model"), reason="needs ps.Model (bindings)")


def _workspace_centre(robot) -> np.ndarray:
    from parastiff.model_source import model_workspace

    ws = model_workspace(robot)
    if ws is None:
        pytest.skip("this preset has no [workspace]")
    return (np.array(ws["min"]) + np.array(ws["max"])) / 2


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    """Rz(y) · Ry(p) · Rx(r), composed from the elementary rotations (an independent form)."""

    def rot(axis: int, a: float) -> np.ndarray:
        i, j = [k for k in range(3) if k != axis]
        m = np.eye(3)
        m[i, i] = m[j, j] = np.cos(a)
        m[i, j], m[j, i] = -np.sin(a), np.sin(a)
        return m if axis != 1 else m.T  # about y the sine signs swap

    return rot(2, y) @ rot(1, p) @ rot(0, r)


def _without_section(text: str, name: str) -> str:
    out, skip = [], False
    for line in text.splitlines():
        if line.strip().startswith("["):
            skip = line.strip() == f"[{name}]"
        if not skip and not line.replace(" ", "").startswith(f"{name}="):
            out.append(line)
    return "\n".join(out) + "\n"


def test_robot_options_with_a_model_exit_2():
    r = run("map", "--model", "tripteron", "--diameter", "0.1", "-q")
    assert r.returncode == 2
    assert "--diameter apply to the built-in Tripteron only" in r.stderr


def test_rpy_matrix_is_urdf_roll_pitch_yaw():
    from parastiff.model_source import rpy_matrix

    for angles in ((0.1, 0, 0), (0, 0.2, 0), (0, 0, 0.3), (0.3, -0.4, 1.2)):
        np.testing.assert_allclose(rpy_matrix(angles), _rpy(*angles), atol=1e-15)
    # a positive yaw turns x towards y
    np.testing.assert_allclose(rpy_matrix((0, 0, np.pi / 2)) @ [1, 0, 0], [0, 1, 0], atol=1e-15)


@needs_model
def test_presets_lists_one_line_each():
    r = run("presets")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert [ln.split("\t")[0] for ln in lines] == list(ps.Model.presets())
    for ln, name in zip(lines, ps.Model.presets()):
        assert f"{len(ps.Model.preset(name).legs)} legs" in ln


@needs_model
def test_map_gough_stewart_end_to_end(tmp_path):
    from parastiff.model_source import model_workspace

    robot = ps.Model.preset("gough-stewart")
    ws = model_workspace(robot)
    if ws is None:
        pytest.skip("gough-stewart has no [workspace]")
    r = run(
        "map",
        "--model",
        "gough-stewart",
        "--grid",
        "3",
        "--force",
        "0,0,-1000",
        "-q",
        "--out",
        str(tmp_path),
    )
    assert r.returncode == 0, r.stderr
    data, flags = read_csv(tmp_path / "map.csv")
    for k in range(3):
        np.testing.assert_allclose(
            np.unique(data[:, k]), np.linspace(ws["min"][k], ws["max"][k], 3)
        )
    ok = flags == "ok"
    assert ok.any()
    t = robot.deflection(data[ok, :3], [0, 0, -1000.0, 0, 0, 0])
    np.testing.assert_allclose(data[ok, 3:6], t[:, :3], rtol=1e-12)
    s = json.loads((tmp_path / "map.json").read_text())
    assert s["model"]["source"] == "preset"
    assert s["model"]["preset"] == "gough-stewart"
    assert s["model"]["parameters"]["toml"] == robot.to_toml()


@needs_model
def test_map_with_a_model_file_records_its_hash_and_equals_the_builtin(tmp_path):
    import hashlib

    f = tmp_path / "my robot.toml"
    f.write_text(ps.Model.preset("tripteron").to_toml())
    box = ["--box", "0,1,0,1,0,1", "--grid", "4", "-q"]
    r = run("map", "--model", str(f), *box, "--out", str(tmp_path / "a"))
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "a" / "map.json").read_text())
    assert s["model"]["source"] == "file"
    assert s["model"]["path"] == str(f.resolve())
    assert s["model"]["sha256"] == hashlib.sha256(f.read_bytes()).hexdigest()
    assert run("map", *box, "--out", str(tmp_path / "b")).returncode == 0
    a, fa = read_csv(tmp_path / "a" / "map.csv")
    b, fb = read_csv(tmp_path / "b" / "map.csv")
    np.testing.assert_array_equal(fa == "ok", fb == "ok")  # fold edges: either flag is right
    ok = fa == "ok"
    np.testing.assert_allclose(a[ok], b[ok], rtol=1e-10, atol=1e-10 * np.abs(b[ok]).max())


@needs_model
def test_model_without_workspace_needs_a_box(tmp_path):
    from parastiff.model_source import model_workspace

    f = tmp_path / "bare.toml"
    f.write_text(_without_section(ps.Model.preset("tripteron").to_toml(), "workspace"))
    assert model_workspace(ps.Model.from_file(str(f))) is None
    r = run("map", "--model", str(f), "--grid", "2", "-q")
    assert r.returncode == 2
    assert "--box" in r.stderr
    r = run("map", "--model", str(f), "--grid", "2", "-q", "--box", "0.2,0.8,0.2,0.8,0.2,0.8")
    assert r.returncode == 0, r.stderr
    assert "ok 8" in r.stdout


@needs_model
def test_bad_model_file_exits_2_with_one_line_naming_the_key(tmp_path):
    import re

    text = ps.Model.preset("gough-stewart").to_toml()
    m = re.search(r"^(\s*)([A-Za-z_][\w-]*)(\s*=\s*)-?[0-9.][^\n]*$", text, flags=re.M)
    assert m is not None
    key = m.group(2)
    bad = text[: m.start()] + f'{m.group(1)}{key}{m.group(3)}"oops"' + text[m.end() :]
    f = tmp_path / "bad.toml"
    f.write_text(bad)
    for cmd in (["stiffness", "0", "0", "1"], ["map", "-q"], ["show", "--at", "0,0,1"]):
        out = ["--out", str(tmp_path / "x.png")] if cmd[0] == "show" else []
        r = run(*cmd, "--model", str(f), *out)
        assert r.returncode == 2, r.stderr
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1, r.stderr
        assert "Traceback" not in r.stderr
        assert key in lines[0]
        assert "bad.toml" in lines[0]


@needs_model
def test_unknown_model_exits_2_listing_the_presets():
    r = run("stiffness", ".5", ".5", ".5", "--model", "no-such-robot")
    assert r.returncode == 2
    assert "presets: " + ", ".join(ps.Model.presets()) in r.stderr


@needs_model
def test_stiffness_preset_tripteron_equals_the_builtin():
    a = json.loads(run("stiffness", ".3", ".6", ".2", "--json").stdout)
    b = json.loads(run("stiffness", ".3", ".6", ".2", "--json", "--model", "tripteron").stdout)
    k = np.array(a["stiffness"])
    np.testing.assert_allclose(b["stiffness"], k, rtol=1e-10, atol=1e-10 * np.abs(k).max())
    assert b["model"]["preset"] == "tripteron"


@needs_model
def test_stiffness_with_rpy_matches_the_api():
    robot = ps.Model.preset("gough-stewart")
    p = _workspace_centre(robot)
    rpy = (0.05, -0.03, 0.1)
    r = run(
        "stiffness",
        *(repr(float(c)) for c in p),
        "--model",
        "gough-stewart",
        "--rpy",
        ",".join(map(str, rpy)),
        "--json",
    )
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    k = robot.stiffness(p, orientation=_rpy(*rpy))
    np.testing.assert_allclose(d["stiffness"], k, rtol=1e-12, atol=1e-12 * np.abs(k).max())
    assert d["rpy_rad"] == list(rpy)
    k0 = robot.stiffness(p)
    assert np.abs(k - k0).max() > 1e-6 * np.abs(k0).max()  # the orientation mattered


@needs_model
def test_show_gough_stewart_writes_a_png(tmp_path):
    robot = ps.Model.preset("gough-stewart")
    p = _workspace_centre(robot)
    out = tmp_path / "gs.png"
    r = run(
        "show",
        "--model",
        "gough-stewart",
        "--at",
        ",".join(map(repr, p.tolist())),
        "--wrench",
        "0,0,-1000,0,0,0",
        "--out",
        str(out),
    )
    assert r.returncode == 0, r.stderr
    assert_png(out)


# ---------------------------------------------------------------- --model plumbing, stand-in Model
class StandInModel:
    """Stands in for ``ps.Model`` (until the bindings have it): the Tripteron behind the part of
    the Model API the CLI uses (``presets``, ``preset``, ``from_file``, ``name``, ``legs``,
    ``workspace``, ``to_toml`` and the batch methods)."""

    BOX: ClassVar[dict] = {"min": [0.2, 0.3, 0.4], "max": [0.6, 0.7, 0.8], "rpy": [0.0] * 3}

    def __init__(self, name, workspace, text):
        self.name, self.workspace, self._text = name, workspace, text
        self.legs = [{"name": n} for n in "XYZ"]
        self._robot = ps.Tripteron()

    @classmethod
    def presets(cls):
        return ("stand-in", "other")

    @classmethod
    def preset(cls, name):
        assert name in cls.presets()
        return cls(f"{name} robot", cls.BOX, f'name = "{name}"\n')

    @classmethod
    def from_file(cls, path):
        text = Path(path).read_text()
        if "oops" in text:
            raise ps.ParastiffError(
                f"invalid model {path}: legs[0].young_modulus (line 2): expected a number"
            )
        return cls("file robot", None if "bare" in text else cls.BOX, text)

    def to_toml(self):
        return self._text

    def __getattr__(self, name):
        return getattr(self._robot, name)


@pytest.fixture
def stand_in(monkeypatch):
    from parastiff import model_source

    # model_source is the one module that knows the shape of ps.Model's API
    monkeypatch.setattr(model_source, "Model", StandInModel)
    return StandInModel


def test_presets_command_one_line_each(stand_in, capsys):
    assert cli.main(["presets"]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "stand-in\t3 legs\tstand-in robot",
        "other\t3 legs\tother robot",
    ]


def test_map_of_a_preset_uses_its_workspace_and_records_it(stand_in, tmp_path, capsys):
    code = cli.main(
        [
            "map",
            "--model",
            "stand-in",
            "--grid",
            "3",
            "--force",
            "0,0,-10",
            "-q",
            "--out",
            str(tmp_path),
        ]
    )
    assert code == 0, capsys.readouterr().err
    assert "model: stand-in robot [stand-in]" in capsys.readouterr().out
    data, flags = read_csv(tmp_path / "map.csv")
    for k, (lo, hi) in enumerate(zip(StandInModel.BOX["min"], StandInModel.BOX["max"])):
        np.testing.assert_allclose(np.unique(data[:, k]), np.linspace(lo, hi, 3))
    assert np.all(flags == "ok")
    t = ps.Tripteron().deflection(data[:, :3], [0, 0, -10.0, 0, 0, 0])
    np.testing.assert_array_equal(data[:, 3:6], t[:, :3])
    s = json.loads((tmp_path / "map.json").read_text())
    assert s["model"] == {
        "name": "stand-in robot",
        "source": "preset",
        "preset": "stand-in",
        "legs": ["X", "Y", "Z"],
        "parameters": {"toml": 'name = "stand-in"\n'},
    }


def test_map_of_a_model_file_records_path_and_hash(stand_in, tmp_path, capsys):
    import hashlib

    f = tmp_path / "robot.toml"
    f.write_text('name = "mine"\n')
    assert cli.main(["map", "--model", str(f), "--grid", "2", "-q", "--out", str(tmp_path)]) == 0
    rec = json.loads((tmp_path / "map.json").read_text())["model"]
    assert rec["source"] == "file"
    assert rec["path"] == str(f.resolve())
    assert rec["sha256"] == hashlib.sha256(f.read_bytes()).hexdigest()
    assert rec["parameters"]["toml"] == 'name = "mine"\n'
    capsys.readouterr()
    assert cli.main(["stiffness", ".5", ".5", ".5", "--model", str(f), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["model"] == rec


def test_a_model_without_workspace_needs_a_box(stand_in, tmp_path, capsys):
    f = tmp_path / "bare.toml"
    f.write_text("bare = true\n")
    assert cli.main(["map", "--model", str(f), "--grid", "2", "-q"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--box" in err
    assert (
        cli.main(
            ["map", "--model", str(f), "--grid", "2", "-q", "--box", "0.2,0.8,0.2,0.8,0.5,0.5"]
        )
        == 0
    )
    assert "points: 4 (ok 4" in capsys.readouterr().out


def test_a_bad_model_file_is_one_line_naming_the_key(stand_in, tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text("oops\n")
    for cmd in (["map", "-q"], ["stiffness", ".5", ".5", ".5"]):
        assert cli.main([*cmd, "--model", str(f)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1
        assert "legs[0].young_modulus" in err and "bad.toml" in err


def test_an_unknown_model_lists_the_presets(stand_in, capsys):
    assert cli.main(["map", "--model", "nope", "-q"]) == 2
    assert "presets: stand-in, other" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("ws", "expected"),
    [
        (None, None),
        (
            {"min": [0, 0, 0], "max": [1, 2, 3]},
            {"min": [0, 0, 0], "max": [1, 2, 3], "rpy": [0, 0, 0]},
        ),
        (
            type("W", (), {"min": (1, 1, 1), "max": (2, 2, 2), "rpy": (0.1, 0, 0)})(),
            {"min": [1, 1, 1], "max": [2, 2, 2], "rpy": [0.1, 0, 0]},
        ),
    ],
)
def test_model_workspace_adapter(ws, expected):
    from parastiff.model_source import model_workspace

    robot = type("R", (), {"workspace": ws})()
    assert model_workspace(robot) == expected
    assert model_workspace(type("R", (), {"workspace": staticmethod(lambda: ws)})()) == expected
