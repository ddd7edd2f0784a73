"""An independent FEA cross-check: OpenSees frame models (``fea.opensees_frame``) against
closed forms and against parastiff.

The frame builder is first checked against closed forms that use neither parastiff nor
OpenSees (a cantilever, rotational springs behind a rigid offset, Gough–Stewart two-force
struts), then against ``ps.Tripteron`` (legs built here from the geometry of
``docs/conventions.md``), then — once ``ps.Model`` exists — against the ``tripteron-platform``
and ``gough-stewart`` presets.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import parastiff as ps
from conftest import rel_err
from fea.opensees_frame import FrameAnalysisError, FrameModelError, stiffness_by_opensees

# ---- closed forms ------------------------------------------------------------------------


def rot(axis: str, angle: float) -> np.ndarray:
    """The rotation by ``angle`` (rad) about the global ``axis`` ("x", "y" or "z")."""
    c, s = np.cos(angle), np.sin(angle)
    i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
    r = np.eye(3)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


def random_rotation(seed: int) -> np.ndarray:
    q, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    return q if np.linalg.det(q) > 0 else -q


def blockdiag(r: np.ndarray) -> np.ndarray:
    t = np.zeros((6, 6))
    t[:3, :3] = t[3:, 3:] = r
    return t


def transport(d: np.ndarray) -> np.ndarray:
    """Maps a twist at a point ``q`` to the twist at ``q + d``: ``v' = v + ω × d``."""
    t = np.eye(6)
    t[:3, 3:] = np.array([[0, d[2], -d[1]], [-d[2], 0, d[0]], [d[1], -d[0], 0]])
    return t


def cantilever_compliance(length: float, ea: float, ei_y: float, ei_z: float, gj: float):
    """Tip compliance of a clamped Euler–Bernoulli beam, local frame (x along the beam):
    ``L/EA, L³/3EI, L/GJ, L/EI`` and the couplings ``±L²/2EI``."""
    c = np.zeros((6, 6))
    c[0, 0] = length / ea
    c[1, 1], c[2, 2] = length**3 / (3 * ei_z), length**3 / (3 * ei_y)
    c[3, 3], c[4, 4], c[5, 5] = length / gj, length / ei_y, length / ei_z
    c[1, 5] = c[5, 1] = length**2 / (2 * ei_z)
    c[2, 4] = c[4, 2] = -(length**2) / (2 * ei_y)
    return c


# ---- layout builders ---------------------------------------------------------------------


