//! A closed-form starting point for planar legs: three revolute joints about one coordinate
//! axis `k` of their current frames and at most one prismatic joint along it (the
//! Tripteron's P‑R‑R‑R, a 3‑RRR leg), with any links and pure-translation rigid offsets.
//!
//! Rotations about `k` keep `k` and the plane `⊥ k`, and a translation along `k` commutes
//! with them, so in the leg's base frame the end frame `base⁻¹·G` of such a leg is
//!
//! ```text
//! t_k = c + σ_p q_p,     rotation about k by φ = θ₁ + θ₂ + θ₃   (θᵢ = σᵢ qᵢ, σ the axis signs)
//! P   = d₀ + R(θ₁) d₁ + R(θ₁+θ₂) d₂ + R(φ) d₃                    (in-plane position)
//! ```
//!
//! with `dᵢ` the in-plane sums of the fixed translations between the revolutes and `c` the
//! sum of their `k` components. With the wrist `W = P − d₀ − R(φ) d₃ = R(θ₁)(d₁ + R(θ₂) d₂)`:
//! `cos β = (|W|² − |d₁|² − |d₂|²) / (2|d₁||d₂|)` for `β = θ₂ + ∠d₂ − ∠d₁`, `β` of the sign
//! the seed has (its elbow: the seed's branch), then `θ₁ = ∠W − ∠(d₁ + R(θ₂) d₂)` and
//! `θ₃ = φ − θ₁ − θ₂`; each angle is taken within `π` of the seed's.
//!
//! The start is only a guess: the IK's corrector must close it within the tolerance, or the
//! leg is solved by the continuation from the seed as any other leg.

use std::f64::consts::TAU;

use nalgebra::{Isometry3, Vector2, Vector3};

use crate::mechanism::kinematics::leg_model::{ChainItem, LegModel};
use crate::structure::leg::JointKind;

/// A recognised planar leg (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PlanarStart {
    /// The leg's base frame, inverted (world → base).
    base_inverse: Isometry3<f64>,
    /// The normal axis `k` and the in-plane axes `(i, j)` (cyclic: `e_i × e_j = e_k`).
    axes: [usize; 3],
    /// In-plane fixed translations `d₀ … d₃`.
    d: [Vector2<f64>; 4],
    /// `|d₁|`, `|d₂|` and `∠d₂ − ∠d₁` (pose-independent).
    lengths: [f64; 2],
    offset: f64,
    /// Sum of the fixed translations along `k`.
    c: f64,
    /// Chain indices and axis signs of the three revolutes.
    revolute: [(usize, f64); 3],
    /// Chain index and axis sign of the prismatic joint, if any.
    prismatic: Option<(usize, f64)>,
    /// The seed's joint values and the sign of its `sin β` (its elbow).
    seed: [f64; 4],
    elbow: f64,
}

/// A unit vector along a coordinate axis: its index and sign.
fn coordinate_axis(a: &Vector3<f64>) -> Option<(usize, f64)> {
    (0..3).find_map(|k| {
        let others = (0..3).filter(|&m| m != k).all(|m| a[m] == 0.0);
        (others && a[k].abs() == 1.0).then_some((k, a[k]))
    })
}

