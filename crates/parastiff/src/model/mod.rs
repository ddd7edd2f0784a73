//! Mechanism models: any parallel manipulator described as a rigid platform held by serial legs.
//!
//! A [`Model`] is the immutable, validated description of a mechanism (pinocchio's "model"):
//! legs as chains of 1-DOF joints, flexible links and rigid offsets, each written in the
//! current frame of its chain (URDF-style), a base frame per leg in the world and an
//! attachment frame per leg in the platform frame. It is read from a TOML model file
//! (`docs/model-format.md`) or a shipped preset, and it implements
//! [`Mechanism`](crate::kinematics::Mechanism): numerical inverse kinematics places every
//! leg for a platform pose, and the stiffness methods see only the resulting posed legs.
//!
//! Solver state (the sparse symbolic analyses, per-thread scratch) lives in the solvers, never
//! here: a `Model` is plain data, `Send + Sync`, cheap to share.
//!
//! Layout of this module (one concept per file):
//! - `format`: the serde schema of the model file, parse errors with key paths, `to_toml`;
//! - `build`: validation and compilation of a parsed file into a [`Model`];
//! - `presets`: the shipped model files (`include_str!`);
//! - `pose` (with `kinematics::chain` and `kinematics::ik`): posing a leg by numerical IK.
//!
//! SKELETON: the types below are the contract between the format side and the kinematics
//! side; bodies are filled in by those two pieces of work.

mod pose;

use nalgebra::{Isometry3, Rotation3, Unit, Vector3};

use crate::beam::Beam;
use crate::leg::JointKind;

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

/// One leg of a [`Model`]: a serial chain from its base frame (world) to its attachment frame
/// (platform). Closure: `base · chain(q) = T(p, R) · attach`.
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

/// The default region and orientation of workspace maps (`[workspace]` in the model file).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceBox {
    /// Lower corner of the box of platform points, m.
    pub min: [f64; 3],
    /// Upper corner, m.
    pub max: [f64; 3],
    /// Platform orientation of the maps, URDF roll–pitch–yaw, rad.
    pub rpy: [f64; 3],
}

/// Numerical settings of the inverse kinematics (`[ik]` in the model file; all optional).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSettings {
    /// Closure residual accepted as zero, relative to the model's size (translation / size,
    /// rotation in rad). Default `1e-12`.
    pub tolerance: f64,
    /// A closed leg is singular when the scale-free measure of its joint twists' rank
    /// (smallest over largest singular value) is at most this. Default `1e-6`.
    pub singularity_tolerance: f64,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings {
            tolerance: 1e-12,
            singularity_tolerance: 1e-6,
        }
    }
}

/// A parallel mechanism described by legs and a rigid platform: immutable, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Optional display name.
    pub(crate) name: Option<String>,
    /// The legs, in file order.
    pub(crate) legs: Vec<LegModel>,
    /// Optional default map region and orientation.
    pub(crate) workspace: Option<WorkspaceBox>,
    /// IK settings.
    pub(crate) ik: IkSettings,
    /// A length scale of the model (m), for relative tolerances: over the legs, the largest
    /// sum of |base origin|, |attachment origin|, link lengths and rigid offsets.
    pub(crate) size: f64,
}

impl Model {
    /// The model's name, if the file gave one.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// The legs, in file order.
    pub fn legs(&self) -> &[LegModel] {
        &self.legs
    }

    /// The default map region and orientation, if the file gave one.
    pub fn workspace(&self) -> Option<&WorkspaceBox> {
        self.workspace.as_ref()
    }

    /// The IK settings.
    pub fn ik_settings(&self) -> &IkSettings {
        &self.ik
    }

    /// The model's length scale, m.
    pub fn size(&self) -> f64 {
        self.size
    }
}

impl Model {
    /// A model from already compiled legs (used by `Tripteron::to_model` and by the file
    /// reader after it has checked the file): checks what holds for every model — at least one
    /// leg, unique non-empty leg names, one seed value per joint DOF, finite frames and seeds —
    /// and computes the length scale.
    pub fn from_parts(
        name: Option<String>,
        legs: Vec<LegModel>,
        workspace: Option<WorkspaceBox>,
        ik: IkSettings,
    ) -> crate::error::Result<Model> {
        use crate::error::Error;
        let invalid = |reason: String| Error::InvalidModel {
            source_name: name.clone().unwrap_or_default(),
            path: String::new(),
            line: None,
            reason,
        };
        if legs.is_empty() {
            return Err(invalid("a model needs at least one leg".into()));
        }
        for (i, leg) in legs.iter().enumerate() {
            if leg.name.is_empty() || legs[..i].iter().any(|l| l.name == leg.name) {
                return Err(invalid(format!(
                    "legs[{i}]: leg names must be non-empty and unique"
                )));
            }
            if leg.seed.len() != leg.dof() || leg.seed.iter().any(|v| !v.is_finite()) {
                return Err(invalid(format!(
                    "legs[{i}].seed: {} finite values expected (one per joint DOF)",
                    leg.dof()
                )));
            }
        }
        let reach = |leg: &LegModel| -> f64 {
            leg.chain
                .iter()
                .map(|c| match c {
                    ChainItem::Link { beam, .. } => beam.length,
                    ChainItem::Rigid(iso) => iso.translation.vector.norm(),
                    ChainItem::Joint(_) => 0.0,
                })
                .sum::<f64>()
                + leg.base.translation.vector.norm()
                + leg.attach.translation.vector.norm()
        };
        let size = legs.iter().map(reach).fold(0.0, f64::max).max(1e-3);
        Ok(Model {
            name,
            legs,
            workspace,
            ik,
            size,
        })
    }
}
