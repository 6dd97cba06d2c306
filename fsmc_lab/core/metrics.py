"""Run metrics (docs/metrics.md). Every figure except the three wall-clock fields is a deterministic function
of the logged time series.

The force SSE is M99's figure of merit, Σ_k (f_n(t_k) − f_d(t_k))² over samples t_k spaced by
``sse_sample_period`` (M99 sampled at 1 ms: 3000 samples for the 3 s plane task). It is taken from the
control-rate log (every n-th sample), so a 2 kHz controller is scored on the same 1 ms grid as the paper.
"""

from __future__ import annotations

import numpy as np

#: Names of the metrics that depend on the machine, not on the config.
WALL_CLOCK_FIELDS = ("wall_time_s", "steps_per_second", "real_time_factor")
#: The same for a Monte Carlo run (``draws`` > 1): the clock of its single runs and of all its draws.
DRAWS_WALL_CLOCK_FIELDS = (*WALL_CLOCK_FIELDS, "draws_wall_time_s")


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else float("nan")


def _max_abs(x: np.ndarray) -> float:
    return float(np.max(np.abs(x))) if len(x) else float("nan")


def force_sse(t: np.ndarray, f_n: np.ndarray, f_d: np.ndarray, sample_period: float) -> tuple[float, int]:
    """(SSE in N², number of samples) on the grid t = 0, T, 2T, … (T = ``sample_period``)."""
    if len(t) < 2:
        return float("nan"), 0
    log_period = t[1] - t[0]
    stride = max(1, int(round(sample_period / log_period)))
    err = f_n[::stride] - f_d[::stride]
    return float(np.sum(err**2)), int(len(err))


def sse_period_used(t: np.ndarray, sample_period: float) -> float:
    """The period :func:`force_sse` samples on: ``sample_period`` rounded to a whole number of the series' samples
    (at least one: a finer period is taken on the series' own grid)."""
    if len(t) < 2:
        return float(sample_period)
    log_period = float(t[1] - t[0])
    used = max(1, int(round(sample_period / log_period))) * log_period
    return float(sample_period) if abs(used - sample_period) <= 1e-6 * sample_period else used


def chattering_index(t: np.ndarray, tau: np.ndarray) -> float:
    """Total variation of the joint torques per second, N m/s (summed over joints)."""
    if len(t) < 2:
        return float("nan")
    span = t[-1] - t[0]
    return float(np.sum(np.abs(np.diff(tau, axis=0))) / span)


def high_frequency_torque(t: np.ndarray, tau: np.ndarray, window: float = 0.01) -> np.ndarray:
    """τ minus its centred moving average over ``window`` (s): the part of the torque faster than ~1/window.

    The average is the trapezoidal mean over ±h samples, h = round(window / 2 / T_log) (end samples
    weighted 1/2, so it spans exactly 2h sample periods and cancels a period-2 sequence exactly); the first
    and last h samples, where the window does not fit, are left out. Returns (N − 2h, n), empty when the
    run is shorter than a window. For a smooth torque the residue is ≈ −window²/24 · τ̈, and a period-2
    (Nyquist) oscillation passes whole: neither depends on the sample rate, unlike the total variation
    per second (:func:`chattering_index`), which doubles with the rate for the same oscillation.
    """
    if len(t) < 2:
        return np.zeros((0,) + tau.shape[1:])
    half = max(1, int(round(0.5 * window / (t[1] - t[0]))))
    width = 2 * half + 1
    if len(t) < width:
        return np.zeros((0,) + tau.shape[1:])
    csum = np.concatenate([np.zeros((1,) + tau.shape[1:]), np.cumsum(tau, axis=0)])
    ends = 0.5 * (tau[: len(tau) - 2 * half] + tau[2 * half:])
    average = (csum[width:] - csum[:-width] - ends) / (2 * half)
    return tau[half:len(tau) - half] - average


