//! The elimination of a leg's passive joints, `K_c = N (Nᵀ C N)⁻¹ Nᵀ`: the basis `N` of the
//! wrenches the passive joints transmit, and the stiffness from the restricted compliance
//! `G = Nᵀ C N`. Written over a [`Lane`], so that one leg or four legs at once run the same
//! code (see [`crate::numeric::lane`]).

// Index loops over the small fixed arrays read as the formulas they compute.
#![allow(clippy::needless_range_loop)]

use super::estimate::{inverse_trace, rounding_estimate, row_sensitivities};
use crate::error::Error;
use crate::numeric::lane::Lane;

/// Relative threshold below which a passive direction counts as lost (rank deficiency).
/// 1e-14, a few ulps: with 1e-10 a leg 1e-10 m from its fold (reachable with
/// `singularity_tolerance = 0`) lost a passive direction and returned a K 385 times off.
pub(super) const RANK_TOLERANCE: f64 = 1e-14;
/// The relative rounding assumed in the restricted compliance `G = Nᵀ C N`: a sum of a few
/// dozen transported element compliances, `16ε`.
pub(super) const RESTRICTED_ROUNDING: f64 = 16.0 * f64::EPSILON;

/// A 6-vector whose entries are lanes (entry `r` of every lane's vector).
pub(super) type Vec6<L> = [L; 6];

/// The `K_c` of up to four legs as plain numbers: entry `(r, c)` of lane `j`'s 6×6 matrix
/// is `k[6r + c][j]` (the layout [`super::sink::LegSink::lanes`] reads; a width-1 run
/// fills lane 0). The kernels write their result here, straight from the registers.
pub(super) type LaneStiffnesses = [[f64; 4]; 36];

/// Why a kernel run over several legs at once stopped: the legs need different code paths
/// (their passive twists have different ranks, their elements differ in kind or count), or a
/// leg failed. Either way the caller runs the legs one by one, which gives each its own error.
#[derive(Debug)]
pub(in crate::stiffness) enum Fault {
    /// The lanes cannot share one code path.
    Lanes,
    /// A leg failed (at width 1: this leg's error).
    Failed(Error),
    /// A leg's `K_c` is written, but its a-priori error estimate (the first such lane's)
    /// exceeds [`crate::stiffness::verify::ACCURACY_BOUND`]: at width 1 it is kept only if an
    /// independent formulation confirms it ([`super::condense::BeamPieces::confirm`]).
    Unconfirmed {
        /// The estimate ([`rounding_estimate`]).
        estimate: f64,
    },
}

impl From<Error> for Fault {
    fn from(e: Error) -> Self {
        Fault::Failed(e)
    }
}

impl Fault {
    /// The error of a width-1 run, where every lane is the one leg: a [`Fault::Lanes`] cannot
    /// arise there, but is reported rather than trusted away.
    pub(in crate::stiffness) fn into_error(self) -> Error {
        match self {
            Fault::Failed(e) => e,
            Fault::Unconfirmed { estimate } => unconfirmed(estimate),
            Fault::Lanes => Error::SingularSystem {
                method: Some(crate::method::Method::Vjm),
                detail: "internal: one leg's lanes disagree (please report)",
            },
        }
    }
}

/// The error of a condensation whose estimate `estimate` exceeds the accuracy bound and that
/// nothing confirmed.
pub(in crate::stiffness) fn unconfirmed(estimate: f64) -> Error {
    Error::IllConditioned {
        method: crate::method::Method::Vjm,
        estimate,
        bound: crate::stiffness::verify::ACCURACY_BOUND,
    }
}

/// An orthonormal basis `N` of the complement of the span of the first `count` passive
/// twists in `cols` (at most 6), i.e. of the wrenches the passive joints transmit, by
/// Householder QR with column pivoting: a column whose remainder falls below
/// `RANK_TOLERANCE` × the largest column norm counts as dependent (rank-revealing). `N` is
/// the trailing `6 − rank` columns of the orthogonal factor `Q = H₀ H₁ ⋯`. Returns the rank;
/// `N` is then `cols[rank..]` (the factorisation runs in place: `cols[k]` becomes rows `k..6` of the `k`-th
/// reflector, and the columns past the rank, no longer needed, become `N`).
///
/// The pivot is chosen by conditional swaps (the first column with the largest remainder
/// ends up in front), so lanes may pivot differently; lanes whose ranks differ give
/// [`Fault::Lanes`].
#[inline(always)]
pub(in crate::stiffness) fn transmitted_wrenches<L: Lane>(
    t: L::Token,
    cols: &mut [Vec6<L>; 6],
    count: usize,
) -> std::result::Result<usize, Fault> {
    // The count as a constant, so that the factorisation's loops unroll.
    match count {
        0 => factor::<L, 0>(t, cols),
        1 => factor::<L, 1>(t, cols),
        2 => factor::<L, 2>(t, cols),
        3 => factor::<L, 3>(t, cols),
        4 => factor::<L, 4>(t, cols),
        5 => factor::<L, 5>(t, cols),
        _ => factor::<L, 6>(t, cols),
    }
}

