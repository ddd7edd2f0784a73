//! Posed legs: the boundary between a mechanism's kinematics and the stiffness methods.
//!
//! A [`PosedLeg`] is one serial chain from the ground to the platform point, every element
//! already placed in the global frame at the pose under study. [`crate::stiffness::vjm`] and
//! [`crate::stiffness::msa`] only ever see posed legs, never the mechanism that produced them.

use std::sync::Arc;

use nalgebra::{
    Isometry3, Matrix3, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3,
};

use crate::error::{Error, Result};
use crate::numeric::larger::larger;
use crate::structure::beam::PosedBeam;

/// The tolerance of [`PosedLeg::validate`] on rotations (orthonormality) and joint axes
/// (unit length).
pub const POSED_TOLERANCE: f64 = 1e-9;

/// The tolerance of [`PosedLeg::validate`] on node positions and beam lengths, relative to
/// the leg's extent (at least 1 m). Looser than [`POSED_TOLERANCE`] because a closed-form
/// planar IK 1e-4 m from a fold places its elbow only to ~1e-8 m (`1 − cos² q₂` cancels).
pub const POSED_LENGTH_TOLERANCE: f64 = 1e-7;

/// The kind of a one-degree-of-freedom joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation about `axis` through `point`.
    Revolute,
    /// Translation along `axis`.
    Prismatic,
}

impl JointKind {
    /// The joint's name, as model files and the Python bindings write it.
    ///
    /// # Example
    /// ```
    /// assert_eq!(parastiff::JointKind::Prismatic.name(), "prismatic");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// A one-DOF joint placed in the global frame. Its two nodes coincide at `point`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis, global frame.
    pub axis: Unit<Vector3<f64>>,
    /// A point on the axis (the joint's node), global frame, m.
    pub point: Point3<f64>,
    /// `Some(k)` for an elastic joint (actuator): N/m for prismatic, N·m/rad for revolute.
    /// `None` for a passive (free) joint.
    pub stiffness: Option<f64>,
}

impl Joint {
    /// The unit relative twist the joint allows, at its own point: `[axis; 0]` (prismatic)
    /// or `[0; axis]` (revolute).
    pub fn free_twist(&self) -> nalgebra::Vector6<f64> {
        let a = self.axis.into_inner();
        match self.kind {
            JointKind::Prismatic => crate::numeric::spatial::prismatic_twist(&a),
            JointKind::Revolute => nalgebra::Vector6::new(0.0, 0.0, 0.0, a.x, a.y, a.z),
        }
    }

    /// The platform twist of a unit motion of this joint, measured at `platform`.
    pub fn twist_at(&self, platform: &Point3<f64>) -> nalgebra::Vector6<f64> {
        let a = self.axis.into_inner();
        match self.kind {
            JointKind::Prismatic => crate::numeric::spatial::prismatic_twist(&a),
            JointKind::Revolute => {
                crate::numeric::spatial::revolute_twist(&a, &self.point.coords, &platform.coords)
            }
        }
    }

    /// The rigid motion of a joint displacement `value` (m or rad), as a global isometry.
    fn motion(&self, value: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(self.axis.into_inner() * value),
                UnitQuaternion::identity(),
            ),
            JointKind::Revolute => about_point(
                &self.point,
                UnitQuaternion::from_axis_angle(&self.axis, value),
            ),
        }
    }
}

/// One element of a posed leg, in chain order from the ground to the platform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Element {
    /// A one-DOF joint (elastic or passive); zero length.
    Joint(Joint),
    /// A rigid body from `from` to `to` (an offset; may have zero length).
    Rigid {
        /// Proximal node, m.
        from: Point3<f64>,
        /// Distal node, m.
        to: Point3<f64>,
    },
    /// A flexible link.
    Beam(PosedBeam),
}

impl Element {
    /// The proximal node of the element, m.
    pub fn start(&self) -> Point3<f64> {
        match self {
            Element::Joint(j) => j.point,
            Element::Rigid { from, .. } => *from,
            Element::Beam(b) => b.start,
        }
    }

    /// The distal node of the element, m.
    pub fn end(&self) -> Point3<f64> {
        match self {
            Element::Joint(j) => j.point,
            Element::Rigid { to, .. } => *to,
            Element::Beam(b) => b.end,
        }
    }
}

