//! The serial condensation of legs, `K_c = N (Nᵀ C N)⁻¹ Nᵀ`, accumulating `G = Nᵀ C N`
//! element by element without forming the 6×6 compliance `C` at the platform point `P`.
//!
//! `N` (6×m) spans the wrenches the passive joints transmit
//! ([`crate::stiffness::vjm::eliminate_passive`]). An elastic joint adds `(Nᵀs)(Nᵀs)ᵀ/k`. A beam is
//! cut into `pieces` equal pieces (a rule of the method, [`BeamPieces`]) of cantilever tip
//! compliance `c`: the beam contributes `c` at each of the points `start + (end − start)·k/pieces`,
//! `k = 1…pieces`, i.e. `Yᵀ c Y` with `Y` the columns of `N` moved to that point and rotated into
//! the beam's frame,
//!
//! ```text
//! y = [Rᵀf; Rᵀ(m + (P − start − k·h) × f)] = [f_l; u_l − k (h_l × f_l)],
//! f_l = Rᵀf,  u_l = Rᵀ(m + (P − start) × f),  h_l = Rᵀ(end − start)/pieces
//! ```
//!
//! (a rotation preserves cross products), so each piece costs one cross product per column and
//! `c` is applied by its non-zero entries. Analytic VJM passes the cantilever tip compliance
//! once; MSA's chain condensation passes each element's `K₂₂⁻¹`.
//!
//! A mechanism's legs are condensed four at a time, one leg per lane of [`Lanes4`] (the
//! Tripteron's three legs, the hexapod's six in two groups; in a batch, the legs of a block of
//! rows, see [`super::condense_sets`]): the kernel is the same code as
//! for one leg, and lane `i` of its result is bit for bit the one-leg result of leg `i`. Legs
//! that cannot share the lanes (different element kinds, passive ranks or subdivisions) or
//! that fail are redone one by one, which gives each leg its own error. The code is compiled
//! for baseline x86-64 and for x86-64-v3 (AVX2 + FMA), and the CPU's features pick one at run
//! time ([`pulp::Arch`]; the detection is cached).

// Index loops over the small fixed arrays read as the formulas they compute.
#![allow(clippy::needless_range_loop)]

use std::borrow::Borrow;

use nalgebra::Matrix6;

use super::beams::{add_beam, place_beam};
use super::passive::{
    Fault, LaneStiffnesses, Vec6, stiffness_from_restricted_compliance, transmitted_wrenches,
};
use super::sink::{LegSink, Sum};
use crate::error::{Error, Result};
use crate::method::Method;
use crate::numeric::lane::Lane;
#[cfg(target_arch = "x86_64")]
use crate::numeric::lane::Lanes4;
use crate::structure::leg::{Element, Joint, JointKind, PosedLeg};

/// How a beam enters the condensation: as the cantilever tip compliance of one of `pieces`
/// equal pieces (`pieces` from the number of elements MSA splits its link into,
/// [`PosedBeam::elements`]), applied at the end of each piece. Analytic VJM takes one piece
/// (the whole beam's tip compliance); MSA's chain condensation one per element (each
/// element's `K₂₂⁻¹`).
///
/// The rule also says what confirms a leg whose a-priori error estimate exceeds the accuracy
/// bound ([`BeamPieces::confirm`]); a bare function `Fn(usize) -> usize` (the tests' rules)
/// confirms nothing.
pub(crate) trait BeamPieces: Copy {
    /// The number of pieces of a beam that MSA splits into `elements` elements.
    fn pieces(&self, elements: usize) -> usize;

    /// `k`, the condensation of `leg` whose a-priori estimate `estimate` exceeds
    /// [`crate::stiffness::verify::ACCURACY_BOUND`], if an independent formulation agrees
    /// with it to that bound; otherwise the [`Error::IllConditioned`] that refuses it.
    fn confirm(&self, leg: &PosedLeg, k: Matrix6<f64>, estimate: f64) -> Result<Matrix6<f64>> {
        let _ = (leg, k);
        Err(super::passive::unconfirmed(estimate))
    }
}

impl<F: Fn(usize) -> usize + Copy> BeamPieces for F {
    fn pieces(&self, elements: usize) -> usize {
        self(elements)
    }
}

