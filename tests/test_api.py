"""The numpy API of ``parastiff.Tripteron``: shapes, agreement of the methods, physics."""

from __future__ import annotations

import numpy as np
import pytest

import parastiff as ps
from conftest import regular_points, rel_err

CENTRE = [0.5, 0.5, 0.5]
MSA_SOLVERS = ["auto", "dense", "sparse", "chain"]


def test_public_names() -> None:
    for name in ps.__all__:
        assert hasattr(ps, name), name
    assert isinstance(ps.__version__, str)
    assert ps.LEGS == ("X", "Y", "Z")


def test_single_point_shapes(robot: ps.Tripteron) -> None:
    k = robot.stiffness(CENTRE)
    assert k.shape == (6, 6)
    assert k.dtype == np.float64
    assert robot.deflection(CENTRE, [1000.0, 0, 0, 0, 0, 0]).shape == (6,)
    assert isinstance(robot.max_deflection(CENTRE, force=1000.0), float)
    assert isinstance(robot.condition_number(CENTRE), float)
    d, direction = robot.worst_case(CENTRE)
    assert isinstance(d, float)
    assert direction.shape == (3,)
    assert robot.inverse_kinematics(CENTRE).shape == (3, 4)


def test_batch_shapes(robot: ps.Tripteron, points: np.ndarray) -> None:
    n = len(points)
    k = robot.stiffness(points, method="msa")
    assert k.shape == (n, 6, 6)
    assert k.dtype == np.float64
    assert k.flags.c_contiguous
    assert robot.deflection(points, [0, 0, 1000.0, 0, 0, 0]).shape == (n, 6)
    assert robot.max_deflection(points, force=1000.0).shape == (n,)
    assert robot.condition_number(points).shape == (n,)
    d, direction = robot.worst_case(points)
    assert d.shape == (n,)
    assert direction.shape == (n, 3)
    assert robot.inverse_kinematics(points).shape == (n, 3, 4)


def test_empty_batch(robot: ps.Tripteron) -> None:
    assert robot.stiffness(np.zeros((0, 3))).shape == (0, 6, 6)
    assert robot.max_deflection(np.zeros((0, 3))).shape == (0,)
    k, ok = robot.stiffness(np.zeros((0, 3)), on_error="nan")
    assert k.shape == (0, 6, 6)
    assert ok.shape == (0,)


@pytest.mark.parametrize("solver", MSA_SOLVERS)
def test_vjm_equals_msa(robot: ps.Tripteron, points: np.ndarray, solver: str) -> None:
    k_vjm = robot.stiffness(points, method="vjm")
    k_msa = robot.stiffness(points, method="msa", solver=solver)
    for a, b in zip(k_msa, k_vjm):
        assert rel_err(a, b) < 1e-11


def test_method_aliases(robot: ps.Tripteron, points: np.ndarray) -> None:
    p = points[:5]
    # "msa" alone is the core's default solver, "auto": the chain condensation for serial legs.
    np.testing.assert_array_equal(robot.stiffness(p, "msa"), robot.stiffness(p, "msa-chain"))
    np.testing.assert_array_equal(
        robot.stiffness(p, "msa", solver="auto"), robot.stiffness(p, "msa")
    )
    np.testing.assert_array_equal(
        robot.stiffness(p, "msa", solver="sparse"), robot.stiffness(p, "msa-sparse")
    )
    np.testing.assert_array_equal(
        robot.stiffness(p, "msa-sparse", solver="sparse"), robot.stiffness(p, "msa-sparse")
    )


def test_finite_difference_vjm_close(robot: ps.Tripteron, points: np.ndarray) -> None:
    k = robot.stiffness(points[:10], method="vjm")
    k_fd = robot.stiffness(points[:10], method="vjm-fd")
    for a, b in zip(k_fd, k):
        assert rel_err(a, b) < 1e-6