/// `v` turned by `θ` in the plane.
fn turned(v: &Vector2<f64>, theta: f64) -> Vector2<f64> {
    let (s, c) = theta.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// The angle of `v` in the plane.
fn angle(v: &Vector2<f64>) -> f64 {
    v.y.atan2(v.x)
}

/// `x + 2πn` within `π` of `near`.
#[inline]
fn near(x: f64, near: f64) -> f64 {
    x + TAU * super::start::whole_turns((near - x) / TAU)
}

impl PlanarStart {
    /// The planar form of `leg`, if it has one (four or fewer joints: see the module
    /// documentation).
    pub fn recognise(leg: &LegModel) -> Option<Self> {
        let mut axes = None;
        let mut d = [Vector2::zeros(); 4];
        let mut c = 0.0;
        let mut revolute = Vec::with_capacity(3);
        let mut prismatic = None;
        let mut index = 0;
        let mut translate = |v: &Vector3<f64>, axes: [usize; 3], slot: usize, c: &mut f64| {
            d[slot] += Vector2::new(v[axes[1]], v[axes[2]]);
            *c += v[axes[0]];
        };
        // Translations before the first joint are recorded once the plane is known.
        let mut pending = Vector3::zeros();
        for item in &leg.chain {
            let offset = match item {
                ChainItem::Joint(j) => {
                    let (k, sign) = coordinate_axis(&j.axis)?;
                    let plane = *axes.get_or_insert([k, (k + 1) % 3, (k + 2) % 3]);
                    if plane[0] != k {
                        return None;
                    }
                    match j.kind {
                        JointKind::Revolute if revolute.len() < 3 => revolute.push((index, sign)),
                        JointKind::Prismatic if prismatic.is_none() => {
                            prismatic = Some((index, sign))
                        }
                        _ => return None,
                    }
                    index += 1;
                    continue;
                }
                ChainItem::Link { to, .. } => *to,
                ChainItem::Rigid(g) if g.rotation == Default::default() => g.translation.vector,
                ChainItem::Rigid(_) => return None,
            };
            match axes {
                Some(plane) => translate(&offset, plane, revolute.len(), &mut c),
                None => pending += offset,
            }
        }
        let plane = axes?;
        translate(&pending, plane, 0, &mut c);
        let revolute: [(usize, f64); 3] = revolute.try_into().ok()?;
        if d[1].norm() == 0.0 || d[2].norm() == 0.0 || leg.seed.len() != index {
            return None;
        }
        let mut seed = [0.0; 4];
        seed[..index].copy_from_slice(&leg.seed);
        let mut start = PlanarStart {
            base_inverse: leg.base.inverse(),
            axes: plane,
            lengths: [d[1].norm(), d[2].norm()],
            offset: angle(&d[2]) - angle(&d[1]),
            d,
            c,
            revolute,
            prismatic,
            seed,
            elbow: 1.0,
        };
        let beta_seed = start.beta(revolute[1].1 * seed[revolute[1].0]);
        start.elbow = if beta_seed.sin() < 0.0 { -1.0 } else { 1.0 };
        Some(start)
    }

    /// `sin β` at joint values `q` (the elbow's sign is the branch).
    #[cfg(test)]
    pub fn sin_beta(&self, q: &[f64]) -> f64 {
        let (index, sign) = self.revolute[1];
        self.beta(sign * q[index]).sin()
    }

    /// `β = θ₂ + ∠d₂ − ∠d₁`.
    fn beta(&self, theta2: f64) -> f64 {
        theta2 + self.offset
    }

    /// The joint values (chain order) closing the leg at end frame `goal` (world) on the
    /// seed's elbow, or `None` when the in-plane target is out of the links' reach.
    pub fn guess<const N: usize>(&self, goal: &Isometry3<f64>) -> Option<[f64; N]> {
        let local = self.base_inverse * goal;
        let [k, i, j] = self.axes;
        let rotation = local.rotation.to_rotation_matrix();
        let r = rotation.matrix();
        let (cos_phi, sin_phi) = (r[(i, i)], r[(j, i)]);
        let phi = sin_phi.atan2(cos_phi);
        let t = local.translation.vector;
        let [d0, d1, d2, d3] = &self.d;
        // R(φ) d₃ from the rotation's column (exact for a rotation about k).
        let d3_turned = Vector2::new(
            cos_phi * d3.x - sin_phi * d3.y,
            sin_phi * d3.x + cos_phi * d3.y,
        );
        let w = Vector2::new(t[i], t[j]) - d0 - d3_turned;
        let [n1, n2] = self.lengths;
        let cos_beta = (w.norm_squared() - n1 * n1 - n2 * n2) / (2.0 * n1 * n2);
        if cos_beta.is_nan() || cos_beta.abs() > 1.0 {
            return None;
        }
        let beta = self.elbow * cos_beta.acos();
        let theta2 = beta - self.offset;
        // θ₁ = ∠W − ∠v for v = d₁ + R(θ₂) d₂, as one angle between the two.
        let v = d1 + turned(d2, theta2);
        let theta1 = (v.x * w.y - v.y * w.x).atan2(v.dot(&w));
        let theta3 = phi - theta1 - theta2;
        let mut q = [0.0; N];
        for ((index, sign), theta) in self.revolute.iter().zip([theta1, theta2, theta3]) {
            let value = sign * theta;
            // A full turn is the same placement: keep the seed's winding.
            q[*index] = if value.is_finite() {
                near(value, self.seed[*index])
            } else {
                value
            };
        }
        if let Some((index, sign)) = self.prismatic {
            q[index] = sign * (t[k] - self.c);
        }
        q.iter().all(|v| v.is_finite()).then_some(q)
    }
}
