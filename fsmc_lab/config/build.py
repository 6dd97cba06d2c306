"""Structured configs (the schema of ``conf/``) and their translation into core objects.

Each controller and task module declares its config schema next to its builder, field by field with
type, default, unit and allowed range (:func:`fsmc_lab.core.schema.param`); the robot, uncertainty and sim
schemas are here. :func:`register_schemas` stores them all in Hydra's ConfigStore under
:func:`~fsmc_lab.core.schema.schema_name` (the name each option's YAML lists first, ``- plane_schema``), so
a wrong type or an unknown key is refused by OmegaConf when Hydra composes; :func:`validate` then checks
every value against its declaration (finite, range, choices, list length from the robot) and the few
rules that tie keys together, and :func:`build` turns the config into the robot, task, controller,
uncertainty and sim settings :func:`fsmc_lab.core.sim.simulate` takes. Hydra, typer and rerun stay out of
the core.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from omegaconf import DictConfig, OmegaConf

from fsmc_lab.config.objective import ObjectiveConf, check_objective
from fsmc_lab.core.controllers import BUILDERS, make_controller
from fsmc_lab.core.controllers import SCHEMAS as CONTROLLER_SCHEMAS
from fsmc_lab.core.controllers.afcf import AfcfConf, AfcfRotationConf
from fsmc_lab.core.controllers.afhc import AfhcConf
from fsmc_lab.core.controllers.baselines import HybridPiConf, ImpedanceConf
from fsmc_lab.core.controllers.fsmhic import FsmhicConf
from fsmc_lab.core.controllers.fuzzy_compensator import AdaptiveFuzzyRotationConf, FuzzyCompensatorConf
from fsmc_lab.core.controllers.sliding_mode import RotationGainsConf, SlidingModeConf
from fsmc_lab.core.robots import ROBOTS, load_robot
from fsmc_lab.core.robots.puma560 import PUMA560_TORQUE_LIMITS
from fsmc_lab.core.schema import MISSING, check, fields_of, format_value, param, schema_name
from fsmc_lab.core.sim import SimConfig, check_control_mode
from fsmc_lab.core.tasks import SCHEMAS as TASK_SCHEMAS
from fsmc_lab.core.tasks import TASKS, TaskConf, make_task
from fsmc_lab.core.tasks.circle import CircleTaskConf
from fsmc_lab.core.tasks.ellipse import EllipseTaskConf
from fsmc_lab.core.tasks.plane import PlaneTaskConf
from fsmc_lab.core.tasks.tilted_plane import TiltedPlaneTaskConf
from fsmc_lab.core.uncertainty import Uncertainty

#: Longest run accepted (RK4 steps): 1e8 steps is about 2 h of compute and 10 GB of samples.
MAX_STEPS = 1e8
#: Most draws in one run (``draws``): 1e5 M99 draws are about 2 h on two cores.
MAX_DRAWS = 100_000


class ConfigError(ValueError):
    """A config value that is out of range or not one of the allowed choices (one-line message)."""


@dataclass
class RobotConf:
    name: str = param(MISSING)            # puma560_3link | arm5dof | puma560
    lump_wrist: bool = param(False)       # 3-link: wrist links as a point mass at the wrist centre
    tool_length: float | None = param(None, "m", "> 0")   # 5/6 DOF
    coulomb_smoothing: float = param(0.01, "rad/s", ">= 0")   # omega_eps of tanh(qd/omega_eps); 0 = exact sign
    friction: bool = param(True)          # false: a frictionless plant (HF96 neglects the friction forces)
    # N m, peak joint torques for joints 1, 2, ... (the plant saturates at them); null = no actuator limits
    torque_limits: list[float] | None = param(list(PUMA560_TORQUE_LIMITS), "N m", "> 0")


@dataclass
class UncertaintyConf:
    """The fields of :class:`fsmc_lab.core.uncertainty.Uncertainty` (docs/uncertainty.md)."""

    name: str = param(MISSING)
    scale: float = param(0.0, "", "[0, 1)")
    pattern: str = param("random", choices=("random", "fixed"))
    fixed_pattern: list[float] = param([1.0] * 6, "epsilon per PUMA link", "[-1, 1]", length=6, per_axis=True)
    seed: int = param(0, "", ">= 0", rebuild=False)
    friction_modelled: bool = param(False)
    ke_scale: float = param(1.0, "", "> 0")
    surface_offset: float = param(0.0, "m")
    sensor_noise: float = param(0.0, "N", ">= 0")
    sensor_bias: list[float] = param([0.0, 0.0, 0.0], "N", length=3, per_axis=True)
    sensor_delay: int = param(0, "control samples", ">= 0")
    sensor_filter: float = param(0.0, "s", ">= 0")
    disturbance_amplitude: float = param(0.0, "N m", ">= 0")
    disturbance_frequency: float = param(1.0, "Hz", ">= 0")


@dataclass
class SimConf:
    """The fields of :class:`fsmc_lab.core.sim.SimConfig`; dt, control_period and duration default to the task's."""

    dt: float = param(MISSING, "s", "> 0")
    control_period: float = param(MISSING, "s", "> 0")
    duration: float = param(MISSING, "s", "> 0")
    control_mode: str = param("zoh", choices=("zoh", "per_stage"))
    max_joint_speed: float = param(30.0, "rad/s", "> 0")
    max_penetration: float = param(0.05, "m", "> 0")
    sse_sample_period: float = param(0.001, "s", "> 0")
    backend: str = param("fast", choices=("fast", "python"))
    dynamics: str = param("compiled", choices=("compiled", "pinocchio"))
    loop: str = param("compiled", choices=("compiled", "python"))
    law: str = param("compiled", choices=("compiled", "python"))


