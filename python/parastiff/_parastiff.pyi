"""Type stubs of the native module ``parastiff._parastiff`` (see the runtime docstrings)."""

import os
from typing import Any, Literal, Protocol, TypedDict, final, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray
from typing_extensions import disjoint_base

_Method = Literal["vjm", "msa", "vjm-fd", "msa-dense", "msa-sparse", "msa-chain"]
_Solver = Literal["auto", "dense", "sparse", "chain"]
_Section = Literal["solid", "hollow", "rectangle"]
_Floats = NDArray[np.float64]
_Mask = NDArray[np.bool_]

_Status = Literal["ok", "unreachable", "singular", "invalid", "failed"]
_Statuses = NDArray[np.str_] | _Status
# Status codes (`on_error="code"`): indices into STATUSES.
_Codes = NDArray[np.uint8] | int

class _ElementBase(TypedDict):
    kind: Literal["joint", "beam", "rigid"]
    joint: Literal["revolute", "prismatic"] | None
    elastic: bool
    start: _Floats
    end: _Floats
    axis: _Floats | None

class _Element(_ElementBase, total=False):
    # joints: the model file's joint they are a DOF of, and its index in the leg
    joint_type: Literal["revolute", "prismatic", "universal", "spherical"]
    joint_index: int
    # rigid elements: a prismatic joint's travel, the attachment-to-platform-point element, or
    # a rigid offset
    role: Literal["travel", "platform", "offset"]
    # joints: "stiffness", "point"; beams: "rotation", "ea", "ei_y", "ei_z", "gj", "elements"
    stiffness: float | None
    point: _Floats
    rotation: _Floats
    ea: float
    ei_y: float
    ei_z: float
    gj: float
    elements: int

class _Leg(TypedDict):
    name: str
    attachment: _Floats
    elements: list[_Element]

__all__ = [
    "MAX_DOF",
    "MAX_ELEMENTS_PER_LINK",
    "METHODS",
    "SOLVERS",
    "STATUSES",
    "Mechanism",
    "Model",
    "Tripteron",
    "__version__",
    "rpy_matrix",
]

__version__: str
METHODS: tuple[str, ...]
SOLVERS: tuple[str, ...]
STATUSES: tuple[_Status, ...]
MAX_ELEMENTS_PER_LINK: int
MAX_DOF: int

def rpy_matrix(rpy: ArrayLike) -> _Floats: ...

class _ModelLeg(TypedDict):
    name: str
    dof: int

class _Workspace(TypedDict):
    min: tuple[float, float, float]
    max: tuple[float, float, float]
    rpy: tuple[float, float, float]

class _AsMatrix(Protocol):
    """Anything with ``.as_matrix()`` giving (3, 3) or (N, 3, 3) rotations (a scipy ``Rotation``)."""

    def as_matrix(self) -> ArrayLike: ...

# What `orientation=` accepts (crates/parastiff-py/src/args.rs `orientation_arg`): None, a
# (3, 3) or (N, 3, 3) array-like of rotation matrices, or an object with `.as_matrix()`.
_Orientation = ArrayLike | _AsMatrix | None

