"""Offline viewer launcher: opens the ``recording.rrd`` files of runs and sweeps in the Rerun viewer.

With a display the native viewer starts (``rerun FILE...``); without one (or with ``web=True``) the
rerun binary serves its bundled web viewer from this machine, bound to 127.0.0.1 only, and a browser
opens the printed URL. Nothing is fetched from the network.

The ``rerun`` console script is a Python wrapper that starts the real binary as a child which outlives
it (shared/STACK.md), so the server is started in its own process group and stopped by ending the group;
:func:`stop_viewer` then checks that its ports are closed.
"""

from __future__ import annotations

import contextlib
import importlib.util
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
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


def disable_analytics(binary: str | None = None) -> None:
    """``rerun analytics disable``, so the viewer neither prompts nor reports; failures are ignored."""
    try:
        subprocess.run([binary or rerun_binary(), "analytics", "disable"], stdin=subprocess.DEVNULL,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=30, check=False)
    except (OSError, subprocess.SubprocessError):
        pass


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
                     ) -> tuple[subprocess.Popen, str]:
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

    The process leads its own process group: stop it with :func:`stop_viewer`. Raises ``RuntimeError``
    if the server exits or stays silent before it serves (e.g. a port already taken).
    """
    command = [rerun_binary(), "--serve-web", "--bind", BIND_ADDRESS, "--web-viewer-port", str(web_port),
               "--port", str(port), *map(str, files)]
    proc = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=output, stderr=output,
                            start_new_session=True)
    deadline = time.monotonic() + ready_timeout
    while not _http_ok(web_port):
        if proc.poll() is not None:
            raise RuntimeError(f"rerun exited with code {proc.returncode} before serving on port {web_port} "
                               f"(port taken?): {' '.join(command)}")
        if time.monotonic() > deadline:
            stop_viewer(proc)
            raise RuntimeError(f"rerun web viewer did not answer on port {web_port} within {ready_timeout:g} s")
        time.sleep(0.1)
    if proc.poll() is not None:  # something else answered on web_port and rerun could not bind it
        raise RuntimeError(f"rerun exited with code {proc.returncode}; is port {web_port} already in use?")
    return proc, web_viewer_url(port, web_port)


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


def view(paths: list[Path], *, web: bool | None = None, port: int = DEFAULT_GRPC_PORT,
         web_port: int = DEFAULT_WEB_PORT) -> int:
    """Open every recording under ``paths`` in the Rerun viewer; returns the exit code.

    Parameters
    ----------
    paths : list of Path
        Run directories, sweep directories (searched recursively for ``recording.rrd``) or ``.rrd`` files.
    web : bool, optional
        True: serve the web viewer; False: native viewer; None: native if a display is available.
    port : int
        gRPC proxy port of the served viewer (rerun ``--port``).
    web_port : int
        HTTP port of the web viewer page (rerun ``--web-viewer-port``).

    The web viewer runs until Ctrl-C, then its process group is ended and its ports checked closed.
    """
    files = find_recordings(paths)
    binary = rerun_binary()
    disable_analytics(binary)
    if web is False or (web is None and has_display()):
        try:
            return subprocess.run([binary, *map(str, files)], check=False).returncode
        except KeyboardInterrupt:
            return 130
    with _interrupt_on_signals():
        proc, url = start_web_viewer(files, port, web_port, output=None)
        try:
            print(f"Rerun web viewer ({len(files)} recording{'s' if len(files) != 1 else ''}): {url}", flush=True)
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
