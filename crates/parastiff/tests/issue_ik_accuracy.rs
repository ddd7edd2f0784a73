//! Issue 10, item 4: the closed-form IK lost half its digits near a fold.
//!
//! `sin q₂` was computed as `√(1 − cos² q₂)`: at 1e-6 m from a fold its relative error was
//! 3.8e-5, and that error went straight into VJM and the chain path (3e-5 against a 40-digit
//! reference). The reference values (`tests/data/ik_reference.csv`) come from an independent
//! 60-digit mpmath implementation of the planar IK and of the Z leg's VJM stiffness
//! (`tests/data/ik_reference.py`), at points on the diagonal `x = y` at distances 1e-6 …
//! 1e-12 m from the folded (`r = 0`) and the stretched (`r = l₁ + l₂`) configuration.

use nalgebra::Matrix6;
use parastiff::kinematics::planar::{Elbow, TwoLinkReach, solve_two_link};
use parastiff::{Jacobians, Tripteron, TripteronParams, vjm};

struct Row {
    p: [f64; 3],
    sin_q2: f64,
    cos_q1: f64,
    sin_q1: f64,
    k: Matrix6<f64>,
}

fn reference() -> Vec<Row> {
    include_str!("data/ik_reference.csv")
        .lines()
        .map(|line| {
            let v: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
            assert_eq!(v.len(), 42);
            Row {
                p: [v[0], v[1], v[2]],
                sin_q2: v[3],
                cos_q1: v[4],
                sin_q1: v[5],
                k: Matrix6::from_row_slice(&v[6..]),
            }
        })
        .collect()
}

#[test]
fn sin_q2_keeps_full_precision_near_folds() {
    let rows = reference();
    assert_eq!(rows.len(), 8);
    for row in &rows {
        let TwoLinkReach::Reached(s) =
            solve_two_link(row.p[0], row.p[1], 0.75, 0.75, Elbow::Positive)
        else {
            panic!("{:?} out of reach", row.p)
        };
        let err = (s.sin_q2 / row.sin_q2 - 1.0).abs();
        assert!(err <= 1e-14, "{:?}: sin q2 relative error {err:e}", row.p);
        let angle = (s.cos_q1 - row.cos_q1)
            .abs()
            .max((s.sin_q1 - row.sin_q1).abs());
        assert!(
            angle <= 4.0 * f64::EPSILON,
            "{:?}: q1 error {angle:e}",
            row.p
        );
    }
}

#[test]
fn vjm_stiffness_near_folds_matches_the_high_precision_reference() {
    let robot = Tripteron::new(TripteronParams {
        singularity_tolerance: 0.0,
        ..Default::default()
    })
    .unwrap();
    for row in reference() {
        let legs = robot.posed_legs(row.p).unwrap();
        let k = vjm::leg_stiffness(&legs[2], Jacobians::Analytic).unwrap();
        let err = (k - row.k).amax() / row.k.amax();
        eprintln!("{:?}: {err:e}", row.p);
        assert!(err <= 1e-12, "{:?}: K(VJM) relative error {err:e}", row.p);
    }
}
