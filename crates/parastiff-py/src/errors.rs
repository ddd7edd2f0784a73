//! Core errors and bad arguments as the exception classes of `parastiff._errors`.

use parastiff::Error;
use parastiff::batch::RowStatus;
use parastiff::names::NameError;
use pyo3::BoundObject;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyModule};

/// The Python module holding the exception classes (pure Python, so they carry attributes,
/// docstrings and pickle cleanly).
const ERRORS_MODULE: &str = "parastiff._errors";

/// That module, imported once per process (the first error), not at every error.
static ERRORS: PyOnceLock<Py<PyModule>> = PyOnceLock::new();

/// Instantiates `parastiff._errors.<class>(message, **kwargs)` as a `PyErr`.
pub fn make_error<'py>(
    py: Python<'py>,
    class: &str,
    message: String,
    kwargs: impl FnOnce(&Bound<'py, PyDict>) -> PyResult<()>,
) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let module = ERRORS.get_or_try_init(py, || py.import(ERRORS_MODULE).map(Bound::unbind))?;
        let cls = module.bind(py).getattr(class)?;
        let kw = PyDict::new(py);
        kwargs(&kw)?;
        Ok(PyErr::from_value(cls.call((message,), Some(&kw))?))
    };
    build().unwrap_or_else(|e| e)
}

/// `InvalidParameterError` for a bad argument of the bindings themselves.
pub fn invalid<'py, V>(py: Python<'py>, name: &str, value: V, reason: &str) -> PyErr
where
    V: IntoPyObject<'py>,
{
    let value = match value.into_pyobject(py) {
        Ok(v) => v.into_any().into_bound(),
        Err(e) => return e.into(),
    };
    let shown = value
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "<?>".to_owned());
    make_error(
        py,
        "InvalidParameterError",
        format!("invalid parameter {name} = {shown}: {reason}"),
        |kw| {
            kw.set_item("name", name)?;
            kw.set_item("value", value)?;
            kw.set_item("reason", reason)
        },
    )
}

/// `InvalidParameterError` for an unknown method or solver name.
pub fn name_error(py: Python<'_>, e: NameError) -> PyErr {
    invalid(py, e.name, e.value, &e.reason)
}

/// `InternalError` for a panic caught before it reached Python (a bug in parastiff).
pub fn internal(py: Python<'_>, payload: &(dyn std::any::Any + Send)) -> PyErr {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_owned());
    make_error(
        py,
        "InternalError",
        format!("internal error in parastiff (please report it): {what}"),
        |_| Ok(()),
    )
}

/// Where a failure sits in a batch: its row, how many rows failed, of how many.
#[derive(Clone, Copy)]
pub struct Row {
    /// The first failing row.
    pub index: usize,
    /// How many rows failed.
    pub failed: usize,
    /// Rows in the batch.
    pub total: usize,
}

/// The message of a core error, prefixed with its place in a batch; with `hint`, a batch
/// with several failing rows points to the policies that keep the valid rows.
fn message(error: &Error, status: RowStatus, row: Option<Row>, hint: bool) -> String {
    let s = status.name();
    match row {
        None => error.to_string(),
        Some(Row {
            index,
            failed: 1,
            total,
        }) => format!("row {index} of {total} ({s}): {error}"),
        Some(Row {
            index,
            failed,
            total,
        }) if hint => format!(
            "row {index} ({s}; the first of {failed} failing rows out of {total}): {error}; \
             pass on_error=\"nan\" (NaN rows and a validity mask) or on_error=\"status\" \
             (NaN rows and each row's reason), or see .status()"
        ),
        Some(Row {
            index,
            failed,
            total,
        }) => {
            format!("row {index} ({s}; the first of {failed} failing rows out of {total}): {error}")
        }
    }
}

/// Maps a core [`Error`] to its Python exception; `row` names the first failing row of a batch.
pub fn core_error(py: Python<'_>, error: &Error, row: Option<Row>) -> PyErr {
    let status = RowStatus::of(error);
    convert(py, error, row, message(error, status, row, true))
}

