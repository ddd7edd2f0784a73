//! Regression test: a posed model leg is the forward kinematics of its IK solution on every
//! IK path, not only the closed-form start's.
//!
//! Placing a leg turns its frames by the `[sin, cos]` its IK's last evaluation computed
//! (`Evaluation::turns`), not by a fresh `sin_cos` of the returned joint values. If those
//! turns ever came from another iterate (the seed, a rejected corrector step, the start's
//! guess), the joint axes and points would still be finite and plausible but wrong. This
//! test places legs solved by the continuation from the seed (legs with a rotating rigid
//! offset, which the closed-form planar start does not recognise) and the `gough-stewart`
//! preset's (strut start, far poses through the continuation), and compares every element
//! with an independent placement: the chain walked with plain rotation matrices
//! (`Rotation3::from_axis_angle`, the C library's `sin`/`cos`) at the returned
//! `inverse_kinematics` values, to 1e-12.

use crate::common;

use common::Lcg;
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use parastiff::{ChainItem, Element, JointKind, LegModel, Model, Tripteron};

/// The elements of `leg` at joint values `q` for platform point `p`, by rotation matrices.
fn reference(leg: &LegModel, q: &[f64], p: &Point3<f64>) -> Vec<Element> {
    let mut r = leg.base.rotation.to_rotation_matrix();
    let mut t = Point3::from(leg.base.translation.vector);
    let mut out = Vec::new();
    let mut i = 0;
    for item in &leg.chain {
        match item {
            ChainItem::Joint(j) => {
                let world = r * j.axis.into_inner();
                out.push(Element::Joint(parastiff::Joint {
                    kind: j.kind,
                    axis: Unit::new_unchecked(world),
                    point: t,
                    stiffness: j.stiffness,
                }));
                match j.kind {
                    JointKind::Prismatic => {
                        let from = t;
                        t += world * q[i];
                        out.push(Element::Rigid { from, to: t });
                    }
                    JointKind::Revolute => {
                        r *= Rotation3::from_axis_angle(&j.axis, q[i]);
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
                let end = t + r * to;
                out.push(Element::Beam(parastiff::PosedBeam {
                    start: t,
                    end,
                    rotation: r * local,
                    beam: *beam,
                    elements: *elements,
                }));
                t = end;
            }
            ChainItem::Rigid(g) => {
                let from = t;
                t += r * g.translation.vector;
                r *= g.rotation.to_rotation_matrix();
                out.push(Element::Rigid { from, to: t });
            }
        }
    }
    out.push(Element::Rigid { from: t, to: *p });
    out
}

/// `|a − b|_max ≤ 1e-12` (points scaled by their size).
fn close(a: &Point3<f64>, b: &Point3<f64>) -> bool {
    (a - b).amax() <= 1e-12 * (1.0 + b.coords.amax())
}

/// Poses `model` at `pose` and checks every leg against [`reference`]; whether it posed.
fn check(model: &Model, pose: &Isometry3<f64>) -> bool {
    let (Ok(legs), Ok(q)) = (model.posed_legs(*pose), model.inverse_kinematics(*pose)) else {
        return false;
    };
    let p = Point3::from(pose.translation.vector);
    for ((posed, leg), q) in legs.iter().zip(model.legs()).zip(&q) {
        let expected = reference(leg, q, &p);
        assert_eq!(posed.elements.len(), expected.len(), "{}", leg.name);
        for (e, r) in posed.elements.iter().zip(&expected) {
            let ok = match (e, r) {
                (Element::Joint(a), Element::Joint(b)) => {
                    a.kind == b.kind
                        && a.stiffness == b.stiffness
                        && close(&a.point, &b.point)
                        && (a.axis.into_inner() - b.axis.into_inner()).amax() <= 1e-12
                }
                (Element::Rigid { from, to }, Element::Rigid { from: f, to: t }) => {
                    close(from, f) && close(to, t)
                }
                (Element::Beam(a), Element::Beam(b)) => {
                    a.beam == b.beam
                        && a.elements == b.elements
                        && close(&a.start, &b.start)
                        && close(&a.end, &b.end)
                        && (a.rotation.matrix() - b.rotation.matrix()).amax() <= 1e-12
                }
                _ => false,
            };
            assert!(ok, "{} at {pose:?}: {e:?} vs {r:?}", leg.name);
        }
    }
    true
}

/// The Tripteron model with every leg's chain behind a rotation and its inverse (the same
/// kinematics; a rotating rigid offset is not a planar leg's, so every leg is solved by the
/// continuation from its seed).
fn tripteron_without_start() -> Model {
    let model = Tripteron::default().to_model();
    let turn = Isometry3::rotation(Vector3::new(0.3, -0.7, 0.2));
    let legs = model
        .legs()
        .iter()
        .map(|leg| {
            let mut leg = leg.clone();
            leg.chain.insert(0, ChainItem::Rigid(turn.inverse()));
            leg.chain.insert(0, ChainItem::Rigid(turn));
            leg
        })
        .collect();
    Model::from_parts(None, legs, None, *model.ik_settings()).expect("a valid model")
}

#[test]
fn legs_solved_by_the_continuation_are_placed_at_their_joint_values() {
    let model = tripteron_without_start();
    let grid = parastiff::workspace::grid([0.05; 3], [0.95; 3], 7);
    let posed = grid
        .iter()
        .filter(|p| check(&model, &Isometry3::translation(p.x, p.y, p.z)))
        .count();
    // The interior of the unit cube is reachable and regular.
    assert_eq!(posed, grid.len());
}

#[test]
fn hexapod_legs_are_placed_at_their_joint_values_near_and_far_from_home() {
    let model = Model::preset("gough-stewart").expect("preset");
    let mut rng = Lcg(21);
    let mut posed = 0;
    for n in 0..200 {
        // Half near the home pose, half far (large rotations, off-centre).
        let (spread, angle) = if n < 100 { (0.1, 0.2) } else { (0.3, 0.8) };
        let mut u = || 2.0 * rng.next_f64() - 1.0;
        let t = Vector3::new(spread * u(), spread * u(), 0.8 + spread * u());
        let axis = Vector3::new(u(), u(), u()).normalize();
        let r = UnitQuaternion::from_scaled_axis(axis * angle * u());
        posed += usize::from(check(
            &model,
            &Isometry3::from_parts(Translation3::from(t), r),
        ));
    }
    assert!(posed >= 150, "{posed}");
}
