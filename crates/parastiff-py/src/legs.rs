//! Posed legs as plain Python data, for drawing (`parastiff.show`).

use nalgebra::{Point3, Vector3};
use numpy::PyArray1;
use parastiff::{Element, JointKind, PosedLeg};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn point<'py>(py: Python<'py>, p: &Point3<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, p.coords.as_slice())
}

fn vector<'py>(py: Python<'py>, v: &Vector3<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// One element: `{"kind", "joint", "elastic", "start", "end", "axis"}`.
fn element<'py>(py: Python<'py>, e: &Element) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let (kind, joint, elastic, axis) = match e {
        Element::Joint(j) => (
            "joint",
            Some(match j.kind {
                JointKind::Revolute => "revolute",
                JointKind::Prismatic => "prismatic",
            }),
            j.stiffness.is_some(),
            Some(vector(py, &j.axis)),
        ),
        Element::Beam(_) => ("beam", None, true, None),
        Element::Rigid { .. } => ("rigid", None, false, None),
    };
    d.set_item("kind", kind)?;
    d.set_item("joint", joint)?;
    d.set_item("elastic", elastic)?;
    d.set_item("start", point(py, &e.start()))?;
    d.set_item("end", point(py, &e.end()))?;
    d.set_item("axis", axis)?;
    Ok(d)
}

/// The legs as `[{"name": str, "elements": [element, …]}, …]`, in the mechanism's order.
pub fn legs_to_py<'py>(py: Python<'py>, legs: &[PosedLeg]) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for leg in legs {
        let d = PyDict::new(py);
        d.set_item("name", &*leg.name)?;
        let elements = PyList::empty(py);
        for e in &leg.elements {
            elements.append(element(py, e)?)?;
        }
        d.set_item("elements", elements)?;
        out.append(d)?;
    }
    Ok(out)
}

/// `parastiff.show.plot_mechanism(robot, point, orientation=…, ax=…, **kw)`.
pub fn plot_forward<'py>(
    robot: &Bound<'py, PyAny>,
    point: &Bound<'py, PyAny>,
    orientation: Option<&Bound<'py, PyAny>>,
    ax: Option<&Bound<'py, PyAny>>,
    kw: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let py = robot.py();
    let kwargs = match kw {
        Some(k) => k.copy()?,
        None => PyDict::new(py),
    };
    kwargs.set_item("orientation", orientation)?;
    kwargs.set_item("ax", ax)?;
    py.import("parastiff.show")?
        .getattr("plot_mechanism")?
        .call((robot, point), Some(&kwargs))
}
