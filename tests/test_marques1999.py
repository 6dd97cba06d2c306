"""M99 reproduction: the published ordering SMC > FSMC1 > FSMC2 of the force SSE (plane task, 30 % mass
and inertia error), FSMC1/SMC near the published 0.81, and FSMC2/SMC falling with the d gain G_d."""

from __future__ import annotations

import pytest

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty

PUBLISHED = {"smc": 143.8, "fsmc1": 116.5, "fsmc2": 61.32}


def force_sse(controller: str, seed: int = 0, sim: SimConfig | None = None, **params) -> dict:
    robot = load_robot("puma560_3link")
    task = make_task("plane")
    uncertainty = make_uncertainty("mass30", seed=seed)
    ctrl = make_controller(controller, robot, uncertainty, task=task, **params)
    result = simulate(robot, task, ctrl, uncertainty, sim or SimConfig())
    assert result.status == "ok"
    assert result.metrics["time_out_of_contact"] == 0.0
    return result.metrics


@pytest.fixture(scope="module")
def defaults() -> dict:
    return {name: force_sse(name) for name in PUBLISHED}


def test_published_ordering_smc_fsmc1_fsmc2_on_defaults(defaults):
    sse = {name: m["force_sse"] for name, m in defaults.items()}
    print("force SSE (ours vs M99):", {n: (round(v, 2), PUBLISHED[n]) for n, v in sse.items()})
    assert sse["smc"] > sse["fsmc1"] > sse["fsmc2"]
    assert sse["smc"] > 0 and defaults["smc"]["force_sse_samples"] == 3001


def test_fsmc1_over_smc_is_near_the_published_081(defaults):
    ratio = defaults["fsmc1"]["force_sse"] / defaults["smc"]["force_sse"]
    # 0.81 = 0.9²: F1's slope at the origin is 1/0.9 (docs/controllers.md#fsmc1); the error is quasi-static.
    assert ratio == pytest.approx(0.81, abs=0.03)


def test_only_the_literal_fsmc2_table_moves_the_torque_more_than_smc(defaults):
    # The paper's "chattering free" claim fails for the literal reconstruction of Table 2: its rows M and P
    # put K_d T at 2.76 / 3.87, past the zero-order-hold limit (docs/sampling.md); the default table does not.
    literal = force_sse("fsmc2_literal")
    assert literal["chattering_index"] > 5 * defaults["smc"]["chattering_index"]
    assert literal["torque_period2_share"] > 0.5
    assert defaults["fsmc2"]["chattering_index"] < 2 * defaults["smc"]["chattering_index"]
    assert defaults["fsmc2"]["torque_period2_share"] < 0.1


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_published_ordering_holds_across_perturbation_draws(seed):
    sse = {name: force_sse(name, seed=seed)["force_sse"] for name in PUBLISHED}
    assert sse["smc"] > sse["fsmc1"] > sse["fsmc2"]


def test_fsmc2_ratio_falls_with_the_d_gain_and_the_literal_table_reaches_the_published_043_near_gd_2(defaults):
    smc = defaults["smc"]["force_sse"]
    ratios = [force_sse("fsmc2", d_gain=gd)["force_sse"] / smc for gd in (1.0, 2.0, 3.0)]
    assert ratios[0] > ratios[1] > ratios[2]
    # the default table's gentler rows M and P: 0.53 at G_d = 2; the literal (steeper, chattering) one: 0.43
    assert ratios[1] == pytest.approx(0.53, abs=0.04)
    assert force_sse("fsmc2_literal", d_gain=2.0)["force_sse"] / smc == pytest.approx(0.43, abs=0.06)


def test_zoh_at_1khz_breaks_the_ordering_and_per_stage_restores_it():
    # docs/sampling.md: K_d T ≈ 2.2 (smc) and 7.7 (literal fsmc2 table) at 1 kHz, past the ZOH limit of 2;
    # the default table (3.3) chatters too but keeps a lower SSE than smc.
    zoh = SimConfig(dt=0.5e-3, control_period=1e-3)
    sse = {name: force_sse(name, sim=zoh)["force_sse"] for name in ("smc", "fsmc2_literal")}
    assert sse["fsmc2_literal"] > sse["smc"]
    per_stage = SimConfig(dt=1e-3, control_period=1e-3, control_mode="per_stage")
    sse = {name: force_sse(name, sim=per_stage)["force_sse"] for name in ("smc", "fsmc2")}
    assert sse["smc"] > sse["fsmc2"]
