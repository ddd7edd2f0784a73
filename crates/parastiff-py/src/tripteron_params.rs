//! The `Tripteron`'s keyword parameters: parsing, the params dict, and hashing.

use std::hash::{DefaultHasher, Hash, Hasher};

use parastiff::{Elbow, Material, Section, TripteronParams};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::args::{Int, Real};
use crate::errors::invalid;
use crate::tripteron::PyTripteron;

/// Default link diameter, m (the paper's).
pub const DEFAULT_DIAMETER: f64 = 0.15;

/// A pair of floats from any sequence.
pub struct Pair(pub [f64; 2]);

impl<'a, 'py> FromPyObject<'a, 'py> for Pair {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let py = obj.py();
        if obj.is_instance_of::<PyString>() {
            return Err(PyTypeError::new_err(
                "link_lengths must be a sequence of 2 floats",
            ));
        }
        let v: Vec<f64> = obj
            .extract()
            .map_err(|_| PyTypeError::new_err("link_lengths must be a sequence of 2 floats"))?;
        match v[..] {
            [a, b] => Ok(Pair([a, b])),
            _ => Err(invalid(
                py,
                "link_lengths",
                v,
                "must have exactly 2 entries",
            )),
        }
    }
}

/// The constructor's keyword arguments, as Python gave them.
pub struct Keywords<'a> {
    pub link_lengths: Pair,
    pub section: Option<&'a str>,
    pub diameter: Option<Real>,
    pub inner_diameter: Option<Real>,
    pub width: Option<Real>,
    pub height: Option<Real>,
    pub young_modulus: Real,
    pub shear_modulus: Real,
    pub actuator_stiffness: Real,
    pub elbow: Int,
    pub elements_per_link: Int,
    pub singularity_tolerance: Real,
}

impl Keywords<'_> {
    /// The core parameters; `InvalidParameterError` for a value the bindings reject (the
    /// core range-checks the rest in `Tripteron::new`).
    pub fn params(self, py: Python<'_>) -> PyResult<TripteronParams> {
        let opt = |v: Option<Real>, name| v.map(|r| r.get(py, name)).transpose();
        let (diameter, inner_diameter) = (
            opt(self.diameter, "diameter")?,
            opt(self.inner_diameter, "inner_diameter")?,
        );
        let (width, height) = (opt(self.width, "width")?, opt(self.height, "height")?);
        let young_modulus = self.young_modulus.get(py, "young_modulus")?;
        let shear_modulus = self.shear_modulus.get(py, "shear_modulus")?;
        let actuator_stiffness = self.actuator_stiffness.get(py, "actuator_stiffness")?;
        let singularity_tolerance = self
            .singularity_tolerance
            .get(py, "singularity_tolerance")?;
        let section = section_arg(py, self.section, diameter, inner_diameter, width, height)?;
        let elbow = match self
            .elbow
            .in_range(py, "elbow", -1, 1, "must be +1 or -1")?
        {
            1 => Elbow::Positive,
            -1 => Elbow::Negative,
            other => return Err(invalid(py, "elbow", other, "must be +1 or -1")),
        };
        let elements_per_link = self.elements_per_link.in_range(
            py,
            "elements_per_link",
            1,
            i64::MAX,
            "must be an integer >= 1",
        )?;
        let elements_per_link = usize::try_from(elements_per_link).map_err(|_| {
            invalid(
                py,
                "elements_per_link",
                elements_per_link,
                "too large for this platform",
            )
        })?;
        Ok(TripteronParams {
            link_lengths: self.link_lengths.0,
            section,
            material: Material {
                young_modulus,
                shear_modulus,
            },
            actuator_stiffness,
            elbow,
            elements_per_link,
            singularity_tolerance,
        })
    }
}

impl PyTripteron {
    pub fn params(&self) -> &TripteronParams {
        self.robot.params()
    }

