from os import PathLike
from typing import Any, Callable, Literal, Mapping, Sequence, final

import numpy as np
import numpy.typing as npt

from .options import Options

__version__: str
__all__ = [
    "CollisionWorld",
    "EdgeCheck",
    "IkResult",
    "PlanResult",
    "Robot",
    "RunResult",
    "Scenario",
    "Scene",
    "SimResult",
    "SmoothedPath",
    "Trajectory",
    "__version__",
    "builtin_urdf",
    "dose_per_point",
    "ilc",
    "option_sections",
    "option_values",
    "path_metrics",
    "plan",
    "simulate",
]

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]

def builtin_urdf(name: str = "ur5") -> str: ...

@final
class IkResult:
    q: FloatArray
    success: bool
    position_error: float
    rotation_error: float
    iterations: int
    attempts: int

@final
class Robot:
    @staticmethod
    def from_urdf(path: str | PathLike[str], package_dirs: Sequence[str | PathLike[str]] | None = None) -> Robot: ...
    @staticmethod
    def from_urdf_string(
        xml: str,
        package_dirs: Sequence[str | PathLike[str]] | None = None,
        base_dir: str | PathLike[str] | None = None,
    ) -> Robot: ...
    @staticmethod
    def builtin(name: str = "ur5") -> Robot: ...
    def reduced(self, locked: Sequence[str], q_ref: ArrayLike) -> Robot: ...
    def with_gravity(self, gravity: ArrayLike) -> Robot: ...
    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def frame_names(self) -> list[str]: ...
    @property
    def default_frame(self) -> str: ...
    @property
    def limits(self) -> dict[str, FloatArray]: ...
    @property
    def gravity_vector(self) -> FloatArray: ...
    @property
    def mass(self) -> float: ...
    def geometries(self, kind: Literal["collision", "visual"] = "collision") -> list[dict[str, Any]]: ...
    def fk(self, q: ArrayLike, frame: str | None = None, out: FloatArray | None = None) -> FloatArray: ...
    def link_poses(self, q: ArrayLike) -> dict[str, FloatArray]: ...
    def geometry_poses(
        self, q: ArrayLike, kind: Literal["collision", "visual"] = "visual", out: FloatArray | None = None
    ) -> FloatArray: ...
    def jacobian(
        self,
        q: ArrayLike,
        frame: str | None = None,
        reference: Literal["world_aligned", "local", "world"] = "world_aligned",
        out: FloatArray | None = None,
    ) -> FloatArray: ...
    def manipulability(self, q: ArrayLike, frame: str | None = None, position_only: bool = False) -> Any: ...
    def ik(
        self,
        pose: ArrayLike,
        q0: ArrayLike | None = None,
        frame: str | None = None,
        seed: int = 0,
        position_only: bool = False,
        restarts: int = 20,
        max_iterations: int = 200,
        tolerance: float = 1e-6,
        damping: float = 1e-6,
        free_axis: ArrayLike | None = None,
    ) -> IkResult: ...
    def rnea(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, out: FloatArray | None = None) -> FloatArray: ...
    def nle(self, q: ArrayLike, qd: ArrayLike, out: FloatArray | None = None) -> FloatArray: ...
    def mass_matrix(self, q: ArrayLike, out: FloatArray | None = None) -> FloatArray: ...
    def mass_matrix_inverse(self, q: ArrayLike, out: FloatArray | None = None) -> FloatArray: ...
    def coriolis(self, q: ArrayLike, qd: ArrayLike, out: FloatArray | None = None) -> FloatArray: ...
    def gravity(self, q: ArrayLike, out: FloatArray | None = None) -> FloatArray: ...
    def aba(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, out: FloatArray | None = None) -> FloatArray: ...
    def energy(self, q: ArrayLike, qd: ArrayLike) -> Any: ...

