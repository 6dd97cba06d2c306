"""Hydra's composition memoized on the config-group choices: a sweep that changes values composes each structure once.

Hydra composes a config in two parts (``ConfigLoaderImpl._load_configuration_impl``, hydra-core 1.3): the
*defaults tree* and the merge of the files it names, which depend only on the config name, the run mode and the
overrides that choose config groups (``controller=fsmc2``, ``+experiment=jafari``, ``hydra/launcher=joblib``);
then the value overrides (``uncertainty.seed=3``) applied to the merged config with ``OmegaConf.update``, and
the hydra node's bookkeeping (the override lists, ``runtime.choices``, ``job.override_dirname``). The first part
is ≈ 0.1 s; the second is milliseconds. A sweep's jobs differ mostly in values, and each job is composed again in
the process that runs it (the launcher's ``load_sweep_config``), so the first part is kept here, keyed by everything
it depends on, and each composition takes a copy of it and does the second part as Hydra does. The copies are made
from a pickle of the config (:class:`Frozen`): OmegaConf supports pickling, and unpickling rebuilds the same nodes,
flags and types ≈ 3 × faster than ``copy.deepcopy`` walks them. :func:`install` replaces the method with
:func:`load_configuration_impl`, the same steps in the same order (``tests/test_compose_cache.py`` compares the two
on group, value, list, dict, addition, deletion, hydra and sweep overrides, and on refusals). hydra-core is pinned
below 1.4 for this internal.

The key holds the config sources (so the validation's Hydra instance and the launch's share it), the run
mode and the group choices as Hydra reads them (in any order: :func:`structure_key`); a RUN-mode structure also
serves MULTIRUN, whose only difference is to skip a ``???`` group default, which a RUN composition cannot have
had. :func:`install` empties the cache: at the start of each ``fsmc-lab run -m`` and, in a launcher's worker, of
each launch, where the main process's structures arrive with the launch's shared arguments
(:func:`fsmc_lab.experiment.sweeps.share_job_arguments`, :func:`snapshot`, :func:`seed`): the validation composed
every structure of the sweep, so no worker composes one again. A structure whose extra group choices are the
ones a kept structure's defaults already made (``+experiment=X controller=smc`` after ``+experiment=X``, whose
file picks smc) has the same defaults tree and takes that composition (:func:`_structure_with_these_choices`).

Below the structures, every config file a composition loads is kept for the process while it does not change
on disk (:func:`load_config_result`; Hydra reads each again for every composition), and Hydra's repository is
not deep-copied for a composition that keeps its search path (:func:`_repository_class`).
"""

from __future__ import annotations

import copy
import os
from collections import OrderedDict

#: Entries kept (a RUN-mode structure takes two; a sweep has a few; a memory bound, not a tuning knob).
MAX_STRUCTURES = 32

_CACHE: OrderedDict = OrderedDict()


