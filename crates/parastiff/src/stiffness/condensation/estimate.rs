//! The a-priori bound of a leg condensation's rounding: how far the rounding of the
//! restricted compliance `G = Nᵀ C N` can move `K_c = N G⁻¹ Nᵀ`, entry by entry at its own
//! scale, and a cheap sufficient test of it ([`super::passive`] runs both in its kernel).

// Index loops over the small fixed arrays read as the formulas they compute.
#![allow(clippy::needless_range_loop)]

use super::passive::{LaneStiffnesses, RESTRICTED_ROUNDING, Vec6};
use crate::numeric::lane::Lane;

/// The a-posteriori bound of `K_c`'s error, each entry relative to its own scale
/// `√(K_c(r, r) K_c(c, c))` (the scale the derived quantities' bounds assume,
/// [`crate::stiffness::verify::held`]), from the rounding of `G`: entries off by at most
/// `δ = RESTRICTED_ROUNDING` relative to `√(g_ii g_jj)` (the scale Cholesky is invariant to)
/// move `K_c = N G⁻¹ Nᵀ` by `δK_c = −Y δG Yᵀ` to first order, `Y = N G⁻¹ = Z L⁻¹`, so
///
/// ```text
/// |δK_c(r, c)| ≤ δ a_r a_c,   a_r = Σᵢ |Y_ri| √g_ii,   estimate = δ maxᵣ a_r² / K_c(r, r)
/// ```
///
/// (`a_r a_c / √(K_rr K_cc)` is at most the larger of `a_r² / K_rr` and `a_c² / K_cc`). It
/// is at least `δ` (`K_c(r, r) = y_r G y_rᵀ ≤ a_r²`), and large where a row's entry is the
/// cancellation of much larger terms, up to `δ M κ(Ĝ)` of the unit-diagonal
/// `Ĝ = D^{-1/2} G D^{-1/2}` when a row of `N` lies along `Ĝ`'s softest direction. A row
/// that the leg does not resist at all (`K_c(r, r) = 0`, so `a_r = 0`) has nothing to round.
///
/// Hostile parameters (k_a = 1e-39 N/m, G = 4 Pa for E = 7e10) made `κ(Ĝ)` about 1e14 and
/// VJM off by 1e-8…1e-3 without a word. Being a worst case, the estimate also flags legs
/// that are right: a polymer 3-UPU (E = 2.1 GPa, 20 mm struts) at about 1.2e-11 whose `K` is
/// within a few 1e-12 of exact arithmetic; those are confirmed by an independent formulation
/// ([`super::passive::Fault::Unconfirmed`]; `tests/test_issue_condensation_bound.py`).
pub(super) fn rounding_estimate(a: &[f64; 6], out: &LaneStiffnesses, lane: usize) -> f64 {
    let mut estimate = 0.0f64;
    for (r, a) in a.iter().enumerate() {
        let diagonal = out[7 * r][lane];
        if diagonal > 0.0 {
            estimate = estimate.max(a * a / diagonal);
        }
    }
    RESTRICTED_ROUNDING * estimate
}

/// `trace(Ĝ⁻¹) = ‖L̂⁻¹‖_F² = Σ_ij (L⁻¹)_ij² g_jj` of the unit-diagonal `Ĝ = D^{-1/2} G D^{-1/2}`
/// (`L̂ = D^{-1/2} L`), at least `1 / λmin(Ĝ)`: `L⁻¹` column by column by forward
/// substitution (`inverse` the reciprocals of `L`'s diagonal).
///
/// For `ŷ_r = (Y_ri √g_ii)ᵢ`, `K_c(r, r) = ŷ_r Ĝ ŷ_rᵀ ≥ λmin(Ĝ) ‖ŷ_r‖²` and
/// `a_r = ‖ŷ_r‖₁ ≤ √M ‖ŷ_r‖`, so `a_r² / K_c(r, r) ≤ M / λmin(Ĝ) ≤ M trace(Ĝ⁻¹)`.
#[inline(always)]
pub(super) fn inverse_trace<L: Lane, const M: usize>(
    t: L::Token,
    g: &[[L; M]; M],
    l: &[[L; M]; M],
    inverse: &[L; M],
) -> L {
    let zero = L::splat(t, 0.0);
    let mut trace = zero;
    for j in 0..M {
        let mut column = [zero; M];
        column[j] = inverse[j];
        let mut squares = inverse[j] * inverse[j];
        for i in j + 1..M {
            let mut v = zero;
            for k in j..i {
                v = l[i][k].mul_add(column[k], v);
            }
            column[i] = v.neg_mul_add(inverse[i], zero);
            squares = column[i].mul_add(column[i], squares);
        }
        trace = squares.mul_add(g[j][j], trace);
    }
    trace
}

