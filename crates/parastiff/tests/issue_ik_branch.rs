//! Issue 24, item A5: the numerical IK left the seed's branch near a fold.
//!
//! On a spherical 3-RRR (elastic revolutes, every axis through the platform point), from
//! 1e-3 to 3e-7 rad before a leg's fold (its three axes coplanar; rank measure 7e-3 … 1e-4,
//! far above the singularity flag 1e-6) the IK returned the leg's other branch (the mirror
//! image of its middle axis) with status `ok`, and `K` differed by up to 4e-2. The full
//! continuation step from the seed converged across the fold, and nothing checked the
//! branch of what the corrector returned.
//!
//! The references here are closed forms, independent of the IK: for a spherical RRR leg the
//! two intersections of the middle axis's two cones (the seed's picked by the sign of
//! `det[u, w, v]` of its three axes), for a RUS leg the two crank angles at which the rod
//! reaches the spherical joint (the seed's picked by the side of the crank's tangent). Walking
//! the platform towards a fold, at every pose the IK returns the seed's branch to ~1e-9, or
//! a typed `Singular`/`Unreachable` error; never the other branch.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use parastiff::kinematics::{chain, ik};
use parastiff::{Error, Model};

use crate::common::Lcg;

/// The material, section and defaults of both test models: steel rods of 20 mm.
const STEEL_RODS: &str = r#"[materials.steel]
young_modulus = 2.1e11
shear_modulus = 8.1e10
[sections.rod]
shape = "circle"
diameter = 0.02
[defaults]
material = "steel"
section = "rod"
"#;

/// Link angles of the spherical legs (rad): base axis to middle axis, middle to platform.
const ALPHA: [f64; 2] = [1.0, 1.2];
/// Radius of the joints' circle about the centre (m) and tilt of the base axes (rad).
const RADIUS: f64 = 0.3;
const TILT: f64 = 0.8;
/// The seed of every spherical leg: `q₂ = 1.3` rad (`det[u, w, v] > 0`).
const SEED: [f64; 3] = [0.0, 1.3, 0.0];

/// `x` wrapped into `(−π, π]`.
fn wrapped(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    if y > PI { y - 2.0 * PI } else { y }
}

/// The middle axis `a₂` and the last axis `a₃` in their joints' frames.
fn local_axes() -> [Vector3<f64>; 2] {
    let [a1, a2] = ALPHA;
    [
        Vector3::new(a1.sin(), 0.0, a1.cos()),
        Vector3::new((a1 + a2).sin(), 0.0, (a1 + a2).cos()),
    ]
}

/// The rotation of a spherical leg's chain at `q` in its base frame:
/// `Rz(q₁) · Rot(a₂, q₂) · Rot(a₃, q₃)` (links only translate).
fn chain_rotation(q: &[f64; 3]) -> Rotation3<f64> {
    let [a2, a3] = local_axes();
    Rotation3::from_axis_angle(&Vector3::z_axis(), q[0])
        * Rotation3::from_axis_angle(&Unit::new_normalize(a2), q[1])
        * Rotation3::from_axis_angle(&Unit::new_normalize(a3), q[2])
}

