//! Evaluation, layer 5 (the top): the one layer that dispatches on [`Method`](crate::Method).
//!
//! - [`analysis`]: stiffness, deflection, worst case and condition number at one pose;
//! - [`batch`]: the batch engine behind maps and the bindings (rows of poses, in parallel);
//! - [`workspace`]: stiffness and deflection maps over grids of poses;
//! - [`names`]: the method and solver names of the front ends;
//! - `mechanisms`: the one-pose convenience methods of [`Tripteron`](crate::Tripteron) and
//!   [`Model`](crate::Model) (`robot.stiffness(p, method)`), defined here so that the
//!   mechanisms do not depend on their evaluation.

pub mod analysis;
pub mod batch;
mod mechanisms;
pub mod names;
pub mod workspace;
