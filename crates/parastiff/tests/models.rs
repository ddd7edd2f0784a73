//! `docs/conventions.md`, 'What "correct" means': VJM and MSA (dense, sparse, chain) agree;
//! K is symmetric positive definite; passive motions cost no force; physics limits;
//! subdivision invariance.

use crate::common;

use common::{Lcg, parameter_sets, rel};
use nalgebra::{Matrix6, Point3};
use parastiff::msa;
use parastiff::vjm::{self, Jacobians, VjmLeg};
use parastiff::{Method, MsaSolver, Tripteron, TripteronParams};

const ALL_MSA: [MsaSolver; 3] = [MsaSolver::Dense, MsaSolver::Sparse, MsaSolver::Chain];

/// Calls `check` at `count` random regular poses of `robot` in `[0.02, 0.98]³`.
fn at_regular_poses(
    robot: &Tripteron,
    seed: u64,
    count: usize,
    mut check: impl FnMut(Point3<f64>),
) {
    let mut rng = Lcg(seed);
    let mut done = 0;
    let mut tries = 0;
    while done < count {
        tries += 1;
        assert!(tries < 20 * count, "too few regular poses");
        let p = rng.point(0.02, 0.98);
        if robot.posed_legs(p).is_ok() {
            check(p);
            done += 1;
        }
    }
}

#[test]
fn vjm_equals_msa_dense_sparse_and_chain_at_random_poses() {
    let mut worst: f64 = 0.0;
    for (name, params) in parameter_sets() {
        let robot = Tripteron::new(params).unwrap();
        at_regular_poses(&robot, 7, 200, |p| {
            let k_vjm = robot.stiffness(p, Method::Vjm).unwrap();
            for solver in ALL_MSA {
                let k_msa = robot.stiffness(p, Method::Msa(solver)).unwrap();
                let r = rel(&k_vjm, &k_msa);
                worst = worst.max(r);
                assert!(r < 1e-11, "{name} {p} {solver:?}: rel diff {r:e}");
            }
        });
    }
    println!("largest VJM–MSA relative difference: {worst:e}");
}

#[test]
fn finite_difference_vjm_matches_analytic_vjm() {
    for (name, params) in parameter_sets() {
        let robot = Tripteron::new(params).unwrap();
        at_regular_poses(&robot, 11, 20, |p| {
            let a = robot.stiffness(p, Method::Vjm).unwrap();
            let f = robot.stiffness(p, Method::VjmFiniteDifference).unwrap();
            assert!(rel(&a, &f) < 1e-6, "{name} {p}: {:e}", rel(&a, &f));
        });
    }
}

#[test]
fn stiffness_is_symmetric_and_positive_definite() {
    for (name, params) in parameter_sets() {
        let robot = Tripteron::new(params).unwrap();
        at_regular_poses(&robot, 3, 50, |p| {
            for method in [
                Method::Vjm,
                Method::Msa(MsaSolver::Dense),
                Method::Msa(MsaSolver::Sparse),
            ] {
                let k = robot.stiffness(p, method).unwrap();
                assert!(
                    rel(&k, &k.transpose()) < 1e-12,
                    "{name} {p} {method:?} asymmetric"
                );
                assert!(k.cholesky().is_some(), "{name} {p} {method:?} not PD");
            }
        });
    }
}

#[test]
fn leg_stiffness_annihilates_passive_motions() {
    let robot = Tripteron::default();
    at_regular_poses(&robot, 5, 30, |p| {
        for leg in robot.posed_legs(p).unwrap() {
            let j_q = VjmLeg::new(&leg, Jacobians::Analytic).j_q;
            let kv = vjm::leg_stiffness(&leg, Jacobians::Analytic).unwrap();
            let kd = msa::leg_stiffness(&leg, MsaSolver::Dense).unwrap();
            for k in [kv, kd] {
                let scale = k.amax() * j_q.amax();
                assert!((k * &j_q).amax() < 1e-10 * scale, "K_c J_q != 0 at {p}");
            }
        }
    });
}

#[test]
fn msa_system_has_the_papers_sizes() {
    let robot = Tripteron::default();
    let legs = robot.posed_legs([0.4, 0.6, 0.3]).unwrap();
    assert_eq!(legs.len(), 3);
    for leg in &legs {
        assert_eq!(leg.virtual_dof(), 13);
        assert_eq!(leg.passive_dof(), 3);
        let (a, b, c, d) = msa::aggregated_system(leg);
        assert_eq!(a.shape(), (102, 102));
        assert_eq!(b.shape(), (102, 6));
        assert_eq!(c.shape(), (6, 102));
        assert_eq!(d, nalgebra::DMatrix::zeros(6, 6));
        // The leg stiffness is K = D − C A⁻¹ B, computed here independently of faer.
        let x = a.clone().lu().solve(&b).unwrap();
        let k = &d - &c * x;
        let k6 = Matrix6::from_fn(|r, col| k[(r, col)]);
        let kv = vjm::leg_stiffness(leg, Jacobians::Analytic).unwrap();
        assert!(rel(&kv, &k6) < 1e-11);
        let vjm_model = VjmLeg::new(leg, Jacobians::Analytic);
        assert_eq!(vjm_model.k_theta.shape(), (13, 13));
        assert_eq!(vjm_model.j_theta.shape(), (6, 13));
    }
    let split = Tripteron::new(TripteronParams {
        elements_per_link: 4,
        ..Default::default()
    })
    .unwrap();
    let leg = &split.posed_legs([0.4, 0.6, 0.3]).unwrap()[0];
    assert_eq!(msa::system_size(leg), 102 + 2 * 3 * 12);
}