/// One serial chain from the ground (the first element's start node, fixed) to the platform
/// point (the last element's end node, where the load acts), placed in the global frame.
#[derive(Debug, Clone, PartialEq)]
pub struct PosedLeg {
    /// The leg's name, used in errors (shared: re-posing a leg does not copy it).
    pub name: Arc<str>,
    /// The elements in chain order.
    pub elements: Vec<Element>,
}

impl PosedLeg {
    /// The platform point: the end node of the last element.
    ///
    /// # Panics
    /// If the leg has no element (mechanisms never produce such legs).
    pub fn platform(&self) -> Point3<f64> {
        self.elements
            .last()
            .expect("a posed leg has elements")
            .end()
    }

    /// Checks the leg once when it is posed (cheap, no allocation unless it fails): at least
    /// one element; each element starts where the previous one ends; every beam's length
    /// `beam.length = |end − start|`, its rotation orthonormal (`‖RᵀR − I‖∞`, `|det R − 1|`)
    /// with the first column `(end − start)/L`, and at least one element; every joint axis a
    /// unit vector; every number finite. Tolerances [`POSED_TOLERANCE`] (rotations, axes) and
    /// [`POSED_LENGTH_TOLERANCE`] (positions and lengths, relative to the leg's extent, at
    /// least 1 m).
    ///
    /// # Example
    /// ```
    /// use parastiff::{Element, PosedLeg};
    /// use nalgebra::Point3;
    /// let gap = PosedLeg {
    ///     name: "A".into(),
    ///     elements: vec![
    ///         Element::Rigid { from: Point3::origin(), to: Point3::new(1.0, 0.0, 0.0) },
    ///         Element::Rigid { from: Point3::new(1.1, 0.0, 0.0), to: Point3::new(2.0, 0.0, 0.0) },
    ///     ],
    /// };
    /// assert!(gap.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<()> {
        // The fused check is a sufficient condition (stricter by a factor 2 on every
        // tolerance, so its own rounding cannot let a failing leg through); only a leg it
        // refuses pays for the element-by-element diagnosis, which is the definition.
        if self.clearly_valid() {
            return Ok(());
        }
        self.diagnose()
    }

    /// One branch-light pass over the elements that accepts a leg only when every check of
    /// [`validate`](Self::validate) holds with half its tolerance (`false` means "diagnose",
    /// not "invalid"). Non-finite numbers are caught by sums (a NaN or ∞ entry makes a sum
    /// non-finite; an overflowing sum of finite entries only sends the leg to the diagnosis).
    fn clearly_valid(&self) -> bool {
        let Some(first) = self.elements.first() else {
            return false;
        };
        let half = 0.5 * POSED_TOLERANCE;
        let mut scale = amax3(&first.start().coords);
        let (mut gap, mut length_error) = (0.0f64, 0.0f64);
        let mut sum = 0.0;
        let mut ok = true;
        let mut previous = first.start();
        for e in &self.elements {
            let (start, end) = match e {
                Element::Joint(j) => {
                    ok &= (j.axis.norm_squared() - 1.0).abs() <= half;
                    ok &= j.stiffness.is_none_or(|k| k.is_finite() && k > 0.0);
                    (j.point, j.point)
                }
                Element::Beam(b) => {
                    let (rotation, length) = beam_deviations(b, half);
                    ok &= rotation && b.beam.length > 0.0 && b.elements > 0;
                    length_error = larger(length_error, length);
                    (b.start, b.end)
                }
                Element::Rigid { from, to } => (*from, *to),
            };
            sum += start.x + start.y + start.z + end.x + end.y + end.z;
            gap = larger(gap, amax3(&(start - previous)));
            scale = larger(scale, amax3(&end.coords));
            previous = end;
        }
        let tol = 0.5 * POSED_LENGTH_TOLERANCE * scale.max(1.0);
        ok && sum.is_finite() && gap <= tol && length_error <= tol
    }

    /// The element-by-element checks of [`validate`](Self::validate): the first failure, with
    /// its element.
    fn diagnose(&self) -> Result<()> {
        let Some(first) = self.elements.first() else {
            return Err(self.invalid(0, "a posed leg needs at least one element"));
        };
        let scale = self
            .elements
            .iter()
            .map(|e| e.end().coords.amax())
            .fold(first.start().coords.amax(), f64::max)
            .max(1.0);
        let tol = POSED_LENGTH_TOLERANCE * scale;
        let mut previous = first.start();
        for (i, e) in self.elements.iter().enumerate() {
            let (start, end) = (e.start(), e.end());
            if !(start.coords.iter().chain(end.coords.iter())).all(|v| v.is_finite()) {
                return Err(self.invalid(i, "non-finite node"));
            }
            if (start - previous).amax() > tol {
                return Err(self.invalid(i, "does not start where the previous element ends"));
            }
            match e {
                Element::Joint(j) => {
                    let n = j.axis.norm();
                    if n.is_nan() || (n - 1.0).abs() > POSED_TOLERANCE {
                        return Err(self.invalid(i, "joint axis is not a unit vector"));
                    }
                    if j.stiffness.is_some_and(|k| !(k.is_finite() && k > 0.0)) {
                        return Err(self.invalid(i, "joint stiffness must be finite and > 0"));
                    }
                }
                Element::Beam(b) => check_beam(b, tol).map_err(|why| self.invalid(i, why))?,
                Element::Rigid { .. } => {}
            }
            previous = end;
        }
        Ok(())
    }

    fn invalid(&self, element: usize, reason: &str) -> Error {
        Error::InvalidModel {
            source_name: String::new(),
            path: format!("posed leg {}, element {element}", self.name),
            line: None,
            column: None,
            snippet: None,
            reason: reason.to_owned(),
        }
    }

    /// Number of virtual-joint coordinates `θ` of VJM: one per elastic joint, six per beam.
    pub fn virtual_dof(&self) -> usize {
        self.elements
            .iter()
            .map(|e| match e {
                Element::Joint(j) if j.stiffness.is_some() => 1,
                Element::Beam(_) => 6,
                _ => 0,
            })
            .sum()
    }

    /// Number of passive-joint coordinates `q`.
    pub fn passive_dof(&self) -> usize {
        self.passive_joints().count()
    }

    /// The passive joints, in chain order.
    pub fn passive_joints(&self) -> impl Iterator<Item = &Joint> {
        self.elements.iter().filter_map(|e| match e {
            Element::Joint(j) if j.stiffness.is_none() => Some(j),
            _ => None,
        })
    }

    /// The platform frame (global; identity rotation at the nominal pose) after small or large
    /// virtual-joint displacements `theta` (length [`virtual_dof`](Self::virtual_dof)) and
    /// passive-joint displacements `q` (length [`passive_dof`](Self::passive_dof)).
    ///
    /// This is the leg's forward kinematics with virtual springs (paper eq. 9) in
    /// product-of-exponentials form: every joint moves about its nominal placement, and each
    /// beam's 6-DOF spring at its end applies `T_x T_y T_z R_x R_y R_z` (eq. 10) in the beam's
    /// local frame. Used for finite-difference Jacobians.
    ///
    /// # Panics
    /// If `theta` or `q` has the wrong length.
    pub fn displaced_platform(&self, theta: &[f64], q: &[f64]) -> Isometry3<f64> {
        assert_eq!(theta.len(), self.virtual_dof(), "theta length");
        assert_eq!(q.len(), self.passive_dof(), "q length");
        let (mut it, mut iq) = (0, 0);
        let mut pose = Isometry3::identity();
        for e in &self.elements {
            match e {
                Element::Joint(j) if j.stiffness.is_some() => {
                    pose *= j.motion(theta[it]);
                    it += 1;
                }
                Element::Joint(j) => {
                    pose *= j.motion(q[iq]);
                    iq += 1;
                }
                Element::Beam(b) => {
                    pose *= spring_motion(&b.end, &b.rotation, &theta[it..it + 6]);
                    it += 6;
                }
                Element::Rigid { .. } => {}
            }
        }
        pose * Isometry3::translation(self.platform().x, self.platform().y, self.platform().z)
    }
}

