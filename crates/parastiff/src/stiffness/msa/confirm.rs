//! A second opinion on a serial condensation whose a-priori error estimate exceeds the
//! accuracy bound: the leg's MSA by dense LU, an independent formulation (the aggregated
//! system of every node, not the condensation's running 6×6 compliance).
//!
//! The estimate is a worst case, reached only when the rounding of the restricted compliance
//! lines up with its softest direction: a polymer 3-UPU (E = 2.1 GPa, 10 mm struts) was
//! refused at 2.7e-11 where exact arithmetic puts both formulations within 1e-13
//! (`tests/test_issue_condensation_bound.py`). Two independent formulations that agree to
//! the bound are kept; the condensation's own bits are returned.

use nalgebra::Matrix6;

use crate::error::{Error, Result};
use crate::stiffness::verify::ACCURACY_BOUND;
use crate::structure::leg::PosedLeg;

/// `k` (the condensation of `leg`, a-priori estimate `estimate`) if the dense LU of the
/// same leg, plain or balanced, is within [`ACCURACY_BOUND`] of it, every entry relative to
/// its own scale `√(k_rr k_cc)` as the a-priori estimate is; otherwise
/// [`Error::IllConditioned`] with the measured distance (or `estimate` if the LU itself
/// fails; [`Error::OutOfMemory`] if it has no room).
#[cold]
#[inline(never)] // the rare path, kept out of the condensation kernels
pub(crate) fn confirmed(leg: &PosedLeg, k: Matrix6<f64>, estimate: f64) -> Result<Matrix6<f64>> {
    let mut distance = f64::INFINITY;
    for balanced in [false, true] {
        match super::dense::leg_stiffness(leg, balanced) {
            Ok(reference) => {
                distance = distance.min(scaled_distance(&k, &reference));
                if distance <= ACCURACY_BOUND {
                    return Ok(k);
                }
            }
            Err(e @ Error::OutOfMemory { .. }) => return Err(e),
            Err(_) => {}
        }
    }
    Err(Error::IllConditioned {
        method: crate::method::Method::Vjm,
        estimate: if distance.is_finite() {
            distance
        } else {
            estimate
        },
        bound: ACCURACY_BOUND,
    })
}

/// `max |a_rc − b_rc| / √(a_rr a_cc)` (infinite where a difference meets a zero scale).
fn scaled_distance(a: &Matrix6<f64>, b: &Matrix6<f64>) -> f64 {
    let mut largest = 0.0f64;
    for r in 0..6 {
        for c in 0..6 {
            let difference = (a[(r, c)] - b[(r, c)]).abs();
            if difference > 0.0 {
                largest = largest.max(difference / (a[(r, r)] * a[(c, c)]).sqrt());
            }
        }
    }
    largest
}
