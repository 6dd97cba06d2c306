"""Rerun recording of one run: its time series as scalar plots and its 3D scene, in one ``.rrd`` file.

Outer layer (STYLE.md): it reads a :class:`fsmc_lab.core.sim.Result` time series (and optionally the robot and
the contact surface) and writes a file; the core never imports it. Written for rerun-sdk 0.41, whose API
changes every minor release (see ``shared/STACK.md``).

Every scalar series goes out in columns (``send_columns`` on the ``sim_time`` duration timeline), not sample by
sample, :data:`CHUNK_ROWS` rows at a time, each chunk flushed to the file before the next is made: rerun holds
in memory what has not reached the file yet, so a long run is streamed rather than copied whole. Joint angles
and rates are not plotted (the 3D scene shows the pose, and they are in ``Result.timeseries``): every series
costs about 22 bytes a sample in the file.

Entity paths (leading ``/``, values in SI units):

=============================  ==================================================================
``/force/normal``              f_n, normal contact force, N
``/force/desired``             f_d, desired normal force, N
``/force/error``               f_n − f_d, N
``/force/measured/{x,y,z}``    force-sensor reading, world axes, N
``/position/actual/{x,y,z}``   tool point, world, m
``/position/desired/{x,y,z}``  desired tool point, world, m
``/position/error/axis_{i}``   task-frame error e_i (axis 0 = surface normal), m
``/sliding/{name}``            sliding variables (``ctrl_s_*`` columns, e.g. ``/sliding/s_0``)
``/controller/{name}``         other controller internals (``ctrl_*``, e.g. ``/controller/switch_0``)
``/torque/joint_{i}``          joint torque τ_i, N m
``/contact/depth``             penetration δ (positive inside the surface), m
=============================  ==================================================================

The 3D scene lives under ``/world`` (world frame, m): ``surface/…`` (static), ``tool_path`` and
``desired_path`` (static strips of the whole run), ``tool`` and ``desired`` (points over time),
``robot/links`` and ``robot/joints`` (over time, at most ``max_scene_frames`` frames) and one static
strip set per entry of ``extra_paths``. A default blueprint lays out force, position-error and torque
plots beside the 3D view.

Examples
--------
>>> import tempfile, pathlib
>>> import numpy as np
>>> t = np.arange(4) * 1e-3
>>> frame = {"t": t, "f_n": np.array([0.0, 1.0, 2.0, 3.0]), "f_d": np.full(4, 2.0)}
>>> with tempfile.TemporaryDirectory() as tmp:
...     path = pathlib.Path(tmp) / "recording.rrd"
...     write_recording(path, frame, recording_id="doc")
...     times, values = read_scalar_columns(path)["/force/normal"]
>>> values.tolist(), times.tolist()
([0.0, 1.0, 2.0, 3.0], [0.0, 0.001, 0.002, 0.003])
"""

from __future__ import annotations

import errno
import os
import re
import uuid
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin

# rerun's Rust logger (set up at import from RUST_LOG) prints its own ERROR lines when a write fails; the failure
# reaches Python as an exception, which the run reports in one line. An explicit RUST_LOG is kept.
_RUST_LOG = os.environ.get("RUST_LOG")
os.environ.setdefault("RUST_LOG", "off")
import rerun as rr  # noqa: E402

if _RUST_LOG is None:
    del os.environ["RUST_LOG"]  # not inherited by the viewer or other programs started later
import rerun.blueprint as rrb  # noqa: E402
from rerun.chunk import RrdReader  # noqa: E402

#: The one timeline of a recording: simulated time since the start of the run.
TIMELINE = "sim_time"
#: Upper bound on the number of robot poses in the 3D scene (keeps files small; plots use every sample).
MAX_SCENE_FRAMES = 300
#: Rows of the time series sent per chunk (every series' slice of these rows, then a flush to the file): rerun's
#: buffers stay ≈ 80–110 MB whatever the run's length (a 10-minute run at 2 kHz sent whole held ≈ 0.75 GB).
CHUNK_ROWS = 16384
#: Column name of the values of an ``rr.Scalars`` entity in a chunk's record batch.
SCALARS_COLUMN = "Scalars:scalars"

_AXES = ("x", "y", "z")
# Colours (RGB): actual = blue, desired = orange, error = red, as in most force-control figures.
_ACTUAL = (31, 119, 180)
_DESIRED = (255, 127, 14)
_ERROR = (214, 39, 40)
_PALETTE = ((31, 119, 180), (44, 160, 44), (148, 103, 189), (140, 86, 75), (227, 119, 194), (127, 127, 127),
            (188, 189, 34), (23, 190, 207))