def period2_share(tau: np.ndarray) -> float:
    """Share of the torque total variation from increments that flip sign at both neighbours (period 2).

    An increment Δ_k = τ_{k+1} − τ_k counts when Δ_{k−1}Δ_k < 0 and Δ_kΔ_{k+1} < 0: the torque zig-zags at
    the Nyquist frequency of the log. Σ|Δ_k| over those increments / Σ|Δ_k| over all, every joint pooled;
    ≈ 0 for smooth motion, → 1 for a limit cycle at the Nyquist frequency (NaN without variation).
    """
    if len(tau) < 4:
        return float("nan")
    inc = np.diff(tau, axis=0)
    mid = inc[1:-1]
    flips = (inc[:-2] * mid < 0.0) & (mid * inc[2:] < 0.0)
    total = float(np.sum(np.abs(inc)))
    return float(np.sum(np.abs(mid[flips])) / total) if total > 0 else float("nan")


def torque_metrics(t: np.ndarray, tau: np.ndarray, tau_demanded: np.ndarray | None = None,
                   torque_limits: np.ndarray | None = None, hf_window: float = 0.01) -> dict:
    """Torque figures of the applied torque ``tau`` (N, n), and of the demand when the plant saturates.

    - ``chattering_index``: total variation per second, N m/s (scales with the sample rate, see above);
    - ``torque_hf_rms`` (N m, RMS of ‖τ_hf‖ over joints) and ``torque_hf_rms_per_joint``: τ minus its
      moving average over ``hf_window`` (:func:`high_frequency_torque`);
    - ``torque_period2_share``: :func:`period2_share`;
    - ``peak_torque`` (applied), ``peak_torque_per_joint``, ``peak_torque_demanded`` and
      ``peak_torque_demanded_per_joint`` (what the controller asked for);
    - with ``torque_limits`` (n,): ``saturated_fraction_per_joint`` (time fraction with |τ_demanded,j| above
      the limit) and ``saturated_fraction`` (any joint).
    """
    demanded = tau if tau_demanded is None else tau_demanded
    hf = high_frequency_torque(t, tau, hf_window)
    n = tau.shape[1] if tau.ndim == 2 else 0
    nan_list = [float("nan")] * n
    out = {
        "chattering_index": chattering_index(t, tau),
        "torque_hf_rms": _rms(np.linalg.norm(hf, axis=1)) if len(hf) else float("nan"),
        "torque_hf_rms_per_joint": [_rms(hf[:, j]) for j in range(n)] if len(hf) else nan_list,
        "torque_hf_window": hf_window,
        "torque_period2_share": period2_share(tau),
        "peak_torque": _max_abs(tau),
        "peak_torque_per_joint": [_max_abs(tau[:, j]) for j in range(n)],
        "peak_torque_demanded": _max_abs(demanded),
        "peak_torque_demanded_per_joint": [_max_abs(demanded[:, j]) for j in range(n)],
    }
    if torque_limits is not None and len(t):
        over = np.abs(demanded) > np.asarray(torque_limits)[None, :]
        out["saturated_fraction_per_joint"] = [float(v) for v in over.mean(axis=0)]
        out["saturated_fraction"] = float(over.any(axis=1).mean())
    return out


def per_window_rms(t: np.ndarray, x: np.ndarray, window: float) -> list[float]:
    """RMS of ``x`` over consecutive windows of length ``window`` (periods or laps)."""
    if len(t) == 0:
        return []
    idx = np.floor((t - t[0]) / window + 1e-9).astype(int)
    n = int(round((t[-1] - t[0]) / window))
    return [_rms(x[idx == k]) for k in range(max(n, 1))]


