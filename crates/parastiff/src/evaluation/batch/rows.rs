//! The input rows of a batch: points (the mechanism's default orientation), full poses, or
//! points with one rotation for all or one per row — read in place, never copied.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::error::{Error, Result};
use crate::mechanism::kinematics::IntoPose;
use crate::structure::leg::{RotationFault, rotation_fault};

/// [`ROTATION_TOLERANCE`] as a literal, so that messages can `concat!` it (one source).
macro_rules! rotation_tolerance {
    () => {
        1e-9
    };
}

/// The tolerance on a rotation matrix: `‖RᵀR − I‖∞ ≤ 1e-9` and `|det R − 1| ≤ 1e-9`.
pub const ROTATION_TOLERANCE: f64 = rotation_tolerance!();

/// The reason of a batch orientation that is not orthonormal, naming the tolerance.
const ORTHONORMAL_REASON: &str = concat!(
    "must be orthonormal (|R^T R - I| <= ",
    rotation_tolerance!(),
    ")"
);

/// The rows of a batch, each turned into a platform pose when it is evaluated.
///
/// Implemented for slices, arrays and vectors of anything [`IntoPose`] (points `[f64; 3]`,
/// [`nalgebra::Point3`], [`Isometry3`]) and for [`Oriented`] points.
///
/// # Example
/// ```
/// use nalgebra::{Isometry3, UnitQuaternion, Vector3};
/// use parastiff::batch::PoseRows;
/// let points = [[0.5, 0.5, 0.5], [0.1, 0.2, 0.3]];
/// let r = UnitQuaternion::identity();
/// assert_eq!(points.rows(), 2);
/// assert_eq!(points.pose(1, &r).translation.vector, Vector3::new(0.1, 0.2, 0.3));
/// let poses = vec![Isometry3::translation(1.0, 0.0, 0.0)];
/// assert_eq!(poses.pose(0, &r), poses[0]);
/// ```
pub trait PoseRows: Sync {
    /// The number of rows.
    fn rows(&self) -> usize;
    /// Row `i`'s pose, `default` as its orientation when the row is only a point.
    fn pose(&self, i: usize, default: &UnitQuaternion<f64>) -> Isometry3<f64>;
}

impl<P: IntoPose + Copy + Sync> PoseRows for [P] {
    fn rows(&self) -> usize {
        self.len()
    }
    fn pose(&self, i: usize, default: &UnitQuaternion<f64>) -> Isometry3<f64> {
        self[i].into_pose(default)
    }
}

impl<P: IntoPose + Copy + Sync, const N: usize> PoseRows for [P; N] {
    fn rows(&self) -> usize {
        N
    }
    fn pose(&self, i: usize, default: &UnitQuaternion<f64>) -> Isometry3<f64> {
        self[i].into_pose(default)
    }
}

/// A reference to rows is the rows (so `&&Vec<_>` is accepted where `&[P]` used to be).
impl<T: PoseRows + ?Sized> PoseRows for &T {
    fn rows(&self) -> usize {
        (**self).rows()
    }
    fn pose(&self, i: usize, default: &UnitQuaternion<f64>) -> Isometry3<f64> {
        (**self).pose(i, default)
    }
}

impl<P: IntoPose + Copy + Sync> PoseRows for Vec<P> {
    fn rows(&self) -> usize {
        self.len()
    }
    fn pose(&self, i: usize, default: &UnitQuaternion<f64>) -> Isometry3<f64> {
        self[i].into_pose(default)
    }
}

/// The platform orientations of [`Oriented`] points.
#[derive(Debug, Clone, Copy)]
pub enum Rotations<'a> {
    /// One orientation for every row.
    One(UnitQuaternion<f64>),
    /// One rotation matrix per row, row-major (`[r00, r01, r02, r10, …]`).
    PerRow(&'a [[f64; 9]]),
}

/// Points with their platform orientations, each a checked rotation.
///
/// # Example
/// ```
/// use parastiff::batch::{Oriented, PoseRows, Rotations};
/// let points = [[0.5, 0.5, 0.5]];
/// let quarter = [[0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]]; // 90° about z
/// let rows = Oriented::new(&points, Rotations::PerRow(&quarter))?;
/// let pose = rows.pose(0, &nalgebra::UnitQuaternion::identity());
/// assert!((pose.rotation.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// let mirror = [[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0]];
/// assert!(Oriented::new(&points, Rotations::PerRow(&mirror)).is_err());
/// # Ok::<(), parastiff::Error>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Oriented<'a> {
    points: &'a [[f64; 3]],
    rotations: Rotations<'a>,
}

impl<'a> Oriented<'a> {
    /// The points with `rotations`; errors ([`Error::InvalidParameter`] `"orientation"`) if
    /// a matrix is not a rotation within [`ROTATION_TOLERANCE`] or the per-row count is not
    /// the number of points.
    pub fn new(points: &'a [[f64; 3]], rotations: Rotations<'a>) -> Result<Self> {
        if let Rotations::PerRow(rs) = rotations {
            if rs.len() != points.len() {
                return Err(Error::InvalidParameter {
                    name: "orientation",
                    value: rs.len() as f64,
                    reason: "must have one rotation per point",
                });
            }
            rs.iter().try_for_each(|m| rotation_matrix(m).map(|_| ()))?;
        }
        Ok(Oriented { points, rotations })
    }
}

impl PoseRows for Oriented<'_> {
    fn rows(&self) -> usize {
        self.points.len()
    }
    fn pose(&self, i: usize, _: &UnitQuaternion<f64>) -> Isometry3<f64> {
        let rotation = match self.rotations {
            Rotations::One(q) => q,
            // Checked in `new`, so the unchecked conversion is exact up to the tolerance.
            Rotations::PerRow(rs) => UnitQuaternion::from_rotation_matrix(
                &Rotation3::from_matrix_unchecked(Matrix3::from_row_slice(&rs[i])),
            ),
        };
        Isometry3::from_parts(Translation3::from(Vector3::from(self.points[i])), rotation)
    }
}

/// The rotation of the row-major matrix `m`, if it is one: finite, `‖RᵀR − I‖∞` and
/// `|det R − 1|` within [`ROTATION_TOLERANCE`].
///
/// # Example
/// ```
/// use parastiff::batch::rotation_matrix;
/// assert!(rotation_matrix(&[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]).is_ok());
/// assert!(rotation_matrix(&[2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]).is_err());
/// ```
pub fn rotation_matrix(m: &[f64; 9]) -> Result<UnitQuaternion<f64>> {
    let r = Matrix3::from_row_slice(m);
    let bad = |value: f64, reason| Error::InvalidParameter {
        name: "orientation",
        value,
        reason,
    };
    match rotation_fault(&r, ROTATION_TOLERANCE) {
        Some(RotationFault::NonFinite) => {
            // The offending entry itself (an infinity was reported as NaN).
            let entry = m.iter().copied().find(|v| !v.is_finite());
            Err(bad(entry.unwrap_or(f64::NAN), "must be finite"))
        }
        Some(RotationFault::NotOrthonormal(off)) => Err(bad(off, ORTHONORMAL_REASON)),
        Some(RotationFault::Improper(det)) => {
            Err(bad(det, "must be a proper rotation (det R = +1)"))
        }
        None => Ok(UnitQuaternion::from_rotation_matrix(
            &Rotation3::from_matrix_unchecked(r),
        )),
    }
}
