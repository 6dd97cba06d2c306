"""Joint friction kernel: τ_f(q̇) = −|G|(B|G|q̇ + Tc(q̇)), the compiled twin of
:meth:`fsmc_lab.core.robots.robot.Robot.friction_torque` (PUMA 560 friction, ``docs/robots.md``).

The coefficients are packed as a (4, n) array (:func:`pack_friction`): link-side viscous B G², the odd and
even parts of the asymmetric Coulomb torque (Tc(σ) = odd σ + even |σ|), and 1/ω_ε of the smooth sign
tanh(q̇/ω_ε) in every column of the last row (0 = exact sign). A robot whose friction is not modelled
packs zeros: the kernel then returns −0.0, which adds like the reference's skipped term.
Same scalar arithmetic as the reference: bit for bit.
"""

from __future__ import annotations

import math

from numba import njit

VISCOUS, COULOMB_ODD, COULOMB_EVEN, INV_WIDTH = 0, 1, 2, 3


@njit(cache=True)
def smooth_sign(v, inv_width):
    """tanh(v/ω_ε), or the exact sign when 1/ω_ε = 0."""
    if inv_width != 0.0:
        return math.tanh(v * inv_width)
    return float((v > 0.0) - (v < 0.0))


@njit(cache=True)
def joint_friction(coefficients, qd, out):
    """τ_f,i = −(B_i q̇_i + odd_i sgn + even_i |sgn|) into ``out`` (Robot.friction_torque)."""
    for i in range(qd.shape[0]):
        sgn = smooth_sign(qd[i], coefficients[INV_WIDTH, i])
        out[i] = -(coefficients[VISCOUS, i] * qd[i] + coefficients[COULOMB_ODD, i] * sgn
                   + coefficients[COULOMB_EVEN, i] * abs(sgn))
