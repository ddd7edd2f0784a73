//! One leg's closure map `q ↦ (F(q), J(q))`, compiled for the numerical IK.
//!
//! [`chain::forward`](crate::mechanism::kinematics::chain::forward) walks the chain item by item
//! with quaternions; the IK evaluates the same map a few times per leg and pose, so it first folds
//! the leg into `N` joints separated by fixed motions,
//!
//! ```text
//! F(q) = H · J₁(q₁) · M₁ · J₂(q₂) · M₂ ⋯ Jₙ(qₙ) · Mₙ,     H = base · (items before J₁),
//! ```
//!
//! each `Mᵢ` the product of the links and rigid offsets after joint `i` (the identity, a
//! translation or a full isometry), and composes rotations as 3×3 matrices (a vector
//! rotation is 9 products instead of a quaternion's ~18). A revolute joint about a signed
//! coordinate axis (every Tripteron and hexapod joint) changes only two columns of the
//! frame: `R·R_z(q) = [c r₀ + s r₁, −s r₀ + c r₁, r₂]`. The result equals `chain::forward`
//! to rounding (the tests compare the IK's solutions through `chain::forward`).
//!
//! `N` is the leg's joint count as a constant (the IK dispatches once per leg), so every
//! loop unrolls and nothing is sized at [`MAX_DOF`](super::MAX_DOF). Padding joints (for a
//! leg with fewer joints than `N`) are prismatic along the zero vector: no motion, a zero
//! twist.

use nalgebra::{ArrayStorage, Isometry3, Matrix3, Rotation3, UnitQuaternion, Vector3, Vector6};

use super::sincos::sin_cos;
use crate::mechanism::kinematics::leg_model::{ChainItem, LegModel};
use crate::structure::leg::JointKind;

/// A frame in the world: rotation matrix by columns and origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    /// The frame's axes (columns of `R`), world.
    pub r: [Vector3<f64>; 3],
    /// The frame's origin, world, m.
    pub t: Vector3<f64>,
}

impl Frame {
    /// The frame of an isometry.
    #[inline]
    pub fn of(iso: &Isometry3<f64>) -> Self {
        let m = iso.rotation.to_rotation_matrix().into_inner();
        // Columns written out: `array::map` (`try_map`) is not always inlined here.
        let column = |j: usize| Vector3::new(m[(0, j)], m[(1, j)], m[(2, j)]);
        Frame {
            r: [column(0), column(1), column(2)],
            t: iso.translation.vector,
        }
    }

    /// The same frame as an isometry (rotation through Shepperd's robust conversion).
    pub fn to_isometry(self) -> Isometry3<f64> {
        let rotation = UnitQuaternion::from_rotation_matrix(&self.rotation());
        Isometry3::from_parts(self.t.into(), rotation)
    }

    /// `R` as a rotation (not re-orthonormalised).
    pub fn rotation(&self) -> Rotation3<f64> {
        Rotation3::from_matrix_unchecked(Matrix3::from_columns(&self.r))
    }

    /// `R v`.
    #[inline]
    pub fn rotate(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.r[0] * v.x + self.r[1] * v.y + self.r[2] * v.z
    }

    /// `F ← F · M` for a fixed motion `M`.
    #[inline]
    fn then(&mut self, m: &Motion) {
        match m {
            Motion::Identity => {}
            Motion::Translation(d) => self.t += self.rotate(d),
            Motion::Isometry(r, d) => {
                self.t += self.rotate(d);
                self.r = [self.rotate(&r[0]), self.rotate(&r[1]), self.rotate(&r[2])];
            }
        }
    }
}

impl Frame {
    /// `F ← F · g` for a rigid offset `g` (identity and pure translations recognised).
    pub fn compose(&mut self, g: &Isometry3<f64>) {
        self.then(&Motion::of(g));
    }
}

