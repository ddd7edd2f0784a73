//! Stiffness methods, layer 3: posed legs in, a verified 6×6 Cartesian stiffness out. They know
//! nothing of the mechanism that posed the legs.
//!
//! - [`verify`]: the checks every returned stiffness passes (lowest: the others call it);
//! - `condensation`: the serial condensation of legs in lanes, shared by analytic VJM and
//!   MSA's chain path;
//! - [`vjm`]: Virtual Joint Modelling (analytic and finite-difference Jacobians);
//! - [`msa`]: Matrix Structural Analysis (dense, sparse and chain solvers).

pub(crate) mod condensation;
pub mod msa;
pub mod verify;
pub mod vjm;