/// [`transmitted_wrenches`] of the first `Q` columns.
#[inline(always)]
fn factor<L: Lane, const Q: usize>(
    t: L::Token,
    cols: &mut [Vec6<L>; 6],
) -> std::result::Result<usize, Fault> {
    let zero = L::splat(t, 0.0);
    let mut scale2 = zero;
    for c in &cols[..Q] {
        scale2 = scale2.max(tail2(c, 0));
    }
    let tol2 = L::splat(t, RANK_TOLERANCE * RANK_TOLERANCE) * scale2;
    // Each reflector's factor `2/β` (`β = vᵀv`); the reflector `v` itself replaces its column.
    let mut taus = [zero; 6];
    let mut rank = 0;
    for k in 0..Q {
        let mut best = tail2(&cols[k], k);
        for j in k + 1..Q {
            let t = tail2(&cols[j], k);
            let larger = t.gt(best);
            if L::any(larger) {
                for r in 0..6 {
                    let (a, b) = (cols[k][r], cols[j][r]);
                    cols[k][r] = L::select(larger, b, a);
                    cols[j][r] = L::select(larger, a, b);
                }
                best = L::select(larger, t, best);
            }
        }
        let independent = L::and(best.gt(tol2), best.gt(zero));
        if !L::any(independent) {
            break;
        }
        if !L::all(independent) {
            return Err(Fault::Lanes);
        }
        let norm = best.sqrt();
        let (done, rest) = cols.split_at_mut(k + 1);
        // The column's rows above `k` keep stale values: the reflector is rows `k..6` and
        // nothing reads above them (see [`reflect`]).
        let v = &mut done[k];
        v[k] -= L::select(v[k].gt(zero), -norm, norm);
        let tau = L::splat(t, 2.0) / tail2(v, k);
        for c in &mut rest[..Q - k - 1] {
            reflect(c, v, tau, k);
        }
        taus[k] = tau;
        rank += 1;
    }
    // The rank as a constant too, for the loops over the reflectors.
    match rank {
        0 => basis::<L, 0>(t, cols, &taus),
        1 => basis::<L, 1>(t, cols, &taus),
        2 => basis::<L, 2>(t, cols, &taus),
        3 => basis::<L, 3>(t, cols, &taus),
        4 => basis::<L, 4>(t, cols, &taus),
        5 => basis::<L, 5>(t, cols, &taus),
        _ => basis::<L, 6>(t, cols, &taus),
    }
    Ok(rank)
}

/// `N`, the trailing `6 − R` columns of `Q = H₀ ⋯ H_{R−1}` (the reflectors in `cols[..R]`,
/// their factors in `taus`), into `cols[R..]`.
#[inline(always)]
fn basis<L: Lane, const R: usize>(t: L::Token, cols: &mut [Vec6<L>; 6], taus: &[L; 6]) {
    let zero = L::splat(t, 0.0);
    let (reflectors, n) = cols.split_at_mut(R);
    for (i, q) in n.iter_mut().enumerate() {
        let mut e = [zero; 6];
        e[R + i] = L::splat(t, 1.0);
        for k in (0..R).rev() {
            reflect(&mut e, &reflectors[k], taus[k], k);
        }
        *q = e;
    }
}

/// `Σ_{i ≥ k} c_i²` (`k < 6`).
#[inline(always)]
fn tail2<L: Lane>(c: &Vec6<L>, k: usize) -> L {
    let mut s = c[k] * c[k];
    for v in &c[k + 1..] {
        s = v.mul_add(*v, s);
    }
    s
}

/// Applies the Householder reflector `I − τ v vᵀ` (`τ = 2 / vᵀv`) to `x`; `v` is zero above its
/// pivot row `k`, so only rows `k..6` take part (`k` a constant of the unrolled loops).
#[inline(always)]
fn reflect<L: Lane>(x: &mut Vec6<L>, v: &Vec6<L>, tau: L, k: usize) {
    let mut d = v[k] * x[k];
    for i in k + 1..6 {
        d = v[i].mul_add(x[i], d);
    }
    let d = tau * d;
    for i in k..6 {
        x[i] = d.neg_mul_add(v[i], x[i]);
    }
}

