//! The hand-written `L D Lᵀ` solve of `analysis::deflection` and
//! `analysis::translational_compliance` against nalgebra's Cholesky (an independent
//! implementation): the same refusals, the same errors, and the same numbers to rounding.

use parastiff::nalgebra::{Matrix6, Vector6};
use parastiff::verify::held;
use parastiff::{Error, analysis};

use crate::common::Lcg;

fn not_positive_definite() -> Error {
    Error::SingularSystem {
        method: None,
        detail: "stiffness matrix is not positive definite",
    }
}

/// Symmetric matrices, definite or not, of condition up to ~1e10: refused when nalgebra's
/// Cholesky refuses, or (issue 24) when the twist's error bound from the equilibrated `K`'s
/// conditioning exceeds its limit (`Error::Unheld`), and otherwise within rounding of its
/// solve.
#[test]
fn deflection_refuses_and_solves_as_nalgebras_cholesky() {
    let mut rng = Lcg(11);
    let (mut solved, mut unresolved) = (0, 0);
    for n in 0..3000 {
        let a = Matrix6::from_fn(|_, _| rng.next_signed());
        let shift = (n % 7) as f64 * 0.5 - 1.0;
        let scale = 10f64.powf(10.0 * rng.next_signed());
        let mut k = (a * a.transpose() * 0.2 + Matrix6::identity() * shift) * scale;
        if n % 11 == 0 {
            // Only the lower triangle is read, as by nalgebra's Cholesky.
            k[(1, 4)] = f64::NAN;
        }
        let w = Vector6::from_fn(|_, _| rng.next_signed() * 1e3);
        let reference = k.cholesky().map(|c| c.solve(&w));
        match (analysis::deflection(&k, &w), reference) {
            (Ok(t), Some(r)) => {
                let kl = k.lower_triangle() + k.lower_triangle().transpose()
                    - Matrix6::from_diagonal(&k.diagonal());
                let residual = (kl * t - w).norm() / (kl.norm() * t.norm());
                assert!(residual < 1e-15, "{n}: residual {residual:e}");
                let condition = kl.norm() * kl.try_inverse().unwrap().norm();
                assert!((t - r).norm() <= 1e-15 * condition * r.norm(), "{n}");
                let bound = held::compliance_bound(held::condition_bound(&kl));
                assert!(bound <= held::DERIVED_BOUND, "{n}: {bound:e}");
                solved += 1;
            }
            (Err(Error::Unheld { bound, limit, .. }), Some(_)) => {
                assert!(bound > limit, "{n}");
                assert!(
                    held::compliance_bound(held::condition_bound(&k)) > held::DERIVED_BOUND,
                    "{n}"
                );
                unresolved += 1;
            }
            // An indefinite K, or (Unheld) one semi-definite to within its rounding.
            (Err(Error::Unheld { .. }), None) => {}
            (Err(e), None) => assert_eq!(e, not_positive_definite(), "{n}"),
            (t, r) => panic!("{n}: {t:?} but nalgebra {r:?}"),
        }
    }
    assert!(solved > 500 && solved < 2500, "{solved}");
    assert!(unresolved > 0, "{unresolved}");
}

/// A non-finite wrench is refused first (even with an indefinite `K`), then an indefinite
/// `K`, then a deflection that overflows.
#[test]
fn deflection_errors_come_in_their_order() {
    let k = Matrix6::from_diagonal_element(1e-10);
    let nan = Vector6::new(0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0);
    for k in [k, -k] {
        let Err(Error::InvalidParameter { name, value, .. }) = analysis::deflection(&k, &nan)
        else {
            panic!()
        };
        assert!(name == "wrench" && value.is_nan());
    }
    let w = Vector6::repeat(1.0);
    assert_eq!(analysis::deflection(&-k, &w), Err(not_positive_definite()));
    // A zero `K` holds nothing: every unit twist is free (issue 24).
    let Err(Error::Unheld { free, .. }) = analysis::deflection(&Matrix6::zeros(), &w) else {
        panic!()
    };
    assert_eq!(free.len(), 6);
    let huge = Vector6::new(1e300, 0.0, -2e300, 0.0, 0.0, 0.0);
    assert_eq!(
        analysis::deflection(&k, &huge),
        Err(Error::InvalidParameter {
            name: "wrench",
            value: 2e300,
            reason: "makes the deflection overflow",
        })
    );
}

/// `C_tt` is the top-left block of nalgebra's `K⁻¹`, to rounding, and refused as the
/// deflection is.
#[test]
fn translational_compliance_is_the_block_of_the_inverse() {
    let mut rng = Lcg(5);
    for n in 0..500 {
        let a = Matrix6::from_fn(|_, _| rng.next_signed());
        let k = (a * a.transpose() + Matrix6::identity() * 0.1) * 1e6;
        let c = analysis::translational_compliance(&k).unwrap();
        let inverse = k.cholesky().unwrap().inverse();
        let reference = inverse.fixed_view::<3, 3>(0, 0);
        let condition = k.norm() * inverse.norm();
        assert!(
            (c - reference).norm() <= 1e-15 * condition * reference.norm(),
            "{n}"
        );
    }
    let k = -Matrix6::identity();
    assert_eq!(
        analysis::translational_compliance(&k),
        Err(not_positive_definite())
    );
}
