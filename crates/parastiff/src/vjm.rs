//! Virtual Joint Modelling (paper §IV, with the corrected eq. 13 of SPEC §3.1).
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

use crate::beam::TipCompliance;
use crate::error::{Error, Result};
use crate::leg::{Element, PosedLeg};
use crate::spatial::{rotate6, twist_transport};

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

/// Relative threshold below which a passive direction counts as lost (rank deficiency).
/// 1e-14, a few ulps: with 1e-10 a leg 1e-10 m from its fold (reachable with
/// `singularity_tolerance = 0`) lost a passive direction and returned a K 385 times off.
const RANK_TOLERANCE: f64 = 1e-14;
/// The relative rounding assumed in the restricted compliance `G = Nᵀ C N`: a sum of a few
/// dozen transported element compliances, `16ε`.
const RESTRICTED_ROUNDING: f64 = 16.0 * f64::EPSILON;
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
        let dr = crate::spatial::small_rotation(rel.matrix()) / (2.0 * FD_STEP);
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
/// `Nᵀ C N` is not positive definite (a leg rigid in a direction it must transmit).
pub fn eliminate_passive(
    compliance: &Matrix6<f64>,
    passive: &[Vector6<f64>],
) -> Result<Matrix6<f64>> {
    let (n, m) = transmitted_wrenches(passive);
    let mut g = Matrix6::zeros();
    for i in 0..m {
        let cn = compliance * n[i];
        for j in 0..m {
            g[(i, j)] = n[j].dot(&cn);
        }
    }
    stiffness_from_restricted_compliance(&n[..m], &g)
}

/// `K_c = N G⁻¹ Nᵀ` for the `m` orthonormal wrench directions `n` and `G = Nᵀ C N` (its
/// leading `m×m` block), as `Z Zᵀ` with `Z = N L⁻ᵀ`, `G = L Lᵀ` (Cholesky); only the lower
/// triangle of `K_c` is summed, then mirrored.
#[inline(always)]
fn stiffness_from_restricted_compliance<V: std::ops::Index<usize, Output = f64>>(
    n: &[V],
    g: &Matrix6<f64>,
) -> Result<Matrix6<f64>> {
    let m = n.len();
    let mut l = [[0.0f64; 6]; 6];
    for i in 0..m {
        for j in 0..=i {
            let (li, lj) = (l[i], l[j]);
            let dot: f64 = li[..j].iter().zip(&lj[..j]).map(|(a, b)| a * b).sum();
            let v = g[(i, j)] - dot;
            if i == j {
                if v.is_nan() || v <= 0.0 || v.is_infinite() {
                    return Err(Error::SingularSystem {
                        method: "vjm",
                        detail: "leg compliance is not positive definite on the transmitted wrenches",
                    });
                }
                l[i][i] = v.sqrt();
            } else {
                l[i][j] = v / l[j][j];
            }
        }
    }
    // A-posteriori check: the rounding of `G`'s entries (relative to `√(g_ii g_jj)`, the
    // scale Cholesky is invariant to) is amplified by the condition of the unit-diagonal
    // `Ĝ = D^{-1/2} G D^{-1/2}`, estimated by its smallest pivot `l_ii² / g_ii` (≥ λmin(Ĝ)).
    // Hostile parameters (k_a = 1e-39 N/m, G = 4 Pa for E = 7e10) made it ~1e14 and VJM
    // off by 1e-8…1e-3 without a word.
    let mut smallest_pivot = 1.0f64;
    for (i, li) in l.iter().enumerate().take(m) {
        smallest_pivot = smallest_pivot.min(li[i] * li[i] / g[(i, i)]);
    }
    let estimate = RESTRICTED_ROUNDING / smallest_pivot;
    if estimate > crate::verify::ACCURACY_BOUND {
        return Err(Error::IllConditioned {
            method: "vjm",
            estimate,
            bound: crate::verify::ACCURACY_BOUND,
        });
    }
    let mut z = [[0.0f64; 6]; 6];
    for i in 0..m {
        let inv = 1.0 / l[i][i];
        let mut v: [f64; 6] = std::array::from_fn(|r| n[i][r]);
        for (zk, lik) in z[..i].iter().zip(&l[i][..i]) {
            for r in 0..6 {
                v[r] -= zk[r] * lik;
            }
        }
        z[i] = v.map(|x| x * inv);
    }
    let mut k = [[0.0f64; 6]; 6];
    for zi in &z[..m] {
        for r in 0..6 {
            for c in 0..=r {
                k[r][c] += zi[r] * zi[c];
            }
        }
    }
    Ok(Matrix6::from_fn(
        |r, c| if c <= r { k[r][c] } else { k[c][r] },
    ))
}