def test_symmetric_positive_definite(robot: ps.Tripteron, points: np.ndarray) -> None:
    for method in ["vjm", "msa"]:
        for k in robot.stiffness(points, method=method):
            assert rel_err(k, k.T) < 1e-12
            assert np.linalg.eigvalsh(k).min() > 0.0
            np.linalg.cholesky(k)


def test_batch_equals_loop(robot: ps.Tripteron, points: np.ndarray) -> None:
    wrench = np.array([100.0, -200.0, 300.0, 10.0, -20.0, 5.0])
    for method in ["vjm", "msa"]:
        ks = robot.stiffness(points, method=method)
        ts = robot.deflection(points, wrench, method=method)
        ms = robot.max_deflection(points, 1000.0, method=method)
        cs = robot.condition_number(points, method=method)
        for i, p in enumerate(points):
            np.testing.assert_allclose(ks[i], robot.stiffness(p, method=method), rtol=1e-14)
            np.testing.assert_allclose(
                ts[i], robot.deflection(p, wrench, method=method), rtol=1e-13
            )
            assert ms[i] == pytest.approx(robot.max_deflection(p, 1000.0, method=method), rel=1e-13)
            assert cs[i] == pytest.approx(robot.condition_number(p, method=method), rel=1e-12)
    ik = robot.inverse_kinematics(points)
    for i, p in enumerate(points):
        np.testing.assert_array_equal(ik[i], robot.inverse_kinematics(p))


def test_centre_compliance(robot: ps.Tripteron) -> None:
    """docs/conventions.md, 'What "correct" means': at the cube centre the translational
    compliances are equal, ≈ 1.203e-6 m/N."""
    c = np.linalg.inv(robot.stiffness(CENTRE, method="msa"))
    diag = np.diag(c)[:3]
    assert diag == pytest.approx([1.203e-6] * 3, rel=1e-3)
    assert np.ptp(diag) < 1e-12 * diag[0]


def test_deflection_solves_k(robot: ps.Tripteron, points: np.ndarray) -> None:
    rng = np.random.default_rng(3)
    wrenches = rng.normal(size=(len(points), 6)) * [1e3, 1e3, 1e3, 1e2, 1e2, 1e2]
    ks = robot.stiffness(points)
    ts = robot.deflection(points, wrenches)  # one wrench per row
    for k, w, t in zip(ks, wrenches, ts):
        np.testing.assert_allclose(k @ t, w, rtol=1e-9, atol=1e-9 * np.abs(w).max())
    # One pose, many wrenches.
    many = robot.deflection(points[0], wrenches)
    assert many.shape == (len(points), 6)
    np.testing.assert_allclose(many, np.linalg.solve(ks[0], wrenches.T).T, rtol=1e-9, atol=1e-15)


def test_max_deflection_is_worst_case(robot: ps.Tripteron, points: np.ndarray) -> None:
    force = 1000.0
    ks = robot.stiffness(points)
    m = robot.max_deflection(points, force=force)
    d, dirs = robot.worst_case(points, force=force)
    np.testing.assert_array_equal(m, d)
    for k, mi, u in zip(ks, m, dirs):
        c_tt = np.linalg.inv(k)[:3, :3]
        assert mi == pytest.approx(force * np.linalg.eigvalsh(c_tt).max(), rel=1e-9)
        assert np.linalg.norm(u) == pytest.approx(1.0, rel=1e-12)
        t = np.linalg.solve(k, np.concatenate([force * u, np.zeros(3)]))
        assert np.linalg.norm(t[:3]) == pytest.approx(mi, rel=1e-9)
        # No axis force does worse.
        for axis in range(3):
            w = np.zeros(6)
            w[axis] = force
            t = np.linalg.solve(k, w)
            assert np.linalg.norm(t[:3]) <= mi * (1 + 1e-12)


def test_force_scales_linearly(robot: ps.Tripteron, points: np.ndarray) -> None:
    np.testing.assert_allclose(
        robot.max_deflection(points, force=2000.0), 2 * robot.max_deflection(points, force=1000.0)
    )


