//! A model file describing a [`Model`] built from parts (no file behind it), for `to_toml`.
//!
//! Base and attachment frames become `xyz` + `quaternion` (exact), rigid offsets `xyz` +
//! URDF `rpy` (to rounding); every distinct set of link rigidities becomes one
//! material and one section that reproduce it: a circle when `EI_y = EI_z`, otherwise a
//! rectangle (`b`, `h` from `EI_z/EA`, `EI_y/EA`; `E` from `EA`; `G` from `GJ`), which can
//! represent any four positive rigidities. Joints are written one DOF each.

use std::collections::BTreeMap;

use nalgebra::Isometry3;

use super::format::{
    ChainItemSpec, FrameSpec, IkSpec, JointType, LegSpec, MaterialSpec, ModelFile, SectionSpec,
    Shape, WorkspaceSpec,
};
use super::{ChainItem, Model};
use crate::structure::beam::Rigidity;
use crate::structure::leg::JointKind;
use crate::structure::material::Material;
use crate::structure::section::Section;

/// The file that describes `model`.
pub(crate) fn describe(model: &Model) -> ModelFile {
    let mut file = ModelFile {
        name: model.name.clone(),
        materials: BTreeMap::new(),
        sections: BTreeMap::new(),
        defaults: None,
        workspace: model.workspace.map(|w| WorkspaceSpec {
            min: w.min,
            max: w.max,
            rpy: Some(w.rpy),
        }),
        ik: Some(IkSpec {
            tolerance: Some(model.ik.tolerance),
            singularity_tolerance: Some(model.ik.singularity_tolerance),
        }),
        legs: Vec::new(),
    };
    let mut rigidities: Vec<Rigidity> = Vec::new();
    for leg in &model.legs {
        let chain = leg
            .chain
            .iter()
            .map(|item| chain_item(item, &mut rigidities, &mut file))
            .collect();
        file.legs.push(LegSpec {
            name: leg.name.clone(),
            base: frame(&leg.base),
            attach: frame(&leg.attach),
            seed: Some(leg.seed.clone()),
            chain,
        });
    }
    file
}

/// A frame as written: exactly (`quaternion`, its components as stored, which the reader
/// uses as written), for base and attachment frames.
fn frame(iso: &Isometry3<f64>) -> FrameSpec {
    let q = iso.rotation.quaternion();
    FrameSpec {
        xyz: iso.translation.vector.into(),
        rpy: None,
        quaternion: Some([q.w, q.i, q.j, q.k]),
    }
}

/// A rigid offset's frame: `rpy` (the chain item's only rotation key), to rounding.
fn rpy_frame(iso: &Isometry3<f64>) -> ([f64; 3], [f64; 3]) {
    let (r, p, y) = iso.rotation.euler_angles();
    (iso.translation.vector.into(), [r, p, y])
}

fn chain_item(item: &ChainItem, known: &mut Vec<Rigidity>, file: &mut ModelFile) -> ChainItemSpec {
    match item {
        ChainItem::Joint(j) => ChainItemSpec {
            joint: Some(match j.kind {
                JointKind::Prismatic => JointType::Prismatic,
                JointKind::Revolute => JointType::Revolute,
            }),
            axis: Some(j.axis.into_inner().into()),
            stiffness: j.stiffness,
            ..Default::default()
        },
        ChainItem::Link {
            to, beam, elements, ..
        } => {
            let index = match known.iter().position(|r| *r == beam.rigidity) {
                Some(i) => i,
                None => {
                    known.push(beam.rigidity);
                    let (material, section) = material_and_section(&beam.rigidity);
                    let name = format!("link{}", known.len());
                    file.materials.insert(name.clone(), material);
                    file.sections.insert(name, section);
                    known.len() - 1
                }
            };
            let name = format!("link{}", index + 1);
            ChainItemSpec {
                link: Some((*to).into()),
                section: Some(name.clone()),
                material: Some(name),
                elements: Some(*elements as i64),
                ..Default::default()
            }
        }
        ChainItem::Rigid(iso) => {
            let (xyz, rpy) = rpy_frame(iso);
            ChainItemSpec {
                rigid: Some(xyz),
                rpy: Some(rpy),
                ..Default::default()
            }
        }
    }
}

/// A material and a section whose rigidities are `r` (to rounding).
fn material_and_section(r: &Rigidity) -> (MaterialSpec, SectionSpec) {
    let spec = |m: Material, shape, d, w, h| {
        (
            MaterialSpec {
                young_modulus: m.young_modulus,
                shear_modulus: m.shear_modulus,
            },
            SectionSpec {
                shape,
                diameter: d,
                inner_diameter: None,
                width: w,
                height: h,
            },
        )
    };
    let fit = |section: Section| {
        let p = section.properties();
        Material {
            young_modulus: r.ea / p.area,
            shear_modulus: r.gj / p.j,
        }
    };
    if r.ei_y == r.ei_z {
        // Circle: I/A = d²/16 (any axisymmetric section, a tube too, has these rigidities).
        let diameter = 4.0 * (r.ei_y / r.ea).sqrt();
        let m = fit(Section::SolidCircle { diameter });
        return spec(m, Shape::Circle, Some(diameter), None, None);
    }
    // Rectangle: I_y/A = h²/12, I_z/A = b²/12.
    let height = (12.0 * r.ei_y / r.ea).sqrt();
    let width = (12.0 * r.ei_z / r.ea).sqrt();
    let m = fit(Section::Rectangle { width, height });
    spec(m, Shape::Rectangle, None, Some(width), Some(height))
}
