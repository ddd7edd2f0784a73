//! Validation and compilation of a parsed model file into a [`Model`].
//!
//! Every check names the key path of what it rejects; the caller turns the path into a line
//! (`format::line_of`). Nothing here normalises or clamps silently: a value that is not what
//! the format says is an error.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

use super::format::{
    ChainItemSpec, FrameSpec, JointType, KeyPath, LegSpec, ModelFile, SectionSpec, Shape,
};
use super::{ChainItem, ChainJoint, IkSettings, LegModel, Model, WorkspaceBox};
use crate::beam::Beam;
use crate::leg::JointKind;
use crate::material::Material;
use crate::section::Section;

/// The most beam elements one link may be split into (MSA cost grows linearly with it).
pub const MAX_ELEMENTS_PER_LINK: usize = 1000;

/// How far an axis's norm may be from 1 before it is an error (it is never normalised
/// silently beyond this rounding).
pub const AXIS_NORM_TOLERANCE: f64 = 1e-9;

/// Links shorter than this (m) are rejected as zero-length: their `12EI/L³` terms would
/// overflow or swamp every other stiffness.
pub const MIN_LINK_LENGTH: f64 = 1e-9;

/// A rejected entry: its key path and why.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Problem {
    pub path: KeyPath,
    pub reason: String,
}

type Checked<T> = Result<T, Problem>;

fn problem<T>(path: &KeyPath, reason: impl Into<String>) -> Checked<T> {
    Err(Problem {
        path: path.clone(),
        reason: reason.into(),
    })
}

/// Compiles a parsed file into a [`Model`] (which keeps `file` for `to_toml`).
pub(crate) fn compile(file: &ModelFile) -> Checked<Model> {
    let root = KeyPath::default();
    let materials = materials(file, &root.key("materials"))?;
    let sections = sections(file, &root.key("sections"))?;
    let defaults = Defaults::check(file, &materials, &sections)?;
    let workspace = file
        .workspace
        .as_ref()
        .map(|w| workspace(w, &root.key("workspace")))
        .transpose()?;
    let ik = ik_settings(file, &root.key("ik"))?;
    if file.legs.is_empty() {
        return problem(&root.key("legs"), "a model needs at least one leg");
    }
    let library = Library {
        materials,
        sections,
        defaults,
    };
    let mut legs = Vec::with_capacity(file.legs.len());
    for (i, spec) in file.legs.iter().enumerate() {
        let path = root.key("legs").index(i);
        if file.legs[..i].iter().any(|l| l.name == spec.name) {
            let reason = format!("duplicate leg name {:?}", spec.name);
            return problem(&path.key("name"), reason);
        }
        legs.push(leg(spec, &library, &path)?);
    }
    let model = Model::from_parts(file.name.clone(), legs, workspace, ik).map_err(|e| Problem {
        path: root.clone(),
        reason: e.to_string(),
    })?;
    Ok(model.with_description(file.clone()))
}

fn finite(path: &KeyPath, v: f64) -> Checked<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        problem(path, format!("{v} is not a finite number"))
    }
}

fn positive(path: &KeyPath, v: f64) -> Checked<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        problem(path, format!("{v} must be finite and > 0"))
    }
}

fn finite3(path: &KeyPath, v: &[f64; 3]) -> Checked<Vector3<f64>> {
    for (i, &x) in v.iter().enumerate() {
        finite(&path.index(i), x)?;
    }
    Ok(Vector3::from(*v))
}

fn materials(file: &ModelFile, path: &KeyPath) -> Checked<BTreeMap<String, Material>> {
    let mut out = BTreeMap::new();
    for (name, m) in &file.materials {
        let p = path.key(name);
        let material = Material {
            young_modulus: positive(&p.key("young_modulus"), m.young_modulus)?,
            shear_modulus: positive(&p.key("shear_modulus"), m.shear_modulus)?,
        };
        out.insert(name.clone(), material);
    }
    Ok(out)
}

