"""Every job of a run or sweep checked before anything runs: one ``error:`` line for bad input.

:func:`check_run` is what ``fsmc-lab run`` calls before handing the command line to Hydra. It composes
the config once per combination of structural overrides (group choices, ``+``/``~`` edits), applies the
plain ``key=value`` overrides of each job to plain containers (their values typed by OmegaConf once per
distinct override), and validates every job with :func:`fsmc_lab.config.build.validate` — the same checks for
a one-job run and a 100 000-job sweep. Objects are built (:func:`fsmc_lab.config.build.build`, which adds the
core's own checks) once per distinct value of each override, except for keys declared ``rebuild=False``
(a seed: any value in range builds). A scalar given for a per-axis list key is broadcast to every axis.
A single run (no ``-m``) is checked by :func:`check_composed` on the config the CLI composed to run it.
"""

from __future__ import annotations

import copy
import re
import sys
import time

#: The config tree (inside the package).
from fsmc_lab.locations import CONF_DIR  # noqa: E402

#: Config groups with a schema.
GROUPS = ("robot", "task", "controller", "uncertainty", "sim")
#: Seconds of validation after which progress is shown.
PROGRESS_AFTER_S = 1.0


class UsageError(Exception):
    """Bad input on the command line; the message is one line naming the key, the value and what is allowed."""


# --------------------------------------------------------------------------- messages
#: Options a user never picks by name: the schemas each option file lists first (``plane_schema``, stored in
#: Hydra's ConfigStore under the group) and ``robot=task_default``, the default that follows ``task.robot``.
HIDDEN_OPTIONS = {"robot": {"task_default"}}


def is_hidden_option(group: str, option: str) -> bool:
    """Whether ``group=option`` is internal (hidden from every list of choices a user sees)."""
    return option.endswith("_schema") or option in HIDDEN_OPTIONS.get(group.split("/")[-1], ())


def group_options(group: str) -> list[str]:
    """The options of ``conf/GROUP`` a user can pick (:func:`is_hidden_option` left out)."""
    folder = CONF_DIR / group
    return sorted(p.stem for p in folder.glob("*.yaml") if not is_hidden_option(group, p.stem)) \
        if folder.is_dir() else []


from fsmc_lab.store.catalog import closest as _closest  # noqa: E402


def explain(err: Exception) -> str:
    """A one-line description of a Hydra/OmegaConf composition error, naming the key and allowed values."""
    from hydra.errors import OverrideParseException

    from fsmc_lab.config.build import schema_fields

    text = str(err)
    cause = str(err.__cause__) if err.__cause__ is not None else ""
    missing = re.search(r"Could not find '([\w/]+)/([^']+)'", text)
    if missing:
        group, option = missing.groups()
        listed = re.search(r"Available options in '[^']+':\n((?:\t.*\n?)+)", text)
        options = [line.strip() for line in listed.group(1).splitlines()] if listed else []
        if not options:
            options = group_options(group.split("/")[-1])
        options = [o for o in options if not is_hidden_option(group, o)]
        return (f"{group}={option}: unknown option; allowed: {', '.join(options) or '(none)'}"
                + _closest(option, options))
    no_match = re.search(r"Could not override '([\w/]+)'\. No match in the defaults list", text)
    if no_match:
        group = no_match.group(1)
        return (f"{group}: not in the defaults list, so it cannot be overridden; to add it, prefix a +: "
                f"+{group}=NAME (e.g. fsmc-lab run -m +experiment=marques1999)")
    if isinstance(err, OverrideParseException):
        first = text.splitlines()[0]
        detail = text.splitlines()[1] if len(text.splitlines()) > 2 else ""
        if "missing EQUAL" in detail:  # a bare word: most often the rest of an unquoted value with a space
            first += " (not key=value; a value with a space must be quoted: 'hydra.run.dir=\"my runs/a\"')"
        elif "LexerNoViableAltException" in text or "token recognition error" in text:
            first += ("; a value with spaces or special characters must be quoted, e.g. "
                      "'hydra.run.dir=\"my runs/a\"' (the outer quotes for the shell)")
        return f"bad override syntax: {first} (see Hydra's override grammar)"
    key = re.search(r"full_key: ([\w.\[\]]+)", cause or text)
    unknown = re.search(r"Key '([^']+)' not in '(\w+)'", cause or text)
    if unknown:
        name = key.group(1) if key else unknown.group(1)
        allowed = schema_fields(unknown.group(2))
        return f"{name}: unknown key" + (f"; allowed: {', '.join(allowed)}" if allowed else "")
    converted = re.search(r"Value '(.*)' of type '\w+' could not be converted to (Integer|Float|Boolean)",
                          cause or text)
    if key and converted:  # OmegaConf's words name neither what was typed nor what is allowed
        value, kind = converted.groups()
        what = {"Integer": "an integer", "Float": "a number", "Boolean": "true or false"}[kind]
        spec = key_spec(None, key.group(1))
        allowed = f" {spec.describe()}" if spec is not None and spec.range is not None else ""
        typed = value.lower() if value in ("True", "False") else value  # as typed on the command line
        return f"{key.group(1)}={typed}: must be {what}{allowed}"
    if key:
        return f"{key.group(1)}: {(cause or text).strip().splitlines()[0]}"
    return text.strip().splitlines()[0] if text.strip() else type(err).__name__


