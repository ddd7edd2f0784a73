//! A Tripteron whose three legs attach at the corners of a rigid equilateral triangular
//! platform (0.1 m from the platform point), 1 m + 1 m links, built with `Model::from_parts`:
//! VJM equals every MSA solver (≤ 1e-10 relative) at random poses; with the attachments at
//! the platform point it reduces to the closed-form Tripteron with `link_lengths [1, 1]`
//! (≤ 1e-10); FK(IK(pose)) == pose to 1e-12 (‖Δp‖/size + ‖Δθ‖); a platform rotation it cannot reach gives
//! `Unreachable` (each leg only lets the platform turn about its own actuator axis). The
//! shipped `tripteron-platform` preset passes the same checks over its `[workspace]`.

use crate::common;

use common::{Lcg, rel};
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use parastiff::kinematics::chain;
use parastiff::{
    ChainItem, ChainJoint, Error, IkSettings, JointKind, LegModel, Method, Model, MsaSolver,
    Tripteron, TripteronLeg, TripteronParams,
};

const MSA: [MsaSolver; 3] = [MsaSolver::Dense, MsaSolver::Sparse, MsaSolver::Chain];

fn closed_form() -> Tripteron {
    Tripteron::new(TripteronParams {
        link_lengths: [1.0, 1.0],
        ..Default::default()
    })
    .unwrap()
}

/// Corner `i` of the triangle (platform frame, plane z = 0), `radius` from the platform point.
fn corner(i: usize, radius: f64) -> Vector3<f64> {
    let t = (90.0 + 120.0 * i as f64).to_radians();
    Vector3::new(radius * t.cos(), radius * t.sin(), 0.0)
}

/// The PRRR Tripteron legs (1 m links) attached at the triangle's corners; each seed is the
/// closed-form solution for its attachment point at the platform's home (0.5, 0.5, 0.5).
fn platform_model(radius: f64) -> Model {
    let robot = closed_form();
    let z = Vector3::z_axis();
    let joint = |kind, stiffness| {
        ChainItem::Joint(ChainJoint {
            kind,
            axis: z,
            stiffness,
        })
    };
    let link = || {
        let beam = parastiff::Beam::new(1.0, &Default::default(), &parastiff::Material::ALUMINIUM)
            .unwrap();
        ChainItem::Link {
            to: Vector3::new(1.0, 0.0, 0.0),
            beam,
            elements: 1,
            local: Rotation3::identity(),
        }
    };
    let legs = TripteronLeg::ALL
        .into_iter()
        .enumerate()
        .map(|(i, leg)| {
            let a = corner(i, radius);
            let home = Point3::new(0.5, 0.5, 0.5) + a;
            let s = robot.leg_inverse_kinematics(leg, &home).unwrap();
            LegModel {
                name: leg.name().to_owned(),
                base: leg.base(),
                attach: Isometry3::from_parts(Translation3::from(a), leg.base().rotation),
                seed: vec![s.d, s.q[0], s.q[1], s.q[2]],
                chain: vec![
                    joint(JointKind::Prismatic, Some(1e6)),
                    joint(JointKind::Revolute, None),
                    link(),
                    joint(JointKind::Revolute, None),
                    link(),
                    joint(JointKind::Revolute, None),
                ],
            }
        })
        .collect();
    Model::from_parts(Some("triangle".into()), legs, None, IkSettings::default()).unwrap()
}

#[test]
fn vjm_equals_every_msa_solver() {
    let model = platform_model(0.1);
    let mut rng = Lcg(0x7A1A);
    for _ in 0..60 {
        let p = rng.point(0.2, 0.8);
        let kv = model.stiffness(p, Method::Vjm).unwrap();
        for solver in MSA {
            let km = model.stiffness(p, Method::Msa(solver)).unwrap();
            assert!(
                rel(&kv, &km) <= 1e-10,
                "{p:?} {solver:?}: {:e}",
                rel(&kv, &km)
            );
        }
    }
}

#[test]
fn attachments_at_the_platform_point_give_the_papers_robot() {
    let model = platform_model(0.0);
    let robot = closed_form();
    let mut rng = Lcg(0x1_0A1);
    for _ in 0..60 {
        let p = rng.point(0.05, 0.95);
        for method in [Method::Vjm, Method::Msa(MsaSolver::Chain)] {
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

#[test]
fn the_offsets_change_the_stiffness() {
    // Guards the comparison above against a model that ignores its attachments.
    let (a, b) = (platform_model(0.1), platform_model(0.0));
    let p = [0.4, 0.5, 0.6];
    let (ka, kb) = (
        a.stiffness(p, Method::Vjm).unwrap(),
        b.stiffness(p, Method::Vjm).unwrap(),
    );
    assert!(rel(&ka, &kb) > 1e-3);
}

#[test]
fn forward_of_inverse_kinematics_is_the_pose() {
    let model = platform_model(0.1);
    let mut rng = Lcg(0xF_1C);
    for _ in 0..60 {
        let pose = Isometry3::from(rng.point(0.1, 0.9).coords);
        let q = model.inverse_kinematics(pose).unwrap();
        for (leg, q) in model.legs().iter().zip(&q) {
            let closed = chain::platform_of(leg, &chain::forward(leg, q));
            let dt = (closed.translation.vector - pose.translation.vector).norm();
            let dr = closed.rotation.angle();
            // The IK's tolerance: 1e-12 on ‖Δp‖/size + ‖Δθ‖.
            assert!(
                dt / model.size() + dr <= 1e-12,
                "{}: {dt:e} m, {dr:e} rad",
                leg.name
            );
        }
    }
}

#[test]
fn a_platform_rotation_is_unreachable() {
    let model = platform_model(0.1);
    let pose = Isometry3::from_parts(
        Translation3::new(0.5, 0.5, 0.5),
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.1),
    );
    // Leg X turns the platform only about x: it cannot follow a rotation about y.
    match model.stiffness(pose, Method::Vjm) {
        Err(Error::Unreachable {
            leg,
            residual,
            tolerance,
            ..
        }) => assert!(
            leg == "X" && residual > 1e6 * tolerance,
            "{leg} {residual:e}"
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_preset_agrees_with_itself_and_refuses_rotations() {
    let model = Model::preset("tripteron-platform").unwrap();
    let ws = *model.workspace().unwrap();
    let mut rng = Lcg(0x9_7E5E);
    for _ in 0..40 {
        let p = rng.point(ws.min[0], ws.max[0]);
        let kv = model.stiffness(p, Method::Vjm).unwrap();
        for solver in MSA {
            let km = model.stiffness(p, Method::Msa(solver)).unwrap();
            assert!(
                rel(&kv, &km) <= 1e-10,
                "{p:?} {solver:?}: {:e}",
                rel(&kv, &km)
            );
        }
        let pose = Isometry3::from(p.coords);
        let q = model.inverse_kinematics(pose).unwrap();
        for (leg, q) in model.legs().iter().zip(&q) {
            let closed = chain::platform_of(leg, &chain::forward(leg, q));
            let dt = (closed.translation.vector - pose.translation.vector).norm();
            assert!(
                dt / model.size() + closed.rotation.angle() <= 1e-12,
                "{}",
                leg.name
            );
        }
    }
    let turned = Isometry3::from_parts(
        Translation3::new(0.5, 0.5, 0.5),
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.1),
    );
    assert!(matches!(
        model.stiffness(turned, Method::Vjm),
        Err(Error::Unreachable { .. })
    ));
}