/// A fixed motion between joints, by how much of an isometry it needs.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Motion {
    /// No motion (two joints in a row).
    Identity,
    /// A pure translation (links, translation-only rigid offsets), current frame.
    Translation(Vector3<f64>),
    /// Rotation (columns) and translation, current frame.
    Isometry([Vector3<f64>; 3], Vector3<f64>),
}

impl Motion {
    /// `self · T(d)`.
    fn translated(self, d: &Vector3<f64>) -> Self {
        match self {
            Motion::Identity => Motion::Translation(*d),
            Motion::Translation(t) => Motion::Translation(t + d),
            Motion::Isometry(r, t) => Motion::Isometry(r, t + Frame { r, t }.rotate(d)),
        }
    }

    /// `self · g`.
    fn then(self, g: &Isometry3<f64>) -> Self {
        match (self, Motion::of(g)) {
            (m, Motion::Identity) => m,
            (m, Motion::Translation(d)) => m.translated(&d),
            (m, g) => {
                let mut f = m.frame();
                f.then(&g);
                Motion::Isometry(f.r, f.t)
            }
        }
    }

    /// The motion as a frame (in the frame it starts from).
    fn frame(self) -> Frame {
        let identity = [Vector3::x(), Vector3::y(), Vector3::z()];
        match self {
            Motion::Identity => Frame {
                r: identity,
                t: Vector3::zeros(),
            },
            Motion::Translation(t) => Frame { r: identity, t },
            Motion::Isometry(r, t) => Frame { r, t },
        }
    }

    /// The motion of an isometry, with the identity and pure translations recognised exactly.
    fn of(iso: &Isometry3<f64>) -> Self {
        let t = iso.translation.vector;
        if iso.rotation != UnitQuaternion::identity() {
            Motion::Isometry(Frame::of(iso).r, t)
        } else if t != Vector3::zeros() {
            Motion::Translation(t)
        } else {
            Motion::Identity
        }
    }
}

/// A joint axis in its current frame: a signed coordinate axis (its world axis is a column
/// of `R`, its rotation touches the other two) or any other vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Axis {
    /// `±x` (the sign).
    X(f64),
    /// `±y`.
    Y(f64),
    /// `±z`.
    Z(f64),
    /// Any other (unit, or zero for a padding joint) vector.
    General(Vector3<f64>),
}

impl Axis {
    /// The axis `a` (current frame), signed coordinate axes recognised exactly.
    pub fn of(a: &Vector3<f64>) -> Self {
        match (a.x, a.y, a.z) {
            (x, 0.0, 0.0) if x.abs() == 1.0 => Axis::X(x),
            (0.0, y, 0.0) if y.abs() == 1.0 => Axis::Y(y),
            (0.0, 0.0, z) if z.abs() == 1.0 => Axis::Z(z),
            _ => Axis::General(*a),
        }
    }

    /// The axis in the world, `R a`.
    #[inline]
    pub fn in_world(&self, f: &Frame) -> Vector3<f64> {
        match *self {
            Axis::X(sign) => f.r[0] * sign,
            Axis::Y(sign) => f.r[1] * sign,
            Axis::Z(sign) => f.r[2] * sign,
            Axis::General(a) => f.rotate(&a),
        }
    }

    /// `R ← R · Rot(a, q)` for `(s, c) = `[`sin_cos`]`(q)` (computed once per evaluation;
    /// placing a solved leg reuses its evaluation's).
    #[inline(always)]
    pub fn turn_by(&self, f: &mut Frame, s: f64, c: f64) {
        // Rot(±e_k, q) = Rot(e_k, ±q) turns the two columns after k (cyclically).
        let [x, y, z] = &mut f.r;
        match *self {
            Axis::X(sign) => turn_pair(y, z, c, s * sign),
            Axis::Y(sign) => turn_pair(z, x, c, s * sign),
            Axis::Z(sign) => turn_pair(x, y, c, s * sign),
            Axis::General(a) => {
                // Rodrigues: Rot = c I + s [a]ₓ + (1 − c) a aᵀ, column by column.
                let column =
                    |e: Vector3<f64>| e * c + a.cross(&e) * s + a * ((1.0 - c) * a.dot(&e));
                let cols = [
                    column(Vector3::x()),
                    column(Vector3::y()),
                    column(Vector3::z()),
                ];
                f.r = [f.rotate(&cols[0]), f.rotate(&cols[1]), f.rotate(&cols[2])];
            }
        }
    }
}

