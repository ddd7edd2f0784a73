//! Regression: the per-pose checks of posed legs became cheap, and must not have become
//! weaker.
//!
//! `PosedLeg::validate` was 20 % of a closed-form VJM pose. It now accepts a leg through one
//! fused pass that is stricter than its definition by a factor 2 on every tolerance, and
//! only a leg that pass refuses is diagnosed element by element (the definition). The
//! closed-form `Tripteron` no longer runs `validate` per pose: it checks the one property
//! its construction does not guarantee (the chord lengths near a fold). What could break:
//! a fused check that lets an invalid leg through, a diagnosis that disagrees with the
//! fused check at the boundary, or a closed-form leg that would fail `validate` but is
//! returned. Each is tested here against `validate` itself.

use crate::common;

use nalgebra::{Matrix3, Point3, Rotation3, Vector3};
use parastiff::leg::{POSED_LENGTH_TOLERANCE, POSED_TOLERANCE};
use parastiff::{Element, Error, Mechanism, Model, PosedLeg, Tripteron, TripteronParams, batch};

fn grid(n: usize, lo: f64, hi: f64) -> impl Iterator<Item = Point3<f64>> {
    let at = move |i: usize| lo + (hi - lo) * i as f64 / (n - 1) as f64;
    (0..n * n * n).map(move |i| Point3::new(at(i / (n * n)), at(i / n % n), at(i % n)))
}

/// Every posed leg the closed form returns passes the full `validate`.
fn assert_closed_form_legs_valid(robot: &Tripteron, points: impl Iterator<Item = Point3<f64>>) {
    let mut accepted = 0;
    for p in points {
        if let Ok(legs) = robot.posed_legs(p) {
            accepted += 1;
            for leg in &legs {
                assert_eq!(leg.validate(), Ok(()), "leg {} at {p:?}", leg.name);
            }
        }
    }
    assert!(accepted > 0, "no pose was accepted");
}

#[test]
fn closed_form_legs_pass_validate_on_the_grid_for_every_parameter_set() {
    for (name, params) in common::parameter_sets() {
        let robot = Tripteron::new(params).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_closed_form_legs_valid(&robot, grid(21, 0.0, 1.0));
        let mut rng = common::Lcg(17);
        assert_closed_form_legs_valid(&robot, (0..300).map(|_| rng.point(-0.2, 1.2)));
    }
}

/// Points at distance `δ` inside the stretched boundary of leg Z (`|(x, y)| = l₁ + l₂`),
/// down to 1e-12 m, with the singularity check off: the planar IK places the elbow least
/// accurately there.
#[test]
fn closed_form_legs_near_folds_are_valid_or_refused_with_validates_diagnosis() {
    let params = TripteronParams {
        singularity_tolerance: 0.0,
        ..TripteronParams::default()
    };
    let robot = Tripteron::new(params).unwrap();
    let reach = 1.5;
    let mut accepted = 0;
    for k in 3..=12 {
        let delta = 10f64.powi(-k);
        for angle in [0.1, 0.4, 0.7, 1.0, 1.3] {
            let r = reach - delta;
            let p = Point3::new(r * f64::cos(angle), r * f64::sin(angle), 0.5);
            match robot.posed_legs(p) {
                Ok(legs) => {
                    accepted += 1;
                    for leg in &legs {
                        assert_eq!(leg.validate(), Ok(()), "δ = {delta:e}, angle {angle}");
                    }
                }
                // Refused poses must be refused for a stated reason, never silently.
                Err(
                    Error::InvalidModel { .. } | Error::Unreachable { .. } | Error::Singular { .. },
                ) => {}
                Err(e) => panic!("unexpected error {e} at δ = {delta:e}"),
            }
        }
    }
    assert!(accepted > 10, "only {accepted} near-fold poses accepted");
}

/// A valid leg of each kind of mechanism: a closed-form Tripteron leg and a hexapod strut.
fn valid_legs() -> Vec<PosedLeg> {
    let mut legs = vec![
        Tripteron::default()
            .posed_legs([0.3, 0.6, 0.4])
            .unwrap()
            .swap_remove(0),
    ];
    let hexapod = Model::preset("gough-stewart").unwrap();
    let home = nalgebra::Isometry3::translation(0.0, 0.0, 0.8);
    legs.push(hexapod.pose_legs(&home).unwrap().swap_remove(0));
    legs
}

/// Every way of moving one node of one element by `amount` (m), as edited copies.
fn moved_nodes(leg: &PosedLeg, amount: f64) -> Vec<PosedLeg> {
    let mut out = Vec::new();
    for i in 0..leg.elements.len() {
        let mut edited = leg.clone();
        match &mut edited.elements[i] {
            Element::Joint(j) => j.point.x += amount,
            Element::Rigid { from, .. } => from.y += amount,
            Element::Beam(b) => b.end.z += amount,
        }
        out.push(edited);
    }
    out
}

#[test]
fn a_node_moved_by_more_than_the_tolerance_is_refused_and_within_it_accepted() {
    for leg in valid_legs() {
        assert_eq!(leg.validate(), Ok(()));
        let scale = leg
            .elements
            .iter()
            .map(|e| e.end().coords.amax())
            .fold(leg.elements[0].start().coords.amax(), f64::max)
            .max(1.0);
        let tol = POSED_LENGTH_TOLERANCE * scale;
        // 0.75 × tol: refused by the fused pass (half the tolerance) but within the
        // definition, so the diagnosis must accept it.
        for edited in moved_nodes(&leg, 0.75 * tol) {
            assert_eq!(edited.validate(), Ok(()), "{}", leg.name);
        }
        for edited in moved_nodes(&leg, 3.0 * tol) {
            assert!(
                matches!(edited.validate(), Err(Error::InvalidModel { .. })),
                "{}: a node 3 tolerances off was accepted",
                leg.name
            );
        }
    }
}

