//! Virtual Joint Modelling (paper §IV, with the corrected eq. 13 of `docs/paper.md`, section 1).
//!
//! Each leg is a rigid chain with virtual springs: a 1-DOF spring in every elastic joint and a
//! 6-DOF spring at the distal end of every beam, whose stiffness is the cantilever `K₂₂` in the
//! beam's local frame. With `J_θ` (6×n_θ) and `J_q` (6×n_q) the platform twists of unit virtual
//! and passive motions, at the platform point, global frame:
//!
//! ```text
//! K⁰  = (J_θ K_θ⁻¹ J_θᵀ)⁻¹                                  (eq. 11)
//! K_c = K⁰ − K⁰ J_q (J_qᵀ K⁰ J_q)⁻¹ J_qᵀ K⁰                  (eq. 12–13, corrected)
//! K   = Σ_legs K_c                                          (eq. 14)
//! ```
//!
//! The passive elimination is computed in the equivalent form `K_c = N (Nᵀ C N)⁻¹ Nᵀ`, with
//! `C = J_θ K_θ⁻¹ J_θᵀ` and `N` an orthonormal basis of the wrenches the passive joints
//! transmit (`J_qᵀ N = 0`), found by column-pivoted Householder QR of `J_q`: rank-revealing, so
//! it stays finite and correct when `J_q` loses rank near a folded leg ([`eliminate_passive`]).
//! Only posed legs are seen here.

use nalgebra::{DMatrix, Matrix6, Matrix6xX, Vector6};

use crate::error::Result;
use crate::numeric::spatial::{rotate6, twist_transport};
use crate::stiffness::condensation::{
    BeamPieces, condense_legs, condense_legs_verified, condense_serial, condense_sets, passive,
};
use crate::structure::leg::{Element, PosedLeg};

/// How VJM obtains its Jacobians.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Jacobians {
    /// Closed-form twists from the posed geometry (the default; exact).
    #[default]
    Analytic,
    /// Central finite differences of the leg's forward kinematics with virtual joints
    /// (paper eq. 9), the paper's own way; step `h = 1e-6`. For verification.
    FiniteDifference,
}

/// Step of the central finite differences, m or rad.
const FD_STEP: f64 = 1e-6;

/// The matrices of one leg's VJM model, sized from the posed leg (13, 6×13, 6×3 for a
/// Tripteron leg).
#[derive(Debug, Clone, PartialEq)]
pub struct VjmLeg {
    /// `K_θ` (n_θ×n_θ): block-diagonal virtual-spring stiffness (`k_a`, then `K₂₂` per beam).
    pub k_theta: DMatrix<f64>,
    /// `J_θ` (6×n_θ): platform twists of unit virtual-joint motions.
    pub j_theta: Matrix6xX<f64>,
    /// `J_q` (6×n_q): platform twists of unit passive-joint motions.
    pub j_q: Matrix6xX<f64>,
}

impl VjmLeg {
    /// Builds the leg's `K_θ`, `J_θ` and `J_q` with the chosen Jacobians.
    pub fn new(leg: &PosedLeg, jacobians: Jacobians) -> Self {
        let (j_theta, j_q) = match jacobians {
            Jacobians::Analytic => analytic_jacobians(leg),
            Jacobians::FiniteDifference => finite_difference_jacobians(leg),
        };
        VjmLeg {
            k_theta: spring_stiffness(leg),
            j_theta,
            j_q,
        }
    }

    /// `J_θ K_θ⁻¹ J_θᵀ` (6×6), with `K_θ⁻¹` taken block by block in closed form.
    pub fn compliance(&self, leg: &PosedLeg) -> Matrix6<f64> {
        let mut c = Matrix6::zeros();
        let mut col = 0;
        for e in &leg.elements {
            match e {
                Element::Joint(j) => {
                    if let Some(k) = j.stiffness {
                        let s = self.j_theta.column(col);
                        c += s * s.transpose() / k;
                        col += 1;
                    }
                }
                Element::Beam(b) => {
                    let jb = self.j_theta.fixed_columns::<6>(col);
                    c += jb * b.beam.tip_compliance() * jb.transpose();
                    col += 6;
                }
                Element::Rigid { .. } => {}
            }
        }
        c
    }

    /// The leg's Cartesian stiffness `K_c` (6×6, rank `6 − rank J_q`).
    pub fn stiffness(&self, leg: &PosedLeg) -> Result<Matrix6<f64>> {
        let passive: Vec<Vector6<f64>> = self.j_q.column_iter().map(|c| c.into_owned()).collect();
        eliminate_passive(&self.compliance(leg), &passive)
    }
}

/// `K_θ`: block-diagonal spring stiffness, in the order of the virtual coordinates.
fn spring_stiffness(leg: &PosedLeg) -> DMatrix<f64> {
    let n = leg.virtual_dof();
    let mut k = DMatrix::zeros(n, n);
    let mut i = 0;
    for e in &leg.elements {
        match e {
            Element::Joint(j) => {
                if let Some(s) = j.stiffness {
                    k[(i, i)] = s;
                    i += 1;
                }
            }
            Element::Beam(b) => {
                k.view_mut((i, i), (6, 6))
                    .copy_from(&b.beam.local_blocks()[1][1]);
                i += 6;
            }
            Element::Rigid { .. } => {}
        }
    }
    k
}