class Frozen:
    """An OmegaConf config kept as its pickle; :meth:`thaw` gives a fresh copy each time.

    ``pickle.loads`` of the bytes rebuilds the config node by node in C (OmegaConf's ``__getstate__`` and
    ``__setstate__``), ≈ 4 ms for a whole composition against ≈ 12 ms for ``copy.deepcopy``; a config that does
    not pickle (an object Hydra stored that pickle cannot name) is deep-copied instead."""

    __slots__ = ("data", "config")

    def __init__(self, config) -> None:
        import pickle

        try:
            self.data, self.config = pickle.dumps(config, protocol=pickle.HIGHEST_PROTOCOL), None
        except Exception:  # noqa: BLE001 - whatever pickle refuses is deep-copied, as before
            self.data, self.config = None, copy.deepcopy(config)

    def thaw(self):
        import pickle

        return pickle.loads(self.data) if self.data is not None else copy.deepcopy(self.config)  # noqa: S301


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
    directory), are applied after the merge.

    The group choices are keyed as Hydra reads them (``defaults_list.Overrides``): a choice of a group in the
    defaults (``controller=fsmc2``) by its group, the last one winning, in any order — so the validation's
    ``controller=smc +experiment=X hydra/launcher=joblib`` and the launch's ``hydra/launcher=joblib controller=smc
    +experiment=X`` are one structure; additions (``+group=x``, appended in their order), deletions, sweeps and
    the search path in their order."""
    choices: dict[str, str] = {}
    ordered = []
    for o in parsed_overrides:
        searchpath = o.key_or_group.lstrip("+~").startswith("hydra.searchpath")
        if _is_config_override(o, repo) and not searchpath:
            continue
        if searchpath or o.is_sweep_override() or o.is_add() or o.is_delete():
            ordered.append(o.input_line)
        else:
            choices[o.get_key_element()] = o.input_line
    return _sources(repo), config_name, run_mode, tuple(ordered), tuple(sorted(choices.values()))


#: Every config file loaded in this process: (source, config path) → (stamp, Hydra's ConfigResult); see
#: :func:`load_config_result`.
_LOADED: dict = {}


def _stamp(source, config_path: str):
    """What tells a loaded config from a changed one: a file's (mtime, size, inode); a stored structured
    config's ConfigNode (``ConfigStore.store`` replaces it); None for anything else (loaded afresh)."""
    scheme = source.scheme()
    if scheme == "file":
        try:
            stat = os.stat(os.path.join(source.path, source._normalize_file_name(config_path)))  # noqa: SLF001
        except OSError:
            return None
        return "file", stat.st_mtime_ns, stat.st_size, stat.st_ino
    if scheme == "pkg":  # an installed package's configs (Hydra's own, hydra/output/default, ...)
        return ("pkg",)
    if scheme == "structured":
        node = source.store._load(source._normalize_file_name(config_path))  # noqa: SLF001
        return "structured", id(node), node  # the node itself is held so that its id cannot be reused
    return None


def load_config_result(delegate, config_path: str):
    """``ConfigRepository.load_config`` through a process-wide table: a config file is read and parsed once
    per process while it does not change (≈ 8 ms each; a composition loads 25–30). Hydra's own caching
    repository keeps them for one composition only. Each caller gets its own copy of the config: Hydra merges
    a loaded config's nodes into the composition without copying them (``no_deepcopy_set_nodes``), so the
    later merges edit them in place."""
    from hydra.core.object_type import ObjectType

    source = delegate._find_object_source(config_path=config_path, object_type=ObjectType.CONFIG)  # noqa: SLF001
    stamp = _stamp(source, config_path) if source is not None else None
    if stamp is None:
        return delegate.load_config(config_path=config_path)
    key = (source.provider, source.scheme(), source.path, config_path)
    known = _LOADED.get(key)
    if known is None or known[0] != stamp:
        loaded = delegate.load_config(config_path=config_path)
        known = _LOADED[key] = (stamp, loaded, Frozen(loaded.config))
    result = copy.copy(known[1])
    result.config = known[2].thaw()
    return result


_CLASSES: dict = {}


def _repository_class():
    """Hydra's ``CachingConfigRepository`` reading through :func:`load_config_result`, and copying the
    repository it wraps only when the composition changes its search path (``hydra.searchpath``): Hydra copies
    it for every composition (≈ 20 ms)."""
    if "repository" not in _CLASSES:
        from fsmc_lab.experiment.hydra_private import CachingConfigRepository

        class SharedLoadsRepository(CachingConfigRepository):
            def __init__(self, delegate) -> None:  # noqa: D107 — no deep copy of the delegate until needed
                self.delegate = delegate
                self.cache = {}
                self.copied = False

            def initialize_sources(self, config_search_path) -> None:
                if not self.copied:
                    self.delegate = copy.deepcopy(self.delegate)
                    self.copied = True
                self.delegate.initialize_sources(config_search_path)

            def load_config(self, config_path: str):
                key = f"config_path={config_path}"
                if key not in self.cache:
                    self.cache[key] = load_config_result(self.delegate, config_path)
                return self.cache[key]

        _CLASSES["repository"] = SharedLoadsRepository
    return _CLASSES["repository"]


