//! Matrix Structural Analysis (paper §V, eqs. 16–39).
//!
//! Each posed leg becomes the paper's aggregated system
//!
//! ```text
//! [A B] [W_ag ; Δt_ag]   [0    ]
//! [C D] [Δt_e       ] = [W_ext]            (eq. 38)
//! ```
//!
//! generated element by element ([`assembly`]), and is condensed to the leg's Cartesian
//! stiffness `K_leg = D − C A⁻¹ B` (eq. 39); the mechanism's stiffness is the sum over legs.
//! Two interchangeable solvers factor `A`: a dense LU ([`MsaSolver::Dense`]) and a sparse LU
//! whose symbolic analysis is cached per leg structure ([`MsaSolver::Sparse`]); a third,
//! equivalent path condenses the serial leg node by node on the stack ([`MsaSolver::Chain`]).
//! Only posed legs are seen here.

pub mod assembly;
mod chain;
mod dense;
mod refine;
mod sparse;

use nalgebra::{DMatrix, Matrix6};

pub use assembly::{Signature, node_count, system_size};

use crate::error::{Error, Result};
use crate::leg::PosedLeg;

/// The linear solver MSA uses for `A⁻¹ B`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum MsaSolver {
    /// Dense LU with partial pivoting (faer), `O(m³)` in the system size `m`.
    #[default]
    Dense,
    /// Sparse LU (faer), symbolic analysis reused across poses with the same leg structure.
    Sparse,
    /// Serial-chain condensation (node-by-node block elimination, module `chain`):
    /// the fastest path, `O(N)` on the stack; tested equal to the LU paths.
    Chain,
}

/// One leg's MSA Cartesian stiffness `K_leg` (6×6).
///
/// [`MsaSolver::Sparse`] reuses a process-wide symbolic analysis per leg structure
/// ([`Signature`]; see [`cached_structures`]).
pub fn leg_stiffness(leg: &PosedLeg, solver: MsaSolver) -> Result<Matrix6<f64>> {
    match solver {
        MsaSolver::Dense => dense::leg_stiffness(leg),
        MsaSolver::Sparse => sparse::leg_stiffness(leg),
        MsaSolver::Chain => chain::leg_stiffness(leg),
    }
}

/// The mechanism's MSA Cartesian stiffness `K = Σ K_leg` (6×6).
pub fn stiffness(legs: &[PosedLeg], solver: MsaSolver) -> Result<Matrix6<f64>> {
    legs.iter().try_fold(Matrix6::zeros(), |k, leg| {
        Ok(k + leg_stiffness(leg, solver)?)
    })
}

/// Number of sparse symbolic analyses held by the process-wide cache: one per distinct leg
/// structure ([`Signature`]) solved by [`MsaSolver::Sparse`] so far.
pub fn cached_structures() -> usize {
    sparse::cached_structures()
}

/// Number of sparse symbolic analyses done for the leg structure `signature` in this process
/// (0 before its first sparse solve, then 1: later solves reuse it).
pub fn symbolic_analyses(signature: &Signature) -> usize {
    sparse::analyses_of(signature)
}

/// The blocks `(A, B, C, D)` of a leg's aggregated system (eq. 38), for inspection:
/// `A` is `m×m` with `m = 12N − 6` (102 for a Tripteron leg), `B` `m×6`, `C` `6×m`, `D` 6×6.
pub fn aggregated_system(
    leg: &PosedLeg,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    struct Full(DMatrix<f64>);
    impl assembly::Sink for Full {
        fn add(&mut self, row: usize, col: usize, value: f64) {
            self.0[(row, col)] += value;
        }
    }
    let n = 12 * node_count(leg);
    let m = n - 6;
    let mut full = Full(DMatrix::zeros(n, n));
    assembly::assemble(leg, &mut full, 1.0);
    let f = full.0;
    (
        f.view((0, 0), (m, m)).into_owned(),
        f.view((0, m), (m, 6)).into_owned(),
        f.view((m, 0), (6, m)).into_owned(),
        f.view((m, m), (6, 6)).into_owned(),
    )
}

/// Rejects a result that a (numerically) singular solve made non-finite.
fn finite_or_singular(k: Matrix6<f64>, method: &'static str) -> Result<Matrix6<f64>> {
    if k.iter().all(|v| v.is_finite()) {
        Ok(k)
    } else {
        Err(Error::SingularSystem {
            method,
            detail: "non-finite stiffness (singular A)",
        })
    }
}
