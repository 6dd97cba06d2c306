"""Structured configs (the schema of ``conf/``) and their translation into core objects.

Each config group option declares its schema in its defaults list (``- plane_schema``), so a wrong type
or an unknown key is refused by OmegaConf when Hydra composes; :func:`validate` then checks ranges and
choices, and :func:`build` turns the config into the robot, task, controller, uncertainty and sim
settings :func:`fsmc_lab.sim.simulate` takes. Hydra, typer and rerun stay out of the core.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, DictConfig, ListConfig, OmegaConf

from fsmc_lab.controllers import BUILDERS, make_controller
from fsmc_lab.robots import ROBOTS, load_robot
from fsmc_lab.sim import SimConfig
from fsmc_lab.tasks import TASKS, make_task
from fsmc_lab.uncertainty import Uncertainty

#: Longest run accepted (RK4 steps): 1e8 steps is about 2 h of compute and 10 GB of samples.
MAX_STEPS = 1e8


class ConfigError(ValueError):
    """A config value that is out of range or not one of the allowed choices (one-line message)."""


@dataclass
class RobotConf:
    name: str = MISSING                  # puma560_3link | arm5dof | puma560
    lump_wrist: bool = False             # 3-link: wrist links as a point mass at the wrist centre
    tool_length: float | None = None  # m (5/6 DOF)
    coulomb_smoothing: float = 0.01      # rad/s, omega_eps of tanh(qd/omega_eps); 0 = exact sign


@dataclass
class TaskConf:
    name: str = MISSING
    robot: str = MISSING                 # default robot of the task
    dt: float = 0.0005                   # s
    control_period: float = 0.0005       # s
    duration: float = 3.0                # s
    ke: float = 10_000.0                 # N/m, true environment stiffness
    be: float = 0.0                      # N s/m
    ke_nominal: float | None = None   # N/m, the controller's k_e (None = truth)


@dataclass
class PlaneTaskConf(TaskConf):
    surface_x: float = 0.30
    force_peak: float = 10.0
    force_rise: float = 0.25
    force_release_start: float = 2.75
    force_release: float = 0.25
    center: list[float] = field(default_factory=lambda: [0.30, 0.972])
    radius: float = 0.05


@dataclass
class RotationGainsConf:
    lam: float = 50.0
    phi: float = 0.05
    k: float = 50.0
    g: float = 0.5


@dataclass
class SlidingModeConf:
    name: str = MISSING                  # smc | fsmc1 | fsmc2
    gains: str = "paper"                 # paper | design
    lam: list[float] = field(default_factory=lambda: [50.0, 50.0, 50.0])
    phi: list[float] = field(default_factory=lambda: [0.005, 0.005, 0.005])
    k: list[float] = field(default_factory=lambda: [22.67, 25.21, 28.32])
    g: list[float] = field(default_factory=lambda: [0.485, 0.439, 0.389])
    eta: float = 0.1
    rotation: RotationGainsConf = field(default_factory=RotationGainsConf)
    # fsmc1
    cores: list[float] | None = None
    outputs: list[float] | None = None
    # fsmc2
    d_gain: float | None = None
    cores_sp: list[float] | None = None
    cores_d: list[float] | None = None
    output_sets: dict[str, float] | None = None
    table: list | None = None


@dataclass
class UncertaintyConf:
    name: str = MISSING
    scale: float = 0.0
    pattern: str = "random"
    fixed_pattern: list[float] = field(default_factory=lambda: [1.0] * 6)
    seed: int = 0
    friction_modelled: bool = False
    ke_scale: float = 1.0
    surface_offset: float = 0.0
    sensor_noise: float = 0.0
    sensor_bias: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    sensor_delay: int = 0
    sensor_filter: float = 0.0
    disturbance_amplitude: float = 0.0
    disturbance_frequency: float = 1.0


@dataclass
class SimConf:
    dt: float = MISSING
    control_period: float = MISSING
    duration: float = MISSING
    control_mode: str = "zoh"
    max_joint_speed: float = 30.0
    max_penetration: float = 0.05
    sse_sample_period: float = 0.001


@dataclass
class Config:
    robot: RobotConf = MISSING
    task: Any = MISSING
    controller: Any = MISSING
    uncertainty: UncertaintyConf = MISSING
    sim: SimConf = MISSING
    record: bool = True
    experiment: str | None = None


@dataclass
class TiltedPlaneTaskConf(TaskConf):
    friction: float = 0.2                # mu, Coulomb friction of the surface
    friction_smoothing: float = 0.001    # m/s
    angle_deg: float = 30.0              # deg, tilt about world y
    center: list[float] = field(default_factory=lambda: [0.45, 0.0, 0.60])   # m
    radius: float = 0.05                 # m
    force: float = 10.0                  # N, F_d
    start_height: float = 0.019          # m, h0 above the circle's first point
    circle_start: float = 1.0            # s
    circle_ramp: float = 1.0             # s
    circle_period: float = 4.0           # s
    impact_settle: float = 0.2           # s
    q_guess: list[float] = field(default_factory=lambda: [0.2749, 0.9198, -3.3387, 0.1443, -1.2332, 0.1915])
    q_initial: list[float] | None = None  # rad, explicit start pose instead of IK
    initial_offset: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])   # m, task frame
    max_condition: float = 30.0
    joint_margin_deg: float = 5.0


@dataclass
class FsmhicConf:
    name: str = MISSING                  # fsmhic
    reaching: str = "fuzzy"              # fuzzy | sign
    selection: list[float] = field(default_factory=lambda: [0.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    desired_inertia: list[float] = field(default_factory=lambda: [1.0] * 6)
    desired_damping: list[float] = field(default_factory=lambda: [150.0, 126.5, 126.5, 60.0, 60.0, 60.0])
    desired_stiffness: list[float] = field(default_factory=lambda: [0.0, 4000.0, 4000.0, 900.0, 900.0, 900.0])
    compensator_a: float = -1.0
    f1: float = 20.0
    f2: float = 1.0
    reaching_gain: list[float] = field(default_factory=lambda: [20.0, 20.0, 20.0, 2.0, 2.0, 2.0])
    sliding_damping: list[float] | None = None
    sliding_damping_scale: float = 100.0
    s_normalization: list[float] = field(default_factory=lambda: [0.02, 0.02, 0.02, 0.05, 0.05, 0.05])
    sdot_normalization_factor: float = 3.0
    sdot_filter_time_constant: float = 0.005
    z_initial: str = "sliding"           # sliding | zero
    tangential_force_error: bool = True
    robust_gain: float = 0.0
    robust_inertia_error: float = 0.3
    robust_gravity_error: float = 0.3
    robust_bound: list[float] = field(default_factory=lambda: [0.0] * 6)
    singular_condition: float = 100.0
    cores: list[float] = field(default_factory=lambda: [-1.0, -2 / 3, -1 / 3, 0.0, 1 / 3, 2 / 3, 1.0])
    output_sets: dict[str, float] = field(default_factory=lambda: {
        "NB": -1.0, "NM": -2 / 3, "NS": -1 / 3, "ZE": 0.0, "PS": 1 / 3, "PM": 2 / 3, "PB": 1.0})
    table: list = field(default_factory=list)


@dataclass
class HybridPiConf:
    name: str = MISSING                  # hybrid_pi
    selection: list[float] = field(default_factory=lambda: [0.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    stiffness: list[float] = field(default_factory=lambda: [0.0, 20000.0, 20000.0, 300.0, 300.0, 300.0])
    damping: list[float] = field(default_factory=lambda: [0.0, 800.0, 800.0, 12.0, 12.0, 12.0])
    force_proportional: float = 2.0
    force_integral: float = 50.0
    force_damping: float = 600.0
    integral_limit: float = 50.0


@dataclass
class ImpedanceConf:
    name: str = MISSING                  # impedance
    stiffness: list[float] = field(default_factory=lambda: [1000.0, 20000.0, 20000.0, 300.0, 300.0, 300.0])
    damping: list[float] = field(default_factory=lambda: [400.0, 800.0, 800.0, 12.0, 12.0, 12.0])
    equilibrium: str = "series"          # series | literal


@dataclass
class CircleTaskConf(TaskConf):
    surface_offset: float = 0.005        # m, true surface displaced from the nominal one towards the tool
    center: list[float] = field(default_factory=lambda: [0.50, 0.0, 0.50])   # m, on the true surface
    radius: float = 0.05                 # m
    period: float = 4.0                  # s per lap
    speed_profile: str = "jump"          # jump | ramp
    ramp_time: float = 1.0               # s (ramp)
    force_final: float = 10.0            # N, f_d = F (1 - exp(-t/tau_f))
    force_time_constant: float = 1.0     # s, tau_f
    q_guess: list[float] = field(default_factory=lambda: [0.276, 0.871, -3.346, 0.0, -0.666])   # rad


@dataclass
class AdaptiveFuzzyRotationConf:
    k: float = 20.0                      # N m/(rad/s)
    lam: float = 30.0                    # 1/s
    gamma: float = 200.0
    deadzone: list[float] = field(default_factory=lambda: [-0.0005, 0.0005])   # rad/s
    x_universe: list[float] = field(default_factory=lambda: [-0.05, 0.05])    # rad
    s_universe: list[float] = field(default_factory=lambda: [-0.5, 0.5])      # rad/s


@dataclass
class FuzzyCompensatorConf:
    """Keys shared by afhc and afcf: PD on the sliding vector and the adaptive fuzzy compensator."""

    name: str = MISSING                  # afhc | afcf
    k: list[float] = field(default_factory=lambda: [2000.0, 2000.0, 2000.0])   # N/(m/s)
    lam: list[float] = field(default_factory=lambda: [30.0, 30.0, 30.0])       # 1/s
    gamma: list[float] = field(default_factory=lambda: [2.0e4, 2.0e4, 2.0e4])
    deadzone: list[float] = field(default_factory=lambda: [-0.0005, 0.0005])   # m/s
    s_universe: list[float] = field(default_factory=lambda: [-0.1, 0.1])       # m/s
    n_sets: int = 21
    fuzzy: bool = True
    stiffness_damping: bool = True


@dataclass
class AdaptiveFuzzyConf(FuzzyCompensatorConf):
    x_universe: list = field(default_factory=lambda: [[-0.020, 0.030], [-0.070, 0.070], [-0.070, 0.070]])
    rotation: AdaptiveFuzzyRotationConf = field(default_factory=AdaptiveFuzzyRotationConf)
    gamma_ke: float = 2.0e7
    gamma_xi: float = 20.0
    ke_min: float = 1000.0               # N/m, sigma
    ke_initial: float | None = None      # N/m (None = the task's nominal k_e)
    xi_initial: float = 0.0              # N
    xd_rate_includes_adaptation: bool = True
    gravity_compensation: bool = False


@dataclass
class EllipseTaskConf(TaskConf):
    semi_axes: list[float] = field(default_factory=lambda: [0.060, 0.045])     # m, true [a, b]
    center: list[float] = field(default_factory=lambda: [0.50, 0.0])           # m, true centre [x, y]
    angle_deg: float = 0.0               # deg, true orientation of a about z
    nominal_center: list[float] = field(default_factory=lambda: [0.50, 0.0])   # m, what the controller is told
    radius: float = 0.05                 # m, initial virtual circle
    period: float = 4.0                  # s per lap
    table_height: float = 0.465          # m, z_t (cylinder bottom)
    cylinder_height: float = 0.07        # m
    path_base: float = 0.01              # m, z_0 - z_t
    height_amplitude: float = 0.025      # m, z = z_0 + A (1 - cos theta)
    force_final: float = 10.0            # N, f_d = F - F_s exp(-t/tau_f)
    force_step: float = 5.0              # N, F_s
    force_time_constant: float = 1.0     # s, tau_f
    force_threshold: float = 0.5         # N, moving-frame / contact-point threshold
    contour_storage: str = "polar"       # polar | phase
    harmonics: int = 8
    min_coverage: float = 0.75           # fraction of a turn
    speed_ratio_warn: float = 3.0
    q_guess: dict[str, list[float]] = field(default_factory=lambda: {
        "arm5dof": [0.271, 0.807, -3.309, 0.0, -0.639],
        "puma560": [0.271, 0.706, -3.289, 0.0, -0.558, 0.0],
        "puma560_3link": [0.271, 0.494, -3.210]})


@dataclass
class AfcfRotationConf(AdaptiveFuzzyRotationConf):
    s_universe: list[float] = field(default_factory=lambda: [-2.0, 2.0])      # rad/s


@dataclass
class AfcfConf(FuzzyCompensatorConf):
    x_universe: list = field(default_factory=lambda: [[-0.080, 0.080], [-0.080, 0.080], [-0.040, 0.040]])
    rotation: AfcfRotationConf = field(default_factory=AfcfRotationConf)
    compensator_frame: str = "world"     # world | task
    origin: list[float] | None = None    # m, world-frame input origin (None = the task's path centre)
    gravity_compensation: bool = True


#: schema name → (group, dataclass). Task and controller schemas are per family.
SCHEMAS = {
    "config_schema": (None, Config),
    "robot_schema": ("robot", RobotConf),
    "plane_schema": ("task", PlaneTaskConf),
    "sliding_mode_schema": ("controller", SlidingModeConf),
    "tilted_plane_schema": ("task", TiltedPlaneTaskConf),
    "fsmhic_schema": ("controller", FsmhicConf),
    "hybrid_pi_schema": ("controller", HybridPiConf),
    "impedance_schema": ("controller", ImpedanceConf),
    "circle_schema": ("task", CircleTaskConf),
    "adaptive_fuzzy_schema": ("controller", AdaptiveFuzzyConf),
    "ellipse_schema": ("task", EllipseTaskConf),
    "afcf_schema": ("controller", AfcfConf),
    "uncertainty_schema": ("uncertainty", UncertaintyConf),
    "sim_schema": ("sim", SimConf),
}


def schema_fields(class_name: str) -> list[str]:
    """Field names of the schema dataclass called ``class_name`` (for error messages)."""
    for _, node in SCHEMAS.values():
        if node.__name__ == class_name:
            return [f.name for f in dataclasses.fields(node)]
    return []


def register_schemas() -> None:
    """Store the schemas in Hydra's ConfigStore (idempotent)."""
    store = ConfigStore.instance()
    for name, (group, node) in SCHEMAS.items():
        store.store(name=name, group=group, node=node)