@final
class Scene:
    """Obstacles (with their shielding), point radiation sources and survey readings in the
    robot's base frame."""

    def dose_rate(self, points: ArrayLike, attenuation: float = 0.0) -> Any: ...

    def __new__(cls, name: str = "scene") -> Scene: ...
    @staticmethod
    def from_file(path: str | PathLike[str]) -> Scene: ...
    @staticmethod
    def from_dict(scene: dict[str, Any], base_dir: str | PathLike[str] | None = None) -> Scene: ...
    @staticmethod
    def builtin(name: str) -> Scene: ...
    @staticmethod
    def builtin_names() -> list[str]: ...
    def add_obstacle(self, base_dir: str | PathLike[str] | None = None, **obstacle: Any) -> None: ...
    def add_source(
        self, position: Sequence[float], dose_rate_at_1m: float, name: str | None = None
    ) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def obstacle_names(self) -> list[str]: ...
    def obstacles(self) -> list[dict[str, Any]]: ...
    @property
    def sources(self) -> list[dict[str, Any]]: ...
    @property
    def background_dose_rate(self) -> float: ...
    def set_survey(
        self, points: ArrayLike, dose_rates: ArrayLike, method: str = "rbf", power: float | None = None
    ) -> None: ...
    @property
    def survey(self) -> dict[str, Any] | None: ...
    @property
    def start(self) -> list[float] | None: ...
    @property
    def goal(self) -> list[float] | None: ...

@final
class EdgeCheck:
    free: bool
    s: float
    pair: tuple[str, str] | None
    evaluations: int

@final
class CollisionWorld:
    """The robot's collision geometry in a scene."""

    def __new__(
        cls,
        robot: Robot,
        scene: Scene | None = None,
        disabled_pairs: Sequence[tuple[str, str]] | None = None,
        padding: float | None = None,
        self_padding: float | None = None,
        options: Options | Mapping[str, Any] | None = None,
    ) -> CollisionWorld: ...
    def in_collision(self, q: ArrayLike) -> bool | npt.NDArray[np.bool_]: ...
    def colliding_pair(self, q: Sequence[float] | ArrayLike) -> tuple[str, str] | None: ...
    def clearance(self, q: ArrayLike) -> tuple[float, tuple[str, str] | None] | FloatArray: ...
    def check_edge(
        self,
        qa: Sequence[float] | ArrayLike,
        qb: Sequence[float] | ArrayLike,
        mode: Literal["certified", "sampled"] = "certified",
        resolution: float = 0.01,
    ) -> EdgeCheck: ...
    @property
    def object_names(self) -> list[str]: ...
    @property
    def checked_pairs(self) -> list[tuple[str, str]]: ...
    @property
    def never_colliding_pairs(self) -> list[tuple[str, str]]: ...
    @property
    def padding(self) -> float: ...
    @property
    def self_padding(self) -> float: ...

@final
class PlanResult:
    success: bool
    status: Literal["solved", "time_limit", "expansion_limit", "no_path"]
    reason: str
    planner: str
    @property
    def path(self) -> FloatArray: ...
    @property
    def tool_path(self) -> FloatArray: ...
    @property
    def times(self) -> FloatArray | None: ...
    @property
    def stats(self) -> dict[str, float]: ...
    def metrics(self, scene: Scene, step: float = 0.01, attenuation: float = 0.0) -> dict[str, float]: ...
    def smooth(
        self,
        blend: float | None = None,
        max_blend: float | None = None,
        options: Options | Mapping[str, Any] | None = None,
    ) -> SmoothedPath: ...
    def smooth_tool(
        self,
        blend: float | None = None,
        max_blend: float | None = None,
        spacing: float | None = None,
        max_joint_step: float | None = None,
        options: Options | Mapping[str, Any] | None = None,
    ) -> SmoothedPath: ...
    def retime(
        self,
        velocity_limits: Sequence[float] | None = None,
        acceleration_limits: Sequence[float] | None = None,
        velocity_scale: float | None = None,
        dt: float | None = None,
        options: Options | Mapping[str, Any] | None = None,
    ) -> Trajectory: ...

