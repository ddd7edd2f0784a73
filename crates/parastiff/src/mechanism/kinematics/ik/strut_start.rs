//! A closed-form starting point for strut legs (U‑P‑S, the Gough–Stewart platform's): two
//! revolutes about distinct coordinate axes `a`, `b` of their current frames (a universal
//! joint), then links, pure translations and one prismatic joint all along the third axis
//! `c` (the strut), then three revolutes about distinct coordinate axes `i, j, k` with
//! nothing after them (a spherical joint at the attachment point). Pure translations before
//! the first joint move the universal joint's centre.
//!
//! In the base frame, with `p` the attachment point relative to the universal joint's
//! centre, `ℓ = |p|` and `s` the sign of the seed's strut length `L₀ + σ_p q_p`:
//!
//! ```text
//! q_p = σ_p (s ℓ − L₀),     Rot(e_a, θ₁) Rot(e_b, θ₂) e_c = u = s p / ℓ:
//! sin θ₂ = ε_bc u_a,  cos θ₂ = κ √(u_b² + u_c²),   θ₁ = atan2(κ ε_ac u_b, κ u_c)
//! ```
//!
//! (`ε_xy = e_x × e_y · e_z` for the third axis `z`, `κ` the sign of the seed's `cos θ₂`),
//! and the spherical joint's rotation `R_S = R_Uᵀ R_goal = Rot(e_i, α) Rot(e_j, β) Rot(e_k, γ)`
//! (Tait–Bryan, `ε = ±1` as `(i, j, k)` is cyclic or not, `μ` the sign of the seed's `cos β`):
//!
//! ```text
//! sin β = ε R_ik,  cos β = μ √(R_ii² + R_ij²),  α = atan2(−ε μ R_jk, μ R_kk),  γ = atan2(−ε μ R_ij, μ R_ii)
//! ```
//!
//! Joint values are `σ θ` for axis signs `σ`, each angle taken within `π` of the seed's. As
//! for [`planar_start`](super::planar_start), the start is only a guess that the corrector
//! must close.

use std::f64::consts::TAU;

use nalgebra::{Isometry3, Matrix3, Vector3};

use crate::mechanism::kinematics::leg_model::{ChainItem, LegModel};
use crate::structure::leg::JointKind;

/// A recognised strut leg (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct StrutStart {
    /// The universal joint's frame (base, translated), inverted.
    centre_inverse: Isometry3<f64>,
    /// Its rotation (the base's).
    base_rotation: Matrix3<f64>,
    /// Universal axes `a`, `b`, strut axis `c`, with the signs of the two revolutes.
    u: [(usize, f64); 2],
    c: usize,
    /// Strut length at `q_p = 0` and the prismatic joint's sign.
    length: f64,
    prismatic_sign: f64,
    /// Spherical axes `i, j, k` with their signs.
    s: [(usize, f64); 3],
    /// The seed and its branch signs `s`, `κ`, `μ`.
    seed: [f64; 6],
    signs: [f64; 3],
}

/// A unit vector along a coordinate axis: its index and sign.
fn coordinate_axis(a: &Vector3<f64>) -> Option<(usize, f64)> {
    (0..3).find_map(|k| {
        let others = (0..3).filter(|&m| m != k).all(|m| a[m] == 0.0);
        (others && a[k].abs() == 1.0).then_some((k, a[k]))
    })
}

/// `+1` when `(x, y, third)` is a cyclic order of the axes, else `−1`.
fn parity(x: usize, y: usize) -> f64 {
    if y == (x + 1) % 3 { 1.0 } else { -1.0 }
}

/// `±1` as the sign of `x` (`+1` for zero).
fn sign(x: f64) -> f64 {
    if x < 0.0 { -1.0 } else { 1.0 }
}

/// `x + 2πn` within `π` of `near`.
#[inline]
fn near(x: f64, near: f64) -> f64 {
    x + TAU * super::start::whole_turns((near - x) / TAU)
}

/// `Rot(e_k, θ)` from `cos θ` and `sin θ`.
fn turn(k: usize, cos: f64, sin: f64) -> Matrix3<f64> {
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let mut r = Matrix3::identity();
    r[(i, i)] = cos;
    r[(j, j)] = cos;
    r[(j, i)] = sin;
    r[(i, j)] = -sin;
    r
}

/// A pure translation of the chain (a link or a rigid offset without rotation).
fn translation(item: &ChainItem) -> Option<Vector3<f64>> {
    match item {
        ChainItem::Link { to, .. } => Some(*to),
        ChainItem::Rigid(g) if g.rotation == Default::default() => Some(g.translation.vector),
        _ => None,
    }
}

