//! The one place that turns the rows of a batch into posed legs of a mechanism.

use nalgebra::{Matrix6, UnitQuaternion};

use super::PoseRows;
use crate::analysis::{Method, stiffness_of_legs};
use crate::error::Result;
use crate::kinematics::Mechanism;
use crate::leg::PosedLeg;

/// A mechanism with the rows of one batch: row `i` posed, or its stiffness.
///
/// The mechanism's [`default_orientation`](Mechanism::default_orientation) (what a bare point
/// stands for) is asked once per batch, not once per row: for a model it is a roll–pitch–yaw
/// conversion, and a mechanism may compute it however it likes.
pub(crate) struct Posing<'a, M: ?Sized, R: ?Sized> {
    mechanism: &'a M,
    rows: &'a R,
    orientation: UnitQuaternion<f64>,
}

impl<'a, M: Mechanism + ?Sized, R: PoseRows + ?Sized> Posing<'a, M, R> {
    /// `rows` of `mechanism`, its default orientation taken now.
    pub(crate) fn new(mechanism: &'a M, rows: &'a R) -> Self {
        Posing {
            mechanism,
            rows,
            orientation: mechanism.default_orientation(),
        }
    }

    /// The number of rows.
    pub(crate) fn rows(&self) -> usize {
        self.rows.rows()
    }

    /// Poses the legs of row `i` into `legs`.
    pub(crate) fn pose(&self, i: usize, legs: &mut Vec<PosedLeg>) -> Result<()> {
        let pose = self.rows.pose(i, &self.orientation);
        self.mechanism.pose_legs_into(&pose, legs)
    }

    /// Row `i`'s stiffness by `method` (verified, see [`stiffness_of_legs`]); `legs` is
    /// scratch.
    pub(crate) fn stiffness(
        &self,
        i: usize,
        method: Method,
        legs: &mut Vec<PosedLeg>,
    ) -> Result<Matrix6<f64>> {
        self.pose(i, legs)?;
        stiffness_of_legs(legs, method)
    }
}
