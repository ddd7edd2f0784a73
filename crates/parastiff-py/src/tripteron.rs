//! The `Tripteron` class: its parameters and identity (its batch methods are the
//! `Mechanism` base class's).

use std::sync::Arc;

use parastiff::{Elbow, Section, Tripteron};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::args::{Int, Real};
use crate::errors::core_error;
use crate::mechanism::PyMechanism;
use crate::model::PyModel;
use crate::tripteron_params::{Keywords, Pair, params_hash, section_name};

/// The Tripteron parallel manipulator: three orthogonal P-R-R-R legs X, Y, Z over the
/// workspace cube ``[0, 1]³`` m (``docs/conventions.md``, "The legs"). The defaults are the
/// paper's robot.
///
/// Every parameter is keyword-only, in SI units, validated at construction (a NaN, infinite or
/// non-positive value raises :class:`InvalidParameterError`), and readable back as an
/// attribute of the same name. A ``Tripteron`` is immutable, compares and hashes by its
/// parameters, and pickles (so it can be sent to ``multiprocessing`` workers).
///
/// Parameters
/// ----------
/// link_lengths : sequence of 2 floats, default (0.75, 0.75)
///     Lengths ``(l1, l2)`` of each leg's two links, m.
/// section : {"solid", "hollow", "rectangle"}, optional
///     Link cross-section. Inferred when omitted: ``"rectangle"`` if ``width``/``height`` is
///     given, ``"hollow"`` if ``inner_diameter`` is given, else ``"solid"``.
/// diameter : float, optional
///     (Outer) diameter of a circular section, m. Default 0.15.
/// inner_diameter : float, optional
///     Bore of a hollow section, m, ``0 <= inner_diameter < diameter``. Required for
///     ``section="hollow"``.
/// width, height : float, optional
///     Extents of a rectangular section along the link's local y axis (in the leg's plane of
///     motion) and local z axis (along the actuator), m. Required for ``section="rectangle"``.
/// young_modulus : float, default 7.0e10
///     Young's modulus ``E`` of the links, Pa (the paper's aluminium).
/// shear_modulus : float, default 2.55e10
///     Shear modulus ``G`` of the links, Pa.
/// actuator_stiffness : float, default 1e6
///     Stiffness ``k_a`` of each prismatic actuator, N/m.
/// elbow : {1, -1}, default 1
///     Elbow branch of every leg: ``+1`` is ``sin q2 > 0`` (the paper's), ``-1`` the mirror.
/// elements_per_link : int, default 1
///     Beam elements per link in MSA, ``1 <= n <= MAX_ELEMENTS_PER_LINK`` (30); changes
///     nothing but the cost.
/// singularity_tolerance : float, default 1e-6
///     A leg is singular when ``|sin q2| <= singularity_tolerance`` (``0 <= tol < 1``).
///
/// Raises
/// ------
/// InvalidParameterError
///     If a parameter is out of its domain or the section arguments are inconsistent.
///
/// Notes
/// -----
/// The batch methods (:meth:`Mechanism.stiffness`, …) are those of :class:`Mechanism`, with
/// its frames, units and ``on_error`` policies; the platform only translates, so
/// ``orientation`` must be ``None`` or the identity. The global frame's origin is the foot
/// of leg Z.
///
/// Examples
/// --------
/// >>> import parastiff as ps
/// >>> robot = ps.Tripteron()
/// >>> robot.stiffness([0.5, 0.5, 0.5]).shape
/// (6, 6)
#[pyclass(frozen, extends = PyMechanism, module = "parastiff._parastiff", name = "Tripteron")]
pub struct PyTripteron {
    /// The robot, shared with the base class.
    pub robot: Arc<Tripteron>,
}

impl PyTripteron {
    /// The Python object of `robot`: its base and its typed handle.
    pub fn initializer(robot: Tripteron) -> PyClassInitializer<Self> {
        let robot = Arc::new(robot);
        PyClassInitializer::from(PyMechanism::tripteron(robot.clone()))
            .add_subclass(PyTripteron { robot })
    }
}