def compute_metrics(series: dict, sse_sample_period: float = 1e-3, demanded_force: float = 0.5,
                    torque_limits: np.ndarray | None = None) -> dict:
    """Core metrics from logged arrays.

    ``time_out_of_contact`` counts the samples with f_n = 0 while f_d > ``demanded_force`` (N), so the
    start from an undeformed surface at f_d ≈ 0 is not counted as a loss of contact.

    ``series`` needs ``t`` (N,), ``f_n`` and ``f_d`` (N,), ``tau`` (N, n), ``e_task`` (N, m) (task-frame
    error, axis 0 normal), ``depth`` (N,); optionally ``tau_demanded`` (N, n), the controller's torque
    before the plant's actuator limits ``torque_limits`` (n,) (``tau`` is then the applied torque).
    """
    t, f_n, f_d, tau = series["t"], series["f_n"], series["f_d"], series["tau"]
    e_task = series["e_task"]
    force_error = f_n - f_d
    sse, n_sse = force_sse(t, f_n, f_d, sse_sample_period)
    tangential = np.linalg.norm(e_task[:, 1:3], axis=1) if len(t) else np.zeros(0)
    dt_log = float(t[1] - t[0]) if len(t) > 1 else 0.0
    lost = (f_n <= 0.0) & (f_d > demanded_force)
    out = {
        "force_sse": sse,
        "force_sse_samples": n_sse,
        "force_sse_sample_period": sse_period_used(t, sse_sample_period),
        "force_error_rms": _rms(force_error),
        "force_error_max": _max_abs(force_error),
        "tangential_error_rms": _rms(tangential),
        "tangential_error_max": _max_abs(tangential),
        "time_out_of_contact": float(np.count_nonzero(lost) * dt_log),
        "max_penetration": float(np.max(series["depth"])) if len(t) else float("nan"),
    }
    out.update(torque_metrics(t, tau, series.get("tau_demanded"), torque_limits))
    return out


def impact_metrics(t: np.ndarray, f_n: np.ndarray, f_d: np.ndarray, e_task: np.ndarray, tau: np.ndarray | None = None,
                   settle: float = 0.2, motion_start: float | None = None) -> dict:
    """Free-space approach and impact (J, docs/metrics.md#impact): when the tool hits, how hard, and how well it tracks
    after.

    - ``impact_time``: first logged sample with f_n > 0, s (NaN when the tool never touches);
    - ``impact_peak_force``: max f_n over [t_imp, t_imp + ``settle``], N;
    - ``contact_lost_after_impact`` (s) and ``contact_losses_after_impact`` (count of contact → no-contact
      transitions): bounces and lift-offs after the first touch;
    - ``force_error_rms_after_impact`` / ``_max_``: f_n − f_d over t ≥ t_imp + ``settle``, N;
    - ``position_error_rms_after_impact``: tangential error norm ‖e_task[1:3]‖ over the same window, m;
    - ``path_error_rms`` / ``path_error_max``: the same error over t ≥ ``motion_start`` (the tangential
      motion, e.g. the circle), m;
    - ``chattering_index_after_impact``: total variation of τ per second after the transient, N m/s
      (``tau`` given).
    """
    nan = float("nan")
    out = {"impact_time": nan, "impact_peak_force": nan, "contact_lost_after_impact": nan,
           "contact_losses_after_impact": nan, "force_error_rms_after_impact": nan,
           "force_error_max_after_impact": nan, "position_error_rms_after_impact": nan,
           "path_error_rms": nan, "path_error_max": nan}
    if tau is not None:
        out["chattering_index_after_impact"] = nan
    touching = f_n > 0.0
    if len(t) < 2 or not touching.any():
        return out
    dt_log = float(t[1] - t[0])
    first = int(np.argmax(touching))
    t_imp = float(t[first])
    tangential = np.linalg.norm(e_task[:, 1:3], axis=1)
    window = (t >= t_imp) & (t <= t_imp + settle)
    after = t >= t_imp + settle
    later = touching[first:]
    out.update({
        "impact_time": t_imp,
        "impact_peak_force": float(np.max(f_n[window])),
        "contact_lost_after_impact": float(np.count_nonzero(~later) * dt_log),
        "contact_losses_after_impact": int(np.count_nonzero(later[:-1] & ~later[1:])),
        "force_error_rms_after_impact": _rms((f_n - f_d)[after]),
        "force_error_max_after_impact": _max_abs((f_n - f_d)[after]),
        "position_error_rms_after_impact": _rms(tangential[after]),
    })
    if motion_start is not None:
        moving = t >= motion_start
        out["path_error_rms"], out["path_error_max"] = _rms(tangential[moving]), _max_abs(tangential[moving])
    if tau is not None and np.count_nonzero(after) > 1:
        out["chattering_index_after_impact"] = chattering_index(t[after], tau[after])
    return out