@disjoint_base
class Mechanism:
    """A parallel mechanism: the base class of ``Tripteron`` and ``Model``, with every batch
    method."""

    @overload
    def stiffness(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["raise"] = "raise",
    ) -> _Floats: ...
    @overload
    def stiffness(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["nan"],
    ) -> tuple[_Floats, _Mask | bool]: ...
    @overload
    def stiffness(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["status"],
    ) -> tuple[_Floats, _Statuses]: ...
    @overload
    def stiffness(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["code"],
    ) -> tuple[_Floats, _Codes]: ...
    @overload
    def compliance(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["raise"] = "raise",
    ) -> _Floats: ...
    @overload
    def compliance(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["nan"],
    ) -> tuple[_Floats, _Mask | bool]: ...
    @overload
    def compliance(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["status"],
    ) -> tuple[_Floats, _Statuses]: ...
    @overload
    def compliance(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["code"],
    ) -> tuple[_Floats, _Codes]: ...
    @overload
    def eigenvalues(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["raise"] = "raise",
    ) -> _Floats: ...
    @overload
    def eigenvalues(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["nan"],
    ) -> tuple[_Floats, _Mask | bool]: ...
    @overload
    def eigenvalues(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["status"],
    ) -> tuple[_Floats, _Statuses]: ...
    @overload
    def eigenvalues(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["code"],
    ) -> tuple[_Floats, _Codes]: ...
    @overload
    def condition_number(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["raise"] = "raise",
    ) -> _Floats | float: ...
    @overload
    def condition_number(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["nan"],
    ) -> tuple[_Floats | float, _Mask | bool]: ...
    @overload
    def condition_number(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["status"],
    ) -> tuple[_Floats | float, _Statuses]: ...
    @overload
    def condition_number(
        self,
        points: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["code"],
    ) -> tuple[_Floats | float, _Codes]: ...
    @overload
    def deflection(
        self,
        points: ArrayLike,
        wrench: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["raise"] = "raise",
    ) -> _Floats: ...
    @overload
    def deflection(
        self,
        points: ArrayLike,
        wrench: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["nan"],
    ) -> tuple[_Floats, _Mask | bool]: ...
    @overload
    def deflection(
        self,
        points: ArrayLike,
        wrench: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["status"],
    ) -> tuple[_Floats, _Statuses]: ...
    @overload
    def deflection(
        self,
        points: ArrayLike,
        wrench: ArrayLike,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["code"],
    ) -> tuple[_Floats, _Codes]: ...
    @overload
    def max_deflection(
        self,
        points: ArrayLike,
        force: float = 1000.0,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["raise"] = "raise",
    ) -> _Floats | float: ...
    @overload
    def max_deflection(
        self,
        points: ArrayLike,
        force: float = 1000.0,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["nan"],
    ) -> tuple[_Floats | float, _Mask | bool]: ...
    @overload
    def max_deflection(
        self,
        points: ArrayLike,
        force: float = 1000.0,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["status"],
    ) -> tuple[_Floats | float, _Statuses]: ...
    @overload
    def max_deflection(
        self,
        points: ArrayLike,
        force: float = 1000.0,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        on_error: Literal["code"],
    ) -> tuple[_Floats | float, _Codes]: ...
    @overload
    def worst_case(
        self,
        points: ArrayLike,
        force: float = 1000.0,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        twist: Literal[False] = False,
        on_error: Literal["raise"] = "raise",
    ) -> tuple[_Floats | float, _Floats]: ...
    @overload
    def worst_case(
        self,
        points: ArrayLike,
        force: float = 1000.0,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        twist: Literal[False] = False,
        on_error: Literal["nan"],
    ) -> tuple[_Floats | float, _Floats, _Mask | bool]: ...
    @overload
    def worst_case(
        self,
        points: ArrayLike,
        force: float = 1000.0,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        twist: Literal[False] = False,
        on_error: Literal["status"],
    ) -> tuple[_Floats | float, _Floats, _Statuses]: ...
    @overload
    def worst_case(
        self,
        points: ArrayLike,
        force: float = 1000.0,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        twist: Literal[False] = False,
        on_error: Literal["code"],
    ) -> tuple[_Floats | float, _Floats, _Codes]: ...
    @overload
    def worst_case(
        self,
        points: ArrayLike,
        force: float = 1000.0,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        twist: Literal[True],
        on_error: Literal["raise"] = "raise",
    ) -> tuple[_Floats | float, _Floats, _Floats]: ...
    @overload
    def worst_case(
        self,
        points: ArrayLike,
        force: float = 1000.0,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        twist: Literal[True],
        on_error: Literal["nan"],
    ) -> tuple[_Floats | float, _Floats, _Floats, _Mask | bool]: ...
    @overload
    def worst_case(
        self,
        points: ArrayLike,
        force: float = 1000.0,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        twist: Literal[True],
        on_error: Literal["status"],
    ) -> tuple[_Floats | float, _Floats, _Floats, _Statuses]: ...
    @overload
    def worst_case(
        self,
        points: ArrayLike,
        force: float = 1000.0,
        method: _Method = "vjm",
        *,
        solver: _Solver | None = None,
        orientation: _Orientation = None,
        twist: Literal[True],
        on_error: Literal["code"],
    ) -> tuple[_Floats | float, _Floats, _Floats, _Codes]: ...
    @overload
    def inverse_kinematics(
        self,
        points: ArrayLike,
        orientation: _Orientation = None,
        *,
        on_error: Literal["raise"] = "raise",
    ) -> _Floats: ...
    @overload
    def inverse_kinematics(
        self,
        points: ArrayLike,
        orientation: _Orientation = None,
        *,
        on_error: Literal["nan"],
    ) -> tuple[_Floats, _Mask | bool]: ...
    @overload
    def inverse_kinematics(
        self,
        points: ArrayLike,
        orientation: _Orientation = None,
        *,
        on_error: Literal["status"],
    ) -> tuple[_Floats, _Statuses]: ...
    @overload
    def inverse_kinematics(
        self,
        points: ArrayLike,
        orientation: _Orientation = None,
        *,
        on_error: Literal["code"],
    ) -> tuple[_Floats, _Codes]: ...
    def status(
        self, points: ArrayLike, *, orientation: _Orientation = None
    ) -> NDArray[np.str_] | _Status: ...
    def posed_legs(self, point: ArrayLike, orientation: _Orientation = None) -> list[_Leg]: ...
    def plot(
        self, point: ArrayLike, orientation: _Orientation = None, ax: Any = None, **kw: Any
    ) -> Any: ...

