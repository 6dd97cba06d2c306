"""Offline viewer launcher: opens the ``recording.rrd`` files of runs and sweeps in the Rerun viewer.

With a display the native viewer starts (``rerun FILE...``); without one (or with ``web=True``) the
rerun binary serves its bundled web viewer from this machine, bound to 127.0.0.1 only, and a browser
opens the printed URL. Nothing is fetched from the network.

The ``rerun`` console script is a Python wrapper that starts the real binary as a child which outlives
it, so the server is started in its own process group and stopped by ending the group;
:func:`stop_viewer` then checks that its ports are closed.

The served viewer has two ports: the web page (HTTP, ``--web-viewer-port``, default 9090) and the gRPC
proxy that streams the recordings to the page (``--port``, default 9876). A default port that is taken
is replaced by a free one; a port asked for explicitly must be free.

Rerun keeps an analytics config (``analytics.json``) and pending events under the XDG config and data
directories of the user. The viewer runs with a private pair in a temporary directory, analytics off,
removed when it stops: nothing is written under the user's home.

The server is started without files, and the recordings are then sent to its gRPC proxy by the rerun
SDK (:func:`push_recordings`, which keeps each file's recording and blueprint ids). Given the files on
its command line (or on stdin), the rerun 0.41 server keeps one thread busy for as long as it runs
(30–40 % of a core idle on this machine, more under load: a poll loop in
``re_log_channel::LogReceiverSet::recv``/``is_empty``, no system calls); started without files and fed
over gRPC it idles at 0 %.
"""

from __future__ import annotations

import contextlib
import importlib.util
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request
import warnings
from collections.abc import Iterable, Sequence
from pathlib import Path
from urllib.parse import quote

#: File name of a run's recording inside its run directory.
RECORDING_NAME = "recording.rrd"
#: Loopback only: the rerun binary binds 0.0.0.0 unless told otherwise.
BIND_ADDRESS = "127.0.0.1"
#: Rerun's own defaults: gRPC proxy port (``--port``) and web viewer HTTP port (``--web-viewer-port``).
DEFAULT_GRPC_PORT = 9876
DEFAULT_WEB_PORT = 9090
#: Seconds to wait for the web viewer to answer, and for a stopped one to close its ports.
READY_TIMEOUT_S = 20.0
STOP_TIMEOUT_S = 3.0


def find_recordings(paths: Iterable[str | Path]) -> list[Path]:
    """Every ``recording.rrd`` under the given run or sweep directories, plus ``.rrd`` files given directly.

    Raises ``FileNotFoundError`` naming the first path that does not exist or holds no recording.
    """
    found: list[Path] = []
    for path in map(Path, paths):
        if path.is_file():
            if path.suffix != ".rrd":
                raise FileNotFoundError(f"{path}: not a rerun recording (.rrd)")
            matches = [path]
        elif path.is_dir():
            matches = sorted(path.rglob(RECORDING_NAME))
            if not matches:
                raise FileNotFoundError(f"{path}: no {RECORDING_NAME} in this directory or below")
        else:
            raise FileNotFoundError(f"{path}: no such file or directory")
        found += [m.resolve() for m in matches]
    if not found:
        raise FileNotFoundError("no recording given")
    return list(dict.fromkeys(found))  # drop duplicates, keep order


def rerun_binary() -> str:
    """The rerun executable of this environment.

    The real binary shipped in the ``rerun_cli`` package comes first (``RERUN_CLI_PATH`` overrides it,
    as in the wrapper): a process we start directly is one we can stop and reap. Then the ``rerun``
    wrapper script beside ``sys.executable``, then the one on PATH.
    """
    exe = ".exe" if sys.platform == "win32" else ""
    candidates = [os.environ.get("RERUN_CLI_PATH")]
    spec = importlib.util.find_spec("rerun_cli")
    if spec is not None and spec.submodule_search_locations:
        candidates += [str(Path(loc) / f"rerun{exe}") for loc in spec.submodule_search_locations]
    candidates += [str(Path(sys.executable).parent / f"rerun{exe}"), shutil.which("rerun")]
    for candidate in candidates:
        if candidate and Path(candidate).is_file() and os.access(candidate, os.X_OK):
            return candidate
    raise FileNotFoundError("rerun executable not found (install rerun-sdk in this environment)")


