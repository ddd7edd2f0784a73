#![doc = include_str!("../README.md")]
//!
//! ## Modules
//! The folders are layers, each importing only from the layers below it (checked by
//! `scripts/check_layers.py`; see
//! [ARCHITECTURE.md](https://github.com/parastiff/parastiff/blob/main/ARCHITECTURE.md)):
//! [`error`] and [`method`] at the bottom; [`numeric`] helpers; the [`structure`] of legs
//! (materials, sections, beams, [`PosedLeg`]); the [`stiffness`] methods ([`vjm`] and [`msa`]
//! take posed legs and return the 6×6 stiffness, [`verify`] checks it; they know nothing of the
//! Tripteron); the [`mechanism`]s ([`kinematics`] turns a mechanism and a platform point into
//! posed legs: every joint, link and offset placed in the global frame; the [`model`] file's
//! [`Model`]; the [`Tripteron`]); and at the top [`evaluation`] ([`analysis`], [`batch`] and
//! [`workspace`] build deflections and parallel maps on top). The old flat paths
//! (`parastiff::analysis`, `parastiff::msa`, …) are re-exports of the layers' modules.
//! The geometry and conventions are in
//! [docs/conventions.md](https://github.com/parastiff/parastiff/blob/main/docs/conventions.md);
//! the paper's misprints (eq. 13, the signs of eq. 8's `K₁₂`, eq. 33) and their corrections in
//! [docs/paper.md](https://github.com/parastiff/parastiff/blob/main/docs/paper.md).
#![warn(missing_docs)]

pub mod error;
pub mod evaluation;
pub mod mechanism;
pub mod method;
pub mod numeric;
pub mod stiffness;
pub mod structure;

/// The linear-algebra crate of the public API (points, twists, wrenches, 6×6 matrices), so
/// that users need no version-matched `nalgebra` dependency of their own.
pub use nalgebra;

// The modules at their paths before the layers (`parastiff::analysis`, ...).
pub use evaluation::{analysis, batch, names, workspace};
pub use mechanism::{kinematics, model, tripteron};
pub use numeric::spatial;
pub use stiffness::{msa, verify, vjm};
pub use structure::{beam, leg, material, section};

pub use analysis::WorstCase;
pub use beam::{Beam, PosedBeam, Rigidity};
pub use error::{Error, Result, TwoLinkDetail};
pub use kinematics::planar::Elbow;
pub use kinematics::{IntoPose, Mechanism};
pub use leg::{Element, Joint, JointKind, PosedLeg};
pub use material::Material;
pub use method::{Method, MsaSolver};
pub use model::{ChainItem, ChainJoint, IkSettings, LegModel, Model, WorkspaceBox};
pub use section::{Section, SectionProperties};
pub use tripteron::{LegJoints, Tripteron, TripteronLeg, TripteronParams};
pub use vjm::Jacobians;