/// An orthonormal basis `N` (first `m` entries) of the complement of the span of the
/// `passive` twists (at most 6 used), i.e. of the wrenches the passive joints transmit, by Householder QR with
/// column pivoting: a column whose remainder falls below `RANK_TOLERANCE` × the largest
/// column norm counts as dependent (rank-revealing). `N` is the trailing `6 − rank` columns
/// of the orthogonal factor `Q = H₀ H₁ ⋯`.
#[inline(always)]
fn transmitted_wrenches(passive: &[Vector6<f64>]) -> ([Vector6<f64>; 6], usize) {
    let count = passive.len().min(6);
    let mut cols = [[0.0f64; 6]; 6];
    for (c, p) in cols.iter_mut().zip(passive) {
        *c = std::array::from_fn(|i| p[i]);
    }
    // Full-length loops (rows above k masked or multiplied by zeros) so they unroll.
    let tail2 = |c: &[f64; 6], k: usize| {
        let mut s = 0.0;
        for (i, v) in c.iter().enumerate() {
            s += if i >= k { v * v } else { 0.0 };
        }
        s
    };
    let mut scale2 = 0.0f64;
    for c in &cols[..count] {
        scale2 = scale2.max(tail2(c, 0));
    }
    let tol2 = RANK_TOLERANCE * RANK_TOLERANCE * scale2;
    // Each reflector `v` with its factor `2/β` (`β = vᵀv`).
    let mut reflectors = [([0.0f64; 6], 0.0f64); 6];
    let mut rank = 0;
    for k in 0..count {
        // Plain loops (no iterator adaptors), so that all of it inlines into the dispatched
        // kernel.
        let (mut p, mut best2) = (k, -1.0);
        for (j, c) in cols.iter().enumerate().take(count).skip(k) {
            let t = tail2(c, k);
            if t > best2 {
                (p, best2) = (j, t);
            }
        }
        if best2 <= tol2 || best2 == 0.0 {
            break;
        }
        cols.swap(k, p);
        let norm = best2.sqrt();
        let mut v = cols[k];
        for vi in &mut v[..k] {
            *vi = 0.0;
        }
        v[k] -= if v[k] > 0.0 { -norm } else { norm };
        let tau = 2.0 / tail2(&v, k);
        for c in &mut cols[k + 1..count] {
            reflect(c, &v, tau);
        }
        reflectors[k] = (v, tau);
        rank += 1;
    }
    let mut n = [Vector6::zeros(); 6];
    for (i, q) in n.iter_mut().enumerate().take(6 - rank) {
        let mut e = [0.0f64; 6];
        e[rank + i] = 1.0;
        for (v, tau) in reflectors[..rank].iter().rev() {
            reflect(&mut e, v, *tau);
        }
        *q = Vector6::from(e);
    }
    (n, 6 - rank)
}

/// Applies the Householder reflector `I − τ v vᵀ` (`τ = 2 / vᵀv`) to `x` (`v` is zero above its
/// pivot row, so the full-length loops touch only the rows below it).
fn reflect(x: &mut [f64; 6], v: &[f64; 6], tau: f64) {
    let mut d = 0.0;
    for (a, b) in v.iter().zip(x.iter()) {
        d += a * b;
    }
    let d = tau * d;
    for (xi, vi) in x.iter_mut().zip(v) {
        *xi -= d * vi;
    }
}

/// A leg's VJM Cartesian stiffness `K_c` (6×6).
///
/// With [`Jacobians::Analytic`] this never forms `J_θ` or `K_θ`: it sums the transported
/// spring compliances `Σ J_k K_k⁻¹ J_kᵀ` directly, on the stack.
pub fn leg_stiffness(leg: &PosedLeg, jacobians: Jacobians) -> Result<Matrix6<f64>> {
    match jacobians {
        Jacobians::Analytic => condense_serial(leg, |b| Ok((b.beam.tip_compliance_terms(), 1))),
        Jacobians::FiniteDifference => VjmLeg::new(leg, jacobians).stiffness(leg),
    }
}