_AXIS_COLOURS = ((214, 39, 40), (44, 160, 44), (31, 119, 180))
_SURFACE = (160, 160, 170)
_ROBOT = (90, 90, 90)


# ---------------------------------------------------------------------------------------------- writing
def new_recording_id(label: str) -> str:
    """A recording id no other run shares: ``label`` (e.g. the run's overrides) and a random UUID.

    The viewer merges files written with the same recording id into one recording, so two runs of the
    same overrides, opened together, must not share it (rerun's own default id is a random UUID too).
    """
    return f"{label} {uuid.uuid4()}"


def write_recording(
    path: str | Path,
    timeseries: Mapping[str, np.ndarray],
    *,
    recording_id: str,
    application_id: str = "fsmc-lab",
    robot=None,
    surface=None,
    extra_paths: Mapping[str, np.ndarray | Sequence[np.ndarray]] | None = None,
    max_scene_frames: int = MAX_SCENE_FRAMES,
    recording_name: str | None = None,
    chunk_rows: int = CHUNK_ROWS,
) -> None:
    """Write a run's time series (and optionally its 3D scene) to the rerun file ``path``.

    Parameters
    ----------
    path : str or Path
        Output ``.rrd`` file (overwritten; its directory must exist).
    timeseries : mapping of str to 1-D array, or DataFrame
        :attr:`fsmc_lab.core.sim.Result.timeseries_columns` (or :attr:`~fsmc_lab.core.sim.Result.timeseries`): one
        row per control sample, time ``t`` in s. Absent (or non-numeric) columns are skipped, so a partial table
        still records; NaN rows of a diverged run leave gaps. Read chunk by chunk, never copied whole.
    recording_id : str
        Rerun recording id (files written with the same id open in the viewer as one recording).
    application_id : str
        Rerun application id (the viewer keys its blueprint on it).
    robot : fsmc_lab.core.robots.Robot, optional
        Plant robot; with it the links are drawn over time from the ``q_i`` columns.
    surface : fsmc_lab.core.contact.Plane or EllipticCylinder, optional
        Contact surface, drawn statically around the tool path.
    extra_paths : mapping of str to array (N, 3) or list of such arrays, optional
        Further static line strips, logged under ``/world/<name>`` (e.g. per-lap contours), m.
    max_scene_frames : int
        Most robot poses drawn in the 3D scene (evenly spaced samples, first and last included).
    recording_name : str, optional
        The name the viewer lists the recording by (e.g. the run's overrides; default: its start time).
    chunk_rows : int
        Rows sent per chunk before a flush to the file (:data:`CHUNK_ROWS`).
    """
    columns = _numeric_columns(timeseries)
    if "t" not in columns:
        raise ValueError("timeseries needs a time column 't' (s)")
    t = columns["t"]
    rec = rr.RecordingStream(application_id, recording_id=recording_id)
    rec.save(Path(path))
    try:
        if recording_name:
            rec.send_recording_name(recording_name)
        rec.send_blueprint(default_blueprint(columns), make_active=True, make_default=True)
        series = _scalar_series(columns)
        for entity, (_, style) in series.items():
            rec.log(entity, style, static=True)
        moving = _log_scene(rec, t, columns, robot, surface, extra_paths or {}, max_scene_frames)
        for start in range(0, len(t), chunk_rows):
            rows = slice(start, start + chunk_rows)
            index = [rr.TimeColumn(TIMELINE, duration=_time_ns(t[rows]))]
            for entity, (values, _) in series.items():
                rec.send_columns(entity, indexes=index, columns=rr.Scalars.columns(scalars=values[rows]),
                                 strict=True)
            for entity, axes in moving.items():
                points = np.column_stack([axis[rows] for axis in axes])
                rec.send_columns(entity, indexes=index,
                                 columns=rr.Points3D.columns(positions=points).partition(np.ones(len(points), int)),
                                 strict=True)
            rec.flush()  # this chunk reaches the file before the next is made
        rec.flush()
    except RuntimeError as err:  # rerun's file writer failed: say why as the OSError it was
        raise _write_error(Path(path), err) from err
    finally:
        # Closing the file sink writes the footer (chunk manifest); without it readers fall back to a scan.
        rec.disconnect()