@dataclass
class Config:
    robot: RobotConf = MISSING
    task: Any = MISSING
    controller: Any = MISSING
    uncertainty: UncertaintyConf = MISSING
    sim: SimConf = MISSING
    record: bool = True
    draws: int = 1                       # uncertainty draws of the run: seeds uncertainty.seed … + draws − 1
    # timeseries.parquet and recording.rrd keep every decimate-th control sample (the first included); the
    # metrics are computed on every sample
    decimate: int = param(1, "control samples", ">= 1")
    experiment: str | None = None
    tags: list[str] = param([])          # labels of the run (`fsmc-lab runs --where tags=NAME`)
    gain_set: str = "default"            # conf/gain_set/: default | tuned (conf/gains/tuned/CONTROLLER_TASK.yaml)
    gains: dict[str, Any] | None = None  # the record of the gain set's study (set by the gain set's file)
    objective: ObjectiveConf | None = None   # a tuning sweep's objective (fsmc_lab/experiment/tuning.py)


#: Group → option name → schema, for the groups whose schema depends on the option.
GROUP_SCHEMAS = {"task": TASK_SCHEMAS, "controller": CONTROLLER_SCHEMAS}
#: Groups with one schema for every option.
FIXED_SCHEMAS = {"robot": RobotConf, "uncertainty": UncertaintyConf, "sim": SimConf}

def all_schemas() -> dict[str, tuple[str | None, type]]:
    """schema name → (group, dataclass): what :func:`register_schemas` stores (``conf/GROUP/X.yaml`` lists the
    name first in its defaults), schemas registered at run time (``controllers.SCHEMAS[name] = ...``) included."""
    return {"config_schema": (None, Config),
            **{schema_name(cls): (group, cls) for group, cls in FIXED_SCHEMAS.items()},
            **{schema_name(cls): (group, cls) for group, table in GROUP_SCHEMAS.items() for cls in table.values()}}


#: The schemas of the package (:func:`all_schemas` at import).
SCHEMAS = all_schemas()

__all__ = ["MAX_STEPS", "SCHEMAS", "AdaptiveFuzzyRotationConf", "AfcfConf", "AfcfRotationConf", "AfhcConf",
           "CircleTaskConf", "Config", "ConfigError", "EllipseTaskConf", "Experiment", "FsmhicConf",
           "FuzzyCompensatorConf", "HybridPiConf", "ImpedanceConf", "PlaneTaskConf", "RobotConf",
           "RotationGainsConf", "SimConf", "SlidingModeConf", "TaskConf", "TiltedPlaneTaskConf",
           "UncertaintyConf", "build", "group_schema", "register_schemas", "schema_fields", "validate"]


def schema_fields(class_name: str) -> list[str]:
    """Field names of the schema dataclass called ``class_name`` (for error messages)."""
    for _, node in all_schemas().values():
        if node.__name__ == class_name:
            return [f.name for f in dataclasses.fields(node)]
    return []


