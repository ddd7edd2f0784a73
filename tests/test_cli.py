"""The ``parastiff`` command line, end to end (subprocess) and in-process."""

from __future__ import annotations

import io
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest

import parastiff as ps
from parastiff import cli
from parastiff.cli.progress import Progress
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


# ---------------------------------------------------------------- parastiff map / stiffness
def test_map_force_writes_files_matching_the_api(tmp_path):
    r = run(
        "map",
        "--force",
        "0,0,-1000",
        "--grid",
        "4",
        "--method",
        "msa",
        "--solver",
        "sparse",
        "--link-lengths",
        "0.8,0.8",
        "--actuator-stiffness",
        "2e6",
        "--out",
        str(tmp_path),
        "--quiet",
    )
    assert r.returncode == 0, r.stderr
    assert "F = 1000 N along -Z" in r.stdout
    for name in ("map.csv", "map.npz", "map.png", "slices.png"):
        assert (tmp_path / name).is_file()
    assert_png(tmp_path / "map.png")
    data, flags = read_csv(tmp_path / "map.csv")
    robot = ps.Tripteron(link_lengths=(0.8, 0.8), actuator_stiffness=2e6)
    ok = flags == "ok"
    t = robot.deflection(data[ok, :3], [0, 0, -1000.0, 0, 0, 0], method="vjm")
    np.testing.assert_allclose(data[ok, 3:6], t[:, :3], rtol=1e-10)


def test_map_wrench_and_ranges(tmp_path):
    r = run(
        "map",
        "--wrench",
        "100,0,0,0,0,50",
        "--x",
        "0.2,0.8,3",
        "--y",
        "0.1,0.9",
        "--z",
        "0.5,0.5,1",
        "--grid",
        "4",
        "--out",
        str(tmp_path),
        "--quiet",
    )
    assert r.returncode == 0, r.stderr
    data, flags = read_csv(tmp_path / "map.csv")
    assert data.shape == (12, 7)
    assert np.all(flags == "ok")
    np.testing.assert_allclose(np.unique(data[:, 0]), [0.2, 0.5, 0.8])
    np.testing.assert_allclose(np.unique(data[:, 2]), [0.5])
    t = ps.Tripteron().deflection(data[:, :3], [100, 0, 0, 0, 0, 50.0])
    np.testing.assert_allclose(data[:, 3:6], t[:, :3], rtol=1e-12)


def test_map_default_is_the_worst_case():
    r = run("map", "--paper-grid", "--quiet")
    assert r.returncode == 0, r.stderr
    assert "worst case of |F| = 1000 N" in r.stdout
    assert "ok 729" in r.stdout


def test_stiffness_json_matches_the_api():
    r = run("stiffness", "0.3", "0.6", "0.2", "--method", "msa", "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    robot = ps.Tripteron()
    p = [0.3, 0.6, 0.2]
    k = robot.stiffness(p, method="msa")
    np.testing.assert_allclose(np.array(d["stiffness"]), k, rtol=1e-12, atol=1e-9 * np.abs(k).max())
    # the compliance is the core's; numpy's inverse of K is the independent reference
    c = np.array(d["compliance"])
    np.testing.assert_allclose(c, np.linalg.inv(k), rtol=1e-9, atol=1e-12 * np.abs(c).max())
    np.testing.assert_array_equal(np.array(d["translational_compliance"]), c[:3, :3])
    assert d["condition_number"] == pytest.approx(robot.condition_number(p, method="msa"))
    eig = np.linalg.eigvalsh(k)
    assert d["condition_number"] == pytest.approx(eig[-1] / eig[0], rel=1e-9)
    assert d["worst_case_deflection_m"] == pytest.approx(
        robot.max_deflection(p, force=1000.0, method="msa"), rel=1e-12
    )
    assert d["worst_case_deflection_m"] == pytest.approx(
        1000.0 * np.linalg.eigvalsh(np.linalg.inv(k)[:3, :3])[-1], rel=1e-9
    )
    assert np.linalg.norm(d["worst_case_direction"]) == pytest.approx(1.0)
    if hasattr(robot, "eigenvalues"):
        np.testing.assert_allclose(d["eigenvalues"], eig, rtol=1e-9)
    else:
        assert d["eigenvalues"] is None  # never recomputed in the CLI
    assert d["model"]["source"] == "builtin"
    assert d["model"]["parameters"]["link_lengths"] == [0.75, 0.75]


def test_stiffness_text():
    r = run("stiffness", "0.5", "0.5", "0.5")
    assert r.returncode == 0, r.stderr
    assert "model: tripteron" in r.stdout
    assert "eigenvalues" in r.stdout
    assert "condition number" in r.stdout
    assert "translational compliance" in r.stdout
    d = json.loads(run("stiffness", "0.5", "0.5", "0.5", "--json").stdout)
    np.testing.assert_allclose(
        np.diag(d["translational_compliance"]), 1.203e-6, rtol=1e-3
    )  # docs/conventions.md, 'What "correct" means'


def test_cli_has_no_linear_algebra():
    """The commands print what the core computes (issue 9): no numpy linear algebra."""
    for path in (ROOT / "python" / "parastiff" / "cli").glob("*.py"):
        assert "linalg" not in path.read_text(encoding="utf-8"), path.name


def test_map_records_the_robot(tmp_path):
    r = run("map", "--grid", "3", "--actuator-stiffness", "2e6", "--quiet", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert "model: tripteron" in r.stdout
    s = json.loads((tmp_path / "map.json").read_text())
    assert s["model"]["source"] == "builtin"
    assert s["model"]["parameters"]["actuator_stiffness"] == 2e6
    assert s["grid"]["points"] == 27
    assert s["files"] == ["map.csv", "map.npz", "map.png", "slices.png", "map.json"]
    z = np.load(tmp_path / "map.npz", allow_pickle=False)
    assert json.loads(str(z["metadata"]))["model"] == s["model"]
    from PIL import Image

    desc = json.loads(Image.open(tmp_path / "map.png").info["Description"])
    assert desc["model"]["parameters"]["actuator_stiffness"] == 2e6


def test_map_box_option(tmp_path):
    r = run(
        "map", "--box", "0.2,0.4,0.3,0.5,0.5,0.5", "--grid", "3", "--quiet", "--out", str(tmp_path)
    )
    assert r.returncode == 0, r.stderr
    data, flags = read_csv(tmp_path / "map.csv")
    assert data.shape == (9, 7)
    assert np.all(flags == "ok")
    np.testing.assert_allclose(np.unique(data[:, 0]), [0.2, 0.3, 0.4])
    np.testing.assert_allclose(np.unique(data[:, 1]), [0.3, 0.4, 0.5])
    np.testing.assert_allclose(np.unique(data[:, 2]), [0.5])
    d = ps.Tripteron().max_deflection(data[:, :3], force=1000.0)
    np.testing.assert_allclose(data[:, 6], d, rtol=1e-12)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["map", "--rpy", "0,0,0.1", "--grid", "2", "-q"], "--rpy needs --model"),
        (["map", "--box", "0,1,0,1,1,0", "-q"], "zmin must be <= zmax"),
        (["map", "--box", "0,1,0,1", "-q"], "6 comma-separated"),
    ],
)
def test_model_options_bad_input(args, needle):
    r = run(*args)
    assert r.returncode == 2, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert needle in r.stderr


