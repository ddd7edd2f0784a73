//! Batch evaluation for any [`Mechanism`], written straight into caller-owned buffers.
//!
//! A batch is `N` rows (platform points, one wrench per row or one for all). Each quantity
//! (stiffness, compliance, deflection, …) writes its rows into caller-provided `&mut [f64]`
//! columns (e.g. a NumPy array's buffer), so no intermediate `Vec<Result<_>>` of the batch is
//! ever built. Per row, a [`RowStatus`] code records what happened; a failing row is NaN in
//! every column, and the first error (lowest row) is kept with the count of failing rows.
//!
//! Rows are evaluated in parallel (rayon) in chunks of [`CHUNK_ROWS`]. Within a chunk, the
//! stiffness quantities pose a block of rows at a time and condense their legs together, so that the
//! SIMD lanes of the condensation are filled across poses; each row is still bit for bit what
//! the per-pose API gives for it alone, with its own error. Chunks run in groups
//! whose size adapts so that one group takes about [`GROUP_TARGET`]. Between groups, on the
//! calling thread, the `cancel` hook is asked whether to stop (the Python bindings check for
//! Ctrl-C there); a cancelled batch returns [`Outcome::Cancelled`] and its buffers must be
//! discarded.
//!
//! # Example
//! ```
//! use parastiff::{Method, Tripteron, batch::{self, Outcome, RowStatus}};
//! let robot = Tripteron::default();
//! let points = [[0.5, 0.5, 0.5], [0.0, 0.0, 0.3]];
//! let mut k = vec![0.0; 36 * points.len()];
//! let mut status = vec![0u8; points.len()];
//! let outcome = batch::stiffness(&robot, &points, Method::Vjm, &mut k, &mut status, &mut || false)?;
//! let Outcome::Finished(summary) = outcome else { unreachable!() };
//! assert_eq!(status, [RowStatus::Ok as u8, RowStatus::Singular as u8]);
//! assert_eq!((summary.failed, summary.first_error.unwrap().0), (1, 1));
//! assert!(k[0] > 0.0 && k[36].is_nan());
//! # Ok::<(), parastiff::Error>(())
//! ```

use nalgebra::{Matrix6, Vector6};

use crate::error::{Error, Result};
use crate::evaluation::analysis;
use crate::mechanism::kinematics::Mechanism;
use crate::method::Method;
use crate::stiffness::verify::held;

mod chunks;
mod posing;
mod rows;
pub use chunks::{CHUNK_ROWS, Column, GROUP_TARGET, RowOut, run};
use chunks::{run_with, wrong_buffer};
pub(crate) use posing::{BLOCK_ROWS, Block, Posing};
pub use rows::{Oriented, PoseRows, ROTATION_TOLERANCE, Rotations, rotation_matrix};

/// What happened to one row of a batch, as stored in the status buffer (`as u8`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum RowStatus {
    /// The row's values are valid.
    Ok = 0,
    /// A leg cannot reach the pose ([`Error::Unreachable`]).
    Unreachable = 1,
    /// A leg is singular at the pose ([`Error::Singular`]), or the legs do not hold the
    /// platform there, or too weakly to resolve ([`Error::Unheld`]): a singularity of the
    /// mechanism, which no method or solver resolves.
    Singular = 2,
    /// The row's input is invalid: non-finite coordinate or wrench ([`Error::InvalidParameter`]).
    Invalid = 3,
    /// The computation failed at a regular pose (singular or ill-conditioned system, …).
    Failed = 4,
}

impl RowStatus {
    /// Every status, in code order (`ALL[code]`).
    pub const ALL: [RowStatus; 5] = [
        RowStatus::Ok,
        RowStatus::Unreachable,
        RowStatus::Singular,
        RowStatus::Invalid,
        RowStatus::Failed,
    ];

    /// The status of a row that failed with `error`.
    pub fn of(error: &Error) -> RowStatus {
        match error {
            Error::Unreachable { .. } => RowStatus::Unreachable,
            Error::Singular { .. } | Error::Unheld { .. } => RowStatus::Singular,
            Error::InvalidParameter { .. } => RowStatus::Invalid,
            _ => RowStatus::Failed,
        }
    }