def test_condition_number_grows_towards_a_singularity(robot: ps.Tripteron) -> None:
    # Towards the edge x = y = 0 (leg Z folds).
    path = np.array([[s, s, 0.5] for s in [0.3, 0.1, 0.01, 0.001]])
    cond = robot.condition_number(path)
    assert np.all(cond >= 1.0)
    assert np.all(np.diff(cond) > 0)


def test_inverse_kinematics(robot: ps.Tripteron, points: np.ndarray) -> None:
    ik = robot.inverse_kinematics(points)
    # d_x = x, d_y = y, d_z = z (paper eq. 2); rows are legs X, Y, Z.
    np.testing.assert_allclose(ik[:, 0, 0], points[:, 0], atol=1e-14)
    np.testing.assert_allclose(ik[:, 1, 0], points[:, 1], atol=1e-14)
    np.testing.assert_allclose(ik[:, 2, 0], points[:, 2], atol=1e-14)
    np.testing.assert_allclose(ik[:, :, 3], -ik[:, :, 1] - ik[:, :, 2], atol=1e-14)
    assert np.all(np.sin(ik[:, :, 2]) > 0)
    mirrored = ps.Tripteron(elbow=-1).inverse_kinematics(points)
    assert np.all(np.sin(mirrored[:, :, 2]) < 0)


def test_input_layouts_agree(robot: ps.Tripteron) -> None:
    p = regular_points(12, seed=5)
    ref = robot.stiffness(p)
    np.testing.assert_array_equal(robot.stiffness(p.tolist()), ref)
    np.testing.assert_array_equal(robot.stiffness(np.asfortranarray(p)), ref)
    p32 = p.astype(np.float32)
    np.testing.assert_array_equal(robot.stiffness(p32), robot.stiffness(p32.astype(np.float64)))
    wide = np.zeros((12, 7))
    wide[:, ::3] = p
    np.testing.assert_array_equal(robot.stiffness(wide[:, ::3]), ref)  # strided view
    np.testing.assert_array_equal(robot.stiffness(p[::-1])[::-1], ref)  # negative stride
    np.testing.assert_array_equal(robot.stiffness(tuple(p[0])), ref[0])
    ints = np.array([[0, 1, 1], [1, 0, 1]])  # integer dtype; the first is on leg Y's line
    _, ok = robot.stiffness(ints, on_error="nan")
    assert ok.tolist() == [False, True]


def test_on_error_nan(robot: ps.Tripteron) -> None:
    pts = np.array([CENTRE, [0.0, 0.0, 0.3], [0.2, 0.7, 0.4], [np.nan, 0.5, 0.5], [3.0, 3.0, 3.0]])
    k, ok = robot.stiffness(pts, on_error="nan")
    assert ok.dtype == np.bool_
    assert ok.tolist() == [True, False, True, False, False]
    assert np.isnan(k[~ok]).all()
    np.testing.assert_array_equal(k[ok], robot.stiffness(pts[ok]))
    m, ok2 = robot.max_deflection(pts, on_error="nan")
    np.testing.assert_array_equal(ok2, ok)
    assert np.isnan(m[~ok]).all() and np.isfinite(m[ok]).all()
    _, u, ok3 = robot.worst_case(pts, on_error="nan")
    np.testing.assert_array_equal(ok3, ok)
    assert np.isnan(u[~ok]).all()
    _, ok4 = robot.deflection(pts, np.ones(6), on_error="nan")
    np.testing.assert_array_equal(ok4, ok)
    _, ok5 = robot.condition_number(pts, on_error="nan")
    np.testing.assert_array_equal(ok5, ok)
    _, ok6 = robot.inverse_kinematics(pts, on_error="nan")
    np.testing.assert_array_equal(ok6, ok)
    # A single point gives a scalar flag.
    k1, ok1 = robot.stiffness([0.0, 0.0, 0.3], on_error="nan")
    assert ok1 is False
    assert k1.shape == (6, 6) and np.isnan(k1).all()
    m1, ok1 = robot.max_deflection(CENTRE, on_error="nan")
    assert ok1 is True and m1 == robot.max_deflection(CENTRE)


