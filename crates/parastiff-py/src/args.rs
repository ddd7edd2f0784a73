//! Python arguments into core inputs: names, policies, integers, and array-likes read in place.

use nalgebra::Point3;
use numpy::{PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use parastiff::Method;
use parastiff::batch::rotation_matrix;
use parastiff::names;
use pyo3::exceptions::{PyOverflowError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyInt, PyTuple};

use crate::errors::{Row, argument_row_error, invalid, name_error};

/// What a batch does with a failing row.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum OnError {
    /// Raise the first failing row's error (the default).
    Raise,
    /// Fill failing rows with NaN and return a validity mask next to the values.
    Nan,
    /// Fill failing rows with NaN and return each row's status name (the core's
    /// [`parastiff::batch::RowStatus::name`]) next to the values: why a row failed.
    Status,
    /// As `Status`, with each row's status code (`RowStatus as u8`, an index into
    /// `STATUSES`) instead of its name.
    Code,
}

/// `on_error=`.
pub fn on_error_arg(py: Python<'_>, on_error: &str) -> PyResult<OnError> {
    match on_error {
        "raise" => Ok(OnError::Raise),
        "nan" => Ok(OnError::Nan),
        "status" => Ok(OnError::Status),
        "code" => Ok(OnError::Code),
        other => Err(invalid(
            py,
            "on_error",
            other,
            "must be \"raise\", \"nan\", \"status\" or \"code\"",
        )),
    }
}

/// `method=` and `solver=`, through the core's name table.
pub fn method_arg(py: Python<'_>, method: &str, solver: Option<&str>) -> PyResult<Method> {
    names::method_from_names(method, solver).map_err(|e| name_error(py, e))
}

/// `force=`: finite and > 0.
pub fn force_arg(py: Python<'_>, force: &Real) -> PyResult<f64> {
    let force = force.get(py, "force")?;
    if force.is_finite() && force > 0.0 {
        Ok(force)
    } else {
        Err(invalid(py, "force", force, "must be finite and > 0"))
    }
}

/// A Python `int` of any size (a bool, float or string is a `TypeError`); checked against
/// its range by [`Int::in_range`], so `10**30` is an `InvalidParameterError`, not an
/// `OverflowError`.
pub struct Int {
    /// The value, if it fits in an `i64`.
    value: Option<i64>,
    /// Its `repr`, for the message when it does not.
    repr: String,
}

impl From<i64> for Int {
    fn from(v: i64) -> Self {
        Int {
            value: Some(v),
            repr: v.to_string(),
        }
    }
}

impl<'a, 'py> FromPyObject<'a, 'py> for Int {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if !obj.is_instance_of::<PyInt>() || obj.is_instance_of::<PyBool>() {
            let type_name = obj.get_type().name()?;
            return Err(PyTypeError::new_err(format!(
                "expected an int, not {type_name}"
            )));
        }
        Ok(Int {
            value: obj.extract::<i64>().ok(),
            repr: obj.repr()?.to_string(),
        })
    }
}

impl Int {
    /// The value if it is in `lo..=hi`, else `InvalidParameterError(name, reason)`.
    pub fn in_range(
        &self,
        py: Python<'_>,
        name: &str,
        lo: i64,
        hi: i64,
        reason: &str,
    ) -> PyResult<i64> {
        match self.value {
            Some(v) if (lo..=hi).contains(&v) => Ok(v),
            Some(v) => Err(invalid(py, name, v, reason)),
            None => Err(invalid(py, name, self.repr.as_str(), reason)),
        }
    }
}

/// A Python real number (`float`, `int`, anything with `__float__`); an `int` too large for a
/// float (`10**400`) is kept as out of range, so [`Real::get`] raises
/// `InvalidParameterError` rather than `OverflowError`.
pub struct Real {
    /// The value, if it converts to a float.
    value: Option<f64>,
    /// Its `repr`, for the message when it does not.
    repr: String,
}

impl From<f64> for Real {
    fn from(v: f64) -> Self {
        Real {
            value: Some(v),
            repr: v.to_string(),
        }
    }
}

