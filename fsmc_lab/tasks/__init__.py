"""Contact tasks (SPEC §4): surface, desired signals, initial state and defaults."""

from fsmc_lab.tasks.base import Reference
from fsmc_lab.tasks.circle import CircleTask
from fsmc_lab.tasks.ellipse import EllipseTask
from fsmc_lab.tasks.plane import PlaneTask
from fsmc_lab.tasks.tilted_plane import TiltedPlaneTask

TASKS = {"plane": PlaneTask, "circle": CircleTask}
TASKS["tilted_plane"] = TiltedPlaneTask
TASKS["ellipse"] = EllipseTask


def make_task(name: str, **params):
    """Build a registered task from its parameters."""
    if name not in TASKS:
        raise ValueError(f"unknown task {name!r}; allowed: {', '.join(TASKS)}")
    return TASKS[name](**params)


__all__ = ["TASKS", "CircleTask", "EllipseTask", "PlaneTask", "Reference", "make_task"]
