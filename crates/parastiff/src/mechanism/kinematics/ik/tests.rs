//! The compiled IK against the item-by-item forward kinematics of
//! [`chain`](crate::mechanism::kinematics::chain) (quaternion products; the same short `sin`/`cos`
//! path, tested against the C library in its own module): the model's cached kernels give the same
//! bits as a fresh [`solve_leg`], and every solution closes the loop through `chain::forward`
//! within the IK's tolerance.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::solve_leg;
use crate::mechanism::kinematics::chain::{forward, platform_of};
use crate::mechanism::model::LegModel;
use crate::numeric::test_rng::Lcg;
use crate::{Error, Model, Tripteron};

/// `‖Δp‖/size + ‖Δθ‖` between the platform pose `leg` closes at `q` and `target`.
fn closure_error(leg: &LegModel, q: &[f64], target: &Isometry3<f64>, size: f64) -> f64 {
    let closed = platform_of(leg, &forward(leg, q));
    let dt = (closed.translation.vector - target.translation.vector).norm();
    dt / size + (closed.rotation.inverse() * target.rotation).angle()
}

/// Solves every leg at `pose` through the model (cached kernels) and afresh; checks they
/// agree bit for bit and close through `chain::forward`. The number of legs solved.
fn check_pose(model: &Model, pose: &Isometry3<f64>) -> usize {
    let Ok(cached) = model.inverse_kinematics(*pose) else {
        return 0;
    };
    for (leg, q) in model.legs().iter().zip(&cached) {
        let fresh = solve_leg(leg, pose, model.size(), model.ik_settings()).unwrap();
        assert_eq!(
            fresh.joints(),
            &q[..],
            "{}: cached and fresh kernels differ",
            leg.name
        );
        let error = closure_error(leg, q, pose, model.size());
        let tolerance = model.ik_settings().tolerance;
        assert!(error <= tolerance, "{}: closure off by {error:e}", leg.name);
        assert!(fresh.residual <= tolerance);
    }
    cached.len()
}

#[test]
fn cached_kernels_equal_fresh_ones_and_close_the_loop() {
    let mut rng = Lcg(7);
    let tripteron = Tripteron::default().to_model();
    let hexapod = Model::preset("gough-stewart").unwrap();
    let mut solved = 0;
    for _ in 0..100 {
        let p = Vector3::new(rng.next_signed(), rng.next_signed(), rng.next_signed()) * 0.5
            + Vector3::repeat(0.5);
        solved += check_pose(&tripteron, &Isometry3::translation(p.x, p.y, p.z));
        let t = Vector3::new(
            0.1 * rng.next_signed(),
            0.1 * rng.next_signed(),
            0.8 + 0.1 * rng.next_signed(),
        );
        let axis =
            Vector3::new(rng.next_signed(), rng.next_signed(), rng.next_signed()).normalize();
        let r = UnitQuaternion::from_scaled_axis(axis * 0.2 * rng.next_signed());
        solved += check_pose(&hexapod, &Isometry3::from_parts(Translation3::from(t), r));
    }
    assert_eq!(
        solved,
        100 * 3 + 100 * 6,
        "every random pose is reachable and regular"
    );
}

/// A redundant 7-joint arm (padded kernel) with a general axis and a rotated rigid offset.
const ARM: &str = r#"
[materials.steel]
young_modulus = 2.1e11
shear_modulus = 8.1e10
[sections.rod]
shape = "circle"
diameter = 0.03
[defaults]
material = "steel"
section = "rod"
[[legs]]
name = "arm"
base = { xyz = [0.1, 0, 0], rpy = [0, 0, 0.3] }
attach = { xyz = [0, 0, 0.05], rpy = [0, 0, 0] }
seed = [0.1, 0.3, 0.6, 0.1, -0.2, 0.2, 0.1]
chain = [
  { joint = "revolute", axis = [0, 0, 1], stiffness = 1.0e4 },
  { joint = "revolute", axis = [0, 0.6, 0.8] },
  { link = [0, 0, 0.4] },
  { joint = "revolute", axis = [0, 1, 0] },
  { rigid = [0, 0, 0.1], rpy = [0.2, 0, 0.1] },
  { joint = "revolute", axis = [0, 0, -1] },
  { link = [0, 0, 0.4] },
  { joint = "spherical" },
]
"#;

