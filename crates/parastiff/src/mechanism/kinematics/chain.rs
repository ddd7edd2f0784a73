//! Forward kinematics and joint twists of a model leg ([`LegModel`]).
//!
//! The chain is written in its current frame (URDF-style): starting from the leg's base
//! frame `F₀ = base` (world), each item moves the frame,
//!
//! ```text
//! prismatic joint (axis a, value q):  F ← F · T(q a)
//! revolute joint  (axis a, value q):  F ← F · R(a, q)
//! link to x:                           F ← F · T(x)
//! rigid offset G:                      F ← F · G
//! ```
//!
//! and the end frame is `base · chain(q)`. A joint's twist (its unit motion, world frame,
//! measured at a reference point `r`) is `[a; 0]` (prismatic) or `[a × (r − o); a]`
//! (revolute through `o`), with `a` and `o` the joint's axis and origin in the world at `q`.

use nalgebra::{
    Isometry3, Point3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3, Vector6,
};

use super::ik::sincos::sin_cos;

use crate::mechanism::kinematics::leg_model::{ChainItem, ChainJoint, LegModel};
use crate::structure::leg::JointKind;

/// A joint of a leg placed in the world at some joint values: its kind, unit axis and origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedJoint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis, world frame.
    pub axis: Vector3<f64>,
    /// The joint's origin (the current frame's origin before its motion), world frame, m.
    pub point: Point3<f64>,
}

impl PlacedJoint {
    /// The joint's unit twist `[v; ω]` measured at the reference point `r`:
    /// `[a; 0]` (prismatic) or `[a × (r − o); a]` (revolute).
    pub fn twist_at(&self, r: &Point3<f64>) -> Vector6<f64> {
        let a = self.axis;
        match self.kind {
            JointKind::Prismatic => Vector6::new(a.x, a.y, a.z, 0.0, 0.0, 0.0),
            JointKind::Revolute => {
                let v = a.cross(&(r - self.point));
                Vector6::new(v.x, v.y, v.z, a.x, a.y, a.z)
            }
        }
    }
}

/// The local motion `T(q a)` or `R(a, q)` of a chain joint at value `q`.
pub fn joint_motion(joint: &ChainJoint, q: f64) -> Isometry3<f64> {
    match joint.kind {
        JointKind::Prismatic => Isometry3::from_parts(
            Translation3::from(joint.axis.into_inner() * q),
            UnitQuaternion::identity(),
        ),
        JointKind::Revolute => {
            Isometry3::from_parts(Translation3::identity(), turn(&joint.axis, q))
        }
    }
}

/// The rotation `R(a, q)` about the unit axis `a` as the quaternion
/// `(cos(q/2), sin(q/2) a)`: `UnitQuaternion::from_axis_angle`'s formula, with the IK's short
/// `sin`/`cos` path ([`super::ik::sincos`]).
fn turn(axis: &Unit<Vector3<f64>>, q: f64) -> UnitQuaternion<f64> {
    let (s, c) = sin_cos(q * 0.5);
    UnitQuaternion::new_unchecked(Quaternion::from_parts(c, axis.into_inner() * s))
}

/// Moves frame `f` over joint `joint` at value `q`: `f ← f · T(q a)` or `f ← f · R(a, q)`,
/// without the generic isometry product (a revolute motion has no translation and a
/// prismatic one no rotation, so half of that product is multiplications by zero and one).
/// Bit-identical to `*f *= joint_motion(joint, q)`.
///
/// # Example
/// ```
/// use nalgebra::{Isometry3, Unit, Vector3};
/// use parastiff::kinematics::chain::{advance, joint_motion};
/// use parastiff::{ChainJoint, JointKind};
/// let f0 = Isometry3::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.3, -0.2, 0.5));
/// for kind in [JointKind::Revolute, JointKind::Prismatic] {
///     let joint = ChainJoint { kind, axis: Unit::new_normalize(Vector3::new(1.0, 2.0, 2.0)), stiffness: None };
///     let mut f = f0;
///     advance(&mut f, &joint, 0.7);
///     assert_eq!(f, f0 * joint_motion(&joint, 0.7));
/// }
/// ```
pub fn advance(f: &mut Isometry3<f64>, joint: &ChainJoint, q: f64) {
    match joint.kind {
        JointKind::Prismatic => f.translation.vector += f.rotation * (joint.axis.into_inner() * q),
        JointKind::Revolute => f.rotation *= turn(&joint.axis, q),
    }
}

/// Moves frame `f` over one non-joint chain item (a link or a rigid offset).
fn pass_item(f: &mut Isometry3<f64>, item: &ChainItem) {
    match item {
        ChainItem::Link { to, .. } => f.translation.vector += f.rotation * to,
        ChainItem::Rigid(g) => *f *= g,
        ChainItem::Joint(_) => {}
    }
}

/// The leg's end frame `base · chain(q)` (world), with every joint's placement written to
/// `joints[i]` (in chain order; `joints` must hold at least [`LegModel::dof`] entries).
///
/// # Panics
/// If `q` or `joints` is shorter than the leg's joint count.
///
/// # Example
/// ```
/// use nalgebra::{Point3, Vector3};
/// use parastiff::kinematics::chain::{PlacedJoint, forward, forward_placing};
/// use parastiff::{JointKind, Tripteron};
/// let model = Tripteron::default().to_model();
/// let leg = &model.legs()[2]; // Z: P R link R link R from the world origin
/// let q = [0.3, 0.0, 0.0, 0.0];
/// let end = forward(leg, &q);
/// assert!((end.translation.vector - Vector3::new(1.5, 0.0, 0.3)).norm() < 1e-15);
/// let unset = PlacedJoint { kind: JointKind::Revolute, axis: Vector3::z(), point: Point3::origin() };
/// let mut placed = [unset; 4];
/// forward_placing(leg, &q, &mut placed);
/// assert!((placed[3].point - Point3::new(1.5, 0.0, 0.3)).norm() < 1e-15);
/// ```
pub fn forward_placing(leg: &LegModel, q: &[f64], joints: &mut [PlacedJoint]) -> Isometry3<f64> {
    let mut f = leg.base;
    let mut i = 0;
    for item in &leg.chain {
        match item {
            ChainItem::Joint(j) => {
                joints[i] = PlacedJoint {
                    kind: j.kind,
                    axis: f.rotation * j.axis.into_inner(),
                    point: Point3::from(f.translation.vector),
                };
                advance(&mut f, j, q[i]);
                i += 1;
            }
            other => pass_item(&mut f, other),
        }
    }
    f
}

/// The leg's end frame `base · chain(q)` (world).
///
/// # Panics
/// If `q` is shorter than the leg's joint count.
pub fn forward(leg: &LegModel, q: &[f64]) -> Isometry3<f64> {
    let mut f = leg.base;
    let mut i = 0;
    for item in &leg.chain {
        match item {
            ChainItem::Joint(j) => {
                advance(&mut f, j, q[i]);
                i += 1;
            }
            other => pass_item(&mut f, other),
        }
    }
    f
}

/// The platform pose a leg's end frame stands for: `end · attach⁻¹` (closure
/// `base · chain(q) = T(p, R) · attach`).
pub fn platform_of(leg: &LegModel, end: &Isometry3<f64>) -> Isometry3<f64> {
    end * leg.attach.inverse()
}