/// `a_r = Σᵢ |Y_ri| √g_ii` of [`rounding_estimate`] for each row `r` of `K_c`, with row `r`
/// of `Y = Z L⁻¹` from `y_r L = z_r` (`L` lower triangular, `inverse` its diagonal's
/// reciprocals), last entry first.
#[inline(always)]
pub(super) fn row_sensitivities<L: Lane, const M: usize>(
    t: L::Token,
    g: &[[L; M]; M],
    l: &[[L; M]; M],
    inverse: &[L; M],
    z: &[Vec6<L>; M],
) -> [L; 6] {
    let zero = L::splat(t, 0.0);
    let scale: [L; M] = std::array::from_fn(|i| g[i][i].sqrt());
    let mut a = [zero; 6];
    for (r, a) in a.iter_mut().enumerate() {
        let mut y = [zero; M];
        for i in (0..M).rev() {
            let mut v = z[i][r];
            for k in i + 1..M {
                v = y[k].neg_mul_add(l[k][i], v);
            }
            y[i] = v * inverse[i];
            *a = y[i].abs().mul_add(scale[i], *a);
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::test_rng::Lcg;
    use crate::stiffness::condensation::passive::{Fault, stiffness_from_restricted_compliance};

    /// A random `G = B Bᵀ` (3×3) with diagonal scales spread over `spread` decades and
    /// `N`'s first three columns the identity's: the kernel's inputs at width 1.
    fn case(s: &mut Lcg, spread: f64) -> ([[f64; 6]; 3], [[f64; 3]; 3]) {
        let mut b = [[0.0; 3]; 3];
        for (i, row) in b.iter_mut().enumerate() {
            let scale = 10f64.powf(spread * s.next_f64()) * (i + 1) as f64;
            for v in row.iter_mut() {
                *v = scale * s.next_signed();
            }
        }
        let mut g = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                g[i][j] = (0..3).map(|k| b[i][k] * b[j][k]).sum();
            }
        }
        let mut n = [[0.0; 6]; 3];
        for (i, col) in n.iter_mut().enumerate() {
            col[i] = 1.0;
        }
        (n, g)
    }

    /// The cheap gate is never below the estimate (so passing it passes every row), and the
    /// estimate bounds the change of `K_c` under a perturbation of `G` within its model.
    #[test]
    fn the_gate_bounds_the_estimate_and_the_estimate_bounds_a_perturbation() {
        let mut s = Lcg(5);
        let mut flagged = 0;
        for _ in 0..2000 {
            let (n, g) = case(&mut s, 4.0);
            let mut out = [[0.0; 4]; 36];
            let result = stiffness_from_restricted_compliance::<f64, 3>((), &n, &g, &mut out);
            // Recompute the pieces the kernel's test uses.
            let mut l = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..=i {
                    let dot: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
                    let v = g[i][j] - dot;
                    l[i][j] = if i == j { v.sqrt() } else { v / l[j][j] };
                }
            }
            let inverse = [1.0 / l[0][0], 1.0 / l[1][1], 1.0 / l[2][2]];
            let mut z = [[0.0; 6]; 3];
            for i in 0..3 {
                for r in 0..6 {
                    let v = n[i][r] - (0..i).map(|k| z[k][r] * l[i][k]).sum::<f64>();
                    z[i][r] = v * inverse[i];
                }
            }
            let a = row_sensitivities::<f64, 3>((), &g, &l, &inverse, &z);
            let estimate = rounding_estimate(&a, &out, 0);
            let gate = 3.0 * RESTRICTED_ROUNDING * inverse_trace::<f64, 3>((), &g, &l, &inverse);
            assert!(estimate <= gate * (1.0 + 1e-12), "{estimate:e} > {gate:e}");
            assert_eq!(
                result.is_err(),
                estimate > crate::stiffness::verify::ACCURACY_BOUND,
                "{estimate:e}"
            );
            flagged += usize::from(result.is_err());
            // G perturbed by δ√(g_ii g_jj) with random signs moves K_c within the estimate
            // (first order: at most twice it here, where δ is tiny).
            let delta = 1e-9;
            let mut h = g;
            for i in 0..3 {
                for j in 0..=i {
                    let e = delta * (g[i][i] * g[j][j]).sqrt() * s.next_signed();
                    h[i][j] += e;
                    h[j][i] = h[i][j];
                }
            }
            let mut moved = [[0.0; 4]; 36];
            let perturbed = stiffness_from_restricted_compliance::<f64, 3>((), &n, &h, &mut moved);
            if !matches!(perturbed, Err(Fault::Failed(_))) {
                let bound = estimate / RESTRICTED_ROUNDING * delta;
                for r in 0..6 {
                    for c in 0..6 {
                        let scale = (out[7 * r][0] * out[7 * c][0]).sqrt();
                        let change = (moved[6 * r + c][0] - out[6 * r + c][0]).abs();
                        assert!(change <= 2.0 * bound * scale + 1e-12 * scale, "{change:e}");
                    }
                }
            }
        }
        // Both sides of the bound are exercised.
        assert!((100..1900).contains(&flagged), "{flagged} flagged");
    }
}
