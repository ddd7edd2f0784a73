//! Validation and compilation of one chain item (`joint`, `link` or `rigid`) into compiled
//! [`ChainItem`]s: which keys each kind takes, unit axes, links and their local frames.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, Vector3};

use super::build::{
    AXIS_NORM_TOLERANCE, Checked, Library, MIN_LINK_LENGTH, Problem, element_count, finite3,
    lookup, positive, problem, rotation,
};
use super::format::{ChainItemSpec, JointType, KeyPath};
use super::{ChainItem, ChainJoint};
use crate::structure::beam::Beam;
use crate::structure::leg::JointKind;

/// The keys present in a chain item, for "takes no `..`" messages.
fn present_keys(item: &ChainItemSpec) -> Vec<&'static str> {
    let flags = [
        ("joint", item.joint.is_some()),
        ("axis", item.axis.is_some()),
        ("axes", item.axes.is_some()),
        ("stiffness", item.stiffness.is_some()),
        ("link", item.link.is_some()),
        ("section", item.section.is_some()),
        ("material", item.material.is_some()),
        ("elements", item.elements.is_some()),
        ("rigid", item.rigid.is_some()),
        ("rpy", item.rpy.is_some()),
    ];
    flags.iter().filter(|f| f.1).map(|f| f.0).collect()
}

/// Rejects keys that the item's kind does not take.
fn only_keys(item: &ChainItemSpec, kind: &str, allowed: &[&str], path: &KeyPath) -> Checked<()> {
    match present_keys(item)
        .into_iter()
        .find(|k| !allowed.contains(k))
    {
        Some(k) => problem(
            &path.key(k),
            format!("a {kind} takes no `{k}` (it takes {allowed:?})"),
        ),
        None => Ok(()),
    }
}

pub(super) fn chain_item(
    item: &ChainItemSpec,
    library: &Library,
    path: &KeyPath,
    out: &mut Vec<ChainItem>,
) -> Checked<()> {
    let kinds = [
        item.joint.is_some(),
        item.link.is_some(),
        item.rigid.is_some(),
    ];
    if kinds.iter().filter(|&&k| k).count() != 1 {
        return problem(
            path,
            "a chain item needs exactly one of `joint`, `link` or `rigid`",
        );
    }
    if let Some(kind) = item.joint {
        joint(item, kind, path, out)
    } else if let Some(to) = &item.link {
        only_keys(
            item,
            "link",
            &["link", "section", "material", "elements"],
            path,
        )?;
        out.push(link(item, to, library, path)?);
        Ok(())
    } else {
        only_keys(item, "rigid offset", &["rigid", "rpy"], path)?;
        let t = finite3(&path.key("rigid"), item.rigid.as_ref().unwrap_or(&[0.0; 3]))?;
        let r = rotation(&path.key("rpy"), &item.rpy)?;
        out.push(ChainItem::Rigid(Isometry3::from_parts(
            Translation3::from(t),
            r,
        )));
        Ok(())
    }
}

fn unit_axis(path: &KeyPath, v: &[f64; 3]) -> Checked<Unit<Vector3<f64>>> {
    let a = finite3(path, v)?;
    let norm = a.norm();
    if norm == 0.0 {
        return problem(path, "the axis is zero");
    }
    if (norm - 1.0).abs() > AXIS_NORM_TOLERANCE {
        let reason = format!("the axis has norm {norm}, not 1 (within {AXIS_NORM_TOLERANCE:e})");
        return problem(path, reason);
    }
    Ok(Unit::new_normalize(a))
}