def _positive(value, key: str) -> None:
    values = value if isinstance(value, (list, tuple)) else [value]
    for v in values:
        if v is None or not v > 0:
            raise ConfigError(f"{key} must be > 0, got {value}")
        if not math.isfinite(v):
            raise ConfigError(f"{key} must be finite, got {value}")


def validate(cfg: DictConfig) -> None:
    """Range and choice checks that a schema cannot express. Raises :class:`ConfigError`."""
    for section, schema in (("", Config), ("robot", RobotConf), ("sim", SimConf),
                            ("uncertainty", UncertaintyConf)):
        node = cfg if not section else cfg[section]
        allowed = {f.name for f in dataclasses.fields(schema)}
        extra = sorted(set(node.keys()) - allowed - {"hydra"})
        if extra:
            where = f"{section}.{extra[0]}" if section else extra[0]
            raise ConfigError(f"{where}: unknown key; allowed: {', '.join(sorted(allowed))}")
    if cfg.robot.name not in ROBOTS:
        raise ConfigError(f"robot.name: unknown robot {cfg.robot.name!r}; allowed: {', '.join(ROBOTS)}")
    if cfg.task.name not in TASKS:
        raise ConfigError(f"task.name: unknown task {cfg.task.name!r}; allowed: {', '.join(TASKS)}")
    if cfg.controller.name not in BUILDERS:
        raise ConfigError(f"controller.name: unknown controller {cfg.controller.name!r}; "
                          f"allowed: {', '.join(BUILDERS)}")
    for key in ("sim.dt", "sim.control_period", "sim.duration", "sim.sse_sample_period",
                "sim.max_joint_speed", "sim.max_penetration", "task.ke"):
        _positive(OmegaConf.select(cfg, key), key)
    if cfg.task.be < 0:
        raise ConfigError(f"task.be must be >= 0, got {cfg.task.be}")
    if cfg.sim.control_mode not in ("zoh", "per_stage"):
        raise ConfigError(f"sim.control_mode must be one of zoh, per_stage; got {cfg.sim.control_mode!r}")
    ratio = cfg.sim.control_period / cfg.sim.dt
    if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
        raise ConfigError(f"sim.control_period ({cfg.sim.control_period}) must be a multiple of "
                          f"sim.dt ({cfg.sim.dt})")
    if cfg.robot.coulomb_smoothing < 0:
        raise ConfigError("robot.coulomb_smoothing must be >= 0")
    if cfg.robot.tool_length is not None:
        _positive(cfg.robot.tool_length, "robot.tool_length")
    steps = cfg.sim.duration / cfg.sim.dt
    if steps > MAX_STEPS:
        raise ConfigError(f"sim.duration / sim.dt = {steps:.3g} steps; at most {MAX_STEPS:.0e} per run")
    if "center" in cfg.task and cfg.task.center is not None and len(cfg.task.center) != 2 \
            and cfg.task.name in ("plane", "ellipse"):  # 2-D centres; tilted_plane/circle take (x, y, z)
        raise ConfigError(f"task.center needs 2 values (m), got {list(cfg.task.center)}")
    if cfg.task.name == "tilted_plane" and len(cfg.task.center) != 3:
        raise ConfigError(f"task.center needs 3 values (x, y, z; m), got {list(cfg.task.center)}")
    ctrl = cfg.controller
    if "phi" in ctrl:
        for key in ("lam", "phi", "k", "g"):
            if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in ctrl[key]):
                raise ConfigError(f"controller.{key} must be a list of numbers, got {ctrl[key]}")
        _positive(list(ctrl.phi), "controller.phi")
        _positive(list(ctrl.lam), "controller.lam")
        _positive(list(ctrl.g), "controller.g")
        if ctrl.gains not in ("paper", "design"):
            raise ConfigError(f"controller.gains must be one of paper, design; got {ctrl.gains!r}")
        for key in ("lam", "phi", "k", "g"):
            if len(ctrl[key]) != 3:
                raise ConfigError(f"controller.{key} needs 3 values (normal, tangential y, tangential z)")
    if ctrl.get("table") is not None and ctrl.get("output_sets") is not None:
        cells = [c for row in ctrl.table for c in (row if isinstance(row, ListConfig) else [row])]
        unknown = [c for c in cells if isinstance(c, str) and c not in ctrl.output_sets]
        if unknown:
            raise ConfigError(f"controller.table: unknown output set {unknown[0]!r}; "
                              f"allowed: {', '.join(ctrl.output_sets)}")
    unc = cfg.uncertainty
    if unc.seed < 0:
        raise ConfigError(f"uncertainty.seed must be >= 0, got {unc.seed}")
    if not 0 <= unc.scale < 1:
        raise ConfigError(f"uncertainty.scale must be in [0, 1), got {unc.scale}")
    if unc.pattern not in ("random", "fixed"):
        raise ConfigError(f"uncertainty.pattern must be one of random, fixed; got {unc.pattern!r}")
    if unc.sensor_noise < 0 or unc.sensor_delay < 0 or unc.sensor_filter < 0:
        raise ConfigError("uncertainty.sensor_noise, sensor_delay and sensor_filter must be >= 0")
    _positive(unc.ke_scale, "uncertainty.ke_scale")