class PortError(ValueError):
    """A port that is out of range or already taken (one-line message naming the option and the port)."""


@contextlib.contextmanager
def private_rerun_environment():
    """Environment for a rerun process: private XDG config and data directories, analytics off.

    Rerun finds its analytics config at ``$XDG_CONFIG_HOME/rerun/analytics.json`` and keeps pending
    events under ``$XDG_DATA_HOME/rerun/analytics/`` (the ``directories`` crate's ``ProjectDirs``);
    without them it writes both under the home directory on first start. The directories live in a
    temporary directory that is removed on exit.
    """
    with tempfile.TemporaryDirectory(prefix="fsmc-lab-rerun-") as tmp:
        config_dir, data_dir = Path(tmp) / "config", Path(tmp) / "data"
        (config_dir / "rerun").mkdir(parents=True)
        (data_dir / "rerun").mkdir(parents=True)
        config_file = config_dir / "rerun" / "analytics.json"
        config_file.write_text(json.dumps({
            "analytics_enabled": False, "analytics_id": "fsmc-lab-viewer", "metadata": {},
            "config_file_path": str(config_file), "data_dir_path": str(data_dir / "rerun" / "analytics")}))
        # RUST_LOG=warn: rerun's start-up lines (which print a localhost URL) give way to ours.
        yield {"RUST_LOG": "warn", **os.environ, "XDG_CONFIG_HOME": str(config_dir), "XDG_DATA_HOME": str(data_dir)}


