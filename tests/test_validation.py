"""One declaration per config key (issue 10 item 1, issue 16 item 3) and the checks that follow from it.

- Every numeric key of every group, found by walking the schemas (a new key is covered without editing
  this file), refuses NaN, inf and an out-of-range value with one line naming the key.
- Core defaults, schema defaults and the YAML option files agree key by key.
- Sweeps validate every job (issue 10 item 2), a scalar for a per-axis key is broadcast, and bad input
  gets hints (issue 14 item 6).
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import yaml
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hypothesis import given, settings
from hypothesis import strategies as st
from omegaconf import OmegaConf

from fsmc_lab.config.build import (
    FIXED_SCHEMAS,
    GROUP_SCHEMAS,
    ConfigError,
    SimConf,
    UncertaintyConf,
    build,
    group_schema,
    plain,
    register_schemas,
    validate,
)
from fsmc_lab.core.controllers.sliding_mode import FSMC1_DEFAULT, FSMC2_DEFAULT, FSMC2_TABLE_LITERAL
from fsmc_lab.core.robots import ROBOTS
from fsmc_lab.core.robots.robot import RobotSpec
from fsmc_lab.core.schema import Range, defaults, fields_of, param, schema_name
from fsmc_lab.core.sim import SimConfig
from fsmc_lab.core.tasks import TASKS
from fsmc_lab.core.uncertainty import PRESETS, Uncertainty
from fsmc_lab.experiment.validation import UsageError, _Parser, check_run

REPO = Path(__file__).resolve().parents[1]
CONF_DIR = REPO / "conf"
#: A task on which each option of the other groups builds (the first that fits, found once).
TASKS_TO_TRY = ("plane", "circle", "ellipse", "tilted_plane")


def options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF_DIR / group).glob("*.yaml"))


@pytest.fixture
def hydra_conf():
    """Hydra's compose API for one test (check_run initializes its own)."""
    register_schemas()
    GlobalHydra.instance().clear()
    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        yield
    GlobalHydra.instance().clear()


def _fitting(overrides: list[str]):
    """The plain config of the first task on which ``overrides`` build."""
    for task in TASKS_TO_TRY:
        cfg = compose("config", overrides=[*overrides, f"task={task}"] if not any(
            o.startswith("task=") for o in overrides) else overrides)
        try:
            build(cfg)
        except ConfigError:
            continue
        return plain(cfg)
    raise AssertionError(f"{overrides} build on no task")


@pytest.fixture(scope="module")
def bases() -> dict[str, dict]:
    """One valid plain config per option of every group (the option's own keys are the ones varied)."""
    register_schemas()
    GlobalHydra.instance().clear()
    out = {}
    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        for group in ("robot", "task", "controller", "uncertainty", "sim"):
            for option in options(group):
                if (group, option) == ("robot", "task_default"):
                    continue
                out[f"{group}={option}"] = _fitting([f"{group}={option}"])
    GlobalHydra.instance().clear()
    return out


# ------------------------------------------------------------------------------------ bad values
def outside(rng: Range, integer: bool) -> float | int | None:
    """A value just outside ``rng`` (its open bound, or one step past its closed bound)."""
    if math.isfinite(rng.low):
        bad = rng.low if rng.low_open else rng.low - max(1.0, abs(rng.low))
    elif math.isfinite(rng.high):
        bad = rng.high if rng.high_open else rng.high + max(1.0, abs(rng.high))
    else:
        return None
    return int(bad) if integer and float(bad).is_integer() else bad


def _with_leaf(value, shape, bad, n_default: int):
    """``value`` (laid out as ``shape``) with its last number replaced by ``bad``."""
    if shape == "num":
        return bad
    kind, inner = shape
    if kind == "list":
        items = list(value) if value else [None] * n_default
        items[-1] = _with_leaf(items[-1] if items[-1] is not None else _example(inner), inner, bad, 2)
        return items
    items = dict(value) if value else {"x": None}
    last = list(items)[-1]
    items[last] = _with_leaf(items[last] if items[last] is not None else _example(inner), inner, bad, 2)
    return items


def _example(shape):
    return 1.0 if shape == "num" else [] if shape[0] == "list" else {}


