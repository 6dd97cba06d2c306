"""Round trip of a run through its rerun recording, and the offline web viewer's start and stop."""

from __future__ import annotations

import re
import socket
import subprocess
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from fsmc_lab.cli.viewer import find_recordings, rerun_binary, start_web_viewer, stop_viewer, view
from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty
from fsmc_lab.store.recording import read_recording_id, read_scalar_columns, write_recording

# Times go through integer nanoseconds: equal to the float seconds within a rounding of the last bit.
TIME_ATOL_S = 1e-12


@pytest.fixture(scope="module")
def run():
    robot = load_robot("puma560_3link")
    task = make_task("plane", duration=0.3)
    unc = make_uncertainty("mass30")
    result = simulate(robot, task, make_controller("smc", robot, unc), unc, SimConfig())
    assert result.status == "ok"
    return robot, task, result.timeseries


@pytest.fixture(scope="module")
def recording(run, tmp_path_factory):
    robot, task, frame = run
    path = tmp_path_factory.mktemp("run") / "recording.rrd"
    start = time.perf_counter()
    lap = frame[["x_x", "x_y", "x_z"]].to_numpy()
    write_recording(path, frame, recording_id="test-run", robot=robot, surface=task.surface,
                    extra_paths={"laps/lap_0": lap})
    print(f"\nwrite_recording: {len(frame)} samples in {time.perf_counter() - start:.3f} s, "
          f"{path.stat().st_size / 1e3:.0f} kB")
    return path


def _free_ports(count: int) -> list[int]:
    """Distinct free TCP ports on loopback (all held open together while the kernel picks them)."""
    sockets = [socket.socket(socket.AF_INET, socket.SOCK_STREAM) for _ in range(count)]
    try:
        for sock in sockets:
            sock.bind(("127.0.0.1", 0))
        return [sock.getsockname()[1] for sock in sockets]
    finally:
        for sock in sockets:
            sock.close()


def _listening_addresses(port: int) -> set[str]:
    """Local IPv4/IPv6 addresses (hex, as in /proc/net/tcp*) that listen on ``port``."""
    found = set()
    for table in (Path("/proc/net/tcp"), Path("/proc/net/tcp6")):
        if not table.exists():
            continue
        for line in table.read_text().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            address, hex_port = local.split(":")
            if state == "0A" and int(hex_port, 16) == port:  # 0A = LISTEN
                found.add(address)
    return found


