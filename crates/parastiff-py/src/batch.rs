//! The one batch path of every class: fallible output allocation, the core batch run with
//! the GIL released and Ctrl-C checked between chunk groups, then the `on_error` policy; and
//! the per-method glue over it ([`per_row`], [`worst`], [`deflection`], [`joints`],
//! [`statuses`]), generic over the mechanism and its rows, so a class only converts its
//! arguments into core rows.

use std::panic::{AssertUnwindSafe, catch_unwind};

use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadwriteArrayDyn};
use parastiff::Method;
use parastiff::batch::{
    self, Column, Outcome, PoseRows, Quantity, RowStatus, Summary, WorstCaseOut,
};
use parastiff::kinematics::Mechanism;
use pyo3::exceptions::{PyMemoryError, PyRuntimeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyTuple};

use crate::args::{OnError, method_arg, on_error_arg, rows_arg, wrenches_arg};
use crate::errors::{Row, core_error, internal};
use crate::fork;

/// One output array of a batch, allocated by numpy (so a failed allocation is a
/// `MemoryError`, not an abort) and written in place by the core.
pub struct Output<'py> {
    array: Bound<'py, PyArrayDyn<f64>>,
    /// One value per row, returned as a Python float for a single row.
    scalar: bool,
}

impl<'py> Output<'py> {
    /// An uninitialised float64 array of shape `(n, *row_shape)`, or `row_shape` when `single`.
    pub fn new(py: Python<'py>, n: usize, single: bool, row_shape: &[usize]) -> PyResult<Self> {
        let mut shape = Vec::with_capacity(row_shape.len() + 1);
        if !single || row_shape.is_empty() {
            shape.push(n);
        }
        shape.extend_from_slice(row_shape);
        let array = py
            .import("numpy")?
            .call_method1("empty", (PyTuple::new(py, shape)?, "float64"))?
            .cast_into::<PyArrayDyn<f64>>()
            .map_err(|_| PyTypeError::new_err("internal: numpy.empty gave no float64 array"))?;
        Ok(Output {
            array,
            scalar: single && row_shape.is_empty(),
        })
    }

    /// The array's buffer, borrowed for writing.
    pub fn write(&self) -> PyResult<PyReadwriteArrayDyn<'py, f64>> {
        self.array
            .try_readwrite()
            .map_err(|e| PyTypeError::new_err(format!("internal: {e}")))
    }
}

/// A zeroed status buffer of `n` rows, allocated fallibly.
pub fn status_buffer(n: usize) -> PyResult<Vec<u8>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| PyMemoryError::new_err(format!("cannot allocate {n} status bytes")))?;
    v.resize(n, 0);
    Ok(v)
}

/// Runs a core batch with the GIL released. Between chunk groups the core asks `cancel`,
/// which re-attaches to check for signals: Ctrl-C becomes `KeyboardInterrupt` within one
/// group (≈ 50 ms). A panic in the core is caught and becomes `InternalError`.
pub fn drive<F>(py: Python<'_>, body: F) -> PyResult<Summary>
where
    F: FnOnce(&mut dyn FnMut() -> bool) -> parastiff::Result<Outcome> + Send,
{
    let mut interrupt: Option<PyErr> = None;
    let result = py.detach(|| {
        fork::in_a_live_pool(|| {
            let mut cancel = || {
                Python::attach(|py| match py.check_signals() {
                    Ok(()) => false,
                    Err(e) => {
                        interrupt = Some(e);
                        true
                    }
                })
            };
            catch_unwind(AssertUnwindSafe(|| body(&mut cancel)))
        })
    });
    let result = result.map_err(|e| {
        PyRuntimeError::new_err(format!(
            "cannot start the worker threads of this forked process: {e}"
        ))
    })?;
    match result {
        Err(payload) => Err(internal(py, payload.as_ref())),
        Ok(Err(e)) => Err(core_error(py, &e, None)),
        Ok(Ok(Outcome::Cancelled)) => Err(interrupt
            .unwrap_or_else(|| PyTypeError::new_err("internal: batch cancelled without a signal"))),
        Ok(Ok(Outcome::Finished(s))) => Ok(s),
    }
}

/// The batch's Python result under `policy`: with `"raise"` the first failing row raises
/// (naming its row and status); otherwise the outputs (a float for a single scalar row),
/// followed with `"nan"` by the validity mask, with `"status"` by each row's status name.
pub fn finish<'py>(
    py: Python<'py>,
    summary: Summary,
    status: &[u8],
    single: bool,
    policy: OnError,
    outputs: Vec<Output<'py>>,
) -> PyResult<Bound<'py, PyAny>> {
    if let (OnError::Raise, Some((index, error))) = (policy, &summary.first_error) {
        let row = (!single).then_some(Row {
            index: *index,
            failed: summary.failed,
            total: status.len(),
        });
        return Err(core_error(py, error, row));
    }
    let mut values: Vec<Bound<'py, PyAny>> = Vec::with_capacity(outputs.len() + 1);
    for out in outputs {
        if out.scalar {
            values.push(out.array.get_item(0)?.into_any());
        } else {
            values.push(out.array.into_any());
        }
    }
    match policy {
        OnError::Raise => {}
        OnError::Nan => values.push(mask(py, status, single)?),
        OnError::Status => values.push(status_names(py, status, single)?),
        OnError::Code => values.push(status_codes(py, status, single)?),
    }
    if values.len() == 1 {
        Ok(values.remove(0))
    } else {
        Ok(PyTuple::new(py, values)?.into_any())
    }
}

