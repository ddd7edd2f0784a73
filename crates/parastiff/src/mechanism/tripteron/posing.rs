//! The closed-form posing of the [`Tripteron`]'s legs: its [`Mechanism`] implementation.

use std::sync::Arc;

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Unit, UnitQuaternion, Vector3};

use super::{Tripteron, TripteronLeg};
use crate::error::{Error, Result};
use crate::mechanism::kinematics::planar::TwoLinkReach;
use crate::mechanism::kinematics::{Mechanism, checked_pose};
use crate::mechanism::model::IkSettings;
use crate::numeric::lane::Lane;
use crate::structure::beam::{Beam, PosedBeam};
use crate::structure::leg::{Element, Joint, JointKind, POSED_LENGTH_TOLERANCE, PosedLeg};

/// The elements of one closed-form leg: `P R link R link R` and two zero-length rigid
/// offsets (see [`Tripteron::pose_leg`]).
const LEG_ELEMENTS: usize = 8;

impl Mechanism for Tripteron {
    /// The closed-form posing. The platform only translates: a pose whose orientation is not
    /// the identity (beyond the IK tolerance, in rad) is unreachable for leg X.
    fn pose_legs_into(&self, pose: &Isometry3<f64>, legs: &mut Vec<PosedLeg>) -> Result<()> {
        checked_pose(pose)?;
        check_orientation(&pose.rotation)?;
        let p = Point3::from(pose.translation.vector);
        if legs.len() != TripteronLeg::ALL.len() {
            legs.resize_with(TripteronLeg::ALL.len(), || PosedLeg {
                name: Arc::from(""),
                elements: Vec::with_capacity(LEG_ELEMENTS),
            });
        }
        let legs: &mut [PosedLeg; 3] = legs
            .as_mut_slice()
            .try_into()
            .expect("the buffer has three legs");
        // Compiled for x86-64-v3 where the CPU has it: the same IEEE operations (no FMA is
        // formed from a product and a sum), in three-operand AVX instructions that spare
        // most of the register copies of the quaternion rotations (~85 instructions per pose).
        #[cfg(target_arch = "x86_64")]
        if let Some(simd) = pulp::x86::V3::try_new() {
            return pulp::Simd::vectorize(
                simd,
                PoseAll {
                    simd,
                    robot: self,
                    p,
                    legs,
                },
            );
        }
        self.pose_each(&p, legs)
    }

    /// `1 + l₁ + l₂` m: the size of the equivalent [`Model`](crate::Model).
    fn length_scale(&self) -> f64 {
        1.0 + self.params().link_lengths[0] + self.params().link_lengths[1]
    }
}

/// [`Tripteron::pose_in_lanes`]'s arguments, for the x86-64-v3 kernel.
#[cfg(target_arch = "x86_64")]
struct PoseAll<'a> {
    simd: pulp::x86::V3,
    robot: &'a Tripteron,
    /// The platform point, by value: through a reference the compiler could not tell it
    /// apart from the element storage.
    p: Point3<f64>,
    legs: &'a mut [PosedLeg; 3],
}

#[cfg(target_arch = "x86_64")]
impl pulp::NullaryFnOnce for PoseAll<'_> {
    type Output = Result<()>;

    #[inline(always)]
    fn call(self) -> Result<()> {
        self.robot.pose_in_lanes(self.simd, &self.p, self.legs)
    }
}

impl Tripteron {
    /// The three legs at platform point `p` (checked finite), written into `legs`, leg by
    /// leg (the operations of [`pose_in_lanes`](Self::pose_in_lanes), one leg at a time).
    fn pose_each(&self, p: &Point3<f64>, legs: &mut [PosedLeg; 3]) -> Result<()> {
        let [x, y, z] = TripteronLeg::ALL;
        let locals = [self.local(x, p), self.local(y, p), self.local(z, p)];
        let reaches = self.chain.solve_each([
            (locals[0].x, locals[0].y),
            (locals[1].x, locals[1].y),
            (locals[2].x, locals[2].y),
        ]);
        let l1 = self.params.link_lengths[0];
        for i in 0..3 {
            let leg = TripteronLeg::ALL[i];
            let (d, s) = self.checked_solution(leg, &locals[i], reaches[i])?;
            let (q, t) = (self.frame_lanes.quaternion(i), self.frame_lanes.origin(i));
            let [carriage, elbow] = places(q, t, d, [s.cos_q1, s.sin_q1], l1);
            let nodes = [Point3::from(carriage), Point3::from(elbow)];
            self.pose_leg(leg, &nodes, p, &mut legs[i])?;
        }
        Ok(())
    }