/// Closed-form `J_θ`, `J_q`: joint twists at the platform point; for a beam's end spring,
/// `D(P − E) blockdiag(R, R)` (local unit twists at the beam end `E`, moved to `P`).
fn analytic_jacobians(leg: &PosedLeg) -> (Matrix6xX<f64>, Matrix6xX<f64>) {
    let p = leg.platform();
    let mut j_theta = Matrix6xX::zeros(leg.virtual_dof());
    let mut j_q = Matrix6xX::zeros(leg.passive_dof());
    let (mut it, mut iq) = (0, 0);
    for e in &leg.elements {
        match e {
            Element::Joint(j) if j.stiffness.is_some() => {
                j_theta.set_column(it, &j.twist_at(&p));
                it += 1;
            }
            Element::Joint(j) => {
                j_q.set_column(iq, &j.twist_at(&p));
                iq += 1;
            }
            Element::Beam(b) => {
                let block = twist_transport(&(p - b.end)) * rotate6(&b.rotation);
                j_theta.fixed_columns_mut::<6>(it).copy_from(&block);
                it += 6;
            }
            Element::Rigid { .. } => {}
        }
    }
    (j_theta, j_q)
}

/// Central finite differences of [`PosedLeg::displaced_platform`] (eq. 9) for each coordinate.
fn finite_difference_jacobians(leg: &PosedLeg) -> (Matrix6xX<f64>, Matrix6xX<f64>) {
    let (nt, nq) = (leg.virtual_dof(), leg.passive_dof());
    let column = |theta_index: Option<usize>, q_index: Option<usize>| {
        let shifted = |h: f64| {
            let mut theta = vec![0.0; nt];
            let mut q = vec![0.0; nq];
            if let Some(i) = theta_index {
                theta[i] = h;
            }
            if let Some(i) = q_index {
                q[i] = h;
            }
            leg.displaced_platform(&theta, &q)
        };
        let (plus, minus) = (shifted(FD_STEP), shifted(-FD_STEP));
        let dp = (plus.translation.vector - minus.translation.vector) / (2.0 * FD_STEP);
        let rel =
            plus.rotation.to_rotation_matrix() * minus.rotation.to_rotation_matrix().inverse();
        let dr = crate::numeric::spatial::small_rotation(rel.matrix()) / (2.0 * FD_STEP);
        Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    };
    let j_theta = Matrix6xX::from_fn(nt, |r, c| column(Some(c), None)[r]);
    let j_q = Matrix6xX::from_fn(nq, |r, c| column(None, Some(c))[r]);
    (j_theta, j_q)
}

/// `K_c = K⁰ − K⁰ J_q (J_qᵀ K⁰ J_q)⁻¹ J_qᵀ K⁰` with `K⁰ = compliance⁻¹` (eq. 12–13 corrected),
/// computed as `K_c = N (Nᵀ C N)⁻¹ Nᵀ`.
///
/// `compliance` is `C = J_θ K_θ⁻¹ J_θᵀ` (6×6) and `passive` the columns of `J_q`. `N` is an
/// orthonormal basis of the wrenches the passive joints transmit (`J_qᵀ N = 0`); both forms
/// are the unique symmetric matrix that vanishes on `range J_q` and inverts `C` on
/// `range N`. This form needs no 6×6 inverse, only the small `Nᵀ C N` (3×3 for a Tripteron
/// leg), and `N` comes from a column-pivoted Householder QR of `J_q`: rank-revealing, so it stays
/// finite and correct when `J_q` loses rank near a folded leg. Allocation-free. Errors if
/// an entry is not finite, or if `Nᵀ C N` is not positive definite (a leg rigid in a
/// direction it must transmit).
pub fn eliminate_passive(
    compliance: &Matrix6<f64>,
    passive: &[Vector6<f64>],
) -> Result<Matrix6<f64>> {
    // Compiled for x86-64-v3 too, picked at run time: the width-1 kernel's `f64::mul_add`
    // is then one `vfmadd`, not a call to libm's `fma` (the same correctly rounded result).
    pulp::Arch::new().dispatch(Eliminate {
        compliance,
        passive,
    })
}

/// [`eliminate_passive`]'s arguments, for [`pulp`]'s run-time dispatch.
struct Eliminate<'a> {
    compliance: &'a Matrix6<f64>,
    passive: &'a [Vector6<f64>],
}

impl pulp::WithSimd for Eliminate<'_> {
    type Output = Result<Matrix6<f64>>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        eliminate(self.compliance, self.passive)
    }
}

