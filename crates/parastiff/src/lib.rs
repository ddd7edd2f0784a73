//! # parastiff
//!
//! Elastostatic (stiffness) analysis of parallel manipulators: the 6×6 Cartesian stiffness
//! matrix and the platform deflection under load, by **Virtual Joint Modelling** (VJM) and
//! **Matrix Structural Analysis** (MSA), at one pose or over a whole workspace.
//!
//! The reference mechanism is the Tripteron of *"Stiffness analysis of the Tripteron parallel
//! manipulator"* (IEEE 2020), with the corrections of the project's SPEC (eq. 13, the sign of
//! eq. 8's `K₁₂`, eq. 33).
//!
//! ## Conventions
//! SI units (m, N, N·m, rad, Pa). Twists `t = [dx, dy, dz, rx, ry, rz]` and wrenches
//! `w = [fx, fy, fz, mx, my, mz]` are in the **global frame at the platform point**;
//! `K` maps twist to wrench, `w = K t`, and is symmetric positive definite at regular poses.
//!
//! ## Architecture
//! [`kinematics`] turns a mechanism and a platform point into [`PosedLeg`]s (every joint,
//! link and offset placed in the global frame). [`vjm`] and [`msa`] take posed legs and return
//! the 6×6 stiffness; they know nothing of the Tripteron. [`analysis`] and [`workspace`] build
//! deflections and parallel maps on top.
//!
//! # Example
//! ```
//! use parastiff::{Method, MsaSolver, Tripteron};
//! use nalgebra::Vector6;
//! let robot = Tripteron::default();                        // the paper's robot
//! let k = robot.stiffness([0.5, 0.5, 0.5], Method::Vjm)?;  // nalgebra Matrix6<f64>
//! let k_msa = robot.stiffness([0.5, 0.5, 0.5], Method::Msa(MsaSolver::Sparse))?;
//! assert!((k - k_msa).amax() < 1e-11 * k.amax());
//! let t = robot.deflection([0.5, 0.5, 0.5], Vector6::new(1000.0, 0.0, 0.0, 0.0, 0.0, 0.0), Method::Vjm)?;
//! assert!(t[0] > 0.0);                                     // it moves along the force
//! # Ok::<(), parastiff::Error>(())
//! ```
#![warn(missing_docs)]

pub mod analysis;
pub mod batch;
pub mod beam;
pub mod error;
mod interop;
pub mod kinematics;
pub mod leg;
pub mod material;
pub mod model;
pub mod msa;
pub mod names;
pub mod section;
pub mod spatial;
pub mod vjm;
pub mod workspace;

pub use analysis::{Method, WorstCase};
pub use beam::{Beam, PosedBeam, Rigidity};
pub use error::{Error, Result};
pub use kinematics::Mechanism;
pub use kinematics::planar::Elbow;
pub use kinematics::tripteron::{LegJoints, Tripteron, TripteronLeg, TripteronParams};
pub use leg::{Element, Joint, JointKind, PosedLeg};
pub use material::Material;
pub use model::{ChainItem, ChainJoint, IkSettings, LegModel, Model, WorkspaceBox};
pub use msa::MsaSolver;
pub use section::{Section, SectionProperties};
pub use vjm::Jacobians;
