//! Regression: legs condensed together in SIMD lanes must give what each gives alone.
//!
//! VJM and msa-chain condense a mechanism's legs four at a time, one leg per AVX2 lane,
//! following the first leg's element list; legs that differ are meant to be redone one by
//! one. A review found three holes, each reproduced here through the public API:
//!
//! - only the first six passive joints were compared across lanes, so a leg whose seventh
//!   passive joint stood where another leg had an elastic joint lost that joint's compliance
//!   (K off by 1e6 on 3e7, returned as `Ok`);
//! - msa-chain checked every leg's subdivision before condensing any, so the error was the
//!   first leg failing the check, not the first failing leg;
//! - a NaN in a passive joint of a hand-built leg lost its pivot in the rank-revealing QR
//!   and returned a finite K as if the leg had no passive joints (`Ok`);
//! - an empty hand-built leg panicked (`PosedLeg::platform`) instead of an error.

use nalgebra::{Matrix6, Point3, Unit, Vector3};
use parastiff::{
    Element, Error, Jacobians, Joint, JointKind, MsaSolver, PosedLeg, Tripteron, msa, vjm,
};

fn legs() -> Vec<PosedLeg> {
    Tripteron::default()
        .posed_legs(Point3::new(0.3, 0.3, 0.3))
        .expect("reachable")
}

/// `leg` with `joints` inserted at its base (zero length: they sit on its first node).
fn with_base_joints(leg: &PosedLeg, joints: &[(JointKind, Option<f64>)]) -> PosedLeg {
    let at = leg.elements[0].start();
    let mut out = leg.clone();
    for (i, &(kind, stiffness)) in joints.iter().enumerate() {
        let axis = match kind {
            JointKind::Prismatic => Vector3::x(),
            JointKind::Revolute => Vector3::y(),
        };
        out.elements.insert(
            i,
            Element::Joint(Joint {
                kind,
                axis: Unit::new_normalize(axis),
                point: at,
                stiffness,
            }),
        );
    }
    out
}

/// Each leg alone (one lane), summed in order.
fn one_by_one(legs: &[PosedLeg]) -> Matrix6<f64> {
    legs.iter()
        .map(|l| vjm::leg_stiffness(l, Jacobians::Analytic).expect("leg"))
        .sum()
}

#[test]
fn a_seventh_passive_joint_is_compared_across_lanes() {
    let base = &legs()[0];
    let passive = (JointKind::Prismatic, None);
    let a = with_base_joints(base, &[passive; 7]);
    let mut b_joints = vec![passive; 6];
    b_joints.push((JointKind::Revolute, Some(1e3)));
    let b = with_base_joints(base, &b_joints);
    assert_eq!(a.validate(), Ok(()));
    assert_eq!(b.validate(), Ok(()));
    let pair = [a, b];
    let together = vjm::stiffness(&pair, Jacobians::Analytic).expect("stiffness");
    let alone = one_by_one(&pair);
    assert_eq!(together, alone);
    // And against the independent finite-difference formulation (paper eq. 9).
    let fd = vjm::stiffness(&pair, Jacobians::FiniteDifference).expect("fd");
    assert!(
        (together - fd).amax() <= 1e-6 * fd.amax(),
        "{:e}",
        (together - fd).amax()
    );
}

#[test]
fn msa_chain_reports_the_first_failing_leg() {
    let mut legs = legs();
    for e in &mut legs[0].elements {
        if let Element::Beam(b) = e {
            b.beam.rigidity.ei_y = -1.0;
        }
    }
    for e in &mut legs[1].elements {
        if let Element::Beam(b) = e {
            b.elements = msa::MAX_ELEMENTS_PER_LINK + 1;
        }
    }
    let first = msa::leg_stiffness(&legs[0], MsaSolver::Chain).unwrap_err();
    assert!(
        matches!(
            first,
            Error::SingularSystem {
                method: Some(parastiff::Method::Msa(MsaSolver::Chain)),
                ..
            }
        ),
        "{first:?}"
    );
    assert_eq!(msa::stiffness(&legs, MsaSolver::Chain).unwrap_err(), first);
    // Without leg 0's fault, leg 1's subdivision is the error.
    let fine = self::legs().remove(0);
    legs[0] = fine;
    assert!(matches!(
        msa::stiffness(&legs, MsaSolver::Chain).unwrap_err(),
        Error::InvalidParameter {
            name: "elements_per_link",
            ..
        }
    ));
}

#[test]
fn a_non_finite_passive_joint_is_an_error() {
    for value in [f64::NAN, f64::INFINITY] {
        let mut legs = legs();
        let passive = legs[1]
            .elements
            .iter_mut()
            .find_map(|e| match e {
                Element::Joint(j) if j.stiffness.is_none() => Some(j),
                _ => None,
            })
            .expect("a passive joint");
        passive.point.x = value;
        assert!(
            vjm::stiffness(&legs, Jacobians::Analytic).is_err(),
            "{value}"
        );
        assert!(vjm::leg_stiffness(&legs[1], Jacobians::Analytic).is_err());
        assert!(msa::stiffness(&legs, MsaSolver::Chain).is_err());
        // The public elimination itself: a non-finite twist is refused, not dropped.
        let twist = nalgebra::Vector6::new(value, 0.0, 0.0, 0.0, 0.0, 1.0);
        let compliance = Matrix6::identity();
        assert!(vjm::eliminate_passive(&compliance, &[twist, nalgebra::Vector6::x()]).is_err());
    }
    let fine = vjm::eliminate_passive(&Matrix6::identity(), &[nalgebra::Vector6::x()]).unwrap();
    // K = projection onto the complement of x, for C = I.
    let mut expected = Matrix6::identity();
    expected[(0, 0)] = 0.0;
    assert!((fine - expected).amax() <= 1e-15);
}

#[test]
fn an_empty_leg_is_an_error_not_a_panic() {
    let mut legs = legs();
    legs[1].elements.clear();
    let err = vjm::stiffness(&legs, Jacobians::Analytic).unwrap_err();
    assert!(matches!(err, Error::InvalidModel { .. }), "{err:?}");
    assert!(vjm::leg_stiffness(&legs[1], Jacobians::Analytic).is_err());
    assert!(msa::stiffness(&legs, MsaSolver::Chain).is_err());
}
