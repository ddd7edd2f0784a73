//! Kinematics (paper eqs. 1–7, 9–10): inverse/forward round trips, elbow branches, the
//! analytic Jacobians against finite differences of eq. 9, and the posed-leg model.

use crate::common;

use common::Lcg;
use nalgebra::{Isometry3, Point3, Vector6};
use parastiff::spatial::small_rotation;
use parastiff::vjm::{Jacobians, VjmLeg};
use parastiff::{Elbow, Element, Tripteron, TripteronLeg, TripteronParams};

fn twist_between(a: &Isometry3<f64>, b: &Isometry3<f64>, h: f64) -> Vector6<f64> {
    let dp = (a.translation.vector - b.translation.vector) / h;
    let rel = a.rotation.to_rotation_matrix() * b.rotation.to_rotation_matrix().inverse();
    let dr = small_rotation(rel.matrix()) / h;
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

#[test]
fn inverse_then_forward_kinematics_returns_the_pose_for_both_branches() {
    for elbow in [Elbow::Positive, Elbow::Negative] {
        let robot = Tripteron::new(TripteronParams {
            elbow,
            ..Default::default()
        })
        .unwrap();
        let mut rng = Lcg(1);
        for _ in 0..100 {
            let p = rng.point(0.05, 0.95);
            let joints = robot.inverse_kinematics(p).unwrap();
            for (leg, j) in TripteronLeg::ALL.iter().zip(&joints) {
                let t = robot.leg_forward(*leg, j);
                assert!(
                    (t.translation.vector - p.coords).norm() < 1e-12,
                    "{leg:?} at {p}"
                );
                assert!(
                    t.rotation.angle() < 1e-12,
                    "platform orientation must stay global"
                );
                assert!((j.q[0] + j.q[1] + j.q[2]).abs() < 1e-15);
                assert!(elbow.sign() * j.q[1].sin() > 0.0);
            }
            // d_x = x, d_y = y, d_z = z (eq. 2)
            assert!((joints[0].d - p.x).abs() < 1e-15);
            assert!((joints[1].d - p.y).abs() < 1e-15);
            assert!((joints[2].d - p.z).abs() < 1e-15);
        }
    }
}

#[test]
fn elbow_branch_matches_the_global_criterion() {
    // sin q₂ > 0 ⇔ ((B − C) × (P − B)) · axis > 0 (docs/conventions.md, "The legs").
    for elbow in [Elbow::Positive, Elbow::Negative] {
        let robot = Tripteron::new(TripteronParams {
            elbow,
            ..Default::default()
        })
        .unwrap();
        for leg in robot.posed_legs([0.3, 0.6, 0.8]).unwrap() {
            let Element::Joint(actuator) = leg.elements[0] else {
                panic!()
            };
            let Element::Beam(link1) = leg.elements[3] else {
                panic!()
            };
            let Element::Beam(link2) = leg.elements[5] else {
                panic!()
            };
            let side = (link1.end - link1.start)
                .cross(&(link2.end - link2.start))
                .dot(&actuator.axis);
            assert!(elbow.sign() * side > 0.0, "{} {elbow:?}", leg.name);
        }
    }
}

#[test]
fn posed_leg_forward_kinematics_equals_eq_9() {
    let robot = Tripteron::default();
    let p = Point3::new(0.35, 0.62, 0.28);
    let joints = robot.inverse_kinematics(p).unwrap();
    let mut rng = Lcg(9);
    for (k, leg) in robot.posed_legs(p).unwrap().iter().enumerate() {
        let which = TripteronLeg::ALL[k];
        for _ in 0..10 {
            let theta: [f64; 13] = std::array::from_fn(|_| 0.1 * (rng.next_f64() - 0.5));
            let dq: [f64; 3] = std::array::from_fn(|_| 0.2 * (rng.next_f64() - 0.5));
            let mut j = joints[k];
            for (q, d) in j.q.iter_mut().zip(dq) {
                *q += d;
            }
            let eq9 = robot.leg_forward_virtual(which, &j, &theta);
            let poe = leg.displaced_platform(&theta, &dq);
            assert!((eq9.translation.vector - poe.translation.vector).norm() < 1e-13);
            assert!(eq9.rotation.angle_to(&poe.rotation) < 1e-13);
        }
    }
}

#[test]
fn analytic_jacobians_match_central_differences_of_eq_9() {
    let robot = Tripteron::default();
    let mut rng = Lcg(4);
    let h = 1e-6;
    for _ in 0..20 {
        let p = rng.point(0.05, 0.95);
        let joints = robot.inverse_kinematics(p).unwrap();
        for (k, leg) in robot.posed_legs(p).unwrap().iter().enumerate() {
            let which = TripteronLeg::ALL[k];
            let model = VjmLeg::new(leg, Jacobians::Analytic);
            for c in 0..13 {
                let mut plus = [0.0; 13];
                let mut minus = [0.0; 13];
                plus[c] = h;
                minus[c] = -h;
                let fd = twist_between(
                    &robot.leg_forward_virtual(which, &joints[k], &plus),
                    &robot.leg_forward_virtual(which, &joints[k], &minus),
                    2.0 * h,
                );
                let an = model.j_theta.column(c);
                assert!((an - fd).amax() <= 1e-6 * an.amax().max(1.0), "J_θ col {c}");
            }
            for c in 0..3 {
                let (mut jp, mut jm) = (joints[k], joints[k]);
                jp.q[c] += h;
                jm.q[c] -= h;
                let fd = twist_between(
                    &robot.leg_forward_virtual(which, &jp, &[0.0; 13]),
                    &robot.leg_forward_virtual(which, &jm, &[0.0; 13]),
                    2.0 * h,
                );
                let an = model.j_q.column(c);
                assert!((an - fd).amax() <= 1e-6 * an.amax().max(1.0), "J_q col {c}");
            }
            let fd_model = VjmLeg::new(leg, Jacobians::FiniteDifference);
            assert!((fd_model.j_theta - &model.j_theta).amax() < 1e-6);
        }
    }
}
