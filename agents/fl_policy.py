"""The feedback-linearizing CAS as a policy: ``nn1+nn2`` (the paper), ``nn1`` and ``ndi``.

One step (Fig. 4): the CAS (:mod:`agents.cas`) turns the pilot's commands into attitude
commands; the PD law of Eqs. 7-8 gives the pseudo-control ``v = x_c'' + k_p e + k_d e'``
(Euler-angle accelerations, rad/s^2); NN2 (:mod:`agents.nn2`) supplies ``u_ad`` from the fixed
point of Eq. 16, ``u = v - u_ad``; ``u`` becomes body angular accelerations and, through the
model's Euler equations, the moment coefficients required about the CG; the inverse (NN1,
:mod:`agents.nn1`, or the exact model inverse, :mod:`agents.ndi`) returns the deflections;
NN2's weights then integrate Eq. 31 with ``e = x_c - x``.

Extension points (public, for the lineage agents): the adaptive element is any object with
the :class:`AdaptiveElement` interface, given as ``adaptive=`` in place of NN2 (``agents.l1``);
:meth:`FeedbackLinearizingPolicy.after_step` runs after every step (``agents.nn2_cl``'s
concurrent learning); :meth:`FeedbackLinearizingPolicy.invert` may be overridden
(``agents.indi``).

Diagnostics of the last step are in ``policy.diagnostics`` (a dict): pseudo-controls ``v``
and ``u``, ``u_ad`` per channel, NN2 weight norms, the applied deflections, NN1's deflections
and the exact inversion of the same desired dynamics ``v`` (the reference of the paper's
Figs. 8-9: with perfect inversion the applied deflections equal it).
"""

from __future__ import annotations

import copy
import math
from collections import deque
from dataclasses import dataclass, field, replace
from typing import Any, Literal, Protocol

import numpy as np

from agents.allocation import (
    RUDDER_LAG_RAD_S,
    STAB_LAG_RAD_S,
    FeedbackDelayMonitor,
    SurfaceMonitor,
    allocate,
)
from agents.basis import GaussianBank
from agents.cas import (
    FSR_LIMITS_G,
    CASConfig,
    CommandAugmentation,
    Rows,
    Trig,
    attitude_trig,
    body_accel_values,
    euler_rate_dot_w,
    euler_rate_rows,
    mat3_vec,
)
from agents.ndi import control_linearization, exact_deflections
from agents.nn1 import ALPHA_ORIGIN_DEG, NN1
from agents.nn2 import MACH_ORIGIN, NN2, NN2Config, u_polynomial_coeffs
from agents.policy import StatefulPolicy
from nnfc_gym.actions import ACTION_CENTER_DEG, ACTION_HALF_RANGE_DEG, ACTION_SURFACES
from nnfc_gym.env import OBS_FIELDS
from nnfc_gym.plant import SURFACE_LIMITS_DEG, SURFACE_RATE_LIMITS_DEG_S, F18Model, flight_condition
from nnfc_gym.plant.atmosphere import sound_speed_fps
from nnfc_gym.units import RAD_PER_DEG

Vec3 = tuple[float, float, float]
# The per-step path: observation indices and the travel as floats.
_IDX = {name: i for i, name in enumerate(OBS_FIELDS)}
_OBS_SHAPE = (len(OBS_FIELDS),)
_PCMD, _NZCMD, _NZ = _IDX["p_cmd_deg_s"], _IDX["nz_cmd_g"], _IDX["nz_g"]
_P, _Q, _R = _IDX["p_deg_s"], _IDX["q_deg_s"], _IDX["r_deg_s"]
_ALPHA, _BETA = _IDX["alpha_deg"], _IDX["beta_deg"]
_PHI, _THETA = _IDX["phi_deg"], _IDX["theta_deg"]
_SINPSI, _COSPSI = _IDX["sin_psi"], _IDX["cos_psi"]
_MACH, _ALT, _QBAR = _IDX["mach"], _IDX["altitude_ft"], _IDX["qbar_psf"]
_LS, _RS, _RUD = _IDX["left_stab_deg"], _IDX["right_stab_deg"], _IDX["rudder_deg"]
_TRAVEL_T = tuple(tuple(float(v) for v in SURFACE_LIMITS_DEG[s]) for s in ACTION_SURFACES)
_TWO_PI = 2.0 * math.pi


def pd_law(
    x: Vec3, x_c: Vec3, xdot_c: Vec3, xddot_c: Vec3, xdot: Vec3,
    gains: tuple[Vec3, Vec3],
) -> tuple[Vec3, Vec3, Vec3]:  # fmt: skip
    """The PD law of Eqs. 7-8: ``(e, e', v)`` with ``e = x_c - x`` wrapped to [-pi, pi) (rad),
    ``e' = x_c' - x'`` (rad/s) and ``v = x_c'' + kp e + kd e'`` (rad/s^2) for the Euler angles
    ``x``, their rates ``x'`` and the commands; ``gains = (kp, kd)`` per channel."""
    pi = math.pi
    e = (
        (x_c[0] - x[0] + pi) % _TWO_PI - pi,
        (x_c[1] - x[1] + pi) % _TWO_PI - pi,
        (x_c[2] - x[2] + pi) % _TWO_PI - pi,
    )
    e_dot = (xdot_c[0] - xdot[0], xdot_c[1] - xdot[1], xdot_c[2] - xdot[2])
    (kp0, kp1, kp2), (kd0, kd1, kd2) = gains
    v = (
        xddot_c[0] + kp0 * e[0] + kd0 * e_dot[0],
        xddot_c[1] + kp1 * e[1] + kd1 * e_dot[1],
        xddot_c[2] + kp2 * e[2] + kd2 * e_dot[2],
    )
    return e, e_dot, v


def euler_bias(p: float, q: float, r: float, j: Rows, thrust_moment: Vec3) -> Vec3:
    """``w x (J w) - M_thrust`` (lbf ft) of Euler's equations about the CG for body rates
    ``w = (p, q, r)`` (rad/s), the inertia ``J`` row by row (slug ft^2) and the thrust moment."""
    jw0, jw1, jw2 = mat3_vec(j, p, q, r)
    return (
        q * jw2 - r * jw1 - thrust_moment[0],
        r * jw0 - p * jw2 - thrust_moment[1],
        p * jw1 - q * jw0 - thrust_moment[2],
    )


