"""Linear loop-gain design for the feedback-linearized loops (Kim & Calise 1997, Sec. III.C).

With the inversion error cancelled, each attitude channel obeys the error dynamics
``e'' + kd e' + kp e = 0`` (Eqs. 8-9, ``e = x_c - x``). The paper specifies a 1% settling time
of 0.8 s and damping 0.707 for the attitude loops and a 2.4 s 1% settling time for the outer
(command augmentation) loop.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "DEFAULT_ATTITUDE_DAMPING",
    "DEFAULT_ATTITUDE_SETTLING_S",
    "DEFAULT_OUTER_SETTLING_S",
    "AttitudeLoopGains",
    "first_order_time_constant",
    "pd_gains",
]

DEFAULT_ATTITUDE_SETTLING_S = 0.8  # 1% settling time of the attitude loops, s (Sec. III.C)
DEFAULT_ATTITUDE_DAMPING = 0.707  # damping ratio of the attitude loops (Sec. III.C)
DEFAULT_OUTER_SETTLING_S = 2.4  # 1% settling time of the outer nz / CAS loop, s (Sec. III.C)


def pd_gains(settling_time_s: float, damping: float, band: float = 0.01) -> tuple[float, float]:
    """PD gains ``(kp [1/s^2], kd [1/s])`` for ``e'' + kd e' + kp e = 0`` (Eqs. 8-9).

    The settling time is defined by the exponential envelope of the underdamped step/initial
    condition response, ``|e(t)| <= exp(-zeta wn t) / sqrt(1 - zeta^2)`` for ``e(0)=1, e'(0)=0``:
    the envelope reaches ``band`` at

        ts = -ln(band * sqrt(1 - zeta^2)) / (zeta * wn),

    so ``wn = -ln(band sqrt(1 - zeta^2)) / (zeta ts)``, ``kp = wn^2``, ``kd = 2 zeta wn``.
    The actual response is inside the band from ``ts`` on (it may enter somewhat earlier).
    Requires ``0 < damping < 1``. Paper default (attitude loops): 0.8 s, 0.707
    -> wn = 8.755 rad/s, kp = 76.65, kd = 12.38.
    """
    if not 0.0 < damping < 1.0:
        raise ValueError(f"damping must be in (0, 1) for the envelope definition, got {damping}")
    if settling_time_s <= 0.0 or not 0.0 < band < 1.0:
        raise ValueError("settling_time_s must be > 0 and band in (0, 1)")
    wn = -math.log(band * math.sqrt(1.0 - damping * damping)) / (damping * settling_time_s)
    return wn * wn, 2.0 * damping * wn


def first_order_time_constant(settling_time_s: float, band: float = 0.01) -> float:
    """Time constant ``tau [s]`` of a first-order lag reaching the ``band`` at ``ts``.

    ``exp(-ts / tau) = band`` gives ``tau = ts / ln(1/band)``; used for the outer normal-
    acceleration loop (first order, no overshoot, 2.4 s 1% settling -> tau = 0.521 s).
    """
    if settling_time_s <= 0.0 or not 0.0 < band < 1.0:
        raise ValueError("settling_time_s must be > 0 and band in (0, 1)")
    return settling_time_s / math.log(1.0 / band)


@dataclass(frozen=True, eq=False)
class AttitudeLoopGains:
    """PD gains of the attitude channels (phi, theta, psi): ``kp [1/s^2]``, ``kd [1/s]``, (3,).

    Arrays are stored as read-only float copies.
    """

    kp: np.ndarray
    kd: np.ndarray

    def __post_init__(self) -> None:
        for name in ("kp", "kd"):
            arr = np.array(getattr(self, name), dtype=float).reshape(3)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @classmethod
    def from_spec(
        cls,
        settling_time_s: float = DEFAULT_ATTITUDE_SETTLING_S,
        damping: float = DEFAULT_ATTITUDE_DAMPING,
    ) -> AttitudeLoopGains:
        """Same 1% settling time and damping in all three channels (paper: 0.8 s, 0.707)."""
        kp, kd = pd_gains(settling_time_s, damping)
        return cls(kp=np.full(3, kp), kd=np.full(3, kd))