    /// [`pose_each`](Self::pose_each) in AVX2 lanes: the three legs' frames (their local
    /// points, carriages and elbows) one leg per lane, then each leg checked and written in
    /// leg order (an error leaves the legs before it written, as leg by leg).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn pose_in_lanes(
        &self,
        simd: pulp::x86::V3,
        p: &Point3<f64>,
        legs: &mut [PosedLeg; 3],
    ) -> Result<()> {
        use crate::numeric::lane::Lanes4;
        // No closures: they are not compiled with the kernel's target features.
        let f = &self.frame_lanes;
        let q = [
            Lanes4::from_lanes(simd, f.w),
            Lanes4::from_lanes(simd, f.x),
            Lanes4::from_lanes(simd, f.y),
            Lanes4::from_lanes(simd, f.z),
        ];
        let t = [
            Lanes4::from_lanes(simd, f.origin[0]),
            Lanes4::from_lanes(simd, f.origin[1]),
            Lanes4::from_lanes(simd, f.origin[2]),
        ];
        let point = [
            Lanes4::splat(simd, p.x),
            Lanes4::splat(simd, p.y),
            Lanes4::splat(simd, p.z),
        ];
        let [lx, ly, lz] = to_local(q, t, &point);
        let local = [lx.to_lanes(), ly.to_lanes(), lz.to_lanes()];
        let reaches = self.chain.solve_each([
            (local[0][0], local[1][0]),
            (local[0][1], local[1][1]),
            (local[0][2], local[1][2]),
        ]);
        // The shoulder of each leg (a leg out of reach gets zeros: it errors before its
        // frame is used).
        let (mut cos_q1, mut sin_q1) = ([0.0; 4], [0.0; 4]);
        for i in 0..3 {
            if let TwoLinkReach::Reached(s) = reaches[i] {
                (cos_q1[i], sin_q1[i]) = (s.cos_q1, s.sin_q1);
            }
        }
        let d = Lanes4::from_lanes(simd, local[2]);
        let shoulder = [
            Lanes4::from_lanes(simd, cos_q1),
            Lanes4::from_lanes(simd, sin_q1),
        ];
        let l1 = Lanes4::splat(simd, self.params.link_lengths[0]);
        let [[cx, cy, cz], [ex, ey, ez]] = places(q, t, d, shoulder, l1);
        let carriage = [cx.to_lanes(), cy.to_lanes(), cz.to_lanes()];
        let elbow = [ex.to_lanes(), ey.to_lanes(), ez.to_lanes()];
        for i in 0..3 {
            let leg = TripteronLeg::ALL[i];
            let local = Point3::new(local[0][i], local[1][i], local[2][i]);
            self.checked_solution(leg, &local, reaches[i])?;
            let nodes = [
                Point3::new(carriage[0][i], carriage[1][i], carriage[2][i]),
                Point3::new(elbow[0][i], elbow[1][i], elbow[2][i]),
            ];
            self.pose_leg(leg, &nodes, p, &mut legs[i])?;
        }
        Ok(())
    }

    /// Places `leg` at platform point `p`, from its carriage and elbow (`nodes`), written into
    /// `out` in place (its name and element storage reused): the
    /// actuator joint, a zero-length offset, the three revolute joints
    /// with the two links between them, and a zero-length offset at the platform.
    #[inline(always)]
    fn pose_leg(
        &self,
        leg: TripteronLeg,
        [carriage, elbow]: &[Point3<f64>; 2],
        p: &Point3<f64>,
        out: &mut PosedLeg,
    ) -> Result<()> {
        // Copied out first: read through references the compiler cannot tell apart from the
        // element storage, they were staged on the stack for every element (~40 instructions
        // per leg).
        let (carriage, elbow, p) = (*carriage, *elbow, *p);
        let axis = self.frames[leg as usize].1;
        let axis = &axis;
        let links = self.links;
        if *out.name != *leg.name() {
            out.name = Arc::from(leg.name());
        }
        let elements = &mut out.elements;
        if elements.len() != LEG_ELEMENTS {
            elements.clear();
            elements.resize(LEG_ELEMENTS, Element::Rigid { from: p, to: p });
        }
        // Written in place (building the array and copying it in cost a memcpy per leg).
        let slots: &mut [Element; LEG_ELEMENTS] = elements
            .as_mut_slice()
            .try_into()
            .expect("the leg has its elements");
        // Along the actual chords, so the frames are orthonormal even where the planar IK
        // places the elbow only to ~1e-8 m (near a fold); their lengths are checked below.
        let (first, second) = (elbow - carriage, p - elbow);
        let lengths = [first.norm(), second.norm()];
        let pieces = self.params.elements_per_link;
        slots[0] = joint(axis, carriage, Some(self.params.actuator_stiffness));
        slots[1] = Element::Rigid {
            from: carriage,
            to: carriage,
        };
        slots[2] = joint(axis, carriage, None);
        // `unscale` by the norm is `normalize`, the norm computed once.
        let x = first.unscale(lengths[0]);
        slots[3] = link(axis, carriage, elbow, x, links[0], pieces);
        slots[4] = joint(axis, elbow, None);
        let x = second.unscale(lengths[1]);
        slots[5] = link(axis, elbow, p, x, links[1], pieces);
        slots[6] = joint(axis, p, None);
        slots[7] = Element::Rigid { from: p, to: p };
        self.check_chords(lengths, [&carriage, &elbow, &p], out)
    }

    /// The per-pose part of [`PosedLeg::validate`] for a closed-form leg. Everything else it
    /// checks holds by construction in [`pose_leg`](Self::pose_leg): consecutive elements
    /// share their nodes, the axes are the unit actuator axis, the stiffness was validated
    /// with the parameters, and each beam frame `[x, a × x, a]` is orthonormal because the
    /// chord `x` is normalised and lies in the leg's plane (perpendicular to `a`). What the
    /// construction does not guarantee is the chord lengths: 1e-4 m from a fold the planar IK
    /// places the elbow only to ~1e-8 m. They are checked against the link lengths with
    /// validate's tolerance ([`POSED_LENGTH_TOLERANCE`] × the leg's extent); a leg that fails
    /// gets validate's own diagnosis. (`tests/issue_posed_leg_checks.rs` runs the full
    /// [`PosedLeg::validate`] on closed-form legs over the grid, near folds and at random
    /// parameters.)
    ///
    /// `lengths` are the two chords' lengths, `nodes` the carriage, the elbow and the platform
    /// point.
    fn check_chords(
        &self,
        lengths: [f64; 2],
        nodes: [&Point3<f64>; 3],
        out: &PosedLeg,
    ) -> Result<()> {
        let [l1, l2] = self.params.link_lengths;
        let first = (lengths[0] - l1).abs();
        let second = (lengths[1] - l2).abs();
        // The extent is at least 1 m, so the bare tolerance is at most the scaled one
        // (rounding is monotone): passing it spares the extent.
        let passes = |tol: f64| first <= tol && second <= tol;
        if passes(POSED_LENGTH_TOLERANCE) || passes(POSED_LENGTH_TOLERANCE * extent(nodes)) {
            debug_assert_eq!(out.validate(), Ok(()));
            return Ok(());
        }
        out.validate()
    }
}