def required_coefficients(
    xddot: Vec3, tdot_w: Vec3, trig: Trig, j: Rows, bias: Vec3, qs: Vec3
) -> Vec3:
    """Moment coefficients the surfaces must produce about the CG for Euler-angle accelerations
    ``xddot`` (rad/s^2): body accelerations ``w' = T^-1 (x'' - T' w)``
    (:func:`agents.cas.body_accel_values`), then Euler's equations ``(J w' + bias) / qs`` with
    ``J`` row by row (slug ft^2), ``bias`` from :func:`euler_bias` (lbf ft) and
    ``qs = qbar S (b, c, b)`` (lbf ft). The same physics as
    ``F18Model.required_moment_coefficients``, on floats for one state (the per-step path)."""
    w0, w1, w2 = body_accel_values(
        xddot[0] - tdot_w[0], xddot[1] - tdot_w[1], xddot[2] - tdot_w[2], trig
    )
    m0, m1, m2 = mat3_vec(j, w0, w1, w2)
    return (m0 + bias[0]) / qs[0], (m1 + bias[1]) / qs[1], (m2 + bias[2]) / qs[2]


def clip_to_travel(d: Vec3) -> Vec3:
    """Deflections (deg; left stab, right stab, rudder) clipped to the surfaces' travel (finite
    inputs)."""
    (lo0, hi0), (lo1, hi1), (lo2, hi2) = _TRAVEL_T
    d0, d1, d2 = d
    return (
        lo0 if d0 < lo0 else (hi0 if d0 > hi0 else d0),
        lo1 if d1 < lo1 else (hi1 if d1 > hi1 else d1),
        lo2 if d2 < lo2 else (hi2 if d2 > hi2 else d2),
    )


def nn2_margins(nn2: NN2, base: np.ndarray, band: float = 0.0) -> list[float]:
    """The margins of Eq. 16's fixed point per channel, ``1 + d(w^T beta)/du`` with NN2's
    current weights and the shared ``base`` (``NN2.base`` at the flight condition): 1 where
    ``u_ad`` does not depend on ``u``; at 0 the fixed point folds and ``u_ad`` jumps
    (:class:`agents.nn2.FixedPointResult`'s ``margin``). Each is the smallest over ``u`` within
    ``band`` times ``u_scale`` (rad/s^2) of NN2's last ``u`` (0: at it): the slope's value at
    the band's ends and where it turns inside it."""
    c = u_polynomial_coeffs(nn2.weights, base, nn2.config.u_max_power).tolist()
    k = (1.0 / nn2.config.u_scale_array).tolist()
    out = []
    for ci, ki, ui in zip(c, k, nn2.u.tolist(), strict=True):
        slope = [n * ci[n] for n in range(1, len(ci))]  # dp/dz, z = u / u_scale, from z^0
        z0 = ui * ki
        zs = [z0] if band <= 0.0 else [z0 - band, z0 + band, *_turns(slope, z0, band)]
        worst = math.inf
        for z in zs:
            dp = 0.0
            for a in reversed(slope):  # Horner
                dp = dp * z + a
            worst = min(worst, 1.0 + dp * ki)
        out.append(worst)
    return out


def _turns(slope: list[float], z0: float, band: float) -> list[float]:
    """Where the polynomial ``slope`` (coefficients from z^0) turns within ``band`` of ``z0``."""
    if len(slope) < 3:
        return []
    if len(slope) == 3:  # the paper's cubic in u: a quadratic slope
        return [] if slope[2] == 0.0 or abs(-slope[1] / (2.0 * slope[2]) - z0) >= band else [
            -slope[1] / (2.0 * slope[2])
        ]  # fmt: skip
    roots = np.polynomial.Polynomial(slope).deriv().roots()
    return [float(r.real) for r in roots if abs(r.imag) < 1e-12 and abs(r.real - z0) < band]


def surfaces_to_action(d: Vec3) -> np.ndarray:
    """The env action (float32) for surface commands ``d`` (deg): ``nnfc_gym.actions``'
    map on floats (``surfaces_deg_to_action`` of one command, without numpy's per-call cost)."""
    (c0, c1, c2), (h0, h1, h2) = ACTION_CENTER_DEG, ACTION_HALF_RANGE_DEG
    return np.array(((d[0] - c0) / h0, (d[1] - c1) / h1, (d[2] - c2) / h2), dtype=np.float32)


class ControlDerivativeTable:
    """Moment-coefficient derivatives about the CG per degree of (left stab, right stab,
    rudder), tabulated over alpha -14..40 deg and Mach 0.1..1.6 from the model (zero rates
    and sideslip) and interpolated per step; a cheap stand-in for the exact linearization
    where only the hedge needs it."""

    def __init__(self, model: F18Model):
        self.alpha = np.arange(-14.0, 40.5, 2.0)
        self.mach = np.arange(0.1, 1.61, 0.05)
        a, mm = np.meshgrid(self.alpha, self.mach, indexing="ij")
        vt, qbar = flight_condition(mm, 10000.0)
        unit = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
        r = model.aero(
            alpha_deg=a[..., None], beta_deg=0.0, mach=mm[..., None], p_rad_s=0.0, q_rad_s=0.0,
            r_rad_s=0.0, left_stab_deg=unit[:, 0], right_stab_deg=unit[:, 1],
            rudder_deg=unit[:, 2], qbar_psf=qbar[..., None], vt_fps=vt[..., None],
        )  # fmt: skip
        c = r.coeff_moment_cg  # (na, nm, 4, 3)
        self.table = np.swapaxes(c[:, :, 1:, :] - c[:, :, :1, :], -1, -2)  # (na, nm, 3, 3)
        # the per-step path: each cell's 3x3 row by row, and the two axes' start, step, length
        cells = self.table.reshape(*c.shape[:2], 9).tolist()
        self._cells = [[tuple(b) for b in row] for row in cells]
        al, ma = self.alpha.tolist(), self.mach.tolist()
        self._axes = (al[0], al[1] - al[0], len(al), ma[0], ma[1] - ma[0], len(ma))

    def b(self, alpha_deg: float, mach: float) -> np.ndarray:
        """(3, 3) derivatives at one condition (per deg; bilinear, clamped): :meth:`b_values`
        as an array."""
        return np.array(self.b_values(alpha_deg, mach)).reshape(3, 3)

    def b_values(self, alpha_deg: float, mach: float) -> tuple[float, ...]:
        """The derivatives at ``alpha_deg`` (deg) and ``mach`` row by row (9 floats, per deg;
        bilinear in the table, clamped to its edges)."""
        a0, da, na, m0, dm, nm = self._axes
        fa = min(max((alpha_deg - a0) / da, 0.0), na - 1.000001)
        fm = min(max((mach - m0) / dm, 0.0), nm - 1.000001)
        i, j = int(fa), int(fm)
        u, v = fa - i, fm - j
        u1, v1 = 1 - u, 1 - v
        r0, r1 = self._cells[i], self._cells[i + 1]
        return tuple(
            u1 * (v1 * a + v * b) + u * (v1 * c + v * d)
            for a, b, c, d in zip(r0[j], r0[j + 1], r1[j], r1[j + 1], strict=True)
        )


