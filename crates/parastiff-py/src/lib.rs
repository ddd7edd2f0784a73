//! Python bindings of parastiff: the extension module `parastiff._parastiff`.
//!
//! This crate only converts: Python arguments and array-likes into core types, core results
//! into numpy arrays, core [`Error`]s into the exception classes of `parastiff._errors`.
//! Every batch runs in the core's rayon-parallel workspace maps with the GIL released.

use std::hash::{DefaultHasher, Hash, Hasher};

use nalgebra::{Matrix6, Point3, Vector6};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods};
use parastiff::{
    Elbow, Error, Material, Method, MsaSolver, Section, Tripteron, TripteronParams, analysis,
    workspace,
};
use pyo3::BoundObject;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};

/// The Python module holding the exception classes (pure Python, so they carry attributes,
/// docstrings and pickle cleanly).
const ERRORS_MODULE: &str = "parastiff._errors";

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

/// Instantiates `parastiff._errors.<class>(message, **kwargs)` as a `PyErr`.
fn make_error<'py>(
    py: Python<'py>,
    class: &str,
    message: String,
    kwargs: impl FnOnce(&Bound<'py, PyDict>) -> PyResult<()>,
) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let cls = py.import(ERRORS_MODULE)?.getattr(class)?;
        let kw = PyDict::new(py);
        kwargs(&kw)?;
        Ok(PyErr::from_value(cls.call((message,), Some(&kw))?))
    };
    build().unwrap_or_else(|e| e)
}

/// `InvalidParameterError` for a bad argument of the bindings themselves.
fn invalid<'py, V>(py: Python<'py>, name: &str, value: V, reason: &str) -> PyErr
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

/// Where a failure sits in a batch: its row, how many rows failed, of how many.
#[derive(Clone, Copy)]
struct Row {
    index: usize,
    failed: usize,
    total: usize,
}

/// Maps a core [`Error`] to its Python exception; `row` names the first failing row of a batch.
fn core_error(py: Python<'_>, error: &Error, row: Option<Row>) -> PyErr {
    let message = match row {
        None => error.to_string(),
        Some(Row {
            index,
            failed: 1,
            total,
        }) => format!("row {index} of {total}: {error}"),
        Some(Row {
            index,
            failed,
            total,
        }) => format!(
            "row {index} (the first of {failed} failing rows out of {total}): {error}; \
             pass on_error=\"nan\" to get NaN rows and a validity mask"
        ),
    };
    let position = |kw: &Bound<'_, PyDict>| -> PyResult<()> {
        kw.set_item("index", row.map(|r| r.index))?;
        kw.set_item("failed", row.map(|r| r.failed))
    };
    match *error {
        Error::Unreachable {
            ref leg,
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
            ref leg,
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
                kw.set_item("method", method)?;
                kw.set_item("detail", detail)?;
                position(kw)
            })
        }
        // `Error` is non-exhaustive: a future variant still becomes a catchable error.
        _ => make_error(py, "ParastiffError", message, position),
    }
}

// ---------------------------------------------------------------------------------------------
// Arguments
// ---------------------------------------------------------------------------------------------

/// What a batch does with a failing row.
#[derive(Clone, Copy, PartialEq, Eq)]
enum OnError {
    /// Raise the first failing row's error (the default).
    Raise,
    /// Fill failing rows with NaN and return a validity mask next to the values.
    Nan,
}

fn on_error_arg(py: Python<'_>, on_error: &str) -> PyResult<OnError> {
    match on_error {
        "raise" => Ok(OnError::Raise),
        "nan" => Ok(OnError::Nan),
        other => Err(invalid(
            py,
            "on_error",
            other,
            "must be \"raise\" or \"nan\"",
        )),
    }
}

/// The solver names accepted by `solver=`.
const SOLVERS: &str = "\"dense\", \"sparse\" or \"chain\"";

fn solver_arg(py: Python<'_>, solver: &str) -> PyResult<MsaSolver> {
    match solver {
        "dense" => Ok(MsaSolver::Dense),
        "sparse" => Ok(MsaSolver::Sparse),
        "chain" => Ok(MsaSolver::Chain),
        other => Err(invalid(py, "solver", other, &format!("must be {SOLVERS}"))),
    }
}

