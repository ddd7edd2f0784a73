//! The `Mechanism` base class of `Tripteron` and `Model`: every batch method written once,
//! with one signature for both (`orientation=` included), over the core mechanism the
//! object wraps.

use nalgebra::UnitQuaternion;
use parastiff::kinematics::Mechanism;
use parastiff::{Model, Tripteron};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{Real, on_error_arg, one_point};
use parastiff::batch::Quantity;

use crate::batch::{self, Call, Worst};
use crate::errors::core_error;
use crate::legs::{legs_to_py, plot_forward};

#[macro_use]
mod robot;
pub use robot::Robot;

/// A parallel mechanism: the base class of :class:`Tripteron` and :class:`Model`, holding
/// every batch method (it is not built directly).
///
/// Notes
/// -----
/// Frames and units of every method: platform points ``(x, y, z)`` in m in the global frame;
/// twists ``[dx, dy, dz, rx, ry, rz]`` (m, rad) and wrenches ``[fx, fy, fz, mx, my, mz]``
/// (N, N·m) in the global frame at the platform point; ``K`` maps twist to wrench,
/// ``w = K t``.
///
/// Every method takes one point, shape ``(3,)``, or a batch, shape ``(N, 3)``, and an
/// ``orientation=``: ``None`` (the mechanism's default platform orientation), a ``(3, 3)``
/// rotation matrix for every point, an ``(N, 3, 3)`` array (one per point), or any object
/// with ``.as_matrix()`` (a scipy ``Rotation``). Each matrix must be a rotation
/// (``|RᵀR − I| <= 1e-9``, ``det R = +1``), else :class:`InvalidParameterError` for the whole
/// call, whatever ``on_error`` (for an ``(N, 3, 3)`` array the message and ``index`` name the
/// first bad row). The Tripteron's platform only translates: its ``orientation`` must be
/// ``None`` or the identity (within 1e-12), else :class:`InvalidParameterError`.
///
/// A batch runs in parallel with the GIL released; a C-contiguous float64 input is read in
/// place and the core writes its results straight into the returned array (allocated by
/// numpy, so a batch too large for memory raises ``MemoryError``). Ctrl-C during a long
/// batch raises ``KeyboardInterrupt`` within about 50 ms and returns nothing.
///
/// ``on_error`` is the batch policy for failing rows: ``"raise"`` (default) raises the error
/// of the first failing row (``index`` and ``status`` attributes, message
/// ``"row i of N (status): ..."``); ``"nan"`` fills failing rows with NaN and returns
/// ``(values, ok)`` where ``ok`` is a boolean array of shape ``(N,)`` (a bool for one point)
/// marking the valid rows; ``"status"`` fills them with NaN too and returns
/// ``(values, status)`` where ``status`` names why each row failed, as the core found it
/// while computing it: one of :data:`parastiff.STATUSES` per row (``"ok"``,
/// ``"unreachable"``, ``"singular"``, ``"invalid"`` or ``"failed"``; a str for one point);
/// ``"code"`` is ``"status"`` with each row's code instead, an index into
/// :data:`parastiff.STATUSES` (``uint8`` array of shape ``(N,)``, an int for one point).
/// :meth:`status` gives each row's status from posing the legs alone (no stiffness).
#[pyclass(frozen, subclass, module = "parastiff._parastiff", name = "Mechanism")]
pub struct PyMechanism {
    pub robot: Robot,
}

#[pymethods]
impl PyMechanism {
    /// The Cartesian stiffness matrix ``K`` at one or many platform poses.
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
    /// orientation : None, (3, 3), (N, 3, 3) or scipy Rotation, optional
    ///     Platform orientation (see the class notes); ``None`` is the default.
    /// on_error : {"raise", "nan", "status", "code"}, default "raise"
    ///     Batch policy for singular, unreachable or non-finite poses (see the class notes).
    ///
    /// Returns
    /// -------
    /// K : ndarray of float64, shape (6, 6) or (N, 6, 6)
    ///     ``w = K t`` with the twist ``t`` (m, rad) and the wrench ``w`` (N, N·m) in the global
    ///     frame at the platform point; symmetric positive definite. Units: N/m, N/rad,
    ///     N·m/m, N·m/rad blocks. Written by the core straight into the returned array.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``: which rows are valid. With ``on_error="status"``
    ///     (``"code"``), each row's status name (code) instead.
    ///
    /// Raises
    /// ------
    /// SingularPoseError, UnreachablePoseError
    ///     At a singular or unreachable pose (first failing row of a batch).
    /// InvalidParameterError
    ///     For a wrong shape, a non-finite coordinate, an orientation that is not a rotation
    ///     or an unknown method/solver/on_error.
    /// MemoryError
    ///     If the output array cannot be allocated.
    /// KeyboardInterrupt
    ///     On Ctrl-C during a long batch (checked every ~50 ms).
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

