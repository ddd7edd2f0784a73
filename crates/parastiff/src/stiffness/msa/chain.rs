//! MSA by serial-chain condensation: the aggregated system of a leg eliminated node by node.
//!
//! In a serial leg every internal node joins exactly two elements. Eliminating a node's
//! unknowns (`W_n`, `Δt_n`) from the aggregated system replaces the two elements by one
//! equivalent element; repeating this from the ground to the platform reduces the whole leg
//! to
//!
//! - a compliance at the platform point, `C = Σ_e D_e C_e D_eᵀ` over the elastic elements,
//!   where `C_e` is the element's own compliance with its proximal node held — `K₂₂⁻¹` of each
//!   (sub-)beam element, `s sᵀ/k` of an elastic joint — and `D_e = D(P − node_e)` moves it to
//!   the platform point (eq. 19); rigid links only move points, so they add nothing;
//! - the unit twists of the passive joints at the platform point, along which the
//!   constraint rows `sᵀ W = 0` (eq. 30) let the leg move freely; their elimination is the
//!   projection `K = K⁰ − K⁰ J_q (J_qᵀ K⁰ J_q)⁺ J_qᵀ K⁰`, `K⁰ = C⁻¹`.
//!
//! This gives the same `K = D − C A⁻¹ B` as the dense and sparse paths (tested equal, also
//! with links split into many beam elements), in `O(N)` fixed-size 6×6 work, on the stack.
//! It coincides algebraically with VJM, which is why the two models agree.

use nalgebra::Matrix6;

use crate::error::{Error, Result};
use crate::stiffness::condensation::{BeamPieces, condense_legs, condense_serial, condense_sets};
use crate::structure::leg::PosedLeg;

/// One leg's stiffness by node-by-node condensation.
pub(crate) fn leg_stiffness(leg: &PosedLeg) -> Result<Matrix6<f64>> {
    condense_serial(leg, ElementPieces).map_err(named)
}

/// `K = Σ K_leg` of the legs by node-by-node condensation (several legs at once).
pub(crate) fn stiffness(legs: &[PosedLeg]) -> Result<Matrix6<f64>> {
    condense_legs(legs, ElementPieces).map_err(named)
}

/// `K` of each leg set into `out[j]` (`None` sets are left as they are), all the sets' legs
/// condensed together: the same bits and errors as [`super::stiffness_estimated`] of each set
/// alone (the first leg failing [`super::check_subdivision`] ends its set's legs).
pub(crate) fn stiffness_of_sets(sets: &[Option<&[PosedLeg]>], out: &mut [Result<Matrix6<f64>>]) {
    condense_sets(sets, ElementPieces, super::check_subdivision, named, out);
}

/// The condensation's error under this method's name: the caller asked for msa-chain, so
/// keep the cause and name the method.
fn named(e: Error) -> Error {
    super::for_method(
        e,
        crate::method::Method::Msa(crate::method::MsaSolver::Chain),
    )
}

/// One piece per beam element (at least one), each contributing its `K₂₂⁻¹` (local) at its
/// distal node: `K₂₂⁻¹` of
/// an element of length `L/n` is exactly its cantilever tip compliance, taken in closed form
/// ([`crate::structure::beam::Beam::tip_compliance_terms`]; tested equal to the Cholesky inverse of
/// `K₂₂` at random beams). Definiteness is checked by the condensation itself, for VJM and
/// the chain alike.
#[derive(Clone, Copy)]
struct ElementPieces;

impl BeamPieces for ElementPieces {
    fn pieces(&self, elements: usize) -> usize {
        elements.max(1)
    }

    fn confirm(&self, leg: &PosedLeg, k: Matrix6<f64>, estimate: f64) -> Result<Matrix6<f64>> {
        super::confirm::confirmed(leg, k, estimate)
    }
}
