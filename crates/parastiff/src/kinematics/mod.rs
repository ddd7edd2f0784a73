//! Kinematics: mechanisms turn a platform pose into [`PosedLeg`]s.
//!
//! A [`Mechanism`] is anything that can place its legs in the global frame for a platform
//! point. The stiffness methods ([`crate::vjm`], [`crate::msa`]) and the analyses
//! ([`crate::analysis`], [`crate::workspace`]) work on any mechanism through this trait.

pub mod planar;
pub mod tripteron;

use nalgebra::Point3;

use crate::error::Result;
use crate::leg::PosedLeg;
use crate::msa::SymbolicCache;

/// A parallel mechanism with a point platform that keeps a fixed orientation.
pub trait Mechanism: Sync {
    /// Places every leg in the global frame for the platform point `p` (m), writing them into
    /// `legs` (cleared first, so its allocations can be reused across poses).
    ///
    /// Errors for unreachable or singular poses and non-finite `p`.
    fn pose_legs_into(&self, p: &Point3<f64>, legs: &mut Vec<PosedLeg>) -> Result<()>;

    /// The sparse-MSA symbolic analyses of this mechanism's legs.
    fn symbolic_cache(&self) -> &SymbolicCache;

    /// The posed legs at platform point `p` (m).
    fn pose_legs(&self, p: &Point3<f64>) -> Result<Vec<PosedLeg>> {
        let mut legs = Vec::new();
        self.pose_legs_into(p, &mut legs)?;
        Ok(legs)
    }
}