/// Which rows are valid: a bool array (a bool for a single row).
fn mask<'py>(py: Python<'py>, status: &[u8], single: bool) -> PyResult<Bound<'py, PyAny>> {
    let ok = RowStatus::Ok as u8;
    if single {
        return Ok(PyBool::new(py, status.first() == Some(&ok))
            .to_owned()
            .into_any());
    }
    PyArray1::from_slice(py, status).call_method1("__eq__", (ok,))
}

/// The status codes of every row (`uint8` array, indices into `STATUSES`), or one `int`
/// for a single row.
fn status_codes<'py>(py: Python<'py>, status: &[u8], single: bool) -> PyResult<Bound<'py, PyAny>> {
    if single {
        let code = status.first().copied().unwrap_or(RowStatus::Failed as u8);
        return Ok(code.into_pyobject(py)?.into_any());
    }
    Ok(PyArray1::from_slice(py, status).into_any())
}

/// The status names of every row (`numpy` str array), or one `str` for a single row.
pub fn status_names<'py>(
    py: Python<'py>,
    status: &[u8],
    single: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let names = RowStatus::ALL.map(RowStatus::name);
    if single {
        let code = status.first().copied().and_then(RowStatus::from_code);
        return Ok(code
            .map_or("failed", RowStatus::name)
            .into_pyobject(py)?
            .into_any());
    }
    let table = py
        .import("numpy")?
        .call_method1("asarray", (PyTuple::new(py, names)?,))?;
    table.call_method1("take", (PyArray1::from_slice(py, status),))
}

/// The whole batch path: allocates one output per row shape (`(n, *shape)`, or `shape` when
/// `single`) and a status buffer, runs `body(buffers, status, cancel)` with the GIL released,
/// and applies `policy`.
pub fn evaluate<'py, F>(
    py: Python<'py>,
    n: usize,
    single: bool,
    policy: OnError,
    row_shapes: &[&[usize]],
    body: F,
) -> PyResult<Bound<'py, PyAny>>
where
    F: FnOnce(&mut [&mut [f64]], &mut [u8], &mut dyn FnMut() -> bool) -> parastiff::Result<Outcome>
        + Send,
{
    let outputs = row_shapes
        .iter()
        .map(|shape| Output::new(py, n, single, shape))
        .collect::<PyResult<Vec<_>>>()?;
    let mut status = status_buffer(n)?;
    let summary = {
        let mut guards = outputs
            .iter()
            .map(Output::write)
            .collect::<PyResult<Vec<_>>>()?;
        let mut buffers = guards
            .iter_mut()
            .map(|g| g.as_slice_mut())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| PyTypeError::new_err(format!("internal: {e}")))?;
        drive(py, |cancel| body(&mut buffers, &mut status, cancel))?
    };
    finish(py, summary, &status, single, policy, outputs)
}

/// The arguments every stiffness batch method shares, converted in this order (so the first
/// bad one is the one reported): `method=` with `solver=`, then `on_error=`.
#[derive(Clone, Copy)]
pub struct Call {
    /// The stiffness method and its solver.
    pub method: Method,
    /// What to do with a failing row.
    pub policy: OnError,
}

impl Call {
    /// Converts `method`, `solver` and `on_error` through the core's name tables.
    pub fn new(
        py: Python<'_>,
        method: &str,
        solver: Option<&str>,
        on_error: &str,
    ) -> PyResult<Self> {
        let method = method_arg(py, method, solver)?;
        let policy = on_error_arg(py, on_error)?;
        Ok(Call { method, policy })
    }
}