/// [`eliminate_passive`] itself, inlined into each dispatched variant.
#[inline(always)]
fn eliminate(compliance: &Matrix6<f64>, passive: &[Vector6<f64>]) -> Result<Matrix6<f64>> {
    if !(compliance.iter().chain(passive.iter().flatten())).all(|v| v.is_finite()) {
        return Err(crate::error::Error::SingularSystem {
            method: Some(crate::method::Method::Vjm),
            detail: "non-finite compliance or passive twist",
        });
    }
    let mut twists = [[0.0f64; 6]; 6];
    for (t, p) in twists.iter_mut().zip(passive) {
        *t = (*p).into();
    }
    let rank = passive::transmitted_wrenches((), &mut twists, passive.len())
        .map_err(passive::Fault::into_error)?;
    let n = &twists[rank..];
    let mut k = [[0.0; 4]; 36];
    match 6 - rank {
        0 => restricted::<0>(compliance, n, &mut k),
        1 => restricted::<1>(compliance, n, &mut k),
        2 => restricted::<2>(compliance, n, &mut k),
        3 => restricted::<3>(compliance, n, &mut k),
        4 => restricted::<4>(compliance, n, &mut k),
        5 => restricted::<5>(compliance, n, &mut k),
        _ => restricted::<6>(compliance, n, &mut k),
    }
    .map_err(passive::Fault::into_error)?;
    Ok(Matrix6::from_fn(|r, c| k[6 * r + c][0]))
}

/// [`eliminate_passive`] once the count `M` of transmitted wrenches (the first of `n`) is known.
#[inline(always)]
fn restricted<const M: usize>(
    compliance: &Matrix6<f64>,
    n: &[[f64; 6]],
    out: &mut [[f64; 4]; 36],
) -> std::result::Result<(), passive::Fault> {
    let Some(n) = n.first_chunk::<M>() else {
        return Err(passive::Fault::Lanes); // `n` has `M` columns: never
    };
    let mut g = [[0.0f64; M]; M];
    for i in 0..M {
        let cn = compliance * Vector6::from(n[i]);
        for j in 0..=i {
            g[i][j] = Vector6::from(n[j]).dot(&cn);
        }
    }
    passive::stiffness_from_restricted_compliance((), n, &g, out)
}

/// A leg's VJM Cartesian stiffness `K_c` (6×6).
///
/// With [`Jacobians::Analytic`] this never forms `J_θ` or `K_θ`: it sums the transported
/// spring compliances `Σ J_k K_k⁻¹ J_kᵀ` directly, on the stack.
pub fn leg_stiffness(leg: &PosedLeg, jacobians: Jacobians) -> Result<Matrix6<f64>> {
    match jacobians {
        Jacobians::Analytic => condense_serial(leg, WholeBeam),
        Jacobians::FiniteDifference => VjmLeg::new(leg, jacobians).stiffness(leg),
    }
}

/// VJM's beam spring: one piece, the cantilever tip compliance of the whole beam at its end
/// (whatever the number of elements MSA would split it into).
#[derive(Clone, Copy)]
struct WholeBeam;

impl BeamPieces for WholeBeam {
    fn pieces(&self, _elements: usize) -> usize {
        1
    }

    /// A leg past its a-priori estimate is kept if its MSA by dense LU agrees
    /// ([`crate::stiffness::msa::confirm`]).
    fn confirm(&self, leg: &PosedLeg, k: Matrix6<f64>, estimate: f64) -> Result<Matrix6<f64>> {
        crate::stiffness::msa::confirm::confirmed(leg, k, estimate)
    }
}

/// The mechanism's VJM Cartesian stiffness `K = Σ K_c` (6×6) from its posed legs.
pub fn stiffness(legs: &[PosedLeg], jacobians: Jacobians) -> Result<Matrix6<f64>> {
    if jacobians == Jacobians::Analytic {
        return condense_legs(legs, WholeBeam);
    }
    let mut k = Matrix6::zeros();
    for leg in legs {
        k += leg_stiffness(leg, jacobians)?;
    }
    Ok(k)
}

/// [`stiffness`] with analytic Jacobians, verified as [`Method::Vjm`]'s result
/// ([`crate::stiffness::verify::stiffness_in_place`]): the same result and error as verifying it
/// after.
pub(crate) fn verified_stiffness(legs: &[PosedLeg]) -> Result<Matrix6<f64>> {
    condense_legs_verified(legs, WholeBeam, crate::method::Method::Vjm)
}

/// Analytic VJM `K = Σ K_c` of each leg set into `out[j]` (sets that are `None` are left as
/// they are), the legs of all the sets condensed together ([`condense_sets`]): the same bits
/// and errors as [`stiffness`] of each set alone.
pub(crate) fn stiffness_of_sets(sets: &[Option<&[PosedLeg]>], out: &mut [Result<Matrix6<f64>>]) {
    condense_sets(sets, WholeBeam, |_| Ok(()), |e| e, out);
}

/// Finite-difference VJM `K` with its a-posteriori error estimate: its distance (largest
/// entry) to the analytic VJM of the same legs, which costs a fraction of the differences.
pub fn finite_difference_stiffness_estimated(legs: &[PosedLeg]) -> Result<(Matrix6<f64>, f64)> {
    let k = stiffness(legs, Jacobians::FiniteDifference)?;
    let reference = stiffness(legs, Jacobians::Analytic)?;
    Ok((k, (k - reference).amax()))
}