    /// The compliance ``C = K⁻¹`` at one or many platform poses, by a Cholesky
    /// factorisation of ``K`` in the core.
    ///
    /// Parameters
    /// ----------
    /// points, method, solver, orientation, on_error
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// C : ndarray of float64, shape (6, 6) or (N, 6, 6)
    ///     ``t = C w`` (m/N, m/(N·m), rad/N, rad/(N·m) blocks), exactly symmetric.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``; the status names (codes) with ``"status"``
    ///     (``"code"``).
    ///
    /// Raises
    /// ------
    /// SingularPoseError, UnreachablePoseError, InvalidParameterError
    ///     As in :meth:`stiffness`.
    /// SingularSystemError
    ///     If ``K`` is not positive definite.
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

    /// The eigenvalues of ``K``, ascending, at one or many platform poses.
    ///
    /// Parameters
    /// ----------
    /// points, method, solver, orientation, on_error
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// eigenvalues : ndarray of float64, shape (6,) or (N, 6)
    ///     ``λ₁ ≤ … ≤ λ₆``, all ``> 0`` (``K`` is checked positive definite first). Units are
    ///     mixed (N/m and N·m/rad), so the values depend on the unit of length.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``; the status names (codes) with ``"status"``
    ///     (``"code"``).
    ///
    /// Raises
    /// ------
    /// SingularPoseError, UnreachablePoseError, InvalidParameterError, SingularSystemError
    ///     As in :meth:`compliance`.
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

