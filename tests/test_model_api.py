"""``ps.Model``: presets against ``ps.Tripteron``, round trips, orientations, statuses, errors."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import parastiff as ps

PRESETS = ps.Model.presets()


def _rz(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class _Rotation:
    """A stand-in for scipy's ``Rotation``: anything with ``as_matrix()``."""

    def __init__(self, m: np.ndarray) -> None:
        self._m = m

    def as_matrix(self) -> np.ndarray:
        return self._m


def _grid(n: int = 21) -> np.ndarray:
    t = np.linspace(0.0, 1.0, n)
    return np.stack(np.meshgrid(t, t, t, indexing="ij"), axis=-1).reshape(-1, 3)


def test_presets_sorted() -> None:
    assert tuple(sorted(PRESETS)) == PRESETS
    assert {"tripteron", "gough-stewart", "tripteron-platform"} <= set(PRESETS)


@pytest.mark.parametrize("method", ["vjm", "msa"])
def test_tripteron_preset_equals_class_on_grid(method: str) -> None:
    pts = _grid()
    model, robot = ps.Model.preset("tripteron"), ps.Tripteron()
    np.testing.assert_array_equal(model.status(pts), robot.status(pts))
    km, okm = model.stiffness(pts, method, on_error="nan")
    kt, okt = robot.stiffness(pts, method, on_error="nan")
    np.testing.assert_array_equal(okm, okt)
    assert okm.sum() > 0
    scale = np.abs(kt[okt]).max(axis=(1, 2))[:, None, None]
    assert np.all(np.abs(km[okm] - kt[okt]) <= 1e-10 * scale)


@pytest.mark.parametrize("name", PRESETS)
def test_round_trips(name: str, tmp_path) -> None:
    m = ps.Model.preset(name)
    again = ps.Model.from_toml(m.to_toml())
    assert again == m and hash(again) == hash(m)
    assert pickle.loads(pickle.dumps(m)) == m
    # Equal models from different texts hash alike (the hash once came from to_toml(),
    # which re-writes the parsed text): an unused material changes the text, not the model.
    text = m.to_toml() + "\n[materials.unused]\nyoung_modulus = 1.0e9\nshear_modulus = 4.0e8\n"
    other = ps.Model.from_toml(text)
    assert other == m and hash(other) == hash(m)
    f = tmp_path / "robot.toml"
    f.write_text(m.to_toml())
    assert ps.Model.from_file(str(f)) == m
    assert sum(leg["dof"] for leg in m.legs) > 0
    assert m != ps.Model.preset(next(p for p in PRESETS if p != name))


def _rotating_preset() -> ps.Model:
    return ps.Model.preset("gough-stewart")


def _ws_points(m: ps.Model, n: int = 5) -> np.ndarray:
    ws = m.workspace
    assert ws is not None
    lo, hi = np.array(ws["min"]), np.array(ws["max"])
    t = np.linspace(0.25, 0.75, n)[:, None]
    return lo + t * (hi - lo)


def test_rotation_object_matrix_and_per_row_agree() -> None:
    m = _rotating_preset()
    pts = _ws_points(m)
    r = _rz(0.05)
    by_matrix = m.stiffness(pts, orientation=r)
    np.testing.assert_array_equal(m.stiffness(pts, orientation=_Rotation(r)), by_matrix)
    try:
        from scipy.spatial.transform import Rotation
    except ImportError:
        pass
    else:
        # SciPy's matrix may differ from `r` in the last bits, so K agrees to rounding
        # relative to each pose's largest entry (entries that vanish in exact arithmetic
        # carry rounding noise of that size).
        k = m.stiffness(pts, orientation=Rotation.from_matrix(r))
        scale = np.abs(by_matrix).max(axis=(1, 2))
        assert (np.abs(k - by_matrix).max(axis=(1, 2)) <= 1e-12 * scale).all()
    # Per-row orientations equal row-by-row single calls; a rotation changes K.
    rs = np.stack([_rz(a) for a in np.linspace(-0.1, 0.1, len(pts))])
    rows = m.stiffness(pts, orientation=rs)
    for i in range(len(pts)):
        np.testing.assert_array_equal(rows[i], m.stiffness(pts[i], orientation=rs[i]))
    assert not np.allclose(rows[0], m.stiffness(pts[0]))


def test_status_rows_agree_with_single_calls() -> None:
    m = ps.Model.preset("tripteron")
    pts = np.array([[0.5, 0.5, 0.5], [0.0, 0.0, 0.3], [5.0, 5.0, 5.0], [np.nan, 0.5, 0.5]])
    st = m.status(pts)
    assert list(st) == [m.status(p) for p in pts]
    assert st[0] == "ok" and st[1] == "singular" and st[3] == "invalid"
    assert st[2] in ("unreachable", "singular")
    k, ok = m.stiffness(pts, on_error="nan")
    np.testing.assert_array_equal(ok, st == "ok")
    assert np.isnan(k[~ok]).all()


def test_inverse_kinematics_layout() -> None:
    m = ps.Model.preset("tripteron")
    q = m.inverse_kinematics(np.array([[0.5, 0.5, 0.5], [0.4, 0.6, 0.5]]))
    assert q.shape == (2, sum(leg["dof"] for leg in m.legs))
    assert np.isfinite(q).all()


def test_posed_legs_fea_keys() -> None:
    m = _rotating_preset()
    legs = m.posed_legs(_ws_points(m)[2])
    assert [leg["name"] for leg in legs] == [leg["name"] for leg in m.legs]