def register_schemas() -> None:
    """Store the schemas in Hydra's ConfigStore (idempotent).

    Each is converted to a structured config (``OmegaConf.structured``, ≈ 4 ms) the first time a composition
    loads it, not here: a run composes 6 of the 30.
    """
    from hydra.core.config_store import ConfigStore

    store = ConfigStore.instance()
    for name, (group, node) in all_schemas().items():
        folder = store.repo
        for part in group.split("/") if group else ():
            folder = folder.setdefault(part, {})
        stored = folder.get(f"{name}.yaml")
        if getattr(stored, "schema", None) is not node:
            folder[f"{name}.yaml"] = _stored_schema(name, group, node)


def _stored_schema(name: str, group: str | None, schema: type):
    """What ``ConfigStore.store(name, schema, group)`` stores, with the conversion deferred to the first load."""
    from hydra.core.config_store import ConfigNode

    global _SchemaNode
    if _SchemaNode is None:
        class SchemaNode(ConfigNode):
            """A stored schema converted on first load. Hydra's ConfigStore.load copies the stored ConfigNode
            and deep-copies its ``node``: the copies share one converted config (``cell``), so the schema is
            converted once per process."""

            def __init__(self, name: str, group: str | None, schema: type) -> None:  # noqa: D107
                self.__dict__.update(name=f"{name}.yaml", group=group, package=None, provider=None,
                                     schema=schema, cell=[])

            def __copy__(self):  # ConfigStore.load's copy: the same cell
                copied = object.__new__(type(self))
                copied.__dict__.update(self.__dict__)
                return copied

            def __reduce__(self):  # a launcher's worker gets the schema, converted there when loaded
                return _stored_schema, (self.name.removesuffix(".yaml"), self.group, self.schema)

            @property
            def node(self):
                if "converted" in self.__dict__:
                    return self.__dict__["converted"]
                if not self.cell:
                    self.cell.append(OmegaConf.structured(self.schema))
                return self.cell[0]

            @node.setter
            def node(self, value) -> None:
                self.__dict__["converted"] = value

        _SchemaNode = SchemaNode
    return _SchemaNode(name, group, schema)


#: The ConfigNode subclass of :func:`_stored_schema`, made at first use (Hydra is imported only then).
_SchemaNode = None


def group_schema(group: str, node: dict) -> type | None:
    """The schema of a group's node (by its ``name`` for task and controller)."""
    if group in FIXED_SCHEMAS:
        return FIXED_SCHEMAS[group]
    return GROUP_SCHEMAS[group].get(node.get("name"))


def _check_node(prefix: str, node: dict, schema: type, lengths: dict) -> None:
    allowed = fields_of(schema)
    names = {name for name, _, _ in allowed}
    extra = [key for key in node if key not in names]
    if extra:
        raise ConfigError(f"{prefix}.{extra[0]}: unknown key; allowed: {', '.join(sorted(names))}")
    for name, spec, shape in allowed:
        if name not in node:
            continue
        value = node[name]
        if isinstance(shape, type):  # a nested schema
            if isinstance(value, dict):
                _check_node(f"{prefix}.{name}", value, shape, lengths)
            elif value is not None:
                raise ConfigError(f"{prefix}.{name}={format_value(value)}: must be a mapping of "
                                  f"{', '.join(n for n, _, _ in fields_of(shape))}")
            continue
        problem = check(f"{prefix}.{name}", value, spec, shape=shape, lengths=lengths)
        if problem:
            raise ConfigError(problem)


def plain(cfg) -> dict:
    """The job config (no ``hydra`` node) as resolved plain containers."""
    if isinstance(cfg, dict):
        return cfg
    return {key: OmegaConf.to_container(cfg[key], resolve=True) if OmegaConf.is_config(cfg[key]) else cfg[key]
            for key in cfg if key != "hydra"}


