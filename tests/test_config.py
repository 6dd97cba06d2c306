"""Config layer: every option of conf/ composes (Hydra compose API) and builds; public keys reach the core
objects; out-of-range values raise :class:`fsmc_lab.config.build.ConfigError` naming the key (issue 3)."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hypothesis import example, given, settings
from hypothesis import strategies as st
from omegaconf import OmegaConf
from omegaconf.errors import ValidationError

from fsmc_lab.config.build import MAX_STEPS, ConfigError, Experiment, build, register_schemas, validate

REPO = Path(__file__).resolve().parents[1]
CONF_DIR = REPO / "conf"
EXPERIMENTS_DIR = CONF_DIR / "experiment"
GROUPS = ("robot", "task", "controller", "uncertainty")
PUBLIC_KEYS = ("sim.dt", "sim.duration", "task.ke", "controller.lam", "controller.phi", "uncertainty.scale",
               "uncertainty.seed")


def options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF_DIR / group).glob("*.yaml"))


def experiments() -> list[str]:
    return sorted(p.stem for p in EXPERIMENTS_DIR.glob("*.yaml"))


@pytest.fixture(scope="module", autouse=True)
def hydra_conf():
    """Hydra's compose API on conf/, initialized once for the module."""
    register_schemas()
    GlobalHydra.instance().clear()
    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        yield
    GlobalHydra.instance().clear()


def option_name(group: str, option: str) -> str:
    """The ``name`` an option file sets (a variant, e.g. a plane at another distance, names the task it varies)."""
    import yaml

    data = yaml.safe_load((CONF_DIR / group / f"{option}.yaml").read_text(encoding="utf-8")) or {}
    return str(data.get("name", option))


def cfg_of(*overrides: str, hydra: bool = False):
    return compose("config", overrides=list(overrides), return_hydra_config=hydra)


def built(*overrides: str) -> Experiment:
    return build(cfg_of(*overrides))


def is_one_line(message: str) -> bool:
    return bool(message) and "\n" not in message


# ------------------------------------------------------------------------------------ every option
def test_groups_have_options():
    for group in GROUPS:
        assert options(group), f"conf/{group} is empty"
    assert "marques1999" in experiments()


@pytest.mark.parametrize(("group", "option"), [(g, o) for g in GROUPS for o in options(g)],
                         ids=[f"{g}={o}" for g in GROUPS for o in options(g)])
def test_every_option_builds(group, option):
    """With the other groups at their defaults, or else with some task (a robot may not fit every task)."""
    attempts = [[f"{group}={option}"]]
    if group == "robot":
        attempts += [[f"robot={option}", f"task={task}"] for task in options("task")]
    if group == "controller":
        attempts += [[f"controller={option}", f"task={task}"] for task in options("task")]
    errors = []
    for overrides in attempts:
        cfg = cfg_of(*overrides)
        try:
            experiment = build(cfg)
        except ConfigError as err:
            errors.append(f"{overrides}: {err}")
            continue
        assert cfg[group].name == option_name(group, option) or group == "robot"
        assert experiment.robot.name == cfg.robot.name
        return
    pytest.fail(f"{group}={option} never builds: {errors}")


PAIRS = ([("robot", r, "task", t) for r in options("robot") for t in options("task")]
         + [("controller", c, "task", t) for c in options("controller") for t in options("task")])


@pytest.mark.parametrize(("group", "option", "group2", "option2"), PAIRS,
                         ids=[f"{g}={o}-{g2}={o2}" for g, o, g2, o2 in PAIRS])
def test_pair_builds_or_is_refused(group, option, group2, option2):
    """Every robot with every task and every controller with every task (the rest at their defaults) builds,
    or, invalid by design, is refused with a one-line ConfigError."""
    cfg = cfg_of(f"{group}={option}", f"{group2}={option2}")
    try:
        experiment = build(cfg)
    except ConfigError as err:  # invalid by design (e.g. a 5-DOF controller on the 3-link arm): refused cleanly
        assert is_one_line(str(err))
        assert group in str(err) or group2 in str(err) or "robot" in str(err), err
        return
    assert experiment.sim.dt == cfg.sim.dt
    assert experiment.task.dt == cfg.sim.dt
    assert experiment.robot.name == cfg.robot.name


def test_task_default_robot_is_the_tasks():
    for task in options("task"):
        cfg = cfg_of(f"task={task}")
        assert cfg.robot.name == cfg.task.robot
        # the task's step and duration are the sim defaults
        assert cfg.sim.dt == cfg.task.dt
        assert cfg.sim.duration == cfg.task.duration


