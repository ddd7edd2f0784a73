//! The `Model` class: any mechanism of a model file or preset, with the batch methods of
//! `Tripteron` plus `orientation=`.

use std::hash::{DefaultHasher, Hash, Hasher};

use parastiff::Model;
use parastiff::batch::{Oriented, PoseRows, Rotations, rotation_matrix};
use parastiff::kinematics::Mechanism;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};

use crate::args::{
    Real, force_arg, on_error_arg, one_point, orientation_arg, points_arg, rotation_row_error,
};
use crate::batch::{self, Call, Quantity};
use crate::errors::core_error;
use crate::legs::{legs_to_py, plot_forward};

/// A parallel mechanism described by a model file (``docs/model-format.md``) or a preset.
///
/// Build it with :meth:`from_file`, :meth:`from_toml` or :meth:`preset`. Every batch method
/// takes the arguments of the same ``Tripteron`` method plus ``orientation=``: ``None`` (the
/// model's default platform orientation), a ``(3, 3)`` rotation matrix for every point, an
/// ``(N, 3, 3)`` array (one per point), or any object with ``.as_matrix()`` (a scipy
/// ``Rotation``). Each matrix must be a rotation (``|RᵀR − I| <= 1e-9``, ``det R = +1``),
/// else :class:`InvalidParameterError` for the whole call, whatever ``on_error`` (for an
/// ``(N, 3, 3)`` array the message and ``index`` name the first bad row, ``failed`` counts
/// them). A ``Model`` is immutable, compares by its content, hashes by its TOML text and
/// pickles.
///
/// Examples
/// --------
/// >>> import parastiff as ps
/// >>> ps.Model.preset("tripteron").stiffness([0.5, 0.5, 0.5]).shape
/// (6, 6)
#[pyclass(frozen, module = "parastiff._parastiff", name = "Model")]
pub struct PyModel {
    pub model: Model,
}

/// Row `i`'s poses of `points` under `orientation`, checked, handed to `f`.
fn oriented<'py, T>(
    py: Python<'py>,
    model: &Model,
    points: &Bound<'py, PyAny>,
    orientation: Option<&Bound<'py, PyAny>>,
    f: impl FnOnce(&Oriented<'_>, bool) -> PyResult<T>,
) -> PyResult<T> {
    let pts = points_arg(points)?;
    let rows = pts.rows::<3>()?;
    let given = orientation_arg(py, orientation, rows.len())?;
    let rotations = match &given {
        None => Rotations::One(model.default_orientation()),
        Some((m, true)) => Rotations::One(
            rotation_matrix(&m.rows::<9>()?[0]).map_err(|e| core_error(py, &e, None))?,
        ),
        Some((m, false)) => Rotations::PerRow(m.rows::<9>()?),
    };
    let poses = Oriented::new(rows, rotations).map_err(|e| match rotations {
        Rotations::PerRow(ms) => {
            rotation_row_error(py, ms).unwrap_or_else(|| core_error(py, &e, None))
        }
        Rotations::One(_) => core_error(py, &e, None),
    })?;
    f(&poses, pts.single)
}

impl PyModel {
    /// A [`Quantity`] at `points` under `orientation`.
    fn per_row<'py>(
        &self,
        py: Python<'py>,
        (points, orientation): (&Bound<'py, PyAny>, Option<&Bound<'py, PyAny>>),
        call: Call,
        quantity: Quantity,
    ) -> PyResult<Bound<'py, PyAny>> {
        let model = &self.model;
        oriented(py, model, points, orientation, |rows, single| {
            batch::per_row(py, (model, rows, single), call, quantity)
        })
    }

    /// `max_deflection` (`with_direction = false`) and `worst_case`.
    fn worst<'py>(
        &self,
        py: Python<'py>,
        (points, orientation): (&Bound<'py, PyAny>, Option<&Bound<'py, PyAny>>),
        force: &Real,
        (method, solver, on_error): (&str, Option<&str>, &str),
        with_direction: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        let force = force_arg(py, force)?;
        let model = &self.model;
        oriented(py, model, points, orientation, |rows, single| {
            batch::worst(py, (model, rows, single), call, force, with_direction)
        })
    }
}