#[test]
fn splitting_links_into_n_elements_keeps_k() {
    let base = Tripteron::default();
    let p = Point3::new(0.3, 0.6, 0.7);
    let k1 = base.stiffness(p, Method::Msa(MsaSolver::Dense)).unwrap();
    // (At n = 32 the LU paths drift to ~3e-11: many short, very stiff elements in series.)
    for n in [2, 3, 8] {
        let robot = Tripteron::new(TripteronParams {
            elements_per_link: n,
            ..Default::default()
        })
        .unwrap();
        for solver in ALL_MSA {
            let k = robot.stiffness(p, Method::Msa(solver)).unwrap();
            assert!(
                rel(&k1, &k) < 1e-11,
                "n = {n} {solver:?}: {:e}",
                rel(&k1, &k)
            );
        }
    }
}

#[test]
fn rigid_link_limit_leaves_only_the_actuators() {
    // C_tt − diag(1/k_a) is the links' share; it must vanish like 1/E as E, G → ∞.
    let deviation = |scale: f64| {
        let mut params = TripteronParams::default();
        params.material.young_modulus *= scale;
        params.material.shear_modulus *= scale;
        let robot = Tripteron::new(params).unwrap();
        let k = robot
            .stiffness([0.3, 0.7, 0.4], Method::Msa(MsaSolver::Dense))
            .unwrap();
        let c = parastiff::analysis::translational_compliance(&k).unwrap();
        (c - nalgebra::Matrix3::from_diagonal_element(1.0 / params.actuator_stiffness)).amax()
    };
    let (d1, d2) = (deviation(1e2), deviation(1e4));
    assert!(d2 < 1.5e-6 * 1e-2 * 1e-2, "links still compliant: {d2:e}");
    assert!(
        (d1 / d2 - 100.0).abs() < 1.0,
        "deviation does not scale as 1/E: {d1:e} {d2:e}"
    );
}

#[test]
fn cube_centre_translational_compliances_are_equal() {
    let robot = Tripteron::default();
    for method in [Method::Vjm, Method::Msa(MsaSolver::Sparse)] {
        let k = robot.stiffness([0.5, 0.5, 0.5], method).unwrap();
        let c = parastiff::analysis::translational_compliance(&k).unwrap();
        let d = c.diagonal();
        assert!((d.max() - d.min()) < 1e-12 * d.max(), "{d}");
        assert!(
            (d[0] - 1.203e-6).abs() < 0.001e-6,
            "centre compliance {:e}",
            d[0]
        );
    }
}

#[test]
fn stiffness_stays_finite_near_a_folded_leg() {
    // 1e-5 m from leg Z's actuator line: |sin q₂| ≈ 1.3e-5, above the 1e-6 tolerance.
    let robot = Tripteron::default();
    let p = Point3::new(1e-5, 0.0, 0.5);
    let legs = robot.posed_legs(p).unwrap();
    let k = robot.stiffness(p, Method::Vjm).unwrap();
    assert!(k.iter().all(|v| v.is_finite()));
    assert!(k.cholesky().is_some());
    for leg in &legs {
        let kc = vjm::leg_stiffness(leg, Jacobians::Analytic).unwrap();
        let j_q = VjmLeg::new(leg, Jacobians::Analytic).j_q;
        assert!((kc * &j_q).amax() < 1e-8 * kc.amax() * j_q.amax());
    }
    let cond = parastiff::analysis::condition_number(&k);
    assert!(cond.is_finite() && cond > 1.0);
}

#[test]
fn symbolic_analysis_is_done_once_per_structure() {
    let robot = Tripteron::default();
    let points = [[0.2, 0.3, 0.4], [0.6, 0.1, 0.9], [0.5, 0.5, 0.5]];
    for p in points {
        robot.stiffness(p, Method::Msa(MsaSolver::Sparse)).unwrap();
    }
    let leg = &robot.posed_legs(points[0]).unwrap()[0];
    assert_eq!(msa::symbolic_analyses(&msa::Signature::of(leg)), 1);
}

mod property {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn vjm_equals_msa_for_random_parameters(
            x in 0.03f64..0.97, y in 0.03f64..0.97, z in 0.03f64..0.97,
            l1 in 0.72f64..1.0, l2 in 0.72f64..1.0, d in 0.02f64..0.2,
            ka in 1e4f64..1e8, negative in any::<bool>(),
        ) {
            let params = TripteronParams {
                link_lengths: [l1, l2],
                section: parastiff::Section::SolidCircle { diameter: d },
                actuator_stiffness: ka,
                elbow: if negative { parastiff::Elbow::Negative } else { parastiff::Elbow::Positive },
                ..Default::default()
            };
            let robot = Tripteron::new(params).unwrap();
            let p = Point3::new(x, y, z);
            prop_assume!(robot.posed_legs(p).is_ok());
            let kv = robot.stiffness(p, Method::Vjm).unwrap();
            for solver in ALL_MSA {
                let km = robot.stiffness(p, Method::Msa(solver)).unwrap();
                prop_assert!(rel(&kv, &km) < 1e-11, "{:?}: {:e}", solver, rel(&kv, &km));
            }
        }
    }
}

#[test]
fn sparse_solves_alternate_between_structures_on_one_thread() {
    // The per-thread factorisation workspace must not carry factors across structures.
    let one = Tripteron::default();
    let two = Tripteron::new(TripteronParams {
        elements_per_link: 2,
        ..Default::default()
    })
    .unwrap();
    let p = Point3::new(0.4, 0.5, 0.6);
    let sparse = Method::Msa(MsaSolver::Sparse);
    for _ in 0..3 {
        let (k1, k2) = (
            one.stiffness(p, sparse).unwrap(),
            two.stiffness(p, sparse).unwrap(),
        );
        assert!(rel(&k1, &k2) < 1e-11);
    }
}
