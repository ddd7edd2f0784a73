//! Posed legs as plain Python data, for drawing (`parastiff.show`).

use nalgebra::{Point3, Vector3};
use numpy::{PyArray1, PyArray2};
use parastiff::model::FileJoint;
use parastiff::{Element, JointKind, PosedLeg};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn point<'py>(py: Python<'py>, p: &Point3<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, p.coords.as_slice())
}

fn vector<'py>(py: Python<'py>, v: &Vector3<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// One element: `{"kind", "joint", "elastic", "start", "end", "axis"}`, plus for a joint
/// `"stiffness"` (float or None) and `"point"`, for a beam `"rotation"` ((3, 3), columns the
/// local x, y, z axes), `"ea"`, `"ei_y"`, `"ei_z"`, `"gj"` and `"elements"`.
fn element<'py>(py: Python<'py>, e: &Element) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let (kind, joint, elastic, axis) = match e {
        Element::Joint(j) => (
            "joint",
            Some(j.kind.name()),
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
    // What an independent frame model (tests/fea) needs to rebuild the element.
    match e {
        Element::Joint(j) => {
            d.set_item("stiffness", j.stiffness)?;
            d.set_item("point", point(py, &j.point))?;
        }
        Element::Beam(b) => {
            let r = b.rotation.matrix();
            let rows: Vec<Vec<f64>> = (0..3)
                .map(|i| (0..3).map(|k| r[(i, k)]).collect())
                .collect();
            d.set_item("rotation", PyArray2::from_vec2(py, &rows)?)?;
            let rig = &b.beam.rigidity;
            d.set_item("ea", rig.ea)?;
            d.set_item("ei_y", rig.ei_y)?;
            d.set_item("ei_z", rig.ei_z)?;
            d.set_item("gj", rig.gj)?;
            d.set_item("elements", b.elements)?;
        }
        Element::Rigid { .. } => {}
    }
    Ok(d)
}

/// Where `leg` holds the platform: the start of its last element, the rigid element from the
/// attachment point to the platform point that every posed leg of a `Model` or a `Tripteron`
/// ends with (zero-length when the leg attaches at the platform point).
fn attachment(leg: &PosedLeg) -> nalgebra::Point3<f64> {
    match leg.elements.last() {
        Some(e @ Element::Rigid { .. }) => e.start(),
        Some(e) => e.end(),
        None => nalgebra::Point3::origin(),
    }
}

/// What a rigid element of a posed leg is: `"travel"`, the displacement of the prismatic
/// joint just before it (both mechanisms place a prismatic joint at one node and carry its
/// value by the rigid element after it); `"platform"`, the last element, from the
/// attachment point to the platform point; `"offset"`, a rigid offset of the chain.
fn rigid_role(elements: &[Element], i: usize) -> &'static str {
    let after_prismatic =
        i > 0 && matches!(&elements[i - 1], Element::Joint(j) if j.kind == JointKind::Prismatic);
    if after_prismatic {
        "travel"
    } else if i + 1 == elements.len() {
        "platform"
    } else {
        "offset"
    }
}

/// The legs as `[{"name": str, "attachment": (3,), "elements": [element, …]}, …]`, in the
/// mechanism's order. Each rigid element also has `"role"` ([`rigid_role`]); each joint
/// `"joint_type"` (`"revolute"`, `"prismatic"`, `"universal"`, `"spherical"`: the joint of
/// the model file it is a DOF of, from `joints` ([`parastiff::Model::file_joints`]); its
/// `"joint"` without them) and `"joint_index"` (that joint's index in the leg: the DOFs of
/// one universal or spherical joint share it).
pub fn legs_to_py<'py>(
    py: Python<'py>,
    legs: &[PosedLeg],
    joints: Option<&[Vec<FileJoint>]>,
) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for (l, leg) in legs.iter().enumerate() {
        let d = PyDict::new(py);
        d.set_item("name", &*leg.name)?;
        d.set_item("attachment", point(py, &attachment(leg)))?;
        // Per joint DOF of the leg, its file joint's type and index.
        let dofs: Vec<(&str, usize)> = joints
            .and_then(|j| j.get(l))
            .map(|js| {
                js.iter()
                    .enumerate()
                    .flat_map(|(k, j)| std::iter::repeat_n((j.kind, k), j.dof))
                    .collect()
            })
            .unwrap_or_default();
        let elements = PyList::empty(py);
        let mut dof = 0;
        for (i, e) in leg.elements.iter().enumerate() {
            let item = element(py, e)?;
            match e {
                Element::Joint(j) => {
                    let own = j.kind.name();
                    let (kind, index) = dofs.get(dof).copied().unwrap_or((own, dof));
                    item.set_item("joint_type", kind)?;
                    item.set_item("joint_index", index)?;
                    dof += 1;
                }
                Element::Rigid { .. } => item.set_item("role", rigid_role(&leg.elements, i))?,
                Element::Beam(_) => {}
            }
            elements.append(item)?;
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