def _numeric_columns(timeseries) -> dict[str, np.ndarray]:
    """Name → float array (a view where the column is float already) of every numeric column, without pandas."""
    names = timeseries.columns if hasattr(timeseries, "columns") else timeseries.keys()
    columns = {}
    for name in names:
        raw = timeseries[name]
        values = raw.to_numpy() if hasattr(raw, "to_numpy") else np.asarray(raw)
        if values.ndim == 1 and values.dtype.kind in "biuf":
            columns[str(name)] = values.astype(float, copy=False)
    return columns


def _time_ns(t: np.ndarray) -> np.ndarray:
    """Seconds as rerun's nanosecond durations, rounded: rerun truncates float seconds × 1e9 towards zero (1 ns low
    for 73 of the 6001 samples of a 3 s run at 0.5 ms, e.g. t = 0.5125 s)."""
    return np.round(t * 1e9).astype("timedelta64[ns]")


def _write_error(path: Path, err: RuntimeError) -> Exception:
    """The OSError behind a failed rerun write (a full disk, a directory that cannot be written), else ``err``."""
    found = re.search(r"os error (\d+)", str(err))
    code = int(found.group(1)) if found else None
    if code is None:
        try:
            stats = os.statvfs(path.parent)
            code = errno.ENOSPC if stats.f_bavail == 0 else None
        except OSError:
            pass
    if code is None and not os.access(path.parent, os.W_OK):
        code = errno.EACCES
    return OSError(code, os.strerror(code), str(path)) if code else err


def _series_style(name: str, colour, *, step: bool = False) -> rr.SeriesLines:
    mode = rr.components.InterpolationMode.StepAfter if step else None
    return rr.SeriesLines(names=name, colors=[colour], interpolation_mode=mode)


def _indexed(columns: Mapping[str, np.ndarray], prefix: str) -> list[tuple[str, str]]:
    """(column, suffix) for the columns ``<prefix><integer>``, in integer order."""
    pattern = re.compile(re.escape(prefix) + r"(\d+)$")
    found = [(int(m.group(1)), name) for name in columns if (m := pattern.match(name))]
    return [(name, str(i)) for i, name in sorted(found)]


def _scalar_series(columns: Mapping[str, np.ndarray]) -> dict[str, tuple[np.ndarray, rr.SeriesLines]]:
    """Entity path → (values, static series style) for every known column present."""
    series: dict[str, tuple[np.ndarray, rr.SeriesLines]] = {}

    def add(entity: str, column: str, label: str, colour, *, step: bool = False) -> None:
        if column in columns:
            series[entity] = (columns[column], _series_style(label, colour, step=step))

    add("/force/normal", "f_n", "f_n [N]", _ACTUAL)
    add("/force/desired", "f_d", "f_d [N]", _DESIRED)
    add("/force/error", "f_err", "f_n − f_d [N]", _ERROR)
    for axis, colour in zip(_AXES, _AXIS_COLOURS, strict=True):
        add(f"/force/measured/{axis}", f"f_meas_{axis}", f"F_meas,{axis} [N]", colour)
        add(f"/position/actual/{axis}", f"x_{axis}", f"x_{axis} [m]", _ACTUAL)
        add(f"/position/desired/{axis}", f"x_d_{axis}", f"x_d,{axis} [m]", _DESIRED)
    for k, (column, i) in enumerate(_indexed(columns, "e_")):
        label = f"e_{i} (normal) [m]" if i == "0" else f"e_{i} [m]"
        add(f"/position/error/axis_{i}", column, label, _PALETTE[k % len(_PALETTE)])
    for k, (column, i) in enumerate(_indexed(columns, "tau_")):
        # The controller output is held between samples (zero-order hold): draw it as steps.
        add(f"/torque/joint_{i}", column, f"τ_{i} [N m]", _PALETTE[k % len(_PALETTE)], step=True)
    add("/contact/depth", "depth", "δ [m]", _ACTUAL)
    controller = [name for name in columns if name.startswith("ctrl_")]
    for k, column in enumerate(controller):
        name = column.removeprefix("ctrl_")
        group = "sliding" if name.startswith("s_") else "controller"
        add(f"/{group}/{rr.escape_entity_path_part(name)}", column, name, _PALETTE[k % len(_PALETTE)])
    return series


# ---------------------------------------------------------------------------------------------- 3D scene
def _axes(columns: Mapping[str, np.ndarray], prefix: str) -> tuple[np.ndarray, ...] | None:
    names = [f"{prefix}{axis}" for axis in _AXES]
    if not all(name in columns for name in names):
        return None
    return tuple(columns[name] for name in names)