def parse_overrides_and_create_repository(loader, config_name, overrides):
    """``ConfigLoaderImpl._parse_overrides_and_create_caching_repo`` with :func:`_repository_class`'s repository."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    parsed_overrides = OverridesParser.create().parse_overrides(overrides=overrides)
    caching_repo = _repository_class()(loader.repository)
    loader._process_config_searchpath(config_name, parsed_overrides, caching_repo)  # noqa: SLF001
    return parsed_overrides, caching_repo


def load_configuration_impl(self, config_name, overrides, run_mode, from_shell=True,
                            validate_sweep_overrides=True):
    """``ConfigLoaderImpl._load_configuration_impl`` of hydra-core 1.3.2 with its defaults tree and merged files
    taken from the cache (a copy: :class:`Frozen`) when the same structure was composed before."""
    from hydra import __version__, version
    from hydra.conf import ConfigSourceInfo
    from hydra.core.utils import JobRuntime
    from hydra.types import RunMode
    from omegaconf import OmegaConf, open_dict

    from fsmc_lab.experiment.hydra_private import create_defaults_list, get_overrides_dirname

    self.ensure_main_config_source_available()
    parsed_overrides, caching_repo = parse_overrides_and_create_repository(self, config_name, overrides)
    if validate_sweep_overrides:
        self.validate_sweep_overrides_legal(overrides=parsed_overrides, run_mode=run_mode, from_shell=from_shell)

    cache = _CACHE
    key = structure_key(config_name, run_mode, parsed_overrides, caching_repo)
    if key in cache:
        cache.move_to_end(key)
        known_choices, frozen = cache[key]
    elif (same := _structure_with_these_choices(cache, key, parsed_overrides)) is not None:
        known_choices, frozen = cache[key] = same
        cache.move_to_end(key)
        _bound()
    else:
        defaults_list = create_defaults_list(repo=caching_repo, config_name=config_name,
                                             overrides_list=parsed_overrides, prepend_hydra=True,
                                             skip_missing=run_mode == RunMode.MULTIRUN)
        merged = self._compose_config_from_defaults_list(defaults=defaults_list.defaults, repo=caching_repo)
        # Hydra's next two steps, done before the copy is kept (they do not depend on the values).
        OmegaConf.set_struct(merged, True)
        OmegaConf.set_readonly(merged.hydra, False)
        known_choices = dict(defaults_list.overrides.known_choices)
        cache[key] = (known_choices, Frozen(merged))
        if run_mode == RunMode.RUN:  # no '???' group default was met: the MULTIRUN tree is the same
            cache[(*key[:2], RunMode.MULTIRUN, *key[3:])] = cache[key]
        _bound()
        frozen = None  # the kept copy is the pickle: this composition may take the merged config itself
    cfg = frozen.thaw() if frozen is not None else merged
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


def _structure_with_these_choices(cache, key: tuple, parsed_overrides):
    """A kept structure whose own group choices are among ``key``'s and whose defaults already chose the rest
    as ``key`` does (``+experiment=marques1999 controller=smc`` after ``+experiment=marques1999``, whose file
    picks smc): the defaults tree, so the merged config, is the same. None if there is none.

    The validation composes an experiment alone before its jobs, and a sweep's first value is often the
    experiment's own default, so this saves one composition per such sweep. Only plain ``group=option``
    choices count (no package ``@``, no interpolation); the rest of ``key`` must be equal."""
    choices = set(key[4])
    wanted = {}
    for override in parsed_overrides:
        if override.input_line in choices:
            value = override.value()
            if "@" in override.key_or_group or not isinstance(value, str) or "$" in value:
                return None
            wanted[override.input_line] = (override.get_key_element(), value)
    if len(wanted) != len(choices):
        return None
    for other, entry in reversed(cache.items()):
        if other[:4] != key[:4] or not set(other[4]) < choices:
            continue
        known = entry[0]
        if all(known.get(group) == value for line, (group, value) in wanted.items() if line not in other[4]):
            return entry
    return None


def snapshot() -> list:
    """The structures composed in this process, for a launcher's workers (:func:`seed`)."""
    return list(_CACHE.items())


def seed(entries: list) -> None:
    """Take the structures another process composed (its :func:`snapshot`) as composed here."""
    _CACHE.update(entries)
    _bound()


def _bound() -> None:
    """Keep the :data:`MAX_STRUCTURES` structures used last."""
    while len(_CACHE) > MAX_STRUCTURES:
        _CACHE.popitem(last=False)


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