def _n_default(spec, lengths) -> int:
    allowed = spec.length if isinstance(spec.length, tuple) else (spec.length,)
    sizes = [lengths.get(n) if isinstance(n, str) else n for n in allowed if n is not None]
    return sizes[0] if sizes else 1


def numeric_keys(prefix: str, node: dict, schema: type):
    """(key, value, spec, shape) of every numeric field under ``schema``, nested schemas included."""
    for name, spec, shape in fields_of(schema):
        if isinstance(shape, type):
            yield from numeric_keys(f"{prefix}.{name}", node.get(name) or {}, shape)
        elif shape != "any":
            yield f"{prefix}.{name}", node.get(name), spec, shape


def bad_cases(bases: dict) -> list[tuple[str, str, object]]:
    """(base, key, bad value) for every numeric key of every group: NaN, inf and an out-of-range value."""
    cases = []
    for base_name, data in bases.items():
        group = base_name.split("=")[0]
        spec_robot = ROBOTS[data["robot"]["name"]]
        lengths = {"joints": spec_robot.n_links, "task_dim": spec_robot.task_dim}
        for key, value, spec, shape in numeric_keys(group, data[group], group_schema(group, data[group])):
            integer = any(f.name == key.split(".")[-1] and "int" in str(f.type) and "float" not in str(f.type)
                          for f in dataclasses.fields(group_schema(group, data[group])))
            bad_values = [math.nan, math.inf, -math.inf]
            if spec.range is not None:
                bad_values.append(outside(spec.range, integer))
            for bad in bad_values:
                if bad is None:
                    continue
                cases.append((base_name, key, _with_leaf(value, shape, bad, _n_default(spec, lengths))))
    return cases


def _set(data: dict, key: str, value) -> dict:
    data = copy.deepcopy(data)
    node = data
    parts = key.split(".")
    for part in parts[:-1]:
        node = node[part]
    node[parts[-1]] = value
    return data


def test_every_numeric_key_of_every_group_refuses_nan_inf_and_out_of_range(bases):
    """Generated from the schemas: each bad value is refused by validate with one line naming the key."""
    cases = bad_cases(bases)
    keys = {key for _, key, _ in cases}
    # Every group contributes, the nested rotation gains included.
    for expected in ("robot.coulomb_smoothing", "task.radius", "task.ke_nominal", "task.force_peak",
                     "task.center", "task.surface_offset", "controller.lam", "controller.d_gain",
                     "controller.rotation.k", "controller.x_universe", "uncertainty.sensor_noise",
                     "uncertainty.sensor_filter", "sim.dt", "sim.max_penetration"):
        assert expected in keys, expected
    refused = []
    for base_name, key, bad in cases:
        data = _set(bases[base_name], key, bad)
        with pytest.raises(ConfigError) as info:
            validate(data)
        message = str(info.value)
        assert "\n" not in message
        assert message.startswith(f"{key}="), (base_name, key, bad, message)
        assert "must be" in message
        refused.append(key)
    assert len(refused) == len(cases) > 400


def test_valid_bases_pass(bases):
    for _name, data in bases.items():
        validate(data)  # the generated cases start from valid configs


@pytest.mark.parametrize(("text", "inside", "outside_value"), [
    ("> 0", [1e-300, 5.0], [0.0, -1.0]),
    (">= 0", [0.0, 3.0], [-1e-12]),
    ("<= 0", [0.0, -2.0], [1e-9]),
    ("(0, 1)", [0.5], [0.0, 1.0]),
    ("[0, 1)", [0.0, 0.999], [1.0, -0.1]),
    ("(0, 1]", [1.0], [0.0]),
    ("[-1, 1]", [-1.0, 1.0], [1.01]),
])
def test_range_membership(text, inside, outside_value):
    rng = Range.parse(text)
    assert all(v in rng for v in inside)
    assert not any(v in rng for v in outside_value)
    assert math.nan not in rng


def _all_numeric_fields():
    """(schema, field name, spec, shape) of every numeric field of every registered schema."""
    from fsmc_lab.config.build import all_schemas

    seen = []
    for _, schema in all_schemas().values():
        for name, spec, shape in fields_of(schema):
            if shape == "num":
                seen.append((schema, name, spec, shape))
            elif isinstance(shape, type):
                seen += [(shape, n, s, sh) for n, s, sh in fields_of(shape) if sh == "num"]
    return seen


NUMERIC_FIELDS = _all_numeric_fields()


