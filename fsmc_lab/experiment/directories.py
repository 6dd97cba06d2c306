"""Run and sweep directories: one owner at a time, and never one run's metrics beside another run's config.

Before Hydra writes anything into a run or sweep directory, :class:`DirectoryGuard` (a Hydra callback
named in ``conf/config.yaml``, main process only) claims it:

1. **Lock.** ``DIR/.fsmc-lab.lock`` holds the owner's pid, host and start time under an exclusive
   ``flock`` (filelock's); a second run or sweep into ``DIR`` is refused while the owner lives. The kernel drops the
   ``flock`` when the owner dies, even by SIGKILL, so a lock file left behind is recognised as stale (its
   pid is named) and taken over. The lock file is removed when the owner ends.
2. **No mixing.** A directory that already holds a run or a sweep (``.hydra/``, ``run.json``,
   ``metrics.json``, ``multirun.yaml``, job directories …) is refused: Hydra would otherwise write the new
   ``.hydra/config.yaml`` beside the old ``metrics.json``, and a killed rerun would show the old numbers
   under the new config. ``fsmc-lab run --move-existing`` moves the earlier result aside to
   ``DIR.old-<UTC time>`` first. ``fsmc-lab resume`` reuses its sweep directory by design (lock only).

The launcher's worker count (``hydra.launcher.n_jobs``) is checked here as well, before the sweep directory
exists. ``flock`` is exclusive across the processes of one machine; on a network file system shared by
several hosts it is only as reliable as the file system's own locking.

Outer layer (imports Hydra): imported by Hydra through the config and by the commands that need it.
"""

from __future__ import annotations

import atexit
import json
import os
import re
import signal
import socket
import sys
from datetime import datetime, timezone
from pathlib import Path

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from fsmc_lab.store.runs import METRICS_FILE, RECORDING_FILE, RUN_FILE, TIMESERIES_FILE

LOCK_FILE = ".fsmc-lab.lock"
#: Entries that mark a directory as holding a run (or, ``multirun.yaml``, a sweep).
RESULT_MARKERS = (".hydra", RUN_FILE, METRICS_FILE, TIMESERIES_FILE, RECORDING_FILE, "multirun.yaml")
#: Set to "1" by ``fsmc-lab run --move-existing`` for the callback (same process); ``RESUME_ENV`` by resume.
MOVE_EXISTING_ENV = "FSMC_LAB_MOVE_EXISTING"
#: The job numbers ``fsmc-lab resume`` reruns (comma-separated); its sweep directory is reused.
RESUME_ENV = "FSMC_LAB_RESUME_JOBS"


class DirectoryError(Exception):
    """A run or sweep directory that cannot be used: in use, holding an earlier result, not writable."""


def previous_results(directory: Path) -> list[str]:
    """What in ``directory`` belongs to an earlier run or sweep (empty when nothing does)."""
    directory = Path(directory)
    if not directory.is_dir():
        return []
    found = [name for name in RESULT_MARKERS if (directory / name).exists()]
    jobs = [p for p in directory.iterdir()
            if p.is_dir() and p.name.isdigit() and any((p / m).exists() for m in RESULT_MARKERS)]
    if jobs:
        found.append(f"{len(jobs)} job director{'y' if len(jobs) == 1 else 'ies'}")
    return found


def read_lock(path: Path) -> dict:
    """The owner recorded in a lock file ({} when it is empty or unreadable)."""
    try:
        owner = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return {}
    return owner if isinstance(owner, dict) else {}


def describe_owner(owner: dict) -> str:
    if not owner:
        return "another process"
    return f"pid {owner.get('pid')} on {owner.get('host')} (since {owner.get('started')})"


