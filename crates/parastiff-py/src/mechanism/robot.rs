//! What a `Mechanism` wraps, and the argument handling its batch methods share: the rows of a
//! call (points and orientations) and the dispatch to the core type.

use std::sync::Arc;

use parastiff::batch::{Oriented, PoseRows, Rotations, rotation_matrix};
use parastiff::kinematics::Mechanism;
use parastiff::{Model, Tripteron};
use pyo3::prelude::*;

use super::PyMechanism;
use crate::args::{
    Real, force_arg, identity_orientations, orientation_arg, points_arg, rotation_row_error,
};
use parastiff::batch::Quantity;

use crate::batch::{self, Call, Worst};
use crate::errors::core_error;

/// The core mechanism a Python object wraps, shared with its subclass's typed handle.
pub enum Robot {
    /// The closed-form Tripteron.
    Tripteron(Arc<Tripteron>),
    /// A mechanism of a model file.
    Model(Arc<Model>),
}

/// `body` with `$m` bound to the wrapped mechanism as its own type (`&Tripteron` or
/// `&Model`): each arm is compiled for its type, so the core's batch loops stay monomorphic.
macro_rules! on_robot {
    ($robot:expr, $m:ident => $body:expr) => {
        match $robot {
            Robot::Tripteron($m) => {
                let $m: &Tripteron = $m;
                $body
            }
            Robot::Model($m) => {
                let $m: &Model = $m;
                $body
            }
        }
    };
}

impl PyMechanism {
    /// The base of a `Tripteron`.
    pub fn tripteron(robot: Arc<Tripteron>) -> Self {
        PyMechanism {
            robot: Robot::Tripteron(robot),
        }
    }

    /// The base of a `Model`.
    pub fn model(model: Arc<Model>) -> Self {
        PyMechanism {
            robot: Robot::Model(model),
        }
    }

    /// `points` (and `orientation`) as checked core rows, handed to `f` with whether there
    /// is one point: rows of points with the mechanism's default orientation when
    /// `orientation` is `None` (or, for the Tripteron, the identity), else oriented rows.
    pub(super) fn rows<'py, T>(
        &self,
        py: Python<'py>,
        (points, orientation): (&Bound<'py, PyAny>, Option<&Bound<'py, PyAny>>),
        f: impl FnOnce(&dyn PoseRows, bool) -> PyResult<T>,
    ) -> PyResult<T> {
        let pts = points_arg(points)?;
        let rows = pts.rows::<3>()?;
        let given = orientation_arg(py, orientation, rows.len())?;
        let default = match &self.robot {
            Robot::Tripteron(_) => {
                if let Some((m, _)) = &given {
                    identity_orientations(py, m.rows::<9>()?)?;
                }
                return f(&rows, pts.single);
            }
            Robot::Model(m) => m.default_orientation(),
        };
        let rotations = match &given {
            None => Rotations::One(default),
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

    /// A [`Quantity`] at every row.
    pub(super) fn per_row<'py>(
        &self,
        py: Python<'py>,
        at: (&Bound<'py, PyAny>, Option<&Bound<'py, PyAny>>),
        call: Call,
        quantity: Quantity,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.rows(py, at, |rows, single| {
            on_robot!(&self.robot, m => batch::per_row(py, (m, rows, single), call, quantity))
        })
    }

    /// `max_deflection` and `worst_case`, with the outputs `worst` asks for.
    pub(super) fn worst<'py>(
        &self,
        py: Python<'py>,
        at: (&Bound<'py, PyAny>, Option<&Bound<'py, PyAny>>),
        force: &Real,
        (method, solver, on_error): (&str, Option<&str>, &str),
        worst: Worst,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = Call::new(py, method, solver, on_error)?;
        let force = force_arg(py, force)?;
        self.rows(py, at, |rows, single| {
            on_robot!(&self.robot, m => batch::worst(py, (m, rows, single), call, force, worst))
        })
    }
}