#[test]
fn a_seven_joint_leg_is_solved_by_the_padded_kernel() {
    let model = Model::from_toml_str(ARM).unwrap();
    let leg = &model.legs()[0];
    assert_eq!(leg.dof(), 7);
    let mut rng = Lcg(11);
    for _ in 0..20 {
        // A reachable target: the platform pose of joint values near the seed.
        let q: Vec<f64> = leg
            .seed
            .iter()
            .map(|s| s + 0.3 * rng.next_signed())
            .collect();
        let target = platform_of(leg, &forward(leg, &q));
        assert_eq!(check_pose(&model, &target), 1, "{q:?}");
    }
}

/// The closed-form start of `leg` at `target` is within `1e-9` of the solution `q` (the
/// corrector only polishes it).
fn assert_guess_is_close(leg: &LegModel, target: &Isometry3<f64>, q: &[f64]) {
    let guess = super::kernels::LegKernel::new(leg, 1.0)
        .unwrap()
        .guess(leg, target)
        .expect("a closed-form start");
    for (g, x) in guess.iter().zip(q) {
        assert!(
            (g - x).abs() <= 1e-9,
            "{}: guess {guess:?} vs {q:?}",
            leg.name
        );
    }
}

/// A planar leg unlike the Tripteron's: revolute axes of both signs, links with components
/// along and out of the plane, a rigid translation first and the prismatic joint last.
fn odd_planar_leg() -> LegModel {
    use crate::mechanism::model::{ChainItem, ChainJoint};
    use crate::structure::leg::JointKind;
    let template = Tripteron::default().to_model().legs()[0].clone();
    let ChainItem::Link {
        beam,
        elements,
        local,
        ..
    } = template.chain[2]
    else {
        panic!("the Tripteron's third item is a link")
    };
    let link = |x: f64, y: f64, z: f64| ChainItem::Link {
        to: Vector3::new(x, y, z),
        beam,
        elements,
        local,
    };
    let joint = |kind, sign: f64| {
        ChainItem::Joint(ChainJoint {
            kind,
            axis: nalgebra::Unit::new_unchecked(Vector3::z() * sign),
            stiffness: None,
        })
    };
    LegModel {
        name: "odd".into(),
        base: Isometry3::new(Vector3::new(0.2, -0.1, 0.3), Vector3::new(0.3, -0.5, 0.2)),
        attach: Isometry3::new(Vector3::new(0.05, 0.0, 0.02), Vector3::new(0.0, 0.0, 0.4)),
        seed: vec![0.3, 1.2, -0.4, 0.2],
        chain: vec![
            ChainItem::Rigid(Isometry3::translation(0.1, -0.2, 0.05)),
            joint(JointKind::Revolute, -1.0),
            link(0.6, 0.45, 0.1),
            joint(JointKind::Revolute, 1.0),
            link(0.2, -0.7, 0.0),
            joint(JointKind::Revolute, -1.0),
            link(0.1, 0.05, -0.02),
            joint(JointKind::Prismatic, -1.0),
        ],
    }
}

#[test]
fn planar_and_strut_legs_have_a_closed_form_start_and_others_not() {
    use super::kernels::LegKernel;
    let tripteron = Tripteron::default().to_model();
    for leg in tripteron.legs() {
        assert!(
            LegKernel::new(leg, tripteron.size()).unwrap().has_start(),
            "{}",
            leg.name
        );
        assert!(
            !LegKernel::from_seed_only(leg, tripteron.size())
                .unwrap()
                .has_start()
        );
    }
    assert!(LegKernel::new(&odd_planar_leg(), 1.0).unwrap().has_start());
    let hexapod = Model::preset("gough-stewart").unwrap();
    for leg in hexapod.legs() {
        assert!(
            LegKernel::new(leg, 1.0).unwrap().has_start(),
            "{}",
            leg.name
        );
    }
    let arm = Model::from_toml_str(ARM).unwrap();
    assert!(!LegKernel::new(&arm.legs()[0], 1.0).unwrap().has_start());
}

