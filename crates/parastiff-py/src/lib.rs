//! Python bindings of parastiff: the extension module `parastiff._parastiff`.
//!
//! This crate only converts: Python arguments and array-likes into core inputs (module
//! `args`), core [`parastiff::Error`]s into the exception classes of `parastiff._errors`
//! (`errors`); every batch runs through one path (`batch`, in a pool of its own in a forked
//! child: `fork`) into the core's [`parastiff::batch`], written straight into the returned
//! numpy arrays, with the GIL released and Ctrl-C honoured between chunk groups. Every batch
//! method is written once, on the base class `mechanism`; the classes `tripteron` and `model`
//! only add their constructors and parameters.

mod args;
mod batch;
mod errors;
mod fork;
mod legs;
mod mechanism;
mod model;
mod rotation;
mod tripteron;
mod tripteron_params;

use parastiff::batch::RowStatus;
use parastiff::names;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// Native core of parastiff (import :mod:`parastiff` instead).
#[pymodule]
fn _parastiff(m: &Bound<'_, PyModule>) -> PyResult<()> {
    fork::remember_process();
    let py = m.py();
    m.add_class::<mechanism::PyMechanism>()?;
    m.add_class::<tripteron::PyTripteron>()?;
    m.add_class::<model::PyModel>()?;
    // `__eq__` makes pyo3 fill the type's rich-comparison slot, and CPython then puts all six
    // operator wrappers into the class dict, `__lt__` … `__ge__` included, which `help()` lists
    // although the robots have no order (they answered NotImplemented, so `a < b` was
    // Python's TypeError). Deleting the four leaves `==`, `!=` and that TypeError as they were
    // and the classes as a Python class defining only `__eq__` and `__hash__` looks.
    // Only what the class's own dict holds (`object`'s inherited wrappers are not deleted), so a
    // CPython or pyo3 that stops adding them changes nothing here.
    for class in ["Tripteron", "Model"] {
        let class = m.getattr(class)?;
        for op in ["__lt__", "__le__", "__gt__", "__ge__"] {
            if class.getattr("__dict__")?.contains(op)? {
                class.delattr(op)?;
            }
        }
    }
    m.add_function(wrap_pyfunction!(rotation::rpy_matrix, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("METHODS", PyTuple::new(py, names::METHODS)?)?;
    m.add(
        "SOLVERS",
        PyTuple::new(py, names::SOLVERS.iter().map(|(n, _)| *n))?,
    )?;
    m.add(
        "STATUSES",
        PyTuple::new(py, RowStatus::ALL.map(RowStatus::name))?,
    )?;
    // The core's limits, so that Python (and the docs' tests) read them instead of a copy.
    m.add(
        "MAX_ELEMENTS_PER_LINK",
        parastiff::msa::MAX_ELEMENTS_PER_LINK,
    )?;
    m.add("MAX_DOF", parastiff::kinematics::ik::MAX_DOF)?;
    Ok(())
}