@final
class Tripteron(Mechanism):
    """The Tripteron parallel manipulator (the paper's robot by default)."""

    def __new__(
        cls,
        *,
        link_lengths: tuple[float, float] | list[float] = ...,
        section: _Section | None = None,
        diameter: float | None = None,
        inner_diameter: float | None = None,
        width: float | None = None,
        height: float | None = None,
        young_modulus: float = 7.0e10,
        shear_modulus: float = 2.55e10,
        actuator_stiffness: float = 1e6,
        elbow: Literal[1, -1] = 1,
        elements_per_link: int = 1,
        singularity_tolerance: float = 1e-6,
    ) -> Tripteron: ...
    @property
    def link_lengths(self) -> tuple[float, float]: ...
    @property
    def section(self) -> _Section: ...
    @property
    def diameter(self) -> float | None: ...
    @property
    def inner_diameter(self) -> float | None: ...
    @property
    def width(self) -> float | None: ...
    @property
    def height(self) -> float | None: ...
    @property
    def young_modulus(self) -> float: ...
    @property
    def shear_modulus(self) -> float: ...
    @property
    def actuator_stiffness(self) -> float: ...
    @property
    def elbow(self) -> Literal[1, -1]: ...
    @property
    def elements_per_link(self) -> int: ...
    @property
    def singularity_tolerance(self) -> float: ...
    @property
    def params(self) -> dict[str, Any]: ...
    @property
    def section_properties(self) -> dict[str, float]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, Any]]: ...
    def to_model(self) -> Model: ...

@final
class Model(Mechanism):
    """A parallel mechanism from a model file or a preset."""

    @staticmethod
    def from_file(path: str | os.PathLike[str]) -> Model: ...
    @staticmethod
    def from_toml(text: str) -> Model: ...
    @staticmethod
    def preset(name: str) -> Model: ...
    @staticmethod
    def presets() -> tuple[str, ...]: ...
    def to_toml(self) -> str: ...
    @property
    def name(self) -> str | None: ...
    @property
    def legs(self) -> tuple[_ModelLeg, ...]: ...
    @property
    def workspace(self) -> _Workspace | None: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __reduce__(self) -> tuple[Any, tuple[str]]: ...