#[test]
fn the_strut_start_finds_the_continuations_solution() {
    use super::kernels::LegKernel;
    let hexapod = Model::preset("gough-stewart").unwrap();
    let settings = hexapod.ik_settings();
    let mut rng = Lcg(17);
    let mut solved = 0;
    for _ in 0..300 {
        // Up to twice the preset's workspace and 0.5 rad about a random axis.
        let t = Vector3::new(
            0.2 * rng.next_signed(),
            0.2 * rng.next_signed(),
            0.8 + 0.2 * rng.next_signed(),
        );
        let axis =
            Vector3::new(rng.next_signed(), rng.next_signed(), rng.next_signed()).normalize();
        let r = UnitQuaternion::from_scaled_axis(axis * 0.5 * rng.next_signed());
        let target = Isometry3::from_parts(Translation3::from(t), r);
        for leg in hexapod.legs() {
            let size = hexapod.size();
            let started = LegKernel::new(leg, size)
                .unwrap()
                .solve(leg, &target, settings);
            let continued = LegKernel::from_seed_only(leg, size)
                .unwrap()
                .solve(leg, &target, settings);
            let (a, b) = (started.unwrap(), continued.unwrap());
            for (x, y) in a.joints().iter().zip(b.joints()) {
                assert!(
                    (x - y).abs() <= 1e-9,
                    "{}: {:?} vs {:?}",
                    leg.name,
                    a.joints(),
                    b.joints()
                );
            }
            assert_guess_is_close(leg, &target, a.joints());
            let error = closure_error(leg, a.joints(), &target, size);
            assert!(
                error <= settings.tolerance,
                "{}: closure off by {error:e}",
                leg.name
            );
            solved += 1;
        }
    }
    assert_eq!(solved, 300 * 6);
}

/// A strut leg unlike the preset's: a translation before the universal joint, axes in
/// another order and of both signs, the prismatic joint first in the strut, a z-y-x
/// spherical joint.
fn odd_strut_leg() -> LegModel {
    use crate::mechanism::model::{ChainItem, ChainJoint};
    use crate::structure::leg::JointKind;
    let hexapod = Model::preset("gough-stewart").unwrap();
    let template = hexapod.legs()[0].clone();
    let ChainItem::Link {
        beam,
        elements,
        local,
        ..
    } = template.chain[2]
    else {
        panic!("the preset's third item is a link")
    };
    let joint = |kind, axis: Vector3<f64>| {
        ChainItem::Joint(ChainJoint {
            kind,
            axis: nalgebra::Unit::new_unchecked(axis),
            stiffness: None,
        })
    };
    LegModel {
        name: "odd strut".into(),
        base: template.base,
        attach: template.attach,
        seed: vec![0.1, -0.2, 0.05, 0.3, -0.1, 0.2],
        chain: vec![
            ChainItem::Rigid(Isometry3::translation(0.02, -0.01, 0.03)),
            joint(JointKind::Revolute, -Vector3::y()),
            joint(JointKind::Revolute, Vector3::z()),
            joint(JointKind::Prismatic, -Vector3::x()),
            ChainItem::Link {
                to: Vector3::new(0.7, 0.0, 0.0),
                beam,
                elements,
                local,
            },
            joint(JointKind::Revolute, Vector3::z()),
            joint(JointKind::Revolute, -Vector3::y()),
            joint(JointKind::Revolute, Vector3::x()),
        ],
    }
}

#[test]
fn the_strut_start_closes_an_odd_strut_leg_like_the_continuation() {
    use super::kernels::LegKernel;
    use std::f64::consts::PI;
    // The second seed has the other branches: cos θ₂ < 0, cos β < 0, a negative strut.
    let seeds = [
        vec![0.1, -0.2, 0.05, 0.3, -0.1, 0.2],
        vec![0.1, PI - 0.2, 1.5, 0.3, PI + 0.1, 0.2],
    ];
    let settings = crate::mechanism::model::IkSettings::default();
    let mut rng = Lcg(23);
    for k in 0..400 {
        let leg = LegModel {
            seed: seeds[k % 2].clone(),
            ..odd_strut_leg()
        };
        assert!(LegKernel::new(&leg, 1.0).unwrap().has_start());
        let q: Vec<f64> = leg
            .seed
            .iter()
            .map(|s| s + 0.3 * rng.next_signed())
            .collect();
        let target = platform_of(&leg, &forward(&leg, &q));
        let a = LegKernel::new(&leg, 1.0)
            .unwrap()
            .solve(&leg, &target, &settings)
            .unwrap();
        let b = LegKernel::from_seed_only(&leg, 1.0)
            .unwrap()
            .solve(&leg, &target, &settings)
            .unwrap();
        for (x, y) in a.joints().iter().zip(b.joints()) {
            assert!(
                (x - y).abs() <= 1e-9,
                "{:?} vs {:?}",
                a.joints(),
                b.joints()
            );
        }
        assert!(closure_error(&leg, a.joints(), &target, 1.0) <= settings.tolerance);
        assert_guess_is_close(&leg, &target, a.joints());
    }
}

