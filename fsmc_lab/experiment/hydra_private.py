"""Every private API of Hydra and of its joblib launcher that fsmc-lab uses, in one place, loaded on first use.

Hydra's public API (``hydra.main``, ``compose``, callbacks, plugins) cannot

- compose a run's config once and launch that same config (``Hydra.run`` composes it twice more): the single
  run (:class:`fsmc_lab.experiment.launch.SingleRun`) uses ``Hydra``, the search path helpers, ``Callbacks`` and
  ``run_and_report``, as ``hydra._internal.utils._run_hydra`` does;
- keep a composition per structure and each config file loaded once (:mod:`fsmc_lab.experiment.compose_cache`):
  ``ConfigLoaderImpl``, ``CachingConfigRepository``, ``create_defaults_list``, ``get_overrides_dirname``;
- sweep without composing each job once more (the validated sweeper): ``BasicSweeper`` is not public;
- send a launch's shared job arguments once, or run its jobs on forked workers (:mod:`~fsmc_lab.experiment.sweeps`,
  :mod:`~fsmc_lab.experiment.workers`): the joblib launcher's ``_core`` module.

They were written against the versions below, which ``pyproject.toml`` pins; ``tests/test_hydra_private.py``
fails with :func:`version_problem`'s message when an installed version leaves its range, so that each use is
checked again before the pin moves.
"""

from __future__ import annotations

import importlib
import re

#: distribution → (lowest version, first version excluded) the private uses were written for.
PINNED = {"hydra-core": ("1.3.2", "1.4"), "hydra-joblib-launcher": ("1.2", "1.3")}

#: name here → (module, attribute); attribute None: the module itself.
_PRIVATE = {
    "Hydra": ("hydra._internal.hydra", "Hydra"),
    "create_automatic_config_search_path": ("hydra._internal.utils", "create_automatic_config_search_path"),
    "detect_calling_file_or_module_from_task_function": ("hydra._internal.utils",
                                                         "detect_calling_file_or_module_from_task_function"),
    "detect_task_name": ("hydra._internal.utils", "detect_task_name"),
    "run_and_report": ("hydra._internal.utils", "run_and_report"),
    "Callbacks": ("hydra._internal.callbacks", "Callbacks"),
    "ConfigLoaderImpl": ("hydra._internal.config_loader_impl", "ConfigLoaderImpl"),
    "CachingConfigRepository": ("hydra._internal.config_repository", "CachingConfigRepository"),
    "get_overrides_dirname": ("hydra._internal.config_loader_impl", "get_overrides_dirname"),
    "create_defaults_list": ("hydra._internal.defaults_list", "create_defaults_list"),
    "BasicSweeper": ("hydra._internal.core_plugins.basic_sweeper", "BasicSweeper"),
    "joblib_launcher_core": ("hydra_plugins.hydra_joblib_launcher._core", None),
}

__all__ = ["PINNED", "version_problem", *_PRIVATE]


def __getattr__(name: str):
    try:
        module, attribute = _PRIVATE[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    loaded = importlib.import_module(module)
    value = loaded if attribute is None else getattr(loaded, attribute)
    globals()[name] = value  # later lookups skip __getattr__
    return value


def _release(text: str) -> tuple[int, ...]:
    """The release numbers of a version: 1.4.0rc1 → (1, 4, 0), the release it is measured against."""
    parts = []
    for part in text.split("."):
        digits = re.match(r"\d*", part).group()
        if not digits:
            break
        parts.append(int(digits))
        if digits != part:
            break
    return tuple(parts)


def version_problem() -> str | None:
    """One line naming every installed distribution outside its pinned range, or None."""
    from importlib.metadata import PackageNotFoundError, version

    problems = []
    for distribution, (low, high) in PINNED.items():
        try:
            installed = version(distribution)
        except PackageNotFoundError:
            problems.append(f"{distribution} is not installed")
            continue
        if not _release(low) <= _release(installed) < _release(high):
            problems.append(f"{distribution} {installed} is outside >={low},<{high}")
    if not problems:
        return None
    return ("; ".join(problems) + ": fsmc_lab/experiment/hydra_private.py uses private APIs written for that range; "
            "check each use before moving the pin in pyproject.toml")