fn method_arg(py: Python<'_>, method: &str, solver: Option<&str>) -> PyResult<Method> {
    let no_solver = |m: Method| match solver {
        None => Ok(m),
        Some(s) => Err(invalid(
            py,
            "solver",
            s,
            &format!("must be omitted unless method=\"msa\" (got method={method:?})"),
        )),
    };
    match method {
        "vjm" => no_solver(Method::Vjm),
        "vjm-fd" => no_solver(Method::VjmFiniteDifference),
        "msa" => Ok(Method::Msa(
            solver.map_or(Ok(MsaSolver::Dense), |s| solver_arg(py, s))?,
        )),
        "msa-dense" | "msa-sparse" | "msa-chain" => {
            let implied = &method[4..];
            match solver {
                Some(s) if s != implied => Err(invalid(
                    py,
                    "solver",
                    s,
                    &format!("must match method={method:?} or be omitted"),
                )),
                _ => Ok(Method::Msa(solver_arg(py, implied)?)),
            }
        }
        other => Err(invalid(
            py,
            "method",
            other,
            "must be \"vjm\", \"vjm-fd\", \"msa\", \"msa-dense\", \"msa-sparse\" or \"msa-chain\"",
        )),
    }
}

/// Converts any array-like of real numbers to a float64 numpy array (no copy if it already is).
fn float_array<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return Ok(a.clone());
    }
    let py = obj.py();
    let np = py.import("numpy")?;
    let not_real = |detail: String| {
        let type_name = obj
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_else(|_| "?".to_owned());
        invalid(
            py,
            name,
            type_name,
            &format!("must be an array-like of real numbers ({detail})"),
        )
    };
    let array = np
        .call_method1("asarray", (obj,))
        .map_err(|e| not_real(e.to_string()))?;
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let dtype = array.getattr("dtype")?.str()?.to_string();
        return Err(not_real(format!("got dtype {dtype}")));
    }
    array
        .call_method1("astype", ("float64",))?
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| not_real("not convertible to float64".to_owned()))
}

/// Rows of width `W` from an array of shape `(W,)` (one row, `single = true`) or `(N, W)`.
/// Goes through `as_array()`, so any memory order and strides are read correctly.
fn rows_arg<const W: usize>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vec<[f64; W]>, bool)> {
    let py = obj.py();
    let array = float_array(obj, name)?;
    let ro = array.readonly();
    let view = ro.as_array();
    let single = match *view.shape() {
        [w] if w == W => true,
        [_, w] if w == W => false,
        _ => {
            let shape = PyTuple::new(py, view.shape())?;
            return Err(invalid(
                py,
                name,
                shape,
                &format!("must have shape ({W},) or (N, {W})"),
            ));
        }
    };
    let rows = if single {
        vec![std::array::from_fn(|j| view[[j]])]
    } else {
        view.outer_iter()
            .map(|r| std::array::from_fn(|j| r[[j]]))
            .collect()
    };
    Ok((rows, single))
}

fn points_arg(obj: &Bound<'_, PyAny>) -> PyResult<(Vec<Point3<f64>>, bool)> {
    let (rows, single) = rows_arg::<3>(obj, "points")?;
    Ok((rows.into_iter().map(Point3::from).collect(), single))
}

// ---------------------------------------------------------------------------------------------
// Results
// ---------------------------------------------------------------------------------------------

/// A batch's values flattened row-major (NaN in failing rows), with the per-row status.
struct Batch {
    data: Vec<f64>,
    status: Status,
}

/// Which rows of a batch are valid, and the first error.
struct Status {
    ok: Vec<bool>,
    first_error: Option<(usize, Error)>,
    failed: usize,
}

