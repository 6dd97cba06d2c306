"""The ``afhc`` and ``afcf`` controllers on the kernels of :mod:`fsmc_lab.kernels.adaptive`: the compensator packed
into arrays and the per-sample law."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from fsmc_lab.core.controllers.task_space import CompiledTaskSpace
from fsmc_lab.kernels.adaptive import (
    AXIS,
    BOUNDED,
    CORES_S,
    CORES_X,
    ESTIMATES,
    FRACTION,
    FS,
    GAMMA,
    GAMMA_KE,
    GAMMA_XI,
    GRAVITY,
    HAS_COMPENSATOR,
    KE_HAT,
    KE_MIN,
    LAM,
    ORIGIN,
    PERIOD,
    ROWS,
    SC,
    SETTINGS,
    SIGNALS,
    SLOPE_BOUND,
    SLOPE_BOUND_MODES,
    SLOPE_MAX,
    STEPS_S,
    STIFFNESS_DAMPING,
    TAU,
    THETA_NORMS,
    UPPER,
    WORLD,
    XC,
    XD_RATE_ADAPTIVE,
    XI_HAT,
    F,
    K,
    S,
    afcf_sample,
    afhc_sample,
)
from fsmc_lab.kernels.run import AFCF, AFHC


def pack_compensator(compensator) -> tuple[np.ndarray, np.ndarray]:
    """(theta, tables) of a :class:`DecentralizedFuzzyCompensator` whose tables share one Θ array
    (``compensator.theta``); placeholders for no compensator. The slope bounds are filled by
    :func:`load_slope_bounds`."""
    if compensator is None:
        return np.zeros((1, 2, 2)), np.zeros((1, 4, 5))
    theta = compensator.theta
    m, n_s, n_x = theta.shape
    tables = np.zeros((m, 4, max(n_x, n_s, 5)))
    for j, table in enumerate(compensator.tables):
        tables[j, CORES_X, :n_x] = table.partition_x.cores
        tables[j, CORES_S, :n_s] = table.partition_s.cores
        tables[j, STEPS_S, :n_s - 1] = table.steps_s
        tables[j, AXIS, GAMMA:UPPER + 1] = compensator.gamma[j], compensator.lower[j], compensator.upper[j]
    return theta, tables


def load_slope_bounds(tables: np.ndarray, bounds) -> None:
    """The compensator's slope bounds (a list per axis, or None = unbounded) into the packed tables."""
    if bounds is None:
        tables[:, AXIS, BOUNDED] = 0.0
        tables[:, AXIS, SLOPE_MAX] = 0.0
    else:
        tables[:, AXIS, BOUNDED] = 1.0
        tables[:, AXIS, SLOPE_MAX] = bounds