/// The shape of one row's output of `quantity` (its values as numpy shows them).
fn row_shape(quantity: Quantity) -> &'static [usize] {
    match quantity {
        Quantity::Stiffness | Quantity::Compliance => &[6, 6],
        Quantity::Eigenvalues => &[6],
        _ => &[],
    }
}

/// `quantity` of `mechanism` at every row, under `call`'s method and policy; `single` drops
/// the batch axis.
pub fn per_row<'py, M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    py: Python<'py>,
    (mechanism, rows, single): (&M, &R, bool),
    call: Call,
    quantity: Quantity,
) -> PyResult<Bound<'py, PyAny>> {
    evaluate(
        py,
        rows.rows(),
        single,
        call.policy,
        &[row_shape(quantity)],
        |out, st, cancel| {
            batch::evaluate(mechanism, rows, call.method, quantity, out[0], st, cancel)
        },
    )
}

/// What a worst-case call returns besides the deflection.
#[derive(Clone, Copy)]
pub enum Worst {
    /// The deflection alone (`max_deflection`).
    Deflection,
    /// And its force direction (`worst_case`).
    WithDirection,
    /// And the twist under the worst force (`worst_case(..., twist=True)`).
    WithTwist,
}

/// The worst-case deflection under `force` at every row, with the outputs `worst` names.
pub fn worst<'py, M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    py: Python<'py>,
    (mechanism, rows, single): (&M, &R, bool),
    call: Call,
    force: f64,
    worst: Worst,
) -> PyResult<Bound<'py, PyAny>> {
    let shapes: &[&[usize]] = match worst {
        Worst::Deflection => &[&[]],
        Worst::WithDirection => &[&[], &[3]],
        Worst::WithTwist => &[&[], &[3], &[6]],
    };
    evaluate(
        py,
        rows.rows(),
        single,
        call.policy,
        shapes,
        |out, st, cancel| {
            let mut out = out.iter_mut();
            let (Some(deflection), direction, twist) = (out.next(), out.next(), out.next()) else {
                return Err(parastiff::Error::Internal {
                    detail: "worst_case takes 1 to 3 outputs",
                });
            };
            let out = WorstCaseOut {
                deflection,
                direction: direction.map(|d| &mut **d),
                twist: twist.map(|t| &mut **t),
            };
            batch::worst_case(mechanism, rows, force, call.method, out, st, cancel)
        },
    )
}

/// The deflection twists under the `wrench` argument (one for all rows, one per row, or many
/// at one point) at every row.
pub fn deflection<'py, M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    py: Python<'py>,
    (mechanism, rows, single_point): (&M, &R, bool),
    wrench: &Bound<'py, PyAny>,
    call: Call,
) -> PyResult<Bound<'py, PyAny>> {
    let ws = rows_arg::<6>(wrench, "wrench")?;
    let (n, single, wrenches) = wrenches_arg(py, rows.rows(), single_point, &ws)?;
    evaluate(py, n, single, call.policy, &[&[6]], |out, st, cancel| {
        batch::deflection(mechanism, rows, wrenches, call.method, out[0], st, cancel)
    })
}

/// Per-row joint values of shape `row_shape`, written by `row(i, out)` (a mechanism's own
/// inverse kinematics), under `policy`.
pub fn joints<'py, F>(
    py: Python<'py>,
    (n, single): (usize, bool),
    policy: OnError,
    row_shape: &[usize],
    row: F,
) -> PyResult<Bound<'py, PyAny>>
where
    F: Fn(usize, &mut [f64]) -> parastiff::Result<()> + Sync,
{
    let width = row_shape.iter().product::<usize>().max(1);
    evaluate(py, n, single, policy, &[row_shape], |out, st, cancel| {
        let mut cols = [Column::new(out[0], width)];
        batch::run(n, &mut cols, st, cancel, |i, _, o| row(i, o.column(0)))
    })
}

/// The status name of every row (posing the legs only), or one `str` for a single row.
pub fn statuses<'py, M: Mechanism + ?Sized, R: PoseRows + ?Sized>(
    py: Python<'py>,
    (mechanism, rows, single): (&M, &R, bool),
) -> PyResult<Bound<'py, PyAny>> {
    let mut status = status_buffer(rows.rows())?;
    drive(py, |cancel| {
        batch::status(mechanism, rows, &mut status, cancel)
    })?;
    status_names(py, &status, single)
}