/// The stiffness of a serial leg, `K_c = N (Nᵀ C N)⁻¹ Nᵀ`, accumulating `G = Nᵀ C N` element
/// by element without forming the 6×6 compliance `C` at the platform point `P`.
///
/// `N` (6×m) spans the wrenches the passive joints transmit ([`eliminate_passive`]). An
/// elastic joint adds `(Nᵀs)(Nᵀs)ᵀ/k`. `beam(b)` gives a local cantilever compliance `c` and
/// a count `pieces`: the beam contributes `c` at each of the points
/// `start + (end − start)·k/pieces`, `k = 1…pieces`, i.e. `Yᵀ c Y` with `Y` the columns of
/// `N` moved to that point and rotated into the beam's frame,
///
/// ```text
/// y = [Rᵀf; Rᵀ(m + (P − start − k·h) × f)] = [f_l; u_l − k (h_l × f_l)],
/// f_l = Rᵀf,  u_l = Rᵀ(m + (P − start) × f),  h_l = Rᵀ(end − start)/pieces
/// ```
///
/// (a rotation preserves cross products), so each piece costs one cross product per column and
/// `c` is applied by its non-zero entries. Analytic VJM passes the cantilever tip compliance
/// once; MSA's chain condensation passes each element's `K₂₂⁻¹`.
///
/// The same code is compiled for baseline x86-64 and for x86-64-v3 (AVX2 + FMA), and the
/// CPU's features pick one at run time ([`pulp::Arch`]; the detection is cached).
pub(crate) fn condense_serial(
    leg: &PosedLeg,
    beam: impl Fn(&crate::beam::PosedBeam) -> Result<(TipCompliance, usize)>,
) -> Result<Matrix6<f64>> {
    pulp::Arch::new().dispatch(Condense { leg, beam: &beam })
}

/// [`condense_serial`]'s arguments, for [`pulp`]'s run-time dispatch.
struct Condense<'a, F> {
    leg: &'a PosedLeg,
    beam: &'a F,
}

impl<F: Fn(&crate::beam::PosedBeam) -> Result<(TipCompliance, usize)>> pulp::WithSimd
    for Condense<'_, F>
{
    type Output = Result<Matrix6<f64>>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        condense_serial_body(self.leg, self.beam)
    }
}

/// The body of [`condense_serial`], inlined into each of its compiled variants.
#[inline(always)]
fn condense_serial_body(
    leg: &PosedLeg,
    beam: &impl Fn(&crate::beam::PosedBeam) -> Result<(TipCompliance, usize)>,
) -> Result<Matrix6<f64>> {
    let p = leg.platform();
    let mut passive = [Vector6::zeros(); 6];
    let mut nq = 0;
    for j in leg.passive_joints().take(6) {
        passive[nq] = j.twist_at(&p);
        nq += 1;
    }
    let (n, m) = transmitted_wrenches(&passive[..nq]);
    let mut rows = [[0.0f64; 6]; 6];
    for (r, v) in rows.iter_mut().zip(&n) {
        r.copy_from_slice(v.as_slice());
    }
    let n = rows;
    // The count `m` as a constant, so that the loops over the columns of `N` unroll.
    match m {
        0 => condense_columns::<0>(leg, &n, beam),
        1 => condense_columns::<1>(leg, &n, beam),
        2 => condense_columns::<2>(leg, &n, beam),
        3 => condense_columns::<3>(leg, &n, beam),
        4 => condense_columns::<4>(leg, &n, beam),
        5 => condense_columns::<5>(leg, &n, beam),
        _ => condense_columns::<6>(leg, &n, beam),
    }
}

