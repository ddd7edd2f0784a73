//! Mechanisms, layer 4: what turns a platform pose into posed legs.
//!
//! - [`kinematics`]: the [`Mechanism`](kinematics::Mechanism) trait, serial chains
//!   ([`kinematics::leg_model`]) with their forward kinematics and numerical IK, and the planar
//!   two-link closed form;
//! - [`model`]: the [`Model`](model::Model) of a model file, with its legs compiled for the IK;
//! - [`tripteron`]: the closed-form Tripteron (and its equivalent `Model`).
//!
//! Above the stiffness methods only for their subdivision limit
//! ([`MAX_ELEMENTS_PER_LINK`](crate::stiffness::msa::MAX_ELEMENTS_PER_LINK)), which mechanisms
//! check when they are built.

pub mod kinematics;
pub mod model;
pub mod tripteron;