    /// The keyword parameters, in constructor order (irrelevant section keys are `None`).
    pub fn params_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = self.params();
        let d = PyDict::new(py);
        d.set_item("link_lengths", (p.link_lengths[0], p.link_lengths[1]))?;
        d.set_item("section", section_name(&p.section))?;
        d.set_item("diameter", self.diameter())?;
        d.set_item("inner_diameter", self.inner_diameter())?;
        d.set_item("width", self.width())?;
        d.set_item("height", self.height())?;
        d.set_item("young_modulus", p.material.young_modulus)?;
        d.set_item("shear_modulus", p.material.shear_modulus)?;
        d.set_item("actuator_stiffness", p.actuator_stiffness)?;
        d.set_item("elbow", self.elbow())?;
        d.set_item("elements_per_link", p.elements_per_link)?;
        d.set_item("singularity_tolerance", p.singularity_tolerance)?;
        Ok(d)
    }
}

pub fn section_name(section: &Section) -> &'static str {
    match section {
        Section::SolidCircle { .. } => "solid",
        Section::HollowCircle { .. } => "hollow",
        Section::Rectangle { .. } => "rectangle",
        _ => "other",
    }
}

/// Builds the core section from the keyword arguments (see the class docstring).
pub fn section_arg(
    py: Python<'_>,
    section: Option<&str>,
    diameter: Option<f64>,
    inner_diameter: Option<f64>,
    width: Option<f64>,
    height: Option<f64>,
) -> PyResult<Section> {
    let kind = match section {
        Some(s) => s,
        None if width.is_some() || height.is_some() => "rectangle",
        None if inner_diameter.is_some() => "hollow",
        None => "solid",
    };
    let forbid = |name: &str, v: Option<f64>| match v {
        Some(v) => Err(invalid(
            py,
            name,
            v,
            &format!("does not apply to section={kind:?}"),
        )),
        None => Ok(()),
    };
    let require = |name: &str, v: Option<f64>| {
        v.ok_or_else(|| {
            invalid(
                py,
                name,
                py.None(),
                &format!("is required for section={kind:?}"),
            )
        })
    };
    match kind {
        "solid" => {
            forbid("inner_diameter", inner_diameter)?;
            forbid("width", width)?;
            forbid("height", height)?;
            Ok(Section::SolidCircle {
                diameter: diameter.unwrap_or(DEFAULT_DIAMETER),
            })
        }
        "hollow" => {
            forbid("width", width)?;
            forbid("height", height)?;
            Ok(Section::HollowCircle {
                outer: diameter.unwrap_or(DEFAULT_DIAMETER),
                inner: require("inner_diameter", inner_diameter)?,
            })
        }
        "rectangle" => {
            forbid("diameter", diameter)?;
            forbid("inner_diameter", inner_diameter)?;
            Ok(Section::Rectangle {
                width: require("width", width)?,
                height: require("height", height)?,
            })
        }
        other => Err(invalid(
            py,
            "section",
            other,
            "must be \"solid\", \"hollow\" or \"rectangle\"",
        )),
    }
}

/// Bits of a float for hashing, with `-0.0` and `0.0` equal (as they compare).
fn bits(v: f64) -> u64 {
    if v == 0.0 { 0 } else { v.to_bits() }
}

/// A hash of the parameters consistent with `==` (`-0.0` and `0.0` hash alike).
pub fn params_hash(p: &TripteronParams) -> u64 {
    let mut h = DefaultHasher::new();
    let (kind, dims) = match p.section {
        Section::SolidCircle { diameter } => (0u8, [diameter, 0.0]),
        Section::HollowCircle { outer, inner } => (1, [outer, inner]),
        Section::Rectangle { width, height } => (2, [width, height]),
        _ => (3, [0.0, 0.0]),
    };
    kind.hash(&mut h);
    for v in p.link_lengths.iter().chain(&dims).chain(&[
        p.material.young_modulus,
        p.material.shear_modulus,
        p.actuator_stiffness,
        p.singularity_tolerance,
    ]) {
        bits(*v).hash(&mut h);
    }
    (p.elbow == Elbow::Positive).hash(&mut h);
    p.elements_per_link.hash(&mut h);
    h.finish()
}