    /// Its name: `"ok"`, `"unreachable"`, `"singular"`, `"invalid"` or `"failed"`.
    pub fn name(self) -> &'static str {
        match self {
            RowStatus::Ok => "ok",
            RowStatus::Unreachable => "unreachable",
            RowStatus::Singular => "singular",
            RowStatus::Invalid => "invalid",
            RowStatus::Failed => "failed",
        }
    }

    /// The status stored as `code`, if it is one.
    pub fn from_code(code: u8) -> Option<RowStatus> {
        RowStatus::ALL.get(usize::from(code)).copied()
    }
}

/// The failures of a finished batch.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// How many rows failed.
    pub failed: usize,
    /// The lowest failing row and its error.
    pub first_error: Option<(usize, Error)>,
}

/// How a batch ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Every row was evaluated (some may have failed; see their status).
    Finished(Summary),
    /// `cancel` returned `true`; the buffers hold a partial result and must be discarded.
    Cancelled,
}

/// Writes a 6×6 matrix row-major into the first 36 values of `out` (a plain transposed
/// copy of its column-major storage, fixed-size so the compiler unrolls and vectorises it).
fn write_matrix(m: &Matrix6<f64>, out: &mut [f64]) {
    let columns = &m.data.0;
    debug_assert!(out.len() >= 36, "a 6×6 row has 36 values");
    if let Some(out) = out.first_chunk_mut::<36>() {
        for r in 0..6 {
            for c in 0..6 {
                out[6 * r + c] = columns[c][r];
            }
        }
    }
}

/// A quantity of the stiffness with one output per row, computed by [`evaluate`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Quantity {
    /// `K`, 6×6 row-major (36 values per row).
    Stiffness,
    /// `C = K⁻¹` ([`analysis::compliance`]), 6×6 row-major (36 values per row).
    Compliance,
    /// The eigenvalues of `K`, ascending ([`analysis::eigenvalues`]; 6 values per row).
    Eigenvalues,
    /// `λ_max / λ_min` of `K` ([`analysis::checked_condition_number`]; 1 value per row).
    ConditionNumber,
}

impl Quantity {
    /// Every quantity.
    pub const ALL: [Quantity; 4] = [
        Quantity::Stiffness,
        Quantity::Compliance,
        Quantity::Eigenvalues,
        Quantity::ConditionNumber,
    ];

    /// The values per row.
    pub fn width(self) -> usize {
        match self {
            Quantity::Stiffness | Quantity::Compliance => 36,
            Quantity::Eigenvalues => 6,
            Quantity::ConditionNumber => 1,
        }
    }

    /// Writes this quantity of `k` (a `K` computed to `resolution`, which bounds the derived
    /// quantities' errors) into `out` (its [`width`](Self::width) values).
    fn write(self, k: &Matrix6<f64>, resolution: held::Resolution, out: &mut [f64]) -> Result<()> {
        match self {
            // Straight from the block into the output: no copy of `K` in between.
            Quantity::Stiffness => write_matrix(k, out),
            Quantity::Compliance => {
                write_matrix(&analysis::compliance_resolved(k, resolution)?, out);
            }
            Quantity::Eigenvalues => {
                let l = analysis::eigenvalues_resolved(k, resolution)?;
                out.copy_from_slice(l.as_slice());
            }
            Quantity::ConditionNumber => {
                out[0] = analysis::condition_number_resolved(k, resolution)?;
            }
        }
        Ok(())
    }
}

