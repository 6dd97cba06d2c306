"""Contact tasks (SPEC §4): surface, desired signals, initial state and defaults."""

from fsmc_lab.tasks.base import Reference
from fsmc_lab.tasks.plane import PlaneTask

TASKS = {"plane": PlaneTask}


def make_task(name: str, **params):
    """Build a registered task from its parameters."""
    if name not in TASKS:
        raise ValueError(f"unknown task {name!r}; allowed: {', '.join(TASKS)}")
    return TASKS[name](**params)


__all__ = ["TASKS", "PlaneTask", "Reference", "make_task"]
