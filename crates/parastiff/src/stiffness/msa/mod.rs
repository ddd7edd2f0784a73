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
//! [`MsaSolver::Auto`] (the default) takes the chain condensation for serial legs.
//! Only posed legs are seen here.
//!
//! # Accuracy, per solver
//!
//! - **Chain** (and VJM, which it equals algebraically) sums well-conditioned 6×6 element
//!   compliances: round-off level (≲ 1e-13 relative) at any `elements_per_link` and down to
//!   the singularity tolerance of a fold.
//! - **Dense / Sparse** solve the paper's aggregated system, whose `A` carries the
//!   rounding of its assembled entries into `K = D − C A⁻¹ B` amplified by the
//!   componentwise condition of the condensation (refinement cannot undo it: the solve is
//!   refined once with a compensated residual, yet the error stays). A first-order
//!   componentwise bound `4ε |C A⁻¹| |A| |A⁻¹ B|` overestimates the actual error 500 to
//!   6·10⁵ times here, so the a-posteriori estimate is instead the distance of the LU
//!   result to the chain condensation of the same (serial) leg, an independent,
//!   round-off-accurate formulation costing `O(N)`;
//!   [`crate::evaluation::analysis::stiffness_of_legs`] raises [`Error::IllConditioned`] when it
//!   exceeds [`crate::stiffness::verify::ACCURACY_BOUND`] relative to `max |K|`.
//!   Measured against the chain path at the cube centre of the paper's robot: 1.5e-14 at one
//!   element per link, 1.8e-13 at 10, 3.1e-12 at 30, 6.6e-11 at 100, 1e-6 at 300. Near a
//!   folded leg the error grows like `1/sin² q₂`: 4.6e-14 at 0.3 m from the fold of the
//!   paper's Z leg, 7.2e-12 at 0.03, 3.3e-11 at 1e-2, 8.7e-9 at 1e-3, 1.9e-3 at 1.5e-6; near
//!   the stretched one alike (1.1e-11 at 1e-4 m inside the boundary, 1.3e-6 at 1e-9). There the
//!   verification fires and the LU paths raise instead of returning the number; the chain
//!   path (and VJM) stay at round-off.
//!   [`MAX_ELEMENTS_PER_LINK`] caps the subdivision everywhere.

pub mod assembly;
mod chain;
pub(crate) mod confirm;
mod dense;
pub(crate) mod refine;
mod sparse;

use nalgebra::{DMatrix, Matrix6};

use crate::structure::leg::Element;

pub use assembly::{Signature, node_count, system_size};

use crate::error::{Error, Result};
use crate::structure::leg::PosedLeg;

/// [`MAX_ELEMENTS_PER_LINK`] as a literal, so that the `&'static str` reasons of
/// [`Error::InvalidParameter`] can `concat!` it: the number is written once.
macro_rules! max_elements_per_link {
    () => {
        30
    };
}

/// The largest number of beam elements per flexible link the MSA solvers accept.
///
/// The LU paths lose accuracy as links are split: the error against the exact chain path at
/// the cube centre of the paper's robot is 1.5e-14 at 1 element, 1.8e-13 at 10, 3.1e-12 at
/// 30, 1.2e-11 at 60, 6.6e-11 at 100 and 1e-6 at 300 (dense and sparse alike); 30 keeps
/// them within the verification bound ([`crate::stiffness::verify::ACCURACY_BOUND`]) with a margin
/// at ordinary poses. The chain path is exact at any subdivision, which never changes the result of
/// an Euler–Bernoulli model anyway. Larger values are an [`Error::InvalidParameter`] (also for the
/// loop lengths, sizes and allocations derived from it).
pub const MAX_ELEMENTS_PER_LINK: usize = max_elements_per_link!();

/// The reason of a subdivision beyond [`MAX_ELEMENTS_PER_LINK`].
pub(crate) const SUBDIVISION_REASON: &str = concat!(
    "exceeds MAX_ELEMENTS_PER_LINK (",
    max_elements_per_link!(),
    "), beyond which the MSA solvers are not known to be accurate"
);