@settings(max_examples=300, deadline=None)
@given(field=st.sampled_from(NUMERIC_FIELDS), value=st.floats(allow_nan=True, allow_infinity=True))
def test_a_number_is_accepted_exactly_when_finite_and_in_its_declared_range(field, value):
    """Property over every numeric key of every schema: check() refuses a value iff it is NaN, ±inf or
    outside the declared range, and the refusal names the key."""
    from fsmc_lab.core.schema import check

    schema, name, spec, shape = field
    allowed = math.isfinite(value) and (spec.range is None or value in spec.range)
    problem = check(f"x.{name}", value, spec, shape=shape)
    assert (problem is None) == allowed, (schema.__name__, name, value, problem)
    if problem:
        assert problem.startswith(f"x.{name}=") and "must be" in problem


def test_message_names_key_value_range_and_unit():
    @dataclasses.dataclass
    class Demo:
        radius: float = param(0.05, "m", "> 0")

    (name, spec, shape), = fields_of(Demo)
    from fsmc_lab.core.schema import check

    assert check("task.radius", -1.0, spec, shape=shape) == "task.radius=-1: must be > 0 (m)"
    assert check("task.radius", math.nan, spec, shape=shape) == "task.radius=nan: must be finite and > 0 (m)"
    assert check("task.radius", 0.05, spec, shape=shape) is None
    assert schema_name(Demo) == "demo_schema"


