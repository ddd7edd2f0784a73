//! The `Model` class: any mechanism of a model file or preset: how it is read, written and
//! compared (its batch methods are the `Mechanism` base class's).

use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::Arc;

use parastiff::Model;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};

use crate::errors::core_error;
use crate::mechanism::PyMechanism;

/// A parallel mechanism described by a model file (``docs/model-format.md``) or a preset.
///
/// Build it with :meth:`from_file`, :meth:`from_toml` or :meth:`preset`. Its batch methods
/// are those of :class:`Mechanism` (``orientation=None`` is the model's default platform
/// orientation). A ``Model`` is immutable, compares by its content, hashes by its legs and
/// pickles.
///
/// Examples
/// --------
/// >>> import parastiff as ps
/// >>> ps.Model.preset("tripteron").stiffness([0.5, 0.5, 0.5]).shape
/// (6, 6)
#[pyclass(frozen, extends = PyMechanism, module = "parastiff._parastiff", name = "Model")]
pub struct PyModel {
    /// The model, shared with the base class.
    pub model: Arc<Model>,
}

impl PyModel {
    /// The Python object of `model`: its base and its typed handle.
    pub fn initializer(model: Model) -> PyClassInitializer<Self> {
        let model = Arc::new(model);
        PyClassInitializer::from(PyMechanism::model(model.clone())).add_subclass(PyModel { model })
    }
}

fn wrap(py: Python<'_>, r: parastiff::Result<Model>) -> PyResult<Bound<'_, PyModel>> {
    let model = r.map_err(|e| core_error(py, &e, None))?;
    Bound::new(py, PyModel::initializer(model))
}

#[pymethods]
impl PyModel {
    /// The model of the TOML file at ``path``; :class:`InvalidModelError` names the file,
    /// the key path and the line of a mistake.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Bound<'_, PyModel>> {
        // Without the GIL: a slow file system then blocks only this thread.
        let model = py.detach(|| Model::from_file(path));
        wrap(py, model)
    }

    /// The model of a TOML text (the model-file format).
    #[staticmethod]
    fn from_toml<'py>(
        py: Python<'py>,
        text: &Bound<'_, PyString>,
    ) -> PyResult<Bound<'py, PyModel>> {
        let text = unicode(py, text, "")?;
        wrap(py, Model::from_toml_str(&text))
    }

    /// The preset model ``name`` (see :meth:`presets`).
    #[staticmethod]
    fn preset<'py>(py: Python<'py>, name: &Bound<'_, PyString>) -> PyResult<Bound<'py, PyModel>> {
        let name = unicode(py, name, "preset")?;
        wrap(py, Model::preset(&name))
    }

    /// The preset names, sorted.
    #[staticmethod]
    fn presets(py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
        let mut names = Model::presets().to_vec();
        names.sort_unstable();
        PyTuple::new(py, names)
    }

    /// The model as TOML text; ``Model.from_toml(m.to_toml()) == m``.
    fn to_toml(&self) -> String {
        self.model.to_toml()
    }

    /// The model's name, or ``None``.
    #[getter]
    fn name(&self) -> Option<&str> {
        self.model.name()
    }

    /// The legs, in order: a tuple of ``{"name": str, "dof": int}``.
    #[getter]
    fn legs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let legs = self
            .model
            .legs()
            .iter()
            .map(|l| {
                let d = PyDict::new(py);
                d.set_item("name", &l.name)?;
                d.set_item("dof", l.dof())?;
                Ok(d)
            })
            .collect::<PyResult<Vec<_>>>()?;
        PyTuple::new(py, legs)
    }

    /// The ``[workspace]`` box ``{"min", "max", "rpy"}`` (m, rad), or ``None``.
    #[getter]
    fn workspace<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(w) = self.model.workspace() else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("min", PyTuple::new(py, w.min)?)?;
        d.set_item("max", PyTuple::new(py, w.max)?)?;
        d.set_item("rpy", PyTuple::new(py, w.rpy)?)?;
        Ok(Some(d))
    }

    fn __repr__(&self) -> String {
        match self.model.name() {
            Some(n) => format!("Model(name={n:?}, legs={})", self.model.legs().len()),
            None => format!("Model(legs={})", self.model.legs().len()),
        }
    }

    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> Py<PyAny> {
        match other.cast::<PyModel>() {
            Ok(o) => (self.model == o.get().model)
                .into_pyobject(py)
                .map(|b| b.to_owned().into_any().unbind())
                .unwrap_or_else(|_| py.NotImplemented()),
            Err(_) => py.NotImplemented(),
        }
    }

    /// Hashes only what equality compares, coarsely (the name, each leg's name and joint
    /// count): `to_toml()` re-writes the parsed file, so two equal models read from
    /// different texts (`-0.0`, an unused material) hashed differently.
    fn __hash__(&self) -> u64 {
        let mut h = DefaultHasher::new();
        self.model.name().hash(&mut h);
        for leg in self.model.legs() {
            (leg.name.as_str(), leg.dof()).hash(&mut h);
        }
        h.finish()
    }

    /// Pickle support: rebuilt by ``Model.from_toml(self.to_toml())``, which is lossless
    /// (the text holds the model's inputs in their shortest exact form: the same model and
    /// the same ``K`` to the last bit).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let ctor = slf.get_type().getattr("from_toml")?;
        Ok((ctor, (slf.get().model.to_toml(),)))
    }
}

/// A Python string as Rust text; one that cannot be (a lone surrogate such as `"\udc80"`,
/// which UTF-8 cannot encode) is an `InvalidModelError` named after `source_name`, not
/// pyo3's `UnicodeEncodeError`.
fn unicode(py: Python<'_>, text: &Bound<'_, PyString>, source_name: &str) -> PyResult<String> {
    match text.to_cow() {
        Ok(s) => Ok(s.into_owned()),
        Err(_) => {
            let error = parastiff::Error::InvalidModel {
                source_name: source_name.to_owned(),
                path: String::new(),
                line: None,
                column: None,
                snippet: None,
                reason: "the text is not valid Unicode: it holds a lone surrogate, which no \
                         model file can contain"
                    .to_owned(),
            };
            Err(core_error(py, &error, None))
        }
    }
}
