//! A leg as the kinematics sees it: a serial chain of 1-DOF joints, flexible links and rigid
//! offsets from its base frame to its attachment frame. The contract between a model file's
//! legs ([`crate::mechanism::model`]) and their forward and inverse kinematics.

use nalgebra::{Isometry3, Rotation3, Unit, Vector3};

use crate::structure::beam::Beam;
use crate::structure::leg::JointKind;

/// One 1-DOF joint of a leg's chain, in the chain's current frame. Universal joints compile
/// to two of these, spherical joints to three (revolutes about the current x, y, z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainJoint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis in the current frame.
    pub axis: Unit<Vector3<f64>>,
    /// `Some(k)`: elastic (an actuator or a compliant joint), N/m or N·m/rad; `None`: passive.
    pub stiffness: Option<f64>,
}

/// One item of a leg's chain, in chain order from the base frame to the attachment frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ChainItem {
    /// A 1-DOF joint; its value (m or rad) moves the frame about/along `axis`.
    Joint(ChainJoint),
    /// A flexible beam from the current origin to `to` (current frame, m); the frame moves
    /// there with its orientation unchanged.
    Link {
        /// The link's end point in the current frame, m (non-zero).
        to: Vector3<f64>,
        /// Length `|to|` and rigidities.
        beam: Beam,
        /// Beam elements for MSA (`≥ 1`).
        elements: usize,
        /// The beam's local frame in the current frame: `x` along `to`, `z` the current `z`
        /// made orthogonal to it (the current `y` when `z ∥ to`), `y = z × x`.
        local: Rotation3<f64>,
    },
    /// A rigid offset: the frame moves by this isometry (translation, then rotation).
    Rigid(Isometry3<f64>),
}

/// One leg of a [`Model`](crate::Model): a serial chain from its base frame (world) to its
/// attachment frame (platform). Closure: `base · chain(q) = T(p, R) · attach`.
#[derive(Debug, Clone, PartialEq)]
pub struct LegModel {
    /// The leg's name (unique within the model), used in errors and outputs.
    pub name: String,
    /// The chain's first frame in the world.
    pub base: Isometry3<f64>,
    /// The chain's last frame in the platform frame.
    pub attach: Isometry3<f64>,
    /// Joint values where the inverse kinematics starts (one per joint DOF, m or rad); their
    /// branch is the branch of every solution.
    pub seed: Vec<f64>,
    /// The chain, in order.
    pub chain: Vec<ChainItem>,
}

impl LegModel {
    /// Number of joint degrees of freedom (the length of `seed` and of the IK solution).
    pub fn dof(&self) -> usize {
        self.chain
            .iter()
            .filter(|c| matches!(c, ChainItem::Joint(_)))
            .count()
    }
}
