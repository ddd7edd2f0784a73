//! The placement of model legs (`pose::place_leg`) against the quaternion chain walk of
//! [`chain`](crate::mechanism::kinematics::chain), and its checks against the full
//! [`PosedLeg::validate`]: on grids, random hexapod poses and near the Tripteron's folds every
//! leg placed without the full check passes it; a leg whose items are inconsistent is not
//! sound and gets the full check (and its error) at every pose.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::pose::checked_placement;
use super::{ChainItem, IkSettings, Model};
use crate::error::Error;
use crate::mechanism::kinematics::chain::{PlacedJoint, forward_placing};
use crate::numeric::test_rng::Lcg;
use crate::structure::leg::{Element, JointKind, PosedLeg};
use crate::{Mechanism, Tripteron};

/// Poses `model` at `pose`; when it is reachable and regular, checks every leg against the
/// full validation and the quaternion walk of its joint values. Whether it was posed.
fn check(model: &Model, pose: &Isometry3<f64>) -> bool {
    let (Ok(legs), Ok(q)) = (model.pose_legs(pose), model.inverse_kinematics(*pose)) else {
        return false;
    };
    for ((posed, leg), q) in legs.iter().zip(model.legs()).zip(&q) {
        assert_eq!(posed.validate(), Ok(()), "{}: {pose:?}", leg.name);
        let unset = PlacedJoint {
            kind: JointKind::Revolute,
            axis: Vector3::zeros(),
            point: Point3::origin(),
        };
        let mut reference = vec![unset; leg.dof()];
        let end = forward_placing(leg, q, &mut reference);
        let joints = posed.elements.iter().filter_map(|e| match e {
            Element::Joint(j) => Some(j),
            _ => None,
        });
        for (j, r) in joints.zip(&reference) {
            let scale = 1.0 + r.point.coords.amax();
            assert!((j.point - r.point).amax() <= 1e-14 * scale, "{}", leg.name);
            assert!(
                (j.axis.into_inner() - r.axis).amax() <= 1e-14,
                "{}",
                leg.name
            );
            assert_eq!(j.kind, r.kind);
        }
        let Some(Element::Rigid { from, to }) = posed.elements.last() else {
            panic!("{}: no closing rigid element", leg.name);
        };
        assert!(
            (from.coords - end.translation.vector).amax() <= 1e-14 * (1.0 + from.coords.amax())
        );
        assert_eq!(to.coords, pose.translation.vector);
    }
    true
}

#[test]
fn placed_legs_pass_the_full_validation_on_a_grid_and_at_random_hexapod_poses() {
    let tripteron = Tripteron::default().to_model();
    assert!(tripteron.sound.iter().all(|s| *s));
    let grid = crate::evaluation::workspace::grid([0.0; 3], [1.0; 3], 11);
    let posed = grid
        .iter()
        .filter(|p| check(&tripteron, &Isometry3::translation(p.x, p.y, p.z)))
        .count();
    // The folded edges (x = y = 0, x = 0 ∧ z = 1, y = 1 ∧ z = 0) are singular.
    assert_eq!(posed, 11 * 11 * 11 - 32);
    let hexapod = Model::preset("gough-stewart").unwrap();
    assert!(hexapod.sound.iter().all(|s| *s));
    let mut rng = Lcg(5);
    for _ in 0..100 {
        let t = Vector3::new(
            0.1 * rng.next_signed(),
            0.1 * rng.next_signed(),
            0.8 + 0.1 * rng.next_signed(),
        );
        let axis =
            Vector3::new(rng.next_signed(), rng.next_signed(), rng.next_signed()).normalize();
        let r = UnitQuaternion::from_scaled_axis(axis * 0.2 * rng.next_signed());
        assert!(check(
            &hexapod,
            &Isometry3::from_parts(Translation3::from(t), r)
        ));
    }
}

#[test]
fn placed_legs_pass_the_full_validation_near_folds() {
    // The model of a Tripteron without a singularity threshold, at 1e-6 … 1e-12 m from the
    // folded and the stretched configurations (the points of tests/data/ik_reference.csv).
    let base = Tripteron::default().to_model();
    let ik = IkSettings {
        singularity_tolerance: 0.0,
        ..IkSettings::default()
    };
    let model = Model::from_parts(None, base.legs().to_vec(), None, ik).unwrap();
    let posed = include_str!("../../../tests/data/ik_reference.csv")
        .lines()
        .filter(|line| {
            let v: Vec<f64> = line
                .split(',')
                .take(3)
                .map(|s| s.parse().unwrap())
                .collect();
            check(&model, &Isometry3::translation(v[0], v[1], v[2]))
        })
        .count();
    assert_eq!(posed, 8, "every near-fold point is posed");
}

/// The Tripteron model with its Z leg's first link changed by `change`.
fn with_first_link(change: impl Fn(&mut ChainItem)) -> Model {
    let mut legs = Tripteron::default().to_model().legs().to_vec();
    let link = legs[2]
        .chain
        .iter_mut()
        .find(|c| matches!(c, ChainItem::Link { .. }))
        .unwrap();
    change(link);
    Model::from_parts(None, legs, None, IkSettings::default()).unwrap()
}

#[test]
fn an_inconsistent_leg_is_not_sound_and_gets_the_full_check() {
    let longer = with_first_link(|c| {
        if let ChainItem::Link { beam, .. } = c {
            beam.length *= 1.001;
        }
    });
    assert_eq!(longer.sound, [true, true, false]);
    let e = longer.pose_legs(&Isometry3::translation(0.5, 0.5, 0.5));
    assert!(
        matches!(&e, Err(Error::InvalidModel { reason, .. }) if reason.contains("beam length")),
        "{e:?}"
    );
    let turned = with_first_link(|c| {
        if let ChainItem::Link { local, .. } = c {
            *local = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 0.01) * *local;
        }
    });
    assert_eq!(turned.sound, [true, true, false]);
    let e = turned.pose_legs(&Isometry3::translation(0.5, 0.5, 0.5));
    assert!(
        matches!(&e, Err(Error::InvalidModel { reason, .. }) if reason.contains("local x")),
        "{e:?}"
    );
}

#[test]
fn joint_values_that_are_not_moderate_get_the_full_check() {
    let broken = PosedLeg {
        name: "A".into(),
        elements: vec![Element::Rigid {
            from: Point3::origin(),
            to: Point3::new(f64::NAN, 0.0, 0.0),
        }],
    };
    for q in [f64::NAN, f64::INFINITY, 1e200] {
        assert!(checked_placement(&broken, true, &[q]).is_err(), "{q}");
    }
    let empty = PosedLeg {
        name: "B".into(),
        elements: Vec::new(),
    };
    assert!(checked_placement(&empty, false, &[0.0]).is_err());
}