def _is_plain(override) -> bool:
    """A ``key.sub=value`` override of the job config (applied without composing)."""
    return ("." in override.key_or_group and override.package is None
            and not (override.is_add() or override.is_delete() or override.is_force_add())
            and not override.key_or_group.startswith("hydra."))


#: ``group.key=number`` (or true/false/null): parsed without Hydra's ANTLR grammar (~1 ms per string), as
#: Hydra's grammar reads it (checked against it in tests/test_validation.py).
_SIMPLE = re.compile(r"(?P<key>(?!hydra\.)[A-Za-z_]\w*(?:\.[A-Za-z_]\w*)+)="
                     r"(?P<value>[-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|nan|inf)|true|false|null)")
_INT = re.compile(r"[-+]?(?:0|[1-9]\d*)")


class _Simple:
    """A plain ``key=scalar`` override, with the part of Hydra's ``Override`` interface used here."""

    package = None

    def __init__(self, line: str, key: str, text: str) -> None:
        self.input_line, self.key_or_group, self.text = line, key, text
        words = {"true": True, "false": False, "null": None}
        self._value = words[text] if text in words else int(text) if _INT.fullmatch(text) else float(text)

    def value(self):
        return self._value

    def get_key_element(self) -> str:
        return self.key_or_group

    def get_value_element_as_str(self) -> str:
        return self.text

    def is_add(self) -> bool:
        return False

    is_delete = is_force_add = is_sweep_override = is_add


class _Parser:
    """Hydra's override parser with a cache (a big sweep repeats the same override strings) and a fast
    path for ``key=number``."""

    def __init__(self) -> None:
        from hydra.core.override_parser.overrides_parser import OverridesParser

        self.parser = OverridesParser.create()
        self.cache: dict[str, object] = {}

    def __call__(self, line: str):
        if line not in self.cache:
            simple = _SIMPLE.fullmatch(line)
            self.cache[line] = (_Simple(line, simple["key"], simple["value"]) if simple
                                else self.parser.parse_overrides([line])[0])
        return self.cache[line]

    def many(self, lines: list[str]) -> list:
        return [self(line) for line in lines]


# --------------------------------------------------------------------------- the schema of a key
def key_spec(cfg, key: str):
    """The :class:`~fsmc_lab.core.schema.Spec` of ``key`` (``group.field[.sub]``, or a run-level key such as
    ``decimate``) in composed ``cfg``, or None. Without ``cfg`` (None) only the keys whose schema does not
    depend on an option (run-level, robot, uncertainty, sim) are found."""
    from omegaconf import OmegaConf

    from fsmc_lab.config.build import FIXED_SCHEMAS, GROUP_SCHEMAS, Config
    from fsmc_lab.core.schema import fields_of

    parts = key.split(".")
    group = parts[0]
    if len(parts) == 1:
        return {n: spec for n, spec, _ in fields_of(Config)}.get(key)
    if group in FIXED_SCHEMAS:
        schema = FIXED_SCHEMAS[group]
    elif group in GROUP_SCHEMAS and cfg is not None:
        schema = GROUP_SCHEMAS[group].get(OmegaConf.select(cfg, f"{group}.name", default=None))
    else:
        return None
    for i, name in enumerate(parts[1:]):
        found = {n: (spec, shape) for n, spec, shape in fields_of(schema)} if schema else {}
        if name not in found:
            return None
        spec, shape = found[name]
        if i == len(parts) - 2:
            return spec
        schema = shape if isinstance(shape, type) else None
    return None