# ---------------------------------------------------------------------------------------------------- draws

#: The metrics whose distribution over a Monte Carlo run's draws ``metrics.json`` summarizes (median, 5th and
#: 95th percentile, mean over the draws that ran to the end): ``force_sse_median``, ``force_sse_p05``, ...
DRAW_SUMMARY = ("force_sse", "force_error_rms", "force_error_max", "tangential_error_rms", "tangential_error_max",
                "peak_torque", "saturated_fraction", "chattering_index", "max_penetration", "time_out_of_contact")


def draw_table(results, seeds) -> dict[str, np.ndarray]:
    """One row per draw (``draws.parquet``): ``seed``, ``diverged`` (1/0), ``diverged_at`` (s, NaN when it ran to
    the end) and every metric that is a number in some draw, a list of numbers (per joint, per lap) as one column
    per element, ``name[i]``; NaN where a draw has none. Not the wall clock."""
    names: dict[str, int | None] = {}  # name → list length (None: a number)
    for result in results:
        for name, value in result.metrics.items():
            if name in DRAWS_WALL_CLOCK_FIELDS or name in ("status", "diverged_at"):
                continue
            if _is_number(value):
                names.setdefault(name, None)
            elif isinstance(value, (list, tuple)) and value and all(_is_number(v) for v in value):
                if names.get(name, 0) is not None:
                    names[name] = max(names.get(name) or 0, len(value))
    table = {"seed": np.asarray(seeds, dtype=np.int64),
             "diverged": np.array([result.status != "ok" for result in results], dtype=np.int64),
             "diverged_at": np.array([np.nan if result.diverged_at is None else result.diverged_at
                                      for result in results], dtype=float)}
    for name, length in names.items():
        values = [result.metrics.get(name) for result in results]
        if length is None:
            table[name] = np.array([v if _is_number(v) else np.nan for v in values], dtype=float)
            continue
        for i in range(length):
            table[f"{name}[{i}]"] = np.array([v[i] if isinstance(v, (list, tuple)) and i < len(v) and _is_number(v[i])
                                              else np.nan for v in values], dtype=float)
    return table


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def draw_summary(table: dict[str, np.ndarray]) -> dict:
    """The draws' counts and the distribution of :data:`DRAW_SUMMARY` over the draws that ran to the end:
    ``draws``, ``draws_diverged``, ``draws_diverged_seeds``, ``<metric>_median``, ``_p05``, ``_p95``, ``_mean``
    (None without such a draw; NaN values of a metric are left out of its figures)."""
    ok = table["diverged"] == 0
    summary = {"draws": int(len(table["seed"])), "draws_diverged": int((~ok).sum()),
               "draws_diverged_seeds": table["seed"][~ok].tolist()}
    for name in DRAW_SUMMARY:
        if name not in table:
            continue
        values = table[name][ok]
        values = values[np.isfinite(values)]
        figures = ((float(np.median(values)), float(np.percentile(values, 5)), float(np.percentile(values, 95)),
                    float(np.mean(values))) if len(values) else (None,) * 4)
        for suffix, figure in zip(("median", "p05", "p95", "mean"), figures, strict=True):
            summary[f"{name}_{suffix}"] = figure
    return summary