def validate(cfg: DictConfig | dict, groups: tuple[str, ...] = ("robot", "task", "controller", "uncertainty",
                                                              "sim")) -> None:
    """Check every value against its declaration and the rules tying keys together.

    ``cfg`` is a composed config or the same as plain containers (:func:`plain`). ``groups``: the groups
    whose every key is checked (a sweep job that changes only the seed need not recheck the task).
    Raises :class:`ConfigError` with one line naming the key, the value and what is allowed.
    """
    data = plain(cfg)
    allowed = {f.name for f in dataclasses.fields(Config)}
    extra = sorted(set(data) - allowed - {"hydra"})
    if extra:
        raise ConfigError(f"{extra[0]}: unknown key; allowed: {', '.join(sorted(allowed))}")
    for name, spec, shape in fields_of(Config):  # the run-level keys with a declared range
        if spec.range is not None and name in data:
            problem = check(name, data[name], spec, shape=shape)
            if problem:
                raise ConfigError(problem)
    robot, task, ctrl, sim = data["robot"], data["task"], data["controller"], data["sim"]
    if robot.get("name") not in ROBOTS:
        raise ConfigError(f"robot.name: unknown robot {robot.get('name')!r}; allowed: {', '.join(ROBOTS)}")
    if task.get("name") not in TASKS:
        raise ConfigError(f"task.name: unknown task {task.get('name')!r}; allowed: {', '.join(TASKS)}")
    if ctrl.get("name") not in BUILDERS:
        raise ConfigError(f"controller.name: unknown controller {ctrl.get('name')!r}; "
                          f"allowed: {', '.join(BUILDERS)}")
    spec = ROBOTS[robot["name"]]
    lengths = {"joints": spec.n_links, "task_dim": spec.task_dim}
    for group in groups:
        schema = group_schema(group, data[group])
        if schema is not None:
            _check_node(group, data[group], schema, lengths)
    check_gain_set(data)
    check_draws(data)
    problem = check_objective(data.get("objective"))
    if problem:
        raise ConfigError(problem)
    if sim["dt"] > sim["duration"]:
        raise ConfigError(f"sim.dt={format_value(sim['dt'])}: longer than the run (sim.duration="
                          f"{format_value(sim['duration'])} s); allowed: 0 < sim.dt <= sim.duration")
    if sim["control_period"] > sim["duration"]:
        raise ConfigError(f"sim.control_period={format_value(sim['control_period'])}: longer than the run "
                          f"(sim.duration={format_value(sim['duration'])} s); allowed: at most sim.duration")
    ratio = sim["control_period"] / sim["dt"]
    if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
        raise ConfigError(f"sim.control_period={format_value(sim['control_period'])}: must be a multiple of "
                          f"sim.dt ({format_value(sim['dt'])})")
    if robot["name"] != task.get("robot", robot["name"]):
        raise ConfigError(f"robot={robot['name']}: task={task['name']} is written for task.robot={task['robot']}; "
                          f"allowed: drop robot= (the task's robot), or set task.robot={robot['name']} as well")
    steps = sim["duration"] / sim["dt"]
    if steps > MAX_STEPS:
        raise ConfigError(f"sim.duration / sim.dt = {steps:.3g} steps; at most {MAX_STEPS:.0e} per run")
    if ctrl.get("table") is not None and ctrl.get("output_sets") is not None:
        cells = [c for row in ctrl["table"] for c in (row if isinstance(row, list) else [row])]
        unknown = [c for c in cells if isinstance(c, str) and c not in ctrl["output_sets"]]
        if unknown:
            raise ConfigError(f"controller.table: unknown output set {unknown[0]!r}; "
                              f"allowed: {', '.join(ctrl['output_sets'])}")


def draws_something(uncertainty: dict) -> bool:
    """Whether the uncertainty draws anything from its seed (a model error of pattern ``random``, sensor noise,
    a disturbance's phases): otherwise every draw of a run is the same run."""
    return ((uncertainty.get("scale", 0.0) > 0.0 and uncertainty.get("pattern") == "random")
            or uncertainty.get("sensor_noise", 0.0) > 0.0 or uncertainty.get("disturbance_amplitude", 0.0) > 0.0)


def check_draws(data: dict) -> None:
    """``draws``: an integer in [1, MAX_DRAWS], above 1 only with an uncertainty that draws from its seed."""
    draws = data.get("draws", 1)
    if isinstance(draws, bool) or not isinstance(draws, int) or not 1 <= draws <= MAX_DRAWS:
        raise ConfigError(f"draws={format_value(draws)}: must be an integer in [1, {MAX_DRAWS}] (the uncertainty "
                          "draws of the run: seeds uncertainty.seed, uncertainty.seed + 1, ...)")
    if draws > 1 and not draws_something(data["uncertainty"]):
        raise ConfigError(f"draws={draws}: uncertainty={data['uncertainty'].get('name')} draws nothing from its "
                          "seed (every draw would be the same run); allowed: draws=1, or an uncertainty with "
                          "scale > 0 and pattern=random, sensor_noise > 0 or disturbance_amplitude > 0")


