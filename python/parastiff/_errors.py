"""The exceptions raised by parastiff.

Every exception parastiff raises on bad input or an impossible pose derives from
:class:`ParastiffError`, itself a :class:`ValueError`, so ``except ValueError`` keeps working;
:class:`OutOfMemoryError` is also a :class:`MemoryError`.
The numbers that explain an error are attributes as well as part of the message; for a batch
call, ``index`` is the row of the first failing pose (``None`` for a single pose) and
``status`` its per-row status (``"unreachable"``, ``"singular"``, ``"invalid"`` or
``"failed"``, as :meth:`Tripteron.status` reports it).
"""

from __future__ import annotations

__all__ = [
    "IllConditionedError",
    "InternalError",
    "InvalidModelError",
    "InvalidParameterError",
    "OutOfMemoryError",
    "ParastiffError",
    "SingularPoseError",
    "SingularSystemError",
    "UnheldPlatformError",
    "UnreachablePoseError",
]


class ParastiffError(ValueError):
    """Base class of every parastiff error.

    Parameters
    ----------
    message : str
        The human-readable message (also ``str(error)``).
    index : int, optional
        Row of the first failing pose of a batch call; ``None`` for a single pose or an
        error that is not about a pose.
    failed : int, optional
        Number of failing rows of the batch (``None`` for a single pose).
    status : str, optional
        The first failing row's status (``None`` for a single pose).
    """

    index: int | None
    failed: int | None
    status: str | None

    def __init__(
        self,
        message: str,
        *,
        index: int | None = None,
        failed: int | None = None,
        status: str | None = None,
    ) -> None:
        super().__init__(message)
        self.index = index
        self.failed = failed
        self.status = status


class InternalError(ParastiffError):
    """A bug in parastiff (a Rust panic caught at the boundary, or an inconsistency the core
    found between its own layers: a batch row with it has status ``"failed"``); please report
    it.

    It never stands for bad input: bad input raises one of the other classes.
    """


class OutOfMemoryError(ParastiffError, MemoryError):
    """A large buffer of a solve could not be allocated: the memory (or the address space,
    under ``ulimit -v``) left is too small. Both a :class:`ParastiffError` and the builtin
    :class:`MemoryError`, so ``except MemoryError`` catches it too.

    The dense and sparse LU solvers of MSA (``msa-dense``, ``msa-sparse``) allocate their
    matrices, factors and scratch fallibly and raise this instead of letting the process
    abort. It is not a property of a pose: a batch call stops at the first row that meets it
    and raises it, whatever ``on_error`` (``index`` and ``status`` are ``None``). The chain
    solver (``solver="chain"``, the default of ``method="msa"``) needs no matrix.

    Attributes
    ----------
    method : str or None
        The method whose solve asked for the memory (``"msa-dense"``, ``"msa-sparse"``), or
        ``None`` for a batch's own buffers.
    bytes : int or None
        The bytes asked for by the allocation that failed; ``None`` for one of faer's own
        inside a sparse factorisation, which does not report its size.
    detail : str
        What the memory was for (``"the dense aggregated system of a leg"`` …).
    """

    method: str | None
    bytes: int | None
    detail: str | None

    def __init__(
        self,
        message: str,
        *,
        method: str | None = None,
        bytes: int | None = None,
        detail: str | None = None,
        index: int | None = None,
        failed: int | None = None,
        status: str | None = None,
    ) -> None:
        super().__init__(message, index=index, failed=failed, status=status)
        self.method = method
        self.bytes = bytes
        self.detail = detail