def port_is_free(port: int, host: str = BIND_ADDRESS) -> bool:
    """Whether a TCP server could bind ``host:port`` now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        try:
            sock.bind((host, port))
        except OSError:
            return False
    return True


def free_port(host: str = BIND_ADDRESS, avoid: Iterable[int] = ()) -> int:
    """A port the operating system says is free on ``host`` (and not one of ``avoid``)."""
    avoid = set(avoid)
    while True:
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
            sock.bind((host, 0))
            port = sock.getsockname()[1]
        if port not in avoid:
            return port


def choose_ports(web_port: int | None = None, grpc_port: int | None = None) -> tuple[int, int]:
    """(web page port, gRPC port): the ones asked for, else the defaults, else free ones.

    Raises :class:`PortError` for a port outside 1–65535, two equal ports, or a port asked for that is
    already taken.
    """
    chosen: dict[str, int] = {}
    for option, asked, default in (("--web-port", web_port, DEFAULT_WEB_PORT),
                                   ("--grpc-port", grpc_port, DEFAULT_GRPC_PORT)):
        if asked is not None:
            if not 1 <= asked <= 65535:
                raise PortError(f"{option} {asked}: not a TCP port; allowed: 1-65535")
            if asked in chosen.values():
                raise PortError(f"{option} {asked}: the same port as the other one; the web page and the "
                                "gRPC proxy need two ports")
            if not port_is_free(asked):
                raise PortError(f"{option} {asked}: already in use on {BIND_ADDRESS}; choose another port, "
                                f"or leave {option} out to use a free one")
            chosen[option] = asked
        elif default not in chosen.values() and port_is_free(default):
            chosen[option] = default
        else:
            chosen[option] = free_port(avoid=chosen.values())
    return chosen["--web-port"], chosen["--grpc-port"]


def has_display() -> bool:
    """Whether a native window can open (an X11 or Wayland display; macOS and Windows always)."""
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def web_viewer_url(port: int, web_port: int) -> str:
    """URL of the served web viewer, pointed at the gRPC proxy that holds the recordings.

    Rerun prints the same URL with ``localhost``; 127.0.0.1 avoids a browser trying ::1 first (the
    server listens on IPv4 loopback only).

    >>> web_viewer_url(9876, 9090)
    'http://127.0.0.1:9090/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A9876%2Fproxy'
    """
    proxy = f"rerun+http://{BIND_ADDRESS}:{port}/proxy"
    return f"http://{BIND_ADDRESS}:{web_port}/?url={quote(proxy, safe='')}"


def _port_open(port: int, host: str = BIND_ADDRESS) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.settimeout(0.5)
        return sock.connect_ex((host, port)) == 0


def _http_ok(port: int) -> bool:
    try:
        with urllib.request.urlopen(f"http://{BIND_ADDRESS}:{port}/", timeout=2) as response:
            return response.status == 200
    except (urllib.error.URLError, OSError):
        return False


def start_web_viewer(files: Sequence[str | Path], port: int = DEFAULT_GRPC_PORT, web_port: int = DEFAULT_WEB_PORT,
                     *, output=subprocess.DEVNULL, ready_timeout: float = READY_TIMEOUT_S,
                     env: dict | None = None) -> tuple[subprocess.Popen, str]:
    """Serve ``files`` in the web viewer and return (process, URL) once the page answers.

    Parameters
    ----------
    files : sequence of path
        ``.rrd`` files to load.
    port : int
        gRPC proxy port (rerun ``--port``) that streams the recordings to the page.
    web_port : int
        HTTP port of the web viewer page (rerun ``--web-viewer-port``).
    output : file, int or None
        Where the server's log lines go (``subprocess`` convention; None = this process's streams).
    ready_timeout : float
        Seconds to wait for HTTP 200 from the page, s.
    env : dict, optional
        Environment of the server (see :func:`private_rerun_environment`); default: this process's.

    The process leads its own process group: stop it with :func:`stop_viewer`. Raises ``RuntimeError``
    if the server exits or stays silent before it serves (e.g. a port already taken).
    """
    command = [rerun_binary(), "--serve-web", "--bind", BIND_ADDRESS, "--web-viewer-port", str(web_port),
               "--port", str(port)]
    proc = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=output, stderr=output,
                            start_new_session=True, env=env)
    deadline = time.monotonic() + ready_timeout
    while not (_http_ok(web_port) and _port_open(port)):
        if proc.poll() is not None:
            raise RuntimeError(f"rerun exited with code {proc.returncode} before serving on port {web_port} "
                               f"(port taken?): {' '.join(command)}")
        if time.monotonic() > deadline:
            stop_viewer(proc)
            raise RuntimeError(f"rerun web viewer did not answer on port {web_port} within {ready_timeout:g} s")
        time.sleep(0.1)
    if proc.poll() is not None:  # something else answered on web_port and rerun could not bind it
        raise RuntimeError(f"rerun exited with code {proc.returncode}; is port {web_port} already in use?")
    try:
        push_recordings(files, port)
    except BaseException:
        stop_viewer(proc)
        raise
    return proc, web_viewer_url(port, web_port)


def push_recordings(files: Sequence[str | Path], port: int, timeout: float = READY_TIMEOUT_S) -> None:
    """Send ``.rrd`` files to the gRPC proxy on ``port``, each with its own recording and blueprint ids.

    The SDK's importer streams every store of a file (recording and blueprint) as it is in the file;
    the sending stream takes the file's application and recording id so that it adds no store of its own.
    """
    import rerun as rr
    from rerun.chunk import RrdReader

    url = f"rerun+http://{BIND_ADDRESS}:{port}/proxy"
    for path in map(str, files):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "no footer/manifest" for files of older fsmc-lab versions
            entries = RrdReader(path).recordings()
        application_id, recording_id = ((entries[0].application_id, entries[0].recording_id) if entries
                                        else ("fsmc-lab", None))
        stream = rr.RecordingStream(application_id, recording_id=recording_id, send_properties=False)
        stream.connect_grpc(url)
        try:
            stream.log_file_from_path(path)
            stream.flush(timeout_sec=timeout)
        finally:
            stream.disconnect()


def _ports_of(proc: subprocess.Popen) -> list[int]:
    """The ports a viewer command was started with (``--port`` and ``--web-viewer-port``)."""
    args = [str(a) for a in proc.args] if isinstance(proc.args, (list, tuple)) else []
    return [int(args[i + 1]) for i, a in enumerate(args[:-1]) if a in ("--port", "--web-viewer-port")]


def _signal_group(pgid: int, sig: int) -> None:
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def _wait_stopped(proc: subprocess.Popen, ports: list[int], timeout: float) -> bool:
    """Whether the process has exited and its ports refuse connections within ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while proc.poll() is None or any(_port_open(p) for p in ports):
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


