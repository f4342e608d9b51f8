"""Wings-level, constant-altitude trim of the F/A-18 on JSBSim itself.

The unknowns are the angle of attack, the symmetric stabilator and (unless fixed) the throttle;
the residuals are JSBSim's own body accelerations at the initial condition (u-dot, w-dot, q-dot),
driven to zero by ``scipy.optimize.root``. Trimming on the simulator rather than a copy of its
equations means the trimmed state is steady in the very model that flies.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import root

from nnfc_gym.plant.f18 import SURFACE_LIMITS_DEG, F18Plant

G_FPS2 = 32.174049
ALPHA_RANGE_DEG = (-10.0, 35.0)
SETTLE_PASSES = 12


class TrimError(RuntimeError):
    """No trim exists at the requested condition (the reason is in the message)."""


@dataclass(frozen=True, slots=True)
class Trim:
    """A trimmed level-flight condition (deg, ft, Mach; throttle 0..1; residuals in g and
    rad/s^2)."""

    mach: float
    altitude_ft: float
    alpha_deg: float
    theta_deg: float
    stabilator_deg: float
    throttle: float
    throttle_fixed: bool
    udot_g: float
    wdot_g: float
    qdot_rad_s2: float


def _residual(x: np.ndarray, plant: F18Plant, cond: dict, throttle: float | None) -> np.ndarray:
    alpha, stab = float(x[0]), float(x[1])
    thr = throttle if throttle is not None else float(x[2])
    plant.set_initial_condition(
        alpha_deg=alpha, stabilator_deg=stab, throttle=thr, gamma_deg=0.0, **cond
    )
    f = plant.fdm
    r = [
        f["accelerations/wdot-ft_sec2"] / G_FPS2,
        10.0 * f["accelerations/qdot-rad_sec2"],
    ]
    if throttle is None:
        r.append(f["accelerations/udot-ft_sec2"] / G_FPS2)
    return np.array(r)


def trim_plant(
    plant: F18Plant,
    *,
    mach: float,
    altitude_ft: float,
    heading_deg: float = 0.0,
    throttle: float | None = None,
    latitude_deg: float = 0.0,
    longitude_deg: float = 0.0,
    tol: float = 1e-9,
) -> Trim:
    """Trim ``plant`` for level flight and leave it at the trimmed initial condition.

    Raises :class:`TrimError` when no trim exists within the stabilator travel, alpha
    -10..35 deg and throttle 0..1 (e.g. too slow or too high for the thrust)."""
    for name, v in (("mach", mach), ("altitude_ft", altitude_ft), ("heading_deg", heading_deg)):
        if not math.isfinite(v):
            raise ValueError(f"{name} must be finite, got {v!r}")
    if throttle is not None and not (0.0 <= throttle <= 1.0):
        raise ValueError(f"throttle must be in [0, 1], got {throttle!r}")
    cond = dict(
        mach=mach,
        altitude_ft=altitude_ft,
        heading_deg=heading_deg,
        latitude_deg=latitude_deg,
        longitude_deg=longitude_deg,
    )
    best = None
    for alpha0 in (4.0, 10.0, 1.0, 18.0):
        x0 = [alpha0, -2.0] + ([] if throttle is not None else [0.6])
        # JSBSim's alpha-dot at an initial condition uses the accelerations of the previous
        # evaluation, so a reused instance remembers its last flight. Evaluating the start point
        # a few times contracts that memory (by ~1e-2 per pass) below the last bit, which makes
        # the trim, and every run after it, bit-for-bit repeatable on a reused instance.
        for _ in range(SETTLE_PASSES):
            _residual(np.asarray(x0, dtype=float), plant, cond, throttle)
        sol = root(_residual, x0, args=(plant, cond, throttle), method="hybr", tol=tol)
        err = float(np.max(np.abs(sol.fun)))
        if best is None or err < best[1]:
            best = (sol.x, err)
        if err < 1e-6:
            break
    x, err = best
    alpha, stab = float(x[0]), float(x[1])
    thr = throttle if throttle is not None else float(x[2])
    lo, hi = SURFACE_LIMITS_DEG["left_stabilator"]
    where = f"Mach {mach:g}, {altitude_ft:g} ft"
    if err > 1e-5:
        raise TrimError(f"no level trim at {where}: residual {err:.2e} (alpha {alpha:.1f} deg)")
    if not (ALPHA_RANGE_DEG[0] <= alpha <= ALPHA_RANGE_DEG[1]):
        raise TrimError(f"no level trim at {where}: alpha {alpha:.1f} deg out of range")
    if not (lo <= stab <= hi):
        raise TrimError(f"no level trim at {where}: stabilator {stab:.1f} deg beyond travel")
    if throttle is None and not (0.0 <= thr <= 1.0):
        raise TrimError(f"no level trim at {where}: needs throttle {thr:.2f} (thrust limit)")
    for _ in range(2):  # leave the plant at the solution, alpha-dot consistent with it
        _residual(x, plant, cond, throttle)
    f = plant.fdm
    return Trim(
        mach=float(mach),
        altitude_ft=float(altitude_ft),
        alpha_deg=alpha,
        theta_deg=float(f["attitude/theta-deg"]),
        stabilator_deg=stab,
        throttle=float(thr),
        throttle_fixed=throttle is not None,
        udot_g=float(f["accelerations/udot-ft_sec2"]) / G_FPS2,
        wdot_g=float(f["accelerations/wdot-ft_sec2"]) / G_FPS2,
        qdot_rad_s2=float(f["accelerations/qdot-rad_sec2"]),
    )


def trim_level_flight(
    mach: float, altitude_ft: float, *, throttle: float | None = None, plant: F18Plant | None = None
) -> Trim:
    """Level-flight trim at a Mach number and altitude (ft): ``alpha_deg``, ``stabilator_deg``
    (both stabilators, deg) and ``throttle`` (0..1), on a new plant unless one is given."""
    return trim_plant(plant or F18Plant(), mach=mach, altitude_ft=altitude_ft, throttle=throttle)