class AdaptiveElement(Protocol):
    """What the policy calls on its adaptive element (NN2, :class:`agents.nn2.NN2`, or one given
    as ``adaptive=``, e.g. :class:`agents.l1.L1Augmentation`), once per control step, in order:

    - ``output_values(mach, alpha_rad, altitude_ft, v0, v1, v2) -> (u_ad, converged)``: the
      augmentation ``u_ad`` (rad/s^2, phi/theta/psi) for the pseudo-control ``v`` (rad/s^2)
      at the flight condition (Mach, rad, ft), and per-channel convergence flags (or None);
      the policy applies ``u = v - u_ad`` (Eq. 7);
    - ``update_values(dt_s, e, e_dot, kp, kd)``: the element's own step (s) with this step's
      attitude error ``e = x_c - x`` (rad) and rate error ``e_dot`` (rad/s) as 3-tuples and
      the PD gains ``kp`` (1/s^2), ``kd`` (1/s) (read-only arrays);
    - ``reset()`` at the start of an episode; ``weight_norms``: an array (3,) or None (for
      ``diagnostics``)."""

    weight_norms: Any

    def output_values(
        self, mach: float, alpha_rad: float, altitude_ft: float, v0: float, v1: float, v2: float
    ) -> tuple[Vec3, tuple[bool, bool, bool] | None]: ...

    def update_values(
        self, dt_s: float, e: Vec3, e_dot: Vec3, kp: np.ndarray, kd: np.ndarray
    ) -> None: ...

    def reset(self) -> None: ...