impl<'a, 'py> FromPyObject<'a, 'py> for Real {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        match obj.extract::<f64>() {
            Ok(v) => Ok(Real::from(v)),
            Err(e) if e.is_instance_of::<PyOverflowError>(obj.py()) => Ok(Real {
                value: None,
                repr: obj.repr()?.to_string(),
            }),
            Err(e) => Err(e),
        }
    }
}

impl Real {
    /// The value, or `InvalidParameterError(name)` if it does not fit in a float.
    pub fn get(&self, py: Python<'_>, name: &str) -> PyResult<f64> {
        self.value
            .ok_or_else(|| invalid(py, name, self.repr.as_str(), "must be finite"))
    }
}

/// A C-contiguous float64 array of rows of width `W`, borrowed (not copied) when the argument
/// already is one, and its rows as `&[[f64; W]]`.
pub struct RowsArg<'py> {
    array: PyReadonlyArrayDyn<'py, f64>,
    /// The argument had shape `(W,)`: one row, and results drop the batch axis.
    pub single: bool,
}

impl RowsArg<'_> {
    /// The rows, straight from the array's buffer.
    pub fn rows<const W: usize>(&self) -> PyResult<&[[f64; W]]> {
        let flat = self
            .array
            .as_slice()
            .map_err(|e| PyTypeError::new_err(format!("internal: {e}")))?;
        Ok(flat.as_chunks::<W>().0)
    }
}

/// Converts any array-like of real numbers to a C-contiguous float64 array: no copy if it
/// already is one, else one copy by numpy.
fn float_array<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>()
        && a.is_c_contiguous()
    {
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
    if obj.is_none() {
        return Err(not_real("got None".to_owned()));
    }
    let array = np
        .call_method1("asarray", (obj,))
        .map_err(|e| not_real(e.to_string()))?;
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let dtype = array.getattr("dtype")?.str()?.to_string();
        return Err(not_real(format!("got dtype {dtype}")));
    }
    // `ascontiguousarray` makes a 0-d array 1-d, and its shape was then reported as (1,).
    let ndim: usize = array.getattr("ndim")?.extract()?;
    let convert = if ndim == 0 {
        "asarray"
    } else {
        "ascontiguousarray"
    };
    np.call_method1(convert, (array, "float64"))?
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| not_real("not convertible to float64".to_owned()))
}

/// Rows of width `W` from an array of shape `(W,)` (one row) or `(N, W)`.
pub fn rows_arg<'py, const W: usize>(
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<RowsArg<'py>> {
    let py = obj.py();
    let array = float_array(obj, name)?;
    let single = match *array.shape() {
        [w] if w == W => true,
        [_, w] if w == W => false,
        ref shape => {
            let shape = PyTuple::new(py, shape)?;
            return Err(invalid(
                py,
                name,
                shape,
                &format!("must have shape ({W},) or (N, {W})"),
            ));
        }
    };
    let array = array
        .try_readonly()
        .map_err(|e| PyTypeError::new_err(format!("{name}: {e}")))?;
    Ok(RowsArg { array, single })
}

/// `points`: shape `(3,)` or `(N, 3)`.
pub fn points_arg<'py>(obj: &Bound<'py, PyAny>) -> PyResult<RowsArg<'py>> {
    rows_arg::<3>(obj, "points")
}

/// Rejects a non-finite wrench given once for every row, before any work: it would make
/// every row invalid, so it is an argument error of the call, whatever `on_error`. A
/// non-finite wrench of a per-row array is not checked here: the core makes that row
/// [`RowStatus::Invalid`](parastiff::batch::RowStatus::Invalid), like a non-finite point.
fn check_common_wrench(py: Python<'_>, wrench: &[f64; 6]) -> PyResult<()> {
    match wrench.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(invalid(
            py,
            "wrench",
            *v,
            "must be finite (it applies to every row)",
        )),
        None => Ok(()),
    }
}

/// One point of shape `(3,)`.
pub fn one_point(py: Python<'_>, point: &Bound<'_, PyAny>) -> PyResult<Point3<f64>> {
    let arg = rows_arg::<3>(point, "point")?;
    match (arg.single, arg.rows::<3>()?) {
        (true, [p]) => Ok(Point3::from(*p)),
        _ => Err(invalid(py, "point", "a batch", "must have shape (3,)")),
    }
}