/// One leg's stiffness `K_c` (6×6) by serial condensation.
pub(crate) fn condense_serial(leg: &PosedLeg, rule: impl BeamPieces) -> Result<Matrix6<f64>> {
    pulp::Arch::new().dispatch(Condense { leg, rule: &rule })
}

/// `K = Σ K_c` (6×6) of serial legs by serial condensation, four legs at a time where the
/// CPU has AVX2; the sum is taken in leg order and the error is the first leg's that fails,
/// as one leg at a time.
pub(crate) fn condense_legs(legs: &[PosedLeg], rule: impl BeamPieces) -> Result<Matrix6<f64>> {
    sum_legs(legs, rule, None)
}

/// [`condense_legs`], verified as `method`'s stiffness
/// ([`crate::stiffness::verify::stiffness_in_place`], no error estimate): the same result and error
/// as verifying it afterwards.
pub(crate) fn condense_legs_verified(
    legs: &[PosedLeg],
    rule: impl BeamPieces,
    method: Method,
) -> Result<Matrix6<f64>> {
    sum_legs(legs, rule, Some(method))
}

/// [`condense_legs`], verified as `verify`'s method if it is given. The sum lives in the AVX2
/// variant where the CPU has it, so that it is zeroed, and moved into the result, by whole
/// registers (not by `memset` and `memcpy` calls, as in baseline code).
fn sum_legs(
    legs: &[PosedLeg],
    rule: impl BeamPieces,
    verify: Option<Method>,
) -> Result<Matrix6<f64>> {
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = pulp::x86::V3::try_new() {
        return pulp::Simd::vectorize(
            simd,
            SumInLanes {
                simd,
                legs,
                rule: &rule,
                verify,
            },
        );
    }
    let mut sum = Sum(Ok(Matrix6::zeros()));
    condense_each(legs, rule, &mut sum);
    if let Some(method) = verify {
        crate::stiffness::verify::stiffness_in_place(&mut sum.0, 0.0, method);
    }
    sum.0
}

/// [`sum_legs`]'s arguments, for the AVX2 variant only.
#[cfg(target_arch = "x86_64")]
struct SumInLanes<'a, F> {
    simd: pulp::x86::V3,
    legs: &'a [PosedLeg],
    rule: &'a F,
    verify: Option<Method>,
}

#[cfg(target_arch = "x86_64")]
impl<F: BeamPieces> pulp::WithSimd for SumInLanes<'_, F> {
    type Output = Result<Matrix6<f64>>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        let mut sum = Sum(Ok(Matrix6::zeros()));
        let each = InLanes {
            simd: self.simd,
            legs: self.legs,
            rule: self.rule,
            sink: &mut sum,
        };
        pulp::WithSimd::with_simd(each, self.simd);
        if let Some(method) = self.verify {
            crate::stiffness::verify::stiffness_in_place(&mut sum.0, 0.0, method);
        }
        match sum.0 {
            Ok(ref k) => Ok(by_registers(self.simd, k)),
            Err(_) => sum.0,
        }
    }
}

/// A copy of `k` built from whole AVX registers, so that it is written straight into the
/// caller's result (a move of the 296-byte `Result` out of a local was a `memcpy` call).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn by_registers(simd: pulp::x86::V3, k: &Matrix6<f64>) -> Matrix6<f64> {
    use pulp::bytemuck::{cast, cast_ref};
    use std::arch::x86_64::__m256d;
    let _ = simd; // the proof that the registers are AVX
    let g: &[[f64; 4]; 9] = cast_ref(&k.data.0);
    let v: [__m256d; 9] = [
        cast(g[0]),
        cast(g[1]),
        cast(g[2]),
        cast(g[3]),
        cast(g[4]),
        cast(g[5]),
        cast(g[6]),
        cast(g[7]),
        cast(g[8]),
    ];
    Matrix6::from_data(nalgebra::ArrayStorage(cast(v)))
}