/// The Tripteron's platform only translates: an orientation whose angle exceeds the IK
/// tolerance (rad) is unreachable for leg X.
#[inline(always)]
fn check_orientation(rotation: &UnitQuaternion<f64>) -> Result<()> {
    let v = rotation.quaternion().imag();
    // `angle()` is `2 atan2(|v|, |w|)` with `|v| = √(v·v)`: when `v·v` is zero the angle is
    // +0 (`atan2(+0, w ≥ 0) = +0`), so the C library's `atan2` (~65 instructions) is spared
    // for every pure translation. (The same sum as nalgebra's `norm_squared`, in its order.)
    if v.x * v.x + v.y * v.y + v.z * v.z == 0.0 {
        return Ok(());
    }
    check_angle(rotation)
}

/// [`check_orientation`] for a rotated platform: its angle against the IK tolerance.
#[cold]
#[inline(never)]
fn check_angle(rotation: &UnitQuaternion<f64>) -> Result<()> {
    let tolerance = IkSettings::default().tolerance;
    let angle = rotation.angle();
    if angle > tolerance {
        return Err(Error::Unreachable {
            leg: TripteronLeg::X.name().to_owned(),
            residual: angle,
            tolerance,
            detail: None,
        });
    }
    Ok(())
}

/// A joint on `axis` through `point`: the elastic actuator (prismatic) when it has a
/// stiffness, else a passive revolute joint.
#[inline(always)]
fn joint(axis: &Unit<Vector3<f64>>, point: Point3<f64>, stiffness: Option<f64>) -> Element {
    Element::Joint(Joint {
        kind: if stiffness.is_some() {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        },
        axis: *axis,
        point,
        stiffness,
    })
}

/// The link `beam` (cut into `elements` pieces) from `start` to `end`, in the frame
/// `[x, axis × x, axis]` (`x` the unit chord).
#[inline(always)]
fn link(
    axis: &Unit<Vector3<f64>>,
    start: Point3<f64>,
    end: Point3<f64>,
    x: Vector3<f64>,
    beam: Beam,
    elements: usize,
) -> Element {
    let y = axis.cross(&x);
    Element::Beam(PosedBeam {
        start,
        end,
        rotation: Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
            x,
            y,
            axis.into_inner(),
        ])),
        beam,
        elements,
    })
}

