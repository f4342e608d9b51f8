"""Control allocation with priorities, surface-failure and feedback-delay detection (beyond the
paper).

The inverse (NN1 or the exact one) returns the deflections (deg; left stabilator, right
stabilator, rudder) that would produce the three required moments if every surface worked and
none were limited. Two stages turn that into a command the aircraft can use:

- :class:`SurfaceMonitor` detects, from the agent's own observation only, a surface that does
  not follow its command (stuck, hard-over): it flies a model of each healthy actuator (the
  plant's first-order lag and rate limit, as JSBSim runs them) on the commands sent and flags a
  surface whose measured position stays more than ``threshold_deg`` (0.5 deg) from the model's
  for ``confirm_steps`` (3) control steps. The flag latches for the episode. On healthy
  actuators at the env's frame_skip 1 the model matches the measured positions to 1e-6 deg.
  Detection time: the time the failure takes to open the 0.5 deg gap, plus 3 steps (17 ms at
  5.8 ms): a hard-over at the 40 deg/s rate limit is flagged about 0.03 s after its onset, a
  stuck surface 17 ms after its command moves 0.5 deg away from where it stuck. A surface whose
  effectiveness is lost but that still moves is not detected here: that is NN2's job.
- :func:`allocate` honours **pitch before roll**: the stabilators' symmetric part (pitch,
  ``(left + right) / 2``) is met first within travel, and roll (the differential part) gets
  what travel is left; the rudder (yaw and sideslip) has its own travel. A stabilator flagged
  by the monitor is taken as fixed at its measured position and the other one alone provides
  the symmetric moment (``2 s - x``), so losing one stabilator costs roll, not pitch. The stabs'
  pitch and roll power are taken as equal and opposite (true of the model's control
  derivatives to within a few per cent); rate limits are left to the actuators and the hedge.
  With a failed stabilator the roll it makes cannot be trimmed out (the rudder's roll power is
  a fraction of a stabilator's), so the healthy one weighs roll against pitch with
  ``roll_weight`` (pure pitch priority lets the roll run away; measured, see
  ``agents.fl_policy.FLConfig.failed_roll_weight``). In the agents' degraded mode
  (``agents.fl_policy.FLConfig.failed_stab_degraded``, the default) the weight is 0.
- **Sideslip before roll** (:func:`yaw_balance`, ``yaw_row``): the inverse solved its rudder
  together with the stabilator roll it asked for; when the allocation moves a stabilator away
  from that (travel, pitch priority, a flagged surface) the rudder is re-solved, with the
  control derivatives, for the yawing moment the inverse asked for, so it does not spend its
  travel on a roll the stabilators no longer make (the sideslip it then builds in a fast roll
  turns into angle of attack, ``alpha' = q - p beta``, and past the g limit).
- :class:`FeedbackDelayMonitor` detects a delayed body-rate sensor from the kinematic
  consistency of the measured attitude and rates, and estimates the delay (the agents then fly
  a Smith predictor on that rate: ``agents.fl_policy.FLConfig.delay_monitor``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from agents.cas import body_accel_values

Vec3 = tuple[float, float, float]
STAB_LAG_RAD_S = 30.0
RUDDER_LAG_RAD_S = 40.0
"""First-order bandwidths of the plant's actuators (``systems/f18-fcs.xml``, rad/s): the
stabilators' and the rudder's, for the agents' actuator models (hedging, the surface monitor,
the gain-scheduled design)."""

__all__ = [
    "FeedbackDelayMonitor",
    "SurfaceMonitor",
    "allocate",
    "stab_pitch_priority",
    "yaw_balance",
]


def stab_pitch_priority(d_left: float, d_right: float, lo: float, hi: float) -> tuple[float, float]:
    """Stabilator commands (deg) within travel ``[lo, hi]`` (deg) that keep the symmetric part
    ``s = (left + right) / 2`` (pitch), clipped to travel, and give the differential part
    ``a = (left - right) / 2`` (roll) what is left: ``s + a`` and ``s - a`` both in travel.
    Commands already inside travel come back unchanged (bit for bit)."""
    if lo <= d_left <= hi and lo <= d_right <= hi:
        return d_left, d_right
    s = 0.5 * (d_left + d_right)
    a = 0.5 * (d_left - d_right)
    s = lo if s < lo else (hi if s > hi else s)
    room = min(hi - s, s - lo)  # |a| <= room keeps both surfaces inside travel
    a = -room if a < -room else (room if a > room else a)
    return s + a, s - a


def allocate(
    d_des: Vec3, act: Vec3, failed: tuple[bool, bool, bool],
    travel: Sequence[tuple[float, float]], roll_weight: float = 0.0,
    rudder_limit_deg: float | None = None, yaw_row: Vec3 | None = None,
) -> Vec3:  # fmt: skip
    """The surface commands (deg) for the inverse's deflections ``d_des`` (deg) with pitch
    before roll (:func:`stab_pitch_priority`), the surfaces' measured positions ``act`` (deg),
    the monitor's ``failed`` flags and each surface's travel ``(lo, hi)`` (deg). A failed surface
    is commanded to where it is; the healthy stabilator then minimizes ``e_pitch^2 +
    roll_weight e_roll^2`` (errors of the symmetric and differential parts, deg): 0 gives
    it the whole symmetric share (``2 s - x`` for the failed one at ``x``), 1 ignores the
    failure. Degraded mode, one stabilator flagged: with ``rudder_limit_deg`` (deg) the
    rudder command is also held within +-``rudder_limit_deg`` of neutral, so the inverse
    cannot spend the rudder on a roll it cannot win (its roll power is a fraction of the
    failed stabilator's; the yaw rate that builds drives the roll-yaw inertial coupling into
    pitch); beta and yaw damping keep that much authority. With ``yaw_row`` (dCn per deg of
    each surface) the rudder is first re-solved by :func:`yaw_balance` whenever the stabilator
    commands differ from ``d_des`` (unchanged bit for bit otherwise)."""
    (lo, hi), _, (rlo, rhi) = travel
    d0, d1, d2 = d_des
    f0, f1, f2 = failed
    w = roll_weight
    if f0 != f1:
        x = act[0] if f0 else act[1]
        s, a = 0.5 * (d0 + d1), 0.5 * (d0 - d1) if f0 else 0.5 * (d1 - d0)
        half = 0.5 * (hi - lo)  # a roll demand beyond what travel could ever give is not weighed
        a = -half if a < -half else (half if a > half else a)
        u = (2.0 * s - x + w * (x - 2.0 * a)) / (1.0 + w)
        u = lo if u < lo else (hi if u > hi else u)
        d0, d1 = (x, u) if f0 else (u, x)
    elif f0 and f1:
        d0, d1 = act[0], act[1]
    else:
        d0, d1 = stab_pitch_priority(d0, d1, lo, hi)
    if f2:
        d2 = act[2]
    else:
        if yaw_row is not None and (d0 != d_des[0] or d1 != d_des[1]):
            d2 = yaw_balance(d_des, (d0, d1), yaw_row)
        if rudder_limit_deg is not None and f0 != f1:
            rlo, rhi = max(rlo, -rudder_limit_deg), min(rhi, rudder_limit_deg)
        d2 = rlo if d2 < rlo else (rhi if d2 > rhi else d2)
    return d0, d1, d2


def yaw_balance(d_des: Vec3, stabs: tuple[float, float], yaw_row: Vec3) -> float:
    """The rudder command (deg) that keeps the yawing moment the inverse asked for when the
    stabilators are commanded to ``stabs`` (deg) instead of its ``d_des`` (deg): with the yaw
    row of the control derivatives ``yaw_row`` (dCn per deg of left stab, right stab, rudder),
    ``d_r = d_des_r - (Bn_l (l - l_des) + Bn_r (r - r_des)) / Bn_rud``. The rudder then answers
    sideslip and yaw, not the roll the allocation gave up (reconfiguration by the model's
    control derivatives; the rudder's own yaw power is the largest of the three)."""
    n0, n1, n2 = yaw_row
    if not n2:
        return d_des[2]
    return d_des[2] - (n0 * (stabs[0] - d_des[0]) + n1 * (stabs[1] - d_des[1])) / n2


class SurfaceMonitor:
    """Detects surfaces that do not follow their commands (deg), from measured positions only.

    The model of each healthy actuator is the plant's (``systems/f18-fcs.xml``, as JSBSim runs
    it): a first-order lag ``a / (s + a)`` (``lags_rad_s``, Tustin-discretized at the control
    step ``dt_s``, s), then a rate limit (``rates_deg_s``). :meth:`update` is called once per
    step with the measured positions before the new command, :meth:`commanded` after it."""

    def __init__(
        self, lags_rad_s: Vec3, rates_deg_s: Vec3, dt_s: float, threshold_deg: float = 0.5,
        confirm_steps: int = 3,
    ):  # fmt: skip
        if not (threshold_deg > 0.0 and confirm_steps >= 1 and dt_s > 0.0):
            raise ValueError("threshold_deg and dt_s must be > 0 and confirm_steps >= 1")
        self._ca = tuple(dt_s * a / (2.0 + dt_s * a) for a in lags_rad_s)
        self._cb = tuple((2.0 - dt_s * a) / (2.0 + dt_s * a) for a in lags_rad_s)
        self._rate_dt = tuple(r * dt_s for r in rates_deg_s)
        self.threshold_deg, self.confirm_steps = threshold_deg, confirm_steps
        self.reset()

    def reset(self) -> None:
        """Forget the model and the flags (start of an episode)."""
        self._model: list[float] | None = None  # rate-limited outputs (deg)
        self._lag: list[float] = []  # lag outputs (deg)
        self._last_cmd: list[float] = []
        self._count = [0, 0, 0]
        self.failed: tuple[bool, bool, bool] = (False, False, False)
        self.detected_step: list[int | None] = [None, None, None]
        """The step (1 = the episode's first) at which each surface was flagged, or None."""
        self._steps = 0

    def residual_deg(self, act: Vec3) -> Vec3 | None:
        """Measured minus modelled positions (deg), None before the first step."""
        m = self._model
        return None if m is None else (act[0] - m[0], act[1] - m[1], act[2] - m[2])

    def update(self, act: Vec3) -> tuple[bool, bool, bool]:
        """Compare the measured positions ``act`` (deg) with the healthy-actuator model; returns
        the (latched) failure flags per surface."""
        self._steps += 1
        m = self._model
        if m is None:
            self._model, self._lag, self._last_cmd = list(act), list(act), list(act)
            return self.failed
        flags = list(self.failed)
        for i in range(3):
            if flags[i]:
                continue
            if abs(act[i] - m[i]) > self.threshold_deg:
                self._count[i] += 1
                if self._count[i] >= self.confirm_steps:
                    flags[i] = True
                    self.detected_step[i] = self._steps
            else:
                self._count[i] = 0
        self.failed = (flags[0], flags[1], flags[2])
        return self.failed

    def commanded(self, d: Vec3) -> None:
        """Advance the healthy-actuator model one step on this step's command ``d`` (deg)."""
        m = self._model
        if m is None:
            return
        lag, last = self._lag, self._last_cmd
        for i in range(3):
            lag[i] = self._ca[i] * (d[i] + last[i]) + self._cb[i] * lag[i]
            last[i] = d[i]
            step, s = lag[i] - m[i], self._rate_dt[i]
            m[i] += -s if step < -s else (s if step > s else step)
            if not math.isfinite(m[i]):
                m[i] = lag[i] = last[i] = d[i]


_PI, _TWO_PI = math.pi, 2.0 * math.pi  # FeedbackDelayMonitor's angle wrap


class FeedbackDelayMonitor:
    """Detects a delayed body-rate sensor from the agent's own observation: the kinematic
    consistency of the measured Euler angles and the measured body rates ``w`` (rad, rad/s).

    The mismatch ``m`` integrates ``x_k - x_{k-1} - dt T w`` (Euler angles, trapezoid) with a
    leak ``leak_rad_s``; taken to body axes (``T^-1 m``), a rate delayed by ``tau`` gives
    ``~ integral of w over the last tau ~ tau w`` on its own axis and nothing on the others;
    with healthy sensors it stays at the integration error (estimates below 0.015 s on the
    paper's maneuvers, sensor noise included). Both are high-passed (``highpass_s``; a
    constant rate bias gives a constant mismatch) and each axis's delay is their regression over
    a sliding window (``window_s``), ``tau = <d w> / <w^2>``, read only while that rate moves by
    more than ``min_rate_rad_s`` RMS. A delay above ``delay_threshold_s`` for ``confirm_s``
    flags its axis; flags latch for the episode and :attr:`delays_s` keeps each flagged axis's
    largest estimate since."""

    def __init__(
        self, dt_s: float, leak_rad_s: float = 2.0, highpass_s: float = 1.0,
        window_s: float = 1.0, min_rate_rad_s: float = math.radians(3.0),
        delay_threshold_s: float = 0.05, confirm_s: float = 0.2,
    ):  # fmt: skip
        if not (dt_s > 0.0 and highpass_s > 0.0 and window_s > 0.0):
            raise ValueError("dt_s, highpass_s and window_s must be > 0")
        self.dt_s = dt_s
        self._h, self._leak = 0.5 * dt_s, 1.0 - leak_rad_s * dt_s
        self._a_hp, self._a_w = min(dt_s / highpass_s, 1.0), min(dt_s / window_s, 1.0)
        self._min_sxx = min_rate_rad_s**2
        self.delay_threshold_s, self._confirm = delay_threshold_s, max(1, round(confirm_s / dt_s))
        self.reset()

    def reset(self) -> None:
        """Forget the history and the flags (start of an episode)."""
        self._state: tuple[float, ...] = (0.0,) * 24
        """The last step's Euler angles and rates (6), the mismatch (3), its and the rates'
        high-pass means (3 + 3), the running sums <d w> and <w^2> (3 + 3) and the delay
        estimates (3)."""
        self._count, self._steps = (0, 0, 0), 0
        self.flagged: tuple[bool, bool, bool] = (False, False, False)
        """Per body rate (p, q, r): flagged as delayed."""
        self.delays_s = [0.0, 0.0, 0.0]
        """Per body rate, the largest delay estimate (s) since its flag (0 before)."""
        self.detected_step: list[int | None] = [None, None, None]
        """The step (1 = the episode's first) at which each rate was flagged, or None."""

    def estimates_s(self) -> Vec3:
        """This step's delay estimate (s) per body rate (0 while it does not move)."""
        return self._state[21:]

    def update(self, x: Vec3, xdot: Vec3, w: Vec3, trig: tuple[float, ...]) -> bool:
        """One step with the measured Euler angles ``x`` (rad), ``xdot = T w`` (rad/s) of the
        measured body rates ``w`` (rad/s) and ``trig`` (``agents.cas.attitude_trig``, for
        ``T^-1``); returns whether any rate is flagged. Each stage is written out per axis on
        floats (running sums in one tuple, no loops or lists: it runs every control step)."""
        self._steps += 1
        x0, x1, x2 = x
        xd0, xd1, xd2 = xdot
        w0, w1, w2 = w
        (px0, px1, px2, pd0, pd1, pd2, m0, m1, m2, db0, db1, db2, wb0, wb1, wb2,
         s0, s1, s2, v0, v1, v2, e0, e1, e2) = self._state  # fmt: skip
        if self._steps == 1:  # the first step: the history and the rates' means start here
            self._state = (x0, x1, x2, xd0, xd1, xd2, m0, m1, m2, db0, db1, db2, w0, w1, w2,
                           s0, s1, s2, v0, v1, v2, e0, e1, e2)  # fmt: skip
            return False
        # the mismatch m (Euler angles, trapezoid, leaky), angle steps wrapped to +-pi (the
        # wrap's % is the identity inside [0, 2 pi), so it runs only outside)
        t0, t1, t2 = x0 - px0 + _PI, x1 - px1 + _PI, x2 - px2 + _PI
        if not (0.0 <= t0 < _TWO_PI and 0.0 <= t1 < _TWO_PI and 0.0 <= t2 < _TWO_PI):
            t0, t1, t2 = t0 % _TWO_PI, t1 % _TWO_PI, t2 % _TWO_PI
        h, leak = self._h, self._leak
        m0 = leak * m0 + (t0 - _PI) - h * (xd0 + pd0)
        m1 = leak * m1 + (t1 - _PI) - h * (xd1 + pd1)
        m2 = leak * m2 + (t2 - _PI) - h * (xd2 + pd2)
        d0, d1, d2 = body_accel_values(m0, m1, m2, trig)  # T^-1 m, body axes
        # high-pass both (means over highpass_s), then the running sums of d w and w^2
        a_hp, a_w = self._a_hp, self._a_w
        db0, db1, db2 = db0 + (d0 - db0) * a_hp, db1 + (d1 - db1) * a_hp, db2 + (d2 - db2) * a_hp
        wb0, wb1, wb2 = wb0 + (w0 - wb0) * a_hp, wb1 + (w1 - wb1) * a_hp, wb2 + (w2 - wb2) * a_hp
        dh0, dh1, dh2 = d0 - db0, d1 - db1, d2 - db2
        wh0, wh1, wh2 = w0 - wb0, w1 - wb1, w2 - wb2
        s0, s1, s2 = (s0 + (dh0 * wh0 - s0) * a_w, s1 + (dh1 * wh1 - s1) * a_w,
                      s2 + (dh2 * wh2 - s2) * a_w)  # fmt: skip
        v0, v1, v2 = (v0 + (wh0 * wh0 - v0) * a_w, v1 + (wh1 * wh1 - v1) * a_w,
                      v2 + (wh2 * wh2 - v2) * a_w)  # fmt: skip
        # the regression tau = <d w> / <w^2> where the rate moves
        lo = self._min_sxx
        e0 = s0 / v0 if v0 > lo else 0.0
        e1 = s1 / v1 if v1 > lo else 0.0
        e2 = s2 / v2 if v2 > lo else 0.0
        self._state = (x0, x1, x2, xd0, xd1, xd2, m0, m1, m2, db0, db1, db2, wb0, wb1, wb2,
                       s0, s1, s2, v0, v1, v2, e0, e1, e2)  # fmt: skip
        thr = self.delay_threshold_s
        if e0 > thr or e1 > thr or e2 > thr or self.flagged != (False, False, False):
            return self._confirm_flags()
        self._count = (0, 0, 0)
        return False

    def _confirm_flags(self) -> bool:
        """The flags' stage when an estimate is above the threshold or a rate is flagged:
        count, flag after ``confirm_s``, keep each flagged rate's largest estimate."""
        flags, count, delays = list(self.flagged), list(self._count), self.delays_s
        for i, est in enumerate(self._state[21:]):
            if flags[i]:
                delays[i] = max(delays[i], est)
            elif est > self.delay_threshold_s:
                count[i] += 1
                if count[i] >= self._confirm:
                    flags[i], delays[i], self.detected_step[i] = True, est, self._steps
            else:
                count[i] = 0
        self.flagged, self._count = (flags[0], flags[1], flags[2]), (count[0], count[1], count[2])
        return flags[0] or flags[1] or flags[2]
