//! Kinematics: mechanisms turn a platform pose into [`PosedLeg`]s.
//!
//! A [`Mechanism`] is anything that can place its legs in the global frame for a platform
//! pose `T(p, R)` (position of the platform point `p`, orientation `R`). The stiffness methods
//! ([`crate::stiffness::vjm`], [`crate::stiffness::msa`]) and the analyses
//! ([`crate::evaluation::analysis`], [`crate::evaluation::workspace`]) work on any mechanism
//! through this trait. A point (`[f64; 3]`, [`Point3`]) stands for the pose with the mechanism's
//! [`default_orientation`](Mechanism::default_orientation), through [`IntoPose`].
//!
//! Serial legs are chains of [`leg_model`] items, placed by [`chain`] and solved by [`ik`];
//! [`planar`] is the two-link closed form. The mechanisms themselves,
//! [`Model`](crate::mechanism::model::Model) and
//! [`Tripteron`](crate::mechanism::tripteron::Tripteron), live beside this module, above it.
//!
//! The trait holds only the model side (pinocchio's model/data split): solver state such as
//! the sparse symbolic analyses lives in the solvers ([`crate::stiffness::msa`]), keyed by leg
//! structure.

pub mod chain;
pub mod ik;
pub mod leg_model;
pub mod planar;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};

use crate::error::{Result, finite};
use crate::structure::leg::PosedLeg;

/// A parallel mechanism: a rigid platform held by serial legs.
pub trait Mechanism: Sync {
    /// Places every leg in the global frame for the platform pose `pose` (the platform point
    /// `p = pose.translation`, m, and the platform orientation), writing them into `legs`
    /// (resized, so its allocations are reused across poses).
    ///
    /// Errors for unreachable or singular poses and non-finite poses.
    fn pose_legs_into(&self, pose: &Isometry3<f64>, legs: &mut Vec<PosedLeg>) -> Result<()>;

    /// The platform orientation a bare point stands for (identity unless the mechanism says
    /// otherwise, e.g. a model file's `[workspace] rpy`).
    fn default_orientation(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::identity()
    }

    /// The mechanism's length scale, m (its size: the links and offsets of its largest leg).
    /// The rounding of its posed positions is relative to it, which bounds how well a
    /// rotational stiffness made of forces through moment arms is known
    /// ([`crate::stiffness::verify::held::geometric_resolution`]). 0 (the default) claims no
    /// scale: the derived quantities' bounds then take `K`'s entries as exact.
    fn length_scale(&self) -> f64 {
        0.0
    }

    /// The posed legs at platform pose `pose`.
    fn pose_legs(&self, pose: &Isometry3<f64>) -> Result<Vec<PosedLeg>> {
        let mut legs = Vec::new();
        self.pose_legs_into(pose, &mut legs)?;
        Ok(legs)
    }
}

/// Something that stands for a platform pose: a full pose ([`Isometry3`]) or a platform point
/// (`[f64; 3]`, [`Point3`], m) that takes the mechanism's default orientation.
///
/// # Example
/// ```
/// use nalgebra::{Isometry3, UnitQuaternion, Vector3};
/// use parastiff::kinematics::IntoPose;
/// let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.1);
/// let pose = [0.5, 0.2, 0.3].into_pose(&r);
/// assert_eq!(pose.translation.vector, Vector3::new(0.5, 0.2, 0.3));
/// assert_eq!(pose.rotation, r);
/// let full = Isometry3::translation(1.0, 0.0, 0.0);
/// assert_eq!(full.into_pose(&r), full); // a full pose keeps its own orientation
/// ```
pub trait IntoPose {
    /// The pose, with `default` as the orientation when `self` is only a point.
    fn into_pose(self, default: &UnitQuaternion<f64>) -> Isometry3<f64>;
}

impl IntoPose for Isometry3<f64> {
    fn into_pose(self, _: &UnitQuaternion<f64>) -> Isometry3<f64> {
        self
    }
}

impl IntoPose for &Isometry3<f64> {
    fn into_pose(self, _: &UnitQuaternion<f64>) -> Isometry3<f64> {
        *self
    }
}

impl IntoPose for Point3<f64> {
    fn into_pose(self, default: &UnitQuaternion<f64>) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.coords), *default)
    }
}

impl IntoPose for &Point3<f64> {
    fn into_pose(self, default: &UnitQuaternion<f64>) -> Isometry3<f64> {
        (*self).into_pose(default)
    }
}

impl IntoPose for [f64; 3] {
    fn into_pose(self, default: &UnitQuaternion<f64>) -> Isometry3<f64> {
        Point3::from(self).into_pose(default)
    }
}

/// `pose` as a full pose of `mechanism`.
pub fn pose_of<M: Mechanism + ?Sized>(mechanism: &M, pose: impl IntoPose) -> Isometry3<f64> {
    pose.into_pose(&mechanism.default_orientation())
}

/// Checks that every number of `pose` is finite (`x`, `y`, `z` and the quaternion).
pub(crate) fn checked_pose(pose: &Isometry3<f64>) -> Result<()> {
    for (name, v) in ["x", "y", "z"]
        .into_iter()
        .zip(pose.translation.vector.iter())
    {
        finite(name, *v)?;
    }
    for v in pose.rotation.coords.iter() {
        finite("orientation", *v)?;
    }
    Ok(())
}