/// The solver enum, re-exported where it was defined first (`parastiff::msa::MsaSolver`).
pub use crate::method::MsaSolver;

/// A condensed stiffness with an a-posteriori estimate of its absolute error (largest
/// entry): for the LU paths its distance to the chain condensation of the same legs (see
/// the module docs); 0 for the chain path, which is round-off accurate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimated {
    /// The stiffness.
    pub k: Matrix6<f64>,
    /// A bound on `max |K − K_exact|` (same units as `k`).
    pub error: f64,
}

/// Checks that no beam of `leg` is split into more than [`MAX_ELEMENTS_PER_LINK`]
/// elements, so that every size and loop length derived from it is bounded.
pub(crate) fn check_subdivision(leg: &PosedLeg) -> Result<()> {
    for e in &leg.elements {
        if let Element::Beam(b) = e
            && b.elements > MAX_ELEMENTS_PER_LINK
        {
            return Err(Error::InvalidParameter {
                name: "elements_per_link",
                value: b.elements as f64,
                reason: SUBDIVISION_REASON,
            });
        }
    }
    Ok(())
}

/// One leg's MSA Cartesian stiffness `K_leg` (6×6) with its error bound.
///
/// [`MsaSolver::Sparse`] reuses a process-wide symbolic analysis per leg structure
/// ([`Signature`]; see [`cached_structures`]). Errors with [`Error::InvalidParameter`] if a beam is split into more than
/// [`MAX_ELEMENTS_PER_LINK`] elements.
pub fn leg_stiffness_estimated(leg: &PosedLeg, solver: MsaSolver) -> Result<Estimated> {
    check_subdivision(leg)?;
    if solver.resolved() == MsaSolver::Chain {
        return Ok(Estimated {
            k: chain::leg_stiffness(leg)?,
            error: 0.0,
        });
    }
    // The a-posteriori check of an LU result: its distance to the serial condensation of
    // the same leg, which is round-off accurate and costs O(N) next to the LU's O(m^1.5..3).
    // A reference refused as ill-conditioned keeps its own name (msa-chain): its message
    // says that the condensation is every method's reference, which no solver replaces.
    let reference = chain::leg_stiffness(leg).map_err(|e| match e {
        Error::IllConditioned { .. } => e,
        e => for_method(e, crate::method::Method::Msa(solver)),
    })?;
    let check = |k: Matrix6<f64>| Estimated {
        k,
        error: (k - reference).amax(),
    };
    let accurate = |e: &Estimated| e.error <= crate::stiffness::verify::ACCURACY_BOUND * e.k.amax();
    match solver.resolved() {
        MsaSolver::Sparse => Ok(check(sparse::leg_stiffness(leg)?)),
        _ => match dense::leg_stiffness(leg, false).map(check) {
            Ok(e) if accurate(&e) => Ok(e),
            // Retry on a balanced matrix; keep the better of the two (or the first error).
            first => match (first, dense::leg_stiffness(leg, true).map(check)) {
                (Ok(a), Ok(b)) => Ok(if b.error < a.error { b } else { a }),
                (Err(_), Ok(b)) => Ok(b),
                (a, Err(_)) => a,
            },
        },
    }
}

/// `error` of the chain reference as an error of `method`, the LU path the caller asked for:
/// its cause is kept, but a user who asked for `msa-dense` must not read `msa-chain`.
pub(crate) fn for_method(error: Error, method: crate::method::Method) -> Error {
    match error {
        Error::SingularSystem { detail, .. } => Error::SingularSystem {
            method: Some(method),
            detail,
        },
        Error::IllConditioned {
            estimate, bound, ..
        } => Error::IllConditioned {
            method,
            estimate,
            bound,
        },
        other => other,
    }
}

