//! The serial condensation `K_c = N (Nᵀ C N)⁻¹ Nᵀ` of posed legs, four legs to the lanes: the
//! one kernel of analytic VJM ([`crate::stiffness::vjm`], a beam as one piece) and of MSA's chain
//! path ([`crate::stiffness::msa`], a beam as its elements). The formulas are in `condense`.

mod beams;
mod condense;
// The a-priori bound of a condensation's rounding, which `passive` tests.
mod estimate;
// The passive-joint elimination, also VJM's matrix form of it (`vjm::eliminate_passive`).
pub(in crate::stiffness) mod passive;
mod sets;
mod sink;

pub(crate) use condense::{BeamPieces, condense_legs, condense_legs_verified, condense_serial};
pub(crate) use sets::condense_sets;
