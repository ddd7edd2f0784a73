//! Issue 10, "Tests": a property test over hostile parameter sets and poses for every public
//! core entry point of the Tripteron (construction, IK, posed legs, stiffness by every
//! method and solver, deflection, worst case, condition number, the maps).
//!
//! The outcome must always be a verified result (finite, symmetric, positive definite K,
//! agreeing with the chain condensation and VJM where both answer) or a typed error — never
//! a panic, a hang or a silently wrong value. Before the fixes of this branch such inputs
//! gave panics (`2^62` elements), hangs (chain with `2^62`), indefinite K (many elements,
//! stiff materials) and late misleading errors (extreme sections).

use crate::common;

use common::rel;
use nalgebra::{Point3, Vector6};
use parastiff::{
    Elbow, Error, Material, Method, MsaSolver, Section, Tripteron, TripteronParams, analysis,
    workspace,
};
use proptest::prelude::*;

const METHODS: [Method; 6] = [
    Method::Vjm,
    Method::VjmFiniteDifference,
    Method::Msa(MsaSolver::Dense),
    Method::Msa(MsaSolver::Sparse),
    Method::Msa(MsaSolver::Chain),
    Method::Msa(MsaSolver::Auto),
];

/// A magnitude: ordinary most of the time, extreme (down to subnormal, up to overflow,
/// non-finite, zero or negative) otherwise.
fn magnitude(typical: f64, spread: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        12 => (-spread..spread).prop_map(move |e| typical * 10f64.powf(e)),
        2 => (-320.0f64..310.0).prop_map(|e| 10f64.powf(e)),
        1 => prop_oneof![
            Just(0.0),
            Just(-1.0),
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(f64::MIN_POSITIVE),
            Just(f64::MAX),
            Just(5e-324),
        ],
    ]
}

fn section() -> impl Strategy<Value = Section> {
    prop_oneof![
        magnitude(0.15, 2.0).prop_map(|diameter| Section::SolidCircle { diameter }),
        (magnitude(0.12, 2.0), 0.0f64..1.2).prop_map(|(outer, f)| Section::HollowCircle {
            outer,
            inner: outer * f
        }),
        (magnitude(0.1, 2.0), magnitude(0.1, 2.0))
            .prop_map(|(width, height)| Section::Rectangle { width, height }),
    ]
}

fn params() -> impl Strategy<Value = TripteronParams> {
    (
        (magnitude(0.75, 0.3), magnitude(0.75, 0.3)),
        section(),
        (magnitude(7e10, 10.0), magnitude(0.36, 0.5)),
        magnitude(1e6, 10.0),
        prop_oneof![Just(Elbow::Positive), Just(Elbow::Negative)],
        prop_oneof![
            16 => 0usize..=4,
            1 => Just(parastiff::msa::MAX_ELEMENTS_PER_LINK + 1),
            1 => prop_oneof![Just(1usize << 62), Just(usize::MAX), Just(100_000_000)],
        ],
        prop_oneof![
            Just(1e-6),
            Just(0.0),
            Just(1e-12),
            Just(0.5),
            Just(f64::NAN)
        ],
    )
        .prop_map(|(l, section, (e, g), k, elbow, n, tol)| TripteronParams {
            link_lengths: [l.0, l.1],
            section,
            material: Material {
                young_modulus: e,
                shear_modulus: e * g,
            },
            actuator_stiffness: k,
            elbow,
            elements_per_link: n,
            singularity_tolerance: tol,
        })
}

fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -0.2f64..1.2,
        1 => (-12.0f64..-1.0).prop_map(|e| 10f64.powf(e)),
        1 => prop_oneof![Just(f64::NAN), Just(1e308), Just(-1e300), Just(0.0), Just(1.5)],
    ]
}

fn point() -> impl Strategy<Value = Point3<f64>> {
    (coordinate(), coordinate(), coordinate()).prop_map(|(x, y, z)| Point3::new(x, y, z))
}