# ---------------------------------------------------------------------------------------------- Python side
class CompiledAdaptiveLaw:
    """The per-sample law of an ``afhc`` or ``afcf`` controller on the kernels; :meth:`step` has the
    controller's signature.

    The controller stays the owner of its state: Θ is the compensator's array (the kernel learns into it),
    and ``signals``, ``task.e``/``task.ed``, the compensator's ``output`` and the controller's work vectors
    are rebound to views of the kernel's arrays. k̂_e and ξ̂ are copied back to the controller after every
    sample, and read from it on the first sample after its ``reset()`` (``_steps == 0``), together with the
    slope bounds; the bounds the kernel sets every 10 ms are copied to the compensator's tables.
    """

    def __init__(self, controller) -> None:
        self.controller = ctl = controller
        model = controller.model
        self.m, self.n = controller.m, model.n
        self.space = CompiledTaskSpace(model)
        self.afhc = controller.name == "afhc"
        comp = self.compensator = controller.compensator
        self.theta, self.tables = pack_compensator(comp)
        n_signals = len(controller.signal_names)
        self.work = work = np.zeros((ROWS, max(self.m, n_signals, 12)))
        m = self.m
        work[K, :m], work[LAM, :m] = controller.k, controller.lam
        settings = work[SETTINGS]
        settings[PERIOD] = controller.control_period
        settings[STIFFNESS_DAMPING] = controller.stiffness_damping
        settings[HAS_COMPENSATOR] = comp is not None
        settings[GRAVITY] = controller.gravity_compensation
        settings[SLOPE_BOUND] = SLOPE_BOUND_MODES[controller.slope_bound]
        settings[FRACTION] = controller.slope_bound_fraction
        settings[THETA_NORMS] = n_signals - 2 - m
        if self.afhc:
            settings[GAMMA_KE], settings[GAMMA_XI] = controller.gamma_ke, controller.gamma_xi
            settings[KE_MIN] = controller.ke_min
            settings[XD_RATE_ADAPTIVE] = controller.xd_rate_includes_adaptation
        else:
            settings[WORLD] = controller.world
            work[ORIGIN, :3] = controller.origin
        self._no_gravity = np.zeros(self.n)
        self._mass = np.eye(self.n)  # crba at the last 10 ms sample
        self.tau = work[TAU, :self.n]
        # The controller's state and logged vectors, as views of the kernel's arrays (values kept).
        views = [("signals", work[SIGNALS, :n_signals]), ("s", work[S, :m]), ("task_force", work[F, :m]),
                 ("x_c", work[XC, :m])] + ([] if self.afhc else [("s_c", work[SC, :m])])
        for owner, pairs in ((ctl, views), (ctl.task, [("e", self.space.e), ("ed", self.space.ed)]),
                             (comp, [("output", work[FS, :m])] if comp is not None else [])):
            for name, view in pairs:
                view[:] = getattr(owner, name)
                setattr(owner, name, view)
        self.bounded = comp is not None and ctl.slope_bound != "none"
        self.stride = ctl.theta_stride
        self._loaded = False  # the controller's estimates and bounds are read at the first sample

    def _load_state(self, ref, q=None) -> None:
        """After the controller's reset: k̂_e(0) (the task's when unset), ξ̂(0) and the slope bounds."""
        ctl = self.controller
        self._loaded = True
        if self.afhc:
            ctl.start_estimates(ref)
            self.work[ESTIMATES, KE_HAT], self.work[ESTIMATES, XI_HAT] = ctl.ke_hat, ctl.xi_hat
        if self.compensator is not None:
            load_slope_bounds(self.tables, self.compensator.slope_bounds())

    def loop_arrays(self) -> dict | None:
        """What the run kernel (:mod:`fsmc_lab.kernels.run`) reads of this law, or None on Pinocchio's dynamics.
        The compiled loop takes M(q) and ĝ(q) from the dynamics kernels (:meth:`step` takes them from
        Pinocchio: equal to rounding)."""
        if self.space.dynamics != "compiled":
            return None
        return {"kind": AFHC if self.afhc else AFCF, "law": self.work, "ts": self.space.state,
                "model": self.space.packed, "scratch": self.space.scratch, "signal_row": SIGNALS,
                "signal_count": len(self.controller.signal_names), "theta": self.theta, "tables": self.tables,
                "mass": self._mass, "gravity": np.zeros(self.n), "theta_stride": self.stride,
                "before": self._load_state, "after": self._after_loop}

    def _after_loop(self, samples: int) -> None:
        """What :meth:`step` leaves on the controller after each sample, after a compiled loop of ``samples``."""
        ctl = self.controller
        if self.afhc:
            ctl.ke_hat, ctl.xi_hat = self.work[ESTIMATES, :2].tolist()
        if self.bounded and samples:
            self.compensator.set_slope_bounds(self.tables[:, AXIS, SLOPE_MAX])
        ctl.sample_count += samples

    def step(self, t, q, qd, force, ref) -> np.ndarray:
        ctl, work, space = self.controller, self.work, self.space
        if ctl.sample_count == 0 or not self._loaded:
            self._load_state(ref)
        stride = ctl.sample_count % self.stride == 0
        frame, model, data = ref.frame, space.model, space.data
        if stride:  # every 10 ms: the slope bounds and the loop figure need the model's inertia
            self._mass = pin.crba(model, data, q)
        gravity = pin.computeGeneralizedGravity(model, data, q) if ctl.gravity_compensation else self._no_gravity
        jac6 = space.jacobian(q)
        if self.afhc:
            afhc_sample(work, self.theta, self.tables, space.state, jac6, space.position, space.rotation, qd, force,
                        ref.position, ref.velocity, frame, ref.rotation, ref.angular_velocity, ref.surface_point,
                        gravity, self._mass, ref.force, ref.force_rate, stride)
            ctl.ke_hat, ctl.xi_hat = work[ESTIMATES, :2].tolist()
        else:
            afcf_sample(work, self.theta, self.tables, space.state, jac6, space.position, space.rotation, qd,
                        ref.position, ref.velocity, frame, ref.rotation, ref.angular_velocity, ref.surface_point,
                        gravity, self._mass, ref.force, ref.ke_nominal, stride)
        if stride and self.bounded:  # the bounds in force, readable from Python (run_metrics)
            self.compensator.set_slope_bounds(self.tables[:, AXIS, SLOPE_MAX])
        ctl.sample_count += 1
        return self.tau


def compiled_adaptive_law(controller):
    """The compiled per-sample law of an ``afhc`` / ``afcf`` controller, or None when it has no kernel: afhc on a
    robot other than the 5-DOF tool-axis arm, afcf on one whose task vector is not its joint count (3, 5 or 6),
    compensator tables of different sizes."""
    m, n = controller.m, controller.model.n
    if (controller.name == "afhc" and (m, n) != (5, 5)) or m not in (3, 5, 6) or n != m:
        return None
    comp = controller.compensator
    if comp is not None and comp.theta is None:
        return None
    return CompiledAdaptiveLaw(controller).step