/// The spherical 3-RRR model file: leg `i`'s base axis `u = Rz(2πi/3) Ry(TILT) e_z`, its joints
/// at `RADIUS` from the centre (the world origin, the platform point) along their axes,
/// chord links between them, every revolute elastic; attached where the seed puts the end
/// frame with the platform at the identity.
fn spherical_model() -> Model {
    let [a2, a3] = local_axes();
    let r = RADIUS;
    let mut legs = String::new();
    for i in 0..3 {
        let yaw = 2.0 * PI * f64::from(i) / 3.0;
        let base_rotation = Rotation3::from_euler_angles(0.0, TILT, yaw);
        let base = base_rotation * Vector3::new(0.0, 0.0, r);
        let end_rotation = base_rotation * chain_rotation(&SEED);
        // Joint 3 sits at `r·v`, `v` the world axis of the last joint.
        let attach = end_rotation * a3 * r;
        let q = UnitQuaternion::from_rotation_matrix(&end_rotation);
        let link1 = r * (a2 - Vector3::z());
        let link2 = r * (a3 - a2);
        legs += &format!(
            r#"
[[legs]]
name = "L{i}"
base = {{ xyz = [{:?}, {:?}, {:?}], rpy = [0.0, {TILT:?}, {yaw:?}] }}
attach = {{ xyz = [{:?}, {:?}, {:?}], quaternion = [{:?}, {:?}, {:?}, {:?}] }}
seed = [{:?}, {:?}, {:?}]
chain = [
  {{ joint = "revolute", axis = [0.0, 0.0, 1.0], stiffness = 2.0e4 }},
  {{ link = [{:?}, {:?}, {:?}] }},
  {{ joint = "revolute", axis = [{:?}, {:?}, {:?}], stiffness = 2.0e4 }},
  {{ link = [{:?}, {:?}, {:?}] }},
  {{ joint = "revolute", axis = [{:?}, {:?}, {:?}], stiffness = 2.0e4 }},
]
"#,
            base.x,
            base.y,
            base.z,
            attach.x,
            attach.y,
            attach.z,
            q.w,
            q.i,
            q.j,
            q.k,
            SEED[0],
            SEED[1],
            SEED[2],
            link1.x,
            link1.y,
            link1.z,
            a2.x,
            a2.y,
            a2.z,
            link2.x,
            link2.y,
            link2.z,
            a3.x,
            a3.y,
            a3.z,
        );
    }
    let text = format!("name = \"spherical 3-RRR\"\n{STEEL_RODS}{legs}");
    Model::from_toml_str(&text).unwrap()
}

/// `det[u, w, v]` of a spherical leg's three axes at `q` (its base frame).
fn axes_det(q: &[f64; 3]) -> f64 {
    let [a2, a3] = local_axes();
    let w = Rotation3::from_axis_angle(&Vector3::z_axis(), q[0]) * a2;
    let v = chain_rotation(q) * a3;
    Matrix3::from_columns(&[Vector3::z(), w, v]).determinant()
}

/// The closed-form IK of spherical leg `leg` at platform rotation `rotation`, on the branch
/// whose `det[u, w, v]` has the sign `sign`; with `1 − |a u + b v|²` (zero at the fold).
fn spherical_reference(
    leg: &parastiff::LegModel,
    rotation: &UnitQuaternion<f64>,
    sign: f64,
) -> ([f64; 3], f64) {
    let [a2, a3] = local_axes();
    let [c1, c2] = [ALPHA[0].cos(), ALPHA[1].cos()];
    // Rz(q₁) Rot(a₂, q₂) Rot(a₃, q₃) = M in the base frame.
    let m = (leg.base.rotation.inverse() * rotation * leg.attach.rotation).to_rotation_matrix();
    let u = Vector3::z();
    let v = m * a3;
    // w = a u + b v + c (u × v) with w·u = cos α₁, w·v = cos α₂, |w| = 1.
    let cg = u.dot(&v);
    let a = (c1 - cg * c2) / (1.0 - cg * cg);
    let b = (c2 - cg * c1) / (1.0 - cg * cg);
    let n = u.cross(&v);
    let gap = 1.0 - (a * u + b * v).norm_squared();
    // det[u, w, v] = w · (v × u) = −c |u × v|².
    let c = -sign * gap.max(0.0).sqrt() / n.norm();
    let w = a * u + b * v + c * n;
    let q1 = w.y.atan2(w.x);
    let v1 = Rotation3::from_axis_angle(&Vector3::z_axis(), -q1) * v;
    let axis2 = Unit::new_normalize(a2);
    let (p0, p1) = (a3 - a2 * a2.dot(&a3), v1 - a2 * a2.dot(&v1));
    let q2 = a2.dot(&p0.cross(&p1)).atan2(p0.dot(&p1));
    let rest = Rotation3::from_axis_angle(&axis2, -q2)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), -q1)
        * m;
    let x = a2.cross(&a3).normalize();
    let nx = rest * x;
    let q3 = a3.normalize().dot(&x.cross(&nx)).atan2(x.dot(&nx));
    ([q1, q2, q3], gap)
}