/// Flattens per-row results into rows of `width` values written by `write`.
fn flatten<T>(
    results: Vec<parastiff::Result<T>>,
    width: usize,
    write: impl Fn(&T, &mut [f64]),
) -> Batch {
    let mut data = vec![f64::NAN; results.len() * width];
    let mut ok = Vec::with_capacity(results.len());
    let mut first_error = None;
    let mut failed = 0;
    for (i, (r, out)) in results
        .into_iter()
        .zip(data.chunks_mut(width.max(1)))
        .enumerate()
    {
        match r {
            Ok(v) => {
                write(&v, out);
                ok.push(true);
            }
            Err(e) => {
                failed += 1;
                first_error.get_or_insert((i, e));
                ok.push(false);
            }
        }
    }
    Batch {
        data,
        status: Status {
            ok,
            first_error,
            failed,
        },
    }
}

fn write_matrix6(k: &Matrix6<f64>, out: &mut [f64]) {
    for r in 0..6 {
        for c in 0..6 {
            out[6 * r + c] = k[(r, c)];
        }
    }
}

fn write_vector6(t: &Vector6<f64>, out: &mut [f64]) {
    out.copy_from_slice(t.as_slice());
}

/// Turns a batch into Python values: each output `(data, row_shape)` becomes an array of
/// shape `(N, *row_shape)` (or `row_shape`, or a float, for a single pose). With
/// `on_error="raise"` the first failing row raises; with `"nan"` the validity mask is appended.
fn finish<'py>(
    py: Python<'py>,
    status: Status,
    single: bool,
    policy: OnError,
    outputs: Vec<(Vec<f64>, &[usize])>,
) -> PyResult<Bound<'py, PyAny>> {
    let n = status.ok.len();
    if let (OnError::Raise, Some((index, error))) = (policy, &status.first_error) {
        let row = (!single).then_some(Row {
            index: *index,
            failed: status.failed,
            total: n,
        });
        return Err(core_error(py, error, row));
    }
    let mut values: Vec<Bound<'py, PyAny>> = Vec::with_capacity(outputs.len() + 1);
    for (data, row_shape) in outputs {
        if single && row_shape.is_empty() {
            values.push(data[0].into_pyobject(py)?.into_any());
            continue;
        }
        let mut shape = Vec::with_capacity(row_shape.len() + 1);
        if !single {
            shape.push(n);
        }
        shape.extend_from_slice(row_shape);
        let array = ArrayD::from_shape_vec(IxDyn(&shape), data)
            .map_err(|e| PyTypeError::new_err(format!("internal shape error: {e}")))?;
        values.push(array.into_pyarray(py).into_any());
    }
    if policy == OnError::Nan {
        if single {
            values.push(
                pyo3::types::PyBool::new(py, status.ok[0])
                    .to_owned()
                    .into_any(),
            );
        } else {
            values.push(status.ok.into_pyarray(py).into_any());
        }
    }
    if values.len() == 1 {
        Ok(values.pop().expect("one value"))
    } else {
        Ok(PyTuple::new(py, values)?.into_any())
    }
}

