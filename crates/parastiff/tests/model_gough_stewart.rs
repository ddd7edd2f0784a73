//! A 6-UPS Gough–Stewart platform built with `Model::from_parts` (base U joint, cylinder
//! beam, elastic prismatic actuator, piston beam, S joint, attachment offsets on the
//! platform). With passive U and S joints each strut is a two-force member, so (Gosselin
//! 1990's stiffness mapping)
//!
//! `K = Σ kᵢ sᵢ sᵢᵀ`, `sᵢ = [nᵢ; (Aᵢ − p) × nᵢ]`, `1/kᵢ = 1/k_a + (L_cyl + L_piston)/(E A)`,
//!
//! checked at 50 random poses with orientations, VJM and every MSA solver, ≤ 1e-10 relative.
//! The reference (`strut_stiffness`) reads the geometry from any `&Model` of that shape, so it
//! applies to the `gough-stewart` preset too (checked over its `[workspace]` with rotations). Also: FK(IK(pose)) == pose to 1e-12 (‖Δp‖/size + ‖Δθ‖).

use crate::common;

use common::{Lcg, rel};
use nalgebra::{
    Isometry3, Matrix3, Matrix6, Point3, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6,
};
use parastiff::kinematics::chain;
use parastiff::{
    Beam, ChainItem, ChainJoint, IkSettings, JointKind, LegModel, Material, Method, Model,
    MsaSolver, Section,
};

const METHODS: [Method; 4] = [
    Method::Vjm,
    Method::Msa(MsaSolver::Dense),
    Method::Msa(MsaSolver::Sparse),
    Method::Msa(MsaSolver::Chain),
];
const HOME_HEIGHT: f64 = 0.6;
const L_CYL: f64 = 0.3;
const L_PISTON: f64 = 0.25;
const K_ACTUATOR: f64 = 1e7;

/// The beam frame of a link to `to` (model-format rule): `x` along the link, `z` the current
/// `z` made orthogonal to it (the current `y` when `z ∥ to`), `y = z × x`.
fn link_frame(to: &Vector3<f64>) -> Rotation3<f64> {
    let x = to.normalize();
    let mut z = Vector3::z() - x * x.z;
    if z.norm() < 1e-9 {
        z = Vector3::y() - x * x.y;
    }
    let z = z.normalize();
    Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, z.cross(&x), z]))
}

fn link(length: f64, elements: usize) -> ChainItem {
    let to = Vector3::new(0.0, 0.0, length);
    let section = Section::SolidCircle { diameter: 0.03 };
    ChainItem::Link {
        to,
        beam: Beam::new(length, &section, &Material::STEEL).unwrap(),
        elements,
        local: link_frame(&to),
    }
}

fn revolute(axis: Vector3<f64>) -> ChainItem {
    ChainItem::Joint(ChainJoint {
        kind: JointKind::Revolute,
        axis: nalgebra::Unit::new_normalize(axis),
        stiffness: None,
    })
}

/// Base points (radius 0.5 m) and platform points (radius 0.25 m, platform frame), in pairs.
fn anchors() -> Vec<(Point3<f64>, Vector3<f64>)> {
    (0..6)
        .map(|i| {
            let k = (i / 2) as f64;
            let side = if i % 2 == 0 { -1.0 } else { 1.0 };
            let tb = (120.0 * k + 15.0 * side).to_radians();
            let tp = (120.0 * k + 60.0 * side).to_radians();
            (
                Point3::new(0.5 * tb.cos(), 0.5 * tb.sin(), 0.0),
                Vector3::new(0.25 * tp.cos(), 0.25 * tp.sin(), 0.0),
            )
        })
        .collect()
}

/// A 6-UPS hexapod: each leg U(x, y) · cylinder · P(z, k_a) · piston · S(x, y, z), seeded at
/// its home pose (platform at height 0.6 m, level), the S joint left at zero.
fn gough_stewart() -> Model {
    let legs = anchors()
        .into_iter()
        .enumerate()
        .map(|(i, (b, a))| {
            let n = (Point3::new(a.x, a.y, HOME_HEIGHT) - b).normalize();
            let (alpha, beta) = ((-n.y).atan2(n.z), n.x.asin());
            let length = (Point3::new(a.x, a.y, HOME_HEIGHT) - b).norm();
            LegModel {
                name: format!("S{}", i + 1),
                base: Isometry3::translation(b.x, b.y, b.z),
                attach: Isometry3::from_parts(Translation3::from(a), UnitQuaternion::identity()),
                seed: vec![alpha, beta, length - L_CYL - L_PISTON, 0.0, 0.0, 0.0],
                chain: vec![
                    revolute(Vector3::x()),
                    revolute(Vector3::y()),
                    link(L_CYL, 1),
                    ChainItem::Joint(ChainJoint {
                        kind: JointKind::Prismatic,
                        axis: Vector3::z_axis(),
                        stiffness: Some(K_ACTUATOR),
                    }),
                    link(L_PISTON, 2),
                    revolute(Vector3::x()),
                    revolute(Vector3::y()),
                    revolute(Vector3::z()),
                ],
            }
        })
        .collect();
    Model::from_parts(Some("6-UPS".into()), legs, None, IkSettings::default()).unwrap()
}