@pytest.mark.slow  # ~1 s each (robot, inverse kinematics, controller design) for every experiment file
@pytest.mark.parametrize("experiment", experiments())
def test_every_experiment_composes_and_builds(experiment):
    """The experiment's base config builds, and so do the first and last value of each swept key (both ends
    of an Optuna interval)."""
    from fsmc_lab.experiment.sweeps import basic_sweep_jobs

    cfg = cfg_of(f"+experiment={experiment}", hydra=True)
    params = dict(cfg.hydra.sweeper.get("params") or {})
    assert params, f"{experiment}: no sweep"
    build(cfg_of(f"+experiment={experiment}"))
    for key, values in params.items():
        swept = [job[0].partition("=")[2] for job in basic_sweep_jobs({key: values}, [])]
        assert swept, key
        for value in dict.fromkeys([swept[0], swept[-1]]):
            build(cfg_of(f"+experiment={experiment}", f"{key}={value}"))


# ------------------------------------------------------------------------------------ public keys
def test_public_keys_exist():
    cfg = cfg_of()
    for key in PUBLIC_KEYS:
        assert OmegaConf.select(cfg, key, default="<missing>") != "<missing>", key
        assert OmegaConf.select(cfg, key) is not None, key


def test_sim_dt_reaches_sim_and_task():
    experiment = built("sim.dt=0.00025")
    assert experiment.sim.dt == 0.00025
    assert experiment.task.dt == 0.00025
    assert experiment.sim.control_period == 0.0005


def test_sim_duration_reaches_sim():
    assert built("sim.duration=0.7").sim.duration == 0.7


def test_task_ke_reaches_contact_stiffness():
    experiment = built("task.ke=12345")
    assert experiment.task.ke == 12345
    assert experiment.task.contact_model().stiffness == 12345


@pytest.mark.parametrize("key", ["lam", "phi"])
def test_controller_gain_reaches_gains(key):
    values = {"lam": [41.0, 42.0, 43.0], "phi": [0.011, 0.012, 0.013]}[key]
    for controller in ("smc", "fsmc1", "fsmc2"):
        experiment = built(f"controller={controller}", f"controller.{key}=[{','.join(map(str, values))}]")
        np.testing.assert_array_equal(getattr(experiment.controller.gains, key)[:3], values)
    default = built()
    assert not np.array_equal(getattr(default.controller.gains, key)[:3], values)


def test_uncertainty_scale_reaches_uncertainty():
    experiment = built("uncertainty.scale=0.2")
    assert experiment.uncertainty.scale == 0.2
    np.testing.assert_allclose(experiment.uncertainty.inertia_scale(3),
                               1 + 0.2 * np.asarray(experiment.uncertainty.epsilon[:3]))


def test_uncertainty_seed_reaches_uncertainty():
    a, b, a_again = built("uncertainty.seed=7"), built("uncertainty.seed=8"), built("uncertainty.seed=7")
    assert a.uncertainty.seed == 7 and b.uncertainty.seed == 8
    assert not np.array_equal(a.uncertainty.epsilon, b.uncertainty.epsilon)
    np.testing.assert_array_equal(a.uncertainty.epsilon, a_again.uncertainty.epsilon)


# ------------------------------------------------------------------------------------ bad values
@pytest.mark.parametrize(("overrides", "key"), [
    (["sim.dt=-1"], "sim.dt"),
    (["sim.dt=0"], "sim.dt"),
    (["sim.duration=0"], "sim.duration"),
    (["task.ke=0"], "task.ke"),
    (["task.ke=inf"], "task.ke"),
    (["sim.duration=inf"], "sim.duration"),
    (["sim.dt=nan"], "sim.dt"),
    (["controller.phi=[0,1,1]"], "controller.phi"),
    (["controller.lam=[1,-1,1]"], "controller.lam"),
    (["controller.lam=[1,1]"], "controller.lam"),
    (["controller.lam=[[1],1,1]"], "controller.lam"),
    (["uncertainty.scale=2"], "uncertainty.scale"),
    (["uncertainty.scale=-0.1"], "uncertainty.scale"),
    (["uncertainty.seed=-1"], "uncertainty.seed"),
    (["sim.control_period=0.0007"], "sim.control_period"),
    (["robot.name=nope"], "robot.name"),
    (["controller=fsmc2", "controller.table=[[XX]]"], "controller.table"),
], ids=lambda v: " ".join(v) if isinstance(v, list) else v)
def test_bad_value_raises_config_error(overrides, key):
    with pytest.raises(ConfigError) as info:
        built(*overrides)
    assert key in str(info.value)
    assert is_one_line(str(info.value))