#[test]
fn a_rotation_off_by_more_than_the_tolerance_is_refused_and_within_it_accepted() {
    for leg in valid_legs() {
        let beams: Vec<usize> = (0..leg.elements.len())
            .filter(|&i| matches!(leg.elements[i], Element::Beam(_)))
            .collect();
        assert!(!beams.is_empty());
        for &i in &beams {
            // A column scaled by 1 + ε moves `(RᵀR)ᵢᵢ` by 2ε: 0.75 and 3 tolerances.
            let cases = [
                (1.0 + 0.375 * POSED_TOLERANCE, true),
                (1.0 + 1.5 * POSED_TOLERANCE, false),
            ];
            for (factor, ok) in cases {
                let mut edited = leg.clone();
                let Element::Beam(b) = &mut edited.elements[i] else {
                    unreachable!()
                };
                // Scale the frame's third column (the one that does not define the chord).
                let mut m = *b.rotation.matrix();
                m.column_mut(2).scale_mut(factor);
                b.rotation = Rotation3::from_matrix_unchecked(m);
                assert_eq!(
                    edited.validate().is_ok(),
                    ok,
                    "{} element {i}, factor {factor}",
                    leg.name
                );
            }
        }
    }
}

/// A named edit of a frame, with the reasons `validate` and `rotation_matrix` give if refused.
type Case<'a> = (
    &'a str,
    &'a dyn Fn(&mut Matrix3<f64>),
    Option<(&'a str, &'a str)>,
);

/// Beam rotations ([`PosedLeg::validate`]) and batch orientations
/// ([`batch::rotation_matrix`]) share one definition of a rotation: every candidate frame is
/// accepted by both or refused by both, each with its own reason.
#[test]
fn beams_and_batch_orientations_agree_on_what_a_rotation_is() {
    let mirror = |m: &mut Matrix3<f64>| m.column_mut(2).neg_mut();
    let scale = |f: f64| move |m: &mut Matrix3<f64>| m.column_mut(2).scale_mut(f);
    let nan = |m: &mut Matrix3<f64>| m[(1, 2)] = f64::NAN;
    // Orthonormal within the tolerance (‖RᵀR − I‖ ≈ 0.9 tol) but det R ≈ 1 + 1.35 tol: refused,
    // and not called a reflection.
    let uniform = |m: &mut Matrix3<f64>| *m *= 1.0 + 0.45 * POSED_TOLERANCE;
    let cases: [Case; 6] = [
        ("itself", &|_| {}, None),
        (
            "0.375 tolerances",
            &scale(1.0 + 0.375 * POSED_TOLERANCE),
            None,
        ),
        (
            "1.5 tolerances",
            &scale(1.0 + 1.5 * POSED_TOLERANCE),
            Some(("orthonormal", "orthonormal")),
        ),
        ("mirrored", &mirror, Some(("reflection", "proper rotation"))),
        ("NaN", &nan, Some(("non-finite", "finite"))),
        (
            "uniformly scaled",
            &uniform,
            Some(("|det R - 1|", "proper rotation")),
        ),
    ];
    assert_eq!(POSED_TOLERANCE, batch::ROTATION_TOLERANCE);
    for leg in valid_legs() {
        let i = (0..leg.elements.len())
            .find(|&i| matches!(leg.elements[i], Element::Beam(_)))
            .unwrap();
        for (name, edit, refused) in &cases {
            let mut edited = leg.clone();
            let Element::Beam(b) = &mut edited.elements[i] else {
                unreachable!()
            };
            let mut m = *b.rotation.matrix();
            edit(&mut m);
            b.rotation = Rotation3::from_matrix_unchecked(m);
            let row_major: [f64; 9] = std::array::from_fn(|k| m[(k / 3, k % 3)]);
            let (beam, row) = (edited.validate(), batch::rotation_matrix(&row_major));
            match refused {
                None => assert!(beam.is_ok() && row.is_ok(), "{name}: {beam:?} {row:?}"),
                Some((beam_reason, row_reason)) => {
                    let beam = beam.unwrap_err().to_string();
                    let row = row.unwrap_err().to_string();
                    assert!(beam.contains(beam_reason), "{name}: {beam}");
                    assert!(row.contains(row_reason), "{name}: {row}");
                }
            }
        }
    }
}

#[test]
fn a_non_finite_number_anywhere_is_refused() {
    for leg in valid_legs() {
        for i in 0..leg.elements.len() {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut edited = leg.clone();
                match &mut edited.elements[i] {
                    Element::Joint(j) => j.point.y = bad,
                    Element::Rigid { from, .. } => from.z = bad,
                    Element::Beam(b) => {
                        let mut m = *b.rotation.matrix();
                        m[(1, 1)] = bad;
                        b.rotation = Rotation3::from_matrix_unchecked(m);
                    }
                }
                assert!(
                    edited.validate().is_err(),
                    "{} element {i}: {bad}",
                    leg.name
                );
            }
        }
        // A NaN axis, a NaN beam length, a non-positive stiffness.
        for i in 0..leg.elements.len() {
            let mut edited = leg.clone();
            let changed = match &mut edited.elements[i] {
                Element::Joint(j) => {
                    j.axis = nalgebra::Unit::new_unchecked(Vector3::new(f64::NAN, 0.0, 0.0));
                    true
                }
                Element::Beam(b) => {
                    b.beam.length = f64::NAN;
                    true
                }
                Element::Rigid { .. } => false,
            };
            if changed {
                assert!(edited.validate().is_err(), "{} element {i}", leg.name);
            }
        }
    }
}