/// The revolute joint of `item` about a coordinate axis.
fn revolute(item: Option<&ChainItem>) -> Option<(usize, f64)> {
    match item? {
        ChainItem::Joint(j) if j.kind == JointKind::Revolute => coordinate_axis(&j.axis),
        _ => None,
    }
}

impl StrutStart {
    /// The strut form of `leg`, if it has one.
    pub fn recognise(leg: &LegModel) -> Option<Self> {
        let mut items = leg.chain.iter().peekable();
        let mut pre = Vector3::zeros();
        while let Some(t) = items.peek().and_then(|i| translation(i)) {
            pre += t;
            items.next();
        }
        let u = [revolute(items.next())?, revolute(items.next())?];
        let (a, b) = (u[0].0, u[1].0);
        if a == b {
            return None;
        }
        let c = 3 - a - b;
        let (mut length, mut prismatic_sign) = (0.0, None);
        while let Some(item) = items.peek() {
            match item {
                ChainItem::Joint(j) if j.kind == JointKind::Prismatic => {
                    let (axis, sign) = coordinate_axis(&j.axis)?;
                    if axis != c || prismatic_sign.replace(sign).is_some() {
                        return None;
                    }
                }
                ChainItem::Joint(_) => break,
                other => {
                    let t = translation(other)?;
                    if (0..3).any(|m| m != c && t[m] != 0.0) {
                        return None;
                    }
                    length += t[c];
                }
            }
            items.next();
        }
        let s = [
            revolute(items.next())?,
            revolute(items.next())?,
            revolute(items.next())?,
        ];
        let distinct = s[0].0 != s[1].0 && s[1].0 != s[2].0 && s[0].0 != s[2].0;
        if items.next().is_some() || !distinct || leg.seed.len() != 6 {
            return None;
        }
        let prismatic_sign = prismatic_sign?;
        let seed: [f64; 6] = leg.seed.as_slice().try_into().ok()?;
        let strut = length + prismatic_sign * seed[2];
        let theta2 = u[1].1 * seed[1];
        let beta = s[1].1 * seed[4];
        if strut == 0.0 {
            return None;
        }
        Some(StrutStart {
            centre_inverse: (leg.base * Isometry3::translation(pre.x, pre.y, pre.z)).inverse(),
            base_rotation: *leg.base.rotation.to_rotation_matrix().matrix(),
            u,
            c,
            length,
            prismatic_sign,
            s,
            seed,
            signs: [sign(strut), sign(theta2.cos()), sign(beta.cos())],
        })
    }

    /// The joint values closing the leg at end frame `goal` (world) on the seed's branches,
    /// or `None` when the attachment point is at the universal joint's centre.
    pub fn guess<const N: usize>(&self, goal: &Isometry3<f64>) -> Option<[f64; N]> {
        let [(a, sa), (b, sb)] = self.u;
        let c = self.c;
        let [strut, kappa, mu] = self.signs;
        let p = self.centre_inverse * nalgebra::Point3::from(goal.translation.vector);
        let l = p.coords.norm();
        let u = p.coords * (strut / l);
        // cos θ₂ and sin θ₂, cos θ₁ and sin θ₁ straight from u (no sin/cos of the angles).
        let across = (u[b] * u[b] + u[c] * u[c]).sqrt();
        let (sin2, cos2) = (parity(b, c) * u[a], kappa * across);
        let (sin1, cos1) = (kappa * parity(a, c) * u[b] / across, kappa * u[c] / across);
        let theta2 = sin2.atan2(cos2);
        let theta1 = sin1.atan2(cos1);
        let r_u = self.base_rotation * turn(a, cos1, sin1) * turn(b, cos2, sin2);
        let r = r_u.transpose() * goal.rotation.to_rotation_matrix().matrix();
        let [(i, si), (j, sj), (k, sk)] = self.s;
        let e = parity(i, j);
        let beta =
            (e * r[(i, k)]).atan2(mu * (r[(i, i)] * r[(i, i)] + r[(i, j)] * r[(i, j)]).sqrt());
        let alpha = (-e * mu * r[(j, k)]).atan2(mu * r[(k, k)]);
        let gamma = (-e * mu * r[(i, j)]).atan2(mu * r[(i, i)]);
        let values = [
            sa * theta1,
            sb * theta2,
            self.prismatic_sign * (strut * l - self.length),
            si * alpha,
            sj * beta,
            sk * gamma,
        ];
        let mut q = [0.0; N];
        for (index, value) in values.into_iter().enumerate() {
            q[index] = if index == 2 {
                value
            } else {
                near(value, self.seed[index])
            };
        }
        q.iter().all(|v| v.is_finite()).then_some(q)
    }
}