@final
class SmoothedPath:
    def sample(self, step: float = 0.01) -> FloatArray: ...
    def tool_path(self, step: float = 0.01) -> FloatArray: ...
    def metrics(
        self, world: CollisionWorld, scene: Scene, step: float = 0.01, attenuation: float = 0.0
    ) -> dict[str, float]: ...
    @property
    def stats(self) -> dict[str, float]: ...
    def retime(
        self,
        velocity_limits: Sequence[float] | None = None,
        acceleration_limits: Sequence[float] | None = None,
        velocity_scale: float | None = None,
        dt: float | None = None,
        options: Options | Mapping[str, Any] | None = None,
    ) -> Trajectory: ...

@final
class Trajectory:
    @property
    def t(self) -> FloatArray: ...
    @property
    def q(self) -> FloatArray: ...
    @property
    def qd(self) -> FloatArray: ...
    @property
    def qdd(self) -> FloatArray: ...
    @property
    def duration(self) -> float: ...
    def accumulated_dose(
        self, world: CollisionWorld, scene: Scene, attenuation: float = 0.0
    ) -> float: ...
    def round_trips(self, cycles: int) -> Trajectory: ...
    def __len__(self) -> int: ...

def plan(
    robot: Robot,
    scene: Scene,
    start: ArrayLike | None = None,
    goal: ArrayLike | None = None,
    planner: Literal["iastar", "astar", "rrt", "rrtconnect", "sa", "teb"] | Options | Mapping[str, Any] | None = None,
    weights: Sequence[float] | None = None,
    resolution: float | None = None,
    inflation: float | None = None,
    time_limit: float | None = None,
    max_expansions: int | None = None,
    edge_check: Literal["certified", "sampled"] | None = None,
    attenuation: float | None = None,
    padding: float | None = None,
    seed: int | None = None,
    world: CollisionWorld | None = None,
    range: float | None = None,
    goal_bias: float | None = None,
    max_samples: int | None = None,
    space: Literal["joint", "workspace"] | None = None,
    workspace_resolution: float | None = None,
    max_joint_step: float | None = None,
) -> PlanResult: ...

def path_metrics(
    world: CollisionWorld, scene: Scene, q: ArrayLike, attenuation: float = 0.0
) -> dict[str, float]: ...
def dose_per_point(
    world: CollisionWorld,
    scene: Scene,
    t: ArrayLike,
    q: ArrayLike,
    points: Sequence[str] | None = None,
    attenuation: float = 0.0,
) -> dict[str, float]: ...

@final
class SimResult:
    @property
    def t(self) -> FloatArray: ...
    @property
    def q(self) -> FloatArray: ...
    @property
    def qd(self) -> FloatArray: ...
    @property
    def q_measured(self) -> FloatArray: ...
    @property
    def q_ref(self) -> FloatArray: ...
    @property
    def tau_command(self) -> FloatArray: ...
    @property
    def tau_actual(self) -> FloatArray: ...
    @property
    def fault_estimate(self) -> FloatArray | None: ...
    @property
    def q_estimate(self) -> FloatArray | None: ...
    @property
    def residual(self) -> FloatArray | None: ...
    @property
    def payload_estimate(self) -> float | None: ...
    @property
    def diagnoses(self) -> list[dict[str, Any]]: ...
    def diagnosis_report(self) -> dict[str, Any]: ...
    @property
    def tool(self) -> FloatArray: ...
    @property
    def tool_ref(self) -> FloatArray: ...
    def metrics(self, start: float = 0.0) -> dict[str, list[float]]: ...
    def __len__(self) -> int: ...