/// `(u, v) ← (c u + s v, c v − s u)`: the columns `u, v` of `R` after `R · Rot(u × v, q)`.
#[inline]
fn turn_pair(u: &mut Vector3<f64>, v: &mut Vector3<f64>, c: f64, s: f64) {
    let (a, b) = (*u, *v);
    *u = a * c + b * s;
    *v = b * c - a * s;
}

/// One joint of a compiled leg and the fixed motion after it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CompiledJoint {
    kind: JointKind,
    axis: Axis,
    after: Motion,
}

/// A leg compiled for `N` joints (see the module documentation).
#[derive(Debug, Clone)]
pub(super) struct CompiledLeg<const N: usize> {
    head: Frame,
    joints: [CompiledJoint; N],
    /// The model's length scale `s` (translations of the residual and twists are over `s`).
    size: f64,
}

impl<const N: usize> CompiledLeg<N> {
    /// Folds `leg` (at most `N` joints) with length scale `size`.
    pub fn new(leg: &LegModel, size: f64) -> Self {
        let padding = CompiledJoint {
            kind: JointKind::Prismatic,
            axis: Axis::General(Vector3::zeros()),
            after: Motion::Identity,
        };
        let mut joints = [padding; N];
        let mut head = Frame::of(&leg.base);
        // The fixed motion since the last joint (or since the base).
        let mut fixed = Motion::Identity;
        let mut n = 0;
        for item in &leg.chain {
            match item {
                ChainItem::Joint(j) => {
                    match n {
                        0 => head.then(&fixed),
                        _ => joints[n - 1].after = fixed,
                    }
                    fixed = Motion::Identity;
                    joints[n] = CompiledJoint {
                        kind: j.kind,
                        axis: Axis::of(&j.axis),
                        after: Motion::Identity,
                    };
                    n += 1;
                }
                ChainItem::Link { to, .. } => fixed = fixed.translated(to),
                ChainItem::Rigid(g) => fixed = fixed.then(g),
            }
        }
        match n {
            0 => head.then(&fixed),
            _ => joints[n - 1].after = fixed,
        }
        CompiledLeg { head, joints, size }
    }

    /// `F(q)` and the joint twists at its origin, translations over the size:
    /// `[a/s; 0]` (prismatic) or `[a × (F.t − o)/s; a]` (revolute through `o`).
    pub fn evaluate(&self, q: &[f64; N]) -> Evaluation<N> {
        let mut out = Evaluation {
            end: self.head,
            jac: [Vector6::zeros(); N],
            turns: [[0.0; 2]; N],
            size: self.size,
        };
        self.evaluate_into(q, &mut out);
        out
    }

    /// [`evaluate`](Self::evaluate) written into `out` (no copy of the result). A revolute
    /// column holds `[o; a]` until the end point is known, then `[a × (F.t − o)/s; a]`.
    pub fn evaluate_into(&self, q: &[f64; N], out: &mut Evaluation<N>) {
        let mut f = self.head;
        let joints = self.joints.iter().zip(&mut out.jac).zip(&mut out.turns);
        for (((joint, col), turn), &qi) in joints.zip(q) {
            let a = joint.axis.in_world(&f);
            match joint.kind {
                JointKind::Prismatic => {
                    let v = a / self.size;
                    *col = Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0);
                    f.t += a * qi;
                }
                JointKind::Revolute => {
                    *col = Vector6::new(f.t.x, f.t.y, f.t.z, a.x, a.y, a.z);
                    let (s, c) = sin_cos(qi);
                    *turn = [s, c];
                    joint.axis.turn_by(&mut f, s, c);
                }
            }
            if !matches!(joint.after, Motion::Identity) {
                f.then(&joint.after);
            }
        }
        for (joint, col) in self.joints.iter().zip(&mut out.jac) {
            if joint.kind == JointKind::Revolute {
                let o = Vector3::new(col[0], col[1], col[2]);
                let a = Vector3::new(col[3], col[4], col[5]);
                let v = a.cross(&(f.t - o)) / self.size;
                col[0] = v.x;
                col[1] = v.y;
                col[2] = v.z;
            }
        }
        out.end = f;
        out.size = self.size;
    }
}