/// Each leg's `K_c` (6×6), in leg order, given to `sink`: four legs at a time where the CPU
/// has AVX2 (lane `i` is bit for bit the one-leg result of its leg); legs that cannot share
/// the lanes, or that fail, are redone one by one, so each has its own result. The legs may
/// belong to different mechanisms or poses.
pub(crate) fn condense_each<T: Borrow<PosedLeg>>(
    legs: &[T],
    rule: impl BeamPieces,
    sink: &mut impl LegSink,
) {
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = pulp::x86::V3::try_new() {
        return pulp::Simd::vectorize(
            simd,
            InLanes {
                simd,
                legs,
                rule: &rule,
                sink,
            },
        );
    }
    for (i, leg) in legs.iter().enumerate() {
        sink.leg(i, condense_serial(leg.borrow(), rule));
    }
}

/// [`condense_serial`]'s arguments, for [`pulp`]'s run-time dispatch.
struct Condense<'a, F> {
    leg: &'a PosedLeg,
    rule: &'a F,
}

impl<F: BeamPieces> pulp::WithSimd for Condense<'_, F> {
    type Output = Result<Matrix6<f64>>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        one_leg(self.leg, self.rule)
    }
}

/// One leg at width 1; a result past its a-priori estimate goes to the rule to be confirmed.
#[inline(always)]
fn one_leg(leg: &PosedLeg, rule: &impl BeamPieces) -> Result<Matrix6<f64>> {
    let mut k = [[0.0; 4]; 36];
    let condensed = condense::<f64>((), &[leg], rule, &mut k);
    let k = Matrix6::from_fn(|r, c| k[6 * r + c][0]);
    match condensed {
        Ok(()) => Ok(k),
        Err(Fault::Unconfirmed { estimate }) => rule.confirm(leg, k, estimate),
        Err(fault) => Err(fault.into_error()),
    }
}

/// [`condense_each`]'s arguments, for the AVX2 variant only ([`Lanes4`] needs it).
#[cfg(target_arch = "x86_64")]
struct InLanes<'a, T, F, K> {
    simd: pulp::x86::V3,
    legs: &'a [T],
    rule: &'a F,
    sink: &'a mut K,
}

#[cfg(target_arch = "x86_64")]
impl<T, F, K> pulp::WithSimd for InLanes<'_, T, F, K>
where
    T: Borrow<PosedLeg>,
    F: BeamPieces,
    K: LegSink,
{
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        // Filled with NaN rather than zeroed, so that it is set by 36 register stores rather
        // than a `memset` call (a constant of zero bytes becomes one): the kernel writes every
        // entry before the sink reads them.
        let mut entries = [[f64::NAN; 4]; 36];
        for (g, group) in self.legs.chunks(Lanes4::WIDTH).enumerate() {
            let first = g * Lanes4::WIDTH;
            // A lone leg, or a group padded with copies of its first leg (results unused).
            let lanes: [&PosedLeg; 4] =
                std::array::from_fn(|i| group.get(i).unwrap_or(&group[0]).borrow());
            let together = if group.len() > 1 {
                condense::<Lanes4>(self.simd, &lanes, self.rule, &mut entries)
            } else {
                Err(Fault::Lanes)
            };
            match together {
                Ok(()) => self.sink.lanes(first, group.len(), &entries),
                Err(_) => {
                    for (i, leg) in group.iter().enumerate() {
                        self.sink.leg(first + i, one_leg(leg.borrow(), self.rule));
                    }
                }
            }
        }
    }
}

