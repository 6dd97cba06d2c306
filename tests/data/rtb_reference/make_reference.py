"""Generate independent PUMA 560 reference values with the Robotics Toolbox for Python.

These JSON files let the project's Pinocchio models be checked against an
independent implementation (Peter Corke's Robotics Toolbox, DH model
``rtb.models.DH.Puma560``) for the 3-, 5- and 6-link subsets of the arm.

How to run (NOT with the project's own venv -- rtb lives in a throwaway env)::

    python3 -m venv /tmp/rtbenv
    /tmp/rtbenv/bin/pip install roboticstoolbox-python==1.5.0
    /tmp/rtbenv/bin/python tests/data/rtb_reference/make_reference.py

It writes ``puma560_3link.json``, ``puma560_5link.json`` and
``puma560_6link.json`` next to this file.

Versions that produced the committed data:
    roboticstoolbox-python 1.5.0, spatialmath-python 1.1.19,
    numpy 2.4.6 (no pin to numpy<2 was needed), scipy 1.17.1,
    CPython 3.11.7 on Linux x86_64.

State sampling (per n in {3, 5, 6}): ``rng = numpy.random.default_rng(1999 + n)``.
    state 0: q = 0, qd = 0, qdd = 0                          (no draws)
    state 1: q = 0, qd = U(-2, 2)^n, qdd = U(-5, 5)^n        (draw qd, then qdd)
    states 2..11: q = U(lo, hi)^n, then qd = U(-2, 2)^n, then qdd = U(-5, 5)^n,
        where [lo, hi] is the link's qlim shrunk by 10 % of its range from each
        end: lo = qmin + 0.1 (qmax - qmin), hi = qmax - 0.1 (qmax - qmin).

Every recorded quantity is cross-checked inside this script (see ``_checks``);
the worst residuals are stored in ``meta["checks"]``.
"""

from __future__ import annotations

import datetime
import json
import platform
import sys
from importlib.metadata import version
from pathlib import Path

import numpy as np
import roboticstoolbox as rtb

HERE = Path(__file__).resolve().parent
N_STATES = 12
WRIST_OFFSET = 0.4318  # d4 of the PUMA 560: wrist centre lies 0.4318 m along z3


def make_robot(n: int) -> rtb.DHRobot:
    """The first ``n`` links of rtb's DH PUMA 560 (fresh model, links not shared)."""
    puma = rtb.models.DH.Puma560()
    if n == puma.n:
        return puma
    return rtb.DHRobot(puma.links[:n], name=f"Puma560[:{n}]")


def link_table(robot: rtb.DHRobot) -> list[dict]:
    rows = []
    for j, L in enumerate(robot.links):
        rows.append(
            {
                "joint": j + 1,
                "sigma": int(L.sigma),  # 0 = revolute
                "mdh": bool(robot.mdh),  # False = standard (distal) DH
                "theta": float(L.theta),
                "offset": float(L.offset),
                "d": float(L.d),
                "a": float(L.a),
                "alpha": float(L.alpha),
                "m": float(L.m),
                "r": [float(x) for x in np.asarray(L.r).ravel()],
                "I": np.asarray(L.I, dtype=float).reshape(3, 3).tolist(),
                "Jm": float(L.Jm),
                "G": float(L.G),
                "B": float(L.B),
                "Tc": [float(x) for x in np.asarray(L.Tc).ravel()],  # [Tc+, Tc-], motor side
                "qlim": [float(x) for x in np.asarray(L.qlim).ravel()],
            }
        )
    return rows


def draw_states(robot: rtb.DHRobot, n: int) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(1999 + n)
    qlim = np.asarray(robot.qlim, dtype=float)  # shape (2, n): [min; max]
    span = qlim[1] - qlim[0]
    lo, hi = qlim[0] + 0.1 * span, qlim[1] - 0.1 * span
    z = np.zeros(n)
    states = [(z.copy(), z.copy(), z.copy())]
    qd = rng.uniform(-2.0, 2.0, n)
    qdd = rng.uniform(-5.0, 5.0, n)
    states.append((z.copy(), qd, qdd))
    while len(states) < N_STATES:
        q = rng.uniform(lo, hi)
        qd = rng.uniform(-2.0, 2.0, n)
        qdd = rng.uniform(-5.0, 5.0, n)
        states.append((q, qd, qdd))
    return states


