//! Numeric helpers, layer 1: the SIMD lanes the kernels are written over, compensated sums, a
//! one-comparison maximum, the equilibration of a 6×6 factorisation, faer ↔ nalgebra, the
//! fallible allocation of the LU solvers' buffers, and the small-displacement spatial algebra of
//! twists and wrenches. No mechanics above [`crate::error`].

pub(crate) mod compensated;
pub(crate) mod equilibration;
pub(crate) mod interop;
pub(crate) mod lane;
pub(crate) mod larger;
pub(crate) mod memory;
pub mod spatial;
// The unit tests' random inputs, in test builds only (no part of the API).
#[cfg(test)]
pub(crate) mod test_rng;