/// Splits row-major rows of `width` into column blocks of the given widths.
fn split_columns(data: &[f64], widths: &[usize]) -> Vec<Vec<f64>> {
    let width: usize = widths.iter().sum();
    let rows = data.len() / width;
    let mut out: Vec<Vec<f64>> = widths
        .iter()
        .map(|w| Vec::with_capacity(rows * w))
        .collect();
    for row in data.chunks(width) {
        let mut at = 0;
        for (o, w) in out.iter_mut().zip(widths) {
            o.extend_from_slice(&row[at..at + w]);
            at += w;
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// The Tripteron
// ---------------------------------------------------------------------------------------------

/// Default link diameter, m (the paper's).
const DEFAULT_DIAMETER: f64 = 0.15;

/// The Tripteron parallel manipulator: three orthogonal P-R-R-R legs X, Y, Z over the
/// workspace cube ``[0, 1]³`` m (SPEC §2). The defaults are the paper's robot.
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
///     Beam elements per link in MSA (``>= 1``; changes nothing but the cost).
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
/// in parallel with the GIL released. ``on_error="raise"`` (default) raises the error of the
/// first failing row (``index`` attribute, message ``"row i of N: ..."``);
/// ``on_error="nan"`` fills failing rows with NaN and returns ``(values, ok)`` where ``ok`` is
/// a boolean array of shape ``(N,)`` (a bool for one point) marking the valid rows.
///
/// Examples
/// --------
/// >>> import parastiff as ps
/// >>> robot = ps.Tripteron()
/// >>> robot.stiffness([0.5, 0.5, 0.5]).shape
/// (6, 6)
#[pyclass(frozen, module = "parastiff._parastiff", name = "Tripteron")]
struct PyTripteron {
    robot: Tripteron,
}

/// A pair of floats from any sequence.
struct Pair([f64; 2]);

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

impl PyTripteron {
    fn params(&self) -> &TripteronParams {
        self.robot.params()
    }

    /// The keyword parameters, in constructor order (irrelevant section keys are `None`).
    fn params_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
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

fn section_name(section: &Section) -> &'static str {
    match section {
        Section::SolidCircle { .. } => "solid",
        Section::HollowCircle { .. } => "hollow",
        Section::Rectangle { .. } => "rectangle",
        _ => "other",
    }
}

/// Builds the core section from the keyword arguments (see the class docstring).
fn section_arg(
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
        young_modulus = 7.0e10,
        shear_modulus = 2.55e10,
        actuator_stiffness = 1e6,
        elbow = 1,
        elements_per_link = 1,
        singularity_tolerance = 1e-6,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        link_lengths: Pair,
        section: Option<&str>,
        diameter: Option<f64>,
        inner_diameter: Option<f64>,
        width: Option<f64>,
        height: Option<f64>,
        young_modulus: f64,
        shear_modulus: f64,
        actuator_stiffness: f64,
        elbow: i64,
        elements_per_link: i64,
        singularity_tolerance: f64,
    ) -> PyResult<Self> {
        let section = section_arg(py, section, diameter, inner_diameter, width, height)?;
        let elbow = match elbow {
            1 => Elbow::Positive,
            -1 => Elbow::Negative,
            other => return Err(invalid(py, "elbow", other, "must be +1 or -1")),
        };
        let elements_per_link = usize::try_from(elements_per_link)
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| invalid(py, "elements_per_link", elements_per_link, "must be >= 1"))?;
        let params = TripteronParams {
            link_lengths: link_lengths.0,
            section,
            material: Material {
                young_modulus,
                shear_modulus,
            },
            actuator_stiffness,
            elbow,
            elements_per_link,
            singularity_tolerance,
        };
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
    fn diameter(&self) -> Option<f64> {
        match self.params().section {
            Section::SolidCircle { diameter } => Some(diameter),
            Section::HollowCircle { outer, .. } => Some(outer),
            _ => None,
        }
    }

    /// Bore of a hollow section, m; ``None`` otherwise.
    #[getter]
    fn inner_diameter(&self) -> Option<f64> {
        match self.params().section {
            Section::HollowCircle { inner, .. } => Some(inner),
            _ => None,
        }
    }

    /// Width (local y, in the leg's plane) of a rectangular section, m; ``None`` otherwise.
    #[getter]
    fn width(&self) -> Option<f64> {
        match self.params().section {
            Section::Rectangle { width, .. } => Some(width),
            _ => None,
        }
    }

    /// Height (local z, along the actuator) of a rectangular section, m; ``None`` otherwise.
    #[getter]
    fn height(&self) -> Option<f64> {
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
    fn elbow(&self) -> i64 {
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
        let p = self.params();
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
    ///     Platform point(s) ``(x, y, z)``, m, global frame.
    /// method : {"vjm", "msa", "vjm-fd", "msa-dense", "msa-sparse"}, default "vjm"
    ///     Virtual Joint Modelling with analytic Jacobians, Matrix Structural Analysis, or VJM
    ///     with finite-difference Jacobians (the paper's way; slower). All agree to ~1e-11.
    /// solver : {"dense", "sparse"}, optional
    ///     Linear solver of MSA (default ``"dense"``); only with ``method="msa"``.
    /// on_error : {"raise", "nan"}, default "raise"
    ///     Batch policy for singular, unreachable or non-finite poses (see the class notes).
    ///
    /// Returns
    /// -------
    /// K : ndarray of float64, shape (6, 6) or (N, 6, 6)
    ///     ``w = K t`` with the twist ``t`` (m, rad) and the wrench ``w`` (N, N·m) in the global
    ///     frame at the platform point; symmetric positive definite. Units: N/m, N/rad,
    ///     N·m/m, N·m/rad blocks.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``: which rows are valid.
    ///
    /// Raises
    /// ------
    /// SingularPoseError, UnreachablePoseError
    ///     At a singular or unreachable pose (first failing row of a batch).
    /// InvalidParameterError
    ///     For a wrong shape, a non-finite coordinate or an unknown method/solver/on_error.
    #[pyo3(signature = (points, method = "vjm", *, solver = None, on_error = "raise"))]
    fn stiffness<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let method = method_arg(py, method, solver)?;
        let policy = on_error_arg(py, on_error)?;
        let (pts, single) = points_arg(points)?;
        let robot = &self.robot;
        let batch = py.detach(|| {
            flatten(
                workspace::stiffness_map(robot, &pts, method),
                36,
                write_matrix6,
            )
        });
        finish(
            py,
            batch.status,
            single,
            policy,
            vec![(batch.data, &[6, 6])],
        )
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
    ///     ``(M, 6)`` wrenches gives ``M`` twists of the same pose.
    /// method, solver, on_error
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// t : ndarray of float64, shape (6,) or (N, 6)
    ///     ``[dx, dy, dz, rx, ry, rz]``, m and rad, global frame at the platform point.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``.
    ///
    /// Raises
    /// ------
    /// SingularPoseError, UnreachablePoseError, InvalidParameterError
    ///     As in :meth:`stiffness`; also for a non-finite wrench or mismatched row counts.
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
        let method = method_arg(py, method, solver)?;
        let policy = on_error_arg(py, on_error)?;
        let (pts, single_point) = points_arg(points)?;
        let (wrenches, single_wrench) = rows_arg::<6>(wrench, "wrench")?;
        let wrenches: Vec<Vector6<f64>> = wrenches.into_iter().map(Vector6::from).collect();
        for (i, w) in wrenches.iter().enumerate() {
            if let Some(v) = w.iter().find(|v| !v.is_finite()) {
                let at = if single_wrench {
                    String::new()
                } else {
                    format!(" (row {i})")
                };
                return Err(invalid(py, "wrench", *v, &format!("must be finite{at}")));
            }
        }
        if !single_point && !single_wrench && pts.len() != wrenches.len() {
            return Err(invalid(
                py,
                "wrench",
                PyTuple::new(py, [wrenches.len(), 6])?,
                &format!(
                    "must have shape (6,) or ({}, 6), one row per point",
                    pts.len()
                ),
            ));
        }
        let robot = &self.robot;
        let (batch, single, point_error) = py.detach(|| {
            if single_point && !single_wrench {
                // One pose, many wrenches: one stiffness, many solves.
                match robot.stiffness(pts[0], method) {
                    Ok(k) => {
                        // One factorisation-sized solve per wrench: cheap, no need for threads.
                        let res: Vec<_> = wrenches
                            .iter()
                            .map(|w| analysis::deflection(&k, w))
                            .collect();
                        (flatten(res, 6, write_vector6), false, None)
                    }
                    Err(e) => {
                        let res = wrenches.iter().map(|_| Err(e.clone())).collect();
                        (
                            flatten::<Vector6<f64>>(res, 6, write_vector6),
                            false,
                            Some(e),
                        )
                    }
                }
            } else if single_wrench {
                let res = workspace::deflection_map(robot, &pts, &wrenches[0], method);
                (flatten(res, 6, write_vector6), single_point, None)
            } else {
                let res = workspace::deflection_rows(robot, &pts, &wrenches, method);
                (flatten(res, 6, write_vector6), false, None)
            }
        });
        if let (OnError::Raise, Some(e)) = (policy, &point_error) {
            return Err(core_error(py, e, None));
        }
        finish(py, batch.status, single, policy, vec![(batch.data, &[6])])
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
    ///     Only with ``on_error="nan"``.
    #[pyo3(signature = (points, force = 1000.0, method = "vjm", *, solver = None, on_error = "raise"))]
    fn max_deflection<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        force: f64,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (batch, single, policy) = self.worst(py, points, force, method, solver, on_error)?;
        let mut cols = split_columns(&batch.data, &[1, 3]);
        cols.truncate(1);
        let data = cols.pop().unwrap_or_default();
        finish(py, batch.status, single, policy, vec![(data, &[])])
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
    ///     Only with ``on_error="nan"``.
    #[pyo3(signature = (points, force = 1000.0, method = "vjm", *, solver = None, on_error = "raise"))]
    fn worst_case<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        force: f64,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (batch, single, policy) = self.worst(py, points, force, method, solver, on_error)?;
        let mut cols = split_columns(&batch.data, &[1, 3]).into_iter();
        let (d, dir) = (
            cols.next().unwrap_or_default(),
            cols.next().unwrap_or_default(),
        );
        finish(
            py,
            batch.status,
            single,
            policy,
            vec![(d, &[]), (dir, &[3])],
        )
    }

    /// The 2-norm condition number ``λ_max(K) / λ_min(K)``: how close a pose is to a
    /// singularity (it grows without bound towards the cube edges where a leg folds).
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
    ///     Only with ``on_error="nan"``.
    #[pyo3(signature = (points, method = "vjm", *, solver = None, on_error = "raise"))]
    fn condition_number<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let method = method_arg(py, method, solver)?;
        let policy = on_error_arg(py, on_error)?;
        let (pts, single) = points_arg(points)?;
        let robot = &self.robot;
        let batch = py.detach(|| {
            let res = workspace::map_stiffness(robot, &pts, method, |k| {
                Ok(analysis::condition_number(k))
            });
            flatten(res, 1, |c, out| out[0] = *c)
        });
        finish(py, batch.status, single, policy, vec![(batch.data, &[])])
    }

    /// Inverse kinematics of every leg (paper eqs. 2–7).
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape (3,) or (N, 3)
    ///     Platform point(s), m, global frame.
    /// on_error : {"raise", "nan"}, default "raise"
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// joints : ndarray of float64, shape (3, 4) or (N, 3, 4)
    ///     One row per leg in the order X, Y, Z; columns ``[d, q1, q2, q3]``: the actuator
    ///     displacement ``d`` (m) and the passive joint angles (rad), ``q3 = -q1 - q2``.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``.
    #[pyo3(signature = (points, *, on_error = "raise"))]
    fn inverse_kinematics<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let policy = on_error_arg(py, on_error)?;
        let (pts, single) = points_arg(points)?;
        let robot = &self.robot;
        let batch = py.detach(|| {
            let res = workspace::map_points(&pts, |p| robot.inverse_kinematics(*p));
            flatten(res, 12, |legs, out| {
                for (leg, o) in legs.iter().zip(out.chunks_mut(4)) {
                    o[0] = leg.d;
                    o[1..].copy_from_slice(&leg.q);
                }
            })
        });
        finish(
            py,
            batch.status,
            single,
            policy,
            vec![(batch.data, &[3, 4])],
        )
    }
}

impl PyTripteron {
    /// The shared part of `max_deflection` and `worst_case`: rows `[deflection, direction]`.
    fn worst(
        &self,
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        force: f64,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<(Batch, bool, OnError)> {
        let method = method_arg(py, method, solver)?;
        let policy = on_error_arg(py, on_error)?;
        if !(force.is_finite() && force > 0.0) {
            return Err(invalid(py, "force", force, "must be finite and > 0"));
        }
        let (pts, single) = points_arg(points)?;
        let robot = &self.robot;
        let batch = py.detach(|| {
            flatten(
                workspace::worst_case_map(robot, &pts, force, method),
                4,
                |w, out| {
                    out[0] = w.deflection;
                    out[1..].copy_from_slice(w.direction.as_slice());
                },
            )
        });
        Ok((batch, single, policy))
    }
}

/// Native core of parastiff (import :mod:`parastiff` instead).
#[pymodule]
fn _parastiff(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTripteron>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