@dataclass
class Experiment:
    """The core objects one config describes."""

    robot: Any
    task: Any
    controller: Any
    uncertainty: Uncertainty
    sim: SimConfig


def _plain(node) -> dict:
    return OmegaConf.to_container(node, resolve=True)


def build(cfg: DictConfig) -> Experiment:
    """Validate ``cfg`` and build the core objects. Raises :class:`ConfigError` with a one-line message."""
    validate(cfg)
    robot_params = {k: v for k, v in _plain(cfg.robot).items() if k != "name" and v is not None}
    if cfg.robot.name == "puma560_3link":
        robot_params.pop("tool_length", None)
    else:
        robot_params.pop("lump_wrist", None)
    task_params = {k: v for k, v in _plain(cfg.task).items()
                   if k not in ("name", "robot", "dt", "control_period")}
    uncertainty_params = _plain(cfg.uncertainty)
    controller_params = {k: v for k, v in _plain(cfg.controller).items() if k != "name" and v is not None}
    sim = SimConfig(**_plain(cfg.sim))
    try:
        robot = load_robot(cfg.robot.name, **robot_params)
        task = make_task(cfg.task.name, **task_params)
        task.dt, task.control_period = cfg.sim.dt, cfg.sim.control_period
        uncertainty = Uncertainty(**uncertainty_params)
        controller = make_controller(cfg.controller.name, robot, uncertainty, task=task,
                                     control_period=cfg.sim.control_period, **controller_params)
    except ValueError as err:
        raise ConfigError(str(err).splitlines()[0]) from err
    if robot.task_dim < 3:
        raise ConfigError(f"robot {robot.name} cannot run task {task.name}")
    return Experiment(robot, task, controller, uncertainty, sim)
