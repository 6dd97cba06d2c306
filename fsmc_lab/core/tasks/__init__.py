"""Contact tasks (docs/tasks.md): surface, desired signals, initial state and defaults."""

from fsmc_lab.core.tasks.base import Reference, TaskConf
from fsmc_lab.core.tasks.circle import CircleTask, CircleTaskConf
from fsmc_lab.core.tasks.ellipse import EllipseTask, EllipseTaskConf
from fsmc_lab.core.tasks.plane import PlaneTask, PlaneTaskConf
from fsmc_lab.core.tasks.tilted_plane import TiltedPlaneTask, TiltedPlaneTaskConf

TASKS = {"plane": PlaneTask, "circle": CircleTask}
TASKS["tilted_plane"] = TiltedPlaneTask
TASKS["ellipse"] = EllipseTask

#: Task name → its config schema, declared next to the task (stored in Hydra's ConfigStore by fsmc_lab.config.build).
SCHEMAS = {"plane": PlaneTaskConf, "circle": CircleTaskConf, "tilted_plane": TiltedPlaneTaskConf,
           "ellipse": EllipseTaskConf}


def make_task(name: str, **params):
    """Build a registered task from its parameters."""
    if name not in TASKS:
        raise ValueError(f"unknown task {name!r}; allowed: {', '.join(TASKS)}")
    return TASKS[name](**params)


__all__ = ["SCHEMAS", "TASKS", "TaskConf", "CircleTask", "EllipseTask", "PlaneTask", "Reference", "make_task"]