/// The orientations (row-major 3×3 matrices) given to a translational platform: each must
/// be the identity (within 1e-12).
pub fn identity_orientations(py: Python<'_>, matrices: &[[f64; 9]]) -> PyResult<()> {
    let identity = |m: &[f64; 9]| {
        m.iter()
            .enumerate()
            .all(|(k, v)| (v - if k % 4 == 0 { 1.0 } else { 0.0 }).abs() <= 1e-12)
    };
    match matrices.iter().position(|m| !identity(m)) {
        None => Ok(()),
        Some(i) => Err(invalid(
            py,
            "orientation",
            PyTuple::new(py, matrices[i])?,
            "must be None or the identity: the Tripteron's platform does not rotate",
        )),
    }
}

/// `orientation=` of a rotating platform: `None` (the mechanism's default), a `(3, 3)`
/// rotation for every point, `(N, 3, 3)` one per point, or anything with `.as_matrix()`
/// (scipy `Rotation`). Returns the row-major matrices and whether there is one for all.
pub fn orientation_arg<'py>(
    py: Python<'py>,
    orientation: Option<&Bound<'py, PyAny>>,
    n: usize,
) -> PyResult<Option<(RowsArg<'py>, bool)>> {
    let Some(o) = orientation.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    let o = if o.hasattr("as_matrix")? {
        o.call_method0("as_matrix")?
    } else {
        o.clone()
    };
    let array = float_array(&o, "orientation")?;
    let one = match *array.shape() {
        [3, 3] => true,
        [m, 3, 3] if m == n => false,
        ref shape => {
            let shape = PyTuple::new(py, shape)?;
            return Err(invalid(
                py,
                "orientation",
                shape,
                &format!("must have shape (3, 3) or ({n}, 3, 3), one rotation per point"),
            ));
        }
    };
    let flat = array.call_method1("reshape", ((-1i64, 9i64),))?;
    Ok(Some((rows_arg::<9>(&flat, "orientation")?, one)))
}

/// The error of per-row matrices that the core's `Oriented::new` refused, named by the first
/// row that is not a rotation (the core's [`rotation_matrix`]) and how many are not: the
/// core's error has no row. Only asked once the core has refused them, so a good batch is
/// checked once. `None` if every matrix is a rotation (the refusal was something else).
pub fn rotation_row_error(py: Python<'_>, matrices: &[[f64; 9]]) -> Option<PyErr> {
    let mut bad = matrices
        .iter()
        .enumerate()
        .filter_map(|(i, m)| rotation_matrix(m).err().map(|e| (i, e)));
    let (index, error) = bad.next()?;
    let row = Row {
        index,
        failed: 1 + bad.count(),
        total: matrices.len(),
    };
    Some(argument_row_error(py, &error, row))
}

/// The rows of a deflection batch: `(rows, single, wrenches)` for `n_points` points and the
/// `wrench` argument (one for all, one per point, or many at one point).
pub fn wrenches_arg<'a>(
    py: Python<'_>,
    n_points: usize,
    points_single: bool,
    ws: &'a RowsArg<'_>,
) -> PyResult<(usize, bool, parastiff::batch::Wrenches<'a>)> {
    use parastiff::batch::Wrenches;
    let wrench_rows = ws.rows::<6>()?;
    if let (true, [w]) = (ws.single, wrench_rows) {
        check_common_wrench(py, w)?;
    }
    let (n, single) = match (points_single, ws.single) {
        (_, true) => (n_points, points_single),
        (true, false) => (wrench_rows.len(), false),
        (false, false) if n_points == wrench_rows.len() => (n_points, false),
        (false, false) => {
            return Err(invalid(
                py,
                "wrench",
                PyTuple::new(py, [wrench_rows.len(), 6])?,
                &format!(
                    "must have shape (6,) or ({}, 6), one row per point",
                    n_points
                ),
            ));
        }
    };
    let wrenches = match (ws.single, wrench_rows) {
        (true, [w]) => Wrenches::One(*w),
        _ => Wrenches::PerRow(wrench_rows),
    };
    Ok((n, single, wrenches))
}