/// The IK's answer at `pose` for leg `index` of `model`, afresh ([`ik::solve_leg`]) and
/// through the model (cached kernels, when every leg solves): the same, and either the
/// reference `expected` or a typed `Singular`/`Unreachable` error. Joint values must equal the
/// reference's to `1e-9` modulo whole turns, or to `10·tolerance/√gap` closer to the fold (the
/// closure tolerance over the leg's smallest singular value, which vanishes like `√gap`);
/// the other branch is `≥ 2|c|·|u × v| ≈ 2√gap` away. Whether it solved.
fn check_leg(
    model: &Model,
    index: usize,
    pose: &Isometry3<f64>,
    expected: &[f64],
    gap: f64,
) -> bool {
    let leg = &model.legs()[index];
    let fresh = ik::solve_leg(leg, pose, model.size(), model.ik_settings());
    match (&fresh, model.inverse_kinematics(*pose)) {
        (Ok(s), Ok(q)) => assert_eq!(s.joints(), &q[index][..], "cached and fresh kernels differ"),
        // Another leg may be beyond its own fold at this pose.
        (
            Ok(_),
            Err(Error::Unreachable { leg: other, .. } | Error::Singular { leg: other, .. }),
        ) => {
            assert_ne!(other, leg.name, "fresh ok, the model's kernel failed");
        }
        (Ok(_), Err(e)) => panic!("{e}"),
        (Err(_), _) => {}
    }
    let bound = 1e-9f64.max(10.0 * model.ik_settings().tolerance / gap.sqrt());
    match fresh {
        Ok(solution) => {
            let off = (solution.joints().iter().zip(expected))
                .map(|(q, r)| wrapped(q - r).abs())
                .fold(0.0, f64::max);
            assert!(
                off <= bound,
                "{}: the IK left the seed's branch at gap {gap:e}: {:?} vs the seed's {expected:?} \
                 (off {off:e})",
                leg.name,
                solution.joints()
            );
            true
        }
        Err(Error::Singular { .. } | Error::Unreachable { .. }) => false,
        Err(e) => panic!("{}: an untyped failure {e}", leg.name),
    }
}