/// The chain at some `q`: its end frame and scaled joint twists (the Jacobian's columns).
#[derive(Debug, Clone, Copy)]
pub(super) struct Evaluation<const N: usize> {
    /// `F(q)`.
    pub end: Frame,
    /// `J = [v₁/s … vₙ/s; ω₁ … ωₙ]` by columns.
    pub jac: [Vector6<f64>; N],
    /// `[sin qᵢ, cos qᵢ]` ([`sin_cos`]) of each revolute joint (zeros for the others), so
    /// that placing the solved leg does not compute them again.
    pub turns: [[f64; 2]; N],
    size: f64,
}

impl<const N: usize> Evaluation<N> {
    /// A placeholder (zeros) to be overwritten by [`CompiledLeg::evaluate_into`].
    #[inline(always)]
    pub fn blank() -> Self {
        const ZERO3: Vector3<f64> = Vector3::from_array_storage(ArrayStorage([[0.0; 3]]));
        const ZERO6: Vector6<f64> = Vector6::from_array_storage(ArrayStorage([[0.0; 6]]));
        Evaluation {
            end: Frame {
                r: [ZERO3; 3],
                t: ZERO3,
            },
            jac: [ZERO6; N],
            turns: [[0.0; 2]; N],
            size: 0.0,
        }
    }

    /// The misclosure against the end frame `goal`.
    pub fn misclosure(&self, goal: &Frame) -> Misclosure {
        let t = (goal.t - self.end.t) / self.size;
        // E = G.R · F.Rᵀ = Σ_k g_k r_kᵀ, as a quaternion (w, v) = (cos θ/2, sin θ/2 · n).
        let e = Matrix3::from_fn(|i, j| (0..3).map(|k| goal.r[k][i] * self.end.r[k][j]).sum());
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(e));
        let q = rotation.quaternion();
        let r = if q.w >= 0.0 { q.imag() } else { -q.imag() } * 2.0;
        Misclosure {
            t,
            rotation,
            newton: Vector6::new(t.x, t.y, t.z, r.x, r.y, r.z),
            lower: t.norm() + r.norm(),
        }
    }
}

/// The closure error `G · F(q)⁻¹` (translation over the size, rotation as a quaternion).
#[derive(Debug, Clone, Copy)]
pub(super) struct Misclosure {
    t: Vector3<f64>,
    rotation: UnitQuaternion<f64>,
    /// See [`newton`](Self::newton).
    newton: Vector6<f64>,
    /// `‖·‖_t + ‖·‖_r` of the Newton error.
    lower: f64,
}

impl Misclosure {
    /// The documented residual vector `e = [e_t; log(G.R · F.Rᵀ)]`.
    pub fn exact(&self) -> Vector6<f64> {
        let r = self.rotation.scaled_axis();
        Vector6::new(self.t.x, self.t.y, self.t.z, r.x, r.y, r.z)
    }

    /// `‖e_t‖ + ‖e_r‖` of [`exact`](Self::exact).
    pub fn residual(&self) -> f64 {
        self.t.norm() + rotation_angle(&self.rotation)
    }

