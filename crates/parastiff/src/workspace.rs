//! Workspace maps: many poses at once, in parallel (rayon), failures reported per pose.
//!
//! Every map returns one `Result` per input point, in input order; a singular or unreachable
//! pose yields its error in place and never aborts the batch. Each worker reuses its own leg
//! buffers, so the per-pose loop does not reallocate them.

//!
//! The maps take poses ([`Isometry3`](nalgebra::Isometry3)) or points (`[f64; 3]`,
//! [`Point3`], with the mechanism's default orientation): anything [`IntoPose`].

use nalgebra::{Matrix6, Point3, Vector6};
use rayon::prelude::*;

use crate::analysis::{self, Method, WorstCase, stiffness_of_legs};
use crate::error::Result;
use crate::kinematics::{IntoPose, Mechanism};
use crate::leg::PosedLeg;

/// Evaluates `f(K)` at every pose, in parallel; `K` is the stiffness by `method`.
pub fn map_stiffness<M, P, T, F>(mechanism: &M, poses: &[P], method: Method, f: F) -> Vec<Result<T>>
where
    M: Mechanism + ?Sized,
    P: IntoPose + Copy + Sync,
    T: Send,
    F: Fn(&Matrix6<f64>) -> Result<T> + Sync,
{
    let orientation = mechanism.default_orientation();
    poses
        .par_iter()
        .map_init(Vec::<PosedLeg>::new, |legs, p| {
            mechanism.pose_legs_into(&p.into_pose(&orientation), legs)?;
            f(&stiffness_of_legs(legs, method)?)
        })
        .collect()
}

/// `f(p)` at every point, in parallel, in input order (for per-point work that needs no
/// stiffness, e.g. inverse kinematics).
pub fn map_points<T, F>(points: &[Point3<f64>], f: F) -> Vec<Result<T>>
where
    T: Send,
    F: Fn(&Point3<f64>) -> Result<T> + Sync,
{
    points.par_iter().map(&f).collect()
}

/// Deflection twists (6) with one wrench per point: row `i` solves `K(pᵢ) tᵢ = wᵢ`.
///
/// # Panics
/// If `points` and `wrenches` differ in length.
pub fn deflection_rows<M: Mechanism + ?Sized, P: IntoPose + Copy + Sync>(
    mechanism: &M,
    points: &[P],
    wrenches: &[Vector6<f64>],
    method: Method,
) -> Vec<Result<Vector6<f64>>> {
    assert_eq!(points.len(), wrenches.len(), "one wrench per point");
    let orientation = mechanism.default_orientation();
    points
        .par_iter()
        .zip(wrenches)
        .map_init(Vec::<PosedLeg>::new, |legs, (p, w)| {
            mechanism.pose_legs_into(&p.into_pose(&orientation), legs)?;
            let k = stiffness_of_legs(legs, method)?;
            analysis::deflection(&k, w)
        })
        .collect()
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
pub fn stiffness_map<M: Mechanism + ?Sized, P: IntoPose + Copy + Sync>(
    mechanism: &M,
    points: &[P],
    method: Method,
) -> Vec<Result<Matrix6<f64>>> {
    map_stiffness(mechanism, points, method, |k| Ok(*k))
}

/// Deflection twists (6) under one wrench `w` (N, N·m) at every point.
pub fn deflection_map<M: Mechanism + ?Sized, P: IntoPose + Copy + Sync>(
    mechanism: &M,
    points: &[P],
    wrench: &Vector6<f64>,
    method: Method,
) -> Vec<Result<Vector6<f64>>> {
    map_stiffness(mechanism, points, method, |k| {
        analysis::deflection(k, wrench)
    })
}

/// The condition number of the stiffness at every pose (see
/// [`analysis::condition_number`]).
pub fn condition_map<M: Mechanism + ?Sized, P: IntoPose + Copy + Sync>(
    mechanism: &M,
    points: &[P],
    method: Method,
) -> Vec<Result<f64>> {
    map_stiffness(mechanism, points, method, |k| {
        Ok(analysis::condition_number(k))
    })
}

/// Worst-case translational deflection over force directions of magnitude `force` (N).
pub fn worst_case_map<M: Mechanism + ?Sized, P: IntoPose + Copy + Sync>(
    mechanism: &M,
    points: &[P],
    force: f64,
    method: Method,
) -> Vec<Result<WorstCase>> {
    map_stiffness(mechanism, points, method, |k| {
        analysis::worst_case_deflection(k, force)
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