def _accepts(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.settimeout(0.5)
        return sock.connect_ex(("127.0.0.1", port)) == 0


def test_force_series_read_back_equal_the_timeseries(run, recording):
    _, _, frame = run
    series = read_scalar_columns(recording)
    for entity, column in (("/force/normal", "f_n"), ("/force/desired", "f_d"), ("/force/error", "f_err")):
        t, values = series[entity]
        np.testing.assert_allclose(t, frame["t"].to_numpy(), rtol=0, atol=TIME_ATOL_S)
        np.testing.assert_array_equal(values, frame[column].to_numpy())  # float64 is kept bit for bit


def test_torque_and_controller_series_read_back_equal_the_timeseries(run, recording):
    _, _, frame = run
    series = read_scalar_columns(recording)
    n_joints = sum(1 for c in frame.columns if re.fullmatch(r"tau_\d+", c))
    assert n_joints == 3
    for i in range(n_joints):
        t, values = series[f"/torque/joint_{i}"]
        np.testing.assert_allclose(t, frame["t"].to_numpy(), rtol=0, atol=TIME_ATOL_S)
        np.testing.assert_array_equal(values, frame[f"tau_{i}"].to_numpy())
        np.testing.assert_array_equal(series[f"/sliding/s_{i}"][1], frame[f"ctrl_s_{i}"].to_numpy())
        np.testing.assert_array_equal(series[f"/controller/switch_{i}"][1], frame[f"ctrl_switch_{i}"].to_numpy())
        np.testing.assert_array_equal(series[f"/position/error/axis_{i}"][1], frame[f"e_{i}"].to_numpy())
    np.testing.assert_array_equal(series["/contact/depth"][1], frame["depth"].to_numpy())


def test_rerun_verifies_the_file(recording):
    done = subprocess.run([rerun_binary(), "rrd", "verify", str(recording)], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr


def test_same_recording_id_gives_the_same_id_in_the_file(run, recording, tmp_path):
    _, _, frame = run
    again = tmp_path / "again.rrd"
    write_recording(again, frame.iloc[:50], recording_id="test-run")
    other = tmp_path / "other.rrd"
    write_recording(other, frame.iloc[:50], recording_id="another-run")
    assert read_recording_id(again) == read_recording_id(recording) == "test-run"
    assert read_recording_id(other) == "another-run"


def test_web_viewer_serves_on_loopback_and_stops(recording):
    port, web_port = _free_ports(2)
    proc, url = start_web_viewer([recording], port, web_port)
    try:
        assert url.startswith(f"http://127.0.0.1:{web_port}/?url=")
        with urllib.request.urlopen(f"http://127.0.0.1:{web_port}/", timeout=10) as response:
            assert response.status == 200
        assert _accepts(port)
        if Path("/proc/net/tcp").exists():
            assert _listening_addresses(web_port) == _listening_addresses(port) == {"0100007F"}  # 127.0.0.1
    finally:
        stop_viewer(proc)
    assert proc.poll() is not None
    assert not _accepts(web_port) and not _accepts(port)


def test_directory_without_recordings_raises_file_not_found(tmp_path):
    (tmp_path / "run0").mkdir()
    with pytest.raises(FileNotFoundError, match="run0"):
        view([tmp_path / "run0"], web=True)
    with pytest.raises(FileNotFoundError, match="missing"):
        find_recordings([tmp_path / "missing"])


def test_sweep_directory_lists_every_run_recording(recording, tmp_path):
    for name in ("0", "1"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "recording.rrd").write_bytes(recording.read_bytes())
    found = find_recordings([tmp_path, tmp_path / "1" / "recording.rrd"])
    assert [p.parent.name for p in found] == ["0", "1"]


def _strips(path, entity: str) -> list[tuple[int | None, np.ndarray]]:
    """(time in ns or None when static, strips (k, N, 3)) of every row of a LineStrips3D entity."""
    from rerun.chunk import RrdReader

    rows = []
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.entity_path != entity:
            continue
        batch = chunk.to_record_batch()
        if "LineStrips3D:strips" not in batch.schema.names:
            continue
        times = batch.column("sim_time").cast("int64").to_pylist() if "sim_time" in batch.schema.names else None
        for k, strips in enumerate(batch.column("LineStrips3D:strips").to_pylist()):
            rows.append((None if times is None else times[k], [np.array(s) for s in strips]))
    return rows


def test_drawn_robot_ends_at_the_logged_tool_point(run, recording):
    _, _, frame = run
    rows = _strips(recording, "/world/robot/links")
    assert 2 <= len(rows) <= 300
    by_time = dict(zip(np.round(frame["t"].to_numpy() * 1e9).astype(np.int64), range(len(frame)), strict=True))
    for time_ns, (strip,) in rows:
        k = by_time[time_ns]
        tool = frame[["x_x", "x_y", "x_z"]].to_numpy()[k]
        np.testing.assert_allclose(strip[-1], tool, atol=1e-6)  # positions are stored as float32


def test_drawn_plane_lies_on_the_contact_surface(run, recording):
    _, task, _ = run
    (_, grid), = _strips(recording, "/world/surface/grid")
    for line in grid:
        for point in line:
            assert abs(task.surface.penetration(point.astype(float))[0]) < 1e-6


def test_drawn_elliptic_cylinder_lies_on_the_contact_surface(run, tmp_path):
    from fsmc_lab.core.contact import EllipticCylinder

    _, _, frame = run
    surface = EllipticCylinder(center=(0.4, 0.1), semi_axes=(0.15, 0.08), z_range=(0.2, 0.5), angle_rad=0.3)
    path = tmp_path / "cylinder.rrd"
    write_recording(path, frame.iloc[:20], recording_id="cyl", surface=surface,
                    extra_paths={"lap_0": np.zeros((5, 3)), "laps": [np.ones((4, 3)), np.zeros((3, 3))]})
    (_, outline), = _strips(path, "/world/surface/outline")
    points = np.concatenate(outline).astype(float)
    assert set(np.round(points[:, 2], 6)) == {0.2, 0.5}
    np.testing.assert_allclose(surface.distance_to_contour(points[:, :2]), 0.0, atol=1e-6)
    assert len(_strips(path, "/world/laps")[0][1]) == 2


def _points(path, entity: str) -> tuple[np.ndarray, np.ndarray]:
    """(times in ns, positions (N, 3)) of every timed row of a Points3D entity, sorted by time."""
    from rerun.chunk import RrdReader

    times, positions = [], []
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.entity_path != entity or chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        times += batch.column("sim_time").cast("int64").to_pylist()
        positions += [row[0] for row in batch.column("Points3D:positions").to_pylist()]
    order = np.argsort(times, kind="stable")
    return np.asarray(times)[order], np.asarray(positions)[order]


def test_a_recording_streamed_in_small_chunks_holds_what_one_chunk_holds(run, recording, tmp_path):
    """The series go to the file chunk by chunk (rerun holds only what has not reached it): cutting them at 100 rows
    changes neither a value nor a time of the scalar series or of the tool's points, and the scene's paths are the
    same strips."""
    from rerun.chunk import RrdReader

    robot, task, frame = run
    chunked = tmp_path / "chunked.rrd"
    write_recording(chunked, frame, recording_id="test-run", robot=robot, surface=task.surface,
                    extra_paths={"laps/lap_0": frame[["x_x", "x_y", "x_z"]].to_numpy()}, chunk_rows=100)
    whole, parts = read_scalar_columns(recording), read_scalar_columns(chunked)
    assert parts.keys() == whole.keys() and len(whole) >= 20
    for entity, (t, values) in whole.items():
        np.testing.assert_array_equal(parts[entity][0], t)
        np.testing.assert_array_equal(parts[entity][1], values)
    pieces = [c for c in RrdReader(chunked).stream().to_chunks()
              if c.entity_path == "/force/normal" and not c.is_static]
    assert len(pieces) == len(range(0, len(frame), 100)) == 7  # streamed: one chunk per 100 rows
    for entity in ("/world/tool", "/world/desired"):
        times, positions = _points(chunked, entity)
        np.testing.assert_array_equal(times, _points(recording, entity)[0])
        np.testing.assert_array_equal(positions, _points(recording, entity)[1])
        assert len(times) == len(frame)
    for entity in ("/world/tool_path", "/world/surface/grid", "/world/robot/links"):
        a, b = _strips(recording, entity), _strips(chunked, entity)
        assert len(a) == len(b) > 0
        for (time_a, strips_a), (time_b, strips_b) in zip(a, b, strict=True):
            assert time_a == time_b
            for strip_a, strip_b in zip(strips_a, strips_b, strict=True):
                np.testing.assert_array_equal(strip_a, strip_b)


def test_a_recording_from_plain_columns_equals_the_one_from_their_dataframe(run, tmp_path):
    """:attr:`Result.timeseries_columns` (what a run hands over) records as its DataFrame does."""
    _, _, frame = run
    from_columns, from_frame = tmp_path / "columns.rrd", tmp_path / "frame.rrd"
    write_recording(from_columns, {name: frame[name].to_numpy() for name in frame.columns}, recording_id="c")
    write_recording(from_frame, frame, recording_id="c")
    a, b = read_scalar_columns(from_columns), read_scalar_columns(from_frame)
    assert a.keys() == b.keys()
    for entity in a:
        np.testing.assert_array_equal(a[entity][1], b[entity][1])