/// The error of a per-row argument whose bad row rejects the whole call, whatever
/// `on_error` (a per-row orientation that is not a rotation): the core error, named by its
/// first bad row, without the hint to pass `on_error` (which would not help).
pub fn argument_row_error(py: Python<'_>, error: &Error, row: Row) -> PyErr {
    let status = RowStatus::of(error);
    convert(
        py,
        error,
        Some(row),
        message(error, status, Some(row), false),
    )
}

/// The Python exception of `error` with `message`; `row` fills the position attributes.
fn convert(py: Python<'_>, error: &Error, row: Option<Row>, message: String) -> PyErr {
    let status = RowStatus::of(error);
    let position = |kw: &Bound<'_, PyDict>| -> PyResult<()> {
        kw.set_item("index", row.map(|r| r.index))?;
        kw.set_item("failed", row.map(|r| r.failed))?;
        kw.set_item("status", row.map(|_| status.name()))
    };
    match error {
        Error::Unreachable {
            leg,
            residual,
            tolerance,
            detail,
        } => make_error(py, "UnreachablePoseError", message, |kw| {
            kw.set_item("leg", leg)?;
            kw.set_item("residual", residual)?;
            kw.set_item("tolerance", tolerance)?;
            if let Some(d) = detail {
                kw.set_item("distance", d.distance)?;
                kw.set_item("inner_reach", d.inner_reach)?;
                kw.set_item("reach", d.reach)?;
            }
            position(kw)
        }),
        Error::Singular {
            leg,
            measure,
            tolerance,
            detail,
        } => make_error(py, "SingularPoseError", message, |kw| {
            kw.set_item("leg", leg)?;
            kw.set_item("measure", measure)?;
            kw.set_item("tolerance", tolerance)?;
            if let Some(d) = detail {
                kw.set_item("distance", d.distance)?;
                kw.set_item("sin_q2", d.sin_q2)?;
            }
            position(kw)
        }),
        Error::InvalidParameter {
            name,
            value,
            reason,
        } => make_error(py, "InvalidParameterError", message, |kw| {
            kw.set_item("name", name)?;
            kw.set_item("value", value)?;
            kw.set_item("reason", reason)?;
            position(kw)
        }),
        Error::SingularSystem { method, detail } => {
            make_error(py, "SingularSystemError", message, |kw| {
                kw.set_item("method", method.map_or("deflection", |m| m.name()))?;
                kw.set_item("detail", detail)?;
                position(kw)
            })
        }
        Error::IllConditioned {
            method,
            estimate,
            bound,
        } => make_error(py, "IllConditionedError", message, |kw| {
            kw.set_item("method", method.name())?;
            kw.set_item("estimate", estimate)?;
            kw.set_item("bound", bound)?;
            position(kw)
        }),
        Error::Unheld {
            quantity,
            condition,
            bound,
            limit,
            free,
        } => make_error(py, "UnheldPlatformError", message, |kw| {
            kw.set_item("method", quantity)?;
            kw.set_item("detail", "the legs do not hold the platform")?;
            kw.set_item("condition", condition)?;
            kw.set_item("bound", bound)?;
            kw.set_item("limit", limit)?;
            let twists: Vec<Vec<f64>> = free.iter().map(|t| t.to_vec()).collect();
            kw.set_item("free_directions", twists)?;
            position(kw)
        }),
        Error::Internal { .. } => make_error(py, "InternalError", message, position),
        Error::InvalidModel {
            source_name,
            path,
            line,
            column,
            snippet,
            reason,
        } => make_error(py, "InvalidModelError", message, |kw| {
            kw.set_item("source", (!source_name.is_empty()).then_some(source_name))?;
            kw.set_item("path", (!path.is_empty()).then_some(path))?;
            kw.set_item("line", line)?;
            kw.set_item("column", column)?;
            kw.set_item("snippet", snippet.as_deref())?;
            kw.set_item("reason", reason)?;
            position(kw)
        }),
        // Refused when a model is built from parts: a model error, like a model file's
        // (which reports the same limit as an `InvalidModel` at the leg's chain).
        Error::TooManyJoints { .. } => make_error(py, "InvalidModelError", message, |kw| {
            kw.set_item("reason", error.to_string())?;
            position(kw)
        }),
        // A `MemoryError` as well as a `ParastiffError`.
        Error::OutOfMemory {
            method,
            bytes,
            what,
        } => make_error(py, "OutOfMemoryError", message, |kw| {
            kw.set_item("method", method.map(|m| m.name()))?;
            kw.set_item("bytes", bytes)?;
            kw.set_item("detail", what)?;
            position(kw)
        }),
        // `Error` is non-exhaustive: a future variant still becomes a catchable error.
        _ => make_error(py, "ParastiffError", message, position),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Makes `parastiff._errors` importable from the checkout's `python/parastiff` without
    /// the package's `__init__` (which needs the built extension module).
    fn errors_package(py: Python<'_>) -> PyResult<()> {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../python/parastiff");
        let package = py
            .import("types")?
            .getattr("ModuleType")?
            .call1(("parastiff",))?;
        package.setattr("__path__", vec![dir])?;
        py.import("sys")?
            .getattr("modules")?
            .set_item("parastiff", package)
    }

    /// `Error::TooManyJoints` (a model built from parts) is an `InvalidModelError`, the
    /// class a model file's too long leg raises; no Python call reaches it, hence this test.
    #[test]
    fn too_many_joints_is_an_invalid_model_error() {
        Python::initialize();
        Python::attach(|py| {
            errors_package(py).unwrap();
            let error = Error::TooManyJoints {
                leg: "Y".into(),
                dof: 13,
                limit: 12,
            };
            let e = core_error(py, &error, None);
            let class = e.get_type(py);
            assert_eq!(class.name().unwrap().to_string(), "InvalidModelError");
            let value = e.value(py);
            let reason: String = value.getattr("reason").unwrap().extract().unwrap();
            assert_eq!(reason, error.to_string());
            assert!(value.getattr("path").unwrap().is_none());
            assert_eq!(value.str().unwrap().to_string(), error.to_string());
        });
    }

    /// `Error::OutOfMemory` is an `OutOfMemoryError`: a `MemoryError` and a `ParastiffError`,
    /// with the method, the bytes and their use as attributes (`None` where not known).
    #[test]
    fn out_of_memory_is_a_memory_error() {
        Python::initialize();
        Python::attach(|py| {
            errors_package(py).unwrap();
            let error = Error::OutOfMemory {
                method: Some(parastiff::Method::Msa(parastiff::MsaSolver::Dense)),
                bytes: Some(424_686_336),
                what: "the dense aggregated system of a leg",
            };
            let e = core_error(py, &error, None);
            assert!(e.is_instance_of::<pyo3::exceptions::PyMemoryError>(py));
            assert!(e.is_instance_of::<pyo3::exceptions::PyValueError>(py));
            let class = e.get_type(py);
            assert_eq!(class.name().unwrap().to_string(), "OutOfMemoryError");
            let value = e.value(py);
            let method: String = value.getattr("method").unwrap().extract().unwrap();
            assert_eq!(method, "msa-dense");
            let bytes: usize = value.getattr("bytes").unwrap().extract().unwrap();
            assert_eq!(bytes, 424_686_336);
            let detail: String = value.getattr("detail").unwrap().extract().unwrap();
            assert_eq!(detail, "the dense aggregated system of a leg");
            assert!(value.getattr("index").unwrap().is_none());
            assert_eq!(value.str().unwrap().to_string(), error.to_string());
            let e = core_error(
                py,
                &Error::OutOfMemory {
                    method: None,
                    bytes: None,
                    what: "the chunks of a batch",
                },
                None,
            );
            let value = e.value(py);
            assert!(value.getattr("method").unwrap().is_none());
            assert!(value.getattr("bytes").unwrap().is_none());
        });
    }
}
