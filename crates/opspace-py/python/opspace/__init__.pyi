"""Type stubs of the opspace package (the Rust extension ``opspace._opspace``)."""

from os import PathLike
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.ArrayLike, Sequence[float]]

DEFAULT_SAMPLES: int
"""The default number of configurations of a summary (16 384)."""

class Analysis:
    """One configuration's analysis, under the names ``opspace eval`` prints.

    Matrices and vectors are float64 arrays; a value that is undefined (Λ, Ev and κ at a
    singular configuration) is None.
    """

    design: str
    q: npt.NDArray[np.float64]
    qd: npt.NDArray[np.float64]
    joints: list[str]
    tool_in_base: npt.NDArray[np.float64]
    """The tool point in the base frame (m), shape (3,)."""
    tool_rotation: npt.NDArray[np.float64]
    """The tool frame's rotation in the base frame, shape (3, 3)."""
    singular: bool
    kinematic_isotropy: Optional[float]
    jacobian: npt.NDArray[np.float64]
    """The task Jacobian J, shape (m, n)."""
    mass_matrix: npt.NDArray[np.float64]
    """The joint-space mass matrix A(q), shape (n, n)."""
    gravity_torque: npt.NDArray[np.float64]
    """g(q) (N·m), shape (n,)."""
    lam: Optional[npt.NDArray[np.float64]]
    """Λ = (J A⁻¹ Jᵀ)⁻¹, shape (m, m); None at a singular configuration."""
    jdot_qdot: npt.NDArray[np.float64]
    b_tilde_coriolis: Optional[npt.NDArray[np.float64]]
    c_tilde_centrifugal: Optional[npt.NDArray[np.float64]]
    gamma_zero: npt.NDArray[np.float64]
    """The torque available at zero velocity, γ0 (N·m), shape (n,)."""
    saturated_zero: list[int]
    gamma_max_speed: Optional[npt.NDArray[np.float64]]
    saturated_max_speed: Optional[list[int]]
    e: npt.NDArray[np.float64]
    """E = J A⁻¹, shape (m, n)."""
    e_zero: npt.NDArray[np.float64]
    e_max_speed: Optional[npt.NDArray[np.float64]]
    iso_accel_zero: Optional[float]
    """r0: the minimum available isotropic acceleration at zero velocity (m/s²)."""
    iso_accel_zero_direction: npt.NDArray[np.float64]
    iso_accel_max_speed: Optional[float]
    """rv: the same at the maximum operating velocities (m/s²)."""
    iso_accel_max_speed_direction: npt.NDArray[np.float64]
    norm_e_zero: Optional[float]
    cond_e_zero: Optional[float]
    norm_e_max_speed: Optional[float]
    cond_e_max_speed: Optional[float]
    local_cost: Optional[float]
    weight: Optional[float]
    polytope_zero: npt.NDArray[np.float64]
    """The vertices of D_a0, shape (k, m)."""
    polytope_max_speed: npt.NDArray[np.float64]
    polytope_gravity_biased: npt.NDArray[np.float64]
    manipulability_ellipsoid_zero: Optional[dict[str, npt.NDArray[np.float64]]]
    manipulability_ellipsoid_max_speed: Optional[dict[str, npt.NDArray[np.float64]]]
    inertia_ellipsoid: Optional[dict[str, npt.NDArray[np.float64]]]
    sigma_min_zero: Optional[float]
    sigma_min_max_speed: Optional[float]
    force_polytope: npt.NDArray[np.float64]
    """The vertices of the static tool forces the actuators hold, shape (k, m)."""
    iso_force: Optional[float]
    iso_force_direction: npt.NDArray[np.float64]
    def to_dict(self) -> dict[str, Any]: ...
    def __getattr__(self, name: str) -> Any: ...

class Arm:
    """A robot arm: a planar design, a serial chain, or a URDF's chain."""

    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def task_dim(self) -> int: ...
    @property
    def planar(self) -> bool: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def home(self) -> npt.NDArray[np.float64]: ...
    @property
    def joint_ranges(self) -> npt.NDArray[np.float64]: ...
    def to_json(self) -> str: ...
    def analyze(self, q: ArrayLike, qd: Optional[ArrayLike] = None) -> Analysis:
        """The whole analysis at q (n,), joint velocities qd (n,; zero by default).

        Raises ValueError naming q for a vector of the wrong length.
        """
    def figures(self, q: ArrayLike) -> dict[str, npt.NDArray[Any]]:
        """The figures of each row of Q (N, n): (N,) arrays, and ``refused`` (N,) bool."""
    def map(
        self,
        joints: tuple[int, int] = (1, 2),
        grid: tuple[int, int] = (64, 64),
        at: Optional[ArrayLike] = None,
    ) -> dict[str, npt.NDArray[np.float64]]:
        """Each figure over two joints (numbered from 1): (ny, nx) arrays, and x, y, at."""
    def capability(
        self, voxel: float = 0.05, samples: int = 262144, seed: int = 1
    ) -> dict[str, npt.NDArray[np.float64]]:
        """The Cartesian capability map over the reached voxels: centre (k, 3), count, the
        figures' best, mean and worst, best_q (k, n)."""
    def summary(self, samples: int = ..., seed: int = 1) -> dict[str, Any]:
        """ā0, āv and the global cost over the joint box, with standard errors."""

def preset(name: str) -> Arm:
    """A built-in design by name (``preset_names()``)."""

def preset_names() -> list[str]: ...
def from_json(text: str) -> Arm:
    """A design from its JSON text, either form."""

def load_design(path: Union[str, PathLike[str]]) -> Arm:
    """A design file (JSON, either form)."""

def load(
    path: Union[str, PathLike[str]],
    tip: Optional[str] = None,
    task: Optional[str] = None,
    angular_weight: Optional[float] = None,
) -> Arm:
    """A design file or a URDF (tip link, task "position" or "pose", angular weight)."""

def optimize(
    arm: Arm,
    torque_budget: Optional[float] = None,
    objective: str = "iso-accel",
    seed: int = 1,
    max_iterations: int = 400,
    restarts: int = 1,
) -> tuple[Arm, dict[str, Any]]:
    """The design study: the optimized arm and its report (ā0, āv, Σ Γ̄0 before and after)."""

def choose_drives(
    arm: Arm,
    mass_budget: float,
    catalogue: Optional[Union[str, PathLike[str]]] = None,
    lengths: bool = True,
    placement: str = "before",
    seed: int = 1,
    max_rounds: int = 6,
) -> tuple[Arm, dict[str, Any]]:
    """Motors and gear ratios from a catalogue under a mass budget (kg): the arm with its
    drives and the report (ā0, āv before and after, the drive mass, each joint's drive)."""

def sweep(
    arm: Arm,
    low: float,
    high: float,
    count: int,
    objective: str = "iso-accel",
    seed: int = 1,
    max_iterations: int = 400,
    restarts: int = 1,
) -> list[tuple[float, Arm, dict[str, Any]]]:
    """The torque–acceleration trade-off: (budget, optimized arm, report) at each budget."""