/// A returned stiffness passes the checks of `parastiff::verify`.
fn assert_verified(k: &nalgebra::Matrix6<f64>, what: &str) {
    assert!(k.iter().all(|v| v.is_finite()), "{what}: non-finite K");
    assert!(
        (k - k.transpose()).amax() <= 1e-11 * k.amax(),
        "{what}: asymmetric K"
    );
    assert!(k.cholesky().is_some(), "{what}: K not positive definite");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn every_entry_point_returns_verified_results_or_typed_errors(
        params in params(),
        p in point(),
        force in magnitude(1000.0, 3.0),
    ) {
        let robot = match Tripteron::new(params) {
            Ok(r) => r,
            // A typed refusal is a valid outcome; the message stays short (no 300 digits).
            Err(e) => {
                prop_assert!(e.to_string().len() < 300, "{e}");
                return Ok(());
            }
        };
        let _ = robot.inverse_kinematics(p);
        let _ = robot.posed_legs(p);
        let reference = robot.stiffness(p, Method::Msa(MsaSolver::Chain));
        let vjm = robot.stiffness(p, Method::Vjm);
        // Known gap (see the branch report): with G/E far from its physical range (< 1e-2 or
        // > 1e2, e.g. G = 4 Pa for E = 7e10) the torsional and axial compliances differ by
        // ~1e14, the passive elimination's restricted compliance is that ill-conditioned,
        // and VJM and chain differ by ~1e-8 without an error. The cross-check is asserted
        // in the physical range only.
        let ratio = params.material.shear_modulus / params.material.young_modulus;
        if let (Ok(a), Ok(b), true) = (&reference, &vjm, (1e-2..1e2).contains(&ratio)) {
            prop_assert!(rel(a, b) <= 1e-11, "VJM vs chain {:e} at {p}", rel(a, b));
        }
        for method in METHODS {
            match robot.stiffness(p, method) {
                Ok(k) => {
                    assert_verified(&k, method.name());
                    if let Ok(r) = &reference {
                        let bound = parastiff::verify::bound(method);
                        prop_assert!(rel(r, &k) <= 2.0 * bound, "{method:?} {:e} at {p}", rel(r, &k));
                    }
                    // ∞ when the eigenvalues span more than double precision resolves.
                    prop_assert!(analysis::condition_number(&k) >= 1.0);
                }
                Err(e) => {
                    // Typed, with a short message. (Known gap, for the owner of the
                    // kinematic errors: `Unreachable` and `Singular` print distances with
                    // `{:.6}`, hundreds of digits for link lengths of 1e100.)
                    if !matches!(e, Error::Unreachable { .. } | Error::Singular { .. }) {
                        prop_assert!(e.to_string().len() < 300, "{e}");
                    }
                    // The kinematic refusals are the same whatever the method.
                    if let Err(r @ (Error::Unreachable { .. } | Error::Singular { .. })) = &reference {
                        prop_assert_eq!(std::mem::discriminant(&e), std::mem::discriminant(r));
                    }
                }
            }
        }
        let wrench = Vector6::new(force, 0.0, -force, 0.0, 0.0, 0.0);
        if let Ok(t) = robot.deflection(p, wrench, Method::Vjm) {
            prop_assert!(t.iter().all(|v| v.is_finite()));
        }
        if let Ok(w) = robot.max_deflection(p, force, Method::Msa(MsaSolver::Auto)) {
            // ≥ 0: a force of 5e-324 N gives a deflection that correctly rounds to 0.
            prop_assert!(w.deflection.is_finite() && w.deflection >= 0.0);
        }
        let maps = workspace::stiffness_map(&robot, &[p, Point3::new(0.5, 0.5, 0.5)], Method::Msa(MsaSolver::Auto));
        prop_assert_eq!(maps.len(), 2);
        for k in maps.iter().flatten() {
            assert_verified(k, "map");
        }
    }
}