def _finite_path(axes: tuple[np.ndarray, ...]) -> np.ndarray:
    """The points of the three columns as one (N, 3) float32 array (what rerun stores), NaN rows left out."""
    points = np.empty((len(axes[0]), 3), np.float32)
    for j, axis in enumerate(axes):
        points[:, j] = axis
    finite = np.isfinite(points).all(axis=1)
    return points if finite.all() else points[finite]


def scene_frames(n_samples: int, max_frames: int = MAX_SCENE_FRAMES) -> np.ndarray:
    """Indices of at most ``max_frames`` evenly spaced samples, first and last included.

    >>> scene_frames(10, 4).tolist()
    [0, 3, 6, 9]
    """
    if n_samples <= max_frames:
        return np.arange(n_samples)
    return np.unique(np.linspace(0, n_samples - 1, max(max_frames, 2)).round().astype(int))


def _log_scene(rec: rr.RecordingStream, t: np.ndarray, columns: Mapping[str, np.ndarray], robot, surface,
               extra_paths: Mapping, max_scene_frames: int) -> dict[str, tuple[np.ndarray, ...]]:
    """The static scene and the robot's poses; returns the points drawn over time (entity → its x, y, z columns),
    which :func:`write_recording` sends chunk by chunk with the scalars."""
    n = len(t)
    tool, desired = _axes(columns, "x_"), _axes(columns, "x_d_")
    moving = {}
    paths = []
    for entity, axes, colour in (("/world/tool_path", tool, _ACTUAL), ("/world/desired_path", desired, _DESIRED)):
        if axes is None:
            continue
        points = _finite_path(axes)
        paths.append(points)
        if n:
            rec.log(entity, rr.LineStrips3D([points], colors=[colour], radii=rr.Radius.ui_points(1.5)), static=True)
    if surface is not None:
        _log_surface(rec, surface, paths)
    del paths  # rerun holds its own copy until the flush
    for entity, axes, colour in (("/world/tool", tool, _ACTUAL), ("/world/desired", desired, _DESIRED)):
        if axes is None or n == 0:
            continue
        rec.log(entity, rr.Points3D.from_fields(colors=[colour], radii=rr.Radius.ui_points(6.0)), static=True)
        moving[entity] = axes
    if robot is not None and n:
        _log_robot(rec, t, columns, robot, scene_frames(n, max_scene_frames))
    for name, strips in extra_paths.items():
        strips = _as_strips(strips)
        for strip in strips:
            if strip.ndim != 2 or strip.shape[1] != 3:
                raise ValueError(f"extra path {name!r}: expected (N, 3) arrays, got shape {strip.shape}")
        rec.log(f"/world/{name}", rr.LineStrips3D(strips, radii=rr.Radius.ui_points(1.0)), static=True)
    return moving


def _as_strips(strips) -> list[np.ndarray]:
    """One (N, 3) array, or a sequence of them (ragged lengths allowed), as a list of float arrays."""
    if isinstance(strips, np.ndarray) and strips.ndim != 3:
        return [np.asarray(strips, float)]
    if len(strips) and np.ndim(strips[0]) == 1:  # a nested list of points: one strip
        return [np.asarray(strips, float)]
    return [np.asarray(s, float) for s in strips]


def _log_robot(rec: rr.RecordingStream, t: np.ndarray, columns: Mapping[str, np.ndarray], robot,
               frames: np.ndarray) -> None:
    model, data = robot.model, robot.data
    joint_columns = [f"q_{i}" for i in range(model.nq)]
    if not all(name in columns for name in joint_columns):
        warnings.warn("recording: no q_i columns for the robot's joints; robot not drawn", stacklevel=3)
        return
    q = np.column_stack([columns[name][frames] for name in joint_columns])
    frames = frames[np.all(np.isfinite(q), axis=1)]  # a diverged run may end in NaN
    q = q[np.all(np.isfinite(q), axis=1)]
    if len(frames) == 0:
        return
    # One strip per frame: joints 1..n then the tool point (tool_pose also runs forwardKinematics).
    chain = np.empty((len(frames), model.njoints, 3))
    for k, q_k in enumerate(q):
        chain[k, -1] = robot.tool_pose(q_k)[0]
        pin.forwardKinematics(model, data, q_k)
        for j in range(1, model.njoints):
            chain[k, j - 1] = data.oMi[j].translation
    times = [rr.TimeColumn(TIMELINE, duration=_time_ns(t[frames]))]
    rec.log("/world/robot/links", rr.LineStrips3D.from_fields(colors=[_ROBOT], radii=rr.Radius.ui_points(4.0)),
            static=True)
    rec.send_columns("/world/robot/links", indexes=times,
                     columns=rr.LineStrips3D.columns(strips=list(chain)).partition(np.ones(len(frames), int)),
                     strict=True)
    rec.log("/world/robot/joints", rr.Points3D.from_fields(colors=[_ROBOT], radii=rr.Radius.ui_points(7.0)),
            static=True)
    rec.send_columns("/world/robot/joints", indexes=times,
                     columns=rr.Points3D.columns(positions=chain[:, :-1].reshape(-1, 3))
                     .partition(np.full(len(frames), model.njoints - 1)),
                     strict=True)


