"""Hydra's composition memoized on the config-group choices: a sweep that changes values composes each structure once.

Hydra composes a config in two parts (``ConfigLoaderImpl._load_configuration_impl``, hydra-core 1.3): the
*defaults tree* and the merge of the files it names, which depend only on the config name, the run mode and the
overrides that choose config groups (``controller=fsmc2``, ``+experiment=jafari``, ``hydra/launcher=joblib``);
then the value overrides (``uncertainty.seed=3``) applied to the merged config with ``OmegaConf.update``, and
the hydra node's bookkeeping (the override lists, ``runtime.choices``, ``job.override_dirname``). The first part
is ≈ 0.1 s; the second is milliseconds. A sweep's jobs differ mostly in values, and each job is composed again
in the process that runs it (the launcher's ``load_sweep_config``), so the first part is kept here, keyed by
everything it depends on, and each composition takes a deep copy of it and does the second part as Hydra
does. :func:`install` replaces the method with :func:`load_configuration_impl`, the same steps in the same order
(``tests/test_compose_cache.py`` compares the two on group, value, list, dict, addition, deletion, hydra and
sweep overrides, and on refusals). hydra-core is pinned below 1.4 for this internal.

The key holds the config sources (so the validation's Hydra instance and the launch's share it) and the run
mode; a RUN-mode structure also serves MULTIRUN, whose only difference is to skip a ``???`` group default,
which a RUN composition cannot have had. :func:`install` empties the cache: at the start of each ``fsmc-lab
run -m`` and, in a launcher's worker, of each launch (the shared arguments are unpickled once per launch,
:func:`fsmc_lab.experiment.sweeps.share_job_arguments`). Within one, the config files are read once per structure, as the
code the workers imported is not read again either.
"""

from __future__ import annotations

import copy
import os
from collections import OrderedDict

#: Entries kept (a RUN-mode structure takes two; a sweep has a few; a memory bound, not a tuning knob).
MAX_STRUCTURES = 32

_CACHE: OrderedDict = OrderedDict()


def _is_config_override(override, repo) -> bool:
    """Hydra's split (``defaults_list.Overrides``): a value for a key, not a config-group choice."""
    return not override.is_sweep_override() and (isinstance(override.value(), dict)
                                                 or not repo.group_exists(override.key_or_group))


def _sources(repo) -> tuple:
    return tuple((source.provider, source.scheme(), source.path) for source in repo.get_sources())


def structure_key(config_name, run_mode, parsed_overrides, repo) -> tuple:
    """What the defaults tree and the merged files depend on: the config name, the run mode, the group choices
    and sweeps (``Overrides`` skips sweeps; kept in the key all the same) and ``hydra.searchpath`` (the one value
    that moves where the files are found). Other values, ``hydra.*`` included (``hydra.mode``, the sweep
    directory), are applied after the merge."""
    lines = tuple(o.input_line for o in parsed_overrides
                  if not _is_config_override(o, repo) or o.key_or_group.lstrip("+~").startswith("hydra.searchpath"))
    return _sources(repo), config_name, run_mode, lines


def load_configuration_impl(self, config_name, overrides, run_mode, from_shell=True,
                            validate_sweep_overrides=True):
    """``ConfigLoaderImpl._load_configuration_impl`` of hydra-core 1.3.2 with its defaults tree and merged files
    taken from the cache (a deep copy) when the same structure was composed before."""
    from hydra import __version__, version
    from hydra.conf import ConfigSourceInfo
    from hydra.core.utils import JobRuntime
    from hydra.types import RunMode
    from omegaconf import OmegaConf, open_dict

    from fsmc_lab.experiment.hydra_private import create_defaults_list, get_overrides_dirname

    self.ensure_main_config_source_available()
    parsed_overrides, caching_repo = self._parse_overrides_and_create_caching_repo(config_name, overrides)
    if validate_sweep_overrides:
        self.validate_sweep_overrides_legal(overrides=parsed_overrides, run_mode=run_mode, from_shell=from_shell)

    cache = _CACHE
    key = structure_key(config_name, run_mode, parsed_overrides, caching_repo)
    if key in cache:
        cache.move_to_end(key)
        known_choices, merged = cache[key]
    else:
        defaults_list = create_defaults_list(repo=caching_repo, config_name=config_name,
                                             overrides_list=parsed_overrides, prepend_hydra=True,
                                             skip_missing=run_mode == RunMode.MULTIRUN)
        merged = self._compose_config_from_defaults_list(defaults=defaults_list.defaults, repo=caching_repo)
        # Hydra's next two steps, done before the copy is kept (they do not depend on the values).
        OmegaConf.set_struct(merged, True)
        OmegaConf.set_readonly(merged.hydra, False)
        known_choices = dict(defaults_list.overrides.known_choices)
        cache[key] = (known_choices, merged)
        if run_mode == RunMode.RUN:  # no '???' group default was met: the MULTIRUN tree is the same
            cache[(*key[:2], RunMode.MULTIRUN, key[3])] = cache[key]
        while len(cache) > MAX_STRUCTURES:
            cache.popitem(last=False)
    cfg = copy.deepcopy(merged)
    config_overrides = [o for o in parsed_overrides if _is_config_override(o, caching_repo)]

    # From here on, Hydra's own steps.
    self._apply_overrides_to_config(config_overrides, cfg)
    app_overrides = []
    for override in parsed_overrides:
        if override.is_hydra_override():
            cfg.hydra.overrides.hydra.append(override.input_line)
        else:
            cfg.hydra.overrides.task.append(override.input_line)
            app_overrides.append(override)

    with open_dict(cfg.hydra):
        cfg.hydra.runtime.choices.update(known_choices)
        for env_key in cfg.hydra.job.env_copy:
            cfg.hydra.job.env_set[env_key] = os.environ[env_key]

    cfg.hydra.runtime.version = __version__
    cfg.hydra.runtime.version_base = version.getbase()
    cfg.hydra.runtime.cwd = os.getcwd()
    cfg.hydra.runtime.config_sources = [ConfigSourceInfo(path=x.path, schema=x.scheme(), provider=x.provider)
                                        for x in caching_repo.get_sources()]
    if "name" not in cfg.hydra.job:
        cfg.hydra.job.name = JobRuntime().get("name")

    cfg.hydra.job.override_dirname = get_overrides_dirname(
        overrides=app_overrides, kv_sep=cfg.hydra.job.config.override_dirname.kv_sep,
        item_sep=cfg.hydra.job.config.override_dirname.item_sep,
        exclude_keys=cfg.hydra.job.config.override_dirname.exclude_keys)
    cfg.hydra.job.config_name = config_name
    return cfg


def install() -> None:
    """Compose through :func:`load_configuration_impl` from now on in this process, from an empty cache."""
    from fsmc_lab.experiment.hydra_private import ConfigLoaderImpl

    _CACHE.clear()
    if ConfigLoaderImpl._load_configuration_impl is not load_configuration_impl:  # noqa: SLF001
        ConfigLoaderImpl._hydra_load_configuration_impl = ConfigLoaderImpl._load_configuration_impl  # noqa: SLF001
        ConfigLoaderImpl._load_configuration_impl = load_configuration_impl  # noqa: SLF001


def uninstall() -> None:
    """Hydra's own composition again (tests compare the two)."""
    from fsmc_lab.experiment.hydra_private import ConfigLoaderImpl

    original = getattr(ConfigLoaderImpl, "_hydra_load_configuration_impl", None)
    if original is not None:
        ConfigLoaderImpl._load_configuration_impl = original  # noqa: SLF001
