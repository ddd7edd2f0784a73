#![doc = include_str!("../README.md")]
//!
//! ## Modules
//! [`kinematics`] turns a mechanism and a platform point into [`PosedLeg`]s (every joint,
//! link and offset placed in the global frame). [`vjm`] and [`msa`] take posed legs and return
//! the 6×6 stiffness; they know nothing of the Tripteron. [`analysis`] and [`workspace`] build
//! deflections and parallel maps on top. The geometry and conventions are in
//! [docs/conventions.md](https://github.com/parastiff/parastiff/blob/main/docs/conventions.md);
//! the paper's misprints (eq. 13, the signs of eq. 8's `K₁₂`, eq. 33) and their corrections in
//! [docs/paper.md](https://github.com/parastiff/parastiff/blob/main/docs/paper.md).
#![warn(missing_docs)]

pub mod analysis;
pub mod batch;
pub mod beam;
pub mod error;
mod interop;
pub mod kinematics;
pub(crate) mod lane;
pub mod leg;
pub mod material;
pub mod model;
pub mod msa;
pub mod names;
pub mod section;
pub mod spatial;
pub mod verify;
pub mod vjm;
pub mod workspace;

/// The linear-algebra crate of the public API (points, twists, wrenches, 6×6 matrices), so
/// that users need no version-matched `nalgebra` dependency of their own.
pub use nalgebra;

pub use analysis::{Method, WorstCase};
pub use beam::{Beam, PosedBeam, Rigidity};
pub use error::{Error, Result, TwoLinkDetail};
pub use kinematics::planar::Elbow;
pub use kinematics::tripteron::{LegJoints, Tripteron, TripteronLeg, TripteronParams};
pub use kinematics::{IntoPose, Mechanism};
pub use leg::{Element, Joint, JointKind, PosedLeg};
pub use material::Material;
pub use model::{ChainItem, ChainJoint, IkSettings, LegModel, Model, WorkspaceBox};
pub use msa::MsaSolver;
pub use section::{Section, SectionProperties};
pub use vjm::Jacobians;
