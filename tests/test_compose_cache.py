"""The memoized composition (fsmc_lab/experiment/compose_cache.py) against Hydra's own, and the joblib launch that shares
its jobs' arguments (fsmc_lab/experiment/sweeps.py): the same configs, the same refusals, the same sweep results."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hydra._internal.config_loader_impl import ConfigLoaderImpl
from hydra._internal.hydra import Hydra
from hydra._internal.utils import create_automatic_config_search_path
from hydra.core.global_hydra import GlobalHydra
from hydra.types import RunMode
from omegaconf import OmegaConf

from fsmc_lab.config.build import register_schemas
from fsmc_lab.experiment import compose_cache
from fsmc_lab.experiment.validation import CONF_DIR

BASE = ["record=false", "hydra.run.dir=/tmp/fsmc-compose-test", "hydra.sweep.dir=/tmp/fsmc-compose-test-m"]

#: Override lists composed one after the other by one loader: hits (same groups, other values) and misses.
CASES = [
    [],
    ["uncertainty.seed=3"],
    ["uncertainty.seed=4", "controller.lam=[10,20,30]"],
    ["controller=fsmc2", "uncertainty.seed=1"],
    ["controller=fsmc2", "uncertainty.seed=2", "controller.d_gain=0.7", "tags=[a,b]"],
    ["task=ellipse", "controller=fsmc2", "sim.duration=0.5"],
    ["+experiment=jafari", "controller=fsmhic", "uncertainty.seed=5"],
    ["+experiment=jafari", "controller=fsmhic", "uncertainty.seed=6", "hydra.job.chdir=false"],
    ["uncertainty=stiffness", "uncertainty.ke_scale=2.0", "~tags"],
    ["uncertainty.seed=7", "+hydra.job.env_set={FSMC_TEST: x}"],
    ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "uncertainty.seed=8"],
    ["hydra/launcher=joblib", "hydra.launcher.n_jobs=1", "uncertainty.seed=9", "hydra.mode=MULTIRUN"],
    ["uncertainty.seed=10", f"hydra.searchpath=[file://{CONF_DIR / 'experiment'}]"],
    ["uncertainty.seed=11", "hydra.searchpath=[]"],
]

REFUSED = [["controller.not_a_key=1"], ["controller=not_a_controller"], ["uncertainty.seed=[1"]]


def compose(hydra: Hydra, overrides: list[str], mode: RunMode = RunMode.RUN):
    return hydra.compose_config("config", [*BASE, *overrides], run_mode=mode, with_log_configuration=False)


@pytest.fixture
def hydra():
    register_schemas()
    instance = Hydra.create_main_hydra2(task_name="test", config_search_path=create_automatic_config_search_path(
        None, None, str(CONF_DIR)))
    yield instance
    GlobalHydra.instance().clear()


def composed_text(cfg) -> str:
    flags = f"struct={OmegaConf.is_struct(cfg)} hydra_readonly={OmegaConf.is_readonly(cfg.hydra)}"
    return OmegaConf.to_yaml(cfg) + flags


def both(hydra: Hydra, cases, mode=RunMode.RUN) -> tuple[list, list]:
    compose_cache.uninstall()
    try:
        hydras_own = [composed_text(compose(hydra, case, mode)) for case in cases]
        compose_cache.install()
        memoized = [composed_text(compose(hydra, case, mode)) for case in cases]
    finally:
        compose_cache.uninstall()
    return hydras_own, memoized


def test_memoized_compositions_equal_hydras_own_on_every_kind_of_override(hydra):
    hydras_own, memoized = both(hydra, CASES)
    for case, expected, got in zip(CASES, hydras_own, memoized, strict=True):
        assert got == expected, case
    # The cache did its job: one structure per distinct set of group choices (and hydra.searchpath), each kept
    # for RUN and for MULTIRUN.
    assert len(compose_cache._CACHE) == 2 * 8  # noqa: SLF001
    assert "seed: 4" in memoized[2] and "- 10" in memoized[2] and "d_gain: 0.7" in memoized[4]


def test_a_repeated_structure_is_composed_once_and_each_job_gets_its_own_copy(hydra):
    compose_cache.install()
    try:
        first = compose(hydra, ["uncertainty.seed=1"])
        first.uncertainty.seed = 99  # a job that changes its config does not change the next one's
        second = compose(hydra, ["uncertainty.seed=2"])
    finally:
        compose_cache.uninstall()
    assert second.uncertainty.seed == 2 and list(second.hydra.overrides.task)[-1] == "uncertainty.seed=2"
    assert "uncertainty.seed=1" not in list(second.hydra.overrides.task)


def test_multirun_compositions_with_sweeps_equal_hydras_own(hydra):
    cases = [["uncertainty.seed=1,2", "controller=smc,fsmc2"], ["uncertainty.seed=range(0,3)"],
             ["+experiment=marques1999"]]
    hydras_own, memoized = both(hydra, cases, RunMode.MULTIRUN)
    assert memoized == hydras_own


def test_a_run_mode_structure_serves_the_multirun_composition_and_another_hydra_instance(hydra):
    compose_cache.uninstall()
    expected = composed_text(compose(hydra, ["+experiment=jafari", "uncertainty.seed=2"], RunMode.MULTIRUN))
    compose_cache.install()
    try:
        compose(hydra, ["+experiment=jafari", "uncertainty.seed=1"])  # RUN mode, as the validation composes
        entries = len(compose_cache._CACHE)  # noqa: SLF001
        GlobalHydra.instance().clear()
        other = Hydra.create_main_hydra2(task_name="test", config_search_path=create_automatic_config_search_path(
            None, None, str(CONF_DIR)))  # as `_run_hydra` creates its own
        got = composed_text(compose(other, ["+experiment=jafari", "uncertainty.seed=2"], RunMode.MULTIRUN))
        assert len(compose_cache._CACHE) == entries  # noqa: SLF001 — a hit
        compose_cache.install()  # a new command: the cache starts empty
        assert not compose_cache._CACHE  # noqa: SLF001
    finally:
        compose_cache.uninstall()
    assert got == expected


def test_a_choice_the_defaults_already_made_reuses_the_structure_composed_without_it(hydra, monkeypatch):
    """+experiment=marques1999 picks controller smc: with controller=smc added the merged config is the same,
    so it is not composed again; controller=fsmc2 is. Each equals Hydra's own composition."""
    merges = []
    merge = ConfigLoaderImpl._compose_config_from_defaults_list  # noqa: SLF001

    def counted(self, *args, **kwargs):
        merges.append(1)
        return merge(self, *args, **kwargs)

    cases = [["+experiment=marques1999"], ["+experiment=marques1999", "controller=smc", "uncertainty.seed=2"],
             ["controller=smc", "+experiment=marques1999", "task=plane"],
             ["+experiment=marques1999", "controller=fsmc2"],
             ["+experiment=marques1999", "controller=fsmc2", "task=plane"]]
    compose_cache.uninstall()
    hydras_own = [composed_text(compose(hydra, case)) for case in cases]
    monkeypatch.setattr(ConfigLoaderImpl, "_compose_config_from_defaults_list", counted)
    compose_cache.install()
    try:
        memoized = [composed_text(compose(hydra, case)) for case in cases]
    finally:
        compose_cache.uninstall()
    assert memoized == hydras_own
    assert "controller=smc" in memoized[1] and "name: fsmc2" in memoized[3]
    assert len(merges) == 2  # marques1999 alone, and with fsmc2: the others are the same defaults tree