/// The first platform rotation angle `t > 0` about `axis` (from the identity) at which leg
/// `leg` reaches a fold (its middle axis's cones stop intersecting), to rounding: the last
/// `t` before it with a positive gap. `None` within 3 rad.
fn fold_along(leg: &parastiff::LegModel, axis: &Unit<Vector3<f64>>, sign: f64) -> Option<f64> {
    let gap = |t: f64| spherical_reference(leg, &UnitQuaternion::from_axis_angle(axis, t), sign).1;
    let beyond = (1..=150)
        .map(|k| 0.02 * f64::from(k))
        .find(|&t| gap(t).is_nan() || gap(t) <= 0.0)?;
    let (mut lo, mut hi) = (beyond - 0.02, beyond);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if gap(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    Some(lo)
}

/// The platform rotation axis `u × v` that turns leg `leg`'s last axis `v` away from its
/// base axis `u` in their plane (towards the stretched fold `∠(u, v) = α₁ + α₂`).
fn opening_axis(leg: &parastiff::LegModel) -> Unit<Vector3<f64>> {
    let [_, a3] = local_axes();
    let rb = leg.base.rotation;
    let u = rb * Vector3::z();
    let v = rb * (chain_rotation(&SEED) * a3);
    Unit::new_normalize(u.cross(&v))
}

#[test]
fn a_spherical_leg_keeps_the_seeds_branch_up_to_its_fold() {
    let model = spherical_model();
    let identity = Isometry3::identity();
    for (leg, q) in model
        .legs()
        .iter()
        .zip(model.inverse_kinematics(identity).unwrap())
    {
        assert!(
            q.iter().zip(SEED).all(|(a, b)| (a - b).abs() < 1e-9),
            "{q:?}"
        );
        // The reference at the home pose is the seed.
        let (r, _) = spherical_reference(leg, &UnitQuaternion::identity(), 1.0);
        assert!(
            r.iter()
                .zip(SEED)
                .all(|(a, b)| wrapped(a - b).abs() < 1e-12),
            "{r:?}"
        );
    }
    let sign = axes_det(&SEED).signum();
    assert_eq!(sign, 1.0);
    // Paths from the home pose: rotations about a fixed axis, random ones and, for two legs,
    // the axis `u × v` that opens the angle between the base and last axes to `α₁ + α₂`.
    let mut rng = Lcg(24);
    let mut paths: Vec<(usize, Unit<Vector3<f64>>)> = (0..2)
        .map(|i| (i, opening_axis(&model.legs()[i])))
        .collect();
    paths.extend((0..100).map(|k| {
        let axis = Vector3::new(rng.next_signed(), rng.next_signed(), rng.next_signed());
        (k % 3, Unit::new_normalize(axis))
    }));
    let (mut solved, mut refused, mut folds) = (0, 0, 0);
    for (index, axis) in paths {
        let leg = &model.legs()[index];
        let Some(fold) = fold_along(leg, &axis, sign) else {
            continue;
        };
        folds += 1;
        for e in 3..=7 {
            let rotation = UnitQuaternion::from_axis_angle(&axis, fold - 10f64.powi(-e));
            let (expected, gap) = spherical_reference(leg, &rotation, sign);
            assert!(gap > 0.0, "the pose is before the fold ({gap:e})");
            let pose = Isometry3::from_parts(Translation3::identity(), rotation);
            if check_leg(&model, index, &pose, &expected, gap) {
                solved += 1;
            } else {
                refused += 1;
            }
        }
    }
    eprintln!(
        "spherical legs near {folds} folds: {solved} poses on the seed's branch, {refused} refused"
    );
    assert!(folds >= 40, "{folds}");
    // Far above the singularity flag, every pose is solved on the seed's branch.
    assert_eq!(refused, 0);
}

/// A RUS leg (6 joints: the elastic crank's revolute about `z`, a 0.2 m crank, a universal
/// joint, a 0.5 m rod, a spherical joint at the platform point).
fn rus_model() -> Model {
    let legs = r#"
[[legs]]
name = "RUS"
base = { xyz = [0, 0, 0] }
attach = { xyz = [0, 0, 0] }
seed = [0.0, 0.4, 0.3, 0.0, 0.0, 0.0]
chain = [
  { joint = "revolute", axis = [0, 0, 1], stiffness = 1.0e3 },
  { link = [0.2, 0, 0] },
  { joint = "universal", axes = [[1, 0, 0], [0, 1, 0]] },
  { link = [0, 0, 0.5] },
  { joint = "spherical" },
]
"#;
    Model::from_toml_str(&format!("name = \"RUS leg\"\n{STEEL_RODS}{legs}")).unwrap()
}

#[test]
fn a_rus_leg_keeps_the_seeds_crank_branch_up_to_its_fold() {
    let (crank, rod) = (0.2, 0.5);
    let model = rus_model();
    let leg = &model.legs()[0];
    let home = chain::forward(leg, &leg.seed);
    let p0 = home.translation.vector;
    // The crank angle θ with |P − C(θ)| = rod, C(θ) = crank (cos θ, sin θ, 0):
    // cos(θ − φ) = D/ρ, θ = φ ± acos(D/ρ); the seed (θ = 0) has the sign of −φ.
    let crank_angles = |p: &Vector3<f64>| {
        let rho = p.x.hypot(p.y);
        let d = (p.norm_squared() + crank * crank - rod * rod) / (2.0 * crank);
        (p.y.atan2(p.x), (d / rho).acos(), rho)
    };
    let (phi, _, rho) = crank_angles(&p0);
    let side = (-phi).signum();
    // The fold: the rod in the crank's plane, at height √(rod² − (ρ − crank)²).
    let fold = (rod * rod - (rho - crank) * (rho - crank)).sqrt();
    let (mut solved, mut refused) = (0, 0);
    for e in 3..=7 {
        let before = 10f64.powi(-e);
        let p = Vector3::new(p0.x, p0.y, fold - before);
        let (phi, half, _) = crank_angles(&p);
        let expected = phi + side * half;
        let pose = Isometry3::from_parts(Translation3::from(p), home.rotation);
        let fresh = ik::solve_leg(leg, &pose, model.size(), model.ik_settings());
        match fresh {
            Ok(s) => {
                let off = wrapped(s.joints()[0] - expected).abs();
                assert!(
                    off <= 1e-9,
                    "{before:e}: the crank left the seed's branch: {} vs {expected} (the other {})",
                    s.joints()[0],
                    phi - side * half
                );
                let cached = model.inverse_kinematics(pose).unwrap();
                assert_eq!(s.joints(), &cached[0][..]);
                solved += 1;
            }
            Err(Error::Singular { .. } | Error::Unreachable { .. }) => refused += 1,
            Err(e) => panic!("{before:e}: {e}"),
        }
    }
    eprintln!("RUS leg near its fold: {solved} on the seed's branch, {refused} refused");
    assert_eq!(refused, 0);
}