/// `quantity` at every point (its [`Quantity::width`] values per row into `out`): the one
/// batch engine of every per-row quantity of `K`.
///
/// # Example
/// ```
/// use parastiff::{Method, Tripteron, batch::{self, Outcome, Quantity}};
/// let points = [[0.5, 0.5, 0.5]];
/// let mut c = vec![0.0; Quantity::ConditionNumber.width()];
/// let mut status = [0u8];
/// let q = Quantity::ConditionNumber;
/// let robot = Tripteron::default();
/// let done = batch::evaluate(&robot, &points, Method::Vjm, q, &mut c, &mut status, &mut || false)?;
/// assert!(matches!(done, Outcome::Finished(_)) && c[0] >= 1.0);
/// # Ok::<(), parastiff::Error>(())
/// ```
pub fn evaluate<M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    mechanism: &M,
    points: &R,
    method: Method,
    quantity: Quantity,
    out: &mut [f64],
    status: &mut [u8],
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Outcome> {
    let mut cols = [Column::new(out, quantity.width())];
    let resolution = analysis::resolution_of(mechanism, method);
    stiffness_rows(
        mechanism,
        points,
        method,
        &mut cols,
        status,
        cancel,
        |_, k, o| quantity.write(k, resolution, o.column(0)),
    )
}

/// The stiffness `K` (6×6, row-major, 36 values per row) at every point:
/// [`evaluate`] of [`Quantity::Stiffness`].
pub fn stiffness<M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    mechanism: &M,
    points: &R,
    method: Method,
    out: &mut [f64],
    status: &mut [u8],
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Outcome> {
    evaluate(
        mechanism,
        points,
        method,
        Quantity::Stiffness,
        out,
        status,
        cancel,
    )
}

/// The compliance `C = K⁻¹` (36 values per row) at every point: [`evaluate`] of
/// [`Quantity::Compliance`].
pub fn compliance<M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    mechanism: &M,
    points: &R,
    method: Method,
    out: &mut [f64],
    status: &mut [u8],
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Outcome> {
    evaluate(
        mechanism,
        points,
        method,
        Quantity::Compliance,
        out,
        status,
        cancel,
    )
}

/// The eigenvalues of `K`, ascending (6 values per row): [`evaluate`] of
/// [`Quantity::Eigenvalues`].
pub fn eigenvalues<M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    mechanism: &M,
    points: &R,
    method: Method,
    out: &mut [f64],
    status: &mut [u8],
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Outcome> {
    evaluate(
        mechanism,
        points,
        method,
        Quantity::Eigenvalues,
        out,
        status,
        cancel,
    )
}

/// The condition number `λ_max / λ_min` of `K` (1 value per row): [`evaluate`] of
/// [`Quantity::ConditionNumber`].
pub fn condition_number<M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    mechanism: &M,
    points: &R,
    method: Method,
    out: &mut [f64],
    status: &mut [u8],
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Outcome> {
    evaluate(
        mechanism,
        points,
        method,
        Quantity::ConditionNumber,
        out,
        status,
        cancel,
    )
}

/// A per-row quantity of `width` values `f(K, out)`.
fn stiffness_rows<M, R, F>(
    mechanism: &M,
    points: &R,
    method: Method,
    columns: &mut [Column<'_>],
    status: &mut [u8],
    cancel: &mut dyn FnMut() -> bool,
    f: F,
) -> Result<Outcome>
where
    M: Mechanism + ?Sized,
    R: PoseRows + ?Sized,
    F: Fn(usize, &Matrix6<f64>, &mut RowOut<'_, '_>) -> Result<()> + Sync,
{
    let posing = Posing::new(mechanism, points, method);
    run_with(
        posing.rows(),
        columns,
        status,
        cancel,
        Block::default,
        |i, block, o| f(i, posing.stiffness_in_block(i, block)?, o),
    )
}

/// The outputs of [`worst_case`].
#[derive(Debug)]
pub struct WorstCaseOut<'a> {
    /// The deflection, m (1 value per row).
    pub deflection: &'a mut [f64],
    /// If given, the unit force direction that attains it (3 values per row).
    pub direction: Option<&'a mut [f64]>,
    /// If given, the twist under the worst force `force · direction`, m and rad (6 values per
    /// row), from the same factorisation of `K` ([`analysis::worst_case_with_twist`]).
    pub twist: Option<&'a mut [f64]>,
}

