//! Helpers shared by the parastiff benchmarks.