    /// The Newton error `[e_t; 2 sin(θ/2) n]`: the same zero and the same derivative there
    /// as `e` (`2 sin(θ/2) = θ + O(θ³)`), without the `atan2` of the logarithm; its rotation
    /// part is never longer than `e`'s (`2 sin(θ/2) ≤ θ` on `[0, π]`).
    pub fn newton(&self) -> &Vector6<f64> {
        &self.newton
    }

    /// `Some(residual)` when the residual is at most `tolerance`. The Newton error's
    /// `‖·‖_t + ‖·‖_r` is a lower bound of it, so only candidates within the tolerance pay
    /// for the exact residual.
    pub fn accepted(&self, tolerance: f64) -> Option<f64> {
        if self.lower.is_nan() || self.lower > tolerance {
            return None;
        }
        let residual = self.residual();
        (residual <= tolerance).then_some(residual)
    }
}

/// The angle `θ = 2 atan2(|v|, |w|)` of a unit quaternion `(w, v)` (`UnitQuaternion::angle`).
/// The residual is computed for accepted candidates, whose angles are tiny: for
/// `x = |v|/|w| ≤ 10⁻³`, `atan x = x − x³/3 + x⁵/5 − x⁷/7` to a relative `x⁸/9 < 10⁻²⁴`,
/// without the C library's `atan2`.
fn rotation_angle(q: &UnitQuaternion<f64>) -> f64 {
    let x = q.imag().norm() / q.w.abs();
    if x <= 1e-3 {
        let z = x * x;
        2.0 * x * (1.0 - z * (1.0 / 3.0 - z * (1.0 / 5.0 - z / 7.0)))
    } else {
        q.angle()
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{UnitQuaternion, Vector3};

    use super::{CompiledLeg, rotation_angle};
    use crate::Tripteron;
    use crate::mechanism::kinematics::ik::sincos::sin_cos;
    use crate::mechanism::model::ChainItem;
    use crate::structure::leg::JointKind;

    #[test]
    fn an_evaluation_keeps_the_sin_cos_of_its_revolute_joints() {
        let model = Tripteron::default().to_model();
        for leg in model.legs() {
            let kinds: Vec<JointKind> = (leg.chain.iter())
                .filter_map(|item| match item {
                    ChainItem::Joint(j) => Some(j.kind),
                    _ => None,
                })
                .collect();
            let compiled = CompiledLeg::<4>::new(leg, model.size());
            for q in [
                [0.3, 0.2, -1.1, 2.9],
                [-0.1, 4.0, 0.5, -1e3],
                [0.0, -0.0, 1e-9, 3e3],
            ] {
                let at = compiled.evaluate(&q);
                for ((kind, turn), &value) in kinds.iter().zip(&at.turns).zip(&q) {
                    let expected = match kind {
                        JointKind::Revolute => sin_cos(value),
                        JointKind::Prismatic => (0.0, 0.0),
                    };
                    assert_eq!(turn[0].to_bits(), expected.0.to_bits(), "{q:?}");
                    assert_eq!(turn[1].to_bits(), expected.1.to_bits(), "{q:?}");
                }
            }
        }
    }

    #[test]
    fn the_short_angle_is_nalgebras_to_rounding() {
        let axis = Vector3::new(0.3, -0.8, 0.5).normalize();
        for e in 0..=400 {
            // Angles from 2e-3 down to 1e-19, and a few beyond the short path.
            let theta = 2e-3 * 10f64.powf(-f64::from(e) / 25.0);
            for theta in [theta, theta * 1.7, 0.1, 2.5] {
                let q = UnitQuaternion::from_scaled_axis(axis * theta);
                let (short, reference) = (rotation_angle(&q), q.angle());
                assert!(
                    (short - reference).abs() <= 4.0 * f64::EPSILON * reference,
                    "{theta:e}: {short:e} vs {reference:e}"
                );
            }
        }
        assert_eq!(rotation_angle(&UnitQuaternion::identity()), 0.0);
    }
}