def _scalar_text(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def broadcast_scalars(overrides: list[str], cfg, parser: _Parser) -> list[str]:
    """Overrides with a scalar for a per-axis list key rewritten as the list (``controller.lam=40`` →
    ``controller.lam=[40,40,40]``), so the job config, and the saved one, hold what the run uses."""
    from omegaconf import OmegaConf

    out = []
    for line in overrides:
        override = parser(line)
        spec = key_spec(cfg, override.key_or_group) if _is_plain(override) else None
        if spec is None or not spec.per_axis:
            out.append(line)
            continue
        current = OmegaConf.select(cfg, override.key_or_group, default=None)
        allowed = spec.length if isinstance(spec.length, tuple) else (spec.length,)
        n = len(current) if current is not None else max(n for n in allowed if isinstance(n, int))
        values = (list(override.sweep_string_iterator()) if override.is_sweep_override()
                  else [override.get_value_element_as_str()])
        if not any(_scalar_text(v) for v in values):
            out.append(line)
            continue
        lists = [f"[{','.join([v] * n)}]" if _scalar_text(v) else v for v in values]
        out.append(f"{override.get_key_element()}={','.join(lists)}")
    return out


# --------------------------------------------------------------------------- fast per-job configs
def _interpolations(cfg) -> dict[tuple, tuple]:
    """Keys whose value is a plain ``${other.key}`` reference: {path: referenced path}."""
    from omegaconf import DictConfig, ListConfig, OmegaConf

    found: dict[tuple, tuple] = {}

    def walk(node, path):
        keys = node.keys() if isinstance(node, DictConfig) else range(len(node))
        for key in keys:
            if key == "hydra" and not path:
                continue
            if OmegaConf.is_interpolation(node, key):
                raw = node._get_node(key)._value()
                match = re.fullmatch(r"\$\{([\w.]+)\}", str(raw))
                found[(*path, key)] = tuple(match.group(1).split(".")) if match else None
                continue
            child = node._get_node(key)
            if isinstance(child, (DictConfig, ListConfig)) and not child._is_none() and not child._is_missing():
                walk(child, (*path, key))

    walk(cfg, ())
    return found


class _Combination:
    """One composed config (a combination of structural overrides) and the plain jobs derived from it."""

    def __init__(self, cfg) -> None:
        from fsmc_lab.config.build import plain

        self.cfg = cfg
        self.work = cfg.copy()          # typed scratch copy: gives each plain override OmegaConf's conversion
        self.base = plain(cfg)
        self.links = _interpolations(cfg)
        self.typed: dict[str, object] = {}
        self.nodes: dict[str, object] = {}

    def typed_value(self, override):
        """The override's value as OmegaConf types it for its key (raises OmegaConf's errors)."""
        from hydra.errors import ConfigCompositionException
        from omegaconf import DictConfig, OmegaConf
        from omegaconf.errors import OmegaConfBaseException
        from omegaconf.nodes import ValueNode

        line = override.input_line
        if line not in self.typed:
            value = override.value()
            if not isinstance(value, (list, dict)):  # a leaf: OmegaConf's own conversion, without update()
                key = override.key_or_group
                if key not in self.nodes:
                    parent_key, _, last = key.rpartition(".")
                    parent = OmegaConf.select(self.work, parent_key, default=None)
                    self.nodes[key] = parent._get_node(last, throw_on_missing_key=False) \
                        if isinstance(parent, DictConfig) else None
                node = self.nodes[key]
                if isinstance(node, ValueNode):
                    try:
                        node._set_value(value)
                        self.typed[line] = node._value()
                        return self.typed[line]
                    except OmegaConfBaseException:
                        pass  # the full update below gives the message with the key
            try:
                OmegaConf.update(self.work, override.key_or_group, override.value(), merge=False)
                node = OmegaConf.select(self.work, override.key_or_group)
            except OmegaConfBaseException as err:
                raise ConfigCompositionException(f"Error merging override {line}") from err
            self.typed[line] = OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else node
        return self.typed[line]

    def job(self, plain_overrides: list) -> tuple[dict, tuple[str, ...]]:
        """The job's config as plain containers (the base with the overrides set and references followed)
        and the groups it changes."""
        data = dict(self.base)
        changed = []
        for override in plain_overrides:
            path = tuple(override.key_or_group.split("."))
            value = self.typed_value(override)
            _set(data, path, copy.deepcopy(value) if isinstance(value, (list, dict)) else value)
            changed.append(path)
        for target, source in self.links.items():
            if source is None or not any(source[:len(c)] == c or c[:len(source)] == source for c in changed):
                continue
            if any(tuple(map(str, target[:len(c)])) == c for c in changed):
                continue  # set explicitly by this job
            _set(data, tuple(str(k) for k in target), copy.deepcopy(_get(data, source)))
            changed.append(tuple(str(k) for k in target))
        return data, tuple(dict.fromkeys(path[0] for path in changed if path[0] in GROUPS))


def _get(data, path):
    for key in path:
        data = data[_index(data, key)]
    return data


def _set(data: dict, path: tuple, value) -> None:
    """Set ``data[path] = value``, copying the dicts and lists on the way (the base stays as it was); a
    number in the path indexes a list (``controller.stiffness.0``, as Hydra's overrides allow)."""
    node = data
    for key in path[:-1]:
        key = _index(node, key)
        node[key] = list(node[key]) if isinstance(node[key], list) else dict(node[key])
        node = node[key]
    node[_index(node, path[-1])] = value


def _index(node, key):
    return int(key) if isinstance(node, list) else key


# --------------------------------------------------------------------------- suggestions
def _fitting_tasks(structural: list[str], compose) -> list[str]:
    """Tasks on which the job's controller (and robot) build, for a hint after an incompatible pair."""
    from fsmc_lab.config.build import ConfigError, build

    others = [o for o in structural if not o.startswith(("task=", "robot="))]
    fits = []
    for task in group_options("task"):
        try:
            build(compose([*others, f"task={task}"]))
        except (ConfigError, Exception):  # noqa: BLE001 — only a hint: any failure means "does not fit"
            continue
        fits.append(task)
    return fits


def _experiments_with(choice: str) -> list[str]:
    """Experiments that select ``group=option`` (their defaults or their sweep)."""
    group, option = choice.split("=", 1)
    pattern = re.compile(rf"(/{group}:\s*{re.escape(option)}\b|^\s*{group}:\s*[\w,]*\b{re.escape(option)}\b)", re.M)
    return sorted(p.stem for p in (CONF_DIR / "experiment").glob("*.yaml") if pattern.search(p.read_text()))


def _hint(message: str, structural: list[str], compose, task: str) -> str:
    """``message`` plus the tasks (and an experiment) that fit the job's controller, when its task does not."""
    choices = [o for o in structural if o.startswith("controller=")]
    if not choices:
        return message
    fits = _fitting_tasks(structural, compose)
    if task in fits:
        robots = [o for o in structural if o.startswith("robot=")]
        if robots and robots[0] != "robot=task_default":  # the controller fits the task, not the robot
            from fsmc_lab.config.build import GROUP_SCHEMAS
            from fsmc_lab.core.schema import defaults

            default_robot = defaults(GROUP_SCHEMAS["task"][task], skip=())["robot"]
            return (f"{message}; {choices[0]} on task={task} runs with the task's robot "
                    f"(drop {robots[0]}: robot={default_robot})")
        return message  # the pair fits: the error is about a value
    hint = f"; {choices[0]} fits " + (", ".join(f"task={t}" for t in fits) if fits else "no task with these settings")
    experiments = _experiments_with(choices[0])
    if experiments:
        hint += f" (e.g. +experiment={experiments[0]})"
    return message + hint


# --------------------------------------------------------------------------- the check
class _Progress:
    """A progress line on stderr once validation has taken more than :data:`PROGRESS_AFTER_S`."""

    def __init__(self, total: int) -> None:
        self.total, self.start, self.shown, self.last = total, time.perf_counter(), False, 0.0
        self.tty = sys.stderr.isatty()

    def update(self, done: int) -> None:
        now = time.perf_counter()
        if now - self.start < PROGRESS_AFTER_S or now - self.last < 0.2 or not self.tty:
            return
        self.last, self.shown = now, True
        sys.stderr.write(f"\rvalidating {self.total} jobs: {done}/{self.total}, {now - self.start:.1f} s")
        sys.stderr.flush()

    def close(self, ok: bool) -> None:
        elapsed = time.perf_counter() - self.start
        if self.shown:
            sys.stderr.write("\r\033[K")
        if ok and elapsed >= PROGRESS_AFTER_S:
            sys.stderr.write(f"validated {self.total} jobs in {elapsed:.1f} s\n")
        sys.stderr.flush()


def sweep_hint(overrides: list[str], parser: _Parser) -> None:
    """Without ``-m``, a comma-separated override is a sweep Hydra refuses: say to add ``-m``."""
    for override in parser.many(overrides):
        if override.is_sweep_override():
            key, _, value = override.input_line.partition("=")
            raise UsageError(f"{override.input_line}: several values are a sweep; add -m "
                             f"(fsmc-lab run -m {override.input_line} ...), or quote them to mean one "
                             f"string: {key}='{value}'")


#: Jobs a sweep may have without ``fsmc-lab run --yes`` (a typo such as ``range(0,100000)`` would otherwise
#: fill the disk with 100 000 run directories).
MAX_JOBS = 5000


def check_sweep_size(n_jobs: int, lines: list[str], parser: _Parser, max_jobs: int | None = MAX_JOBS) -> None:
    """Refuse a sweep of no job (a value list such as ``range(5,0)`` that is empty) or of more than
    ``max_jobs`` jobs (None: no limit)."""
    if n_jobs == 0:
        for line in lines:
            override = parser(line)
            if override.is_sweep_override() and not list(override.sweep_string_iterator()):
                raise UsageError(f"{line}: an empty sweep (no value), so no job would run; allowed: at least "
                                 "one value, e.g. range(0,5) counts up (range(START,STOP[,STEP]) stops before STOP)")
        raise UsageError(f"the sweep {' '.join(lines)} has no job")
    if max_jobs is not None and n_jobs > max_jobs:
        raise UsageError(f"the sweep has {n_jobs} jobs, more than {max_jobs} (each writes a run directory); "
                         "allowed: pass --yes to run them all, or sweep fewer values")


def check_run(overrides: list[str], multirun: bool, *, progress: bool = True,
              max_jobs: int | None = None) -> tuple[list[str], int]:
    """Compose and validate every job of ``fsmc-lab run [-m] OVERRIDES``.

    Returns the overrides to hand to Hydra (per-axis scalars broadcast) and the number of jobs (0 when the
    sweeper chooses them as it runs). Raises :class:`UsageError` with one line on bad input, on a sweep of no
    job, and on one of more than ``max_jobs`` (``fsmc-lab run`` passes :data:`MAX_JOBS` unless ``--yes``).
    """
    from hydra import compose, initialize_config_dir
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    from fsmc_lab.config.build import ConfigError, build, register_schemas, validate
    from fsmc_lab.experiment.sweeps import basic_sweep_jobs

    register_schemas()
    parser = _Parser()
    try:
        parsed = parser.many(overrides)
        if not multirun:
            sweep_hint(overrides, parser)
        with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
            composed: dict[tuple, _Combination] = {}

            def compose_job(structural: list[str]):
                return compose("config", overrides=list(structural))

            structural_base = [o.input_line for o in parsed if not o.is_sweep_override() and not _is_plain(o)]
            base = compose("config", overrides=structural_base, return_hydra_config=True)
            overrides = broadcast_scalars(overrides, base, parser)
            sweep_params = dict(base.hydra.sweeper.get("params") or {}) if multirun else {}
            sweeper = str(base.hydra.sweeper.get("_target_", ""))
            if multirun and not sweeper.endswith(("BasicSweeper", "ValidatedSweeper", "ResumeSweeper")):
                # A sweeper that picks its jobs while it runs (e.g. Optuna): the fixed part is checked here.
                jobs = [[o.input_line for o in parser.many(overrides) if not o.is_sweep_override()]]
                n_jobs = 0
            else:
                jobs = basic_sweep_jobs(sweep_params, overrides) if multirun else [overrides]
                n_jobs = len(jobs)
                if multirun:
                    check_sweep_size(n_jobs, [*(f"{k}={v}" for k, v in sweep_params.items()), *overrides],
                                     parser, max_jobs)
            bar = _Progress(len(jobs)) if progress else None
            built: set[str] = set()
            built_combinations: set[tuple] = set()
            ok = False
            try:
                for index, job in enumerate(jobs):
                    items = parser.many(job)
                    structural = tuple(o.input_line for o in items if not _is_plain(o))
                    values = [o for o in items if _is_plain(o)]
                    if structural not in composed:
                        composed[structural] = _Combination(compose_job(list(structural)))
                    combination = composed[structural]
                    data, touched = combination.job(values)
                    fresh = [o.input_line for o in values
                             if o.input_line not in built and _rebuilds(combination.cfg, o.key_or_group)]
                    if fresh or structural not in built_combinations:
                        try:
                            build(copy.deepcopy(data))
                        except ConfigError as err:
                            validate(data)  # a range error first; else the builder's own, with a hint
                            raise ConfigError(_hint(str(err), list(structural), compose_job,
                                                    data["task"]["name"])) from err
                        built.update(fresh)
                        built_combinations.add(structural)
                    else:  # the combination's other groups are those validated when it was built
                        validate(data, groups=touched)
                    if bar and index % 64 == 0:
                        bar.update(index)
                ok = True
            finally:
                if bar:
                    bar.close(ok)
    except UsageError:
        raise  # already the one line (a sweep given without -m)
    except ConfigError as err:
        raise UsageError(str(err)) from err
    except (HydraException, OmegaConfBaseException, ValueError) as err:
        raise UsageError(explain(err)) from err
    except Exception as err:  # noqa: BLE001 — a one-line error, never a traceback, for an input we did not foresee
        detail = str(err).splitlines()[0] if str(err) else ""
        raise UsageError(f"could not validate the overrides {' '.join(overrides)}: {type(err).__name__}: {detail}") \
            from err
    return overrides, n_jobs


def check_composed(overrides: list[str], compose) -> tuple[list[str], object]:
    """Validate the one job of ``fsmc-lab run OVERRIDES`` (no ``-m``) on the config it will run with.

    ``compose(overrides)`` composes that config (the CLI's: Hydra's own composition, hydra node included,
    which the job is then launched with), once when nothing needs rewriting. Returns the overrides (per-axis
    scalars broadcast, :func:`broadcast_scalars`) and the composed config. On any problem the job is checked
    again by :func:`check_run`, which raises the :class:`UsageError` a sweep of that job would (the same one
    line, with its hints); a scalar for a per-axis key, which OmegaConf refuses to compose, is broadcast there
    and the job composed again.
    """
    from hydra.core.global_hydra import GlobalHydra
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    from fsmc_lab.config.build import ConfigError, build, plain

    parser = _Parser()
    try:
        parser.many(overrides)
        sweep_hint(overrides, parser)
        cfg = compose(overrides)
        broadcast = broadcast_scalars(overrides, cfg, parser)
        if broadcast != overrides:
            overrides, cfg = broadcast, compose(broadcast)
        build(plain(cfg))
        return overrides, cfg
    except UsageError:
        raise
    except Exception as err:  # noqa: BLE001 — named below by the sweep's check, or as it is
        problem = err
    GlobalHydra.instance().clear()  # check_run composes through its own Hydra instance
    checked, _ = check_run(overrides, False, progress=False)
    if checked != overrides:  # broadcast: composes now
        return check_composed(checked, compose)
    if isinstance(problem, ConfigError):
        raise UsageError(str(problem)) from problem
    if isinstance(problem, (HydraException, OmegaConfBaseException, ValueError)):
        raise UsageError(explain(problem)) from problem
    detail = str(problem).splitlines()[0] if str(problem) else ""
    raise UsageError(f"could not validate the overrides {' '.join(overrides)}: {type(problem).__name__}: "
                     f"{detail}") from problem


def _rebuilds(cfg, key: str) -> bool:
    spec = key_spec(cfg, key)
    return spec is None or spec.rebuild


__all__ = ["CONF_DIR", "UsageError", "broadcast_scalars", "check_composed", "check_run", "explain", "group_options",
           "key_spec"]
