//! Posing a [`Model`]: numerical inverse kinematics per leg ([`crate::mechanism::kinematics::ik`]),
//! then every joint, beam and rigid offset placed in the global frame ([`PosedLeg`]).
//!
//! Each posed leg ends with a rigid element from its attachment point `F(q).t` to the
//! platform point `p`, where loads act and `K` is expressed. The stiffness methods see only
//! the posed legs, so `stiffness`, `deflection`, the worst case and the workspace maps are
//! the generic ones of [`crate::evaluation::analysis`] and [`crate::evaluation::workspace`].

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Unit, UnitQuaternion};

use super::{ChainItem, LegModel, Model, soundness};
use crate::error::Result;
use crate::mechanism::kinematics::ik::{MAX_DOF, Placement, Turns};
use crate::mechanism::kinematics::{IntoPose, Mechanism, checked_pose, pose_of};
use crate::structure::beam::PosedBeam;
use crate::structure::leg::{Element, Joint, JointKind, PosedLeg};

impl Mechanism for Model {
    /// Solves every leg's closure on its seed's branch and places it (legs in model order).
    fn pose_legs_into(&self, pose: &Isometry3<f64>, legs: &mut Vec<PosedLeg>) -> Result<()> {
        checked_pose(pose)?;
        legs.resize_with(self.legs.len(), || PosedLeg {
            name: Arc::from(""),
            elements: Vec::new(),
        });
        let mut turns = [[0.0; 2]; MAX_DOF];
        for (i, (out, leg)) in legs.iter_mut().zip(&self.legs).enumerate() {
            let solution = self
                .kernels
                .solve(i, leg, pose, self.size, &self.ik, &mut turns)?;
            let built;
            let placement = match self.kernels.placement(i) {
                Some(p) => p,
                None => {
                    built = Placement::of(leg);
                    &built
                }
            };
            let joints = Solved {
                q: solution.joints(),
                turns: &turns,
            };
            place_leg(leg, placement, self.sound[i], joints, pose, out)?;
        }
        Ok(())
    }

    /// The `[workspace] rpy` orientation of the model, or the identity.
    fn default_orientation(&self) -> UnitQuaternion<f64> {
        self.workspace
            .map(|w| UnitQuaternion::from_euler_angles(w.rpy[0], w.rpy[1], w.rpy[2]))
            .unwrap_or_else(UnitQuaternion::identity)
    }

    /// The model's size ([`Model::size`]).
    fn length_scale(&self) -> f64 {
        self.size()
    }
}

/// A leg's IK solution: joint values and the `[sin, cos]` of its revolute joints.
#[derive(Clone, Copy)]
struct Solved<'a> {
    q: &'a [f64],
    turns: &'a Turns,
}

