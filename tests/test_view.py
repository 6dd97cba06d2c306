"""``fsmc-lab view`` end to end, without a display, as the README shows it: the page is fetched over 127.0.0.1.

Each test starts the real command in its own process group with DISPLAY and WAYLAND_DISPLAY removed (so
the web viewer is served), HOME pointed at an empty directory and the XDG directories unset (so anything
rerun wrote under a home directory would show), waits (bounded) for the printed URL, fetches it, then
ends the group and checks the ports are closed.
"""

from __future__ import annotations

import os
import queue
import re
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.request
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fsmc_lab.cli.viewer import DEFAULT_WEB_PORT, choose_ports, rerun_binary, stop_viewer
from fsmc_lab.store.recording import read_recording_id, read_scalar_columns, write_recording

pytestmark = pytest.mark.slow

BIN = Path(sys.executable).parent
URL_TIMEOUT_S = 60.0
URL_LINE = re.compile(r"^(http://127\.0\.0\.1:(\d+)/\?url=rerun%2Bhttp%3A%2F%2F127\.0\.0\.1%3A(\d+)%2Fproxy)$")


def _command() -> list[str]:
    script = BIN / "fsmc-lab"
    return [str(script)] if script.is_file() else [sys.executable, "-m", "fsmc_lab.cli"]


@pytest.fixture
def run_dir(tmp_path) -> Path:
    """A run directory holding a small real recording (force ramp, 50 samples)."""
    path = tmp_path / "outputs" / "readme-fsmc2"
    path.mkdir(parents=True)
    t = np.arange(50) * 1e-3
    write_recording(path / "recording.rrd", pd.DataFrame({"t": t, "f_n": 10 * t, "f_d": np.full(50, 0.02)}),
                    recording_id="view-test")
    return path


def _headless_env(home: Path) -> dict:
    env = {k: v for k, v in os.environ.items()
           if k not in ("DISPLAY", "WAYLAND_DISPLAY", "XDG_CONFIG_HOME", "XDG_DATA_HOME")}
    env.update(HOME=str(home), PYTHONIOENCODING="utf-8")
    return env


