//! The model file of a [`Tripteron`], written from its parameters: what
//! [`Tripteron::to_model`] compiles, and so what its `to_toml` writes back.
//!
//! Every value is a parameter as the user gave it (link lengths, section dimensions, moduli,
//! actuator stiffness, elements, singularity tolerance) or a number computed exactly as the
//! closed-form Tripteron computes it (the base rotations' quaternion components, the seeds),
//! so the compiled legs are bit for bit the closed-form robot's parts, and reading the
//! written file back compiles the same model again. The frames are written as quaternions:
//! an `rpy` would be recomputed through `sin`/`cos` products that do not reproduce
//! [`TripteronLeg::base`]'s last bits.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Translation3};

use super::{Tripteron, TripteronLeg};
use crate::mechanism::model::format::{
    ChainItemSpec, DefaultsSpec, FrameSpec, IkSpec, JointType, LegSpec, MaterialSpec, ModelFile,
    SectionSpec, Shape,
};
use crate::structure::section::Section;

/// The name of the links' material and section in the file.
const LINKS: &str = "links";

/// The model file of `robot`.
pub(super) fn model_file(robot: &Tripteron) -> ModelFile {
    let p = &robot.params;
    let [l1, l2] = p.link_lengths;
    let material = MaterialSpec {
        young_modulus: p.material.young_modulus,
        shear_modulus: p.material.shear_modulus,
    };
    let legs = TripteronLeg::ALL
        .into_iter()
        .map(|leg| {
            let base = leg.base();
            let attach = Isometry3::from_parts(Translation3::identity(), base.rotation);
            LegSpec {
                name: leg.name().to_owned(),
                base: frame(&base),
                attach: frame(&attach),
                seed: Some(robot.seed(leg)),
                chain: vec![
                    joint(JointType::Prismatic, Some(p.actuator_stiffness)),
                    joint(JointType::Revolute, None),
                    link(l1),
                    joint(JointType::Revolute, None),
                    link(l2),
                    joint(JointType::Revolute, None),
                ],
            }
        })
        .collect();
    ModelFile {
        name: Some(format!("Tripteron (links {l1} m, {l2} m)")),
        materials: BTreeMap::from([(LINKS.to_owned(), material)]),
        sections: BTreeMap::from([(LINKS.to_owned(), section(&p.section))]),
        defaults: Some(DefaultsSpec {
            material: Some(LINKS.to_owned()),
            section: Some(LINKS.to_owned()),
            elements: Some(p.elements_per_link as i64),
        }),
        // The closed-form robot has no default map box in its model (maps take a region).
        workspace: None,
        ik: Some(IkSpec {
            tolerance: None,
            singularity_tolerance: Some(p.singularity_tolerance),
        }),
        legs,
    }
}

/// A frame with its rotation's exact quaternion components.
fn frame(iso: &Isometry3<f64>) -> FrameSpec {
    let q = iso.rotation.quaternion();
    FrameSpec {
        xyz: iso.translation.vector.into(),
        rpy: None,
        quaternion: Some([q.w, q.i, q.j, q.k]),
    }
}

/// A joint about (or along) the leg's local `z`.
fn joint(kind: JointType, stiffness: Option<f64>) -> ChainItemSpec {
    ChainItemSpec {
        joint: Some(kind),
        axis: Some([0.0, 0.0, 1.0]),
        stiffness,
        ..Default::default()
    }
}

/// A link of `length` along the current `x` (material, section and elements: the defaults).
fn link(length: f64) -> ChainItemSpec {
    ChainItemSpec {
        link: Some([length, 0.0, 0.0]),
        ..Default::default()
    }
}

/// The file's section of `section`, by its dimensions.
fn section(section: &Section) -> SectionSpec {
    let spec = |shape| SectionSpec {
        shape,
        diameter: None,
        inner_diameter: None,
        width: None,
        height: None,
    };
    match *section {
        Section::SolidCircle { diameter } => SectionSpec {
            diameter: Some(diameter),
            ..spec(Shape::Circle)
        },
        Section::HollowCircle { outer, inner } => SectionSpec {
            diameter: Some(outer),
            inner_diameter: Some(inner),
            ..spec(Shape::Tube)
        },
        Section::Rectangle { width, height } => SectionSpec {
            width: Some(width),
            height: Some(height),
            ..spec(Shape::Rectangle)
        },
    }
}
