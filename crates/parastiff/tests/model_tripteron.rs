//! The model built by `Tripteron::to_model()` (numerical IK, generic posing) equals the
//! closed-form `Tripteron`: the stiffness at ≥ 200 random regular poses, VJM and every MSA
//! solver, and on the whole 21³ grid of [0, 1]³ (VJM and MSA by chain at every point, the
//! dense and sparse solves of the same MSA system at every fourth), both elbow branches,
//! ≤ 1e-10 relative; and the singular / unreachable verdicts agree point by point on the grid
//! (same kind, same leg).
//! The shipped `tripteron` preset (a model file) equals the closed form too.

use crate::common;

use common::{Lcg, rel};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use parastiff::analysis::stiffness_of_legs;
use parastiff::{Elbow, Error, Method, Model, MsaSolver, Tripteron, TripteronParams, workspace};
use rayon::prelude::*;

const METHODS: [Method; 4] = [
    Method::Vjm,
    Method::Msa(MsaSolver::Dense),
    Method::Msa(MsaSolver::Sparse),
    Method::Msa(MsaSolver::Chain),
];

fn robots() -> [Tripteron; 2] {
    [Elbow::Positive, Elbow::Negative].map(|elbow| {
        Tripteron::new(TripteronParams {
            elbow,
            ..Default::default()
        })
        .unwrap()
    })
}

/// The same verdict: both `Ok`, or the same error kind for the same leg.
fn same_verdict<T, U>(a: &Result<T, Error>, b: &Result<U, Error>) -> bool {
    match (a, b) {
        (Ok(_), Ok(_)) => true,
        (Err(Error::Singular { leg: x, .. }), Err(Error::Singular { leg: y, .. })) => x == y,
        (Err(Error::Unreachable { leg: x, .. }), Err(Error::Unreachable { leg: y, .. })) => x == y,
        _ => false,
    }
}

#[test]
fn model_equals_closed_form_at_random_regular_poses() {
    for robot in robots() {
        let model = robot.to_model();
        let mut rng = Lcg(0x7219_2020);
        for _ in 0..200 {
            let p = rng.point(0.03, 0.97);
            for method in METHODS {
                let k = robot.stiffness(p, method).unwrap();
                let km = model.stiffness(p, method).unwrap();
                assert!(
                    rel(&k, &km) <= 1e-10,
                    "{:?} {p:?} {method:?}: {:e}",
                    robot.params().elbow,
                    rel(&k, &km)
                );
            }
        }
    }
}

#[test]
fn model_equals_closed_form_on_the_whole_grid() {
    let grid = workspace::grid([0.0; 3], [1.0; 3], 21);
    for robot in robots() {
        let model = robot.to_model();
        // Each point is posed once per mechanism (in parallel); the methods then run on the
        // same posed legs, exactly what `stiffness(p, method)` does. The dense and sparse MSA
        // solves (the chain's 102×102 system solved whole, about 70 times its time per map in
        // docs/paper/summary.md; on every point, this test took 79 s of CPU at opt-level 1, most
        // of the suite's) run at every fourth point; the random poses above, and `models.rs`,
        // compare them at other poses.
        let verdicts: Vec<Result<bool, Error>> = grid
            .par_iter()
            .enumerate()
            .map(|(i, p)| {
                let closed = robot.posed_legs(*p);
                let numeric = model.posed_legs(*p);
                assert!(
                    same_verdict(&closed, &numeric),
                    "{p:?}: {closed:?} vs {numeric:?}"
                );
                let (Ok(closed), Ok(numeric)) = (closed, numeric) else {
                    return Ok(false);
                };
                let whole_solves = i % 4 == 0;
                for method in METHODS {
                    if !whole_solves
                        && matches!(method, Method::Msa(MsaSolver::Dense | MsaSolver::Sparse))
                    {
                        continue;
                    }
                    let a = stiffness_of_legs(&closed, method)?;
                    let b = stiffness_of_legs(&numeric, method)?;
                    assert!(rel(&a, &b) <= 1e-10, "{p:?} {method:?}: {:e}", rel(&a, &b));
                }
                Ok(true)
            })
            .collect();
        let regular = verdicts
            .into_iter()
            .filter(|v| *v.as_ref().unwrap())
            .count();
        // The three folded edges (x = y = 0, x = 0 ∧ z = 1, y = 1 ∧ z = 0; 62 points) are
        // singular for both.
        assert_eq!(regular, 21 * 21 * 21 - 62);
    }
}

#[test]
fn the_seed_branch_is_kept_over_the_grid() {
    let grid = workspace::grid([0.0; 3], [1.0; 3], 21);
    for robot in robots() {
        let model = robot.to_model();
        for p in &grid {
            let (Ok(closed), Ok(q)) = (robot.inverse_kinematics(*p), model.inverse_kinematics(*p))
            else {
                continue;
            };
            for (c, q) in closed.iter().zip(&q) {
                // Same actuator value and same elbow angle (hence the same branch).
                assert!((c.d - q[0]).abs() < 1e-12, "{p:?}");
                let dq2 = (c.q[1] - q[2]).sin().abs() + (1.0 - (c.q[1] - q[2]).cos());
                assert!(dq2 < 1e-9, "{p:?}: elbow {} vs {}", c.q[1], q[2]);
            }
        }
    }
}

#[test]
fn a_rotated_platform_is_unreachable_for_both() {
    let robot = Tripteron::default();
    let model = robot.to_model();
    let pose = Isometry3::from_parts(
        Point3::new(0.5, 0.5, 0.5).into(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.05),
    );
    let a = robot.stiffness(pose, Method::Vjm);
    let b = model.stiffness(pose, Method::Vjm);
    assert!(
        matches!(&a, Err(Error::Unreachable { leg, .. }) if leg == "X"),
        "{a:?}"
    );
    match b {
        Err(Error::Unreachable {
            leg,
            residual,
            tolerance,
            ..
        }) => assert!(leg == "X" && residual > 1e3 * tolerance),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_preset_equals_the_closed_form() {
    let robot = Tripteron::default();
    let model = Model::preset("tripteron").unwrap();
    let mut rng = Lcg(0x9_2E5E7);
    for i in 0..200 {
        let p = rng.point(0.03, 0.97);
        // The LU paths are slow in debug builds: every tenth pose for them.
        let fast = [Method::Vjm, Method::Msa(MsaSolver::Chain)];
        let methods: &[Method] = if i % 10 == 0 { &METHODS } else { &fast };
        for &method in methods {
            let k = robot.stiffness(p, method).unwrap();
            let km = model.stiffness(p, method).unwrap();
            assert!(
                rel(&k, &km) <= 1e-10,
                "{p:?} {method:?}: {:e}",
                rel(&k, &km)
            );
        }
    }
}