/// `max(|v.x|, |v.y|, |v.z|)`, by [`larger`] (a NaN may be dropped: [`PosedLeg::clearly_valid`]
/// catches NaN and ∞ through its sums).
fn amax3(v: &Vector3<f64>) -> f64 {
    larger(larger(v.x.abs(), v.y.abs()), v.z.abs())
}

/// For [`PosedLeg::clearly_valid`]: whether one beam's rotation has
/// `‖RᵀR − I‖∞ ≤ tolerance` (the six distinct entries of the symmetric `RᵀR`) and
/// `|det R − 1| ≤ tolerance` (`false` for any NaN), and its length deviation
/// `max(| |end − start| − L |, ‖R e₁ L − (end − start)‖∞)`, m.
fn beam_deviations(b: &PosedBeam, tolerance: f64) -> (bool, f64) {
    let r: &Matrix3<f64> = b.rotation.matrix();
    if !r.sum().is_finite() {
        return (false, f64::INFINITY);
    }
    let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
    let orthonormality = [
        c0.dot(&c0) - 1.0,
        c1.dot(&c1) - 1.0,
        c2.dot(&c2) - 1.0,
        c0.dot(&c1),
        c0.dot(&c2),
        c1.dot(&c2),
        c0.dot(&c1.cross(&c2)) - 1.0,
    ]
    .iter()
    .all(|v| v.abs() <= tolerance);
    let chord = b.end - b.start;
    let length = (chord.norm() - b.beam.length)
        .abs()
        .max(amax3(&(c0 * b.beam.length - chord)));
    (orthonormality, length)
}

