//! Workspace maps: many poses at once, in parallel (rayon), failures reported per pose.
//!
//! The Rust-friendly front of [`crate::evaluation::batch`]: the same rows ([`PoseRows`]: poses
//! [`Isometry3`](nalgebra::Isometry3), points `[f64; 3]` or [`Point3`] with the mechanism's
//! default orientation, [`Oriented`](crate::evaluation::batch::Oriented) points) posed the same
//! way, but every map returns one `Result` per row, in input order, instead of writing caller-owned
//! buffers and status codes. A singular or unreachable pose yields its error in place and never
//! aborts the map. Each worker reuses its own leg buffers, so the per-pose loop does not reallocate
//! them. (Per-row wrenches, compliance, eigenvalues and condition numbers:
//! [`crate::evaluation::batch`].)

use nalgebra::{Matrix6, Point3, Vector6};
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::evaluation::analysis::{self, WorstCase};
use crate::evaluation::batch::{BLOCK_ROWS, Block, PoseRows, Posing, Wrenches};
use crate::mechanism::kinematics::Mechanism;
use crate::method::Method;

/// Evaluates `f(K)` at every pose, in parallel; `K` is the stiffness by `method`.
///
/// Rows are posed as in [`crate::evaluation::batch`] (same [`PoseRows`], the default orientation
/// taken once); this keeps every row's own error where the batch keeps a status code.
pub fn map_stiffness<M, R, T, F>(mechanism: &M, poses: &R, method: Method, f: F) -> Vec<Result<T>>
where
    M: Mechanism + ?Sized,
    R: PoseRows + ?Sized,
    T: Send,
    F: Fn(&Matrix6<f64>) -> Result<T> + Sync,
{
    let posing = Posing::new(mechanism, poses, method);
    map_rows(posing.rows(), |i, block| {
        posing.stiffness_in_block(i, block).and_then(&f)
    })
}

/// `row(i, block)` of every row `i < rows`, in parallel, into one `Vec` in row order.
fn map_rows<T, F>(rows: usize, row: F) -> Vec<Result<T>>
where
    T: Send,
    F: Fn(usize, &mut Block) -> Result<T> + Sync,
{
    // Written in place, whole blocks per work item (no block is evaluated by two workers, and
    // the results are not gathered and copied again).
    let mut out: Vec<Result<T>> = (0..rows).map(|_| Err(pending())).collect();
    out.par_chunks_mut(BLOCK_ROWS)
        .enumerate()
        .for_each_init(Block::default, |block, (b, rows)| {
            for (k, r) in rows.iter_mut().enumerate() {
                *r = row(b * BLOCK_ROWS + k, block);
            }
        });
    out
}

/// What a row of a map holds until it is evaluated (every row is).
fn pending() -> Error {
    Error::Internal {
        detail: "a row of the map was not evaluated",
    }
}

/// Stiffness matrices (6×6) at every point.
///
/// # Example
/// ```
/// use parastiff::{workspace, Error, Method, Tripteron};
/// let robot = Tripteron::default();
/// let points = [[0.5, 0.5, 0.5], [0.0, 0.0, 0.3]];
/// let ks = workspace::stiffness_map(&robot, &points, Method::Vjm);
/// assert!(ks[0].is_ok());
/// assert!(matches!(&ks[1], Err(Error::Singular { leg, .. }) if leg == "Z"));
/// ```
pub fn stiffness_map<M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    mechanism: &M,
    points: &R,
    method: Method,
) -> Vec<Result<Matrix6<f64>>> {
    map_stiffness(mechanism, points, method, |k| Ok(*k))
}

/// Deflection twists (6) under one wrench `w` (N, N·m) at every point: [`analysis::deflection`]
/// of each point's stiffness (the same bits and errors), which the map factorises once, for
/// the verification and the solve.
pub fn deflection_map<M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    mechanism: &M,
    points: &R,
    wrench: &Vector6<f64>,
    method: Method,
) -> Vec<Result<Vector6<f64>>> {
    let posing = Posing::loaded(mechanism, points, method, Wrenches::One(wrench.data.0[0]));
    map_rows(posing.rows(), |i, block| {
        posing.deflection_in_block(i, block)
    })
}

/// Worst-case translational deflection over force directions of magnitude `force` (N).
pub fn worst_case_map<M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    mechanism: &M,
    points: &R,
    force: f64,
    method: Method,
) -> Vec<Result<WorstCase>> {
    // The method's resolution, as the batch and the one-pose call use it (the same verdict).
    let resolution = analysis::resolution_of(mechanism, method);
    map_stiffness(mechanism, points, method, |k| {
        analysis::worst_case_resolved(k, force, resolution)
    })
}

/// The `n × n × n` grid over the box `[lo, hi]` (inclusive of both faces), `x` slowest,
/// `z` fastest.
///
/// # Example
/// ```
/// let g = parastiff::workspace::grid([0.0; 3], [1.0; 3], 3);
/// assert_eq!(g.len(), 27);
/// assert_eq!(g[1], nalgebra::Point3::new(0.0, 0.0, 0.5));
/// ```
pub fn grid(lo: [f64; 3], hi: [f64; 3], n: usize) -> Vec<Point3<f64>> {
    let axis = |k: usize, i: usize| {
        if n == 1 {
            lo[k]
        } else {
            lo[k] + (hi[k] - lo[k]) * i as f64 / (n - 1) as f64
        }
    };
    let mut pts = Vec::with_capacity(n * n * n);
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                pts.push(Point3::new(axis(0, i), axis(1, j), axis(2, k)));
            }
        }
    }
    pts
}