/// The condensation of `L::WIDTH` legs, one per lane (both triangles of each `K_c`, into
/// `out`; on an error `out` holds nothing meaningful).
#[inline(always)]
fn condense<L: Lane>(
    t: L::Token,
    legs: &[&PosedLeg],
    rule: &impl BeamPieces,
    out: &mut LaneStiffnesses,
) -> std::result::Result<(), Fault> {
    // A hand-built leg may be empty (`platform()` needs an element): its validation error.
    if let Some(Err(e)) = legs
        .iter()
        .find(|l| l.elements.is_empty())
        .map(|l| l.validate())
    {
        return Err(Fault::Failed(e));
    }
    let count = legs[0].elements.len();
    if count == 0 || legs.iter().any(|leg| leg.elements.len() != count) {
        return Err(Fault::Lanes);
    }
    let p = platform_points(t, legs)?;
    // NaN, not zero, for the same reason as `InLanes`'s entries: no column past the `nq`
    // passive twists is read before `transmitted_wrenches` writes it.
    let mut passive = [[L::splat(t, f64::NAN); 6]; 6];
    let mut nq = 0;
    for (index, e) in legs[0].elements.iter().enumerate() {
        // Every passive joint of the first leg is checked against the other lanes, also past
        // the six that span `J_q`: `condense_columns` skips passive joints, so a lane with an
        // elastic joint or a beam there would be left out of its sum.
        if let Element::Joint(j) = e
            && j.stiffness.is_none()
        {
            let twist = joint_twists(t, legs, index, j, &p)?;
            if nq < 6 {
                passive[nq] = twist;
                nq += 1;
            }
        }
    }
    let rank = transmitted_wrenches(t, &mut passive, nq)?;
    let n = &passive[rank..];
    // The count `6 − rank` of `N`'s columns as a constant, so that the loops over them unroll.
    match 6 - rank {
        0 => condense_columns::<L, 0>(t, legs, n, &p, rule, out),
        1 => condense_columns::<L, 1>(t, legs, n, &p, rule, out),
        2 => condense_columns::<L, 2>(t, legs, n, &p, rule, out),
        3 => condense_columns::<L, 3>(t, legs, n, &p, rule, out),
        4 => condense_columns::<L, 4>(t, legs, n, &p, rule, out),
        5 => condense_columns::<L, 5>(t, legs, n, &p, rule, out),
        _ => condense_columns::<L, 6>(t, legs, n, &p, rule, out),
    }
}

/// Element `index` of `leg` if it is a joint.
#[inline(always)]
fn joint(leg: &PosedLeg, index: usize) -> Option<&Joint> {
    match &leg.elements[index] {
        Element::Joint(j) => Some(j),
        _ => None,
    }
}

/// The twists at the platform point `p` of the joints at element `index` of every leg, one
/// per lane (`[a × (p − q); a]` revolute, `[a; 0]` prismatic, as [`Joint::twist_at`], the
/// cross product with fused multiply-adds),
/// computed in the lanes from each joint's axis `a` and point `q`. `Fault::Lanes` unless every
/// leg has there a joint of `first`'s kind, passive or elastic as `first` is; an error if a
/// twist is not finite (as [`platform_points`]: a NaN passive twist would lose its pivot).
#[inline(always)]
fn joint_twists<L: Lane>(
    t: L::Token,
    legs: &[&PosedLeg],
    index: usize,
    first: &Joint,
    p: &[L; 3],
) -> std::result::Result<Vec6<L>, Fault> {
    let (kind, passive) = (first.kind, first.stiffness.is_none());
    let mut values = [[0.0; 6]; 4];
    for (v, leg) in values.iter_mut().zip(legs) {
        let j = joint(leg, index)
            .filter(|j| j.kind == kind && j.stiffness.is_none() == passive)
            .ok_or(Fault::Lanes)?;
        let (a, q) = (j.axis.as_ref(), &j.point);
        *v = [a.x, a.y, a.z, q.x, q.y, q.z];
    }
    let [ax, ay, az, qx, qy, qz] = transpose(t, &values);
    let zero = L::splat(t, 0.0);
    let twist = match kind {
        JointKind::Revolute => {
            let v = cross(&[ax, ay, az], &[p[0] - qx, p[1] - qy, p[2] - qz]);
            [v[0], v[1], v[2], ax, ay, az]
        }
        JointKind::Prismatic => [ax, ay, az, zero, zero, zero],
    };
    // `0·x` is 0 for a finite `x` and NaN otherwise, so the sum is 0 only if all are finite.
    let mut probe = zero;
    for x in twist {
        probe += x * zero;
    }
    if !L::all(probe.gt(L::splat(t, -1.0))) {
        return Err(non_finite_geometry());
    }
    Ok(twist)
}

/// The error of a leg whose geometry is not finite (a hand-built leg).
fn non_finite_geometry() -> Fault {
    Fault::Failed(Error::SingularSystem {
        method: Some(crate::method::Method::Vjm),
        detail: "non-finite leg geometry",
    })
}