fn sections(file: &ModelFile, path: &KeyPath) -> Checked<BTreeMap<String, Section>> {
    let mut out = BTreeMap::new();
    for (name, s) in &file.sections {
        out.insert(name.clone(), section(s, &path.key(name))?);
    }
    Ok(out)
}

/// One section: exactly the dimensions its shape takes, each positive (a tube's inner
/// diameter may be 0 and must be below the outer one).
fn section(s: &SectionSpec, path: &KeyPath) -> Checked<Section> {
    let (required, shape): (&[&str], &str) = match s.shape {
        Shape::Circle => (&["diameter"], "circle"),
        Shape::Tube => (&["diameter", "inner_diameter"], "tube"),
        Shape::Rectangle => (&["width", "height"], "rectangle"),
    };
    let given = [
        ("diameter", s.diameter),
        ("inner_diameter", s.inner_diameter),
        ("width", s.width),
        ("height", s.height),
    ];
    for (key, value) in given {
        match (required.contains(&key), value) {
            (true, None) => return problem(path, format!("a {shape} section needs `{key}`")),
            (false, Some(_)) => {
                let reason = format!("a {shape} section takes no `{key}` (it takes {required:?})");
                return problem(&path.key(key), reason);
            }
            (true, Some(v)) if key == "inner_diameter" => {
                finite(&path.key(key), v)?;
            }
            (true, Some(v)) => {
                positive(&path.key(key), v)?;
            }
            (false, None) => {}
        }
    }
    let get = |v: Option<f64>| v.unwrap_or_default();
    Ok(match s.shape {
        Shape::Circle => Section::SolidCircle {
            diameter: get(s.diameter),
        },
        Shape::Rectangle => Section::Rectangle {
            width: get(s.width),
            height: get(s.height),
        },
        Shape::Tube => {
            let (outer, inner) = (get(s.diameter), get(s.inner_diameter));
            if !(0.0..outer).contains(&inner) {
                let reason = format!("{inner} must satisfy 0 <= inner_diameter < diameter");
                return problem(&path.key("inner_diameter"), reason);
            }
            Section::HollowCircle { outer, inner }
        }
    })
}

/// `[defaults]`, resolved against the named materials and sections.
struct Defaults {
    material: Option<String>,
    section: Option<String>,
    elements: usize,
}

impl Defaults {
    fn check(
        file: &ModelFile,
        materials: &BTreeMap<String, Material>,
        sections: &BTreeMap<String, Section>,
    ) -> Checked<Defaults> {
        let path = KeyPath::default().key("defaults");
        let Some(d) = &file.defaults else {
            return Ok(Defaults {
                material: None,
                section: None,
                elements: 1,
            });
        };
        if let Some(m) = &d.material {
            lookup(materials, m, "material", &path.key("material"))?;
        }
        if let Some(s) = &d.section {
            lookup(sections, s, "section", &path.key("section"))?;
        }
        let elements = match d.elements {
            Some(n) => element_count(n, &path.key("elements"))?,
            None => 1,
        };
        Ok(Defaults {
            material: d.material.clone(),
            section: d.section.clone(),
            elements,
        })
    }
}

/// Materials, sections and defaults, for compiling links.
struct Library {
    materials: BTreeMap<String, Material>,
    sections: BTreeMap<String, Section>,
    defaults: Defaults,
}

fn lookup<'a, T>(
    map: &'a BTreeMap<String, T>,
    name: &str,
    what: &str,
    path: &KeyPath,
) -> Checked<&'a T> {
    map.get(name).ok_or_else(|| {
        let known: Vec<&str> = map.keys().map(String::as_str).collect();
        Problem {
            path: path.clone(),
            reason: format!("unknown {what} {name:?} (defined: {known:?})"),
        }
    })
}

fn element_count(n: i64, path: &KeyPath) -> Checked<usize> {
    match usize::try_from(n) {
        Ok(n) if (1..=MAX_ELEMENTS_PER_LINK).contains(&n) => Ok(n),
        _ => problem(
            path,
            format!("{n} elements: must be between 1 and {MAX_ELEMENTS_PER_LINK}"),
        ),
    }
}