fn wrap(py: Python<'_>, r: parastiff::Result<Model>) -> PyResult<PyModel> {
    r.map(|model| PyModel { model })
        .map_err(|e| core_error(py, &e, None))
}

#[pymethods]
impl PyModel {
    /// The model of the TOML file at ``path``; :class:`InvalidModelError` names the file,
    /// the key path and the line of a mistake.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<PyModel> {
        // Without the GIL: a slow file system then blocks only this thread.
        let model = py.detach(|| Model::from_file(path));
        wrap(py, model)
    }

    /// The model of a TOML text (the model-file format).
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &Bound<'_, PyString>) -> PyResult<PyModel> {
        let text = unicode(py, text, "")?;
        wrap(py, Model::from_toml_str(&text))
    }

    /// The preset model ``name`` (see :meth:`presets`).
    #[staticmethod]
    fn preset(py: Python<'_>, name: &Bound<'_, PyString>) -> PyResult<PyModel> {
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

    /// The stiffness ``K`` (6×6) at one or many points: as ``Tripteron.stiffness``, plus
    /// ``orientation``.
    #[pyo3(signature = (points, method = "vjm", *, solver = None, orientation = None, on_error = "raise"))]
    fn stiffness<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        method: &str,
        solver: Option<&str>,
        orientation: Option<&Bound<'py, PyAny>>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        self.per_row(py, (points, orientation), call, Quantity::Stiffness)
    }

    /// The compliance ``C = K⁻¹``: as ``Tripteron.compliance``, plus ``orientation``.
    #[pyo3(signature = (points, method = "vjm", *, solver = None, orientation = None, on_error = "raise"))]
    fn compliance<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        method: &str,
        solver: Option<&str>,
        orientation: Option<&Bound<'py, PyAny>>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        self.per_row(py, (points, orientation), call, Quantity::Compliance)
    }

    /// The eigenvalues of ``K``, ascending: as ``Tripteron.eigenvalues``, plus ``orientation``.
    #[pyo3(signature = (points, method = "vjm", *, solver = None, orientation = None, on_error = "raise"))]
    fn eigenvalues<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        method: &str,
        solver: Option<&str>,
        orientation: Option<&Bound<'py, PyAny>>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        self.per_row(py, (points, orientation), call, Quantity::Eigenvalues)
    }

    /// ``λ_max / λ_min`` of ``K``: as ``Tripteron.condition_number``, plus ``orientation``.
    #[pyo3(signature = (points, method = "vjm", *, solver = None, orientation = None, on_error = "raise"))]
    fn condition_number<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        method: &str,
        solver: Option<&str>,
        orientation: Option<&Bound<'py, PyAny>>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        self.per_row(py, (points, orientation), call, Quantity::ConditionNumber)
    }

    /// The deflection twists ``t = K⁻¹ w``: as ``Tripteron.deflection``, plus ``orientation``.
    ///
    /// A non-finite row of a per-row wrench array makes that row ``"invalid"`` (the pose's
    /// own status if its pose fails too; NaN with ``on_error="nan"``/``"status"``, raised
    /// naming the row with ``"raise"``); one wrench of shape ``(6,)`` that is not finite is
    /// an argument error, whatever ``on_error``.
    #[pyo3(signature = (points, wrench, method = "vjm", *, solver = None, orientation = None, on_error = "raise"))]
    #[allow(clippy::too_many_arguments)]
    fn deflection<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        wrench: &Bound<'py, PyAny>,
        method: &str,
        solver: Option<&str>,
        orientation: Option<&Bound<'py, PyAny>>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        let model = &self.model;
        oriented(py, model, points, orientation, |rows, single| {
            batch::deflection(py, (model, rows, single), wrench, call)
        })
    }

    /// The worst translational deflection over all force directions (m): as
    /// ``Tripteron.max_deflection``, plus ``orientation``.
    #[pyo3(signature = (points, force = Real::from(1000.0), method = "vjm", *, solver = None, orientation = None, on_error = "raise"),
        text_signature = "(self, /, points, force=1000.0, method='vjm', *, solver=None, orientation=None, on_error='raise')")]
    #[allow(clippy::too_many_arguments)]
    fn max_deflection<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        force: Real,
        method: &str,
        solver: Option<&str>,
        orientation: Option<&Bound<'py, PyAny>>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let args = (method, solver, on_error);
        self.worst(py, (points, orientation), &force, args, false)
    }

    /// The worst deflection and its unit force direction: as ``Tripteron.worst_case``, plus
    /// ``orientation``.
    #[pyo3(signature = (points, force = Real::from(1000.0), method = "vjm", *, solver = None, orientation = None, on_error = "raise"),
        text_signature = "(self, /, points, force=1000.0, method='vjm', *, solver=None, orientation=None, on_error='raise')")]
    #[allow(clippy::too_many_arguments)]
    fn worst_case<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        force: Real,
        method: &str,
        solver: Option<&str>,
        orientation: Option<&Bound<'py, PyAny>>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let args = (method, solver, on_error);
        self.worst(py, (points, orientation), &force, args, true)
    }

    /// Each row's status (``"ok"``, ``"unreachable"``, ``"singular"``, ``"invalid"``).
    #[pyo3(signature = (points, *, orientation = None))]
    fn status<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        orientation: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let model = &self.model;
        oriented(py, model, points, orientation, |rows, single| {
            batch::statuses(py, (model, rows, single))
        })
    }

    /// The joint values, shape ``(total_dof,)`` or ``(N, total_dof)``: the legs' values
    /// concatenated in the order of :attr:`legs` (each leg's chain joints in file order; m
    /// for prismatic, rad for revolute).
    #[pyo3(signature = (points, orientation = None, *, on_error = "raise"))]
    fn inverse_kinematics<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        orientation: Option<&Bound<'py, PyAny>>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let policy = on_error_arg(py, on_error)?;
        let model = &self.model;
        let dof: usize = model.legs().iter().map(|l| l.dof()).sum();
        oriented(py, model, points, orientation, |rows, single| {
            let default = model.default_orientation();
            batch::joints(py, (rows.rows(), single), policy, &[dof], |i, out| {
                let legs = model.inverse_kinematics(rows.pose(i, &default))?;
                for (v, q) in out.iter_mut().zip(legs.iter().flatten().copied()) {
                    *v = q;
                }
                Ok(())
            })
        })
    }

    /// The posed legs at one pose, as ``Tripteron.posed_legs``; each joint's ``"joint_type"``
    /// is the model file's joint it is a DOF of (``"universal"``, ``"spherical"``, …).
    #[pyo3(signature = (point, orientation = None))]
    fn posed_legs<'py>(
        &self,
        py: Python<'py>,
        point: &Bound<'py, PyAny>,
        orientation: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        one_point(py, point)?;
        let model = &self.model;
        let legs = oriented(py, model, point, orientation, |rows, _| {
            let pose = rows.pose(0, &model.default_orientation());
            model.posed_legs(pose).map_err(|e| core_error(py, &e, None))
        })?;
        Ok(legs_to_py(py, &legs, Some(&model.file_joints()))?.into_any())
    }

    /// Draws the posed mechanism in 3-D: forwards to :func:`parastiff.show.plot_mechanism`.
    #[pyo3(signature = (point, orientation = None, ax = None, **kw))]
    fn plot<'py>(
        slf: &Bound<'py, Self>,
        point: &Bound<'py, PyAny>,
        orientation: Option<&Bound<'py, PyAny>>,
        ax: Option<&Bound<'py, PyAny>>,
        kw: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        plot_forward(slf.as_any(), point, orientation, ax, kw)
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