def stop_viewer(proc: subprocess.Popen, timeout: float = STOP_TIMEOUT_S) -> None:
    """End the viewer's process group and wait until the process has exited and its ports are closed.

    SIGINT first, as Ctrl-C would (the wrapper script, if that is what runs, then reaps the binary), then
    SIGTERM (a process that inherited SIGINT ignored ignores it too), then SIGKILL; ``timeout`` s each.
    The ports are checked because the real binary may outlive the wrapper. Raises ``RuntimeError`` if a
    port still accepts connections after SIGKILL.
    """
    pgid = proc.pid  # start_new_session=True: the process leads its own group
    ports = _ports_of(proc)
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        _signal_group(pgid, sig)
        if _wait_stopped(proc, ports, timeout):
            return
    raise RuntimeError(f"rerun viewer (process group {pgid}) still runs or listens on port(s) {ports}")


def view(paths: list[Path], *, web: bool | None = None, port: int | None = None,
         web_port: int | None = None) -> int:
    """Open every recording under ``paths`` in the Rerun viewer; returns the exit code.

    Parameters
    ----------
    paths : list of Path
        Run directories, sweep directories (searched recursively for ``recording.rrd``) or ``.rrd`` files.
    web : bool, optional
        True: serve the web viewer; False: native viewer; None: native if a display is available.
    port : int, optional
        gRPC proxy port of the served viewer (rerun ``--port``); default 9876, or a free port if taken.
    web_port : int, optional
        HTTP port of the web viewer page (rerun ``--web-viewer-port``); default 9090, or a free port.

    The web viewer runs until Ctrl-C (or SIGTERM), then its process group is ended and its ports checked
    closed. Raises :class:`PortError` for a bad or taken port, ``FileNotFoundError`` for no recording.
    """
    files = find_recordings(paths)
    binary = rerun_binary()
    native = web is False or (web is None and has_display())
    if not native:
        web_port, port = choose_ports(web_port, port)
    with private_rerun_environment() as env:
        if native:
            try:
                return subprocess.run([binary, *map(str, files)], check=False, env=env).returncode
            except KeyboardInterrupt:
                return 130
        return _serve(files, port, web_port, env)


def _serve(files: list[Path], port: int, web_port: int, env: dict) -> int:
    with _interrupt_on_signals():
        proc, url = start_web_viewer(files, port, web_port, output=None, env=env)
        try:
            print(f"Rerun web viewer ({len(files)} recording{'s' if len(files) != 1 else ''}) on "
                  f"{BIND_ADDRESS}, page port {web_port}, gRPC port {port}:", flush=True)
            print(url, flush=True)
            print("Press Ctrl-C to stop.", flush=True)
            while proc.poll() is None:
                time.sleep(0.5)
        except KeyboardInterrupt:
            pass
        finally:
            stop_viewer(proc)
    return 0 if proc.returncode in (0, 130, -signal.SIGINT, -signal.SIGTERM, -signal.SIGKILL) else int(proc.returncode)


@contextlib.contextmanager
def _interrupt_on_signals():
    """Turn SIGTERM (and SIGINT, even if this process inherited it ignored) into KeyboardInterrupt.

    The server runs in its own session, so no signal reaches it unless we pass it on: without this, a
    ``kill`` of this process (or a Ctrl-C while started in the background) would leave it serving.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = {sig: signal.signal(sig, interrupt) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