class DirectoryLock:
    """An exclusive lock on a directory: ``DIR/.fsmc-lab.lock`` under ``flock``, naming its owner.

    Parameters
    ----------
    directory : Path
        The run or sweep directory (created, with its parents, by :meth:`acquire`).
    """

    def __init__(self, directory: Path) -> None:
        self.directory = Path(directory)
        self.path = self.directory / LOCK_FILE
        self._lock = None

    def acquire(self) -> dict | None:
        """Take the lock; return the owner of a stale lock file taken over (None if there was none).

        Raises :class:`DirectoryError` if another live process holds it or the directory is not writable.
        """
        from filelock import FileLock, Timeout

        try:
            self.directory.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise DirectoryError(f"{self.directory}: cannot create the directory ({err.strerror or err})") from None
        # filelock's flock, no soft fallback: a lock file left by a SIGKILLed owner must not block (the kernel
        # drops a flock with its owner; a soft lock would hold until the file is removed by hand).
        lock = FileLock(self.path, timeout=0, thread_local=False, fallback_to_soft=False)
        try:
            lock.acquire()
        except Timeout:
            raise DirectoryError(f"{self.directory} is in use by {describe_owner(read_lock(self.path))} "
                                 f"(lock file {self.path}): wait for it to end, or pick another "
                                 "directory") from None
        except OSError as err:
            raise DirectoryError(f"{self.directory}: not writable ({err.strerror or err})") from None
        try:
            left = self.path.read_bytes()  # held now: an owner note here is one whose process died
            stale = None
            if left.strip():
                try:
                    stale = json.loads(left)
                except ValueError:
                    stale = {}
                stale = stale if isinstance(stale, dict) else {}
            owner = {"pid": os.getpid(), "host": socket.gethostname(),
                     "started": datetime.now(timezone.utc).isoformat(timespec="seconds"),
                     "command": json.loads(os.environ.get("FSMC_LAB_COMMAND", "null")) or sys.argv}
            with open(self.path, "r+b") as note:  # another descriptor: closing it keeps the flock
                note.truncate(0)
                note.write((json.dumps(owner) + "\n").encode())
                note.flush()
                os.fsync(note.fileno())
        except BaseException:
            lock.release()
            raise
        self._lock = lock
        atexit.register(self.release)
        return stale

    def release(self) -> None:
        """Remove the lock file and drop the lock (idempotent)."""
        if self._lock is None:
            return
        lock, self._lock = self._lock, None
        try:
            self.path.unlink(missing_ok=True)  # while still holding it: no one can lock the old inode after us
        finally:
            lock.release()


def move_aside(directory: Path) -> Path:
    """Move everything in ``directory`` but its lock file to ``DIR.old-<UTC time>``; return that path."""
    directory = Path(directory)
    stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    target = directory.with_name(f"{directory.name}.old-{stamp}")
    n = 1
    while target.exists():
        target = directory.with_name(f"{directory.name}.old-{stamp}-{n}")
        n += 1
    target.mkdir()
    for entry in directory.iterdir():
        if entry.name != LOCK_FILE:
            os.replace(entry, target / entry.name)
    return target


#: ``DIR.old-<UTC time>`` (and ``-<n>`` when two fall in the same second), as :func:`move_aside` names them.
_MOVED_ASIDE = re.compile(r"\.old-(\d{8}T\d{6}Z)(?:-(\d+))?")


def moved_aside(directory: Path) -> list[Path]:
    """The earlier results :func:`move_aside` moved out of ``directory``, oldest first."""
    directory = Path(directory)
    found = []
    if directory.parent.is_dir():
        for entry in directory.parent.iterdir():
            match = _MOVED_ASIDE.fullmatch(entry.name[len(directory.name):]) \
                if entry.name.startswith(directory.name) else None
            if match and entry.is_dir():
                found.append(((match.group(1), int(match.group(2) or 0)), entry))
    return [entry for _, entry in sorted(found)]


def in_use(directory: Path) -> bool:
    """True when a live process holds the lock of ``directory`` (a run, a sweep or a resume into it)."""
    import fcntl

    try:
        fd = os.open(Path(directory) / LOCK_FILE, os.O_RDONLY)
    except FileNotFoundError:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    finally:
        os.close(fd)  # drops our probe lock with it
    return False


def remove_moved_aside(directory: Path, keep: int = 0) -> list[Path]:
    """Delete the results moved aside from ``directory`` except the ``keep`` newest; returns the deleted ones.

    One still in use (``fsmc-lab resume`` into it) is left alone."""
    import shutil

    old = moved_aside(directory)
    removed = []
    for entry in old[:max(0, len(old) - keep)]:
        if not in_use(entry):
            shutil.rmtree(entry)
            removed.append(entry)
    return removed