@dataclass(frozen=True)
class FLConfig:
    """Which inverse, whether NN2 adapts, and the CAS and NN2 settings."""

    inverse: Literal["nn1", "exact"] = "nn1"
    adapt: bool = True
    """NN2 is the adaptive element (False: none, or the one given as ``adaptive=``)."""
    cas: CASConfig = field(default_factory=CASConfig)
    nn2: NN2Config = field(default_factory=NN2Config)
    exact_alongside: bool = True
    """Also compute the exact inversion of ``v`` each step (diagnostics, Figs. 8-9)."""
    hedging: bool = True
    """Pseudo-control hedging (beyond the paper; Johnson & Calise 2000): the part of the
    pseudo-control the rate- and position-limited actuators cannot deliver in a step is taken
    out of the attitude reference (:meth:`agents.cas.CommandAugmentation.hedge`)."""
    rate_outlier_deg_s: float | None = 10.0
    """Outlier rejection on the sensed body rates (beyond the paper): a sample whose p, q or
    r lies further than this (deg/s) plus ``rate_outlier_accel_deg_s2`` times the time since
    the last accepted sample from that sample's is replaced by it (:meth:`screen_rates`). An
    airframe cannot change its rate by tens of deg/s in one 5.8 ms step, so a one-sample spike
    (or a few) reaches neither the PD law nor NN2's weights, while a real change is within
    the window. None: off."""
    rate_outlier_accel_deg_s2: float = 1000.0
    """The angular acceleration (deg/s^2, about 17 rad/s^2: above this aircraft's) that the
    outlier window grows by per second since the last accepted sample."""
    pitch_priority: bool = True
    """Control allocation with pitch before roll (beyond the paper;
    :func:`agents.allocation.allocate`): when the inverse asks the stabilators for more than
    their travel, the symmetric (pitch) part is kept and the differential (roll) part gets
    what is left; False clips each surface on its own (the paper)."""
    failed_roll_weight: float = 0.3
    """With a stabilator flagged failed, the weight of roll against pitch (0..1) in the
    healthy one's command (:func:`agents.allocation.allocate`): pure pitch priority (0) lets
    the roll the failed surface makes run away (stuck stabilators on failure-campaign samples
    rolled past 100 deg/s into over-g); 0.3 held them (measured on samples 17, 25, 75). Used
    only with ``failed_stab_degraded`` False (the degraded mode gives roll weight 0)."""
    failed_stab_degraded: bool = True
    """Degraded mode once the surface monitor flags exactly one stabilator (beyond the paper):
    the healthy stabilator gets roll weight 0 (all of it goes to pitch), the rudder answers yaw
    only (``yaw_balance``, within ``failed_stab_rudder_deg``), the roll reference follows the
    aircraft (``failed_stab_release_roll``) and the CAS's g limits become
    ``failed_stab_nz_limits_g``, for the rest of the episode. The aircraft then
    rolls at whatever rate the failed surface imposes; what it must not do is spend the rudder
    against that roll: the yaw rate it builds (29-54 deg/s measured) couples inertially into
    pitch, ``(Izz - Ixx) / Iyy p r``, up to 80 deg/s^2 nose-up at p = 150-230 deg/s, past
    10 g; and roll weight 0.3 let the roll demand pull the healthy stabilator nose-down
    (-4 g). Measured on failure-campaign seed 0, the 29 stabilator hard-overs of samples
    0-149, nn1+nn2: 2 completed (28 over-g) without the mode, 28 completed (9 over-g,
    7.6-9.2 g, all on high-g and wind-up turns) with it; the 14 stuck stabilators: 8 (5 over-g)
    and 11 (none). Nominal flights never enter it (the monitor does not fire on healthy
    actuators), so they are unchanged bit for bit."""
    failed_stab_rudder_deg: float | None = None
    """The degraded mode's rudder limit (deg from neutral; None: the rudder's travel). It was
    0.5 deg, to stop the inverse spending the rudder on a roll it cannot win (up to +27 deg);
    with ``yaw_balance`` the rudder answers the yawing moment only, and holding it at 0.5 deg
    left 2-4 deg of sideslip that the roll (150-180 deg/s) turned into angle of attack,
    ``alpha' = q - p beta``: 7-7.8 g against a 4-5.5 g reference on sample 9; with the
    travel the rudder holds beta near 0 at about 5.5 deg (max nz 5.97 g)."""
    failed_stab_nz_limits_g: tuple[float, float] = FSR_LIMITS_G
    """The degraded mode's g limits (g; the CAS's ``envelope.nz_g``, less its margin): the
    rolling-pull (abrupt full-stick roll) design limits :data:`FSR_LIMITS_G`, since the aircraft
    is rolling hard for the rest of the flight and the coupling ``(Izz - Ixx) / Iyy p r``
    adds an uncommanded pitch acceleration the single stabilator is slow to oppose. Its
    measured effect is small (hard-overs: 9 over-g with it, 10 without); the remaining
    over-gs are uncommanded (nz 7.8 g against a 4 g reference, sample 9), and a tighter
    rolling-pull ceiling, a faster nz loop, less p tan(alpha) yaw coordination or a
    roll-sideslip term in the pitch command each made them worse on samples 9 and 47."""
    failed_stab_release_roll: bool = True
    """In the degraded mode, give up the roll attitude reference
    (:meth:`agents.cas.CommandAugmentation.release_roll`): the roll channel follows the
    measured bank angle and rate, so its error, the hedge's roll offset and NN2's roll
    adaptation stay at zero. Without it the hedge's roll offset reached -880 deg and NN2's
    roll output 680 rad/s^2 at each bank-angle wrap (sample 9); the roll demand this fed the
    inverse also reached pitch and yaw through the cross terms. failure-campaign seed 0, the
    43 stabilator hard-overs and stuck stabilators of samples 0-149, nn1+nn2 with
    ``yaw_balance``: 6 over-g without it (8.2-9.2 g, all high-g turns), none with it."""
    yaw_balance: bool = True
    """Sideslip before roll in the allocation (beyond the paper;
    :func:`agents.allocation.yaw_balance`): when the allocation moves a stabilator away from
    the inverse's deflection (travel, pitch priority, a flagged surface), the rudder is re-solved
    with the control derivatives (:class:`ControlDerivativeTable`) for the yawing moment the
    inverse asked for, instead of the inverse's rudder, which was solved with the roll the
    stabilators no longer give. Commands inside travel are unchanged bit for bit."""
    delay_monitor: bool = True
    """Delayed-feedback protection (beyond the paper): the delay monitor
    (:class:`agents.allocation.FeedbackDelayMonitor`) checks the measured attitude against
    the integral of the measured body rates; once it flags a rate as delayed by ``tau``
    (latched for the episode), the agent flies a Smith predictor on it: the measurement plus
    the body accelerations its inverse asked for over the last ``tau``
    (:meth:`FeedbackLinearizingPolicy.delay_compensated`). A 0.12-0.2 s delay on q costs the
    8.8 rad/s attitude loops 60-100 deg of phase: a +-20 deg/s pitch limit cycle and 9.2 g
    (failure-campaign sample 18), 10 g (samples 4, 26, 28). Detection, seed 0: 0.8-2.3 s
    after the onset (estimates 0.09-0.19 s for true 0.12-0.20 s). Lowering the attitude
    loops' bandwidth to 0.5 rad of phase over the estimate instead made samples 18 and 42 end
    at 10 g: the delayed rate also feeds the inverse's damping and gyroscopic terms and the nz
    loop's assumed lag. Healthy sensors never flag (estimates at most 0.015 s on the paper's
    maneuvers, sensor noise included), so nominal flights are unchanged bit for bit."""
    nn2_margin_min: float | None = 0.2
    """Guard on Eq. 16 (beyond the paper): NN2's output is the fixed point
    ``u_ad = w^T beta(v - u_ad)``, unique and well conditioned while its margin
    ``1 + d(w^T beta)/du`` (:func:`nn2_margins`; 1 for weights that do not depend on ``u``)
    stays above 0, the paper's Assumption 1. Below ``nn2_margin_min`` a channel's Eq. 31 step
    is taken only if it does not lower that margin (:meth:`FeedbackLinearizingPolicy.adapt`).
    Under a persistent error the weights can drift toward the fold: on failure-campaign
    samples 158 and 233 (seed 0; a stabilator at 1.8 % and 10 % effectiveness, which no
    monitor sees) the yaw channel's margin fell at 0.04-0.1 per second to 0, where ``u_ad``
    jumped by 20-45 rad/s^2 in one step to the other branch of the fixed point and the
    surfaces banged between their limits (8.2 g; 10 g). None: no guard. The paper's
    maneuvers keep the margins above 0.7, so nominal flights are unchanged bit for bit."""
    nn2_margin_band: float = 1.0
    """The guard's margin is the smallest over ``u`` within this many ``u_scale`` of NN2's
    last ``u`` (:func:`nn2_margins`): the operating point moves along the learned cubic, and
    on sample 233 it moved into a fold in 0.6 s without the weights' help (margin 0.89 to
    0.16 at the point)."""
    nn2_margin_clear: float = 0.3
    nn2_margin_check_steps: int = 10
    """While every margin is more than ``nn2_margin_clear`` above ``nn2_margin_min`` the guard
    checks them every ``nn2_margin_check_steps`` control steps only (58 ms at 5.8 ms; the
    fastest fall measured, on sample 233, is 0.07 in that time), else every step."""
    surface_monitor: bool = True
    """Detect a surface that does not follow its command (stuck, hard-over) from the measured
    positions (:class:`agents.allocation.SurfaceMonitor`) and allocate around it (with
    ``pitch_priority``). The agent is never told of a failure."""