/// Places `leg` (with its `placement` data) at joint values `joints.q` (its IK solution for
/// platform pose `pose`, turning revolute joints by `joints.turns`) into `out`:
/// joints (world axis and origin; a prismatic joint followed by a rigid element over its
/// displacement), beams (end points, local frame `R_F · local`, elements),
/// rigid offsets, then the rigid element from the attachment point to the platform point;
/// checked ([`checked_placement`]).
///
/// The frame `F` is walked as the IK's [`Frame`](crate::mechanism::kinematics::ik::Frame) (a 3×3
/// rotation by columns and an origin, turned by the IK's `Axis::turn_by` with the
/// evaluation's `[sin, cos]`), so a beam's rotation is `R_F` itself, not a quaternion
/// converted per link, and a revolute joint about a coordinate axis turns two columns.
fn place_leg(
    leg: &LegModel,
    placement: &Placement,
    sound: bool,
    joints: Solved<'_>,
    pose: &Isometry3<f64>,
    out: &mut PosedLeg,
) -> Result<()> {
    let q = joints.q;
    if *out.name != *leg.name {
        out.name = Arc::from(leg.name.as_str());
    }
    out.elements.clear();
    let mut f = placement.base;
    // The next joint's and the next link's numbers.
    let (mut i, mut n) = (0, 0);
    for item in &leg.chain {
        let here = Point3::from(f.t);
        match item {
            ChainItem::Joint(j) => {
                // A joint element has zero length: a prismatic joint sits at its proximal
                // point and a rigid element carries its displacement `q a` (a translation
                // compliance does not depend on where it acts); a revolute joint keeps the
                // origin and its axis.
                let axis = placement.axes[i];
                let world = axis.in_world(&f);
                out.elements.push(Element::Joint(Joint {
                    kind: j.kind,
                    axis: Unit::new_unchecked(world),
                    point: here,
                    stiffness: j.stiffness,
                }));
                match j.kind {
                    JointKind::Prismatic => {
                        f.t += world * q[i];
                        out.elements.push(Element::Rigid {
                            from: here,
                            to: Point3::from(f.t),
                        });
                    }
                    JointKind::Revolute => {
                        let [s, c] = joints.turns[i];
                        axis.turn_by(&mut f, s, c);
                    }
                }
                i += 1;
            }
            ChainItem::Link {
                to,
                beam,
                elements,
                local,
            } => {
                let end = here + f.rotate(to);
                let frame = f.rotation();
                // A link along the frame's x (most) needs no product.
                let rotation = if placement.plain_links[n] {
                    frame
                } else {
                    frame * local
                };
                n += 1;
                out.elements.push(Element::Beam(PosedBeam {
                    start: here,
                    end,
                    rotation,
                    beam: *beam,
                    elements: *elements,
                }));
                f.t = end.coords;
            }
            ChainItem::Rigid(g) => {
                f.compose(g);
                out.elements.push(Element::Rigid {
                    from: here,
                    to: Point3::from(f.t),
                });
            }
        }
    }
    out.elements.push(Element::Rigid {
        from: Point3::from(f.t),
        to: Point3::from(pose.translation.vector),
    });
    checked_placement(out, sound, q)
}

/// [`PosedLeg::validate`] of a leg placed by [`place_leg`], paying only for what its
/// construction does not guarantee. For a leg sound by construction
/// ([`soundness::sound_by_construction`]) every element starts where the previous one ends
/// (the same numbers are written), every axis and beam rotation is a product of rotations
/// orthonormal to rounding and every beam's chord is `R_F · to`, `|to| = L`; what is left is
/// that every number is finite, which holds when `Σ|qᵢ| ≤` [`soundness::MAX_REACH`] (every
/// node is within the chain's fixed reach plus `Σ|qᵢ|` of the origin; the pose is finite,
/// checked before). Any other leg gets the full check (as do debug builds, which assert
/// that it agrees).
pub(super) fn checked_placement(out: &PosedLeg, sound: bool, q: &[f64]) -> Result<()> {
    if sound && q.iter().map(|v| v.abs()).sum::<f64>() <= soundness::MAX_REACH {
        debug_assert_eq!(out.validate(), Ok(()));
        return Ok(());
    }
    out.validate()
}

impl Model {
    /// The joint values of every leg (model order; one value per joint DOF, m or rad) at
    /// platform pose `pose` (a pose, or a point with the default orientation), on each seed's
    /// branch.
    ///
    /// # Example
    /// ```
    /// use parastiff::Tripteron;
    /// let robot = Tripteron::default();
    /// let q = robot.to_model().inverse_kinematics([0.3, 0.6, 0.4])?;
    /// let closed = robot.inverse_kinematics([0.3, 0.6, 0.4])?;
    /// assert!((q[2][0] - closed[2].d).abs() < 1e-12 && (q[2][2] - closed[2].q[1]).abs() < 1e-9);
    /// # Ok::<(), parastiff::Error>(())
    /// ```
    pub fn inverse_kinematics(&self, pose: impl IntoPose) -> Result<Vec<Vec<f64>>> {
        let pose = pose_of(self, pose);
        checked_pose(&pose)?;
        let mut turns = [[0.0; 2]; MAX_DOF];
        self.legs
            .iter()
            .enumerate()
            .map(|(i, leg)| {
                // Written by every solve, never read here: zeroed once, not once per leg.
                let solution = self
                    .kernels
                    .solve(i, leg, &pose, self.size, &self.ik, &mut turns)?;
                Ok(solution.joints().to_vec())
            })
            .collect()
    }

    /// The legs placed in the global frame at `pose` (model order).
    pub fn posed_legs(&self, pose: impl IntoPose) -> Result<Vec<PosedLeg>> {
        self.pose_legs(&pose_of(self, pose))
    }
}