@pytest.mark.parametrize("bad", REFUSED)
def test_a_refused_override_is_refused_the_same_way(hydra, bad):
    def refusal() -> str:
        with pytest.raises(Exception) as err:
            compose(hydra, bad)
        return f"{type(err.value).__name__}: {err.value}"

    compose_cache.uninstall()
    expected = refusal()
    compose_cache.install()
    try:
        compose(hydra, [])  # a cached structure first: the refusal must not come from a stale copy
        got = refusal()
    finally:
        compose_cache.uninstall()
    assert got == expected
    assert ConfigLoaderImpl._load_configuration_impl is not compose_cache.load_configuration_impl  # noqa: SLF001


def _job_files(sweep: Path) -> dict:
    out = {}
    for job in sorted((p for p in sweep.iterdir() if p.name.isdigit()), key=lambda p: int(p.name)):
        metrics = json.loads((job / "metrics.json").read_text())
        for wall in ("wall_time_s", "real_time_factor", "steps_per_second"):
            metrics.pop(wall, None)
        out[job.name] = (metrics, (job / ".hydra" / "config.yaml").read_text(),
                         (job / ".hydra" / "overrides.yaml").read_text(), (job / "timeseries.parquet").read_bytes())
    return out


@pytest.mark.slow
@pytest.mark.parametrize("workers", ["fork", "spawn"])
def test_a_joblib_sweep_on_two_workers_equals_the_same_sweep_in_the_main_process(tmp_path, workers):
    env = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_SWEEP_JOBS")}
    sweep = ["run", "-m", "controller=smc,fsmc2", "uncertainty.seed=0,1,2", "sim.duration=0.05", "record=false"]
    for name, launcher in (("two", ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"]), ("main", [])):
        done = subprocess.run([sys.executable, "-m", "fsmc_lab.cli", *sweep, *launcher,
                               f"hydra.sweep.dir={tmp_path / name}"], env={**env, "FSMC_LAB_WORKERS": workers},
                              cwd=tmp_path, capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)
        assert done.returncode == 0, done.stderr[-2000:]
    two, main = _job_files(tmp_path / "two"), _job_files(tmp_path / "main")
    assert list(two) == [str(i) for i in range(6)] and two == main
    assert {m["status"] for m, *_ in two.values()} == {"ok"}