/// The legs' base frames ([`TripteronLeg::base`]) one leg per lane (legs X, Y, Z, and the
/// identity in lane 3): the quaternions' parts and the origins, for the lane kernels.
#[derive(Debug, Clone, Copy)]
pub(super) struct FrameLanes {
    /// The quaternions' scalar parts.
    w: [f64; 4],
    /// Their `i` parts.
    x: [f64; 4],
    /// Their `j` parts.
    y: [f64; 4],
    /// Their `k` parts.
    z: [f64; 4],
    /// The origins' coordinates (`origin[k][leg]`).
    origin: [[f64; 4]; 3],
}

impl FrameLanes {
    /// The lanes of the base frames `bases` (legs X, Y, Z).
    pub(super) fn new(bases: [&Isometry3<f64>; 3]) -> Self {
        let mut f = FrameLanes {
            w: [1.0; 4],
            x: [0.0; 4],
            y: [0.0; 4],
            z: [0.0; 4],
            origin: [[0.0; 4]; 3],
        };
        for (i, base) in bases.into_iter().enumerate() {
            let q = base.rotation.quaternion();
            (f.w[i], f.x[i], f.y[i], f.z[i]) = (q.w, q.i, q.j, q.k);
            for k in 0..3 {
                f.origin[k][i] = base.translation.vector[k];
            }
        }
        f
    }

    /// Leg `i`'s quaternion `[w, i, j, k]`.
    pub(super) fn quaternion(&self, i: usize) -> [f64; 4] {
        [self.w[i], self.x[i], self.y[i], self.z[i]]
    }

    /// Leg `i`'s origin.
    pub(super) fn origin(&self, i: usize) -> [f64; 3] {
        [self.origin[0][i], self.origin[1][i], self.origin[2][i]]
    }
}

/// `v` rotated by the unit quaternion `[w, i, j, k]`: nalgebra's `UnitQuaternion * Vector3`
/// operation for operation (`t = 2 (q × v)`, `t w + q × t + v`), so every bit is its.
#[inline(always)]
pub(super) fn rotate<T: Lane>([w, qx, qy, qz]: [T; 4], [vx, vy, vz]: [T; 3]) -> [T; 3] {
    let two = T::splat(w.token(), 2.0);
    let (tx, ty, tz) = (
        (qy * vz - qz * vy) * two,
        (qz * vx - qx * vz) * two,
        (qx * vy - qy * vx) * two,
    );
    let (cx, cy, cz) = (qy * tz - qz * ty, qz * tx - qx * tz, qx * ty - qy * tx);
    [tx * w + cx + vx, ty * w + cy + vy, tz * w + cz + vz]
}

/// The point `p` in the base frame `(q, t)`: nalgebra's `Isometry3::inverse_transform_point`,
/// the conjugate rotation of `p − t`.
#[inline(always)]
pub(super) fn to_local<T: Lane>([w, x, y, z]: [T; 4], t: [T; 3], p: &[T; 3]) -> [T; 3] {
    rotate([w, -x, -y, -z], [p[0] - t[0], p[1] - t[1], p[2] - t[2]])
}

/// A leg's carriage `T (0, 0, d)` and elbow `carriage + R (l₁ cos q₁, l₁ sin q₁, 0)` in the
/// global frame, from its base frame `(q, t)` (nalgebra's `Isometry3 * Point3`, `R p + t`).
#[inline(always)]
fn places<T: Lane>(q: [T; 4], t: [T; 3], d: T, [cos_q1, sin_q1]: [T; 2], l1: T) -> [[T; 3]; 2] {
    let zero = T::splat(d.token(), 0.0);
    let r = rotate(q, [zero, zero, d]);
    let carriage = [r[0] + t[0], r[1] + t[1], r[2] + t[2]];
    let r = rotate(q, [l1 * cos_q1, l1 * sin_q1, zero]);
    let elbow = [carriage[0] + r[0], carriage[1] + r[1], carriage[2] + r[2]];
    [carriage, elbow]
}

/// The leg's extent as [`PosedLeg::validate`] measures it: the largest coordinate magnitude
/// of its nodes, at least 1 m.
fn extent(nodes: [&Point3<f64>; 3]) -> f64 {
    nodes.iter().fold(1.0f64, |m, v| {
        m.max(v.x.abs()).max(v.y.abs()).max(v.z.abs())
    })
}

#[cfg(test)]
#[path = "posing_tests.rs"]
mod tests;