def spec_friction(robot: rtb.DHRobot, qd: np.ndarray) -> np.ndarray:
    """Project spec: tau_f = -|G| (B |G| qd + Tc(qd)), Tc = Tc+ (qd>0), Tc- (qd<0), 0 at 0."""
    out = np.zeros(robot.n)
    for j, L in enumerate(robot.links):
        G = abs(L.G)
        tc = L.Tc[0] if qd[j] > 0 else (L.Tc[1] if qd[j] < 0 else 0.0)
        out[j] = -G * (L.B * G * qd[j] + tc)
    return out


class _Worst:
    def __init__(self) -> None:
        self.v: dict[str, float] = {}

    def add(self, key: str, a, b) -> None:
        err = float(np.max(np.abs(np.asarray(a, float) - np.asarray(b, float)))) if np.size(a) else 0.0
        self.v[key] = max(self.v.get(key, 0.0), err)


def build(n: int) -> dict:
    robot = make_robot(n)
    assert robot.n == n
    nf = robot.nofriction(coulomb=True, viscous=True)
    for L in nf.links:  # verify the friction really is gone
        assert L.B == 0.0 and np.all(np.asarray(L.Tc) == 0.0)
    assert np.allclose(robot.gravity, [0.0, 0.0, -9.81])

    # robot with the motor inertia removed, to see whether inertia() includes Jm*G^2
    no_jm = make_robot(n)
    for L in no_jm.links:
        L.Jm = 0.0
    armature = np.array([L.Jm * L.G**2 for L in robot.links])

    worst = _Worst()
    states_out = []
    for q, qd, qdd in draw_states(robot, n):
        M = robot.inertia(q)
        g = robot.gravload(q)
        rnea = nf.rne(q, qd, qdd)
        rnea_f = robot.rne(q, qd, qdd)
        fric = robot.friction(qd)
        C_qd = robot.coriolis(q, qd) @ qd
        T = robot.fkine(q).A

        # --- cross-checks -------------------------------------------------
        worst.add("M - M.T", M, M.T)
        worst.add("M - (M_noJm + diag(Jm G^2))", M, no_jm.inertia(q) + np.diag(armature))
        worst.add("M(nofriction) - M", nf.inertia(q), M)
        worst.add("rnea - (M qdd + C qd + g)", rnea, M @ qdd + C_qd + g)
        worst.add("rnea_with_friction - (rnea - friction)", rnea_f, rnea - fric)
        worst.add("friction - spec tau_f", fric, spec_friction(robot, qd))
        worst.add("rne(C) - rne_python (with friction)", rnea_f, robot.rne_python(q, qd, qdd))
        worst.add("rne(C) - rne_python (no friction)", rnea, nf.rne_python(q, qd, qdd))
        worst.add("g - rne(q,0,0,gravity=(0,0,-9.81))", g, robot.rne(q, 0 * q, 0 * q, gravity=[0, 0, -9.81]))
        worst.add("gravload(+9.81) + gravload(-9.81)", robot.gravload(q, gravity=[0, 0, 9.81]), -g)
        worst.add("C_qd - rne_nf(q,qd,0,grav=0)", C_qd, nf.rne(q, qd, 0 * q, gravity=[0, 0, 0]))

        st = {
            "q": q.tolist(),
            "qd": qd.tolist(),
            "qdd": qdd.tolist(),
            "M": M.tolist(),
            "g": g.tolist(),
            "rnea": rnea.tolist(),
            "rnea_with_friction": rnea_f.tolist(),
            "friction": fric.tolist(),
            "C_qd": C_qd.tolist(),
            "tool_T": T.tolist(),
        }
        if n == 3:
            wc = T[:3, 3] + WRIST_OFFSET * T[:3, 2]
            # cross-check: frame 6 origin of the full arm (a4=a5=d5=d6=0) is the wrist centre
            full = rtb.models.DH.Puma560()
            worst.add("wrist_centre - fkine6(q,0,0,0).t", wc, full.fkine(np.r_[q, 0, 0, 0]).t)
            st["wrist_centre"] = wc.tolist()
        states_out.append(st)

    # friction spot checks incl. qd = 0 exactly (Coulomb term uses sign(qd) exactly)
    for qd in (np.zeros(n), np.full(n, 1e-12), np.full(n, -1e-12), np.full(n, 0.7), np.full(n, -1.3)):
        worst.add("friction - spec tau_f", robot.friction(qd), spec_friction(robot, qd))
    assert np.all(robot.friction(np.zeros(n)) == 0.0)

    for k, v in worst.v.items():
        assert v < 1e-9, (n, k, v)

    meta = {
        "source": "roboticstoolbox-python rtb.models.DH.Puma560(); "
        + ("full 6-link robot" if n == 6 else f"rtb.DHRobot(puma.links[:{n}])"),
        "n": n,
        "versions": {
            "roboticstoolbox-python": version("roboticstoolbox-python"),
            "spatialmath-python": version("spatialmath-python"),
            "numpy": np.__version__,
            "scipy": version("scipy"),
            "python": sys.version.split()[0],
            "platform": platform.platform(),
        },
        "date": datetime.date.today().isoformat(),
        "rng": f"numpy.random.default_rng({1999 + n}); see make_reference.py for draw order",
        "gravity": [float(x) for x in robot.gravity],
        "units": "SI: rad, rad/s, rad/s^2, m, kg, kg m^2, N m",
        "notes": {
            "dh": "Standard (distal) DH, all offsets 0, base and tool = identity. "
            "d1 = 26.45 inch = 0.67183 m (pedestal included), d3 = 0.15005, d4 = 0.4318; "
            "a2 = 0.4318, a3 = 0.0203.",
            "M": "robot.inertia(q) INCLUDES the motor (armature) inertia: "
            "M_rtb = M_rigid + diag(Jm * G^2) (checked against a copy with Jm = 0). "
            "It is computed from rne(q, 0, e_j, gravity=0), so friction does not enter.",
            "g": "robot.gravload(q) = rne(q, 0, 0) with gravity (0, 0, -9.81) in the world/base "
            "frame (rtb's default robot.gravity). It is the joint torque the actuators must "
            "supply to hold the arm static, i.e. the g(q) in tau = M qdd + C qd + g.",
            "rnea": "nofriction(coulomb=True, viscous=True).rne(q, qd, qdd) = M qdd + C qd + g "
            "with M including Jm G^2 (note: nofriction()'s default is viscous=False, "
            "which would keep the viscous term).",
            "friction": "robot.friction(qd)_j = -|G_j| (B_j |G_j| qd_j + Tc_j(qd_j)), "
            "Tc_j = Tc[0] (= Tc+, > 0) if qd_j > 0, Tc[1] (= Tc-, < 0) if qd_j < 0, 0 if qd_j == 0 "
            "(exact sign test, no smoothing, no stiction). B, Tc are motor-side values. "
            "It is the torque friction APPLIES to the joint (opposes motion: negative for qd > 0). "
            "Identical to the project's spec tau_f.",
            "rnea_with_friction": "robot.rne(q, qd, qdd) = rnea - friction(qd) "
            "(rtb subtracts the applied friction torque, i.e. adds the torque needed to overcome it).",
            "C_qd": "robot.coriolis(q, qd) @ qd (friction removed internally by rtb), "
            "equal to nofriction rne(q, qd, 0, gravity=0).",
            "tool_T": "robot.fkine(q).A: pose of the last DH frame of the subset in the base frame.",
            "wrist_centre": "n=3 only: T3[:3,3] + 0.4318 * T3[:3,2] (0.4318 m along z3 = origin of "
            "frames 4..6 of the full arm).",
            "rne_backend": "values from rtb's C extension (frne); agree with rne_python to the "
            "residuals in 'checks'.",
        },
        "checks": worst.v,
    }
    return {"meta": meta, "links": link_table(robot), "states": states_out}


def main() -> None:
    for n in (3, 5, 6):
        data = build(n)
        path = HERE / f"puma560_{n}link.json"
        path.write_text(json.dumps(data, indent=1) + "\n")
        print(f"wrote {path} ({len(data['states'])} states); worst check residual "
              f"{max(data['meta']['checks'].values()):.3e}")


if __name__ == "__main__":
    main()