def test_parameters_are_attributes() -> None:
    r = ps.Tripteron(
        link_lengths=[0.8, 0.8],
        diameter=0.1,
        young_modulus=2.1e11,
        shear_modulus=8.1e10,
        actuator_stiffness=2e6,
        elbow=-1,
        elements_per_link=3,
        singularity_tolerance=1e-5,
    )
    assert r.link_lengths == (0.8, 0.8)
    assert r.section == "solid"
    assert r.diameter == 0.1
    assert r.inner_diameter is None and r.width is None and r.height is None
    assert r.young_modulus == 2.1e11
    assert r.shear_modulus == 8.1e10
    assert r.actuator_stiffness == 2e6
    assert r.elbow == -1
    assert r.elements_per_link == 3
    assert r.singularity_tolerance == 1e-5
    assert ps.Tripteron(**r.params) == r
    assert eval(repr(r), {"Tripteron": ps.Tripteron}) == r
    for name, value in r.params.items():
        assert getattr(r, name) == value


def test_defaults_are_the_papers(robot: ps.Tripteron) -> None:
    assert robot.link_lengths == (0.75, 0.75)
    assert robot.section == "solid" and robot.diameter == 0.15
    assert (robot.young_modulus, robot.shear_modulus) == (7.0e10, 2.55e10)
    assert robot.actuator_stiffness == 1e6
    assert robot.elbow == 1
    props = robot.section_properties
    assert props["area"] == pytest.approx(np.pi * 0.15**2 / 4, rel=1e-15)
    assert props["i_y"] == pytest.approx(np.pi * 0.15**4 / 64, rel=1e-15)
    assert props["j"] == pytest.approx(np.pi * 0.15**4 / 32, rel=1e-15)


def test_sections() -> None:
    hollow = ps.Tripteron(inner_diameter=0.1)
    assert hollow.section == "hollow" and hollow.diameter == 0.15 and hollow.inner_diameter == 0.1
    assert ps.Tripteron(section="hollow", diameter=0.15, inner_diameter=0.1) == hollow
    rect = ps.Tripteron(width=0.1, height=0.2)
    assert rect.section == "rectangle" and (rect.width, rect.height) == (0.1, 0.2)
    assert rect.diameter is None
    assert ps.Tripteron(section="solid", diameter=0.15) == ps.Tripteron()
    assert ps.Tripteron(section="hollow", inner_diameter=0.0).stiffness(CENTRE) == pytest.approx(
        ps.Tripteron().stiffness(CENTRE), rel=1e-12
    )
    for r in [hollow, rect]:
        k = r.stiffness(regular_points(5), method="vjm")
        k2 = r.stiffness(regular_points(5), method="msa", solver="sparse")
        assert max(rel_err(a, b) for a, b in zip(k2, k)) < 1e-11


@pytest.mark.parametrize(
    "change",
    [
        {"link_lengths": (0.8, 0.75)},
        {"link_lengths": (0.75, 0.8)},
        {"diameter": 0.12},
        {"inner_diameter": 0.05},
        {"width": 0.15, "height": 0.15},
        {"young_modulus": 2.1e11},
        {"shear_modulus": 8.1e10},
        {"actuator_stiffness": 2e6},
        {"elbow": -1},
    ],
)
def test_parameters_change_the_result(robot: ps.Tripteron, change: dict) -> None:
    other = ps.Tripteron(**change)
    assert other != robot
    p = [0.3, 0.6, 0.4]
    for method in ["vjm", "msa"]:
        assert rel_err(other.stiffness(p, method), robot.stiffness(p, method)) > 1e-6


