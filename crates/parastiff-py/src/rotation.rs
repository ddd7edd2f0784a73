//! Roll–pitch–yaw angles as a rotation matrix, built as the core builds a model file's `rpy`.

use nalgebra::UnitQuaternion;
use numpy::PyArray2;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use crate::errors::invalid;

/// The rotation matrix of URDF roll–pitch–yaw angles (rad), ``R = Rz(yaw)·Ry(pitch)·Rx(roll)``.
///
/// The convention of the model file's ``rpy`` (frames and ``[workspace] rpy``), built by the
/// same call the core makes (nalgebra's ``UnitQuaternion::from_euler_angles``), so
/// ``orientation=rpy_matrix(rpy)`` is the orientation a model with ``[workspace] rpy`` uses.
///
/// Parameters
/// ----------
/// rpy : array_like, shape (3,)
///     ``(roll, pitch, yaw)``, rad, finite.
///
/// Returns
/// -------
/// R : ndarray of float64, shape (3, 3)
///     The rotation, row-major as numpy shows it.
///
/// Raises
/// ------
/// InvalidParameterError
///     For a wrong shape, a non-numeric or a non-finite angle.
#[pyfunction]
#[pyo3(signature = (rpy))]
pub fn rpy_matrix<'py>(
    py: Python<'py>,
    rpy: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    // Three angles and nothing else: one message whatever the wrong shape.
    let [r, p, y]: [f64; 3] = rpy
        .extract()
        .map_err(|_| invalid(py, "rpy", rpy.clone(), "must be three angles, shape (3,)"))?;
    if let Some(v) = [r, p, y].into_iter().find(|v| !v.is_finite()) {
        return Err(invalid(py, "rpy", v, "must be finite"));
    }
    let m = UnitQuaternion::from_euler_angles(r, p, y).to_rotation_matrix();
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|k| m[(i, k)]).collect())
        .collect();
    PyArray2::from_vec2(py, &rows).map_err(|e| PyTypeError::new_err(format!("internal: {e}")))
}