def simulate(
    robot: Robot,
    trajectory: Trajectory,
    controller: Literal["ct", "pid", "smc", "ntsm", "mpc"] | Options | Mapping[str, Any] | None = None,
    faults: Sequence[Mapping[str, Any]] | None = None,
    kp: Sequence[float] | None = None,
    ki: Sequence[float] | None = None,
    kd: Sequence[float] | None = None,
    gravity_compensation: bool | None = None,
    lambda_: Sequence[float] | None = None,
    k: Sequence[float] | None = None,
    phi: float | None = None,
    eta1: Sequence[float] | None = None,
    eta2: Sequence[float] | None = None,
    p: float | None = None,
    l: float | None = None,
    observer_gain: Sequence[float] | None = None,
    elm_hidden: int | None = None,
    elm_ridge: float | None = None,
    elm_forgetting: float | None = None,
    dt: float | None = None,
    settle: float | None = None,
    integrator: Literal["rk4", "euler"] | None = None,
    viscous: Sequence[float] | None = None,
    coulomb: Sequence[float] | None = None,
    payload: float | None = None,
    payload_offset: Sequence[float] | None = None,
    encoder_noise: float | None = None,
    velocity_cutoff: float | None = None,
    diagnosis: bool | Options | Mapping[str, Any] | None = None,
    mpc_horizon: int | None = None,
    mpc_step: float | None = None,
    mpc_weights: Sequence[float] | None = None,
    switching: Literal["boundary", "super_twisting"] | None = None,
    st_k1: Sequence[float] | None = None,
    st_k2: Sequence[float] | None = None,
    reach_by_authority: bool | None = None,
    seed: int | None = None,
    simulation: Options | Mapping[str, Any] | None = None,
) -> SimResult: ...

def ilc(
    robot: Robot,
    trajectory: Trajectory,
    trials: int = 10,
    kp: Sequence[float] | None = None,
    kd: Sequence[float] | None = None,
    gamma_p: Sequence[float] | None = None,
    gamma_d: Sequence[float] | None = None,
    faults: list[dict[str, Any]] | None = None,
    payload: float = 0.0,
    encoder_noise: float = 0.0,
    dt: float = 1e-3,
    seed: int = 0,
) -> dict[str, Any]: ...

@final
class Scenario:
    @staticmethod
    def from_file(path: str | PathLike[str]) -> Scenario: ...
    @staticmethod
    def from_toml(text: str, base_dir: str | PathLike[str] | None = None) -> Scenario: ...
    @staticmethod
    def from_dict(scenario: dict[str, Any], base_dir: str | PathLike[str] | None = None) -> Scenario: ...
    @staticmethod
    def builtin(name: str) -> Scenario: ...
    @staticmethod
    def builtin_names() -> list[str]: ...
    @staticmethod
    def random_faults(seed: int, options: Any = None) -> Scenario: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    def to_toml(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    def with_seed(self, seed: int) -> Scenario: ...
    def with_planner(self, planner: Any) -> Scenario: ...
    def without_supervisor(self) -> Scenario: ...
    def check(self) -> None: ...
    def plan(self) -> dict[str, Any]: ...
    def robot(self) -> Robot: ...
    def scene(self) -> Scene: ...
    def run(self, progress: Callable[[float, float], object] | None = None) -> RunResult: ...

@final
class RunResult:
    @property
    def scenario(self) -> Scenario: ...
    def save_html(self, path: str | PathLike[str], **options: Any) -> Any: ...
    def view(self, **options: Any) -> Any: ...
    def _repr_html_(self) -> Any: ...
    @property
    def status(self) -> str: ...
    @property
    def reason(self) -> str: ...
    @property
    def events(self) -> list[dict[str, Any]]: ...
    @property
    def metrics(self) -> dict[str, Any]: ...
    @property
    def sim(self) -> SimResult: ...
    @property
    def motions(self) -> list[dict[str, Any]]: ...
    @property
    def goal_pose(self) -> FloatArray: ...
    def summary_json(self) -> str: ...

def option_sections() -> list[str]: ...
def option_values(section: str, values: dict[str, Any] | None = None) -> dict[str, Any]: ...