/// Each leg's platform point `P` (the end of its last element), one per lane; an error if one
/// is not finite (a hand-built leg: a NaN passive twist would otherwise lose its pivot and
/// drop the rank). The test is the lanes' probe of [`joint_twists`], not one per number.
#[inline(always)]
fn platform_points<L: Lane>(t: L::Token, legs: &[&PosedLeg]) -> std::result::Result<[L; 3], Fault> {
    let mut values = [[0.0; 3]; 4];
    for (v, leg) in values.iter_mut().zip(legs) {
        *v = leg.platform().coords.into();
    }
    let p: [L; 3] = transpose(t, &values);
    let zero = L::splat(t, 0.0);
    let probe = p[0] * zero + p[1] * zero + p[2] * zero;
    if !L::all(probe.gt(L::splat(t, -1.0))) {
        return Err(non_finite_geometry());
    }
    Ok(p)
}

/// Entry `i` of four lanes' arrays as one lane value each.
#[inline(always)]
pub(super) fn transpose<L: Lane, const N: usize>(t: L::Token, values: &[[f64; N]; 4]) -> [L; N] {
    let mut out = [L::splat(t, 0.0); N];
    for (i, o) in out.iter_mut().enumerate() {
        *o = L::from_lanes(t, [values[0][i], values[1][i], values[2][i], values[3][i]]);
    }
    out
}

/// [`condense`] once `N` is known, with its `M` columns the first of `n`.
#[inline(always)]
fn condense_columns<L: Lane, const M: usize>(
    t: L::Token,
    legs: &[&PosedLeg],
    n: &[Vec6<L>],
    p: &[L; 3],
    rule: &impl BeamPieces,
    out: &mut LaneStiffnesses,
) -> std::result::Result<(), Fault> {
    let zero = L::splat(t, 0.0);
    let Some(n) = n.first_chunk::<M>() else {
        return Err(Fault::Lanes); // `n` has `M` columns: never
    };
    // Lower triangle of G.
    let mut g = [[zero; M]; M];
    for (index, e) in legs[0].elements.iter().enumerate() {
        match e {
            Element::Joint(j) if j.stiffness.is_some() => {
                // Each lane's elastic twist `s` and stiffness `k` (not required finite: an
                // infinitely stiff joint adds nothing).
                let s = joint_twists(t, legs, index, j, p)?;
                let mut ks = [[0.0]; 4];
                for (k, leg) in ks.iter_mut().zip(legs) {
                    *k = [joint(leg, index)
                        .and_then(|j| j.stiffness)
                        .ok_or(Fault::Lanes)?];
                }
                let [k] = transpose::<L, 1>(t, &ks);
                let mut ns = [zero; M];
                for (nsa, na) in ns.iter_mut().zip(n) {
                    *nsa = dot6(na, &s);
                }
                for a in 0..M {
                    let w = ns[a] / k;
                    for b in 0..=a {
                        g[a][b] = w.mul_add(ns[b], g[a][b]);
                    }
                }
            }
            Element::Joint(_) => {
                // Passive: already in `N`; the other lanes' kinds were checked there.
            }
            Element::Beam(_) => {
                let placed = place_beam(t, legs, index, p, rule)?;
                add_beam(&mut g, n, &placed);
            }
            Element::Rigid { .. } => {
                if legs
                    .iter()
                    .any(|leg| !matches!(leg.elements[index], Element::Rigid { .. }))
                {
                    return Err(Fault::Lanes);
                }
            }
        }
    }
    stiffness_from_restricted_compliance(t, n, &g, out)
}

/// `a · b` of two 6-vectors, accumulated in order by fused multiply-adds.
#[inline(always)]
pub(super) fn dot6<L: Lane>(a: &Vec6<L>, b: &Vec6<L>) -> L {
    let mut s = a[0] * b[0];
    for i in 1..6 {
        s = a[i].mul_add(b[i], s);
    }
    s
}

/// `a × b`, each entry `a_i b_j − a_j b_i` with one rounding fewer (`a_i b_j` fused).
#[inline(always)]
pub(super) fn cross<L: Lane>(a: &[L; 3], b: &[L; 3]) -> [L; 3] {
    [
        a[1].mul_sub(b[2], a[2] * b[1]),
        a[2].mul_sub(b[0], a[0] * b[2]),
        a[0].mul_sub(b[1], a[1] * b[0]),
    ]
}

#[cfg(all(test, target_arch = "x86_64"))]
#[path = "condense_tests.rs"]
mod tests;