/// Solves `leg` at `target` with the closed-form start and by the continuation from the seed
/// only: both succeed with the same joint values, or both fail with the same error kind, or
/// the continuation's straight path meets a fold (its plane's origin), where it cannot keep
/// the seed's elbow: it refuses (`Unreachable`), never returning the other elbow, and the
/// start keeps the seed's elbow. The start's solution, and whether the continuation stopped at
/// a fold.
fn start_agrees_with_continuation(
    leg: &LegModel,
    target: &Isometry3<f64>,
    size: f64,
) -> (Option<Vec<f64>>, bool) {
    use super::kernels::LegKernel;
    use super::planar_start::PlanarStart;
    let settings = crate::mechanism::model::IkSettings::default();
    let started = LegKernel::new(leg, size)
        .unwrap()
        .solve(leg, target, &settings);
    let continued = LegKernel::from_seed_only(leg, size)
        .unwrap()
        .solve(leg, target, &settings);
    let planar = PlanarStart::recognise(leg).unwrap();
    let seed_elbow = planar.sin_beta(&leg.seed).signum();
    let check_start = |a: &super::LegSolution| {
        let error = closure_error(leg, a.joints(), target, size);
        assert!(
            error <= settings.tolerance,
            "{}: closure off by {error:e}",
            leg.name
        );
        assert_eq!(
            planar.sin_beta(a.joints()).signum(),
            seed_elbow,
            "{}",
            leg.name
        );
        assert_guess_is_close(leg, target, a.joints());
    };
    match (&started, &continued) {
        (Ok(a), Ok(b)) => {
            check_start(a);
            assert_eq!(
                planar.sin_beta(b.joints()).signum(),
                seed_elbow,
                "{}: the continuation left the seed's elbow at {target:?}",
                leg.name
            );
            for (x, y) in a.joints().iter().zip(b.joints()) {
                assert!(
                    (x - y).abs() <= 1e-9,
                    "{}: {:?} vs {:?} at {target:?}",
                    leg.name,
                    a.joints(),
                    b.joints()
                );
            }
            (Some(a.joints().to_vec()), false)
        }
        (Ok(a), Err(Error::Unreachable { .. })) => {
            check_start(a);
            (Some(a.joints().to_vec()), true)
        }
        (Err(a), Err(b)) => {
            assert_eq!(
                std::mem::discriminant(a),
                std::mem::discriminant(b),
                "{a:?} vs {b:?}"
            );
            (None, false)
        }
        _ => panic!("{}: {started:?} vs {continued:?} at {target:?}", leg.name),
    }
}

#[test]
fn the_closed_form_start_finds_the_continuations_solution() {
    // Beyond the unit cube some straight paths from the seed's pose pass through (or too
    // close to) a leg's folded configuration (its plane's origin): the continuation, which
    // keeps the seed's elbow, stops there; the start keeps the seed's elbow, as the
    // closed-form Tripteron (its elbow parameter) does.
    let robot = Tripteron::default();
    let tripteron = robot.to_model();
    let (mut solved, mut crossed) = (0, 0);
    for p in crate::evaluation::workspace::grid([-0.1; 3], [1.1; 3], 13) {
        let target = Isometry3::translation(p.x, p.y, p.z);
        let closed = robot.inverse_kinematics(p);
        for (i, leg) in tripteron.legs().iter().enumerate() {
            let (q, fold) = start_agrees_with_continuation(leg, &target, tripteron.size());
            let inside = p.coords.iter().all(|v| (0.0..=1.0).contains(v));
            assert!(!(fold && inside), "{p:?}: a fold met inside the cube");
            crossed += usize::from(fold);
            let Some(q) = q else { continue };
            solved += 1;
            if let Ok(closed) = &closed {
                let c = &closed[i];
                let reference = [c.d, c.q[0], c.q[1], c.q[2]];
                // The same actuator value and the same angles up to full turns.
                let turns = |a: f64| a.sin().abs() + (1.0 - a.cos());
                let off = (q[0] - reference[0]).abs()
                    + (1..4).map(|k| turns(q[k] - reference[k])).sum::<f64>();
                assert!(off <= 1e-9, "{p:?} {}: {q:?} vs {reference:?}", leg.name);
            }
        }
    }
    eprintln!("tripteron: {solved} solved, {crossed} continuations stopped at a fold");
    assert!(solved >= 13 * 13 * 13 * 3 * 3 / 4, "{solved}");
    let leg = odd_planar_leg();
    let mut rng = Lcg(3);
    let (mut solved, mut crossed) = (0, 0);
    for _ in 0..200 {
        let q: Vec<f64> = leg
            .seed
            .iter()
            .map(|s| s + 0.6 * rng.next_signed())
            .collect();
        let target = platform_of(&leg, &forward(&leg, &q));
        let (q, fold) = start_agrees_with_continuation(&leg, &target, 1.0);
        solved += usize::from(q.is_some());
        crossed += usize::from(fold);
    }
    eprintln!("odd leg: {solved} solved, {crossed} continuations stopped at a fold");
    assert!(solved >= 190 && crossed <= 2, "{solved} {crossed}");
}