def test_elements_per_link_does_not_change_msa(robot: ps.Tripteron, points: np.ndarray) -> None:
    fine = ps.Tripteron(elements_per_link=4)
    for solver in MSA_SOLVERS:
        k = fine.stiffness(points[:5], "msa", solver=solver)
        assert rel_err(k, robot.stiffness(points[:5], "vjm")) < 1e-11


def test_rigid_links_leave_the_actuators() -> None:
    """docs/conventions.md, 'What "correct" means': E, G → ∞ gives C_tt → diag(1/k_a)."""
    k_a = 1e6
    rigid = ps.Tripteron(young_modulus=1e22, shear_modulus=1e22, actuator_stiffness=k_a)
    for k in rigid.stiffness(regular_points(5), method="vjm"):
        c_tt = np.linalg.inv(k)[:3, :3]
        np.testing.assert_allclose(c_tt, np.eye(3) / k_a, atol=1e-6 / k_a)


def test_equality_and_hash() -> None:
    a, b = ps.Tripteron(diameter=0.1), ps.Tripteron(diameter=0.1)
    assert a == b and hash(a) == hash(b)
    assert a != ps.Tripteron()
    assert a != "Tripteron"
    assert len({a, b, ps.Tripteron()}) == 2
    assert ps.Tripteron(inner_diameter=0.0) == ps.Tripteron(inner_diameter=-0.0)
    assert hash(ps.Tripteron(inner_diameter=0.0)) == hash(ps.Tripteron(inner_diameter=-0.0))


def test_immutable(robot: ps.Tripteron) -> None:
    with pytest.raises(AttributeError):
        robot.diameter = 0.2  # type: ignore[misc]


def test_docstrings() -> None:
    for name in [
        "stiffness",
        "deflection",
        "max_deflection",
        "worst_case",
        "condition_number",
        "inverse_kinematics",
        "compliance",
        "eigenvalues",
        "status",
        "posed_legs",
        "plot",
    ]:
        doc = getattr(ps.Tripteron, name).__doc__
        assert doc and "Parameters" in doc and "Returns" in doc, name
    assert ps.Tripteron.__doc__ and "Parameters" in ps.Tripteron.__doc__
    for exc in [ps.ParastiffError, ps.SingularPoseError, ps.UnreachablePoseError]:
        assert exc.__doc__


def test_compliance_is_the_inverse(robot: ps.Tripteron, points: np.ndarray) -> None:
    k = robot.stiffness(points)
    c = robot.compliance(points)
    assert c.shape == (len(points), 6, 6)
    np.testing.assert_array_equal(c, np.swapaxes(c, 1, 2))
    assert rel_err(c, np.linalg.inv(k)) < 1e-9
    assert robot.compliance(CENTRE).shape == (6, 6)
    # The paper's centre compliance (conventions.md, "The paper's robot"): C_xx ≈ 1.203e-6 m/N.
    assert robot.compliance(CENTRE)[0, 0] == pytest.approx(1.203e-6, rel=1e-3)


def test_eigenvalues_are_the_spectrum(robot: ps.Tripteron, points: np.ndarray) -> None:
    lam = robot.eigenvalues(points, "msa", solver="chain")
    assert lam.shape == (len(points), 6)
    assert (np.diff(lam, axis=1) >= 0).all() and (lam > 0).all()
    ref = np.linalg.eigvalsh(robot.stiffness(points, "msa", solver="chain"))
    assert rel_err(lam, ref) < 1e-10
    cond = robot.condition_number(points)
    np.testing.assert_allclose(cond, lam[:, -1] / lam[:, 0], rtol=1e-9)


def test_failed_rows_of_new_quantities(robot: ps.Tripteron) -> None:
    pts = np.array([CENTRE, [0.0, 0.0, 0.3]])
    for call in (robot.compliance, robot.eigenvalues):
        values, ok = call(pts, on_error="nan")
        assert ok.tolist() == [True, False]
        assert np.isnan(values[1]).all() and np.isfinite(values[0]).all()
        with pytest.raises(ps.SingularPoseError) as info:
            call(pts)
        assert (info.value.index, info.value.status) == (1, "singular")