@pytest.mark.parametrize(("override", "key"), [
    ("sim.dt=abc", "sim.dt"),
    ("controller.phi=[a,1,1]", "controller.phi"),
    ("task.center=[a,1]", "task.center"),
])
def test_wrong_type_is_refused_when_composing(override, key):
    with pytest.raises(Exception) as info:  # Hydra wraps OmegaConf's ValidationError
        cfg_of(override)
    chain = [info.value, info.value.__cause__]
    assert any(isinstance(e, ValidationError) for e in chain)
    assert key in " ".join(str(e) for e in chain if e is not None)


def test_unknown_key_is_refused_when_composing():
    for override in ("sim.nope=1", "task.nope=1", "controller.nope=1", "uncertainty.nope=1", "robot.nope=1"):
        with pytest.raises(Exception) as info:
            cfg_of(override)
        assert "nope" in str(info.value) + str(info.value.__cause__)


# ------------------------------------------------------------------------------------ properties
POSITIVE = st.floats(min_value=0.0, exclude_min=True, allow_nan=False, allow_infinity=False)
NON_POSITIVE = st.floats(max_value=0.0, allow_nan=False)  # includes -0.0 and -inf


@settings(max_examples=20, deadline=None)
@given(dt=POSITIVE, duration=POSITIVE, ke=POSITIVE)
@example(dt=5e-324, duration=5e-324, ke=5e-324).via("smallest positive floats")
@example(dt=1e300, duration=1e300, ke=1e300).via("huge floats")
@example(dt=1e-9, duration=1.0, ke=1.0).via("1e9 steps: too long")
def test_any_positive_dt_duration_ke_builds_unless_the_run_is_too_long(dt, duration, ke):
    if dt > duration:  # not one step in the run: refused, naming dt and the duration
        with pytest.raises(ConfigError, match=r"sim.dt=.*longer than the run \(sim.duration="):
            built(f"sim.dt={dt!r}", f"sim.control_period={dt!r}", f"sim.duration={duration!r}", f"task.ke={ke!r}")
        return
    if duration / dt > MAX_STEPS:  # refused, naming the keys, rather than run for years
        with pytest.raises(ConfigError, match="sim.duration / sim.dt"):
            built(f"sim.dt={dt!r}", f"sim.control_period={dt!r}", f"sim.duration={duration!r}", f"task.ke={ke!r}")
        return
    experiment = built(f"sim.dt={dt!r}", f"sim.control_period={dt!r}", f"sim.duration={duration!r}",
                       f"task.ke={ke!r}")
    assert experiment.sim.dt == dt
    assert experiment.sim.duration == duration
    assert experiment.task.contact_model().stiffness == ke


@settings(max_examples=25, deadline=None)
@given(key=st.sampled_from(["sim.dt", "sim.duration", "task.ke"]), value=NON_POSITIVE)
@example(key="sim.dt", value=0.0).via("zero")
@example(key="task.ke", value=-0.0).via("negative zero")
@example(key="sim.duration", value=-math.inf).via("-inf")
def test_any_non_positive_dt_duration_ke_is_refused(key, value):
    with pytest.raises(ConfigError) as info:
        built(f"{key}={value!r}")
    assert key in str(info.value)
    assert is_one_line(str(info.value))


@pytest.fixture(scope="module")
def base_cfg():
    return cfg_of()


@settings(max_examples=50, deadline=None)
@given(dt=st.floats(min_value=1e-6, max_value=1e-2), multiple=st.integers(1, 20))
def test_control_period_multiple_of_dt_is_accepted(base_cfg, dt, multiple):
    cfg = copy.deepcopy(base_cfg)
    cfg.sim.dt, cfg.sim.control_period = dt, dt * multiple
    validate(cfg)
    cfg.sim.control_period = dt * (multiple + 0.5)
    with pytest.raises(ConfigError, match="sim.control_period"):
        validate(cfg)


def test_a_task_variant_is_one_yaml_file(tmp_path):
    """A variant of a task is one option file that names the task and sets what differs (here a plane 5 cm
    nearer the robot): it composes, builds and runs under its own option name."""
    from fsmc_lab.core.sim import simulate

    (tmp_path / "task").mkdir()
    (tmp_path / "task" / "plane_near.yaml").write_text(
        "# The M99 plane 5 cm nearer the robot.\ndefaults:\n  - plane_schema\n  - _self_\nname: plane\n"
        "surface_x: 0.25\n", encoding="utf-8")
    cfg = cfg_of("task=plane_near", f"hydra.searchpath=[file://{tmp_path}]", "sim.duration=0.05")
    experiment = build(cfg)
    assert cfg.task.name == "plane" and experiment.task.surface_x == 0.25
    assert experiment.robot.name == "puma560_3link" and experiment.task.radius == 0.05  # the plane's defaults
    result = simulate(experiment.robot, experiment.task, experiment.controller, experiment.uncertainty,
                      experiment.sim)
    assert result.status == "ok"