/// The worst-case translational deflection `force · λ_max(C_tt)`
/// ([`analysis::worst_case_deflection`]) and, if asked, its unit force direction and the twist
/// under that force: one posing, one `K` and one factorisation per row.
pub fn worst_case<M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    mechanism: &M,
    points: &R,
    force: f64,
    method: Method,
    out: WorstCaseOut<'_>,
    status: &mut [u8],
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Outcome> {
    let mut cols = vec![Column::new(out.deflection, 1)];
    let direction = out.direction.map(|d| {
        cols.push(Column::new(d, 3));
        cols.len() - 1
    });
    let twist = out.twist.map(|t| {
        cols.push(Column::new(t, 6));
        cols.len() - 1
    });
    let resolution = analysis::resolution_of(mechanism, method);
    stiffness_rows(
        mechanism,
        points,
        method,
        &mut cols,
        status,
        cancel,
        |_, k, o| {
            let w = match twist {
                Some(c) => {
                    let (w, t) = analysis::worst_case_with_twist_resolved(k, force, resolution)?;
                    o.column(c).copy_from_slice(t.as_slice());
                    w
                }
                None => analysis::worst_case_resolved(k, force, resolution)?,
            };
            o.column(0)[0] = w.deflection;
            if let Some(c) = direction {
                o.column(c).copy_from_slice(w.direction.as_slice());
            }
            Ok(())
        },
    )
}

/// The wrenches of a deflection batch.
#[derive(Debug, Clone, Copy)]
pub enum Wrenches<'a> {
    /// One wrench `[fx, fy, fz, mx, my, mz]` (N, N·m) for every row.
    One([f64; 6]),
    /// One wrench per row.
    PerRow(&'a [[f64; 6]]),
}

/// Deflection twists `t = K⁻¹ w` ([`analysis::deflection`], 6 values per row).
///
/// Rows: one per point; with one point and [`Wrenches::PerRow`], one per wrench (the
/// stiffness is then computed once). Errors if both have several rows of different counts.
pub fn deflection<M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    mechanism: &M,
    points: &R,
    wrenches: Wrenches<'_>,
    method: Method,
    out: &mut [f64],
    status: &mut [u8],
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Outcome> {
    let wrench = |i: usize| match wrenches {
        Wrenches::One(w) => Vector6::from(w),
        Wrenches::PerRow(ws) => Vector6::from(ws[i]),
    };
    let mut cols = [Column::new(out, 6)];
    let resolution = analysis::resolution_of(mechanism, method);
    match wrenches {
        Wrenches::PerRow(ws) if points.rows() == 1 => {
            // One pose, many wrenches: one stiffness, one Cholesky solve per wrench.
            let k = Posing::new(mechanism, points, method).stiffness(0, &mut Vec::new());
            run(ws.len(), &mut cols, status, cancel, |i, _, o| {
                let k = k.as_ref().map_err(Clone::clone)?;
                let t = analysis::deflection_resolved(k, &wrench(i), resolution)?;
                o.column(0).copy_from_slice(t.as_slice());
                Ok(())
            })
        }
        Wrenches::PerRow(ws) if ws.len() != points.rows() => {
            Err(wrong_buffer("wrenches", ws.len()))
        }
        _ => {
            // The factor of each row's verification solves its twist too.
            let posing = Posing::loaded(mechanism, points, method, wrenches);
            run_with(
                posing.rows(),
                &mut cols,
                status,
                cancel,
                Block::default,
                |i, block, o| {
                    let t = posing.deflection_in_block(i, block)?;
                    o.column(0).copy_from_slice(t.as_slice());
                    Ok(())
                },
            )
        }
    }
}

/// The status of every pose alone (posing the legs, no stiffness): `ok`, `unreachable`,
/// `singular` or `invalid` (non-finite coordinates).
pub fn status<M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    mechanism: &M,
    points: &R,
    status: &mut [u8],
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Outcome> {
    // Posing only: the method is not used.
    let posing = Posing::new(mechanism, points, Method::default());
    run(posing.rows(), &mut [], status, cancel, |i, legs, _| {
        posing.pose(i, legs)
    })
}