fn workspace(w: &super::format::WorkspaceSpec, path: &KeyPath) -> Checked<WorkspaceBox> {
    let min = finite3(&path.key("min"), &w.min)?;
    let max = finite3(&path.key("max"), &w.max)?;
    if let Some(i) = (0..3).find(|&i| min[i] > max[i]) {
        let reason = format!("min[{i}] = {} > max[{i}] = {}", min[i], max[i]);
        return problem(&path.key("min"), reason);
    }
    let rpy = match &w.rpy {
        Some(r) => finite3(&path.key("rpy"), r)?.into(),
        None => [0.0; 3],
    };
    Ok(WorkspaceBox {
        min: w.min,
        max: w.max,
        rpy,
    })
}

fn ik_settings(file: &ModelFile, path: &KeyPath) -> Checked<IkSettings> {
    let mut out = IkSettings::default();
    let Some(ik) = &file.ik else { return Ok(out) };
    if let Some(t) = ik.tolerance {
        if !(t.is_finite() && t > 0.0 && t < 1.0) {
            return problem(&path.key("tolerance"), format!("{t} must be in (0, 1)"));
        }
        out.tolerance = t;
    }
    if let Some(t) = ik.singularity_tolerance {
        if !(t.is_finite() && (0.0..1.0).contains(&t)) {
            let reason = format!("{t} must be in [0, 1)");
            return problem(&path.key("singularity_tolerance"), reason);
        }
        out.singularity_tolerance = t;
    }
    Ok(out)
}

/// `R = Rz(yaw)·Ry(pitch)·Rx(roll)` (URDF), checked finite.
fn rotation(path: &KeyPath, rpy: &Option<[f64; 3]>) -> Checked<UnitQuaternion<f64>> {
    let r = match rpy {
        Some(r) => finite3(path, r)?,
        None => Vector3::zeros(),
    };
    Ok(UnitQuaternion::from_euler_angles(r.x, r.y, r.z))
}

fn frame(f: &FrameSpec, path: &KeyPath) -> Checked<Isometry3<f64>> {
    let t = finite3(&path.key("xyz"), &f.xyz)?;
    let r = rotation(&path.key("rpy"), &f.rpy)?;
    Ok(Isometry3::from_parts(Translation3::from(t), r))
}

fn leg(spec: &LegSpec, library: &Library, path: &KeyPath) -> Checked<LegModel> {
    if spec.name.is_empty() {
        return problem(&path.key("name"), "a leg name must not be empty");
    }
    let base = frame(&spec.base, &path.key("base"))?;
    let attach = frame(&spec.attach, &path.key("attach"))?;
    let chain_path = path.key("chain");
    if spec.chain.is_empty() {
        return problem(
            &chain_path,
            "the chain is empty: a leg needs at least one joint",
        );
    }
    let mut chain = Vec::new();
    for (j, item) in spec.chain.iter().enumerate() {
        chain_item(item, library, &chain_path.index(j), &mut chain)?;
    }
    let dof = chain
        .iter()
        .filter(|c| matches!(c, ChainItem::Joint(_)))
        .count();
    if dof == 0 {
        return problem(
            &chain_path,
            "the chain has no joint: the leg could not move",
        );
    }
    let seed = match &spec.seed {
        None => vec![0.0; dof],
        Some(s) if s.len() != dof => {
            let reason = format!("{} values given, the chain has {dof} joint DOF", s.len());
            return problem(&path.key("seed"), reason);
        }
        Some(s) => {
            for (i, &v) in s.iter().enumerate() {
                finite(&path.key("seed").index(i), v)?;
            }
            s.clone()
        }
    };
    Ok(LegModel {
        name: spec.name.clone(),
        base,
        attach,
        seed,
        chain,
    })
}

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

fn chain_item(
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
    let length = to.norm();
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
