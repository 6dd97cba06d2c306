"""``fsmc-lab``: the command line (typer), forwarding runs and sweeps to a ``@hydra.main`` entry point.

``fsmc-lab run [-m] OVERRIDES...`` sets ``sys.argv`` and calls :func:`hydra_entry`, so every Hydra
feature works (launchers, ``--cfg job``, ``hydra.run.dir=...``). Before anything runs, every job of the
run or sweep is composed and validated: bad input is a one-line error with exit code 2. A single run (no
``-m``, no Hydra flag) is composed once and launched with the config it was validated on (:class:`SingleRun`).
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import typer

# Hydra, OmegaConf and the simulation stack (pandas, Pinocchio, pyarrow, rerun) are imported inside the
# commands that need them: `fsmc-lab --help`, `list` and `runs` start in a fraction of a second.
if TYPE_CHECKING:
    pass

# One BLAS thread (before numpy's first import; an explicit setting wins): the controllers' matrices are at
# most 6 x 6, where OpenBLAS never splits the work, but its idle threads spin on the free core (≈ 0.1 s of
# CPU per run) and a sweep's workers would share the cores with them. Results are bit-identical.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

#: The config tree ships inside the package (a wheel install runs from any directory).
from fsmc_lab.locations import CONF_DIR, EXPERIMENTS_DIR  # noqa: E402

GROUPS = ("robot", "task", "controller", "uncertainty", "sim", "experiment")
#: Hydra flags that take a value (not overrides).
HYDRA_VALUE_FLAGS = {"--cfg", "-c", "--package", "-p", "--config-path", "-cp", "--config-name", "-cn",
                     "--config-dir", "-cd", "--experimental-rerun"}
#: Hydra flags whose value is optional, and the values they take.
HYDRA_OPTIONAL_VALUE_FLAGS = {"--info": {"all", "config", "defaults", "defaults-tree", "plugins", "searchpath"},
                              "-i": {"all", "config", "defaults", "defaults-tree", "plugins", "searchpath"}}
#: Hydra's shell-completion flag: `run --shell-completion install=bash` prints the completion script.
SHELL_COMPLETION_FLAGS = {"--shell-completion", "-sc"}

app = typer.Typer(add_completion=True, no_args_is_help=True, pretty_exceptions_enable=False,
                  context_settings={"help_option_names": ["-h", "--help"]}, rich_markup_mode="rich",
                  help="fsmc-lab: force/position control of robot manipulators with fuzzy sliding mode "
                       "and adaptive fuzzy control — runs, sweeps, recordings and reports.")


def _usage_metavar(make_metavar):
    """Typer writes a required argument as ``{NAME}`` in usage lines; the convention (click's) is a bare ``NAME``."""
    def wrapped(self, ctx, *, usage: bool = False) -> str:
        if usage and self.required and self.metavar is not None:
            return self.metavar
        return make_metavar(self, ctx, usage=usage)
    return wrapped


typer.core.TyperArgument.make_metavar = _usage_metavar(typer.core.TyperArgument.make_metavar)


def _package_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return f"fsmc-lab {version('fsmc-lab')}"
    except PackageNotFoundError:
        return "fsmc-lab (not installed: no version)"


def _version(value: bool) -> None:
    if value:
        typer.echo(_package_version())
        raise typer.Exit(0)


@app.callback()
def _main(version: bool = typer.Option(False, "--version", "-V", callback=_version, is_eager=True,
                                       help="Print the package version and exit.")) -> None:
    """fsmc-lab: force/position control of robot manipulators with fuzzy sliding mode and adaptive fuzzy control
    — runs, sweeps, recordings and reports."""

def fail(message: str, code: int = 2) -> None:
    """One-line error on stderr, no traceback."""
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


def write_failure(err: OSError, path: Path | str) -> str:
    """``cannot write PATH: [Errno 28 ENOSPC] No space left on device`` for a failed write (exit 1)."""
    from fsmc_lab.experiment.job import write_failure as describe

    return describe(err, Path(path))


# --------------------------------------------------------------------------- validation
def split_arguments(args: list[str]) -> tuple[list[str], list[str]]:
    """(overrides, hydra flags) from the raw arguments after ``run``."""
    overrides, flags = [], []
    it = iter(args)
    for arg in it:
        if arg.startswith("-"):
            flags.append(arg)
            if arg in HYDRA_VALUE_FLAGS and "=" not in arg:
                value = next(it, None)
                if value is not None:
                    flags.append(value)
        elif flags and flags[-1] in HYDRA_OPTIONAL_VALUE_FLAGS and arg in HYDRA_OPTIONAL_VALUE_FLAGS[flags[-1]]:
            flags.append(arg)
        else:
            overrides.append(arg)
    return overrides, flags


def _choices_text() -> str:
    """The config groups and their options, as ``run --help`` lists them (internal options hidden)."""
    from fsmc_lab.experiment.validation import group_options

    lines = []
    for group in GROUPS:
        options = ([p.stem for p in sorted(EXPERIMENTS_DIR.glob("*.yaml"))] if group == "experiment"
                   else group_options(group))
        prefix = "+" if group == "experiment" else ""
        lines.append(f"{prefix}{group}: {', '.join(options)}")
    return "\n\n    ".join(lines)


# --------------------------------------------------------------------------- commands
RUN_EPILOG = "\n\n".join([
    "[bold]Hydra's flags[/bold] (passed on to Hydra):",
    "--cfg job|hydra|all: print the config, run nothing (--package/-p PKG: one package of it)",
    "--info/-i \\[all|config|defaults|defaults-tree|plugins|searchpath]: Hydra's information",
    "--hydra-help: Hydra's own help; --config-dir/-cd DIR, --config-name/-cn NAME: another config",
    '--shell-completion/-sc install=bash: the bash completion script (eval "$(fsmc-lab -sc install=bash)")'])


@app.command(context_settings={"allow_extra_args": True, "ignore_unknown_options": True},
             options_metavar="[OPTIONS] [OVERRIDES]...", epilog=RUN_EPILOG)
def run(ctx: typer.Context,
        multirun: bool = typer.Option(False, "--multirun", "-m", help="Sweep: run every combination "
                                      "of comma-separated override values through Hydra's launcher."),
        move_existing: bool = typer.Option(False, "--move-existing", help="If the run (sweep) directory "
                                           "already holds a run or sweep, move it aside to DIR.old-<time> "
                                           "first (default: refuse, exit 2)."),
        yes: bool = typer.Option(False, "--yes", "-y", help="Run a sweep of more than 5000 jobs (refused "
                                 "without it).")) -> None:
    """Run one experiment (or a sweep with -m). OVERRIDES are Hydra overrides: GROUP=OPTION (controller=fsmc2),
    KEY=VALUE (sim.duration=1, controller.lam=[40,40,40]), +experiment=NAME; with -m, comma-separated values
    or range(START,STOP) sweep.

    Examples: `fsmc-lab run controller=fsmc2`; `fsmc-lab run -m controller=smc,fsmc1,fsmc2
    hydra/launcher=joblib`; `fsmc-lab run -m +experiment=marques1999`; `fsmc-lab run --cfg job`.

    [bold]Config groups[/bold] (`fsmc-lab list` describes each option):

    {choices}
    """
    from fsmc_lab.experiment.launch import run_experiment
    from fsmc_lab.experiment.validation import UsageError

    overrides, flags = split_arguments(list(ctx.args))
    if "--version" in flags:  # Hydra's would name Hydra's version only
        import hydra

        typer.echo(f"{_package_version()} (Hydra {hydra.__version__})")
        raise typer.Exit(0)
    try:
        code, message = run_experiment(overrides, flags, multirun=multirun, move_existing=move_existing,
                                       shell_completion=bool(SHELL_COMPLETION_FLAGS & set(flags)), yes=yes)
    except UsageError as err:
        fail(str(err))
    if code == 130 and message:  # Ctrl-C
        typer.echo(message, err=True)
    elif message:
        fail(message, code)
    raise typer.Exit(code)


run.__doc__ = run.__doc__.format(choices=_choices_text())  # typer reads it when the command is built

#: Options of a group that are not choices of their own (``robot=task_default`` is the task's robot).
ALIAS_OPTIONS = {"robot": {"task_default"}}


def _describe(path: Path) -> str:
    """The first sentence of an option file's header comment, joined across its comment lines."""
    words: list[str] = []
    for line in path.read_text(encoding="utf-8").splitlines():
        line = line.strip()
        if "@package" in line:
            continue
        comment = line.startswith("#")
        body = line[1:] if comment else ""
        if not comment or not body.strip() or body.startswith("  "):  # code, blank, or an indented example
            if words:
                break
            continue
        words += body.split()
    text = " ".join(words)
    # A sentence ends at ". " before a capital letter or an opening parenthesis ("Fig. 3" does not end one,
    # nor "et al. (", "e.g. (", "vs. (").
    for match in re.finditer(r"(?<=[.!?])\s+(?=[A-Z(])", text):
        if not re.search(r"(\bal|\be\.g|\bi\.e|\bvs|\bcf|\bFig|\bEq|\beq|\bSec)\.$", text[:match.start()]):
            return text[:match.start()]
    return text


@contextlib.contextmanager
def step_progress(what: str):
    """A rich progress bar on stderr for a command of a few long steps: yields ``update(n, total, label)``.
    On a pipe or a file (no terminal) one line per step instead."""
    if not sys.stderr.isatty():
        def line(n: int, total: int, label: str) -> None:
            if n < total:
                typer.echo(f"{what} {n + 1}/{total}: {label}", err=True)
        yield line
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(what, total=None)

        def update(n: int, total: int, label: str) -> None:
            bar.update(task, completed=n, total=total, description=f"{what}: {label}")
        yield update


@app.command()
def warmup() -> None:
    """Compile the fast backend's kernels once (or load them): they are cached per CPU in a user cache directory.

    Also writes the package's bytecode (``__pycache__``) where it is missing: an editable install has none until
    a run writes it, and none ever where ``PYTHONDONTWRITEBYTECODE`` is set, so that every start would compile
    fsmc-lab's modules again (≈ 0.06 s of a run). Python checks each file against its source, so a stale one is
    never used.
    """
    import time

    from fsmc_lab import kernels
    from fsmc_lab.core.warmup import run_all

    start = time.perf_counter()
    from fsmc_lab.experiment.warmup import write_bytecode

    written = write_bytecode()
    with step_progress("compiling kernels") as on_case:
        compiled = run_all(on_case)
    typer.echo(f"kernels ready in {time.perf_counter() - start:.1f} s ({'; '.join(compiled)}); "
               f"cache: {kernels.cache_dir()}; bytecode {'written' if written else 'present or not writable'}")


@app.command("list")
def list_options() -> None:
    """The robots, tasks, controllers, uncertainties and experiments available, one line each."""
    for group in GROUPS:
        folder = EXPERIMENTS_DIR if group == "experiment" else CONF_DIR / group
        paths = [p for p in sorted(folder.glob("*.yaml")) if p.stem not in ALIAS_OPTIONS.get(group, ())]
        width = max((len(p.stem) for p in paths), default=0)
        typer.echo(f"{group}:")
        for path in paths:
            typer.echo(f"  {path.stem:<{width}}  {_describe(path)}")


@app.command()
def report(paths: list[Path] = typer.Argument(..., metavar="PATHS...", help="Run or sweep directories."),
           out: Path | None = typer.Option(None, "--out", "-o", help="Markdown file to write, overwritten "
                                           "if it exists; its plots go to <name>_plots/ beside it (default: "
                                           "report.md in the first directory). A directory is refused."),
           experiment: str | None = typer.Option(None, help="Published figures to compare with "
                                                 "(default: from the runs' +experiment)."),
           title: str | None = typer.Option(None, help="Report title."),
           notes: Path | None = typer.Option(None, help="Markdown file appended under 'Notes'.")) -> None:
    """Tabulate force SSE and the other metrics of runs into a Markdown report with plots."""
    from fsmc_lab.report import find_run_dirs, write_report
    from fsmc_lab.store.runs import DamagedRunError, check_run_files

    run_dirs = _find_runs(paths, find_run_dirs)
    for run_dir in run_dirs:
        try:
            check_run_files(run_dir)
        except DamagedRunError as err:
            fail(str(err))
    notes_text = None
    if notes is not None:
        try:
            notes_text = notes.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as err:
            fail(f"--notes {notes}: cannot be read as text ({getattr(err, 'strerror', None) or err})")
    if experiment is not None:
        from fsmc_lab.report.registry import REGISTRY_DIR, load_registry

        try:
            papers = load_registry(REGISTRY_DIR)
        except (FileNotFoundError, ValueError):
            papers = {}
        known = [*papers, *(p.stem for p in sorted(EXPERIMENTS_DIR.glob("*.yaml")) if p.stem not in papers)]
        if experiment not in known:
            from fsmc_lab.store.catalog import closest

            fail(f"--experiment {experiment}: unknown; allowed: a paper ({', '.join(papers) or 'none registered'}) "
                 f"or an experiment of `fsmc-lab list`{closest(experiment, known)}")
    target = out or (paths[0] / "report.md")
    if target.is_dir():
        fail(f"--out {target}: is a directory; give the Markdown file to write, e.g. {target / 'report.md'} "
             "(an existing file is overwritten)")
    try:
        with step_progress("report") as step:
            step(0, 1, f"reading {len(run_dirs)} run{'s' if len(run_dirs) != 1 else ''}, writing tables, plots "
                       f"and {target}")
            written = write_report(paths, target, title=title, experiment=experiment, notes=notes_text)
            step(1, 1, "done")
    except (FileNotFoundError, ValueError) as err:
        fail(str(err).splitlines()[0])
    except OSError as err:
        from fsmc_lab.experiment.job import WRITE_ERRNOS

        if err.errno in WRITE_ERRNOS:  # no room or no rights: a write failure (exit 1), not a bad --out
            fail(write_failure(err, target), 1)
        fail(f"cannot write the report {target}: {err.strerror or err}"
             + (f" ({err.filename})" if err.filename and str(err.filename) != str(target) else ""))
    typer.echo(f"report: {written}")


@app.command()
def view(paths: list[Path] = typer.Argument(..., metavar="PATHS...", help="Run or sweep directories, or .rrd files."),
         web: bool = typer.Option(None, "--web/--native", help="Force the web or the native viewer."),
         web_port: int | None = typer.Option(None, "--web-port", help="HTTP port of the web viewer page on "
                                             "127.0.0.1 (default 9090, or a free port if taken)."),
         grpc_port: int | None = typer.Option(None, "--grpc-port", help="gRPC port that streams the recordings "
                                              "to the page (default 9876, or a free port if taken).")) -> None:
    """Open the recordings of runs or whole sweeps in the rerun viewer (offline).

    With a display, the native viewer; without one (or with --web), the web viewer served on 127.0.0.1,
    its URL printed. Ctrl-C stops it.
    """
    from fsmc_lab.cli.viewer import PortError, choose_ports, has_display
    from fsmc_lab.cli.viewer import view as open_viewer

    for path in paths:
        if not path.exists():
            fail(f"path {path} does not exist")
    if web is False and not has_display():
        fail("--native: no display here (DISPLAY and WAYLAND_DISPLAY are unset), so no window can open; allowed: "
             "--web (the web viewer, its URL printed), or run where a display is")
    try:
        if web is not False:
            choose_ports(web_port, grpc_port)  # bad ports are refused before anything starts
        code = open_viewer(list(paths), web=web, port=grpc_port, web_port=web_port)
    except (FileNotFoundError, PortError, RuntimeError) as err:
        fail(str(err).splitlines()[0])
    raise typer.Exit(code or 0)


@app.command()
def resume(sweep_dir: Path = typer.Argument(..., metavar="SWEEP_DIR", help="A sweep directory (holds multirun.yaml)."),
           launcher: str | None = typer.Option(None, help="Hydra launcher (default: the sweep's own).")) -> None:
    """Re-launch only the jobs of a sweep without a complete metrics.json, with the sweep's overrides."""
    import yaml
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    from fsmc_lab.experiment.directories import DirectoryError, DirectoryLock, describe_owner
    from fsmc_lab.experiment.sweeps import quote_override_value, sweep_state

    if not sweep_dir.exists():
        fail(f"path {sweep_dir} does not exist")
    if not sweep_dir.is_dir():
        fail(f"{sweep_dir}: not a directory (give a sweep directory, the one holding multirun.yaml)")
    if launcher is not None:
        from fsmc_lab.experiment.launch import check_launcher_name
        from fsmc_lab.experiment.validation import UsageError

        try:
            check_launcher_name(launcher)
        except UsageError as err:
            fail(str(err))
    try:
        state = sweep_state(sweep_dir)
    except FileNotFoundError as err:
        fail(str(err))
    except (yaml.YAMLError, UnicodeDecodeError, OmegaConfBaseException, HydraException, AttributeError,
            KeyError, TypeError, ValueError) as err:
        detail = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
        fail(f"{sweep_dir / 'multirun.yaml'}: damaged or not a Hydra sweep config ({detail})")
    probe = DirectoryLock(sweep_dir)  # a sweep still running there (or no write access): say so first
    try:
        stale = probe.acquire()
    except DirectoryError as err:
        fail(str(err))
    finally:
        probe.release()
    if stale is not None:
        typer.echo(f"note: the sweep that held {sweep_dir} ({describe_owner(stale)}) is no longer running", err=True)
    todo = [(i, job) for i, (job, done) in enumerate(zip(state["jobs"], state["complete"], strict=True)) if not done]
    typer.echo(f"{sweep_dir}: {len(state['jobs']) - len(todo)} of {len(state['jobs'])} jobs complete; "
               f"relaunching {len(todo)}")
    if not todo:
        raise typer.Exit(0)
    from fsmc_lab.experiment.launch import (
        forked_worker_count,
        launch_sweep,
        release_directories,
        set_directory_policy,
        stop_workers,
    )
    from fsmc_lab.experiment.validation import UsageError

    set_directory_policy(move_existing=False, resume_jobs=json.dumps(todo))
    os.environ["FSMC_LAB_SWEEP_JOBS"] = str(len(todo))
    os.environ["FSMC_LAB_COMMAND"] = json.dumps(["fsmc-lab", *sys.argv[1:]])
    base = [a for a in state["arguments"] if not a.startswith(("hydra.sweep.dir=", "hydra/launcher="))]
    # Quoted: a path with a space, a comma, '=' or non-ASCII letters is not a bare value in Hydra's grammar.
    sys.argv = ["fsmc-lab", "--multirun", *base, f"hydra.sweep.dir={quote_override_value(str(sweep_dir))}",
                f"hydra/launcher={launcher or state['launcher']}", "hydra/sweeper=fsmc_resume"]
    try:
        workers = forked_worker_count(sys.argv[2:])
    except UsageError as err:
        fail(str(err))
    try:
        launch_sweep(workers)
    finally:
        stop_workers()
        release_directories()
    from fsmc_lab.experiment.sweeps import failure_message

    if failure_message():  # the sweep as a whole, earlier jobs included
        fail(failure_message(), 1)


def _find_runs(paths: list[Path], find_run_dirs) -> list[Path]:
    """The run directories at or under ``paths``; exits 2 naming a path that is missing, not a directory,
    or holds no run."""
    for path in paths:
        if not path.exists():
            fail(f"path {path} does not exist")
        if not path.is_dir():
            fail(f"{path}: not a directory (give run or sweep directories)")
    run_dirs = []
    for path in paths:
        try:
            found = find_run_dirs([path])
        except (FileNotFoundError, OSError) as err:
            fail(str(err).splitlines()[0])
        if not found:
            fail(f"{path}: no runs found (no directory with .hydra/, metrics.json or run.json at or under it)")
        run_dirs += [d for d in found if d not in run_dirs]
    return run_dirs


@app.command()
def reproduce(paths: list[Path] = typer.Argument(..., metavar="PATHS...",
                                                help="Run directories (or sweeps) to rerun.")) -> None:
    """Rerun runs from their saved config and seed; compare metrics.json and the time series bit for bit.

    Exit 0 when every run is identical, 1 with a readable diff otherwise.
    """
    from fsmc_lab.report import find_run_dirs
    from fsmc_lab.store.runs import REPRODUCE_FILES, DamagedRunError, check_run_files, reproduce_run

    run_dirs = _find_runs(paths, find_run_dirs)
    for run_dir in run_dirs:  # every file read before anything is rerun
        try:
            check_run_files(run_dir, required=REPRODUCE_FILES, read_timeseries=True)
        except DamagedRunError as err:
            fail(str(err))
    all_identical = True
    with step_progress("reproducing") as step:
        for n, run_dir in enumerate(run_dirs):
            step(n, len(run_dirs), str(run_dir))
            all_identical = _reproduce_one(run_dir, reproduce_run) and all_identical
        step(len(run_dirs), len(run_dirs), "done")
    raise typer.Exit(0 if all_identical else 1)


def _reproduce_one(run_dir: Path, reproduce_run) -> bool:
    """Rerun one run and print whether it is identical (True) or how it differs (False)."""
    from omegaconf.errors import OmegaConfBaseException

    from fsmc_lab.config.build import ConfigError
    from fsmc_lab.store.runs import DamagedRunError

    try:
        outcome = reproduce_run(run_dir)
    except (FileNotFoundError, DamagedRunError) as err:
        fail(str(err).splitlines()[0])
    except (ConfigError, OmegaConfBaseException, AttributeError, KeyError, TypeError, ValueError) as err:
        detail = str(err).splitlines()[0] if str(err) else type(err).__name__
        fail(f"{run_dir / '.hydra' / 'config.yaml'}: cannot rebuild the run from it ({detail})")
    for note in outcome["provenance_notes"]:
        typer.echo(f"  warning: {note}")
    if outcome["identical"]:
        typer.echo(f"identical: {run_dir}")
        return True
    typer.echo(f"DIFFERENT: {run_dir}")
    for key, stored, now in outcome["metric_diffs"]:
        typer.echo(f"  metric {key}: stored {stored!r}, now {now!r}")
    if outcome["timeseries_diff"]:
        typer.echo(f"  timeseries: {outcome['timeseries_diff']}")
    return False


#: reproduce-papers' experiments at a time: the CPUs, at most 4 (each process holds its sweep, ≈ 0.3–0.5 GB).
SUITE_JOBS = max(1, min(4, os.cpu_count() or 1))


def invoke_in_process(arguments: list[str]) -> int:
    """``fsmc-lab ARGUMENTS`` in this process: reproduce-papers' sweeps (a module-level function, so that the
    processes that sweep experiments at a time receive it by name)."""
    from fsmc_lab.report.papers import in_process_invoke

    return in_process_invoke(app)(arguments)


@app.command("reproduce-papers")
def reproduce_papers_command(
        only: list[str] | None = typer.Option(None, "--only", help="Paper key(s): file stems of reports/papers/."),
        launcher: str = typer.Option("basic", help="Hydra launcher of each experiment's sweep. basic: --jobs "
                                     "experiments at a time, each sweeping its jobs one after the other; joblib (or "
                                     "another): one experiment at a time, its launcher running the jobs in parallel."),
        jobs: int = typer.Option(SUITE_JOBS, "--jobs", "-j", min=1, help="Experiments swept at a time with the basic "
                                 "launcher, each in a process of its own (default: the CPUs, at most 4)."),
        no_run: bool = typer.Option(False, "--no-run", help="Rewrite reports from existing sweeps only."),
        sweeps_dir: Path | None = typer.Option(None, "--sweeps-dir", help="Where the sweeps go, one directory "
                                               "per experiment (default: multirun/papers/)."),
        out_dir: Path | None = typer.Option(None, "--out-dir", help="Where the reports and the index are written "
                                            "(default: reports/, the committed ones).")) -> None:
    """Run every paper's experiments and regenerate every report in reports/ and the index reports/README.md."""
    from fsmc_lab.report.papers import load_registry, reproduce_papers
    from fsmc_lab.report.registry import REGISTRY_DIR
    from fsmc_lab.store.runs import PROJECT_ROOT

    if not (PROJECT_ROOT / "pyproject.toml").is_file() or not REGISTRY_DIR.is_dir():
        fail(f"reproduce-papers works in a source checkout of fsmc-lab (it sweeps into multirun/papers/ and "
             f"rewrites reports/, which are not installed with the package; no {REGISTRY_DIR}): clone the "
             "repository and run it there after `pip install -e .`")
    try:
        registry = load_registry()
    except (FileNotFoundError, ValueError) as err:  # RegistryError: a registry file breaks its format
        fail(str(err))
    for name in only or []:
        if name not in registry:
            fail(f"--only {name}: unknown paper; allowed: {', '.join(registry)}")
    if not no_run:
        from fsmc_lab.experiment.launch import check_launcher_name
        from fsmc_lab.experiment.validation import UsageError

        try:
            check_launcher_name(launcher)
        except UsageError as err:
            fail(str(err))
    sweeps_root = sweeps_dir.resolve() if sweeps_dir else PROJECT_ROOT / "multirun" / "papers"
    if no_run:
        missing = [sweeps_root / experiment for name, entry in registry.items() if not only or name in only
                   for experiment in entry["experiments"] if not (sweeps_root / experiment / "multirun.yaml").is_file()]
        if missing:
            fail(f"--no-run: no sweep {missing[0]} ({len(missing)} of the selected papers' sweeps are missing; a "
                 "fresh checkout has none): run `fsmc-lab reproduce-papers` without --no-run first")
        from fsmc_lab.report import find_run_dirs
        from fsmc_lab.store.runs import DamagedRunError, check_run_files

        for name, entry in registry.items():
            if only and name not in only:
                continue
            for run_dir in _find_runs([sweeps_root / experiment for experiment in entry["experiments"]],
                                      find_run_dirs):
                try:
                    check_run_files(run_dir)
                except DamagedRunError as err:
                    fail(str(err))
    try:
        index = reproduce_papers(only=only, launcher=launcher, run=not no_run, sweeps_root=sweeps_root,
                                 out_dir=out_dir.resolve() if out_dir else None, invoke=invoke_in_process,
                                 echo=lambda line: typer.echo(line, err=True), at_once=jobs)
    except KeyboardInterrupt:
        fail(f"interrupted: the sweeps under way in {sweeps_root} are left incomplete (`fsmc-lab resume "
             f"{sweeps_root}/EXPERIMENT` finishes one); the reports were not rewritten", code=130)
    except RuntimeError as err:  # an experiment's sweep failed (its own errors were printed above)
        fail(str(err).splitlines()[0], code=1)
    except (FileNotFoundError, ValueError) as err:
        fail(str(err).splitlines()[0])
    except OSError as err:
        fail(f"cannot write {err.filename or 'the reports'}: {err.strerror or err}")
    typer.echo(f"index: {index}")


# --------------------------------------------------------------------------- finding and comparing runs
FORMATS = {"runs": ("table", "json", "csv"), "diff": ("md", "json")}


def _check_format(command: str, value: str) -> None:
    if value not in FORMATS[command]:
        fail(f"--format {value}: unknown format; allowed: {', '.join(FORMATS[command])}")


@app.command("runs")
def runs_command(
        paths: list[Path] | None = typer.Argument(None, metavar="[PATHS]...",
                                                 help="Run or sweep directories, or any parent of them "
                                                 "(default: outputs/ and multirun/ here)."),
        where: list[str] | None = typer.Option(None, "--where", "-w", help="KEY=VALUE (or !=, <, <=, >, >=) on "
                                               "a config key (controller=fsmc1 is the controller's name), a tag "
                                               "(tags=baseline, note=...), a metric or status; repeat to AND. "
                                               "Numbers are SI (m, s, N) unless they carry a unit: "
                                               "tangential_error_rms<0.035mm."),
        sort: str | None = typer.Option(None, "--sort", "-s", help="Metric, config key or field to sort by "
                                        "(ascending; runs without it last)."),
        descending: bool = typer.Option(False, "--desc", help="Sort descending."),
        limit: int | None = typer.Option(None, "--limit", "-n", min=1, help="Show the first N runs only."),
        output_format: str = typer.Option("table", "--format", "-f", help="table, json or csv.")) -> None:
    """Every run under PATHS, one row each: status, start, commit, overrides, tags, main metrics.

    Examples: `fsmc-lab runs`; `fsmc-lab runs multirun --where controller=fsmc2 --sort force_sse`;
    `fsmc-lab runs --where tags=baseline --format json`.
    """
    from fsmc_lab.store import catalog

    _check_format("runs", output_format)
    try:
        filters = [catalog.parse_filter(text) for text in where or []]
        if paths:
            roots = list(paths)
        else:
            roots = [Path(name) for name in catalog.DEFAULT_ROOTS if Path(name).is_dir()]
        runs = catalog.select(catalog.load_catalog(roots), filters)
        if sort:
            runs = catalog.sort_runs(runs, sort, descending=descending)
    except (FileNotFoundError, catalog.CatalogError) as err:
        fail(str(err))
    runs = runs[:limit] if limit else runs
    if output_format == "json":
        typer.echo(catalog.as_json(runs))
    elif output_format == "csv":
        typer.echo(catalog.as_csv(runs), nl=False)
    elif runs:
        typer.echo(catalog.format_table(runs), nl=False)
    else:
        typer.echo("no runs" + (f" matching {' '.join(where)}" if where else "") + " under "
                   + (", ".join(map(str, paths)) if paths else "outputs/ or multirun/"), err=True)


@app.command("diff")
def diff_command(run_a: Path = typer.Argument(..., metavar="RUN_A", help="A run (or a sweep) directory."),
                 run_b: Path = typer.Argument(..., metavar="RUN_B", help="Another run (or sweep) directory."),
                 output_format: str = typer.Option("md", "--format", "-f", help="md or json.")) -> None:
    """The config keys that differ between two runs, and every metric with delta = b − a.

    Two sweeps are compared job by job, matched on the overrides that vary within them.
    """
    from fsmc_lab.store import catalog, rundiff

    _check_format("diff", output_format)
    for path in (run_a, run_b):
        if not path.exists():
            fail(f"path {path} does not exist")
    try:
        result = rundiff.diff_paths(run_a, run_b)
    except (FileNotFoundError, catalog.CatalogError) as err:
        fail(str(err))
    if output_format == "json":
        typer.echo(json.dumps(catalog.json_safe(result), indent=2, default=str))
    else:
        typer.echo(rundiff.diff_markdown(result), nl=False)


@app.command("tag")
def tag_command(path: Path = typer.Argument(..., metavar="PATH",
                                            help="A run directory, or a sweep (tags every run in it)."),
                tags: list[str] | None = typer.Argument(None, metavar="[TAGS]...", help="key=value, or a bare label; "
                                                        "a note is note=\"text\"."),
                remove: list[str] | None = typer.Option(None, "--remove", "-r", help="Tag key to remove.")) -> None:
    """Tag runs after the fact (stored in tags.json in each run directory; `runs` shows and filters them)."""
    from fsmc_lab.store import catalog

    if not path.exists():
        fail(f"path {path} does not exist")
    try:
        parsed = dict(catalog.parse_tag(text) for text in tags or [])
        run_dirs = catalog.find_run_dirs([path])
    except (FileNotFoundError, catalog.CatalogError) as err:
        fail(str(err))
    if not run_dirs:
        fail(f"{path}: no run directory here or below")
    try:
        for run_dir in run_dirs:  # every tags.json read before any is written
            catalog.read_tags(run_dir, strict=True)
        if remove:
            catalog.check_removable(run_dirs, remove)
    except catalog.CatalogError as err:
        fail(str(err))
    if not parsed and not remove:
        for run_dir in run_dirs:
            typer.echo(f"{run_dir}: {catalog.describe_tags(catalog.read_run(run_dir).tags) or '(no tags)'}")
        return
    for run_dir in run_dirs:
        try:
            catalog.set_tags(run_dir, parsed, remove or [])
        except OSError as err:
            fail(write_failure(err, run_dir / catalog.TAGS_FILE), 1)
        typer.echo(f"{run_dir}: {catalog.describe_tags(catalog.read_run(run_dir).tags) or '(no tags)'}")


export_app = typer.Typer(no_args_is_help=True, help="Export runs to other tools (MLflow).")
app.add_typer(export_app, name="export")


@export_app.command("mlflow")
def export_mlflow_command(
        paths: list[Path] = typer.Argument(..., metavar="PATHS...",
                                           help="Run or sweep directories, or any parent of them."),
        tracking_uri: str | None = typer.Option(None, "--tracking-uri", help="MLflow tracking URI (default: "
                                                "$MLFLOW_TRACKING_URI, else sqlite:///mlflow.db here)."),
        experiment: str | None = typer.Option(None, "--experiment", help="MLflow experiment (default: the runs' "
                                              "+experiment, else fsmc-lab).")) -> None:
    """Log each run's config (params), metrics, tags and files, and each sweep's report plots, to MLflow.

    Needs the optional extra: pip install -e ".\\[mlflow]". Browse with `mlflow ui --backend-store-uri URI`.
    """
    from fsmc_lab.report.mlflow_export import ExportError, export
    from fsmc_lab.report.mlflow_export import tracking_uri as resolve_uri

    for path in paths:
        if not path.exists():
            fail(f"path {path} does not exist")
    try:
        done = export(paths, uri=tracking_uri, experiment=experiment, echo=typer.echo)
    except (ExportError, FileNotFoundError) as err:
        fail(str(err).splitlines()[0])
    uri = resolve_uri(tracking_uri)
    typer.echo(f"{len(done)} run(s) in {uri}; browse them with: mlflow ui --backend-store-uri {uri}")

