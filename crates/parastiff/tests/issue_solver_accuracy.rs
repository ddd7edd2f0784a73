//! Issue 10, items 1–3 and the `condition_number` claim: the LU paths of MSA returned wrong
//! stiffnesses without an error.
//!
//! 1. Many elements per link: `elements_per_link = 30000` with the sparse LU gave an
//!    indefinite K (`K[0,0] = −1.2e9` for 930 597.6); 2.6e-6 off at 300, 4.3e-4 at 1000.
//! 2. Very stiff materials (`E = 7e20`, `k_a = 1e16`) broke the dense LU (`K[0,0] = −3.0e33`,
//!    later a zero pivot).
//! 3. Near a folded or stretched leg dense and sparse drifted like `1/sin² q₂` (2.9e-3 at
//!    1.5e-6 m from the fold), far above the "all methods agree to ~1e-11" claim.
//!
//! Now every result is verified before it is returned: a method returns a stiffness within
//! 1e-11 of the chain condensation and VJM, or a typed error. The references are the chain
//! condensation and VJM (round-off accurate here; VJM is checked against a 60-digit model in
//! `issue_ik_accuracy.rs`).

use crate::common;

use common::rel;
use nalgebra::Matrix6;
use parastiff::{Error, Material, Method, MsaSolver, Tripteron, TripteronParams, analysis};

const LU: [MsaSolver; 2] = [MsaSolver::Dense, MsaSolver::Sparse];
const ALL: [Method; 6] = [
    Method::Vjm,
    Method::VjmFiniteDifference,
    Method::Msa(MsaSolver::Dense),
    Method::Msa(MsaSolver::Sparse),
    Method::Msa(MsaSolver::Chain),
    Method::Msa(MsaSolver::Auto),
];

/// Every method at `p` either agrees with the chain path to `bound` or raises
/// `IllConditioned`; returns how many raised.
fn agree_or_raise(robot: &Tripteron, p: [f64; 3], bound: f64) -> usize {
    let reference = robot.stiffness(p, Method::Msa(MsaSolver::Chain)).unwrap();
    let vjm = robot.stiffness(p, Method::Vjm).unwrap();
    assert!(
        rel(&reference, &vjm) <= 1e-12,
        "{p:?}: VJM vs chain {:e}",
        rel(&reference, &vjm)
    );
    let mut raised = 0;
    for method in ALL {
        // Finite differences have their own O(h²) truncation error, checked elsewhere.
        let bound = if method == Method::VjmFiniteDifference {
            1e-6
        } else {
            bound
        };
        match robot.stiffness(p, method) {
            Ok(k) => assert!(
                rel(&reference, &k) <= bound,
                "{p:?} {method:?}: returned a K {:e} off",
                rel(&reference, &k)
            ),
            Err(Error::IllConditioned {
                estimate, bound: b, ..
            }) => {
                assert!(estimate > b && b == parastiff::verify::ACCURACY_BOUND);
                raised += 1;
            }
            Err(e) => panic!("{p:?} {method:?}: {e}"),
        }
    }
    raised
}

#[test]
fn many_elements_per_link_agree_or_are_refused() {
    for n in [1, 2, 5, 10, 20, parastiff::msa::MAX_ELEMENTS_PER_LINK] {
        let robot = Tripteron::new(TripteronParams {
            elements_per_link: n,
            ..Default::default()
        })
        .unwrap();
        // Within the cap the LU paths are accurate at the cube centre: nothing raised.
        assert_eq!(agree_or_raise(&robot, [0.5; 3], 1e-11), 0, "n = {n}");
        for p in [[0.2, 0.8, 0.3], [0.9, 0.1, 0.6]] {
            agree_or_raise(&robot, p, 1e-11);
        }
    }
    for n in [parastiff::msa::MAX_ELEMENTS_PER_LINK + 1, 300, 30_000] {
        let params = TripteronParams {
            elements_per_link: n,
            ..Default::default()
        };
        assert!(
            matches!(
                Tripteron::new(params),
                Err(Error::InvalidParameter {
                    name: "elements_per_link",
                    ..
                })
            ),
            "n = {n} accepted"
        );
    }
}

#[test]
fn very_stiff_materials_stay_accurate_on_every_solver() {
    let pose = [0.1777, 0.6089, 0.7049];
    for (e, ka) in [(7e18, 1e6), (7e20, 1e16), (7e20, 1e6), (7e10, 1e16)] {
        let robot = Tripteron::new(TripteronParams {
            material: Material {
                young_modulus: e,
                shear_modulus: e * 2.55 / 7.0,
            },
            actuator_stiffness: ka,
            ..Default::default()
        })
        .unwrap();
        // Not even an error: equilibration keeps the dense LU at round-off.
        assert_eq!(
            agree_or_raise(&robot, pose, 1e-12),
            0,
            "E = {e:e}, k_a = {ka:e}"
        );
        let k = robot
            .stiffness(pose, Method::Msa(MsaSolver::Dense))
            .unwrap();
        assert!(k[(0, 0)] > 0.0);
    }
}

/// Points at `delta` from the fold (`r = 0`) and from the stretched boundary (`r = 1.5`) of
/// the Z leg, on the diagonal `x = y`.
fn near_folds(delta: f64) -> [[f64; 3]; 2] {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    [
        [delta * s, delta * s, 0.5],
        [(1.5 - delta) * s, (1.5 - delta) * s, 0.5],
    ]
}

#[test]
fn near_folds_all_methods_agree_or_raise() {
    let robot = Tripteron::new(TripteronParams {
        singularity_tolerance: 1e-12,
        ..Default::default()
    })
    .unwrap();
    let mut raised = 0;
    for delta in [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7] {
        for p in near_folds(delta) {
            raised += agree_or_raise(&robot, p, 1e-11);
        }
    }
    // Close to the folds the LU paths cannot deliver 1e-11 and say so (both LU solvers at
    // every delta ≤ 1e-3 on both sides, at least).
    assert!(raised >= 2 * 2 * 4, "only {raised} raised");
    let p = near_folds(1.5e-6)[0];
    for solver in LU {
        assert!(matches!(
            robot.stiffness(p, Method::Msa(solver)),
            Err(Error::IllConditioned { .. })
        ));
    }
    // The automatic solver takes the chain path: it answers, accurately, at the same pose.
    let auto = robot.stiffness(p, Method::Msa(MsaSolver::Auto)).unwrap();
    assert!(rel(&robot.stiffness(p, Method::Vjm).unwrap(), &auto) <= 1e-12);
}

#[test]
fn condition_number_does_not_flag_the_fold() {
    // λmax/λmin of K mixes N/m and N·m/rad; the fold of this robot is not a stiffness
    // singularity, so it stays bounded (3.9–5.6 in the issue) as the fold approaches.
    let robot = Tripteron::new(TripteronParams {
        singularity_tolerance: 1e-12,
        ..Default::default()
    })
    .unwrap();
    let centre = analysis::condition_number(&robot.stiffness([0.5; 3], Method::Vjm).unwrap());
    for delta in [1e-2, 1e-4, 1e-6, 1e-8] {
        for p in near_folds(delta) {
            let c = analysis::condition_number(&robot.stiffness(p, Method::Vjm).unwrap());
            assert!((3.0..7.0).contains(&c), "{p:?}: condition number {c}");
        }
    }
    assert!((3.0..7.0).contains(&centre));
    // It is infinite for an indefinite matrix.
    assert_eq!(
        analysis::condition_number(&-Matrix6::identity()),
        f64::INFINITY
    );
}
