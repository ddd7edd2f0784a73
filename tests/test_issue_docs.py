"""Issue 25, items 6 and 7: the docs say one value per limit, ``stiffness --help`` says what it
prints, the README's quickstart is what the script prints; TOML syntax errors show their line,
column and the offending line; no stray names in the package namespace; no ordering on models.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest

import parastiff as ps

ROOT = Path(__file__).resolve().parent.parent
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def env() -> dict[str, str]:
    """This environment, with the package under test first on the path (the subprocesses run
    in temporary directories, where a relative ``PYTHONPATH`` would find another one)."""
    where = str(Path(ps.__file__).resolve().parent.parent)
    return {**os.environ, "PYTHONPATH": os.pathsep.join([where, os.environ.get("PYTHONPATH", "")])}


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "parastiff", *args],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=cwd,
        env=env(),
    )


def _all_docs() -> str:
    return "\n".join(p.read_text() for p in DOCS)


# ------------------------------------------------------------------ one value for each limit
def test_the_elements_limit_is_documented_as_the_core_constant() -> None:
    text = _all_docs()
    # Every statement of the range of `elements` / `elements_per_link` in the docs.
    found = re.findall(r"`1 ≤ elements ≤ (\d+)`", text)
    found += re.findall(r"elements`? outside\s+`1\.\.=(\d+)`", text)
    found += re.findall(r"elements-per-link`? is at most (\d+)", text)
    assert len(found) >= 3, "expected the limit in model-format.md (twice) and in cli.md"
    # Wherever the constant is named, its value is the one next to it.
    for m in re.finditer(r"MAX_ELEMENTS_PER_LINK", text):
        near = text[max(0, m.start() - 80) : m.end() + 20]
        assert str(ps.MAX_ELEMENTS_PER_LINK) in near, near
    assert {int(n) for n in found} == {ps.MAX_ELEMENTS_PER_LINK}, found
    # ... and the core enforces exactly that value, in the API and in a model file.
    ps.Tripteron(elements_per_link=ps.MAX_ELEMENTS_PER_LINK)
    with pytest.raises(ps.ParastiffError, match=str(ps.MAX_ELEMENTS_PER_LINK)):
        ps.Tripteron(elements_per_link=ps.MAX_ELEMENTS_PER_LINK + 1)
    toml = ps.Model.preset("tripteron").to_toml()
    for n, ok in ((ps.MAX_ELEMENTS_PER_LINK, True), (ps.MAX_ELEMENTS_PER_LINK + 1, False)):
        text_n, done = re.subn(r"(?m)^elements = 1$", f"elements = {n}", toml, count=1)
        assert done == 1
        if ok:
            ps.Model.from_toml(text_n)
        else:
            with pytest.raises(ps.InvalidModelError, match="elements"):
                ps.Model.from_toml(text_n)


def test_the_cli_and_the_api_state_the_same_elements_limit() -> None:
    helptext = " ".join(run("stiffness", "--help").stdout.split())
    assert f"elements per link, 1 to {ps.MAX_ELEMENTS_PER_LINK} " in helptext
    doc = " ".join((ps.Tripteron.__doc__ or "").split())
    assert f"``1 <= n <= MAX_ELEMENTS_PER_LINK`` ({ps.MAX_ELEMENTS_PER_LINK})" in doc


def test_the_dof_limit_is_documented_as_the_core_constant() -> None:
    text = _all_docs() + (ROOT / "python" / "parastiff" / "_errors.py").read_text()
    found = re.findall(r"more than\s+(\d+) joint\s+DOF", text)
    found += re.findall(r"inverse kinematics\s+handles, (\d+)\)", text)
    assert len(found) >= 2, found
    assert {int(n) for n in found} == {ps.MAX_DOF}, found


def test_the_limits_are_ints_of_the_core() -> None:
    assert type(ps.MAX_ELEMENTS_PER_LINK) is int and ps.MAX_ELEMENTS_PER_LINK >= 1
    assert type(ps.MAX_DOF) is int and ps.MAX_DOF >= 6


# ------------------------------------------------------------------ stiffness --help
def _matrix_after(lines: list[str], label: str) -> np.ndarray:
    """The numpy-printed matrix on the lines after the line that starts with ``label``."""
    start = next(i for i, ln in enumerate(lines) if ln.startswith(label)) + 1
    rows = []
    for ln in lines[start:]:
        nums = re.findall(r"[-+]?\d+\.?\d*(?:e[-+]?\d+)?", ln)
        if not ln.lstrip().startswith("[") or not nums:
            break
        rows.append([float(x) for x in nums])
        if ln.rstrip().endswith("]]"):
            break
    return np.array(rows)


def test_stiffness_help_says_what_it_prints() -> None:
    helptext = " ".join(run("stiffness", "--help").stdout.split())
    assert "compliance C = K^-1" in helptext and "C_tt" in helptext
    p = [0.4, 0.6, 0.5]
    out = run("stiffness", *map(str, p))
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    robot = ps.Tripteron()
    # What the help promises is printed, with the values of the API.
    printed = {
        "stiffness matrix K": (robot.stiffness(p), "Cartesian stiffness K"),
        "compliance C = K^-1": (robot.compliance(p), "compliance C = K^-1"),
        "C_tt": (robot.compliance(p)[:3, :3], "translational compliance C_tt"),
    }
    for promised, (expected, label) in printed.items():
        assert promised in helptext
        got = _matrix_after(lines, label)
        assert got.shape == expected.shape, (label, out.stdout)
        np.testing.assert_allclose(got, expected, rtol=1e-5, atol=1e-5 * np.abs(expected).max())
    for promised, label in (("eigenvalues", "eigenvalues:"), ("condition number", "condition")):
        assert promised in helptext
        assert any(ln.startswith(label) for ln in lines), out.stdout
    worst, direction = robot.worst_case(p, 1000.0)[:2]
    assert "worst-case deflection and force direction under a force of --force N" in helptext
    assert f"worst-case deflection under 1000 N: {worst:.6e} m" in out.stdout
    shown = next(ln for ln in lines if ln.startswith("worst-case force direction: "))
    got = [float(v) for v in shown.split("[")[1].rstrip("]").split(",")]
    np.testing.assert_allclose(np.abs(got), np.abs(direction), rtol=1e-5, atol=1e-6)
    # --json: the same quantities.
    doc = json.loads(run("stiffness", *map(str, p), "--json").stdout)
    assert "--json prints the same" in helptext
    keys = ("stiffness", "eigenvalues", "condition_number", "compliance")
    keys += ("translational_compliance", "worst_case_deflection_m", "worst_case_direction")
    assert set(keys) <= set(doc), sorted(doc)
    np.testing.assert_allclose(doc["compliance"], robot.compliance(p), rtol=1e-12)
    np.testing.assert_allclose(doc["worst_case_direction"], got, rtol=1e-5, atol=1e-6)


# ------------------------------------------------------------------ quickstart
def test_the_readme_quickstart_output_is_what_the_script_prints() -> None:
    readme = (ROOT / "README.md").read_text()
    block = re.search(
        r"<!-- BEGIN generated:quickstart [^\n]*-->\n(.*?)<!-- END generated:quickstart -->",
        readme,
        re.DOTALL,
    )
    assert block is not None
    shown = re.findall(r"```text\n(.*?)```", block.group(1), re.DOTALL)
    assert len(shown) == 1
    script = ROOT / "examples" / "quickstart.py"
    printed = subprocess.run(
        [sys.executable, str(script)],
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
        env=env(),
    ).stdout
    assert printed == shown[0], f"README shows:\n{shown[0]}\nthe script prints:\n{printed}"
    code = re.findall(r"```python\n(.*?)```", block.group(1), re.DOTALL)
    body = re.sub(r'\A"""(?:.|\n)*?"""\n+', "", script.read_text())
    assert code == [body.strip("\n") + "\n"]


# ------------------------------------------------------------------ TOML syntax errors
def _syntax_error_text() -> tuple[str, int, str]:
    """A model file whose line 31 has a syntax error: (text, line, the bad line)."""
    bad = "young_modulus = nanx"
    lines = [f"# comment {i}" for i in range(1, 30)] + ["[materials.steel]", bad]
    lines += ["shear_modulus = 8e10", "", "[[legs]]", 'name = "a"']
    return "\n".join(lines) + "\n", 31, bad


def test_a_toml_syntax_error_names_line_and_column_and_shows_the_line(tmp_path: Path) -> None:
    text, line, bad = _syntax_error_text()
    f = tmp_path / "robot.toml"
    f.write_text(text)
    with pytest.raises(ps.InvalidModelError) as info:
        ps.Model.from_file(str(f))
    e = info.value
    column = bad.index("nan") + 1
    assert (e.line, e.column, e.path) == (line, column, None)
    head, *rest = str(e).split("\n")
    assert head == f"{f}: line {line}, column {column}: {e.reason}"
    assert "\n".join(rest) == e.snippet
    source, caret = e.snippet.split("\n")
    assert source == f" {line} | {bad}"
    assert caret.index("^") == source.index(" | ") + 3 + column - 1
    assert set(caret[caret.index("^") :]) == {"^"}
    # The same from a text, with no source name.
    with pytest.raises(ps.InvalidModelError) as again:
        ps.Model.from_toml(text)
    assert str(again.value).startswith(f"line {line}, column {column}: ")


def test_the_documented_syntax_error_is_what_the_library_prints(tmp_path: Path) -> None:
    doc = (ROOT / "docs" / "model-format.md").read_text()
    shown = re.search(r"```text\n(robot\.toml: line \d+, column \d+:.*?)```", doc, re.DOTALL)
    assert shown is not None
    text, _, _ = _syntax_error_text()
    (tmp_path / "robot.toml").write_text(text)
    done = subprocess.run(
        [sys.executable, "-c", "import parastiff as ps; ps.Model.from_file('robot.toml')"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=env(),
    )
    assert done.returncode != 0
    message = done.stderr.split("InvalidModelError: ", 1)[1]
    assert message == shown.group(1)


def test_the_cli_prints_the_syntax_error_with_its_snippet(tmp_path: Path) -> None:
    text, line, bad = _syntax_error_text()
    (tmp_path / "robot.toml").write_text(text)
    r = run("stiffness", "0.5", "0.5", "0.5", "--model", "robot.toml", cwd=tmp_path)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    lines = r.stderr.rstrip("\n").split("\n")
    assert len(lines) == 3, r.stderr
    assert lines[0].startswith("parastiff: error: ") and f"line {line}, column " in lines[0]
    assert lines[1] == f" {line} | {bad}"
    assert lines[2].strip(" |") and set(lines[2].strip(" |")) == {"^"}


def test_other_model_errors_keep_one_line() -> None:
    text = (
        ps.Model.preset("tripteron").to_toml().replace("young_modulus = ", 'young_modulus = "x"#')
    )
    with pytest.raises(ps.InvalidModelError) as info:
        ps.Model.from_toml(text)
    assert "\n" not in str(info.value)
    assert info.value.column is None and info.value.snippet is None
    assert info.value.path is not None and "young_modulus" in info.value.path


# ------------------------------------------------------------------ namespace
def test_every_public_name_is_exported_or_a_submodule() -> None:
    stray = [
        name
        for name in dir(ps)
        if not name.startswith("_")
        and name not in ps.__all__
        and not isinstance(getattr(ps, name), types.ModuleType)
    ]
    assert stray == []
    assert "annotations" not in dir(ps)
    for name in ps.__all__:
        assert hasattr(ps, name), name


def test_a_fresh_import_has_no_stray_names() -> None:
    code = (
        "import types, parastiff as ps; print(sorted(n for n in dir(ps) if not n.startswith('_')"
        " and n not in ps.__all__ and not isinstance(getattr(ps, n), types.ModuleType)))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env())
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"


# ------------------------------------------------------------------ no ordering on models
@pytest.mark.parametrize(
    "make",
    [lambda: ps.Model.preset("gough-stewart"), lambda: ps.Tripteron()],
    ids=["Model", "Tripteron"],
)
def test_models_are_not_ordered(make) -> None:
    a, b = make(), make()
    assert (a == b) is True and (a != b) is False and hash(a) == hash(b)
    assert (a == 1) is False and (a != 1) is True
    for op in ("<", "<=", ">", ">="):
        with pytest.raises(TypeError, match="not supported between instances"):
            eval(f"a {op} b")
    with pytest.raises(TypeError):
        sorted([a, b])
    # No ordering operators of its own (help() lists none): the ones Python finds are
    # object's, which answer NotImplemented.
    for name in ("__lt__", "__le__", "__gt__", "__ge__"):
        assert name not in vars(type(a)), name
        assert getattr(type(a), name) is getattr(object, name), name
        assert getattr(a, name)(b) is NotImplemented, name
    assert "__eq__" in vars(type(a)) and "__hash__" in vars(type(a))
    other = ps.Model.preset("tripteron") if isinstance(a, ps.Model) else ps.Tripteron(elbow=-1)
    assert (a == other) is False and (a != other) is True