#[pymethods]
impl PyTripteron {
    #[new]
    #[pyo3(signature = (
        *,
        link_lengths = Pair([0.75, 0.75]),
        section = None,
        diameter = None,
        inner_diameter = None,
        width = None,
        height = None,
        young_modulus = Real::from(7.0e10),
        shear_modulus = Real::from(2.55e10),
        actuator_stiffness = Real::from(1e6),
        elbow = Int::from(1),
        elements_per_link = Int::from(1),
        singularity_tolerance = Real::from(1e-6),
    ), text_signature = "(*, link_lengths=(0.75, 0.75), section=None, diameter=None, \
        inner_diameter=None, width=None, height=None, young_modulus=70000000000.0, \
        shear_modulus=25500000000.0, actuator_stiffness=1000000.0, elbow=1, \
        elements_per_link=1, singularity_tolerance=1e-06)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        link_lengths: Pair,
        section: Option<&str>,
        diameter: Option<Real>,
        inner_diameter: Option<Real>,
        width: Option<Real>,
        height: Option<Real>,
        young_modulus: Real,
        shear_modulus: Real,
        actuator_stiffness: Real,
        elbow: Int,
        elements_per_link: Int,
        singularity_tolerance: Real,
    ) -> PyResult<PyClassInitializer<Self>> {
        let params = Keywords {
            link_lengths,
            section,
            diameter,
            inner_diameter,
            width,
            height,
            young_modulus,
            shear_modulus,
            actuator_stiffness,
            elbow,
            elements_per_link,
            singularity_tolerance,
        }
        .params(py)?;
        let robot = Tripteron::new(params).map_err(|e| core_error(py, &e, None))?;
        Ok(PyTripteron::initializer(robot))
    }

    /// Link lengths ``(l1, l2)``, m.
    #[getter]
    fn link_lengths(&self) -> (f64, f64) {
        let [a, b] = self.params().link_lengths;
        (a, b)
    }

    /// Link cross-section kind: ``"solid"``, ``"hollow"`` or ``"rectangle"``.
    #[getter]
    fn section(&self) -> &'static str {
        section_name(&self.params().section)
    }

    /// (Outer) diameter of a circular section, m; ``None`` for a rectangle.
    #[getter]
    pub(crate) fn diameter(&self) -> Option<f64> {
        match self.params().section {
            Section::SolidCircle { diameter } => Some(diameter),
            Section::HollowCircle { outer, .. } => Some(outer),
            _ => None,
        }
    }

    /// Bore of a hollow section, m; ``None`` otherwise.
    #[getter]
    pub(crate) fn inner_diameter(&self) -> Option<f64> {
        match self.params().section {
            Section::HollowCircle { inner, .. } => Some(inner),
            _ => None,
        }
    }

    /// Width (local y, in the leg's plane) of a rectangular section, m; ``None`` otherwise.
    #[getter]
    pub(crate) fn width(&self) -> Option<f64> {
        match self.params().section {
            Section::Rectangle { width, .. } => Some(width),
            _ => None,
        }
    }

    /// Height (local z, along the actuator) of a rectangular section, m; ``None`` otherwise.
    #[getter]
    pub(crate) fn height(&self) -> Option<f64> {
        match self.params().section {
            Section::Rectangle { height, .. } => Some(height),
            _ => None,
        }
    }

    /// Young's modulus ``E`` of the links, Pa.
    #[getter]
    fn young_modulus(&self) -> f64 {
        self.params().material.young_modulus
    }

    /// Shear modulus ``G`` of the links, Pa.
    #[getter]
    fn shear_modulus(&self) -> f64 {
        self.params().material.shear_modulus
    }

    /// Actuator stiffness ``k_a``, N/m.
    #[getter]
    fn actuator_stiffness(&self) -> f64 {
        self.params().actuator_stiffness
    }

    /// Elbow branch: ``+1`` (``sin q2 > 0``, the paper's) or ``-1``.
    #[getter]
    pub(crate) fn elbow(&self) -> i64 {
        match self.params().elbow {
            Elbow::Positive => 1,
            Elbow::Negative => -1,
        }
    }

    /// Beam elements per link in MSA.
    #[getter]
    fn elements_per_link(&self) -> usize {
        self.params().elements_per_link
    }

    /// A leg is singular when ``|sin q2| <= singularity_tolerance``.
    #[getter]
    fn singularity_tolerance(&self) -> f64 {
        self.params().singularity_tolerance
    }

    /// All constructor parameters as a new dict: ``Tripteron(**robot.params) == robot``.
    #[getter(params)]
    fn py_params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.params_dict(py)
    }

    /// Properties of the link cross-section: dict with ``area`` (m²), ``i_y``, ``i_z``
    /// (second moments about the local y and z axes, m⁴) and ``j`` (torsion constant, m⁴).
    #[getter]
    fn section_properties<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = self.params().section.properties();
        let d = PyDict::new(py);
        d.set_item("area", p.area)?;
        d.set_item("i_y", p.i_y)?;
        d.set_item("i_z", p.i_z)?;
        d.set_item("j", p.j)?;
        Ok(d)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let mut parts = Vec::new();
        for (k, v) in self.params_dict(py)?.iter() {
            if !v.is_none() {
                parts.push(format!("{}={}", k.str()?, v.repr()?));
            }
        }
        Ok(format!("Tripteron({})", parts.join(", ")))
    }

    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> Py<PyAny> {
        match other.cast::<PyTripteron>() {
            Ok(o) => (self.robot == o.get().robot)
                .into_pyobject(py)
                .map(|b| b.to_owned().into_any().unbind())
                .unwrap_or_else(|_| py.NotImplemented()),
            Err(_) => py.NotImplemented(),
        }
    }

    fn __hash__(&self) -> u64 {
        params_hash(self.params())
    }

    /// The same robot as a :class:`Model` (equal results at every point), compiled from a
    /// model file of these parameters: its ``to_toml()`` writes them as given and reads back
    /// (and pickles) to the same model, bit for bit.
    fn to_model<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyModel>> {
        Bound::new(py, PyModel::initializer(self.robot.to_model()))
    }

    /// Pickle support: a ``Tripteron`` is rebuilt from its keyword parameters.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        Ok((PyTuple::empty(py), self.params_dict(py)?))
    }
}
