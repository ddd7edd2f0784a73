//! Validation and compilation of a parsed model file into a [`Model`].
//!
//! Every check names the key path of what it rejects; the caller turns the path into a line
//! (`format::line_of`). Nothing here normalises or clamps silently: a value that is not what
//! the format says is an error.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::chain_spec;
use super::format::{FrameSpec, KeyPath, LegSpec, ModelFile, SectionSpec, Shape};
use super::{ChainItem, IkSettings, LegModel, Model, WorkspaceBox};
use crate::mechanism::kinematics::ik::MAX_DOF;
use crate::structure::material::Material;
use crate::structure::section::Section;

pub use crate::stiffness::msa::MAX_ELEMENTS_PER_LINK;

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

pub(super) type Checked<T> = Result<T, Problem>;

pub(super) fn problem<T>(path: &KeyPath, reason: impl Into<String>) -> Checked<T> {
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

pub(super) fn finite(path: &KeyPath, v: f64) -> Checked<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        problem(path, format!("{v} is not a finite number"))
    }
}

pub(super) fn positive(path: &KeyPath, v: f64) -> Checked<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        problem(path, format!("{v} must be finite and > 0"))
    }
}

pub(super) fn finite3(path: &KeyPath, v: &[f64; 3]) -> Checked<Vector3<f64>> {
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
pub(super) struct Defaults {
    pub material: Option<String>,
    pub section: Option<String>,
    pub elements: usize,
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
pub(super) struct Library {
    pub materials: BTreeMap<String, Material>,
    pub sections: BTreeMap<String, Section>,
    pub defaults: Defaults,
}

pub(super) fn lookup<'a, T>(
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

pub(super) fn element_count(n: i64, path: &KeyPath) -> Checked<usize> {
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
pub(super) fn rotation(path: &KeyPath, rpy: &Option<[f64; 3]>) -> Checked<UnitQuaternion<f64>> {
    let r = match rpy {
        Some(r) => finite3(path, r)?,
        None => Vector3::zeros(),
    };
    Ok(UnitQuaternion::from_euler_angles(r.x, r.y, r.z))
}

fn frame(f: &FrameSpec, path: &KeyPath) -> Checked<Isometry3<f64>> {
    let t = finite3(&path.key("xyz"), &f.xyz)?;
    let r = match (&f.rpy, &f.quaternion) {
        (Some(_), Some(_)) => {
            let reason = "a frame takes `rpy` or `quaternion`, not both";
            return problem(&path.key("quaternion"), reason);
        }
        (_, Some(q)) => quaternion(&path.key("quaternion"), q)?,
        (rpy, None) => rotation(&path.key("rpy"), rpy)?,
    };
    Ok(Isometry3::from_parts(Translation3::from(t), r))
}

/// How far from 1 a quaternion's norm may be for it to be used exactly as written: the
/// rounding of a computed unit quaternion (a few ulp), so that the components `to_toml`
/// writes compile back to the very same bits (normalising again would move the last bits).
pub const QUATERNION_ROUNDING: f64 = 1e-15;

/// `quaternion = [w, x, y, z]`: finite, of norm 1 within [`AXIS_NORM_TOLERANCE`]; used as
/// written when its norm is 1 to rounding ([`QUATERNION_ROUNDING`]), normalised otherwise.
fn quaternion(path: &KeyPath, q: &[f64; 4]) -> Checked<UnitQuaternion<f64>> {
    for (i, &v) in q.iter().enumerate() {
        finite(&path.index(i), v)?;
    }
    let q = Quaternion::new(q[0], q[1], q[2], q[3]);
    let norm = q.norm();
    if (norm - 1.0).abs() > AXIS_NORM_TOLERANCE {
        let reason =
            format!("the quaternion has norm {norm}, not 1 (within {AXIS_NORM_TOLERANCE:e})");
        return problem(path, reason);
    }
    Ok(if (norm - 1.0).abs() <= QUATERNION_ROUNDING {
        UnitQuaternion::new_unchecked(q)
    } else {
        UnitQuaternion::new_normalize(q)
    })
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
        chain_spec::chain_item(item, library, &chain_path.index(j), &mut chain)?;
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
    if dof > MAX_DOF {
        // Refused here, with the chain's line, rather than at every pose.
        let reason = format!(
            "the chain has {dof} joint DOF; the inverse kinematics handles at most {MAX_DOF}"
        );
        return problem(&chain_path, reason);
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