def beam(start, end, rigidity: dict[str, float], z_hint, elements: int = 1) -> dict[str, Any]:
    """A beam element whose local z is ``z_hint`` made orthogonal to the beam."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    x = (end - start) / np.linalg.norm(end - start)
    z = np.asarray(z_hint, float) - (np.asarray(z_hint, float) @ x) * x
    z /= np.linalg.norm(z)
    rotation = np.column_stack([x, np.cross(z, x), z])
    return {"kind": "beam", "start": start, "end": end, "rotation": rotation,
            "elements": elements, **rigidity}  # fmt: skip


def joint(kind: str, axis, point, stiffness: float | None = None) -> dict[str, Any]:
    axis = np.asarray(axis, float)
    return {"kind": "joint", "joint": kind, "axis": axis / np.linalg.norm(axis),
            "point": np.asarray(point, float), "stiffness": stiffness}  # fmt: skip


def rod(diameter: float, young: float, shear: float) -> dict[str, float]:
    """Rigidities of a solid circular section."""
    area, i = np.pi * diameter**2 / 4, np.pi * diameter**4 / 64
    return {"ea": young * area, "ei_y": young * i, "ei_z": young * i, "gj": shear * 2 * i}


def rotated(legs: list[dict[str, Any]], r: np.ndarray, about: np.ndarray) -> list[dict[str, Any]]:
    """The same legs rigidly rotated by ``r`` about the point ``about``."""
    out = []
    for leg in legs:
        elements = []
        for e in leg["elements"]:
            e = dict(e)
            for key in ("point", "start", "end"):
                if key in e:
                    e[key] = about + r @ (e[key] - about)
            if "axis" in e:
                e["axis"] = r @ e["axis"]
            if "rotation" in e:
                e["rotation"] = r @ e["rotation"]
            elements.append(e)
        out.append({"name": leg["name"], "elements": elements})
    return out


# ---- (a) beams and rigid offsets against closed forms --------------------------------------

RIGIDITY = {"ea": 1.2e9, "ei_y": 3.0e6, "ei_z": 5.0e6, "gj": 2.0e6}


@pytest.mark.parametrize("elements", [1, 4])
def test_oblique_cantilever_equals_the_closed_form(elements: int) -> None:
    r = random_rotation(1)
    start, length = np.array([0.1, 0.2, 0.3]), 0.8
    end = start + length * r[:, 0]
    e = {"kind": "beam", "start": start, "end": end, "rotation": r, "elements": elements}
    k = stiffness_by_opensees([{"name": "c", "elements": [{**e, **RIGIDITY}]}], end)
    t = blockdiag(r)
    expected = t @ cantilever_compliance(length, **RIGIDITY) @ t.T
    assert rel_err(np.linalg.inv(k), expected) < 1e-12


def test_springs_behind_a_rigid_offset_equal_the_closed_form() -> None:
    # A vertical cantilever, three elastic revolutes about x, y, z at its tip, a rigid offset
    # to the platform point: a run of four constraints (the chain-avoidance path).
    tip, point = np.array([0.0, 0.0, 1.0]), np.array([0.2, 0.1, 1.3])
    springs = (1e5, 2e5, 3e5)
    chain = [beam([0, 0, 0], tip, RIGIDITY, [1, 0, 0])]
    chain += [joint("revolute", np.eye(3)[i], tip, k) for i, k in enumerate(springs)]
    chain.append({"kind": "rigid", "start": tip, "end": point})
    k = stiffness_by_opensees([{"name": "s", "elements": chain}], point)
    t = blockdiag(chain[0]["rotation"])
    c_tip = t @ cantilever_compliance(1.0, **RIGIDITY) @ t.T
    c_tip[3:, 3:] += np.diag([1 / s for s in springs])
    d = transport(point - tip)
    assert rel_err(np.linalg.inv(k), d @ c_tip @ d.T) < 1e-10


def test_springs_at_the_ground_equal_the_closed_form() -> None:
    # Three elastic revolutes about x, y, z at the ground, then a cantilever: a run of three
    # constraints from the ground (fixed DOFs, one equalDOF, one penalty edge).
    springs, tip = (1e5, 2e5, 3e5), np.array([0.3, -0.2, 0.9])
    chain = [joint("revolute", np.eye(3)[i], [0, 0, 0], k) for i, k in enumerate(springs)]
    chain.append(beam([0, 0, 0], tip, RIGIDITY, [1, 0, 0]))
    k = stiffness_by_opensees([{"name": "g", "elements": chain}], tip)
    t, d = blockdiag(chain[-1]["rotation"]), transport(tip)
    base = np.zeros((6, 6))
    base[3:, 3:] = np.diag([1 / s for s in springs])
    length = float(np.linalg.norm(tip))
    expected = d @ base @ d.T + t @ cantilever_compliance(length, **RIGIDITY) @ t.T
    assert rel_err(np.linalg.inv(k), expected) < 1e-10


# ---- (b) Gough–Stewart two-force struts against the closed form ----------------------------

STRUT = rod(0.05, 2.1e11, 8.1e10)
ACTUATOR = 2.0e7


def hexapod(p: np.ndarray, r: np.ndarray) -> tuple[list[dict[str, Any]], np.ndarray]:
    """Six U-P-S struts (oblique U axes, oblique elastic prismatic actuator, S as revolutes
    about x, y, z) to a rigid platform at ``p`` with orientation ``r``, and the closed form
    ``K = Σ kᵢ sᵢ sᵢᵀ``, ``sᵢ = [nᵢ; (Aᵢ − p) × nᵢ]``, ``1/kᵢ = 1/k_a + Lᵢ/EA`` (Gosselin)."""
    legs, k = [], np.zeros((6, 6))
    for i in range(6):
        side = -1 if i % 2 == 0 else 1
        tb, tp = np.radians(120 * (i // 2) + 12 * side), np.radians(120 * (i // 2) + 60 * side)
        base = np.array([0.5 * np.cos(tb), 0.5 * np.sin(tb), 0.0])
        attach = p + r @ np.array([0.3 * np.cos(tp), 0.3 * np.sin(tp), 0.0])
        length = float(np.linalg.norm(attach - base))
        n = (attach - base) / length
        a1 = np.cross(n, [0.0, 0.0, 1.0])
        a1 /= np.linalg.norm(a1)
        middle = base + 0.45 * length * n
        chain = [
            joint("revolute", a1, base),
            joint("revolute", np.cross(n, a1), base),
            beam(base, middle, STRUT, a1),
            joint("prismatic", n, middle, ACTUATOR),
            beam(middle, attach, STRUT, a1, elements=2),
            *(joint("revolute", np.eye(3)[j], attach) for j in range(3)),
            {"kind": "rigid", "start": attach, "end": p},
        ]
        legs.append({"name": f"S{i}", "elements": chain})
        s = np.concatenate([n, np.cross(attach - p, n)])
        k += np.outer(s, s) / (1 / ACTUATOR + length / STRUT["ea"])
    return legs, k


@pytest.mark.parametrize("seed", range(4))
def test_two_force_struts_equal_the_closed_form(seed: int) -> None:
    rng = np.random.default_rng(seed)
    p = np.array([0.0, 0.0, 0.6]) + rng.uniform(-0.05, 0.05, 3)
    r = rot("z", rng.uniform(-0.2, 0.2)) @ rot("y", rng.uniform(-0.1, 0.1))
    legs, expected = hexapod(p, r @ rot("x", rng.uniform(-0.1, 0.1)))
    assert rel_err(stiffness_by_opensees(legs, p), expected) < 1e-10


# ---- (c) the paper's Tripteron, legs from docs/conventions.md -----------------------------

#: docs/conventions.md, "The legs": each leg's base frame (origin, rotation); the actuator
#: axis is its local z.
TRIPTERON_BASES = {
    "X": (np.array([0.0, 1.0, 0.0]), rot("y", np.pi / 2) @ rot("z", np.pi)),
    "Y": (np.array([0.0, 0.0, 1.0]), rot("x", -np.pi / 2)),
    "Z": (np.zeros(3), np.eye(3)),
}
LINK = 0.75
ALUMINIUM_ROD = rod(0.15, 7.0e10, 2.55e10)


def tripteron_legs(p: np.ndarray) -> list[dict[str, Any]]:
    """P-R-R-R legs at platform point ``p`` (``docs/conventions.md``, elbow ``sin q₂ > 0``)."""
    legs = []
    for name, (origin, base) in TRIPTERON_BASES.items():
        axis = np.round(base[:, 2])  # exactly ±e_i: the actuator axes are X, Y, Z (conventions.md)
        x, y, d = base.T @ (p - origin)
        c2 = (x * x + y * y - 2 * LINK**2) / (2 * LINK**2)
        q1 = np.arctan2(y, x) - np.arctan2(LINK * np.sqrt(1 - c2 * c2), LINK * (1 + c2))
        carriage = origin + base @ np.array([0.0, 0.0, d])
        elbow = carriage + base @ (LINK * np.array([np.cos(q1), np.sin(q1), 0.0]))
        chain = [
            joint("prismatic", axis, carriage, 1e6),
            joint("revolute", axis, carriage),
            beam(carriage, elbow, ALUMINIUM_ROD, axis),
            joint("revolute", axis, elbow),
            beam(elbow, p, ALUMINIUM_ROD, axis),
            joint("revolute", axis, p),
        ]
        legs.append({"name": name, "elements": chain})
    return legs


TRIPTERON_POSES = [[0.5, 0.5, 0.5], [0.2, 0.7, 0.4], [0.8, 0.3, 0.6], [0.9, 0.1, 0.9]]


@pytest.mark.parametrize("point", TRIPTERON_POSES)
def test_tripteron_equals_parastiff(point: list[float]) -> None:
    p = np.array(point)
    k = stiffness_by_opensees(tripteron_legs(p), p)
    assert rel_err(k, ps.Tripteron().stiffness(p, method="vjm")) < 1e-10


def test_rigid_offsets_from_the_ground_change_nothing() -> None:
    # The ground moved away from each leg's first joint by a rigid offset: still the ground.
    p = np.array([0.3, 0.6, 0.7])
    legs = tripteron_legs(p)
    for leg in legs:
        first = leg["elements"][0]["point"]
        offset = {"kind": "rigid", "start": first + np.array([0.1, -0.2, 0.3]), "end": first}
        leg["elements"].insert(0, offset)
    k = stiffness_by_opensees(legs, p)
    assert rel_err(k, ps.Tripteron().stiffness(p, method="vjm")) < 1e-10


def test_tripteron_centre_compliance_is_the_spec_value() -> None:
    p = np.array([0.5, 0.5, 0.5])
    c = np.linalg.inv(stiffness_by_opensees(tripteron_legs(p), p))
    assert abs(c[0, 0] - 1.203e-6) < 1e-9 and abs(c[0, 0] - c[2, 2]) < 1e-15


@pytest.mark.parametrize("point", TRIPTERON_POSES)
def test_tripteron_seen_from_an_offset_point_equals_parastiff(point: list[float]) -> None:
    # Each leg's last revolute, then a rigid offset to q: the pattern of a platform with
    # attachments (the revolute becomes penalty springs). C_q = D C_p Dᵀ, D = transport(q − p).
    p = np.array(point)
    q = p + np.array([0.05, -0.08, 0.1])
    legs = tripteron_legs(p)
    middle = p + np.array([0.1, 0.0, 0.0])  # two rigid offsets in a row: one body
    for leg in legs:
        leg["elements"].append({"kind": "rigid", "start": p, "end": middle})
        leg["elements"].append({"kind": "rigid", "start": middle, "end": q})
    d = transport(q - p)
    c_p = np.linalg.inv(ps.Tripteron().stiffness(p, method="vjm"))
    expected = np.linalg.inv(d @ c_p @ d.T)
    assert rel_err(stiffness_by_opensees(legs, q), expected) < 1e-9


@pytest.mark.parametrize("point", TRIPTERON_POSES[:2])
def test_rotated_tripteron_with_oblique_axes_equals_parastiff(point: list[float]) -> None:
    # Every joint axis oblique: the penalty path throughout, in a loaded closed-loop frame.
    p, r = np.array(point), random_rotation(3)
    k = stiffness_by_opensees(rotated(tripteron_legs(p), r, p), p)
    t = blockdiag(r)
    assert rel_err(k, t @ ps.Tripteron().stiffness(p, method="vjm") @ t.T) < 1e-9


# ---- typed errors ----------------------------------------------------------------------------


def test_bad_descriptions_raise_frame_model_errors() -> None:
    p = np.array([0.5, 0.5, 0.5])
    good = tripteron_legs(p)
    x = good[0]["elements"]
    cases = {
        "missing": [{"name": "a", "elements": [{"kind": "joint", "joint": "revolute"}]}],
        "expected joint, beam or rigid": [{"name": "a", "elements": [{"kind": "spring"}]}],
        "not at the previous end": [{"name": "X", "elements": x[:2] + x[3:]}],
        "not at the platform point": [{"name": "X", "elements": x[:-2]}],
        "non-empty list": [],
    }
    for message, legs in cases.items():
        with pytest.raises(FrameModelError, match=message):
            stiffness_by_opensees(legs, p)
    bad_axis = tripteron_legs(p)
    bad_axis[0]["elements"][1] = {**bad_axis[0]["elements"][1], "axis": [2.0, 0.0, 0.0]}
    with pytest.raises(FrameModelError, match="unit"):
        stiffness_by_opensees(bad_axis, p)
    with pytest.raises(FrameModelError, match="platform_point"):
        stiffness_by_opensees(good, [np.nan, 0.5, 0.5])


def test_a_mechanism_raises_a_frame_analysis_error() -> None:
    p = np.array([0.5, 0.5, 0.5])
    with pytest.raises(FrameAnalysisError):
        stiffness_by_opensees(tripteron_legs(p)[:2], p)  # two legs: the platform moves freely


# ---- presets, against ps.Model (run by the lead once the bindings land) ---------------------

#: Keys each element of ``robot.posed_legs`` must carry for the frame: the planned layout
#: ``kind, joint, elastic, start, end, axis`` plus the rigidities and frames.
JOINT_KEYS = ("joint", "elastic", "start", "axis", "stiffness")
BEAM_KEYS = ("start", "end", "rotation", "ea", "ei_y", "ei_z", "gj", "elements")


def legs_layout(robot: Any, point: np.ndarray, orientation: np.ndarray) -> list[dict[str, Any]]:
    """``robot.posed_legs(point, orientation=r)`` in the frame builder's layout.

    Each leg must be ``{"name", "elements": [...]}`` in chain order, each element a dict with
    ``kind`` and: joints ``joint`` (``"revolute"``/``"prismatic"``), ``elastic``, ``start``
    (the joint's point), ``axis`` (unit, global) and ``stiffness`` (read when elastic);
    beams :data:`BEAM_KEYS` (``rotation``: columns local x, y, z in the global frame;
    rigidities ``EA`` N, ``EI_y``, ``EI_z``, ``GJ`` N·m²; ``elements`` sub-elements); rigid
    offsets ``start``, ``end``. A missing key fails the test naming it.
    """
    legs = []
    for leg in robot.posed_legs(point, orientation=orientation):
        elements = []
        for i, e in enumerate(leg["elements"]):
            need = {"joint": JOINT_KEYS, "beam": BEAM_KEYS, "rigid": ("start", "end")}
            missing = [k for k in need.get(e.get("kind"), ("kind",)) if k not in e]
            if missing:
                pytest.fail(f"posed_legs: leg {leg['name']!r} element {i} lacks {missing}")
            if e["kind"] == "joint":
                stiffness = e["stiffness"] if e["elastic"] else None
                elements.append(joint(e["joint"], e["axis"], e["start"], stiffness))
            elif e["kind"] == "beam":
                elements.append({"kind": "beam", **{k: e[k] for k in BEAM_KEYS}})
                elements[-1]["rotation"] = np.asarray(e["rotation"], float)
            else:
                elements.append({"kind": "rigid", "start": e["start"], "end": e["end"]})
        legs.append({"name": leg["name"], "elements": elements})
    return legs


def preset_poses(robot: Any, n: int, tilt: float, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """``n`` regular poses (point, orientation) inside the model's ``[workspace]`` (shrunk by
    10 % towards its centre), orientations within ``tilt`` rad of its ``rpy``."""
    tomllib = pytest.importorskip("tomllib", reason="reading [workspace] needs Python >= 3.11")

    ws = tomllib.loads(robot.to_toml()).get("workspace")
    if ws is None:
        pytest.fail(f"{robot.name!r} has no [workspace] to take poses from")
    lo, hi = np.array(ws["min"], float), np.array(ws["max"], float)
    lo, hi = lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo)
    roll, pitch, yaw = ws.get("rpy", [0.0, 0.0, 0.0])
    rng = np.random.default_rng(seed)
    poses = []
    for _ in range(20 * n):
        point = rng.uniform(lo, hi)
        dr, dp, dy = rng.uniform(-tilt, tilt, 3)
        r = rot("z", yaw + dy) @ rot("y", pitch + dp) @ rot("x", roll + dr)
        k, ok = robot.stiffness(point[None], orientation=r, on_error="nan")
        if np.all(ok) and np.all(np.isfinite(k)):
            poses.append((point, r))
        if len(poses) == n:
            return poses
    pytest.fail(f"fewer than {n} regular poses found in the workspace of {robot.name!r}")


def check_against_opensees(robot: Any, n: int, tilt: float, seed: int) -> int:
    """Asserts ``robot``'s VJM stiffness equals the OpenSees frame's to 1e-8 at ``n`` poses."""
    for point, r in preset_poses(robot, n, tilt, seed):
        expected = stiffness_by_opensees(legs_layout(robot, point, r), point)
        k = robot.stiffness(point, orientation=r, method="vjm")
        assert rel_err(k, expected) < 1e-8, (robot.name, point.tolist(), r.tolist())
    return n


@pytest.mark.skipif(not hasattr(ps, "Model"), reason="ps.Model is not on this branch yet")
@pytest.mark.parametrize(("preset", "tilt"), [("tripteron-platform", 0.0), ("gough-stewart", 0.1)])
def test_preset_equals_opensees(preset: str, tilt: float) -> None:
    assert check_against_opensees(ps.Model.preset(preset), 12, tilt, seed=len(preset)) == 12


class TripteronStandIn:
    """``ps.Tripteron`` behind the planned ``ps.Model`` interface (``posed_legs``,
    ``stiffness(..., orientation=)``, ``to_toml``, ``name``), so that the preset machinery
    above (adapter, pose sampler) runs before ``ps.Model`` lands."""

    name = "tripteron stand-in"

    def posed_legs(self, point: np.ndarray, orientation: np.ndarray) -> list[dict[str, Any]]:
        assert np.allclose(orientation, np.eye(3))
        legs = []
        for leg in tripteron_legs(np.asarray(point, float)):
            elements = []
            for e in leg["elements"]:
                if e["kind"] == "joint":
                    elastic = e["stiffness"] is not None
                    elements.append({"kind": "joint", "joint": e["joint"], "elastic": elastic,
                                     "start": e["point"], "end": e["point"], "axis": e["axis"],
                                     "stiffness": e["stiffness"] if elastic else 0.0})  # fmt: skip
                else:
                    elements.append(dict(e))
            legs.append({"name": leg["name"], "elements": elements})
        return legs

    def stiffness(self, points: Any, orientation: np.ndarray, **kwargs: Any) -> Any:
        assert np.allclose(orientation, np.eye(3))
        return ps.Tripteron().stiffness(points, **kwargs)

    def to_toml(self) -> str:
        return "[workspace]\nmin = [0.0, 0.0, 0.0]\nmax = [1.0, 1.0, 1.0]\nrpy = [0.0, 0.0, 0.0]\n"


def test_the_preset_check_runs_on_a_stand_in() -> None:
    assert check_against_opensees(TripteronStandIn(), 10, 0.0, seed=7) == 10