/// `K_c = N G⁻¹ Nᵀ` (6×6, both triangles, into `out`) for the `M` orthonormal wrench
/// directions `n` and `G = Nᵀ C N` (its lower triangle is read), as `Z Zᵀ` with
/// `Z = N L⁻ᵀ`, `G = L Lᵀ` (Cholesky); only the lower triangle of `K_c` is summed, then
/// mirrored.
///
/// Errors ([`Error::SingularSystem`]) if `G` is not positive definite (a leg rigid in a
/// direction it must transmit) and ([`Fault::Unconfirmed`], with `out` written) if the
/// rounding of `G`, propagated to `K_c` ([`rounding_estimate`]), could exceed
/// [`crate::stiffness::verify::ACCURACY_BOUND`].
#[inline(always)]
pub(in crate::stiffness) fn stiffness_from_restricted_compliance<L: Lane, const M: usize>(
    t: L::Token,
    n: &[Vec6<L>; M],
    g: &[[L; M]; M],
    out: &mut LaneStiffnesses,
) -> std::result::Result<(), Fault> {
    let zero = L::splat(t, 0.0);
    let m = M;
    let mut l = [[zero; M]; M];
    let mut not_definite = L::gt(zero, zero);
    for i in 0..m {
        for j in 0..=i {
            let mut dot = zero;
            for k in 0..j {
                dot = l[i][k].mul_add(l[j][k], dot);
            }
            let v = g[i][j] - dot;
            if i == j {
                let positive = L::and(v.gt(zero), L::splat(t, f64::INFINITY).gt(v));
                not_definite = L::or(not_definite, L::not(positive));
                l[i][i] = v.sqrt();
            } else {
                l[i][j] = v / l[j][j];
            }
        }
    }
    if L::any(not_definite) {
        return Err(Fault::Failed(Error::SingularSystem {
            method: Some(crate::method::Method::Vjm),
            detail: "leg compliance is not positive definite on the transmitted wrenches",
        }));
    }
    let mut z = [[zero; 6]; M];
    let mut inverse = [zero; M];
    for i in 0..m {
        let inv = L::splat(t, 1.0) / l[i][i];
        inverse[i] = inv;
        let mut v = n[i];
        for (zk, lik) in z[..i].iter().zip(&l[i][..i]) {
            for r in 0..6 {
                v[r] = zk[r].neg_mul_add(*lik, v[r]);
            }
        }
        for (zr, vr) in z[i].iter_mut().zip(v) {
            *zr = vr * inv;
        }
    }
    // Entry by entry (each sum over `Z`'s columns in their order), written out mirrored:
    // no 6×6 array of lanes is zeroed, accumulated and copied out.
    for r in 0..6 {
        for c in 0..=r {
            let mut v = zero;
            for zi in &z {
                v = zi[r].mul_add(zi[c], v);
            }
            let v = v.to_lanes();
            out[6 * r + c] = v;
            out[6 * c + r] = v;
        }
    }
    let (delta, bound) = (
        L::splat(t, RESTRICTED_ROUNDING),
        L::splat(t, crate::stiffness::verify::ACCURACY_BOUND),
    );
    // A cheap sufficient test first (a fraction of the rows' sensitivities' cost): every
    // `a_r² / K_c(r, r)` is at most `M / λmin(Ĝ) ≤ M trace(Ĝ⁻¹)` (see [`rounding_estimate`]).
    let gate = L::splat(t, M as f64) * delta * inverse_trace::<L, M>(t, g, &l, &inverse);
    if !L::any(gate.gt(bound)) {
        return Ok(());
    }
    // The estimate's test `δ a_r² > bound · K_c(r, r)` without a division; the estimate
    // itself only for a leg past it.
    let a = row_sensitivities::<L, M>(t, g, &l, &inverse, &z);
    let mut past = L::gt(zero, zero);
    for r in 0..6 {
        let diagonal = L::from_lanes(t, out[7 * r]);
        past = L::or(past, (delta * a[r] * a[r]).gt(bound * diagonal));
    }
    match L::first(past) {
        Some(lane) => Err(Fault::Unconfirmed {
            estimate: rounding_estimate(&a.map(|a| a.lane(lane)), out, lane),
        }),
        None => Ok(()),
    }
}
