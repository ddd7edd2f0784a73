//! The `Tripteron` class: parameters, identity, and its batch methods over the core.

use parastiff::{Elbow, Section, Tripteron};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::args::{
    Int, Real, force_arg, identity_orientation, on_error_arg, one_point, points_arg,
};
use crate::batch::{self, Call, Quantity};
use crate::errors::core_error;
use crate::legs::{legs_to_py, plot_forward};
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
/// Frames and units of every method: platform points ``(x, y, z)`` in m in the global frame
/// (at the foot of leg Z); twists ``[dx, dy, dz, rx, ry, rz]`` (m, rad) and wrenches
/// ``[fx, fy, fz, mx, my, mz]`` (N, N·m) in the global frame at the platform point;
/// ``K`` maps twist to wrench, ``w = K t``.
///
/// Every method takes one point, shape ``(3,)``, or a batch, shape ``(N, 3)``. A batch runs
/// in parallel with the GIL released; a C-contiguous float64 input is read in place and the
/// core writes its results straight into the returned array (allocated by numpy, so a batch
/// too large for memory raises ``MemoryError``). Ctrl-C during a long batch raises
/// ``KeyboardInterrupt`` within about 50 ms and returns nothing. ``on_error="raise"``
/// (default) raises the error of the first failing row (``index`` and ``status``
/// attributes, message ``"row i of N (status): ..."``); ``on_error="nan"`` fills failing rows
/// with NaN and returns ``(values, ok)`` where ``ok`` is a boolean array of shape ``(N,)`` (a
/// bool for one point) marking the valid rows; ``on_error="status"`` fills them with NaN too
/// and returns ``(values, status)`` where ``status`` names why each row failed, as the core
/// found it while computing it: one of :data:`parastiff.STATUSES` per row (``"ok"``,
/// ``"unreachable"``, ``"singular"``, ``"invalid"`` or ``"failed"``; a str for one point).
/// :meth:`status` gives each row's status from posing the legs alone (no stiffness).
///
/// Examples
/// --------
/// >>> import parastiff as ps
/// >>> robot = ps.Tripteron()
/// >>> robot.stiffness([0.5, 0.5, 0.5]).shape
/// (6, 6)
#[pyclass(frozen, module = "parastiff._parastiff", name = "Tripteron")]
pub struct PyTripteron {
    pub robot: Tripteron,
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
    ) -> PyResult<Self> {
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
        Ok(PyTripteron { robot })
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
    fn to_model(&self) -> crate::model::PyModel {
        crate::model::PyModel {
            model: self.robot.to_model(),
        }
    }

    /// Pickle support: a ``Tripteron`` is rebuilt from its keyword parameters.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        Ok((PyTuple::empty(py), self.params_dict(py)?))
    }

    /// The Cartesian stiffness matrix ``K`` at one or many platform points.
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape (3,) or (N, 3)
    ///     Platform point(s) ``(x, y, z)``, m, global frame. A C-contiguous float64 array is
    ///     read in place; anything else is converted once.
    /// method : str, default "vjm"
    ///     One of :data:`parastiff.METHODS`: Virtual Joint Modelling with analytic
    ///     Jacobians, Matrix Structural Analysis, or VJM with finite-difference Jacobians
    ///     (the paper's way; slower).
    /// solver : str, optional
    ///     Linear solver of MSA, one of :data:`parastiff.SOLVERS` (default: the core's
    ///     default solver); only with ``method="msa"``.
    /// on_error : {"raise", "nan", "status"}, default "raise"
    ///     Batch policy for singular, unreachable or non-finite poses (see the class notes).
    ///
    /// Returns
    /// -------
    /// K : ndarray of float64, shape (6, 6) or (N, 6, 6)
    ///     ``w = K t`` with the twist ``t`` (m, rad) and the wrench ``w`` (N, N·m) in the global
    ///     frame at the platform point; symmetric positive definite. Units: N/m, N/rad,
    ///     N·m/m, N·m/rad blocks. Written by the core straight into the returned array.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``: which rows are valid. With ``on_error="status"``, a
    ///     str or ndarray of str, shape (N,), instead: each row's status name.
    ///
    /// Raises
    /// ------
    /// SingularPoseError, UnreachablePoseError
    ///     At a singular or unreachable pose (first failing row of a batch).
    /// InvalidParameterError
    ///     For a wrong shape, a non-finite coordinate or an unknown method/solver/on_error.
    /// MemoryError
    ///     If the output array cannot be allocated.
    /// KeyboardInterrupt
    ///     On Ctrl-C during a long batch (checked every ~50 ms).
    #[pyo3(signature = (points, method = "vjm", *, solver = None, on_error = "raise"))]
    fn stiffness<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        self.per_row(py, points, call, Quantity::Stiffness)
    }

    /// The compliance ``C = K⁻¹`` at one or many platform points, by a Cholesky
    /// factorisation of ``K`` in the core.
    ///
    /// Parameters
    /// ----------
    /// points, method, solver, on_error
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// C : ndarray of float64, shape (6, 6) or (N, 6, 6)
    ///     ``t = C w`` (m/N, m/(N·m), rad/N, rad/(N·m) blocks), exactly symmetric.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``. With ``on_error="status"``, each row's status name
    ///     (str, or ndarray of str, shape (N,)) instead.
    ///
    /// Raises
    /// ------
    /// SingularPoseError, UnreachablePoseError, InvalidParameterError
    ///     As in :meth:`stiffness`.
    /// SingularSystemError
    ///     If ``K`` is not positive definite.
    #[pyo3(signature = (points, method = "vjm", *, solver = None, on_error = "raise"))]
    fn compliance<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        self.per_row(py, points, call, Quantity::Compliance)
    }

    /// The eigenvalues of ``K``, ascending, at one or many platform points.
    ///
    /// Parameters
    /// ----------
    /// points, method, solver, on_error
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// eigenvalues : ndarray of float64, shape (6,) or (N, 6)
    ///     ``λ₁ ≤ … ≤ λ₆``, all ``> 0`` (``K`` is checked positive definite first). Units are
    ///     mixed (N/m and N·m/rad), so the values depend on the unit of length.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``. With ``on_error="status"``, each row's status name
    ///     (str, or ndarray of str, shape (N,)) instead.
    ///
    /// Raises
    /// ------
    /// SingularPoseError, UnreachablePoseError, InvalidParameterError, SingularSystemError
    ///     As in :meth:`compliance`.
    #[pyo3(signature = (points, method = "vjm", *, solver = None, on_error = "raise"))]
    fn eigenvalues<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        self.per_row(py, points, call, Quantity::Eigenvalues)
    }

    /// The platform deflection twist ``t = K⁻¹ w`` under a wrench.
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape (3,) or (N, 3)
    ///     Platform point(s), m, global frame.
    /// wrench : array_like, shape (6,) or (N, 6)
    ///     ``[fx, fy, fz, mx, my, mz]``, N and N·m, global frame at the platform point. One
    ///     wrench applies to every point; ``(N, 6)`` gives one wrench per point; one point with
    ///     ``(M, 6)`` wrenches gives ``M`` twists of the same pose (one stiffness).
    /// method, solver
    ///     As in :meth:`stiffness`.
    /// on_error : {"raise", "nan", "status"}, default "raise"
    ///     As in :meth:`stiffness`. A row of an ``(N, 6)`` or ``(M, 6)`` wrench array with a
    ///     non-finite value is a failing row like a non-finite point: status ``"invalid"``
    ///     (the pose's own status if its pose fails too), NaN values with
    ///     ``"nan"``/``"status"``, an :class:`InvalidParameterError` naming the row with
    ///     ``"raise"``.
    ///
    /// Returns
    /// -------
    /// t : ndarray of float64, shape (6,) or (N, 6)
    ///     ``[dx, dy, dz, rx, ry, rz]``, m and rad, global frame at the platform point.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``. With ``on_error="status"``, each row's status name
    ///     (str, or ndarray of str, shape (N,)) instead.
    ///
    /// Raises
    /// ------
    /// SingularPoseError, UnreachablePoseError, InvalidParameterError
    ///     As in :meth:`stiffness`; also for a wrench of shape ``(6,)`` (one for every row)
    ///     that is not finite, whatever ``on_error``, and for mismatched row counts.
    #[pyo3(signature = (points, wrench, method = "vjm", *, solver = None, on_error = "raise"))]
    fn deflection<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        wrench: &Bound<'py, PyAny>,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        let pts = points_arg(points)?;
        batch::deflection(
            py,
            (&self.robot, pts.rows::<3>()?, pts.single),
            wrench,
            call,
        )
    }

    /// The worst translational deflection over all force directions.
    ///
    /// For a pure force of magnitude ``force`` in any direction, the largest ``‖[dx, dy, dz]‖``
    /// is ``force · λ_max(C_tt)``, with ``C_tt`` the translational 3×3 block of ``C = K⁻¹``
    /// (the paper's Fig. 5).
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape (3,) or (N, 3)
    ///     Platform point(s), m, global frame.
    /// force : float, default 1000.0
    ///     Force magnitude, N (finite, > 0).
    /// method, solver, on_error
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// deflection : float or ndarray of float64, shape (N,)
    ///     Worst-case deflection, m.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``. With ``on_error="status"``, each row's status name
    ///     (str, or ndarray of str, shape (N,)) instead.
    #[pyo3(signature = (points, force = Real::from(1000.0), method = "vjm", *, solver = None, on_error = "raise"),
        text_signature = "(self, /, points, force=1000.0, method='vjm', *, solver=None, on_error='raise')")]
    fn max_deflection<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        force: Real,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.worst(py, points, &force, (method, solver, on_error), false)
    }

    /// The worst-case deflection and the force direction that attains it.
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape (3,) or (N, 3)
    ///     Platform point(s), m, global frame.
    /// force : float, default 1000.0
    ///     Force magnitude, N (finite, > 0).
    /// method, solver, on_error
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// deflection : float or ndarray of float64, shape (N,)
    ///     ``force · λ_max(C_tt)``, m (as :meth:`max_deflection`).
    /// direction : ndarray of float64, shape (3,) or (N, 3)
    ///     Unit force direction of the worst case, global frame (sign arbitrary).
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``. With ``on_error="status"``, each row's status name
    ///     (str, or ndarray of str, shape (N,)) instead.
    #[pyo3(signature = (points, force = Real::from(1000.0), method = "vjm", *, solver = None, on_error = "raise"),
        text_signature = "(self, /, points, force=1000.0, method='vjm', *, solver=None, on_error='raise')")]
    fn worst_case<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        force: Real,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.worst(py, points, &force, (method, solver, on_error), true)
    }

    /// The 2-norm condition number ``λ_max(K) / λ_min(K)`` of the stiffness.
    ///
    /// It measures how unevenly the robot resists twists in different directions; it is
    /// *not* a distance to a kinematic singularity (for this robot it stays bounded as a leg
    /// folds: the fold is not a stiffness singularity).
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape (3,) or (N, 3)
    ///     Platform point(s), m, global frame.
    /// method, solver, on_error
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// cond : float or ndarray of float64, shape (N,)
    ///     Dimensionless, ``>= 1`` (``inf`` if ``K`` is not positive definite). Note that
    ///     ``K`` mixes units (N/m and N·m/rad), so the value depends on the unit of length.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``. With ``on_error="status"``, each row's status name
    ///     (str, or ndarray of str, shape (N,)) instead.
    #[pyo3(signature = (points, method = "vjm", *, solver = None, on_error = "raise"))]
    fn condition_number<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        self.per_row(py, points, call, Quantity::ConditionNumber)
    }

    /// Inverse kinematics of every leg (paper eqs. 2–7).
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape (3,) or (N, 3)
    ///     Platform point(s), m, global frame.
    /// on_error : {"raise", "nan", "status"}, default "raise"
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// joints : ndarray of float64, shape (3, 4) or (N, 3, 4)
    ///     One row per leg in the order X, Y, Z; columns ``[d, q1, q2, q3]``: the actuator
    ///     displacement ``d`` (m) and the passive joint angles (rad), ``q3 = -q1 - q2``.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``. With ``on_error="status"``, each row's status name
    ///     (str, or ndarray of str, shape (N,)) instead.
    #[pyo3(signature = (points, *, on_error = "raise"))]
    fn inverse_kinematics<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let policy = on_error_arg(py, on_error)?;
        let pts = points_arg(points)?;
        let (rows, robot) = (pts.rows::<3>()?, &self.robot);
        batch::joints(py, (rows.len(), pts.single), policy, &[3, 4], |i, out| {
            let legs = robot.inverse_kinematics(rows[i])?;
            for (leg, v) in legs.iter().zip(out.chunks_exact_mut(4)) {
                v[0] = leg.d;
                v[1..].copy_from_slice(&leg.q);
            }
            Ok(())
        })
    }

    /// What the core finds at each pose, posing the legs only (no stiffness).
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape (3,) or (N, 3)
    ///     Platform point(s), m, global frame.
    ///
    /// Returns
    /// -------
    /// status : str or ndarray of str, shape (N,)
    ///     Per row one of :data:`parastiff.STATUSES` other than ``"failed"``: ``"ok"``,
    ///     ``"unreachable"`` (a leg cannot reach), ``"singular"`` (a leg is folded or
    ///     stretched within ``singularity_tolerance``) or ``"invalid"`` (non-finite
    ///     coordinates).
    ///
    /// Raises
    /// ------
    /// InvalidParameterError
    ///     For a wrong shape or a non-numeric argument.
    #[pyo3(signature = (points))]
    fn status<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let pts = points_arg(points)?;
        batch::statuses(py, (&self.robot, pts.rows::<3>()?, pts.single))
    }

    /// The legs placed in the global frame at one platform point, for drawing.
    ///
    /// Parameters
    /// ----------
    /// point : array_like, shape (3,)
    ///     Platform point, m, global frame.
    /// orientation : None or array_like, shape (3, 3), optional
    ///     The Tripteron's platform does not rotate: only ``None`` or the identity.
    ///
    /// Returns
    /// -------
    /// legs : list of dict
    ///     In the order X, Y, Z: ``{"name": str, "attachment": ndarray (3,), "elements":
    ///     [...]}`` (``attachment``: where the leg holds the platform, the start of its last
    ///     element), each element ``{"kind": "joint" | "beam" | "rigid", "joint": "revolute"
    ///     | "prismatic" | None, "elastic": bool, "start": ndarray (3,), "end": ndarray (3,),
    ///     "axis": ndarray (3,) | None}`` in chain order from the ground (m, global frame);
    ///     a joint also has ``"joint_type"`` (the joint it is a DOF of: ``"revolute"``,
    ///     ``"prismatic"``, and for models ``"universal"``, ``"spherical"``) and
    ///     ``"joint_index"`` (that joint's index in the leg), a rigid element ``"role"``:
    ///     ``"travel"`` (the displacement of the prismatic joint before it), ``"platform"``
    ///     (the last element, attachment point to platform point) or ``"offset"``.
    ///
    /// Raises
    /// ------
    /// SingularPoseError, UnreachablePoseError, InvalidParameterError
    ///     As in :meth:`stiffness`.
    #[pyo3(signature = (point, orientation = None))]
    fn posed_legs<'py>(
        &self,
        py: Python<'py>,
        point: &Bound<'py, PyAny>,
        orientation: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        identity_orientation(py, orientation)?;
        let p = one_point(py, point)?;
        let legs = self
            .robot
            .posed_legs(p)
            .map_err(|e| core_error(py, &e, None))?;
        Ok(legs_to_py(py, &legs, None)?.into_any())
    }

    /// Draws the posed robot in 3-D: forwards to :func:`parastiff.show.plot_mechanism`.
    ///
    /// Parameters
    /// ----------
    /// point : array_like, shape (3,)
    ///     Platform point, m.
    /// orientation : None, optional
    ///     As in :meth:`posed_legs`.
    /// ax : matplotlib 3-D axes, optional
    ///     Where to draw (a new figure if omitted).
    /// **kw
    ///     Passed on to ``plot_mechanism``.
    ///
    /// Returns
    /// -------
    /// object
    ///     What ``plot_mechanism`` returns (the axes).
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

impl PyTripteron {
    /// A [`Quantity`] at `points`.
    fn per_row<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        call: Call,
        quantity: Quantity,
    ) -> PyResult<Bound<'py, PyAny>> {
        let pts = points_arg(points)?;
        batch::per_row(
            py,
            (&self.robot, pts.rows::<3>()?, pts.single),
            call,
            quantity,
        )
    }

    /// `max_deflection` (`with_direction = false`) and `worst_case`.
    fn worst<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        force: &Real,
        (method, solver, on_error): (&str, Option<&str>, &str),
        with_direction: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        let force = force_arg(py, force)?;
        let pts = points_arg(points)?;
        let rows = (&self.robot, pts.rows::<3>()?, pts.single);
        batch::worst(py, rows, call, force, with_direction)
    }
}