class UnreachablePoseError(ParastiffError):
    """The platform pose is out of reach of a leg: its closure residual stays above the
    tolerance.

    For the closed-form Tripteron a leg reaches the distances ``[inner_reach, reach]`` (m)
    from its actuator line, with ``reach = l1 + l2`` and ``inner_reach = |l1 - l2|``.

    Attributes
    ----------
    leg : str
        The leg's name (``"X"``, ``"Y"`` or ``"Z"`` for the Tripteron).
    residual, tolerance : float
        The least-squares closure residual (translation over the model size plus rotation
        in rad) and the residual accepted as zero.
    distance : float
        Distance of the platform point from the leg's actuator line, m (Tripteron only).
    inner_reach, reach : float
        The reachable interval, m (Tripteron only).
    """

    leg: str | None
    residual: float | None
    tolerance: float | None
    distance: float | None
    inner_reach: float | None
    reach: float | None

    def __init__(
        self,
        message: str,
        *,
        leg: str | None = None,
        residual: float | None = None,
        tolerance: float | None = None,
        distance: float | None = None,
        inner_reach: float | None = None,
        reach: float | None = None,
        index: int | None = None,
        failed: int | None = None,
        status: str | None = None,
    ) -> None:
        super().__init__(message, index=index, failed=failed, status=status)
        self.leg = leg
        self.residual = residual
        self.tolerance = tolerance
        self.distance = distance
        self.inner_reach = inner_reach
        self.reach = reach


class SingularPoseError(ParastiffError):
    """A leg is folded or stretched (``|sin q2| <= tolerance``) at the requested pose.

    A leg folds exactly when the platform point lies on its actuator line (the cube edges
    ``x = y = 0``, ``x = 0 and z = 1``, ``y = 1 and z = 0``); there its configuration, hence the
    stiffness, is not determined by the pose.

    Attributes
    ----------
    leg : str
        The leg's name (``"X"``, ``"Y"`` or ``"Z"`` for the Tripteron).
    measure : float
        The scale-free rank measure of the leg's joint twists (``|sin q2|`` for the
        closed-form Tripteron).
    distance : float
        Distance of the platform point from the leg's actuator line, m (Tripteron only).
    sin_q2 : float
        The elbow sine found by the inverse kinematics (Tripteron only).
    tolerance : float
        The ``singularity_tolerance``.
    """

    leg: str | None
    measure: float | None
    distance: float | None
    sin_q2: float | None
    tolerance: float | None

    def __init__(
        self,
        message: str,
        *,
        leg: str | None = None,
        measure: float | None = None,
        distance: float | None = None,
        sin_q2: float | None = None,
        tolerance: float | None = None,
        index: int | None = None,
        failed: int | None = None,
        status: str | None = None,
    ) -> None:
        super().__init__(message, index=index, failed=failed, status=status)
        self.leg = leg
        self.measure = measure
        self.distance = distance
        self.sin_q2 = sin_q2
        self.tolerance = tolerance


class InvalidParameterError(ParastiffError):
    """A parameter or input is NaN, infinite, non-positive, of the wrong shape or unknown.

    Attributes
    ----------
    name : str
        The parameter's name (``"diameter"``, ``"points"``, ``"method"``, ``"x"`` …).
    value : object
        The offending value (a float for numbers, a string for names, a shape tuple …).
    reason : str
        What the value must satisfy.
    """

    name: str | None
    value: object
    reason: str | None

    def __init__(
        self,
        message: str,
        *,
        name: str | None = None,
        value: object = None,
        reason: str | None = None,
        index: int | None = None,
        failed: int | None = None,
        status: str | None = None,
    ) -> None:
        super().__init__(message, index=index, failed=failed, status=status)
        self.name = name
        self.value = value
        self.reason = reason


class InvalidModelError(ParastiffError):
    """A model file or text is invalid: a TOML syntax error, a missing or unknown key, a value
    out of its domain, or a mechanism that cannot be assembled (such as a leg with more joint
    DOF than the inverse kinematics handles, 12).

    The message names the source, the key path and the line, e.g.
    ``"robot.toml: legs[2].chain[3].axis: line 41: must be a non-zero vector"``; a TOML syntax
    error (which has no key path) names the line and the column and shows the offending line
    with carets under the offending text on the next two lines, e.g.::

        robot.toml: line 3, column 17: invalid float, expected `nan`
         3 | young_modulus = nanx
           |                 ^^^^

    Attributes
    ----------
    source : str or None
        Where the model came from: the file path, ``"preset NAME"``, or ``None`` for a text.
    path : str or None
        The key path of the offending entry (``"legs[2].chain[3]"``); ``None`` for the whole
        model.
    line : int or None
        The 1-based line in the file, when known.
    column : int or None
        The 1-based column (in characters) in that line, for a TOML syntax error.
    snippet : str or None
        For a TOML syntax error, the two lines shown under the message: the offending source
        line and the carets under the offending text.
    reason : str or None
        What is wrong, in words.
    """

    source: str | None
    path: str | None
    line: int | None
    column: int | None
    snippet: str | None
    reason: str | None

    def __init__(
        self,
        message: str,
        *,
        source: str | None = None,
        path: str | None = None,
        line: int | None = None,
        column: int | None = None,
        snippet: str | None = None,
        reason: str | None = None,
        index: int | None = None,
        failed: int | None = None,
        status: str | None = None,
    ) -> None:
        super().__init__(message, index=index, failed=failed, status=status)
        self.source = source
        self.path = path
        self.line = line
        self.column = column
        self.snippet = snippet
        self.reason = reason


