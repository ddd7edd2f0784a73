//! The compiled IK against the item-by-item forward kinematics of
//! [`chain`](crate::kinematics::chain) (quaternion products; the same short `sin`/`cos` path,
//! tested against the C library in its own module): the
//! model's cached kernels give the same bits as a fresh [`solve_leg`], and every solution
//! closes the loop through `chain::forward` within the IK's tolerance.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::solve_leg;
use crate::kinematics::chain::{forward, platform_of};
use crate::model::LegModel;
use crate::{Model, Tripteron};

/// A small deterministic generator of numbers in `[-1, 1)`.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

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
        let p = Vector3::new(rng.next(), rng.next(), rng.next()) * 0.5 + Vector3::repeat(0.5);
        solved += check_pose(&tripteron, &Isometry3::translation(p.x, p.y, p.z));
        let t = Vector3::new(0.1 * rng.next(), 0.1 * rng.next(), 0.8 + 0.1 * rng.next());
        let axis = Vector3::new(rng.next(), rng.next(), rng.next()).normalize();
        let r = UnitQuaternion::from_scaled_axis(axis * 0.2 * rng.next());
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
        let q: Vec<f64> = leg.seed.iter().map(|s| s + 0.3 * rng.next()).collect();
        let target = platform_of(leg, &forward(leg, &q));
        assert_eq!(check_pose(&model, &target), 1, "{q:?}");
    }
}