/// The checks of [`PosedLeg::validate`] on one beam.
fn check_beam(b: &PosedBeam, tol: f64) -> std::result::Result<(), &'static str> {
    let r: &Matrix3<f64> = b.rotation.matrix();
    match rotation_fault(r, POSED_TOLERANCE) {
        None => {}
        Some(RotationFault::NonFinite) => return Err("non-finite beam rotation"),
        Some(RotationFault::NotOrthonormal(_)) => return Err("beam rotation is not orthonormal"),
        Some(RotationFault::Improper(det)) if det < 0.0 => {
            return Err("beam rotation is a reflection (det R = -1), not a rotation");
        }
        Some(RotationFault::Improper(_)) => {
            return Err("beam rotation is not a rotation (|det R - 1| above the tolerance)");
        }
    }
    let chord = b.end - b.start;
    if b.beam.length.is_nan() || b.beam.length <= 0.0 || (chord.norm() - b.beam.length).abs() > tol
    {
        return Err("beam length differs from the distance between its end points");
    }
    if (r.column(0) * b.beam.length - chord).amax() > tol {
        return Err("beam local x is not along the beam");
    }
    if b.elements == 0 {
        return Err("a beam needs at least one element");
    }
    Ok(())
}

/// Why a matrix is not a rotation (see [`rotation_fault`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum RotationFault {
    /// An entry is NaN or infinite.
    NonFinite,
    /// `‖RᵀR − I‖∞`, above the tolerance.
    NotOrthonormal(f64),
    /// `det R`, orthonormal but not within the tolerance of +1 (a reflection).
    Improper(f64),
}

/// The first reason why `r` is not a rotation within `tolerance`, checked in this order:
/// every entry finite, `‖RᵀR − I‖∞ ≤ tolerance`, `|det R − 1| ≤ tolerance`; `None` for a
/// rotation. The one definition of "a rotation" for posed beams and batch orientations
/// alike (a NaN measure, from overflowing products, fails too).
pub(crate) fn rotation_fault(r: &Matrix3<f64>, tolerance: f64) -> Option<RotationFault> {
    if !r.iter().all(|v| v.is_finite()) {
        return Some(RotationFault::NonFinite);
    }
    let off = (r.transpose() * r - Matrix3::identity()).amax();
    if off.is_nan() || off > tolerance {
        return Some(RotationFault::NotOrthonormal(off));
    }
    let det = r.determinant();
    if det.is_nan() || (det - 1.0).abs() > tolerance {
        return Some(RotationFault::Improper(det));
    }
    None
}

/// A rotation `r` about point `p`: `T(p) r T(−p)`.
fn about_point(p: &Point3<f64>, r: UnitQuaternion<f64>) -> Isometry3<f64> {
    Isometry3::translation(p.x, p.y, p.z) * r * Isometry3::translation(-p.x, -p.y, -p.z)
}

/// The 6-DOF virtual spring of eq. 10 at point `p` in the local frame `r`:
/// `T(p) R T_x T_y T_z R_x R_y R_z Rᵀ T(−p)`.
fn spring_motion(p: &Point3<f64>, r: &Rotation3<f64>, th: &[f64]) -> Isometry3<f64> {
    let rq = UnitQuaternion::from_rotation_matrix(r);
    let local = Isometry3::translation(th[0], th[1], th[2])
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), th[3])
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), th[4])
        * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), th[5]);
    Isometry3::translation(p.x, p.y, p.z)
        * rq
        * local
        * rq.inverse()
        * Isometry3::translation(-p.x, -p.y, -p.z)
}
