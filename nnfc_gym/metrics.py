"""Tracking metrics and the env's reward, as plain functions over floats or numpy arrays.

The env computes its per-plant-step reward with :func:`reward_terms` / :func:`step_reward`, and
the benchmarks score recorded trajectories with the same functions, so both report the same
numbers. Units are in the argument names: ``_deg_s`` deg/s, ``_g`` g, ``_deg`` deg, ``_s`` s.

Every function taking signals accepts Python floats or equally shaped numpy arrays (the
arithmetic is elementwise), except where an array is required (noted).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from nnfc_gym.plant import SURFACE_RATE_LIMITS_DEG_S

__all__ = [
    "INNER_SETTLE_S",
    "OUTER_SETTLE_S",
    "RewardConfig",
    "StepMetrics",
    "first_order_step_metrics",
    "reward_terms",
    "rms",
    "settled_mask",
    "step_reward",
    "surface_rate_rms_deg_s",
    "surface_rates_deg_s",
    "tracking_errors",
]


@dataclass(frozen=True, slots=True)
class RewardConfig:
    """Weights and normalising scales of the tracking reward (see :func:`reward_terms`).

    ``p_scale_deg_s``, ``nz_scale_g``, ``beta_scale_deg``: the error that costs 1 (times its
    weight); ``rate_limits_deg_s``: actuator rate limits (left stabilator, right stabilator,
    rudder) that normalise the surface rates; ``w_*``: weights. ``termination_penalty`` is
    subtracted once on the env step that *terminates* (leaves the envelope, hits the ground or
    diverges); it is 0 by default so the reward is exactly the documented quadratic, but note
    that with an always-negative reward an RL agent may learn to end episodes early unless it
    is set (e.g. to the cost of the remaining steps).
    """

    p_scale_deg_s: float = 10.0
    nz_scale_g: float = 1.0
    beta_scale_deg: float = 2.0
    w_p: float = 1.0
    w_nz: float = 1.0
    w_beta: float = 0.5
    w_rate: float = 0.01
    rate_limits_deg_s: tuple[float, float, float] = (
        SURFACE_RATE_LIMITS_DEG_S["left_stabilator"],
        SURFACE_RATE_LIMITS_DEG_S["right_stabilator"],
        SURFACE_RATE_LIMITS_DEG_S["rudder"],
    )
    termination_penalty: float = 0.0

    def __post_init__(self) -> None:
        for name in ("p_scale_deg_s", "nz_scale_g", "beta_scale_deg"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"RewardConfig.{name} must be finite and > 0, got {v!r}")
        for name in ("w_p", "w_nz", "w_beta", "w_rate", "termination_penalty"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"RewardConfig.{name} must be finite and >= 0, got {v!r}")
        rl = tuple(float(v) for v in self.rate_limits_deg_s)
        if len(rl) != 3 or not all(math.isfinite(v) and v > 0 for v in rl):
            raise ValueError(
                "RewardConfig.rate_limits_deg_s must be 3 finite values > 0 (deg/s), "
                f"got {self.rate_limits_deg_s!r}"
            )
        object.__setattr__(self, "rate_limits_deg_s", rl)


DEFAULT_REWARD = RewardConfig()


def tracking_errors(p_cmd_deg_s, p_deg_s, nz_cmd_g, nz_g, beta_cmd_deg, beta_deg):
    """Command minus response: ``(p_err_deg_s, nz_err_g, beta_err_deg)``."""
    return p_cmd_deg_s - p_deg_s, nz_cmd_g - nz_g, beta_cmd_deg - beta_deg


def reward_terms(
    p_err_deg_s,
    nz_err_g,
    beta_err_deg,
    left_stab_rate_deg_s,
    right_stab_rate_deg_s,
    rudder_rate_deg_s,
    config: RewardConfig = DEFAULT_REWARD,
):
    """The four non-negative cost terms of one plant step, ``(p, nz, beta, rate)``:

    - ``p    = w_p    * (p_err_deg_s  / p_scale_deg_s)^2``
    - ``nz   = w_nz   * (nz_err_g     / nz_scale_g)^2``
    - ``beta = w_beta * (beta_err_deg / beta_scale_deg)^2``
    - ``rate = w_rate * sum_i (surface_rate_i_deg_s / rate_limit_i_deg_s)^2`` over the left
      stabilator, right stabilator and rudder *position* rates (deg/s).
    """
    c = config
    ep = p_err_deg_s / c.p_scale_deg_s
    en = nz_err_g / c.nz_scale_g
    eb = beta_err_deg / c.beta_scale_deg
    l0, l1, l2 = c.rate_limits_deg_s
    u0 = left_stab_rate_deg_s / l0
    u1 = right_stab_rate_deg_s / l1
    u2 = rudder_rate_deg_s / l2
    return (
        c.w_p * ep * ep,
        c.w_nz * en * en,
        c.w_beta * eb * eb,
        c.w_rate * (u0 * u0 + u1 * u1 + u2 * u2),
    )


def step_reward(
    p_err_deg_s,
    nz_err_g,
    beta_err_deg,
    left_stab_rate_deg_s,
    right_stab_rate_deg_s,
    rudder_rate_deg_s,
    config: RewardConfig = DEFAULT_REWARD,
):
    """The reward of one plant step: ``-(p + nz + beta + rate)`` of :func:`reward_terms`."""
    a, b, c, d = reward_terms(
        p_err_deg_s,
        nz_err_g,
        beta_err_deg,
        left_stab_rate_deg_s,
        right_stab_rate_deg_s,
        rudder_rate_deg_s,
        config,
    )
    return -(a + b + c + d)


def rms(x) -> float:
    """Root mean square of all elements of ``x`` (NaN for an empty input)."""
    a = np.asarray(x, dtype=float)
    if a.size == 0:
        return math.nan
    return float(np.sqrt(np.mean(a * a)))


INNER_SETTLE_S = 0.8
"""1 % settling time (s) the paper's inner attitude loops are designed for (Kim & Calise 1997,
Sec. III.A: 0.8 s, damping 0.707): the settling allowance of the roll-rate error after a roll
command step. A command step cannot be followed instantly; an RMS error over the whole command
phase carries the designed rise as well as the tracking error."""
OUTER_SETTLE_S = 2.4
"""1 % settling time (s) of the paper's outer (nz) loop (Sec. III.A: first order, 2.4 s), the
slower of the CAS's two time scales: the allowance after any command step before an error
counts as persistent (the left-stabilator inversion error's ``settled`` RMS)."""


def settled_mask(t_s, cmd, settle_s: float = INNER_SETTLE_S) -> np.ndarray:
    """Boolean mask of the samples at least ``settle_s`` seconds after the last change of the
    piecewise-constant ``cmd`` (1-D, sampled at the times ``t_s`` in s; the first sample counts
    as a change). ``rms(err[settled_mask(t, cmd) & (cmd != 0)])`` is the tracking error of a
    command phase once the designed response to its step has settled."""
    t = np.asarray(t_s, dtype=float)
    c = np.asarray(cmd, dtype=float)
    if not (t.ndim == c.ndim == 1 and t.shape == c.shape):
        raise ValueError(f"t_s and cmd must be 1-D of equal length, got {t.shape}, {c.shape}")
    if not (math.isfinite(settle_s) and settle_s >= 0.0):
        raise ValueError(f"settle_s must be finite and >= 0, got {settle_s!r}")
    if t.size == 0:
        return np.zeros(0, dtype=bool)
    change = np.ones(t.size, dtype=bool)
    change[1:] = c[1:] != c[:-1]
    last_change = np.maximum.accumulate(np.where(change, np.arange(t.size), 0))
    return t - t[last_change] >= settle_s


def surface_rates_deg_s(surfaces_deg, dt_s: float) -> np.ndarray:
    """Backward-difference rates (deg/s) of sampled surface positions (deg), sampled every
    ``dt_s`` s along axis 0: shape ``(n - 1, ...)``."""
    if not (math.isfinite(dt_s) and dt_s > 0):
        raise ValueError(f"dt_s must be finite and > 0, got {dt_s!r}")
    return np.diff(np.asarray(surfaces_deg, dtype=float), axis=0) / dt_s


def surface_rate_rms_deg_s(surfaces_deg, dt_s: float):
    """RMS rate (deg/s) of each surface: ``surfaces_deg`` is ``(n,)`` (returns a float) or
    ``(n, m)`` positions in deg sampled every ``dt_s`` s (returns ``(m,)``)."""
    rates = surface_rates_deg_s(surfaces_deg, dt_s)
    if rates.shape[0] == 0:
        raise ValueError("need at least two samples to compute a rate")
    out = np.sqrt(np.mean(rates * rates, axis=0))
    return float(out) if out.ndim == 0 else out


class StepMetrics(NamedTuple):
    """Response to one command step: when (s) and how big (command units) the step was, the
    overshoot (% of the step size, >= 0) and the 1 % settling time (s after the step; NaN when
    the response has not settled by the end of the window)."""

    step_time_s: float
    step_size: float
    overshoot_pct: float
    settling_time_s: float


def first_order_step_metrics(t_s, cmd, y, *, band: float = 0.01) -> StepMetrics:
    """Overshoot and settling time of the response ``y`` to the largest step in ``cmd``.

    ``t_s``, ``cmd`` and ``y`` are equal-length 1-D arrays (the command and the response sampled
    together). The largest step is the largest ``|cmd[k] - cmd[k-1]|``; it happens at
    ``t_s[k]``, and its response window runs from sample ``k`` to the next change of ``cmd``
    (or the end). Overshoot is the largest excursion of ``y`` past the new command, in the
    step's direction, in % of ``|step|``. The settling time is measured from ``t_s[k]`` to the
    first sample after which ``|y - cmd|`` stays within ``band * |step|`` (1 % by default) to the
    end of the window; the crossing is interpolated linearly between samples.
    Raises ``ValueError`` if ``cmd`` has no step.
    """
    t = np.asarray(t_s, dtype=float)
    c = np.asarray(cmd, dtype=float)
    yy = np.asarray(y, dtype=float)
    if not (t.ndim == c.ndim == yy.ndim == 1 and t.shape == c.shape == yy.shape):
        raise ValueError(
            f"t_s, cmd and y must be 1-D of equal length, got {t.shape}, {c.shape}, {yy.shape}"
        )
    if t.size < 2:
        raise ValueError("need at least two samples")
    dc = np.diff(c)
    k = int(np.argmax(np.abs(dc))) + 1
    step = float(dc[k - 1])
    if step == 0.0:
        raise ValueError("the command has no step")
    later = np.flatnonzero(dc[k:] != 0.0)
    end = k + int(later[0]) + 1 if later.size else t.size  # exclusive
    target = float(c[k])
    tw = t[k:end]
    err = yy[k:end] - target
    over = float(np.max(err * math.copysign(1.0, step))) / abs(step) * 100.0
    overshoot_pct = max(over, 0.0)
    tol = band * abs(step)
    outside = np.flatnonzero(np.abs(err) > tol)
    if outside.size == 0:
        settling = 0.0
    else:
        j = int(outside[-1])
        if j == tw.size - 1:
            settling = math.nan
        else:
            # interpolate where |err| crosses tol between samples j and j + 1
            e0, e1 = abs(float(err[j])), abs(float(err[j + 1]))
            frac = (e0 - tol) / (e0 - e1) if e0 != e1 else 1.0
            settling = float(tw[j] + frac * (tw[j + 1] - tw[j]) - t[k])
    return StepMetrics(float(t[k]), step, overshoot_pct, settling)