#: Named gain sets: conf/gains/SET/CONTROLLER_TASK.yaml (selected with gain_set=SET).
from fsmc_lab.locations import GAINS_DIR  # noqa: E402


def check_gain_set(data: dict) -> None:
    """A named gain set must exist for the job's controller and task, and be that controller's.

    The gain set's file (``conf/gains/SET/CONTROLLER_TASK.yaml``) is optional in the defaults list, so a
    pair without one would silently keep the controller's own gains: refused here instead.
    """
    gain_set, record = data.get("gain_set") or "default", data.get("gains")
    controller, task = data["controller"].get("name"), data["task"].get("name")
    if gain_set == "default":
        return
    if not record:
        sets = sorted(p.stem for p in (GAINS_DIR / gain_set).glob("*.yaml"))
        raise ConfigError(f"gain_set={gain_set}: no {gain_set} gains for controller {controller} on task {task}; "
                          f"{gain_set} sets: {', '.join(sets) or '(none)'}")
    if record.get("controller") not in (None, controller):
        raise ConfigError(f"gain_set={gain_set}: the gain set is {record.get('controller')}'s, not {controller}'s")


@dataclass
class Experiment:
    """The core objects one config describes."""

    robot: Any
    task: Any
    controller: Any
    uncertainty: Uncertainty
    sim: SimConfig


def build(cfg: DictConfig | dict) -> Experiment:
    """Validate ``cfg`` and build the core objects. Raises :class:`ConfigError` with a one-line message."""
    data = plain(cfg)
    validate(data)
    robot_name, task_name, controller_name = data["robot"]["name"], data["task"]["name"], data["controller"]["name"]
    # torque_limits: null means no limits, so it is passed on even when None
    robot_params = {k: v for k, v in data["robot"].items()
                    if k != "name" and (v is not None or k == "torque_limits")}
    if robot_name == "puma560_3link":
        robot_params.pop("tool_length", None)
    else:
        robot_params.pop("lump_wrist", None)
    task_params = {k: v for k, v in data["task"].items() if k not in ("name", "robot", "dt", "control_period")}
    uncertainty_params = dict(data["uncertainty"])
    controller_params = {k: v for k, v in data["controller"].items() if k != "name" and v is not None}
    sim = SimConfig(**data["sim"])
    try:
        robot = load_robot(robot_name, **robot_params)
        task = make_task(task_name, **task_params)
        task.dt, task.control_period = sim.dt, sim.control_period
        uncertainty = Uncertainty(**uncertainty_params)
        controller = make_controller(controller_name, robot, uncertainty, task=task,
                                     control_period=sim.control_period, **controller_params)
        check_control_mode(task, controller, uncertainty, sim)
        try:  # the start pose (inverse kinematics): an unreachable path fails here, not in the run
            task.initial_state(robot)
        except ValueError as err:
            raise ConfigError(f"task={task_name} on robot {robot_name}: no start pose "
                              f"({str(err).splitlines()[0]}); check task.center, task.radius, task.q_guess") from err
    except ValueError as err:
        raise ConfigError(str(err).splitlines()[0]) from err
    if robot.task_dim < 3:
        raise ConfigError(f"robot {robot.name} cannot run task {task.name}")
    return Experiment(robot, task, controller, uncertainty, sim)


def build_draws(cfg: DictConfig | dict, first: Experiment | None = None):
    """The experiments of every draw of ``cfg`` (``draws`` of them, seeds ``uncertainty.seed`` + 0, 1, …), one at a
    time (a generator: a draw's objects are built when its batch runs). ``first``: draw 0, already built."""
    import copy

    data = plain(cfg)
    seed = int(data["uncertainty"]["seed"])
    for draw in range(int(data.get("draws", 1))):
        if draw == 0 and first is not None:
            yield first
            continue
        job = copy.deepcopy(data)
        job["uncertainty"]["seed"] = seed + draw
        yield build(job)