def test_posed_legs_layout_and_geometry(robot: ps.Tripteron) -> None:
    p = np.array([0.3, 0.6, 0.4])
    legs = robot.posed_legs(p)
    assert [leg["name"] for leg in legs] == list(ps.LEGS)
    q = robot.inverse_kinematics(p)
    l1, l2 = robot.link_lengths
    for leg, joints in zip(legs, q):
        els = leg["elements"]
        joint_keys = {"kind", "joint", "elastic", "start", "end", "axis", "stiffness", "point"}
        assert set(els[0]) == joint_keys | {"joint_type", "joint_index"}
        assert [e.get("joint_type") for e in els if e["kind"] == "joint"] == [
            "prismatic",
            *["revolute"] * 3,
        ]
        # the actuator's (zero) travel, then the leg attaches at the platform point
        assert [e["role"] for e in els if e["kind"] == "rigid"] == ["travel", "platform"]
        np.testing.assert_array_equal(leg["attachment"], els[-1]["start"])
        kinds = [(e["kind"], e["joint"], e["elastic"]) for e in els]
        assert kinds == [
            ("joint", "prismatic", True),
            ("rigid", None, False),
            ("joint", "revolute", False),
            ("beam", None, True),
            ("joint", "revolute", False),
            ("beam", None, True),
            ("joint", "revolute", False),
            ("rigid", None, False),
        ]
        np.testing.assert_allclose(els[-1]["end"], p, atol=1e-15)
        beams = [e for e in els if e["kind"] == "beam"]
        lengths = [np.linalg.norm(b["end"] - b["start"]) for b in beams]
        np.testing.assert_allclose(lengths, [l1, l2], rtol=1e-12)
        # The elbow angle between the two links is q2 (paper eqs. 3-7).
        u, v = (b["end"] - b["start"] for b in beams)
        cos_q2 = u @ v / (l1 * l2)
        assert cos_q2 == pytest.approx(np.cos(joints[2]), abs=1e-12)
        for e in els:
            assert (e["axis"] is None) == (e["kind"] != "joint")
            if e["axis"] is not None:
                assert np.linalg.norm(e["axis"]) == pytest.approx(1.0)
    # The actuator axes of legs X, Y, Z are the global x, y, z axes, in some order and sign.
    axes = np.abs([leg["elements"][0]["axis"] for leg in legs])
    np.testing.assert_allclose(axes @ axes.T, np.eye(3), atol=1e-15)  # orthogonal
    np.testing.assert_allclose(np.sort(axes.max(axis=1)), [1.0, 1.0, 1.0])
    same = robot.posed_legs(p, orientation=np.eye(3))
    assert [[e["kind"] for e in leg["elements"]] for leg in same] == [
        [e["kind"] for e in leg["elements"]] for leg in legs
    ]
    with pytest.raises(ps.InvalidParameterError):
        robot.posed_legs(p, orientation=np.diag([1.0, -1.0, -1.0]))
    with pytest.raises(ps.SingularPoseError):
        robot.posed_legs([0.0, 0.0, 0.3])
    with pytest.raises(ps.InvalidParameterError):
        robot.posed_legs(np.ones((2, 3)))


def test_plot_forwards_to_show(robot: ps.Tripteron, monkeypatch: pytest.MonkeyPatch) -> None:
    import sys
    import types

    seen: list = []
    fake = types.ModuleType("parastiff.show")
    fake.plot_mechanism = lambda *a, **kw: seen.append((a, kw)) or "axes"  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "parastiff.show", fake)
    assert robot.plot(CENTRE, ax="AX", colour="red") == "axes"
    ((args, kw),) = seen
    assert args[0] is robot and args[1] == CENTRE
    assert kw == {"orientation": None, "ax": "AX", "colour": "red"}