    /// The 2-norm condition number ``λ_max(K) / λ_min(K)`` of the stiffness.
    ///
    /// It measures how unevenly the robot resists twists in different directions; it is
    /// *not* a distance to a kinematic singularity (for the Tripteron it stays bounded as a
    /// leg folds: the fold is not a stiffness singularity).
    ///
    /// Parameters
    /// ----------
    /// points, method, solver, orientation, on_error
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// cond : float or ndarray of float64, shape (N,)
    ///     Dimensionless, ``>= 1`` (``inf`` if ``K`` is not positive definite). Note that
    ///     ``K`` mixes units (N/m and N·m/rad), so the value depends on the unit of length.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``; the status names (codes) with ``"status"``
    ///     (``"code"``).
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
    /// method, solver, orientation
    ///     As in :meth:`stiffness`.
    /// on_error : {"raise", "nan", "status", "code"}, default "raise"
    ///     As in :meth:`stiffness`. A row of an ``(N, 6)`` or ``(M, 6)`` wrench array with a
    ///     non-finite value is a failing row like a non-finite point: status ``"invalid"``
    ///     (the pose's own status if its pose fails too), NaN values with
    ///     ``"nan"``/``"status"``/``"code"``, an :class:`InvalidParameterError` naming the row
    ///     with ``"raise"``.
    ///
    /// Returns
    /// -------
    /// t : ndarray of float64, shape (6,) or (N, 6)
    ///     ``[dx, dy, dz, rx, ry, rz]``, m and rad, global frame at the platform point.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``; the status names (codes) with ``"status"``
    ///     (``"code"``).
    ///
    /// Raises
    /// ------
    /// SingularPoseError, UnreachablePoseError, InvalidParameterError
    ///     As in :meth:`stiffness`; also for a wrench of shape ``(6,)`` (one for every row)
    ///     that is not finite, whatever ``on_error``, and for mismatched row counts.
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
        self.rows(py, (points, orientation), |rows, single| {
            on_robot!(&self.robot, m => batch::deflection(py, (m, rows, single), wrench, call))
        })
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
    /// method, solver, orientation, on_error
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// deflection : float or ndarray of float64, shape (N,)
    ///     Worst-case deflection, m.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``; the status names (codes) with ``"status"``
    ///     (``"code"``).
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
        self.worst(py, (points, orientation), &force, args, Worst::Deflection)
    }

    /// The worst-case deflection and the force direction that attains it (and, with
    /// ``twist=True``, the twist under that force), from one stiffness and one factorisation
    /// per row.
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape (3,) or (N, 3)
    ///     Platform point(s), m, global frame.
    /// force : float, default 1000.0
    ///     Force magnitude, N (finite, > 0).
    /// method, solver, orientation, on_error
    ///     As in :meth:`stiffness`.
    /// twist : bool, default False
    ///     Also return the twist under the worst force ``force · direction``.
    ///
    /// Returns
    /// -------
    /// deflection : float or ndarray of float64, shape (N,)
    ///     ``force · λ_max(C_tt)``, m (as :meth:`max_deflection`).
    /// direction : ndarray of float64, shape (3,) or (N, 3)
    ///     Unit force direction of the worst case, global frame; of the two opposite ones,
    ///     the one whose largest component in magnitude is positive.
    /// twist : ndarray of float64, shape (6,) or (N, 6)
    ///     Only with ``twist=True``: ``K⁻¹ [force · direction, 0, 0, 0]`` (m, rad), the same
    ///     bits as :meth:`deflection` of that wrench.
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``; the status names (codes) with ``"status"``
    ///     (``"code"``).
    #[pyo3(signature = (points, force = Real::from(1000.0), method = "vjm", *, solver = None, orientation = None, twist = false, on_error = "raise"),
        text_signature = "(self, /, points, force=1000.0, method='vjm', *, solver=None, orientation=None, twist=False, on_error='raise')")]
    #[allow(clippy::too_many_arguments)]
    fn worst_case<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        force: Real,
        method: &str,
        solver: Option<&str>,
        orientation: Option<&Bound<'py, PyAny>>,
        twist: bool,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let args = (method, solver, on_error);
        let worst = if twist {
            Worst::WithTwist
        } else {
            Worst::WithDirection
        };
        self.worst(py, (points, orientation), &force, args, worst)
    }

    /// What the core finds at each pose, posing the legs only (no stiffness).
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape (3,) or (N, 3)
    ///     Platform point(s), m, global frame.
    /// orientation : None, (3, 3), (N, 3, 3) or scipy Rotation, optional
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// status : str or ndarray of str, shape (N,)
    ///     Per row one of :data:`parastiff.STATUSES` other than ``"failed"``: ``"ok"``,
    ///     ``"unreachable"`` (a leg cannot reach), ``"singular"`` (a leg is folded or
    ///     stretched within the singularity tolerance) or ``"invalid"`` (non-finite
    ///     coordinates).
    ///
    /// Raises
    /// ------
    /// InvalidParameterError
    ///     For a wrong shape or a non-numeric argument.
    #[pyo3(signature = (points, *, orientation = None))]
    fn status<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        orientation: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.rows(
            py,
            (points, orientation),
            |rows, single| on_robot!(&self.robot, m => batch::statuses(py, (m, rows, single))),
        )
    }

    /// The legs placed in the global frame at one platform pose, for drawing.
    ///
    /// Parameters
    /// ----------
    /// point : array_like, shape (3,)
    ///     Platform point, m, global frame.
    /// orientation : None, (3, 3) or scipy Rotation, optional
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// legs : list of dict
    ///     In the mechanism's order: ``{"name": str, "attachment": ndarray (3,), "elements":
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
        one_point(py, point)?;
        let legs = self.rows(py, (point, orientation), |rows, _| {
            on_robot!(&self.robot, m => {
                let pose = rows.pose(0, &m.default_orientation());
                m.pose_legs(&pose).map_err(|e| core_error(py, &e, None))
            })
        })?;
        let joints = match &self.robot {
            Robot::Model(m) => Some(m.file_joints()),
            Robot::Tripteron(_) => None,
        };
        Ok(legs_to_py(py, &legs, joints.as_deref())?.into_any())
    }

    /// Inverse kinematics: the joint values of every leg.
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape (3,) or (N, 3)
    ///     Platform point(s), m, global frame.
    /// orientation : None, (3, 3), (N, 3, 3) or scipy Rotation, optional
    ///     As in :meth:`stiffness`.
    /// on_error : {"raise", "nan", "status", "code"}, default "raise"
    ///     As in :meth:`stiffness`.
    ///
    /// Returns
    /// -------
    /// joints : ndarray of float64
    ///     For the Tripteron, shape ``(3, 4)`` or ``(N, 3, 4)``: one row per leg in the
    ///     order X, Y, Z, columns ``[d, q1, q2, q3]`` (the actuator displacement ``d`` in m
    ///     and the passive joint angles in rad, ``q3 = -q1 - q2``; paper eqs. 2–7). For a
    ///     model, shape ``(total_dof,)`` or ``(N, total_dof)``: the legs' values concatenated
    ///     in the order of ``legs`` (each leg's chain joints in file order; m for prismatic,
    ///     rad for revolute).
    /// ok : bool or ndarray of bool, shape (N,)
    ///     Only with ``on_error="nan"``; the status names (codes) with ``"status"``
    ///     (``"code"``).
    #[pyo3(signature = (points, orientation = None, *, on_error = "raise"))]
    fn inverse_kinematics<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        orientation: Option<&Bound<'py, PyAny>>,
        on_error: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let policy = on_error_arg(py, on_error)?;
        self.rows(py, (points, orientation), |rows, single| {
            let n = rows.rows();
            match &self.robot {
                Robot::Tripteron(robot) => {
                    batch::joints(py, (n, single), policy, &[3, 4], |i, out| {
                        let p = rows.pose(i, &UnitQuaternion::identity()).translation.vector;
                        let legs = robot.inverse_kinematics(nalgebra::Point3::from(p))?;
                        for (leg, v) in legs.iter().zip(out.chunks_exact_mut(4)) {
                            v[0] = leg.d;
                            v[1..].copy_from_slice(&leg.q);
                        }
                        Ok(())
                    })
                }
                Robot::Model(model) => {
                    let dof: usize = model.legs().iter().map(|l| l.dof()).sum();
                    let default = model.default_orientation();
                    batch::joints(py, (n, single), policy, &[dof], |i, out| {
                        let legs = model.inverse_kinematics(rows.pose(i, &default))?;
                        for (v, q) in out.iter_mut().zip(legs.iter().flatten().copied()) {
                            *v = q;
                        }
                        Ok(())
                    })
                }
            }
        })
    }

    /// Draws the posed mechanism in 3-D: forwards to :func:`parastiff.show.plot_mechanism`.
    ///
    /// Parameters
    /// ----------
    /// point : array_like, shape (3,)
    ///     Platform point, m.
    /// orientation : None, (3, 3) or scipy Rotation, optional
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