def _log_surface(rec: rr.RecordingStream, surface, paths: Sequence[np.ndarray]) -> None:
    if hasattr(surface, "normal") and hasattr(surface, "point"):
        _log_plane(rec, np.asarray(surface.point, float), np.asarray(surface.normal, float), paths)
    elif all(hasattr(surface, name) for name in ("center", "a", "b", "z_range")):
        _log_elliptic_cylinder(rec, surface, paths)
    else:
        warnings.warn(f"recording: no drawing for surface {type(surface).__name__}; skipped", stacklevel=3)


def _span(paths: Sequence[np.ndarray], direction) -> tuple[float, float] | None:
    """Least and greatest projection of the paths' points on ``direction`` (None without a point), computed axis
    by axis: no (N, 3) temporary."""
    spans = []
    for points in paths:
        if len(points):
            along = points[:, 0] * direction[0] + points[:, 1] * direction[1] + points[:, 2] * direction[2]
            spans.append((float(along.min()), float(along.max())))
    if not spans:
        return None
    return min(lo for lo, _ in spans), max(hi for _, hi in spans)


def _log_plane(rec: rr.RecordingStream, point: np.ndarray, normal: np.ndarray, paths: Sequence[np.ndarray]) -> None:
    """A square patch of the plane around the paths (projected), with a line grid and the inward normal."""
    normal = normal / np.linalg.norm(normal)
    helper = np.eye(3)[np.argmin(np.abs(normal))]
    u = np.cross(normal, helper)
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    span_u, span_v = _span(paths, u), _span(paths, v)
    if span_u is not None:
        (u_lo, u_hi), (v_lo, v_hi) = (np.subtract(span_u, point @ u), np.subtract(span_v, point @ v))
        centre = point + u * (u_lo + u_hi) / 2 + v * (v_lo + v_hi) / 2
        half = max(u_hi - u_lo, v_hi - v_lo) / 2
    else:
        centre, half = point, 0.0
    half = max(1.3 * half, 0.05)  # margin around the path, at least a 10 cm patch
    corners = np.array([centre + su * half * u + sv * half * v for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
    rec.log("/world/surface/patch",
            rr.Mesh3D(vertex_positions=corners, triangle_indices=[[0, 1, 2], [0, 2, 3]],
                      vertex_normals=np.tile(-normal, (4, 1)), albedo_factor=(*_SURFACE, 96)),
            static=True)
    ticks = np.linspace(-half, half, 11)
    grid = [np.array([centre + s * u - half * v, centre + s * u + half * v]) for s in ticks]
    grid += [np.array([centre - half * u + s * v, centre + half * u + s * v]) for s in ticks]
    rec.log("/world/surface/grid", rr.LineStrips3D(grid, colors=[_SURFACE], radii=rr.Radius.ui_points(0.75)),
            static=True)
    rec.log("/world/surface/normal",
            rr.Arrows3D(origins=[centre], vectors=[0.3 * half * normal], colors=[_SURFACE],
                        labels=["n₁ (into surface)"]),
            static=True)


def _log_elliptic_cylinder(rec: rr.RecordingStream, surface, paths: Sequence[np.ndarray],
                           n_segments: int = 96, n_verticals: int = 8) -> None:
    """Ellipses at the bottom and top of the cylinder and a few vertical edges."""
    z_lo, z_hi = surface.z_range
    if not (np.isfinite(z_lo) and np.isfinite(z_hi)):
        # An unbounded cylinder: draw it over the height the paths span, plus a margin.
        path_lo, path_hi = _span(paths, (0.0, 0.0, 1.0)) or (0.0, 0.0)
        margin = max(0.05, 0.2 * (path_hi - path_lo))
        z_lo = max(z_lo, path_lo - margin)
        z_hi = min(z_hi, path_hi + margin)
    angle = float(getattr(surface, "angle", 0.0))
    cos, sin = np.cos(angle), np.sin(angle)

    def ellipse(theta: np.ndarray) -> np.ndarray:
        u, v = surface.a * np.cos(theta), surface.b * np.sin(theta)
        return np.column_stack([surface.center[0] + cos * u - sin * v, surface.center[1] + sin * u + cos * v])

    rim = ellipse(np.linspace(0.0, 2 * np.pi, n_segments + 1))
    strips = [np.column_stack([rim, np.full(len(rim), z)]) for z in (z_lo, z_hi)]
    for xy in ellipse(np.linspace(0.0, 2 * np.pi, n_verticals, endpoint=False)):
        strips.append(np.array([[xy[0], xy[1], z_lo], [xy[0], xy[1], z_hi]]))
    rec.log("/world/surface/outline", rr.LineStrips3D(strips, colors=[_SURFACE], radii=rr.Radius.ui_points(1.0)),
            static=True)


# ---------------------------------------------------------------------------------------------- blueprint
def default_blueprint(columns: Mapping[str, np.ndarray]) -> rrb.Blueprint:
    """Plots of force, position error and torque beside the 3D scene; other groups as tabs below it.

    ``columns`` (names are enough) decides which optional tabs exist.
    """
    names = set(columns)
    plots = rrb.Vertical(
        rrb.TimeSeriesView(origin="/force", contents=["+ $origin/**", "- $origin/measured/**"], name="Normal force"),
        rrb.TimeSeriesView(origin="/position/error", name="Position error (task frame)"),
        rrb.TimeSeriesView(origin="/torque", name="Joint torque"),
    )
    tabs = [rrb.TimeSeriesView(origin="/position", contents=["+ $origin/**", "- $origin/error/**"],
                               name="Tool position")]
    if any(name.startswith("ctrl_s_") for name in names):
        tabs.append(rrb.TimeSeriesView(origin="/sliding", name="Sliding variables"))
    if any(name.startswith("ctrl_") and not name.startswith("ctrl_s_") for name in names):
        tabs.append(rrb.TimeSeriesView(origin="/controller", name="Controller"))
    tabs += [rrb.TimeSeriesView(origin="/contact", name="Penetration"),
             rrb.TimeSeriesView(origin="/force/measured", name="Force sensor")]
    scene = rrb.Vertical(rrb.Spatial3DView(origin="/world", name="Scene"), rrb.Tabs(*tabs), row_shares=[3, 2])
    return rrb.Blueprint(rrb.Horizontal(plots, scene, column_shares=[1, 1]), collapse_panels=False)


# ---------------------------------------------------------------------------------------------- reading
def read_recording_id(path: str | Path) -> str:
    """Recording id of the (first) recording store in the file ``path``."""
    recordings = RrdReader(Path(path)).recordings()
    if not recordings:
        raise ValueError(f"{path}: no recording in the file")
    return recordings[0].recording_id


def read_scalar_columns(path: str | Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Every scalar series in the file: entity path → (t in s, values), sorted by time.

    Values are float64 as written (one scalar per row gives a 1-D array; wider rows give (N, k)).
    """
    parts: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
    for chunk in RrdReader(Path(path)).stream().to_chunks():
        if chunk.is_static or TIMELINE not in chunk.timeline_names:
            continue
        batch = chunk.to_record_batch()
        if SCALARS_COLUMN not in batch.schema.names:
            continue
        time_ns = batch.column(TIMELINE).cast("int64").to_numpy(zero_copy_only=False)
        scalars = batch.column(SCALARS_COLUMN)
        widths = scalars.value_lengths().to_numpy(zero_copy_only=False)
        keep = widths > 0  # rows that cleared the value have an empty list
        flat = scalars.flatten().to_numpy(zero_copy_only=False).astype(float)
        width = int(widths[keep].max()) if keep.any() else 1
        if np.any(widths[keep] != width):
            raise ValueError(f"{path}: {chunk.entity_path} mixes rows of {sorted(set(widths[keep]))} scalars")
        values = flat.reshape(-1, width) if width > 1 else flat
        parts.setdefault(chunk.entity_path, []).append((time_ns[keep], values))
    out: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for entity, pieces in parts.items():
        time_ns = np.concatenate([p[0] for p in pieces])
        values = np.concatenate([p[1] for p in pieces])
        order = np.argsort(time_ns, kind="stable")
        out[entity] = (time_ns[order] / 1e9, values[order])
    return out