# ------------------------------------------------------------------------------------ one source of defaults
def approx_equal(a, b) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(approx_equal(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(approx_equal(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(a, b, rel_tol=1e-6, abs_tol=1e-6)  # the YAML prints 6 decimals
    return a == b


def core_defaults(cls) -> dict:
    out = {}
    for f in dataclasses.fields(cls):
        if not f.init:
            continue
        if f.default is not dataclasses.MISSING:
            out[f.name] = f.default
        elif f.default_factory is not dataclasses.MISSING:
            out[f.name] = f.default_factory()
    return out


CONFIG_ONLY_TASK_KEYS = {"name", "robot", "dt", "control_period"}


@pytest.mark.parametrize("task", sorted(GROUP_SCHEMAS["task"]))
def test_task_schema_matches_the_core_task_key_by_key(task):
    schema, core = GROUP_SCHEMAS["task"][task], TASKS[task]
    schema_defaults = defaults(schema, skip=CONFIG_ONLY_TASK_KEYS)
    core_values = core_defaults(core)
    assert set(schema_defaults) == set(core_values), set(schema_defaults) ^ set(core_values)
    for key, value in schema_defaults.items():
        assert approx_equal(value, core_values[key]), (task, key, value, core_values[key])
    default_robot = next(f.default for f in dataclasses.fields(core) if f.name == "default_robot")
    assert defaults(schema, skip=())["robot"] == default_robot


def test_uncertainty_and_sim_and_robot_schemas_match_the_core():
    for key, value in defaults(UncertaintyConf).items():
        assert approx_equal(value, core_defaults(Uncertainty)[key]), key
    sim_core = core_defaults(SimConfig)
    for key, value in defaults(SimConf, skip=("dt", "control_period", "duration")).items():
        assert approx_equal(value, sim_core[key]), key
    robot_core = core_defaults(RobotSpec)
    assert defaults(FIXED_SCHEMAS["robot"])["coulomb_smoothing"] == robot_core["coulomb_smoothing"]


#: Where an option's YAML sets a value other than its schema's default, the core's own value for that option.
def expected_yaml_value(group: str, option: str, key: str, schema_value):
    if group == "uncertainty":
        return PRESETS[option].get(key, schema_value)
    if group == "robot":
        return getattr(ROBOTS[option], key)
    if group == "controller" and schema_value is None:
        laws = {"fsmc1": FSMC1_DEFAULT, "fsmc2": FSMC2_DEFAULT,
                "fsmc2_literal": {**FSMC2_DEFAULT, "table": FSMC2_TABLE_LITERAL}}
        return laws.get(option, {}).get(key)
    return schema_value


def yaml_options():
    for group in ("robot", "task", "controller", "uncertainty", "sim"):
        for option in options(group):
            if option != "task_default":
                yield group, option


@pytest.mark.parametrize(("group", "option"), list(yaml_options()), ids=[f"{g}={o}" for g, o in yaml_options()])
def test_yaml_agrees_with_schema_and_core_key_by_key(group, option):
    raw = OmegaConf.to_container(OmegaConf.load(CONF_DIR / group / f"{option}.yaml"), resolve=False)
    raw.pop("defaults", None)
    name = raw.get("name", option)
    schema = FIXED_SCHEMAS.get(group) or GROUP_SCHEMAS[group][name]
    schema_defaults = defaults(schema, skip=())
    checked = 0
    for key, value in raw.items():
        assert key in schema_defaults, f"{group}/{option}.yaml: {key} is not in {schema.__name__}"
        if isinstance(value, str) and value.startswith("${"):
            continue
        expected = expected_yaml_value(group, option, key, schema_defaults[key])
        if key == "name":
            expected = option
        if group == "robot" and isinstance(expected, tuple) and isinstance(value, list):
            expected = expected[:len(value)]  # per-joint values of the PUMA's six; the YAML lists the robot's
        if key == "table" and expected is not None and isinstance(expected[0][0], float):
            continue  # the core's numeric table is the YAML's labels resolved
        assert approx_equal(value, expected), f"{group}/{option}.yaml {key}: YAML {value!r}, expected {expected!r}"
        checked += 1
    assert checked >= 1


def test_core_defaults_are_the_schema_defaults():
    from fsmc_lab.core.controllers.afcf import AFCF_DEFAULTS, AfcfConf
    from fsmc_lab.core.controllers.afhc import AFHC_DEFAULTS, AfhcConf
    from fsmc_lab.core.controllers.baselines import HYBRID_PI_DEFAULTS, IMPEDANCE_DEFAULTS, HybridPiConf, ImpedanceConf
    from fsmc_lab.core.controllers.fsmhic import FSMHIC_DEFAULTS, FsmhicConf
    from fsmc_lab.core.controllers.sliding_mode import M99_GAINS, ROTATION_GAINS, SlidingModeConf

    for core, schema in ((AFHC_DEFAULTS, AfhcConf), (AFCF_DEFAULTS, AfcfConf), (FSMHIC_DEFAULTS, FsmhicConf),
                         (HYBRID_PI_DEFAULTS, HybridPiConf), (IMPEDANCE_DEFAULTS, ImpedanceConf)):
        assert core == defaults(schema), schema.__name__
    sliding = defaults(SlidingModeConf)
    assert M99_GAINS == {k: sliding[k] for k in ("lam", "phi", "k", "g")}
    assert ROTATION_GAINS == sliding["rotation"]


def test_every_schema_is_stored_under_the_name_its_yaml_lists(hydra_conf):
    for group, option in yaml_options():
        raw = yaml.safe_load((CONF_DIR / group / f"{option}.yaml").read_text())
        first = raw["defaults"][0]
        if f"{first}.yaml" in os.listdir(CONF_DIR / group):
            continue  # inherits another option (fsmc1 -> smc)
        schema = FIXED_SCHEMAS.get(group) or GROUP_SCHEMAS[group][raw["name"]]
        assert first == schema_name(schema), (group, option)
        assert OmegaConf.get_type(compose("config", overrides=[f"{group}={option}", "task=circle"])[group]) \
            in (schema, dict) or group == "task"


# ------------------------------------------------------------------------------------ the CLI's check
ISSUE_CASES = [
    # (overrides, key named) — the values issue 10 found accepted or failing at run time.
    (["task.radius=-1"], "task.radius"),
    (["task.ke_nominal=-100"], "task.ke_nominal"),
    (["task.ke_nominal=0"], "task.ke_nominal"),
    (["task.force_peak=-10"], "task.force_peak"),
    (["task.force_peak=nan"], "task.force_peak"),
    (["robot.coulomb_smoothing=nan"], "robot.coulomb_smoothing"),
    (["uncertainty.sensor_noise=nan"], "uncertainty.sensor_noise"),
    (["uncertainty.sensor_filter=inf"], "uncertainty.sensor_filter"),
    (["controller=fsmc2", "controller.d_gain=nan"], "controller.d_gain"),
    (["controller.lam=[50,nan,50]"], "controller.lam"),
    (["task=circle", "controller=afhc", "task.center=[nan,0.0,0.5]"], "task.center"),
    (["task=circle", "controller=afhc", "task.surface_offset=nan"], "task.surface_offset"),
]


@pytest.mark.parametrize(("overrides", "key"), ISSUE_CASES, ids=[" ".join(o) for o, _ in ISSUE_CASES])
def test_issue_cases_are_refused_before_anything_runs(overrides, key):
    with pytest.raises(UsageError) as info:
        check_run(overrides, False, progress=False)
    assert str(info.value).startswith(f"{key}=")
    assert "\n" not in str(info.value)


def test_a_bad_combination_in_a_big_sweep_is_refused():
    """160 jobs (above the old 64-job limit, where values were checked one at a time): the combination
    dt = 0.5 ms with a 0.75 ms control period is not a multiple and must be found."""
    with pytest.raises(UsageError, match="sim.control_period=0.00075: must be a multiple of sim.dt"):
        # sse_sample_period 1.5 ms: a multiple of both control periods (else that is refused first)
        check_run(["uncertainty.seed=range(0,40)", "sim.dt=0.00025,0.0005", "sim.control_period=0.0005,0.00075",
                   "sim.sse_sample_period=0.0015"], True, progress=False)


def test_a_bad_value_deep_in_a_big_sweep_is_refused():
    with pytest.raises(UsageError, match=r"task.radius=-0.01: must be >= 0 \(m\)"):
        check_run(["uncertainty.seed=range(0,300)", "task.radius=0.05,0.04,-0.01"], True, progress=False)


@pytest.mark.slow
@pytest.mark.parametrize("experiment", options("experiment"))
def test_every_experiment_sweep_validates(experiment):
    """Every job of every shipped experiment passes the declared ranges (they are the papers' values); an
    experiment with a sweeper that picks its jobs as it runs (the Optuna tuning studies) has its fixed part
    checked and counts no jobs in advance."""
    from fsmc_lab.experiment.launch import sweeper_override

    _, n = check_run([f"+experiment={experiment}"], True, progress=False)
    picks_own_jobs = not sweeper_override([f"+experiment={experiment}"])
    assert n == 0 if picks_own_jobs else n >= 1


@pytest.mark.slow
def test_ten_thousand_jobs_validate_in_seconds():
    start = time.perf_counter()
    _, n = check_run(["controller=smc,fsmc1", "uncertainty.seed=range(0,5000)"], True, progress=False)
    elapsed = time.perf_counter() - start
    assert n == 10_000
    assert elapsed < 30, f"{elapsed:.1f} s"  # ~4 s alone on this machine; generous for a shared one


def test_scalar_for_per_axis_key_is_broadcast():
    overrides, n = check_run(["controller.lam=40"], False, progress=False)
    assert overrides == ["controller.lam=[40,40,40]"] and n == 1
    overrides, _ = check_run(["task=tilted_plane", "controller=fsmhic", "controller.desired_damping=100"], False,
                             progress=False)
    assert overrides[-1] == "controller.desired_damping=[100,100,100,100,100,100]"
    overrides, n = check_run(["controller.phi=0.01,0.02"], True, progress=False)
    assert overrides == ["controller.phi=[0.01,0.01,0.01],[0.02,0.02,0.02]"] and n == 2
    overrides, _ = check_run(["task.center=[0.3,0.9]"], False, progress=False)  # not per axis: as given
    assert overrides == ["task.center=[0.3,0.9]"]


def test_broadcast_scalar_still_refuses_a_bad_value():
    with pytest.raises(UsageError, match=r"controller.lam=\[-1, -1, -1\]: every value must be > 0"):
        check_run(["controller.lam=-1"], False, progress=False)


def test_sweep_without_m_gets_a_hint():
    with pytest.raises(UsageError) as info:
        check_run(["controller=fsmc1,fsmc2"], False, progress=False)
    assert "add -m" in str(info.value) and "controller=fsmc1,fsmc2" in str(info.value)


def test_unknown_launcher_lists_the_launchers():
    with pytest.raises(UsageError) as info:
        check_run(["hydra/launcher=foo"], False, progress=False)
    assert "hydra/launcher=foo: unknown option; allowed: basic, joblib" in str(info.value)


def test_controller_on_a_task_it_does_not_fit_suggests_one_that_fits():
    with pytest.raises(UsageError) as info:
        check_run(["controller=afhc"], False, progress=False)
    message = str(info.value)
    assert "controller=afhc fits task=circle" in message and "+experiment=" in message
    assert "task=plane" not in message.split("fits", 1)[1]


@pytest.mark.parametrize("line", ["uncertainty.seed=5", "task.radius=-1", "task.radius=0.05", "sim.dt=1e-4",
                                  "sim.dt=5E-4", "task.ke=.5", "task.ke=10.", "task.ke=nan", "task.ke=inf",
                                  "task.ke=-inf", "record.x=true", "task.ke_nominal=null", "task.ke=+3",
                                  "uncertainty.seed=0", "a.b=false"])
def test_fast_override_parser_reads_as_hydra(line):
    from hydra.core.override_parser.overrides_parser import OverridesParser

    ours = _Parser()(line)
    theirs = OverridesParser.create().parse_overrides([line])[0]
    assert type(ours).__name__ == "_Simple"
    assert ours.key_or_group == theirs.key_or_group
    a, b = ours.value(), theirs.value()
    assert type(a) is type(b) and (a == b or (a != a and b != b)), (a, b)


# ------------------------------------------------------------------------------------ failed jobs
def test_sweep_with_failed_jobs_is_reported(tmp_path):
    from fsmc_lab.experiment.sweeps import LAST_SWEEP, SweepOutcome, failure_message

    for i, status in enumerate(["ok", "diverged", "failed", None]):
        job = tmp_path / str(i)
        job.mkdir()
        if status:
            (job / "metrics.json").write_text(json.dumps({"status": status}))
    SweepOutcome().on_multirun_end(OmegaConf.create({"hydra": {"sweep": {"dir": str(tmp_path)}}}))
    assert LAST_SWEEP["failed"] == ["2", "3"] and LAST_SWEEP["total"] == 4
    assert failure_message() == f"2 of 4 jobs failed (jobs 2, 3 in {tmp_path}; the reason is in each metrics.json)"
    (tmp_path / "2" / "metrics.json").write_text(json.dumps({"status": "diverged"}))
    (tmp_path / "3" / "metrics.json").write_text(json.dumps({"status": "ok"}))
    SweepOutcome().on_multirun_end(OmegaConf.create({"hydra": {"sweep": {"dir": str(tmp_path)}}}))
    assert failure_message() is None  # diverged is a result, not a failure


# ------------------------------------------------------------------------------------ the real CLI
BIN = Path(sys.executable).parent


def fsmc_lab(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    script = BIN / "fsmc-lab"
    command = [str(script)] if script.is_file() else [sys.executable, "-m", "fsmc_lab.cli"]
    env = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_SWEEP_JOBS")}
    return subprocess.run([*command, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=300,
                          stdin=subprocess.DEVNULL)


@pytest.mark.slow
def test_issue_cases_through_the_cli_exit_2_with_one_line_and_write_nothing(tmp_path):
    def one(i):
        overrides, key = ISSUE_CASES[i]
        where = tmp_path / f"case{i}"
        where.mkdir()
        proc = fsmc_lab("run", *overrides, "sim.duration=0.05", f"hydra.run.dir={where / 'run'}", cwd=where)
        return key, where, proc

    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(one, range(len(ISSUE_CASES))))
    for key, where, proc in results:
        assert proc.returncode == 2, (key, proc.stderr)
        assert "Traceback" not in proc.stderr + proc.stdout
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"error: {key}="), proc.stderr
        assert list(where.iterdir()) == [], "a run directory was written"


@pytest.mark.slow
def test_broadcast_scalar_shows_in_the_saved_config(tmp_path):
    run_dir = tmp_path / "run"
    proc = fsmc_lab("run", "controller.lam=40", "sim.duration=0.02", "record=false", f"hydra.run.dir={run_dir}",
                    cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    saved = OmegaConf.load(run_dir / ".hydra" / "config.yaml")
    assert list(saved.controller.lam) == [40.0, 40.0, 40.0]
    assert list(OmegaConf.load(run_dir / ".hydra" / "overrides.yaml")) == ["controller.lam=[40,40,40]",
                                                                           "sim.duration=0.02", "record=false"]
    np.testing.assert_array_equal(json.loads((run_dir / "run.json").read_text())["config"]["controller"]["lam"],
                                  [40.0, 40.0, 40.0])