def test_bad_model_text_raises_invalid_model_error(tmp_path) -> None:
    text = ps.Model.preset("tripteron").to_toml() + "\n[bogus_section]\nx = 1\n"
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(ps.InvalidModelError) as e:
        ps.Model.from_file(str(f))
    assert isinstance(e.value, ps.ParastiffError)
    assert e.value.source is not None and "bad.toml" in e.value.source
    assert e.value.line == text.splitlines().index("[bogus_section]") + 1
    assert "bad.toml" in str(e.value)
    again = pickle.loads(pickle.dumps(e.value))
    assert (again.path, again.line, str(again)) == (e.value.path, e.value.line, str(e.value))
    with pytest.raises(ps.InvalidModelError):
        ps.Model.from_toml("not = [valid")
    with pytest.raises(ps.InvalidModelError):
        ps.Model.preset("no-such-robot")


@pytest.mark.parametrize(
    "bad",
    [2.0 * np.eye(3), np.diag([1.0, 1.0, -1.0]), np.full((3, 3), np.nan), np.eye(2)],
)
def test_non_rotation_orientation_raises(bad: np.ndarray) -> None:
    m = _rotating_preset()
    with pytest.raises(ps.InvalidParameterError):
        m.stiffness(_ws_points(m), orientation=bad)


def _gosselin(robot, point, orientation):
    """Gosselin's strut mapping ``K = Σ kᵢ sᵢ sᵢᵀ`` from the posed geometry alone: each UPS
    leg is a two-force member from its first joint (the U) to its last joint (the S), with
    ``1/kᵢ`` the sum of its elastic joints' ``1/k`` and its beams' ``L/EA``."""
    p = np.asarray(point, dtype=float)
    k = np.zeros((6, 6))
    for leg in robot.posed_legs(point, orientation=orientation):
        joints = [e for e in leg["elements"] if e["kind"] == "joint"]
        base, tip = np.asarray(joints[0]["point"]), np.asarray(joints[-1]["point"])
        n = (tip - base) / np.linalg.norm(tip - base)
        c = sum(1.0 / e["stiffness"] for e in joints if e["elastic"])
        c += sum(
            np.linalg.norm(np.asarray(e["end"]) - np.asarray(e["start"])) / e["ea"]
            for e in leg["elements"]
            if e["kind"] == "beam"
        )
        s = np.concatenate([n, np.cross(tip - p, n)])
        k += np.outer(s, s) / c
    return k


def test_gough_stewart_preset_from_python_is_gosselins_strut_mapping():
    """The Python `Model` (points, orientations, batching) against an independent closed
    form computed here in numpy, at oriented poses of the preset's workspace."""
    robot = ps.Model.preset("gough-stewart")
    rng = np.random.default_rng(7)
    points = np.column_stack(
        [rng.uniform(-0.1, 0.1, 12), rng.uniform(-0.1, 0.1, 12), rng.uniform(0.7, 0.9, 12)]
    )
    rots = []
    for axis, angle in zip(rng.normal(size=(12, 3)), rng.uniform(-0.2, 0.2, 12)):
        a = axis / np.linalg.norm(axis)
        w = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
        rots.append(np.eye(3) + np.sin(angle) * w + (1 - np.cos(angle)) * w @ w)
    rots = np.array(rots)
    for method, solver in (("vjm", None), ("msa", "chain"), ("msa", "sparse")):
        kw = {"solver": solver} if solver else {}
        ks = robot.stiffness(points, method=method, orientation=rots, **kw)
        for p, r, k in zip(points, rots, ks):
            ref = _gosselin(robot, p, r)
            assert np.abs(k - ref).max() <= 1e-10 * np.abs(ref).max(), (method, solver, p)


def _one_leg_model(passive_revolutes: int) -> str:
    """A one-leg model file whose chain has `passive_revolutes` revolutes, then an actuator
    and a link: ``passive_revolutes + 1`` joint DOF (the core's issue_leg_dof_limit test)."""
    revolutes = '  { joint = "revolute", axis = [0, 0, 1] },\n' * passive_revolutes
    return (
        "[materials.steel]\nyoung_modulus = 2.1e11\nshear_modulus = 8.1e10\n"
        '[sections.rod]\nshape = "circle"\ndiameter = 0.02\n'
        '[[legs]]\nname = "A"\nbase = { xyz = [0, 0, 0] }\nattach = { xyz = [0, 0, 0] }\n'
        "chain = [\n"
        f"{revolutes}"
        '  { joint = "prismatic", axis = [0, 0, 1], stiffness = 1e6 },\n'
        '  { link = [0, 0, 0.5], material = "steel", section = "rod" },\n'
        "]\n"
    )


def test_a_leg_beyond_the_ik_limit_is_a_model_error(tmp_path) -> None:
    """A 13-DOF leg (the IK handles 12) is refused when the model is read, as an
    ``InvalidModelError`` naming the chain and its line. (The core's ``TooManyJoints``, of a
    model built from parts, maps to the same class; no Python call builds a model from
    parts, so a file is the reachable path.)"""
    assert ps.Model.from_toml(_one_leg_model(11)).legs[0]["dof"] == 12
    text = _one_leg_model(12)
    f = tmp_path / "long_leg.toml"
    f.write_text(text)
    for build, source in (
        (lambda: ps.Model.from_toml(text), None),
        (lambda: ps.Model.from_file(f), str(f)),
    ):
        with pytest.raises(ps.InvalidModelError) as e:
            build()
        assert (e.value.source, e.value.path, e.value.line) == (source, "legs[0].chain", 11)
        assert "13 joint DOF" in e.value.reason and "at most 12" in e.value.reason