def _accepts(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.settimeout(0.5)
        return sock.connect_ex(("127.0.0.1", port)) == 0


def _start(args: list[str], cwd: Path, home: Path) -> subprocess.Popen:
    return subprocess.Popen([*_command(), "view", *args], cwd=cwd, env=_headless_env(home), stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)


def _wait_for_url(proc: subprocess.Popen) -> tuple[str, int, int]:
    """(URL, page port, gRPC port) from the command's output, within URL_TIMEOUT_S."""
    lines: queue.Queue = queue.Queue()
    threading.Thread(target=lambda: [lines.put(line) for line in proc.stdout], daemon=True).start()
    deadline, seen = time.monotonic() + URL_TIMEOUT_S, []
    while time.monotonic() < deadline:
        try:
            line = lines.get(timeout=0.2)
        except queue.Empty:
            if proc.poll() is not None and lines.empty():
                break
            continue
        seen.append(line.rstrip())
        match = URL_LINE.match(line.strip())
        if match:
            return match.group(1), int(match.group(2)), int(match.group(3))
    pytest.fail(f"no URL within {URL_TIMEOUT_S:g} s (exit {proc.poll()}); output:\n" + "\n".join(seen))


def _save_stream(grpc_port: int, path: Path, tmp_path: Path, wait_s: float = 8.0) -> None:
    """``rerun --connect URL --save PATH`` for ``wait_s`` seconds (it streams until stopped)."""
    env = {**os.environ, "XDG_CONFIG_HOME": str(tmp_path / "xdg-config"), "XDG_DATA_HOME": str(tmp_path / "xdg-data")}
    saver = subprocess.Popen([rerun_binary(), "--connect", f"rerun+http://127.0.0.1:{grpc_port}/proxy", "--save",
                              str(path)], env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline and saver.poll() is None:
        time.sleep(0.2)
    stop_viewer(saver)
    assert path.is_file() and path.stat().st_size > 0


def _server_pid(web_port: int) -> int:
    """The rerun server process serving the page on ``web_port`` (from /proc)."""
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            args = (entry / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if b"--serve-web" in args and str(web_port).encode() in args:
            return int(entry.name)
    pytest.fail(f"no rerun server process for port {web_port}")


def _cpu_seconds(pid: int, window_s: float) -> float:
    """CPU time (user + system, all threads) the process uses over ``window_s`` seconds."""
    def ticks() -> int:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return int(fields[11]) + int(fields[12])  # utime, stime (fields 14 and 15 of stat)
    before = ticks()
    time.sleep(window_s)
    return (ticks() - before) / os.sysconf("SC_CLK_TCK")


def _stop(proc: subprocess.Popen) -> None:
    """SIGTERM to the whole group (as a terminal's Ctrl-C would reach it), then SIGKILL if it lingers."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=10)
            return
        except subprocess.TimeoutExpired:
            continue


@pytest.mark.filterwarnings("ignore:RRD file has no footer")  # a file saved from a stream has none
def test_view_serves_the_page_headless_as_in_the_readme(run_dir, tmp_path):
    home = tmp_path / "home"
    home.mkdir()
    proc = _start(["outputs/readme-fsmc2"], cwd=tmp_path, home=home)
    try:
        url, web_port, grpc_port = _wait_for_url(proc)
        assert web_port != grpc_port
        with urllib.request.urlopen(url, timeout=10) as response:
            assert response.status == 200
            page = response.read().decode("utf-8", "replace")
        assert "<html" in page.lower() and "rerun" in page.lower()
        assert _accepts(grpc_port)
        # What the page streams from the gRPC proxy: the run's recording, whole, under its own id.
        saved = tmp_path / "streamed.rrd"
        _save_stream(grpc_port, saved, tmp_path)
        assert read_recording_id(saved) == "view-test"
        assert read_scalar_columns(saved)["/force/normal"][1].tolist() == pytest.approx(
            (10 * np.arange(50) * 1e-3).tolist())
        # Idle, the server must not spin (rerun 0.41 does when it is given the files on its command line).
        assert _cpu_seconds(_server_pid(web_port), 3.0) < 0.3
    finally:
        _stop(proc)
    assert proc.returncode == 0
    deadline = time.monotonic() + 5
    while (_accepts(web_port) or _accepts(grpc_port)) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not _accepts(web_port) and not _accepts(grpc_port)
    # Rerun's analytics config and event files went to the viewer's private directory, not under HOME.
    assert not list(home.rglob("*")), sorted(map(str, home.rglob("*")))


def test_taken_default_page_port_is_replaced_by_a_free_one(run_dir, tmp_path):
    home = tmp_path / "home"
    home.mkdir()
    holder = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        try:
            holder.bind(("127.0.0.1", DEFAULT_WEB_PORT))
            holder.listen()
        except OSError:
            pass  # already taken by another process: the case under test all the same
        proc = _start([str(run_dir)], cwd=tmp_path, home=home)
        try:
            url, web_port, _ = _wait_for_url(proc)
            assert web_port != DEFAULT_WEB_PORT
            with urllib.request.urlopen(url, timeout=10) as response:
                assert response.status == 200
        finally:
            _stop(proc)
    finally:
        holder.close()


@pytest.mark.parametrize(("args", "message"), [
    (["--web-port", "0"], "error: --web-port 0: not a TCP port; allowed: 1-65535"),
    (["--web-port", "70000"], "error: --web-port 70000: not a TCP port; allowed: 1-65535"),
    (["--grpc-port", "65536"], "error: --grpc-port 65536: not a TCP port; allowed: 1-65535"),
    (["--web-port", "9555", "--grpc-port", "9555"], "error: --grpc-port 9555: the same port as the other one"),
])
def test_bad_port_is_one_error_line_and_exit_2(run_dir, tmp_path, args, message):
    done = subprocess.run([*_command(), "view", str(run_dir), "--web", *args], cwd=tmp_path,
                          env=_headless_env(tmp_path), capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert done.stderr.startswith(message) and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert "Traceback" not in done.stderr and done.stdout == ""


def test_port_asked_for_that_is_taken_is_refused(run_dir, tmp_path):
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as holder:
        holder.bind(("127.0.0.1", 0))
        holder.listen()
        taken = holder.getsockname()[1]
        done = subprocess.run([*_command(), "view", str(run_dir), "--web", "--web-port", str(taken)], cwd=tmp_path,
                              env=_headless_env(tmp_path), capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert done.stderr.strip() == (f"error: --web-port {taken}: already in use on 127.0.0.1; choose another port, "
                                   "or leave --web-port out to use a free one")


def test_default_ports_do_not_collide():
    web_port, grpc_port = choose_ports()
    assert web_port != grpc_port


def test_two_runs_of_the_same_overrides_get_different_recording_ids(tmp_path):
    """Opened together, the two recordings must stay two (the viewer merges files that share an id)."""
    ids = []
    for name in ("a", "b"):
        done = subprocess.run([*_command(), "run", "sim.duration=0.05", f"hydra.run.dir={tmp_path / name}"],
                              cwd=tmp_path, capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)
        assert done.returncode == 0, done.stderr
        ids.append(read_recording_id(tmp_path / name / "recording.rrd"))
    assert ids[0] != ids[1]
    assert all(i.startswith("sim.duration=0.05 ") for i in ids)  # the overrides, for a reader of the viewer