def claim(directory: Path, kind: str, *, move_existing: bool = False, reuse: bool = False,
          key: str = "the directory", option: str = "--move-existing") -> tuple[DirectoryLock, list[str]]:
    """Lock ``directory`` for a new ``kind`` ("run" or "sweep"); refuse or move aside an earlier result.

    Returns the held lock and notes for the user (a stale lock taken over, a result moved aside).
    ``reuse`` (resume) keeps what is there. Raises :class:`DirectoryError`.
    """
    lock = DirectoryLock(directory)
    stale = lock.acquire()
    notes = []
    if stale is not None:
        notes.append(f"took over the stale lock of {describe_owner(stale)}, which is no longer running")
    try:
        found = [] if reuse else previous_results(directory)
        if found:
            if not move_existing:
                held = "sweep" if "multirun.yaml" in found else "run"
                raise DirectoryError(f"{key}={directory} already holds a {held} ({', '.join(found)}): pick "
                                     f"another directory for the new {kind}, or pass {option} to move the old "
                                     f"{held} aside to {Path(directory).name}.old-<time>")
            notes.append(f"moved the earlier result in {directory} to {move_aside(directory)}")
    except BaseException:
        lock.release()
        raise
    return lock, notes


_HELD: list[DirectoryLock] = []


def held_directories() -> list[Path]:
    """The run and sweep directories this process holds, in the order it claimed them."""
    return [lock.directory for lock in _HELD]


def release_all() -> None:
    """Release every lock this process holds (the CLI calls it when a command ends)."""
    while _HELD:
        _HELD.pop().release()


def _terminate(signum, frame) -> None:  # noqa: ARG001
    raise SystemExit(128 + signum)  # unwinds through `finally` and atexit: the lock file is removed


def check_launcher(config: DictConfig) -> None:
    """Refuse launcher settings that would fail only after the sweep directory is written."""
    n_jobs = OmegaConf.select(config, "hydra.launcher.n_jobs", default=None)
    if n_jobs is None:
        return
    if isinstance(n_jobs, bool) or not isinstance(n_jobs, int) or n_jobs == 0:
        raise DirectoryError(f"hydra.launcher.n_jobs={n_jobs}: not a worker count; allowed: a positive "
                             f"integer (that many worker processes) or -1 (one per CPU core; -2 all but one, …)")


def _first_line(err: Exception) -> str:
    text = str(err).strip()
    return text.splitlines()[0] if text else type(err).__name__


def refuse(message: str) -> None:
    """One ``error:`` line and exit 2, from inside Hydra (``SystemExit`` passes Hydra's error reporting)."""
    print(f"error: {message}", file=sys.stderr, flush=True)
    raise SystemExit(2)


class DirectoryGuard(Callback):
    """Hydra callback (main process): claim the run or sweep directory before Hydra writes into it."""

    def __getstate__(self) -> dict:
        return {}  # launchers pickle callbacks with each job; locks stay in the main process

    def _claim(self, config: DictConfig, key: str, kind: str, reuse: bool = False) -> None:
        # Hydra turns an exception of a callback into a warning and goes on: every failure here must be a
        # refusal (SystemExit), or the run would start unguarded.
        from hydra.core.hydra_config import HydraConfig

        try:
            HydraConfig.instance().set_config(config)  # for ${hydra:...} in the directory; run_job sets it too
            directory = Path(str(OmegaConf.select(config, key, throw_on_resolution_failure=True)))
        except Exception as err:  # noqa: BLE001
            refuse(f"{key}: cannot be resolved ({_first_line(err)})")
        try:
            lock, notes = claim(directory, kind, move_existing=os.environ.get(MOVE_EXISTING_ENV) == "1",
                                reuse=reuse, key=key)
        except DirectoryError as err:
            refuse(str(err))
        except Exception as err:  # noqa: BLE001
            refuse(f"{key}={directory}: cannot be used ({type(err).__name__}: {_first_line(err)})")
        _HELD.append(lock)
        for note in notes:
            print(f"note: {note}", file=sys.stderr, flush=True)
        if signal.getsignal(signal.SIGTERM) is signal.SIG_DFL:
            try:
                signal.signal(signal.SIGTERM, _terminate)
            except ValueError:  # not the main thread
                pass

    def on_run_start(self, config: DictConfig, **kwargs) -> None:
        self._claim(config, "hydra.run.dir", "run")

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        try:
            check_launcher(config)
        except DirectoryError as err:
            refuse(str(err))
        except Exception as err:  # noqa: BLE001
            refuse(f"hydra.launcher: {_first_line(err)}")
        self._claim(config, "hydra.sweep.dir", "sweep", reuse=RESUME_ENV in os.environ)

    def on_run_end(self, config: DictConfig, **kwargs) -> None:
        release_all()

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        release_all()