/// Gosselin's `K = Σ kᵢ sᵢ sᵢᵀ` of a UPS-type model at `pose`, the geometry read from the
/// model: the strut runs from the first joint's point (the base frame moved by any leading
/// rigid offsets) to the attachment point `Aᵢ = pose · attachᵢ`; its compliance is the sum of
/// `1/k` of its elastic joints and `L/EA` of its links.
fn strut_stiffness(model: &Model, pose: &Isometry3<f64>) -> Matrix6<f64> {
    let p = pose.translation.vector;
    let mut k = Matrix6::zeros();
    for leg in model.legs() {
        let mut frame = leg.base;
        for item in &leg.chain {
            match item {
                ChainItem::Rigid(g) => frame *= g,
                _ => break,
            }
        }
        let a = (pose * leg.attach).translation.vector;
        let n = (a - frame.translation.vector).normalize();
        let compliance: f64 = leg
            .chain
            .iter()
            .map(|item| match item {
                ChainItem::Joint(j) => j.stiffness.map_or(0.0, |k| 1.0 / k),
                ChainItem::Link { beam, .. } => beam.length / beam.rigidity.ea,
                ChainItem::Rigid(_) => 0.0,
            })
            .sum();
        let m = (a - p).cross(&n);
        let s = Vector6::new(n.x, n.y, n.z, m.x, m.y, m.z);
        k += s * s.transpose() / compliance;
    }
    k
}

/// A random pose around home: ±5 cm in position, up to ~0.2 rad about a random axis.
fn random_pose(rng: &mut Lcg) -> Isometry3<f64> {
    let mut c = |s: f64| s * (2.0 * rng.next_f64() - 1.0);
    let t = Vector3::new(c(0.05), c(0.05), HOME_HEIGHT + c(0.05));
    let axis = Vector3::new(c(1.0), c(1.0), c(1.0));
    let angle = c(0.2);
    let r = UnitQuaternion::from_scaled_axis(axis.normalize() * angle);
    Isometry3::from_parts(Translation3::from(t), r)
}

#[test]
fn stiffness_is_gosselins_strut_mapping_at_random_poses() {
    let model = gough_stewart();
    let mut rng = Lcg(0x60_0C4);
    for _ in 0..50 {
        let pose = random_pose(&mut rng);
        let expected = strut_stiffness(&model, &pose);
        for method in METHODS {
            let k = model.stiffness(pose, method).unwrap();
            assert!(
                rel(&expected, &k) <= 1e-10,
                "{pose:?} {method:?}: {:e}",
                rel(&expected, &k)
            );
        }
    }
}

#[test]
fn forward_of_inverse_kinematics_is_the_pose() {
    let model = gough_stewart();
    let mut rng = Lcg(0xF0_1C);
    for _ in 0..50 {
        let pose = random_pose(&mut rng);
        let q = model.inverse_kinematics(pose).unwrap();
        for (leg, q) in model.legs().iter().zip(&q) {
            let closed = chain::platform_of(leg, &chain::forward(leg, q));
            let dt = (closed.translation.vector - pose.translation.vector).norm();
            let dr = (closed.rotation * pose.rotation.inverse()).angle();
            assert!(
                dt <= 1e-12 && dr <= 1e-12,
                "{}: {dt:e} m, {dr:e} rad",
                leg.name
            );
        }
    }
}

/// A random pose of the `gough-stewart` preset's `[workspace]` (±0.1 m about home, 0.8 m
/// high) turned by up to 0.2 rad about a random axis.
fn random_preset_pose(rng: &mut Lcg) -> Isometry3<f64> {
    let mut c = |s: f64| s * (2.0 * rng.next_f64() - 1.0);
    let t = Vector3::new(c(0.1), c(0.1), 0.8 + c(0.1));
    let axis = Vector3::new(c(1.0), c(1.0), c(1.0));
    let angle = c(0.2);
    Isometry3::from_parts(
        Translation3::from(t),
        UnitQuaternion::from_scaled_axis(axis.normalize() * angle),
    )
}

#[test]
fn the_preset_is_gosselins_strut_mapping_with_orientations() {
    let model = Model::preset("gough-stewart").unwrap();
    let mut rng = Lcg(0x6_5EED);
    for _ in 0..50 {
        let pose = random_preset_pose(&mut rng);
        let expected = strut_stiffness(&model, &pose);
        for method in METHODS {
            let k = model.stiffness(pose, method).unwrap();
            assert!(
                rel(&expected, &k) <= 1e-10,
                "{pose:?} {method:?}: {:e}",
                rel(&expected, &k)
            );
        }
        let q = model.inverse_kinematics(pose).unwrap();
        for (leg, q) in model.legs().iter().zip(&q) {
            let closed = chain::platform_of(leg, &chain::forward(leg, q));
            let dt = (closed.translation.vector - pose.translation.vector).norm();
            let dr = (closed.rotation * pose.rotation.inverse()).angle();
            assert!(
                dt <= 1e-12 && dr <= 1e-12,
                "{}: {dt:e} m, {dr:e} rad",
                leg.name
            );
        }
    }
}
