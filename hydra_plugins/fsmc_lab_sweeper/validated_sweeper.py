"""Hydra's basic sweeper without its serial re-composition of every job.

BasicSweeper composes each job in the main process before launching ("validate_batch_is_legal"),
about 0.1 s per job and serial, which caps the parallel efficiency of large sweeps. ``fsmc-lab run``
has already composed and validated every job (``fsmc_lab.experiment.validation.check_run``) before Hydra starts, so this
sweeper skips that second pass. Job order and numbering are BasicSweeper's own.
"""

from dataclasses import dataclass
from typing import Dict, Optional, Sequence

from hydra.core.config_store import ConfigStore

from fsmc_lab.experiment.hydra_private import BasicSweeper


@dataclass
class ValidatedSweeperConf:
    _target_: str = "hydra_plugins.fsmc_lab_sweeper.validated_sweeper.ValidatedSweeper"
    max_batch_size: Optional[int] = None
    params: Optional[Dict[str, str]] = None


ConfigStore.instance().store(group="hydra/sweeper", name="fsmc_validated", node=ValidatedSweeperConf,
                             provider="fsmc-lab")


class ValidatedSweeper(BasicSweeper):
    def validate_batch_is_legal(self, batch: Sequence[Sequence[str]]) -> None:
        """Already done by ``fsmc-lab run`` for every job, before Hydra started."""