/// One leg's MSA Cartesian stiffness `K_leg` (6×6), rejected with
/// [`Error::IllConditioned`] when its error bound exceeds
/// [`crate::stiffness::verify::ACCURACY_BOUND`] relative to its largest entry (a leg's `K` is only
/// semi-definite, so no Cholesky here).
pub fn leg_stiffness(leg: &PosedLeg, solver: MsaSolver) -> Result<Matrix6<f64>> {
    let e = leg_stiffness_estimated(leg, solver)?;
    crate::stiffness::verify::accuracy(
        e.k.amax(),
        e.error,
        crate::method::Method::Msa(solver),
        crate::stiffness::verify::ACCURACY_BOUND,
    )?;
    Ok(e.k)
}

/// The mechanism's MSA Cartesian stiffness `K = Σ K_leg` (6×6) with the sum of the legs'
/// error bounds, unverified ([`stiffness`] verifies it).
pub fn stiffness_estimated(legs: &[PosedLeg], solver: MsaSolver) -> Result<Estimated> {
    if solver.resolved() == MsaSolver::Chain {
        // The first failing leg's error, as one leg at a time: the legs before a leg that
        // fails the subdivision check are condensed first.
        let checked = legs.iter().position(|l| check_subdivision(l).is_err());
        let k = chain::stiffness(&legs[..checked.unwrap_or(legs.len())])?;
        if let Some(i) = checked {
            check_subdivision(&legs[i])?;
        }
        return Ok(Estimated { k, error: 0.0 });
    }
    legs.iter().try_fold(
        Estimated {
            k: Matrix6::zeros(),
            error: 0.0,
        },
        |sum, leg| {
            let e = leg_stiffness_estimated(leg, solver)?;
            Ok(Estimated {
                k: sum.k + e.k,
                error: sum.error + e.error,
            })
        },
    )
}

/// The mechanism's MSA Cartesian stiffness `K = Σ K_leg` (6×6), verified
/// ([`crate::stiffness::verify::stiffness`]).
pub fn stiffness(legs: &[PosedLeg], solver: MsaSolver) -> Result<Matrix6<f64>> {
    let e = stiffness_estimated(legs, solver)?;
    crate::stiffness::verify::stiffness(e.k, e.error, crate::method::Method::Msa(solver))
}

/// [`stiffness`] of each leg set into `out[j]` (the `out[j]` of a set that is `None` must be an
/// error, which is left as it is);
/// with the chain solver, the legs of all the sets are condensed together (the same bits), and
/// the verification's factor solves `solves`' twists, as VJM's does (so that a deflection map
/// factorises `K` once); the other solvers leave `solves` as it is.
pub(crate) fn stiffness_of_sets(
    sets: &[Option<&[PosedLeg]>],
    solver: MsaSolver,
    out: &mut [Result<Matrix6<f64>>],
    solves: Option<&mut crate::stiffness::verify::Solves<'_>>,
) {
    if solver.resolved() == MsaSolver::Chain {
        chain::stiffness_of_sets(sets, out);
        let method = crate::method::Method::Msa(solver);
        crate::stiffness::verify::stiffnesses_solving(out, 0.0, method, solves);
        return;
    }
    for (set, k) in sets.iter().zip(out) {
        if let Some(legs) = set {
            *k = stiffness(legs, solver);
        }
    }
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
///
/// # Panics
/// If a beam is split into more than [`MAX_ELEMENTS_PER_LINK`] elements (the matrix would
/// not fit in memory; the solvers return an error instead).
pub fn aggregated_system(
    leg: &PosedLeg,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    struct Full(DMatrix<f64>);
    impl assembly::Sink for Full {
        fn add(&mut self, row: usize, col: usize, value: f64) {
            self.0[(row, col)] += value;
        }
    }
    assert!(
        check_subdivision(leg).is_ok(),
        "elements_per_link > MAX_ELEMENTS_PER_LINK"
    );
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
fn finite_or_singular(k: Matrix6<f64>, method: crate::method::Method) -> Result<Matrix6<f64>> {
    if k.iter().all(|v| v.is_finite()) {
        Ok(k)
    } else {
        Err(Error::SingularSystem {
            method: Some(method),
            detail: "non-finite stiffness (singular A)",
        })
    }
}
