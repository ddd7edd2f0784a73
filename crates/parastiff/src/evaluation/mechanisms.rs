//! The one-pose methods of the shipped mechanisms (`robot.stiffness(p, method)`, ...): thin
//! calls of [`analysis`], written once ([`one_pose_methods`]) for every mechanism type, here,
//! in the layer that knows [`Method`], so that the mechanisms below depend on no evaluation
//! (an inherent `impl` may live in any module of the type's crate).

use nalgebra::{Matrix6, Vector6};

use crate::error::Result;
use crate::evaluation::analysis::{self, WorstCase};
use crate::mechanism::kinematics::IntoPose;
use crate::mechanism::model::Model;
use crate::mechanism::tripteron::Tripteron;
use crate::method::Method;

/// The one-pose methods of a [`Mechanism`](crate::kinematics::Mechanism) type: the same
/// four, with the same documentation, for each (a new mechanism type adds one line below).
macro_rules! one_pose_methods {
    ($($mechanism:ty),+) => {$(
        impl $mechanism {
            /// The Cartesian stiffness `K` (6×6, N/m, N/rad, N·m/rad; global frame at the
            /// platform point) at `pose` (a pose, or a platform point in m with the default
            /// orientation), by `method` ([`analysis::stiffness`]).
            pub fn stiffness(&self, pose: impl IntoPose, method: Method) -> Result<Matrix6<f64>> {
                analysis::stiffness(self, pose, method)
            }

            /// The platform twist `t = K⁻¹ w` (m, rad) under the wrench `w` (N, N·m) at
            /// `pose`, by a Cholesky solve ([`analysis::deflection_at`]).
            pub fn deflection(
                &self,
                pose: impl IntoPose,
                wrench: Vector6<f64>,
                method: Method,
            ) -> Result<Vector6<f64>> {
                analysis::deflection_at(self, pose, &wrench, method)
            }

            /// The worst translational deflection (m) over all force directions of magnitude
            /// `force` (N) at `pose`: `force · λ_max(C_tt)` (`docs/conventions.md`), with the
            /// direction that attains it ([`analysis::worst_case_at`]).
            pub fn max_deflection(
                &self,
                pose: impl IntoPose,
                force: f64,
                method: Method,
            ) -> Result<WorstCase> {
                analysis::worst_case_at(self, pose, force, method)
            }

            /// The condition number of the stiffness at `pose`
            /// ([`analysis::condition_number`]).
            pub fn condition_number(&self, pose: impl IntoPose, method: Method) -> Result<f64> {
                analysis::condition_number_at(self, pose, method)
            }
        }
    )+};
}

one_pose_methods!(Tripteron, Model);
