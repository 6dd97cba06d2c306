"""Gain tuning: the objective a tuning sweep minimizes, evaluated over a set of uncertainty draws.

A tuning experiment (``experiments/tune_*.yaml``) selects Hydra's Optuna sweeper
(``override /hydra/sweeper: optuna``, the optional extra ``[tune]``), names the controller keys to search in
``hydra.sweeper.params`` and sets ``objective`` (:class:`ObjectiveConf`). Each trial is one Hydra job: the
job simulates the trial's gains on every draw of ``objective.draws`` (``uncertainty.seed`` values that the
evaluation never uses), and the ``@hydra.main`` function returns :func:`objective_value` of their metrics
to the sweeper. The best gains are then committed as a named gain set,
``conf/gains/tuned/CONTROLLER_TASK.yaml`` (selected with ``gain_set=tuned``), with the study's
sampler seed, objective, trial count and best value recorded in it.

The objective of one draw is a weighted sum of run metrics (names of ``metrics.json``, e.g.
``force_error_rms`` in N, ``time_out_of_contact`` in s, ``saturated_fraction``, ``torque_hf_rms`` in N m),
each weight in the objective's unit (N) per unit of its metric; a run that diverges or fails scores
``objective.failed``. The study value is the mean over the draws.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

from fsmc_lab.config.objective import ObjectiveConf, check_objective  # noqa: F401 - part of this module's API

__all__ = ["OBJECTIVE_FILE", "ObjectiveConf", "check_objective", "draw_value", "objective_value", "run_objective"]

#: What a tuning job writes beside metrics.json: the value, and the terms of every draw.
OBJECTIVE_FILE = "objective.json"


def draw_value(metrics: dict, objective: dict) -> float:
    """The objective of one run from its metrics (``objective.failed`` for a run that is not ok)."""
    if metrics.get("status", "ok") != "ok":
        return float(objective["failed"])
    total = 0.0
    for name, weight in objective["terms"].items():
        value = metrics.get(name)
        if not isinstance(value, (int, float)) or not math.isfinite(value):
            return float(objective["failed"])
        total += weight * value
    return total


def objective_value(per_draw_metrics: list[dict], objective: dict) -> float:
    """Mean of :func:`draw_value` over the draws."""
    values = [draw_value(m, objective) for m in per_draw_metrics]
    return sum(values) / len(values)


def run_objective(data: dict, run_dir: Path) -> float:
    """Simulate the job's config on every tuning draw; write metrics.json and objective.json; the value.

    data : dict
        The job's config as plain containers (:func:`fsmc_lab.config.build.plain`), with an ``objective`` node.
    """
    from fsmc_lab.config.build import build
    from fsmc_lab.core.sim import SimConfig, simulate_batch
    from fsmc_lab.store.runs import METRICS_FILE, write_json_atomic

    objective = data["objective"]

    def experiments():
        for seed in objective["draws"]:
            job = copy.deepcopy(data)
            job["uncertainty"]["seed"] = int(seed)
            experiment = build(job)
            yield experiment.robot, experiment.task, experiment.controller, experiment.uncertainty

    results = simulate_batch(experiments(), SimConfig(**data["sim"]), keep_timeseries=lambda i: False)
    draws = []
    for seed, result in zip(objective["draws"], results, strict=True):  # the draws as one batch, each as alone
        metrics = {**result.metrics, "status": result.status, "reason": result.reason}
        draws.append({"seed": int(seed), "value": draw_value(metrics, objective),
                      **{name: metrics.get(name) for name in objective["terms"]},
                      "status": result.status})
    value = sum(d["value"] for d in draws) / len(draws)  # = objective_value of the draws' metrics
    write_json_atomic(Path(run_dir) / OBJECTIVE_FILE, {"objective": value, "draws": draws,
                                                      "terms": dict(objective["terms"])})
    summary = {name: _mean([d[name] for d in draws]) for name in objective["terms"]}
    statuses = {d["status"] for d in draws}
    write_json_atomic(Path(run_dir) / METRICS_FILE, {
        "objective": value, **summary, "tuning_draws": [d["seed"] for d in draws],
        "status": "ok" if statuses == {"ok"} else "diverged", "reason": None, "diverged_at": None})
    return value


def _mean(values) -> float | None:
    numbers = [v for v in values if isinstance(v, (int, float)) and math.isfinite(v)]
    return sum(numbers) / len(numbers) if len(numbers) == len(values) and numbers else None


def study_record(sweep_dir: Path) -> dict:
    """What a finished Optuna study chose, from its sweep directory: the best parameters and value
    (``optimization_results.yaml``) and the study's settings (the first trial's ``.hydra/``)."""
    import yaml

    sweep_dir = Path(sweep_dir)
    results = yaml.safe_load((sweep_dir / "optimization_results.yaml").read_text(encoding="utf-8"))
    trials = sorted((p for p in sweep_dir.iterdir() if p.name.isdigit()), key=lambda p: int(p.name))
    config = yaml.safe_load((trials[0] / ".hydra" / "config.yaml").read_text(encoding="utf-8"))
    hydra = yaml.safe_load((trials[0] / ".hydra" / "hydra.yaml").read_text(encoding="utf-8"))["hydra"]
    sweeper = hydra["sweeper"]
    return {"best_params": dict(results["best_params"]), "best_objective": float(results["best_value"]),
            "config": config, "sampler": sweeper["sampler"]["_target_"].rsplit(".", 1)[-1],
            "seed": sweeper["sampler"].get("seed"), "trials": int(sweeper["n_trials"]),
            "trials_run": len(trials), "search": dict(sweeper["params"])}


def gain_set_text(sweep_dir: Path) -> str:
    """The YAML of the gain set ``conf/gains/tuned/CONTROLLER_TASK.yaml`` a finished study chose.

    A parameter that names a list element (``controller.stiffness.0``) gives the whole list, the other
    elements as the controller's file has them. The study's sampler, seed, trial count, objective, draws,
    horizon and best value are recorded under ``gains``.
    """
    import yaml

    record = study_record(sweep_dir)
    config = record["config"]
    controller = {}
    for key, value in record["best_params"].items():
        path = key.split(".")[1:]
        if len(path) == 2 and path[1].isdigit():
            values = list(controller.get(path[0], config["controller"][path[0]]))
            values[int(path[1])] = float(value)
            controller[path[0]] = values
        else:
            controller[path[0]] = float(value)
    objective = config["objective"]
    gains = {"controller": config["controller"]["name"], "task": config["task"]["name"],
             "experiment": config["experiment"], "sampler": record["sampler"], "sampler_seed": record["seed"],
             "trials": record["trials"], "search": record["search"],
             "objective": {"terms": objective["terms"], "mean_over_draws": objective["draws"],
                           "failed": objective["failed"]},
             "horizon_s": _number(config["sim"]["duration"], config),
             "best_objective": round(record["best_objective"], 6)}
    head = (f"# @package _global_\n# {gains['controller']} gains tuned on the {gains['task']} task by "
            f"+experiment={gains['experiment']} ({gains['sampler']}, seed {gains['sampler_seed']}, "
            f"{gains['trials']} trials):\n# written by fsmc_lab.experiment.tuning.gain_set_text from the study's sweep "
            "directory; select with gain_set=tuned.\n")
    body = yaml.safe_dump({"controller": {k: _rounded(v) for k, v in controller.items()}, "gains": gains},
                          sort_keys=False, default_flow_style=None, width=110)
    return head + body


def _number(value, config: dict):
    """A saved config value, following a ``${task.x}`` interpolation as Hydra saved it."""
    if isinstance(value, str) and value.startswith("${") and value.endswith("}"):
        node = config
        for part in value[2:-1].split("."):
            node = node[part]
        return node
    return value


def _rounded(value):
    """Gains to 6 significant figures (the study's own values are in its optimization_results.yaml)."""
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    return float(f"{value:.6g}")


if __name__ == "__main__":  # python -m fsmc_lab.experiment.tuning SWEEP_DIR > conf/gains/tuned/CONTROLLER_TASK.yaml
    import sys

    sys.stdout.write(gain_set_text(Path(sys.argv[1])))