class FeedbackLinearizingPolicy(StatefulPolicy):
    """Kim & Calise's CAS on the env's observation; Stable-Baselines3-style ``predict``.

    Stateful: it keeps the CAS integrators and NN2's weights across calls and resets them at
    ``reset()`` or when ``episode_start`` is true; a batch of observations keeps one state
    per row (:class:`agents.policy.StatefulPolicy`). ``dt_s`` of the CAS must equal the env's
    control step (scenario ``dt_s`` x ``frame_skip``): :meth:`bind` takes it from the env.

    One step (:meth:`_step_values`) is a sequence of named stages: the CAS
    (:meth:`agents.cas.CommandAugmentation.advance`), the PD law (:func:`pd_law`), NN2
    (:meth:`adaptive_term`), the required coefficients (:func:`euler_bias`,
    :func:`required_coefficients`), the inverse (:meth:`invert`), the allocation with pitch
    before roll around detected surface failures (:meth:`allocate`), the hedge
    (:meth:`hedge`), the adaptive element's update, and :meth:`after_step`.

    ``adaptive``: an adaptive element (:class:`AdaptiveElement`) in place of NN2, with
    ``config.adapt`` False; then :attr:`adaptive` is it and :attr:`nn2` is None. A batch
    member or a fresh copy gets a deep copy of it (reset)."""

    def __init__(self, name: str, config: FLConfig | None = None, *, model: F18Model | None = None,
                 nn1: NN1 | None = None, adaptive: AdaptiveElement | None = None):  # fmt: skip
        self.name = name
        self.config = config or FLConfig()
        self.model = model or F18Model()
        self.nn1 = (
            nn1 if nn1 is not None else (NN1.load() if self.config.inverse == "nn1" else None)
        )
        if adaptive is not None and self.config.adapt:
            raise ValueError(f"{name}: an adaptive element given replaces NN2 (adapt=False)")
        self.nn2 = NN2(self.config.nn2) if self.config.adapt else None
        """NN2 when it is the adaptive element, else None."""
        self.adaptive: AdaptiveElement | None = self.nn2 if adaptive is None else adaptive
        """The adaptive element supplying ``u_ad`` (NN2, the one given, or None)."""
        m = self.model
        self._j_t = tuple(m.inertia_slug_ft2.ravel().tolist())  # row by row (slug ft^2)
        self._j_inv_t = tuple(np.linalg.inv(m.inertia_slug_ft2).ravel().tolist())
        self.controls = ControlDerivativeTable(m)
        # Thrust along body x split on the nozzles: moment = T * (0, mean z, -mean y) (lbf ft).
        arm = m.nozzles_from_cg_ft.mean(axis=0)
        self._thrust_arm = tuple(np.array([0.0, arm[2], -arm[1]]).tolist())
        self._ref = tuple((np.array([m.span_ft, m.chord_ft, m.span_ft]) * m.wing_area_ft2).tolist())
        self._thrust_fn = m.thrust_function(self.config.cas.throttle)
        self._bank = self._shared_bank()
        self._configure_step()
        self.reset()

    def _configure_step(self) -> None:
        """The CAS and everything that depends on the control step ``config.cas.dt_s``."""
        cfg = self.config
        self.cas = CommandAugmentation(cfg.cas, self.model)
        gains = cfg.cas.attitude_gains
        self.kp, self.kd = np.asarray(gains.kp, float), np.asarray(gains.kd, float)
        # read-only copies: NN2 caches its Eq. 24 P entries for the same read-only gain arrays
        self._kp_ro, self._kd_ro = self.kp.copy(), self.kd.copy()
        self._kp_ro.setflags(write=False)
        self._kd_ro.setflags(write=False)
        self._gains = (tuple(self.kp.tolist()), tuple(self.kd.tolist()))
        dt = self._dt = cfg.cas.dt_s
        self.delay_monitor = FeedbackDelayMonitor(dt) if cfg.delay_monitor else None
        lags = np.array([STAB_LAG_RAD_S, STAB_LAG_RAD_S, RUDDER_LAG_RAD_S])
        lag_dt = 1.0 - np.exp(-lags * dt)
        rate_dt = np.array([SURFACE_RATE_LIMITS_DEG_S[a] for a in ACTION_SURFACES]) * dt
        self._lag_rate = (tuple(lag_dt.tolist()), tuple(rate_dt.tolist()))
        self.monitor = (
            SurfaceMonitor(tuple(lags.tolist()), tuple((rate_dt / dt).tolist()), dt)
            if cfg.surface_monitor
            else None
        )
        self._outlier = (
            None
            if cfg.rate_outlier_deg_s is None
            else (cfg.rate_outlier_deg_s, cfg.rate_outlier_accel_deg_s2 * dt)
        )

    @property
    def dt_s(self) -> float:
        """The control step (s) the CAS integrates with."""
        return self.config.cas.dt_s

    def _set_dt(self, dt_s: float) -> None:
        self.config = replace(self.config, cas=replace(self.config.cas, dt_s=dt_s))
        self._configure_step()
        self.reset()

    def _fresh_copy(self) -> FeedbackLinearizingPolicy:
        return FeedbackLinearizingPolicy(self.name, self.config, model=self.model, nn1=self.nn1,
                                         adaptive=self._given_adaptive_copy())  # fmt: skip

    def _given_adaptive_copy(self) -> AdaptiveElement | None:
        """A deep copy of an adaptive element given as ``adaptive=`` (None for NN2 or none)."""
        a = self.adaptive
        return None if a is None or a is self.nn2 else copy.deepcopy(a)

    def _shared_bank(self) -> GaussianBank | None:
        nn1, nn2 = self.nn1, self.nn2
        if nn2 is None or nn1 is None or self.config.inverse != "nn1":
            return None
        blocks = [nn2.mach_exponents(with_alpha=True), nn1.unit_exponents(mach_first=True)]
        bank = GaussianBank(blocks, (MACH_ORIGIN, ALPHA_ORIGIN_DEG))
        self._bank_views = (bank.views[0].reshape(-1, 1), bank.views[1])
        return bank

    def gaussian_bank(self) -> GaussianBank | None:
        """With NN2 and NN1 both in the loop, one :class:`agents.basis.GaussianBank` holds
        NN2's 21 Mach Gaussians (Eq. 30) and NN1's 49 units and constant unit (Eqs. 26-28), so
        each step evaluates them with one product and one ``exp``; None otherwise (built at
        construction, for the policy's ``nn1`` and ``nn2``)."""
        return self._bank

    def _control_derivatives(self, alpha_rad: float, mach: float) -> tuple[float, ...]:
        """Control derivatives for the hedge (3x3 row by row, per deg), refreshed when alpha or
        Mach have moved by more than 0.2 deg or 0.005 (they vary slowly; the lookup is a
        noticeable per-step cost)."""
        a, m = math.degrees(alpha_rad), mach
        ka, km = self._b_key
        if not (abs(a - ka) <= 0.2 and abs(m - km) <= 0.005):
            self._b = self.controls.b_values(a, m)
            self._b_key = (a, m)
        return self._b

    def _thrust_at(self, mach: float, altitude_ft: float) -> float:
        """Thrust (lbf) at the CAS's throttle, refreshed when Mach or altitude have moved by
        more than 0.002 or 20 ft (it varies slowly; the table lookup is the costly part)."""
        km, kh = self._thrust_key
        if not (abs(mach - km) <= 0.002 and abs(altitude_ft - kh) <= 20.0):
            self._thrust = self._thrust_fn(mach, altitude_ft)
            self._thrust_key = (mach, altitude_ft)
        return self._thrust

    def reset(self) -> None:
        self._b_key = (math.nan, math.nan)
        self._thrust_key = (math.nan, math.nan)
        self._thrust = 0.0
        self._accepted: tuple[float, float, float, int] | None = None
        self.cas.config = self.config.cas  # leave the degraded mode's g limits
        self._degraded = False
        self.cas.reset()
        if self.monitor is not None:
            self.monitor.reset()
        if self.delay_monitor is not None:
            self.delay_monitor.reset()
        self._margin_wait = 0
        self._accel_history: deque[Vec3] = deque(maxlen=max(1, round(0.5 / self._dt)))
        if self.adaptive is not None:
            self.adaptive.reset()
        self._last: tuple | None = None
        self._diagnostics: dict[str, Any] | None = None

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        """Action in [-1, 1]^3 for an observation or a batch (SB3 signature; see
        :meth:`StatefulPolicy.predict`). The common case (one finite float observation, no
        ``episode_start``, a policy bound to its env or given ``dt_s``) skips the array
        checks; everything else takes the general path."""
        if (
            episode_start is None
            and type(observation) is np.ndarray
            and observation.shape == _OBS_SHAPE
            and observation.dtype.kind == "f"
            and self.dt_source is not None
        ):
            o = observation.tolist()
            if math.isfinite(sum(o)):  # NaN and inf propagate; finite floats cannot overflow
                return self._step_values(o), state
        return super().predict(observation, state, episode_start, deterministic)

    def _step(self, obs: np.ndarray) -> np.ndarray:
        return self._step_values(obs.tolist())

    def _step_values(self, obs: list[float]) -> np.ndarray:
        """One control step (Fig. 4) on the observation as floats; returns the action."""
        o = obs if self._outlier is None else self.screen_rates(obs)
        k = RAD_PER_DEG
        alpha, phi, theta = o[_ALPHA] * k, o[_PHI] * k, o[_THETA] * k
        trig = attitude_trig(phi, theta)
        rows = euler_rate_rows(trig)
        p, q, r = o[_P] * k, o[_Q] * k, o[_R] * k
        psi = math.atan2(o[_SINPSI], o[_COSPSI])
        xdot = mat3_vec(rows, p, q, r)  # Euler rates x' = T w, then T' w
        mon = self.delay_monitor
        if mon is not None and mon.update((phi, theta, psi), xdot, (p, q, r), trig):
            o = self.delay_compensated(o)
            p, q, r = o[_P] * k, o[_Q] * k, o[_R] * k
            xdot = mat3_vec(rows, p, q, r)
        mach, alt, qbar = o[_MACH], o[_ALT], o[_QBAR]
        vt = mach * sound_speed_fps(alt)
        x, x_c, xdot_c, xddot_c = self.cas.advance(
            o[_PCMD] * k, o[_NZCMD], p, q, r, alpha, o[_BETA] * k, phi, theta,
            psi, o[_NZ], mach, qbar, vt, trig, rows,
        )  # fmt: skip
        if self._degraded and self.config.failed_stab_release_roll:
            self.cas.release_roll(x[0], xdot[0])  # the roll channel follows the aircraft
            x_c, xdot_c = (x[0], x_c[1], x_c[2]), (xdot[0], xdot_c[1], xdot_c[2])
            xddot_c = (0.0, xddot_c[1], xddot_c[2])
        tw = euler_rate_dot_w(trig, xdot[0], xdot[1], q, r)
        e, e_dot, v = pd_law(x, x_c, xdot_c, xddot_c, xdot, self._gains)
        bank = self._bank
        u_ad, converged = self.adaptive_term(mach, alpha, alt, v, bank)
        u = (v[0] - u_ad[0], v[1] - u_ad[1], v[2] - u_ad[2])
        if self.delay_monitor is not None:  # the body accelerations asked for (Smith predictor)
            a = body_accel_values(u[0] - tw[0], u[1] - tw[1], u[2] - tw[2], trig)
            self._accel_history.append(a)
        ref, arm, thrust = self._ref, self._thrust_arm, self._thrust_at(mach, alt)
        qs = (qbar * ref[0], qbar * ref[1], qbar * ref[2])
        bias = euler_bias(p, q, r, self._j_t, (arm[0] * thrust, arm[1] * thrust, arm[2] * thrust))
        c_req = required_coefficients(u, tw, trig, self._j_t, bias, qs)
        c_v = c_req  # the coefficients of v itself, for the exact inversion alongside
        adaptive = self.adaptive
        if adaptive is not None and (self.config.inverse == "exact" or self.config.exact_alongside):
            c_v = required_coefficients(v, tw, trig, self._j_t, bias, qs)
        d_des, nn1_d, exact, lin = self.invert(o, vt, c_req, c_v, bank)
        act = (o[_LS], o[_RS], o[_RUD])
        d = self.allocate(d_des, act, (alpha, mach))
        if self.config.hedging:
            b = tuple(lin[1].ravel().tolist()) if lin is not None else None
            self.hedge(d_des, d, act, b, alpha, mach, qs, rows)
        if adaptive is not None:
            self.adapt(e, e_dot, (mach, alpha, alt))
        self._last = (v, u, u_ad, converged, d, nn1_d, exact, e, self.cas.omega_c_values,
                      self.cas.nz_m)  # fmt: skip
        self._diagnostics = None
        action = surfaces_to_action(d)
        self.after_step(obs, action)
        return action

    def delay_compensated(self, o: list[float]) -> list[float]:
        """The observation to fly on once the delay monitor (``FLConfig.delay_monitor``, updated
        by the step on the measured attitude and body rates) flags a rate: a copy of ``o``
        (floats, deg, deg/s) in which each rate flagged as delayed by ``tau`` is a Smith
        predictor's, the measurement plus the body accelerations the inverse asked for over the
        last ``tau`` (the dynamics it imposes, Eqs. 7-8), so the loops do not close through the
        delay."""
        mon = self.delay_monitor
        o, hist, dt = list(o), list(self._accel_history), self._dt
        for i, j in enumerate((_P, _Q, _R)):
            if mon.flagged[i]:
                n = min(len(hist), round(mon.delays_s[i] / dt))
                o[j] += math.degrees(dt * sum(a[i] for a in hist[len(hist) - n :]))
        return o

    def adapt(self, e: Vec3, e_dot: Vec3, condition: tuple[float, float, float]) -> None:
        """The adaptive element's step (Eq. 31 for NN2) on this step's errors ``e`` (rad) and
        ``e_dot`` (rad/s), with NN2's fold guard (``FLConfig.nn2_margin_min``): a channel whose
        Eq. 16 margin at ``condition`` (Mach, alpha rad, altitude ft) is below the minimum keeps
        its weights unless the step raises its margin. While every margin is more than
        ``nn2_margin_clear`` above the minimum they are checked every
        ``nn2_margin_check_steps`` steps only (the check costs about half a policy step)."""
        cfg, nn2 = self.config, self.nn2
        self._margin_wait -= 1
        if nn2 is None or cfg.nn2_margin_min is None or self._margin_wait > 0:
            self.adaptive.update_values(self._dt, e, e_dot, self._kp_ro, self._kd_ro)
            return
        base, band, m_min = nn2.base(*condition), cfg.nn2_margin_band, cfg.nn2_margin_min
        before = nn2_margins(nn2, base, band)
        clear = min(before) > m_min + cfg.nn2_margin_clear
        self._margin_wait = cfg.nn2_margin_check_steps if clear else 1
        low = [i for i in range(3) if before[i] < m_min]
        saved = [nn2.weights[i].copy() for i in low]
        nn2.update_values(self._dt, e, e_dot, self._kp_ro, self._kd_ro)
        if low:
            after = nn2_margins(nn2, base, band)
            for i, w in zip(low, saved, strict=True):
                if after[i] < before[i]:
                    nn2.weights[i] = w

    def after_step(self, obs: list[float], action: np.ndarray) -> None:
        """Hook run at the end of every control step, after the adaptive element's update and
        before the action is returned: ``obs`` is the observation as given (floats in
        ``nnfc_gym.env.OBS_FIELDS`` order and units, before the rate screen), ``action`` the
        env action (float32, [-1, 1]^3) the step returns. Does nothing here; a subclass adds a
        stage (``agents.nn2_cl``'s concurrent learning)."""

    def screen_rates(self, o: list[float]) -> list[float]:
        """Outlier rejection on the sensed body rates (``FLConfig.rate_outlier_deg_s``): the
        observation ``o`` (floats, deg/s) as given, or, when p, q or r is further from the last
        accepted sample's than the outlier window allows, a copy with that sample's rates."""
        ref = self._accepted
        if ref is not None:
            p0, q0, r0, n = ref
            lim = self._outlier[0] + self._outlier[1] * (n + 1)
            if not (abs(o[_P] - p0) <= lim and abs(o[_Q] - q0) <= lim
                    and abs(o[_R] - r0) <= lim):  # fmt: skip
                self._accepted = (p0, q0, r0, n + 1)
                o = list(o)
                o[_P], o[_Q], o[_R] = p0, q0, r0
                return o
        self._accepted = (o[_P], o[_Q], o[_R], 0)
        return o

    def adaptive_term(
        self, mach: float, alpha_rad: float, altitude_ft: float, v: Vec3,
        bank: GaussianBank | None = None,
    ) -> tuple[Vec3, tuple[bool, bool, bool] | None]:  # fmt: skip
        """The adaptive element's ``u_ad`` (rad/s^2) for the pseudo-control ``v`` and whether
        it converged per channel (NN2: the fixed point of Eq. 16; ``(0, 0, 0), None`` without
        an element); with the shared ``bank`` (:meth:`gaussian_bank`, NN2 and NN1) both
        networks' Gaussians come from one pass, evaluated here."""
        element = self.adaptive
        if element is None:
            return (0.0, 0.0, 0.0), None
        if bank is None:
            return element.output_values(mach, alpha_rad, altitude_ft, *v)
        bank.evaluate(mach, math.degrees(alpha_rad))
        return self.nn2.output_from_gaussians(self._bank_views[0], alpha_rad, altitude_ft, *v)

    def invert(
        self, o: list[float], vt_fps: float, c_req: Vec3, c_v: Vec3,
        bank: GaussianBank | None = None,
    ) -> tuple[Vec3, Vec3 | None, np.ndarray | None, tuple | None]:  # fmt: skip
        """The inverse: deflections (deg) producing the required coefficients ``c_req`` at
        the observed state ``o`` (the observation as floats; true airspeed ``vt_fps``) by NN1
        or the exact model inverse, NN1's deflections, the
        exact inversion of ``c_v`` (the coefficients of ``v`` itself; diagnostics, Figs. 8-9)
        and the control linearization ``(C0, B)`` when it was computed (else None). With the
        shared ``bank``, NN1's units are those :meth:`adaptive_term` evaluated this step."""
        cfg = self.config
        k = RAD_PER_DEG
        alpha_deg, mach, alt = math.degrees(o[_ALPHA] * k), o[_MACH], o[_ALT]
        p, q, r = o[_P] * k, o[_Q] * k, o[_R] * k
        exact = lin = None
        if cfg.inverse == "exact" or cfg.exact_alongside:
            lin = control_linearization(
                self.model, alpha_deg=alpha_deg, beta_deg=math.degrees(o[_BETA] * k),
                mach=mach, p_rad_s=p, q_rad_s=q, r_rad_s=r, qbar_psf=o[_QBAR],
                vt_fps=vt_fps,
            )  # fmt: skip
            exact = exact_deflections(*lin, np.array(c_v))
        nn1_d = None
        if bank is not None:  # the units were evaluated with NN2's Gaussians this step
            d = nn1_d = self.nn1.deflections_from_units(self._bank_views[1], alt, p, q, r, *c_req)
        elif cfg.inverse == "nn1":
            d = nn1_d = self.nn1.deflections_values(alpha_deg, mach, alt, p, q, r, *c_req)
        elif self.adaptive is None:  # exact inverse of u = v: the exact inversion alongside is it
            d = tuple(exact.tolist())
        else:
            d = tuple(exact_deflections(*lin, np.array(c_req)).tolist())
        if not (math.isfinite(d[0]) and math.isfinite(d[1]) and math.isfinite(d[2])):
            raise FloatingPointError(
                f"{self.name}: non-finite deflections {np.array(d)} (inverse diverged at Mach "
                f"{mach:.3f}, alpha {alpha_deg:.1f} deg)"
            )
        return d, nn1_d, exact, lin

    def allocate(
        self, d_des: Vec3, act: Vec3, condition: tuple[float, float] | None = None
    ) -> Vec3:
        """The surface commands (deg) for the inverse's deflections ``d_des`` (deg) given the
        measured positions ``act`` (deg): the surface monitor's update, then the allocation with
        pitch before roll around the surfaces it flags (:func:`agents.allocation.allocate`), or
        the clip to travel (``pitch_priority`` False)."""
        mon = self.monitor
        failed = (False, False, False) if mon is None else mon.update(act)
        cfg = self.config
        if cfg.pitch_priority:
            w, rud, yaw = cfg.failed_roll_weight, None, None
            if cfg.failed_stab_degraded and failed[0] != failed[1]:
                w, rud = 0.0, cfg.failed_stab_rudder_deg
                self.enter_degraded_mode()
            if cfg.yaw_balance and condition is not None:
                yaw = self._control_derivatives(*condition)[6:9]
            d = allocate(d_des, act, failed, _TRAVEL_T, w, rud, yaw)
        else:
            d = clip_to_travel(d_des)
        if mon is not None:
            mon.commanded(d)
        return d

    def enter_degraded_mode(self) -> None:
        """The degraded mode's g limits (``FLConfig.failed_stab_nz_limits_g``, g) on the CAS
        from the next step on (the rest of the episode; :meth:`reset` restores them)."""
        self._degraded = True
        lim = self.config.failed_stab_nz_limits_g
        env = self.cas.config.envelope
        if env.nz_g != lim:
            self.cas.config = replace(self.cas.config, envelope=replace(env, nz_g=lim))

    def hedge(
        self, d_des: Vec3, d: Vec3, act: Vec3, b: tuple[float, ...] | None, alpha_rad: float,
        mach: float, qs: Vec3, rows: Rows,
    ) -> None:  # fmt: skip
        """Pseudo-control hedging: the deflections (deg) the surfaces will not reach this step
        (``d_des`` against the actuators at ``act`` moving toward the clipped ``d`` through
        their lag and rate limit), as the Euler-angle accelerations they would have given
        (moment ``qs B`` of the shortfall, ``J^-1``, ``T``), go to
        :meth:`agents.cas.CommandAugmentation.hedge_values`. ``b`` is the control derivatives
        (per deg, row by row) if known, else the table's at ``alpha_rad`` and ``mach``."""
        (g0, g1, g2), (s0, s1, s2) = self._lag_rate
        # this step's travel: the lag's, clipped to the rate limit
        st0, st1, st2 = (d[0] - act[0]) * g0, (d[1] - act[1]) * g1, (d[2] - act[2]) * g2
        st0 = -s0 if st0 < -s0 else (s0 if st0 > s0 else st0)
        st1 = -s1 if st1 < -s1 else (s1 if st1 > s1 else st1)
        st2 = -s2 if st2 < -s2 else (s2 if st2 > s2 else st2)
        sf0 = d_des[0] - (act[0] + st0)  # deg the surfaces will not reach this step
        sf1 = d_des[1] - (act[1] + st1)
        sf2 = d_des[2] - (act[2] + st2)
        if b is None:
            b = self._control_derivatives(alpha_rad, mach)
        m0, m1, m2 = mat3_vec(b, sf0, sf1, sf2)  # moment shortfall (lbf ft)
        w = mat3_vec(self._j_inv_t, qs[0] * m0, qs[1] * m1, qs[2] * m2)
        self.cas.hedge_values(*mat3_vec(rows, *w))

    @property
    def diagnostics(self) -> dict[str, Any]:
        """Internals of the last step (built on first access): pseudo-controls ``v`` and ``u``
        and ``u_ad`` (rad/s^2, phi/theta/psi channels), ``nn2_weight_norms``,
        ``nn2_converged``, the applied ``deflections_deg``, ``nn1_deflections_deg`` and
        ``exact_deflections_deg`` (left stab, right stab, rudder), ``attitude_error_rad``,
        ``omega_cmd_rad_s``, ``nz_ref_g`` and ``surfaces_failed`` (the surface monitor's
        flags). Empty before the first step."""
        if self._diagnostics is None:
            if self._last is None:
                self._diagnostics = {}
            else:
                v, u, u_ad, converged, d, nn1_d, exact, e, omega_c, nz_m = self._last
                self._diagnostics = {
                    "v": np.array(v),
                    "u": np.array(u),
                    "u_ad": np.array(u_ad, dtype=float),
                    "nn2_weight_norms": None if self.nn2 is None else self.nn2.weight_norms,
                    "nn2_converged": None if converged is None else np.array(converged),
                    "deflections_deg": np.array(d),
                    "nn1_deflections_deg": None if nn1_d is None else np.array(nn1_d),
                    "exact_deflections_deg": exact,
                    "attitude_error_rad": np.array(e),
                    "omega_cmd_rad_s": np.array(omega_c),
                    "nz_ref_g": nz_m,
                    "surfaces_failed": None if self.monitor is None else self.monitor.failed,
                }
        return self._diagnostics