/// Whether the solution `q` of `leg` has the orientation of its seed's twists
/// ([`gram::same_orientation`](super::gram::same_orientation)), for `N` joints.
fn keeps_seed_orientation<const N: usize>(leg: &LegModel, q: &[f64], size: f64) -> bool {
    let compiled = super::closure::CompiledLeg::<N>::new(leg, size);
    let seed: [f64; N] = leg.seed[..].try_into().unwrap();
    let q: [f64; N] = q.try_into().unwrap();
    let (from, to) = (compiled.evaluate(&seed).jac, compiled.evaluate(&q).jac);
    super::gram::same_orientation(&from, &to)
}

#[test]
fn the_closed_form_starts_keep_the_seeds_orientation() {
    // The branch test is not run on an unpolished closed-form start: its signs (elbow; strut,
    // universal and spherical) must imply the seed's orientation `det(J₀ᵀJ) > 0`.
    use super::kernels::LegKernel;
    let tripteron = Tripteron::default().to_model();
    let settings = tripteron.ik_settings();
    let mut checked = 0;
    for p in crate::evaluation::workspace::grid([-0.1; 3], [1.1; 3], 9) {
        let target = Isometry3::translation(p.x, p.y, p.z);
        for leg in tripteron.legs() {
            let kernel = LegKernel::new(leg, tripteron.size()).unwrap();
            if let Ok(s) = kernel.solve(leg, &target, settings) {
                assert!(keeps_seed_orientation::<4>(
                    leg,
                    s.joints(),
                    tripteron.size()
                ));
                checked += 1;
            }
        }
    }
    let mut rng = Lcg(29);
    let planar = odd_planar_leg();
    for _ in 0..200 {
        let q: Vec<f64> = (planar.seed.iter())
            .map(|s| s + 0.6 * rng.next_signed())
            .collect();
        let target = platform_of(&planar, &forward(&planar, &q));
        let kernel = LegKernel::new(&planar, 1.0).unwrap();
        if let Ok(s) = kernel.solve(&planar, &target, &Default::default()) {
            assert!(keeps_seed_orientation::<4>(&planar, s.joints(), 1.0));
            checked += 1;
        }
    }
    let hexapod = Model::preset("gough-stewart").unwrap();
    for _ in 0..300 {
        let t = Vector3::new(
            0.2 * rng.next_signed(),
            0.2 * rng.next_signed(),
            0.8 + 0.2 * rng.next_signed(),
        );
        let axis =
            Vector3::new(rng.next_signed(), rng.next_signed(), rng.next_signed()).normalize();
        let r = UnitQuaternion::from_scaled_axis(axis * 0.5 * rng.next_signed());
        let target = Isometry3::from_parts(Translation3::from(t), r);
        for leg in hexapod.legs() {
            let kernel = LegKernel::new(leg, hexapod.size()).unwrap();
            let s = kernel.solve(leg, &target, hexapod.ik_settings()).unwrap();
            assert!(keeps_seed_orientation::<6>(leg, s.joints(), hexapod.size()));
            checked += 1;
        }
    }
    use std::f64::consts::PI;
    for seed in [
        vec![0.1, -0.2, 0.05, 0.3, -0.1, 0.2],
        vec![0.1, PI - 0.2, 1.5, 0.3, PI + 0.1, 0.2],
    ] {
        let leg = LegModel {
            seed,
            ..odd_strut_leg()
        };
        for _ in 0..200 {
            let q: Vec<f64> = leg
                .seed
                .iter()
                .map(|s| s + 0.6 * rng.next_signed())
                .collect();
            let target = platform_of(&leg, &forward(&leg, &q));
            let kernel = LegKernel::new(&leg, 1.0).unwrap();
            if let Ok(s) = kernel.solve(&leg, &target, &Default::default()) {
                assert!(keeps_seed_orientation::<6>(&leg, s.joints(), 1.0), "{q:?}");
                checked += 1;
            }
        }
    }
    assert!(checked >= 2000, "{checked}");
}
