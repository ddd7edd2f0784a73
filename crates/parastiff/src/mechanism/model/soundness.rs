//! Which legs of a model are valid posed legs by construction, whatever their joint values.
//!
//! [`PosedLeg::validate`](crate::PosedLeg::validate) checks a posed leg element by element
//! (connected nodes, unit axes, orthonormal beam rotations, chords of the beams' lengths along
//! their local `x`, finite numbers). A model leg placed by its own chain (`pose::place_leg`)
//! satisfies all of these up to rounding when its chain items do, and the items do not depend
//! on the pose: they are checked here once, with the model, and a pose only has to check
//! that its joint values are moderate (the placement's `checked_placement`).
//!
//! The item checks are strict enough that what a placement composes cannot take a sound leg
//! past `validate`'s tolerances ([`POSED_TOLERANCE`](crate::structure::leg::POSED_TOLERANCE) = 1e-9
//! on rotations and axes, [`POSED_LENGTH_TOLERANCE`](crate::structure::leg::POSED_LENGTH_TOLERANCE)
//! = 1e-7 on lengths relative to the leg's extent): each of at most [`MAX_ITEMS`] items may be
//! [`ITEM_TOLERANCE`] off (a quaternion's norm², an axis's norm), and those deviations add up along
//! the chain, about `4 · MAX_ITEMS · ITEM_TOLERANCE = 4e-11` on `RᵀR − I` at worst (a Rodrigues
//! turn about a slightly long axis counts twice), plus a few units of `2⁻⁵²` of rounding per
//! composed rotation: 25 times below 1e-9. (With 1e-12 per item, 998 offsets each 0.99e-12 off took
//! a beam rotation past it: `tests/issue_soundness_accumulation.rs`.) A model built from parts with
//! an inconsistent item (a beam length that is not `|to|`, a non-unit axis) is not sound: its legs
//! get the full `validate` at every pose, which reports the element.

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::{ChainItem, LegModel};

/// Relative tolerance of the item checks: `4 · MAX_ITEMS` of them stay 25 times below
/// `validate`'s 1e-9 (see the module documentation). Items made by parastiff (normalised
/// axes, quaternions from angles) are within a few 1e-16.
const ITEM_TOLERANCE: f64 = 1e-14;

/// The most chain items of a sound leg (bounds the rounding of composed rotations).
pub(super) const MAX_ITEMS: usize = 1000;

/// The largest fixed reach (`|base origin| + Σ |link| + Σ |rigid offset|`, m) of a sound
/// leg, and the largest `Σ |qᵢ|` of a pose that needs no full check: every node coordinate
/// then stays below `2·MAX_REACH`, far from overflow.
pub(super) const MAX_REACH: f64 = 1e150;

/// Whether every leg placed from `leg` at finite joint values with `Σ|qᵢ| ≤ MAX_REACH`
/// passes [`PosedLeg::validate`](crate::PosedLeg::validate) (see the module documentation).
pub(super) fn sound_by_construction(leg: &LegModel) -> bool {
    let mut reach = leg.base.translation.vector.norm();
    if !unit_isometry(&leg.base) || leg.chain.len() > MAX_ITEMS {
        return false;
    }
    for item in &leg.chain {
        let ok = match item {
            ChainItem::Joint(j) => {
                unit(&j.axis) && j.stiffness.is_none_or(|k| k.is_finite() && k > 0.0)
            }
            ChainItem::Link {
                to,
                beam,
                elements,
                local,
            } => {
                reach += to.norm();
                sound_link(to, beam.length, *elements, local.matrix())
            }
            ChainItem::Rigid(g) => {
                reach += g.translation.vector.norm();
                unit_isometry(g)
            }
        };
        if !ok {
            return false;
        }
    }
    reach <= MAX_REACH
}

/// A finite vector of unit length (to [`ITEM_TOLERANCE`]).
fn unit(v: &Vector3<f64>) -> bool {
    (v.norm_squared() - 1.0).abs() <= ITEM_TOLERANCE
}

/// A finite translation and a unit quaternion (to [`ITEM_TOLERANCE`]).
fn unit_isometry(g: &Isometry3<f64>) -> bool {
    let q = g.rotation.quaternion();
    g.translation.vector.iter().all(|v| v.is_finite())
        && (q.norm_squared() - 1.0).abs() <= ITEM_TOLERANCE
}

/// A link: `0 < L = |to|`, at least one element, `local` a rotation with `local·e₁·L = to`
/// (all to [`ITEM_TOLERANCE`], relative).
fn sound_link(to: &Vector3<f64>, length: f64, elements: usize, local: &Matrix3<f64>) -> bool {
    let finite = length.is_finite() && local.iter().all(|v| v.is_finite());
    if !(finite && length > 0.0 && elements > 0) {
        return false;
    }
    let tol = ITEM_TOLERANCE * length;
    let orthonormal = (local.transpose() * local - Matrix3::identity()).amax() <= ITEM_TOLERANCE;
    let proper = (local.determinant() - 1.0).abs() <= ITEM_TOLERANCE;
    let along = (local.column(0) * length - to).amax() <= tol;
    orthonormal && proper && along && (to.norm() - length).abs() <= tol
}