/// [`condense_serial`] once `N` is known, with its `M` columns the first of `n`.
#[inline(always)]
fn condense_columns<const M: usize>(
    leg: &PosedLeg,
    n: &[[f64; 6]; 6],
    beam: &impl Fn(&crate::beam::PosedBeam) -> Result<(TipCompliance, usize)>,
) -> Result<Matrix6<f64>> {
    let p = leg.platform();
    let m = M;
    // Lower triangle of G; mirrored at the end.
    let mut g = [[0.0f64; 6]; 6];
    for e in &leg.elements {
        match e {
            Element::Joint(j) => {
                if let Some(k) = j.stiffness {
                    let s = j.twist_at(&p);
                    let ns: [f64; 6] = std::array::from_fn(|a| dot6(&n[a], s.as_slice()));
                    for a in 0..m {
                        let w = ns[a] / k;
                        for b in 0..=a {
                            g[a][b] += w * ns[b];
                        }
                    }
                }
            }
            Element::Beam(b) => {
                let (c, pieces) = beam(b)?;
                // `Beam`'s fields are public, so `Beam::new`'s checks may have been bypassed:
                // a compliance that is not positive definite is refused here, for every caller.
                if !c.is_positive_definite() {
                    return Err(Error::SingularSystem {
                        method: "vjm",
                        detail: "beam element block K22 is not positive definite",
                    });
                }
                add_beam(&mut g, &n[..m], b, &c, pieces, &p.coords);
            }
            Element::Rigid { .. } => {}
        }
    }
    let g = Matrix6::from_fn(|i, j| if j <= i { g[i][j] } else { g[j][i] });
    stiffness_from_restricted_compliance(&n[..m], &g)
}

/// `G += Σ_k Y_kᵀ c Y_k` over the `pieces` points of beam `b` (lower triangle; see
/// [`condense_serial`]).
#[inline(always)]
fn add_beam(
    g: &mut [[f64; 6]; 6],
    n: &[[f64; 6]],
    b: &crate::beam::PosedBeam,
    c: &TipCompliance,
    pieces: usize,
    p: &nalgebra::Vector3<f64>,
) {
    let r = b.rotation.matrix();
    // Rᵀx: the dot products of x with the columns of R.
    let rt = |x: [f64; 3]| -> [f64; 3] {
        std::array::from_fn(|k| r[(0, k)] * x[0] + r[(1, k)] * x[1] + r[(2, k)] * x[2])
    };
    let arm = [p.x - b.start.x, p.y - b.start.y, p.z - b.start.z];
    let inv = 1.0 / pieces as f64;
    let h = rt([
        (b.end.x - b.start.x) * inv,
        (b.end.y - b.start.y) * inv,
        (b.end.z - b.start.z) * inv,
    ]);
    let mut f = [[0.0f64; 3]; 6];
    let mut u = [[0.0f64; 3]; 6];
    let mut d = [[0.0f64; 3]; 6];
    for (a, na) in n.iter().enumerate() {
        let fa = [na[0], na[1], na[2]];
        let am = cross(&arm, &fa);
        f[a] = rt(fa);
        u[a] = rt([na[3] + am[0], na[4] + am[1], na[5] + am[2]]);
        d[a] = cross(&h, &f[a]);
    }
    let m = n.len();
    let mut y = [[0.0f64; 6]; 6];
    let mut cy = [[0.0f64; 6]; 6];
    for k in 1..=pieces {
        let kf = k as f64;
        for a in 0..m {
            let (fa, ua, da) = (f[a], u[a], d[a]);
            y[a] = [
                fa[0],
                fa[1],
                fa[2],
                ua[0] - kf * da[0],
                ua[1] - kf * da[1],
                ua[2] - kf * da[2],
            ];
            cy[a] = c.apply(&y[a]);
            for bb in 0..=a {
                g[a][bb] += dot6(&y[bb], &cy[a]);
            }
        }
    }
}

/// `a · b` of two 6-vectors.
fn dot6(a: &[f64; 6], b: &[f64]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5]
}

/// `a × b`.
fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The mechanism's VJM Cartesian stiffness `K = Σ K_c` (6×6) from its posed legs.
pub fn stiffness(legs: &[PosedLeg], jacobians: Jacobians) -> Result<Matrix6<f64>> {
    let mut k = Matrix6::zeros();
    for leg in legs {
        k += leg_stiffness(leg, jacobians)?;
    }
    Ok(k)
}

/// Finite-difference VJM `K` with its a-posteriori error estimate: its distance (largest
/// entry) to the analytic VJM of the same legs, which costs a fraction of the differences.
pub fn finite_difference_stiffness_estimated(legs: &[PosedLeg]) -> Result<(Matrix6<f64>, f64)> {
    let k = stiffness(legs, Jacobians::FiniteDifference)?;
    let reference = stiffness(legs, Jacobians::Analytic)?;
    Ok((k, (k - reference).amax()))
}