@pytest.mark.skipif(hasattr(ps, "Model"), reason="this build has ps.Model")
def test_model_options_without_model_support_exit_2():
    for args in (["presets"], ["map", "--model", "gough-stewart", "-q"]):
        r = run(*args)
        assert r.returncode == 2
        assert "has no Model" in r.stderr


# ---------------------------------------------------------------- bad input: exit 2, one line
@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["map", "--wrench", "1,2,3"], "6 comma-separated"),
        (["map", "--force", "a,b,c"], "numbers"),
        (["map", "--method", "fem"], "invalid choice"),
        (["map", "--grid", "0"], ">= 1"),
        (["map", "--diameter", "-0.1", "--quiet"], "diameter"),
        (["map", "--worst", "-5", "--quiet"], "force"),
        (["map", "--x", "1,0", "--quiet"], "LO must be <= HI"),
        (["paper", "--grid", "3"], "--out"),
        (["stiffness", "0", "0", "0.5"], "singular"),
        (["stiffness", "0.5", "0.5", "0.5", "--link-lengths", "0.2,0.2"], "unreachable"),
        (["stiffness", "nan", "0", "0"], "finite"),
        (["stiffness", "0.5", "0.5"], "arguments"),
        (["frobnicate"], "invalid choice"),
        ([], "COMMAND"),
    ],
)
def test_bad_input_exit_code_2_one_line(args, needle):
    r = run(*args)
    assert r.returncode == 2, (args, r.stdout, r.stderr)
    assert "Traceback" not in r.stderr
    if args:
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1, r.stderr
        assert lines[0].startswith("parastiff"), lines[0]
        assert "error" in lines[0]
    assert needle in r.stderr


def test_unwritable_output_is_exit_1(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    r = run("map", "--grid", "2", "--quiet", "--out", str(blocker / "sub"))
    assert r.returncode == 1
    assert "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


# ---------------------------------------------------------------- help, console script, in-process
def test_help_explains_units():
    for args in (["--help"], ["paper", "--help"], ["map", "--help"], ["stiffness", "--help"]):
        r = run(*args)
        assert r.returncode == 0
        assert " m" in r.stdout
        assert "N" in r.stdout
    r = run("map", "--help")
    assert "N*m" in r.stdout
    assert "Pa" in r.stdout
    assert "--link-lengths" in r.stdout


def test_console_script():
    exe = shutil.which("parastiff", path=str(Path(sys.executable).parent)) or shutil.which(
        "parastiff"
    )
    if exe is None:
        pytest.skip("the parastiff console script is not installed")
    r = run("stiffness", "0.5", "0.5", "0.5", "--json", exe=[exe])
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["point"] == [0.5, 0.5, 0.5]
    assert run("map", "--wrench", "1", exe=[exe]).returncode == 2


def test_main_in_process(capsys):
    assert cli.main(["stiffness", "0.5", "0.5", "0.5", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["method"] == "vjm"
    assert cli.main(["--help"]) == 0
    assert cli.main(["stiffness", "0", "0", "0.2"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("parastiff: error:")
    assert len(err.strip().splitlines()) == 1


def test_progress_bar_only_on_a_terminal():
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    s = Tty()
    p = Progress(100, stream=s)
    p.stage("vjm fx")
    p(50)
    p(50)
    p.close()
    assert "100.0%" in s.getvalue()
    assert "vjm fx" in s.getvalue()
    assert "#" * 30 in s.getvalue()
    quiet = Tty()
    Progress(100, enabled=False, stream=quiet)(100)
    assert quiet.getvalue() == ""
    pipe = io.StringIO()
    Progress(100, stream=pipe)(100)
    assert pipe.getvalue() == ""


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