class SingularSystemError(ParastiffError):
    """A linear solve failed: the assembled structure (or ``K`` itself) is singular.

    Attributes
    ----------
    method : str
        The computation that failed (``"vjm"``, ``"msa-dense"``, ``"deflection"`` …).
    detail : str
        What was singular.
    """

    method: str | None
    detail: str | None

    def __init__(
        self,
        message: str,
        *,
        method: str | None = None,
        detail: str | None = None,
        index: int | None = None,
        failed: int | None = None,
        status: str | None = None,
    ) -> None:
        super().__init__(message, index=index, failed=failed, status=status)
        self.method = method
        self.detail = detail


class UnheldPlatformError(SingularSystemError):
    """The legs do not hold the platform, or hold it too weakly for a quantity derived from
    ``K`` (compliance, deflection, worst case, eigenvalues, condition number) to be resolved
    in double precision: its error bound from the conditioning of ``K`` exceeds ``limit``
    (``docs/conventions.md``, "Held platforms and error bounds"). A passive actuator, a
    missing leg, an actuator of 1e-30 N/m. The row's status is ``"singular"``. ``K`` itself
    (``stiffness``) is still returned where it is positive definite: it is correct entry by
    entry, a (nearly) singular matrix.

    Attributes
    ----------
    method : str
        The quantity refused (``"deflection"``, ``"compliance"``, ``"worst case"``,
        ``"eigenvalues"``, ``"condition number"``), or the method whose ``K`` is singular to
        within its rounding.
    condition : float
        The condition measure of the bound (``inf`` when ``K`` is not positive definite).
    bound : float
        The error bound (relative) that exceeds ``limit``.
    limit : float
        The largest error bound returned (1e-6).
    free_directions : list of list of float
        The free (or nearly free) directions, unit twists ``[vx, vy, vz, wx, wy, wz]``,
        softest first.
    """

    condition: float | None
    bound: float | None
    limit: float | None
    free_directions: list[list[float]] | None

    def __init__(
        self,
        message: str,
        *,
        method: str | None = None,
        detail: str | None = None,
        condition: float | None = None,
        bound: float | None = None,
        limit: float | None = None,
        free_directions: list[list[float]] | None = None,
        index: int | None = None,
        failed: int | None = None,
        status: str | None = None,
    ) -> None:
        super().__init__(
            message, method=method, detail=detail, index=index, failed=failed, status=status
        )
        self.condition = condition
        self.bound = bound
        self.limit = limit
        self.free_directions = free_directions


class IllConditionedError(ParastiffError):
    """A stiffness result failed its a-posteriori accuracy check (it is not returned).

    Attributes
    ----------
    method : str
        The method that produced the result (``"msa-dense"`` …).
    estimate : float
        The estimated relative error ``max|δK| / max|K|`` (or the relative asymmetry).
    bound : float
        The bound it exceeds.
    """

    method: str | None
    estimate: float | None
    bound: float | None

    def __init__(
        self,
        message: str,
        *,
        method: str | None = None,
        estimate: float | None = None,
        bound: float | None = None,
        index: int | None = None,
        failed: int | None = None,
        status: str | None = None,
    ) -> None:
        super().__init__(message, index=index, failed=failed, status=status)
        self.method = method
        self.estimate = estimate
        self.bound = bound
