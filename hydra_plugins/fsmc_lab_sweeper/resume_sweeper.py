"""Hydra sweeper plugin that launches a given list of jobs under their original job numbers.

Used by ``fsmc-lab resume``: the job list (index, overrides) comes as JSON in the environment variable
``FSMC_LAB_RESUME_JOBS``; each job is launched with ``hydra.sweep.subdir`` set to its original number, so
it lands in its old directory, through the sweep's own launcher.
"""


import json
import os
from dataclasses import dataclass
from typing import Any, List, Optional

from hydra.core.config_store import ConfigStore
from hydra.core.plugins import Plugins
from hydra.plugins.sweeper import Sweeper
from omegaconf import DictConfig


@dataclass
class ResumeSweeperConf:
    _target_: str = "hydra_plugins.fsmc_lab_sweeper.resume_sweeper.ResumeSweeper"
    max_batch_size: Optional[int] = None
    params: Optional[dict] = None


ConfigStore.instance().store(group="hydra/sweeper", name="fsmc_resume", node=ResumeSweeperConf,
                             provider="fsmc-lab")


class ResumeSweeper(Sweeper):
    def __init__(self, max_batch_size: Optional[int] = None, params: Optional[dict] = None) -> None:
        self.max_batch_size = max_batch_size
        self.config: Optional[DictConfig] = None
        self.launcher = None

    def setup(self, *, hydra_context, task_function, config: DictConfig) -> None:
        self.config = config
        self.launcher = Plugins.instance().instantiate_launcher(
            hydra_context=hydra_context, task_function=task_function, config=config)

    def sweep(self, arguments: List[str]) -> Any:
        jobs = json.loads(os.environ["FSMC_LAB_RESUME_JOBS"])
        batch = [[*overrides, f"hydra.sweep.subdir={index}"] for index, overrides in jobs]
        results = self.launcher.launch(batch, initial_job_idx=0)
        for result in results:
            _ = result.return_value
        return [results]
