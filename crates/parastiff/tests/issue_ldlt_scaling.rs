//! Regression: the hand-written `L D Lᵀ` (the verification's definiteness test and the solve of
//! `analysis::deflection` / `analysis::translational_compliance`) formed its updates as
//! `(w_ip · w_jp) / d_p`, a product of two entries. For a `K` whose entries lie below ~1e-162
//! that product underflowed to 0: an indefinite `K` passed the test (`verify::stiffness` and
//! `deflection` returned a result for it) and a definite one was solved 3% off (22% for
//! `C_tt`). Above ~1e154 it overflowed, and a definite `K` was refused as not positive
//! definite; a `K` of subnormal scale was refused too. Found by review. The references here
//! are scale-free: `(sA)⁻¹ = A⁻¹/s` with `A⁻¹` from nalgebra's LU of the unit-scale matrix.

use parastiff::nalgebra::{Matrix3, Matrix6, Vector6};
use parastiff::{Method, analysis, verify};

/// `tridiag(1, 2, 1)`: symmetric positive definite.
fn definite() -> Matrix6<f64> {
    Matrix6::from_fn(|r, c| match r.abs_diff(c) {
        0 => 2.0,
        1 => 1.0,
        _ => 0.0,
    })
}

/// The identity with `K₀₁ = K₁₀ = 2`: eigenvalues −1 and 3 in the leading 2×2 block.
fn indefinite() -> Matrix6<f64> {
    let mut k = Matrix6::identity();
    k[(0, 1)] = 2.0;
    k[(1, 0)] = 2.0;
    k
}

/// Scales `10^e`, `e` from −300 to 300.
fn scales() -> impl Iterator<Item = f64> {
    (-300..=300).step_by(7).map(|e| 10f64.powi(e))
}

#[test]
fn an_indefinite_stiffness_is_refused_at_every_scale() {
    let w = Vector6::repeat(1.0);
    for s in scales() {
        let k = indefinite() * s;
        assert!(
            analysis::deflection(&k, &(w * s)).is_err(),
            "deflection, scale {s:e}"
        );
        assert!(
            analysis::translational_compliance(&k).is_err(),
            "C_tt, scale {s:e}"
        );
        assert!(
            verify::stiffness(k, 0.0, Method::Vjm).is_err(),
            "verify, scale {s:e}"
        );
    }
}

#[test]
fn a_definite_stiffness_is_solved_to_rounding_at_every_scale() {
    let a = definite();
    let w = Vector6::new(1.0, -2.0, 0.5, 3.0, -0.25, 1.5);
    let t1 = a.lu().solve(&w).expect("A is regular");
    let c1: Matrix3<f64> = a
        .try_inverse()
        .expect("A is regular")
        .fixed_view::<3, 3>(0, 0)
        .into_owned();
    for s in scales() {
        let k = a * s;
        assert_eq!(verify::stiffness(k, 0.0, Method::Vjm), Ok(k), "scale {s:e}");
        // `(sA) t = s w` has the scale-free solution `t = A⁻¹ w`.
        let t = analysis::deflection(&k, &(w * s)).expect("definite");
        assert!((t - t1).amax() <= 1e-15 * t1.amax(), "scale {s:e}: {t:?}");
        // `C_tt` of `sA` is `C_tt(A)/s`.
        let c = analysis::translational_compliance(&k).expect("definite") * s;
        assert!((c - c1).amax() <= 1e-15 * c1.amax(), "scale {s:e}: {c:?}");
    }
}

#[test]
fn a_stiffness_of_subnormal_scale_is_solved() {
    // Every entry below the smallest normal number (2.2e-308).
    let s = 1e-309;
    let k = Matrix6::identity() * s;
    let w = Vector6::repeat(s);
    let t = analysis::deflection(&k, &w).expect("definite");
    // Scaled by 2¹⁰⁰⁰ exactly, then one rounding in `1/d` and one in `w/d`.
    assert!(
        (t - Vector6::repeat(1.0)).amax() <= 4.0 * f64::EPSILON,
        "{t:?}"
    );
    // Its compliance (1e309) overflows: an error, not ∞ entries.
    assert!(analysis::translational_compliance(&k).is_err());
}