fn joint(
    item: &ChainItemSpec,
    kind: JointType,
    path: &KeyPath,
    out: &mut Vec<ChainItem>,
) -> Checked<()> {
    let stiffness = item
        .stiffness
        .map(|k| positive(&path.key("stiffness"), k))
        .transpose()?;
    let revolute = |axis| {
        ChainItem::Joint(ChainJoint {
            kind: JointKind::Revolute,
            axis,
            stiffness,
        })
    };
    match kind {
        JointType::Prismatic | JointType::Revolute => {
            only_keys(
                item,
                "prismatic or revolute joint",
                &["joint", "axis", "stiffness"],
                path,
            )?;
            let Some(axis) = &item.axis else {
                return problem(path, "a prismatic or revolute joint needs `axis`");
            };
            let axis = unit_axis(&path.key("axis"), axis)?;
            out.push(ChainItem::Joint(ChainJoint {
                kind: if kind == JointType::Prismatic {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
                axis,
                stiffness,
            }));
        }
        JointType::Universal => {
            only_keys(
                item,
                "universal joint",
                &["joint", "axes", "stiffness"],
                path,
            )?;
            let Some([a, b]) = &item.axes else {
                return problem(path, "a universal joint needs `axes = [[..], [..]]`");
            };
            let a = unit_axis(&path.key("axes").index(0), a)?;
            let b = unit_axis(&path.key("axes").index(1), b)?;
            if a.cross(&b).norm() <= AXIS_NORM_TOLERANCE {
                return problem(
                    &path.key("axes"),
                    "the two axes of a universal joint are parallel",
                );
            }
            out.extend([revolute(a), revolute(b)]);
        }
        JointType::Spherical => {
            only_keys(item, "spherical joint", &["joint"], path)?;
            out.extend([Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()].map(revolute));
        }
    }
    Ok(())
}

fn link(item: &ChainItemSpec, to: &[f64; 3], lib: &Library, path: &KeyPath) -> Checked<ChainItem> {
    let to = finite3(&path.key("link"), to)?;
    let length = length_of(&to);
    if length < MIN_LINK_LENGTH {
        let reason = format!("a link of length {length} m (zero-length links are not allowed)");
        return problem(&path.key("link"), reason);
    }
    let material_name = item.material.as_ref().or(lib.defaults.material.as_ref());
    let Some(material_name) = material_name else {
        return problem(
            path,
            "no material: give `material` or `[defaults] material`",
        );
    };
    let material = lookup(
        &lib.materials,
        material_name,
        "material",
        &path.key("material"),
    )?;
    let section_name = item.section.as_ref().or(lib.defaults.section.as_ref());
    let Some(section_name) = section_name else {
        return problem(path, "no section: give `section` or `[defaults] section`");
    };
    let section = lookup(&lib.sections, section_name, "section", &path.key("section"))?;
    let elements = match item.elements {
        Some(n) => element_count(n, &path.key("elements"))?,
        None => lib.defaults.elements,
    };
    let beam = Beam::new(length, section, material).map_err(|e| Problem {
        path: path.clone(),
        reason: e.to_string(),
    })?;
    let r = beam.rigidity;
    if ![r.ea, r.ei_y, r.ei_z, r.gj]
        .iter()
        .all(|v| v.is_finite() && *v > 0.0)
    {
        return problem(
            path,
            format!("the link's rigidities {r:?} are not finite and > 0"),
        );
    }
    Ok(ChainItem::Link {
        to,
        beam,
        elements,
        local: link_frame(&to),
    })
}

/// The link's local frame: `x` along `to`, `z` the current `z` made orthogonal to it (the
/// current `y` when `z ∥ to`), `y = z × x`.
pub(crate) fn link_frame(to: &Vector3<f64>) -> Rotation3<f64> {
    let x = to.normalize();
    let orthogonal = |v: Vector3<f64>| v - x * x.dot(&v);
    let mut z = orthogonal(Vector3::z());
    if z.norm() <= 1e-9 {
        z = orthogonal(Vector3::y());
    }
    let z = z.normalize();
    let y = z.cross(&x);
    Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]))
}

/// `‖v‖`, rescaled where the plain norm overflows although `v` is finite (a 1e200 m link was
/// reported as "length = inf"); the plain norm, bit for bit, everywhere else.
fn length_of(v: &Vector3<f64>) -> f64 {
    let plain = v.norm();
    if plain.is_finite() || !v.iter().all(|c| c.is_finite()) {
        return plain;
    }
    let big = v.amax();
    big * (v / big).norm()
}
