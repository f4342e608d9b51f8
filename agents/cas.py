"""The command augmentation system (CAS) of Kim & Calise (1997), Sec. III.A and Fig. 4.

Pilot inputs are the roll-rate command ``p_c`` (deg/s) and the normal-acceleration command
``nz_c`` (g); the CAS also holds sideslip at zero. Two loops, two time scales:

**Outer loop (command augmentation), body-rate commands** ``w_c = (p_c', q_c, r_c)``:

- roll: the pilot's ``p_c``;
- pitch: a first-order reference model ``nz_m' = (nz_c - nz_m) / tau`` with
  ``tau = 2.4 / ln(100) = 0.521 s`` (1% settling 2.4 s, no overshoot), and
  ``q_c = (g/V) (nz_m - cos(theta) cos(phi)) + nz_m' / Z_alpha + k_p e + k_i int(e)``,
  ``e = nz_m - nz``. The first term is the pitch rate that sustains ``nz_m`` (flight-path
  curvature), the second the extra rate that builds the angle of attack the change of ``nz``
  needs (``Z_alpha = qbar S CL_alpha / W``, g/rad, from the plant model), and the PI corrects
  what both miss; ``k_p = 2 zeta w / Z_alpha``, ``k_i = w^2 / Z_alpha`` place the correction
  loop at ``nz_pi_bandwidth_rad_s`` with ``zeta = 1``, so it neither overshoots nor fights
  the 2.4 s reference;
- yaw: the coordinated-turn rate ``r_c = p tan(alpha) + g cos(theta) sin(phi) / (V cos(alpha))
  + k_beta beta`` (``beta_dot = 0`` with zero side force), which holds sideslip at zero;
- the three rates pass a first-order prefilter (``rate_prefilter_s``), so the Euler-rate
  command stays differentiable and the rate-limited stabilators are not asked for steps.

The transformation from body rates to Euler-angle rates is explicit
(:func:`euler_rate_matrix`): ``x_c' = T(phi, theta) w_c`` with ``x = (phi, theta, psi)``;
``x_c`` integrates ``x_c'`` and ``x_c''`` is its filtered derivative.

**Inner loop (attitude), Eqs. 7-8**: ``u = x_c'' + k_p (x_c - x) + k_d (x_c' - x') - u_ad``
with gains for a 1% settling time of 0.8 s and damping 0.707 (:mod:`agents.gains`). The
pseudo-control ``u`` (Euler-angle accelerations, rad/s^2) becomes body angular accelerations
``w' = T^-1 (u - T' w)`` and, through the plant model's Euler equations, the moment
coefficients the surfaces must produce; an inverse (NN1 or exact) turns those into deflections.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from agents.gains import AttitudeLoopGains, first_order_time_constant
from nnfc_gym.plant import F18Model, flight_condition
from nnfc_gym.plant.atmosphere import sound_speed_fps
from nnfc_gym.plant.xmlfunc import bracket
from nnfc_gym.units import DEFAULT_DT_S, G0_FPS2, RAD_PER_DEG
from scenarios.families import OVER_G_G

Trig = tuple[float, float, float, float, float]
"""``(sin phi, cos phi, sin theta, cos theta, tan theta)`` (:func:`attitude_trig`)."""
Rows = tuple[float, float, float, float, float, float, float, float, float]
"""A 3x3 matrix row by row, as floats (the per-step path)."""


def attitude_trig(phi_rad: float, theta_rad: float) -> Trig:
    """``(sin phi, cos phi, sin theta, cos theta, tan theta)`` (the kinematics' trigonometry)."""
    return (
        math.sin(phi_rad), math.cos(phi_rad), math.sin(theta_rad), math.cos(theta_rad),
        math.tan(theta_rad),
    )  # fmt: skip


def euler_rate_rows(trig: Trig) -> Rows:
    """``T`` of :func:`euler_rate_matrix` row by row (9 floats) from :func:`attitude_trig`."""
    sp, cp, _, ct, tt = trig
    return (1.0, sp * tt, cp * tt, 0.0, cp, -sp, 0.0, sp / ct, cp / ct)


def mat3_vec(m: Rows, x0: float, x1: float, x2: float) -> tuple[float, float, float]:
    """``M x`` for a 3x3 ``M`` given row by row and ``x`` as three floats."""
    m0, m1, m2, m3, m4, m5, m6, m7, m8 = m
    return m0 * x0 + m1 * x1 + m2 * x2, m3 * x0 + m4 * x1 + m5 * x2, m6 * x0 + m7 * x1 + m8 * x2


def euler_rate_dot_w(
    trig: Trig, phi_dot: float, theta_dot: float, q: float, r: float
) -> tuple[float, float, float]:
    """``T' w`` (rad/s^2): the time derivative of ``T`` (:func:`euler_rate_matrix`) at the Euler
    rates ``phi_dot``, ``theta_dot`` (rad/s) times the body rates ``w = (p, q, r)`` (rad/s; ``T'``'s
    first column is zero, so ``p`` does not enter), from :func:`attitude_trig`. The kernel of
    :func:`euler_rate_matrix_dot` (its columns are ``T'`` times the unit vectors)."""
    sp, cp, st, ct, tt = trig
    sec2 = 1.0 / (ct * ct)
    return (
        (cp * tt * phi_dot + sp * sec2 * theta_dot) * q
        + (-sp * tt * phi_dot + cp * sec2 * theta_dot) * r,
        -sp * phi_dot * q - cp * phi_dot * r,
        ((cp * phi_dot + sp * st * theta_dot / ct) / ct) * q
        + ((-sp * phi_dot + cp * st * theta_dot / ct) / ct) * r,
    )


_E23 = ((1.0, 0.0), (0.0, 1.0))  # (q, r) of the unit vectors e_2, e_3


def body_accel_values(a0: float, a1: float, a2: float, trig: Trig) -> tuple[float, float, float]:
    """``T^-1 a`` in closed form (rad/s^2) for ``a = x'' - T' w`` (rad/s^2) and
    :func:`attitude_trig`: the kernel of :func:`body_accel_from_euler_accel`."""
    sp, cp, st, ct, _ = trig
    return a0 - st * a2, cp * a1 + sp * ct * a2, -sp * a1 + cp * ct * a2


def euler_rate_matrix(phi_rad: float, theta_rad: float) -> np.ndarray:
    """``T`` with ``(phi', theta', psi') = T (p, q, r)`` (rad, 3x3)."""
    return np.array(euler_rate_rows(attitude_trig(phi_rad, theta_rad))).reshape(3, 3)


def euler_rate_matrix_dot(
    phi_rad: float, theta_rad: float, phi_dot: float, theta_dot: float
) -> np.ndarray:
    """Time derivative of :func:`euler_rate_matrix` (1/s) at Euler rates (rad/s)."""
    trig = attitude_trig(phi_rad, theta_rad)
    cols = [(0.0, 0.0, 0.0)] + [euler_rate_dot_w(trig, phi_dot, theta_dot, *e) for e in _E23]
    return np.array(cols).T


def body_accel_from_euler_accel(
    xddot: np.ndarray,
    omega: np.ndarray,
    phi_rad: float,
    theta_rad: float,
    tdot_omega: np.ndarray | None = None,
) -> np.ndarray:
    """Body angular accelerations ``w' = T^-1 (x'' - T' w)`` (rad/s^2) for Euler-angle
    accelerations ``x''`` at body rates ``w`` (rad/s); ``T^-1`` in closed form.
    ``tdot_omega`` (``T' w``) may be given when the caller has it."""
    trig = attitude_trig(phi_rad, theta_rad)
    w = np.asarray(omega, dtype=float).tolist()
    if tdot_omega is None:
        xdot = mat3_vec(euler_rate_rows(trig), *w)
        tdot_omega = euler_rate_dot_w(trig, xdot[0], xdot[1], w[1], w[2])
    a = np.asarray(xddot, dtype=float) - np.asarray(tdot_omega, dtype=float)
    return np.array(body_accel_values(*a.tolist(), trig))


def cascade_settling_time(tau1: float, tau2: float, band: float = 0.01) -> float:
    """1% settling time (s) of the step response of two first-order lags in series."""
    if tau2 <= 0.0:
        return tau1 * math.log(1.0 / band)
    t = np.linspace(0.0, 20.0 * (tau1 + tau2), 20001)
    if abs(tau1 - tau2) < 1e-9:
        y = 1.0 - (1.0 + t / tau1) * np.exp(-t / tau1)
    else:
        y = 1.0 - (tau1 * np.exp(-t / tau1) - tau2 * np.exp(-t / tau2)) / (tau1 - tau2)
    outside = np.flatnonzero(np.abs(1.0 - y) > band)
    return float(t[outside[-1] + 1]) if len(outside) else 0.0


def reference_time_constant(settling_s: float, lag_s: float, band: float = 0.01) -> float:
    """Time constant of the first-order nz reference such that, followed by a lag ``lag_s``,
    the step response settles to ``band`` in ``settling_s`` (bisection; s)."""
    lo, hi = 1e-3, first_order_time_constant(settling_s, band)
    if cascade_settling_time(hi, lag_s, band) <= settling_s:
        return hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if cascade_settling_time(mid, lag_s, band) > settling_s:
            hi = mid
        else:
            lo = mid
    return lo


def wrap_pi(a: np.ndarray | float) -> np.ndarray | float:
    """Angle wrapped to [-pi, pi) (rad)."""
    return (np.asarray(a) + math.pi) % (2.0 * math.pi) - math.pi


ALPHA_LIMITS_DEG: tuple[float, float] = (-10.0, 22.0)
"""The CAS's angle-of-attack limits (deg): the F/A-18A-D pitch CAS blends in AOA feedback above
22 deg; -10 deg is well inside the envelope's -15 deg and NN1's training range."""


FSR_LIMITS_G: tuple[float, float] = (-1.0, 6.0)
"""The F/A-18's design limit-g for abrupt full-stick rolls (g) at or below its fighter design
gross weight (42,097 lb; the model weighs 36,100 lb): -1.0 / +6.0 g, against +7.5 / -3.0 g
symmetric, "due to the increased airframe and pylon loads that accompany high-g rolling
maneuvers" (F/A-18 NATOPS, section 2.9.7.1 "Design Limit-g"). The degraded modes' g limits
(``agents.fl_policy.FLConfig.failed_stab_nz_limits_g``, ``agents.gain_scheduled.GSConfig``)."""


def protected_nz_command(
    nz_cmd: float, nz_alpha_min: float, nz_alpha_max: float, nz_limits_g: tuple[float, float],
    margin_g: float,
) -> float:  # fmt: skip
    """Envelope protection on an nz command (g): held between the load factors (g) the wing
    gives at the negative and positive AOA limits, ``nz_alpha_min`` and ``nz_alpha_max``, and
    inside the g limits ``nz_limits_g`` less ``margin_g`` (g). Should the range be empty (a
    dynamic pressure too low for the upper cap to reach the lower one), the upper cap wins."""
    lo_g, hi_g = nz_limits_g
    hi = min(nz_alpha_max, hi_g - margin_g)
    lo = min(max(nz_alpha_min, lo_g + margin_g), hi)
    return lo if nz_cmd < lo else (hi if nz_cmd > hi else nz_cmd)


@dataclass(frozen=True)
class EnvelopeLimits:
    """The envelope limits every CAS of the project puts on the pilot's nz command (deg, g):
    the feedback-linearizing CAS (:class:`CASConfig`) and the gain-scheduled one
    (``agents.gain_scheduled.GSConfig``) hold the same limits, through :meth:`nz_command`."""

    alpha_deg: tuple[float, float] = ALPHA_LIMITS_DEG
    """AOA limits (deg), negative then positive: the nz command is held between the load
    factors the wing gives at these angles of attack (:meth:`LiftSlopeTable.nz_at_alpha`,
    ``qbar S CL(alpha, M) / W``), as fighter CASs limit AOA. 22 deg: the F/A-18A-D pitch CAS
    blends in AOA feedback above it; inside NN1's training range (alpha <= 25 deg) and below
    the HARV lift peak (38 deg). -10 deg: well inside the envelope's -15 deg and NN1's range."""
    nz_g: tuple[float, float] = OVER_G_G
    """The F/A-18's symmetric design limit load factors (g) at or below its fighter design
    gross weight of 42,097 lb (the model's 36,100 lb is below it): +7.5 / -3.0 g (F/A-18
    NATOPS flight manual, "Design Limit-g"; the +7.5 g is also in the public F/A-18C figures)."""
    margin_g: float = 0.5
    """The g limiter holds the nz command this far inside ``nz_g`` (g) to leave room for the
    overshoot of the inner loops when the surfaces saturate; the paper's maneuvers (at most
    6 g, at least -1 g) are below the caps, so the limiter does not act in them."""

    @classmethod
    def coerce(cls, value: EnvelopeLimits | Mapping[str, Any]) -> EnvelopeLimits:
        """``value`` itself, or the limits its fields name (a mapping, e.g. an agent option)."""
        return value if isinstance(value, EnvelopeLimits) else cls(**value)

    def nz_command(
        self, nz_cmd: float, lift: LiftSlopeTable | None, mach: float, qbar_psf: float,
        nz_alpha_max: float | None = None,
    ) -> float:  # fmt: skip
        """:func:`protected_nz_command` on the nz command (g) with these limits, the AOA ones
        through the lift table ``lift`` at Mach and dynamic pressure (psf; None: the g limits
        only). ``nz_alpha_max`` (g), the load factor at the positive AOA limit, may be given
        when the caller has it from the same table."""
        if lift is None:
            lo, hi = -math.inf, math.inf
        else:
            a_lo, a_hi = self.alpha_deg
            lo = lift.nz_at_alpha(a_lo, mach, qbar_psf)
            hi = lift.nz_at_alpha(a_hi, mach, qbar_psf) if nz_alpha_max is None else nz_alpha_max
        return protected_nz_command(nz_cmd, lo, hi, self.nz_g, self.margin_g)


@dataclass(frozen=True)
class ControlLawConfig:
    """What every CAS of the project is set with: its control step and its envelope limits
    (the base of :class:`CASConfig` and ``agents.gain_scheduled.GSConfig``)."""

    dt_s: float = DEFAULT_DT_S
    """Control step (s): the env's ``dt_s * frame_skip``."""
    envelope: EnvelopeLimits = EnvelopeLimits()
    """The AOA and g limits on the nz command (:class:`EnvelopeLimits`; a mapping of its fields
    is taken too)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "envelope", EnvelopeLimits.coerce(self.envelope))


@dataclass(frozen=True)
class CASConfig(ControlLawConfig):
    """Gains and timings of the feedback-linearizing CAS (seconds, rad, g), with the control
    step and envelope limits of :class:`ControlLawConfig`. Defaults: the paper's Sec. III.C."""

    attitude_settling_s: float = 0.8
    attitude_damping: float = 0.707
    nz_settling_s: float = 2.4
    rate_prefilter_s: tuple[float, float, float] = (0.1, 0.2, 0.2)
    nz_lag_s: float = 0.3
    """Expected lag (s) of nz behind the pitch-rate command (prefilter plus attitude loop):
    the PI compares nz with the reference delayed by it, and the reference model's time
    constant is set so that the cascade settles to 1% in ``nz_settling_s``."""
    nz_pi_bandwidth_rad_s: float = 0.8
    beta_gain: float = 1.5
    xddot_filter_s: float = 0.05
    alpha_protect_rad_s: float = 3.0
    """AOA protection on the pitch-rate command (:meth:`CommandAugmentation.alpha_protection`):
    the angle of attack may approach either AOA limit of ``envelope`` no faster than this
    bandwidth (rad/s) times its distance from the limit; it holds when the nz reference model
    asks for more (a lift slope that falls near stall, surfaces that saturate or fail). None of
    the paper's maneuvers reaches it."""
    hedge_recovery_rad_s: float = 2.0
    """Bandwidth at which a hedged attitude reference rejoins the CAS command (rad/s)."""
    throttle: float = 1.0
    """Assumed throttle (0..1) for the thrust moment in the inversion (the paper's maneuvers
    are flown at full throttle)."""

    @property
    def attitude_gains(self) -> AttitudeLoopGains:
        return AttitudeLoopGains.from_spec(self.attitude_settling_s, self.attitude_damping)


@dataclass
class Signals:
    """The CAS's view of one observation (rad, rad/s, g, ft, psf, ft/s)."""

    p_cmd: float
    nz_cmd: float
    omega: np.ndarray
    alpha: float
    beta: float
    euler: np.ndarray
    nz: float
    mach: float
    altitude_ft: float
    qbar_psf: float
    vt_fps: float


def signals_from_observation(obs: np.ndarray, index: dict[str, int]) -> Signals:
    """Unpack an env observation (``nnfc_gym.env.OBS_FIELDS`` layout, deg) into radians."""
    o = np.asarray(obs, dtype=float).tolist()
    mach = o[index["mach"]]
    h = o[index["altitude_ft"]]
    return Signals(
        p_cmd=o[index["p_cmd_deg_s"]] * RAD_PER_DEG,
        nz_cmd=o[index["nz_cmd_g"]],
        omega=np.array([o[index[k]] for k in ("p_deg_s", "q_deg_s", "r_deg_s")]) * RAD_PER_DEG,
        alpha=o[index["alpha_deg"]] * RAD_PER_DEG,
        beta=o[index["beta_deg"]] * RAD_PER_DEG,
        euler=np.array(
            [
                o[index["phi_deg"]] * RAD_PER_DEG,
                o[index["theta_deg"]] * RAD_PER_DEG,
                math.atan2(o[index["sin_psi"]], o[index["cos_psi"]]),
            ]
        ),
        nz=o[index["nz_g"]],
        mach=mach,
        altitude_ft=h,
        qbar_psf=o[index["qbar_psf"]],
        vt_fps=mach * sound_speed_fps(h),
    )


class LiftSlopeTable:
    """``Z_alpha = qbar S CL_alpha / W`` (g/rad) from a table of the model's lift slope over
    alpha -14..40 deg and Mach 0.1..1.6, built once from :class:`F18Model`."""

    def __init__(self, model: F18Model):
        self.alpha_deg = np.arange(-14.0, 40.5, 1.0)
        self.mach = np.arange(0.1, 1.61, 0.05)
        a, m = np.meshgrid(self.alpha_deg, self.mach, indexing="ij")
        vt, qbar = flight_condition(m, 10000.0)
        r = model.aero(
            alpha_deg=a, beta_deg=0.0, mach=m, p_rad_s=0.0, q_rad_s=0.0, r_rad_s=0.0,
            left_stab_deg=0.0, right_stab_deg=0.0, rudder_deg=0.0, qbar_psf=qbar, vt_fps=vt,
        )  # fmt: skip
        cl = r.cl_cd_cy[..., 0]
        self.cl_alpha = np.gradient(cl, np.radians(self.alpha_deg), axis=0)
        self.s_over_w = model.wing_area_ft2 / model.weight_lbf
        self._rows, self._cols = self.alpha_deg.tolist(), self.mach.tolist()
        self._data = self.cl_alpha.tolist()
        self._cl = cl.tolist()
        self._limit_rows: dict[float, tuple] = {}

    def nz_at_alpha(self, alpha_deg: float, mach: float, qbar_psf: float) -> float:
        """Load factor (g) of the zero-deflection lift at ``alpha_deg`` (deg), Mach and dynamic
        pressure (psf)."""
        return self.nz_limit_and_z_alpha(alpha_deg, 0.0, mach, qbar_psf)[0]

    def z_alpha(self, alpha_rad: float, mach: float, qbar_psf: float) -> float:
        """``Z_alpha = qbar S CL_alpha / W`` (g/rad, at least 0.5) at ``alpha_rad``."""
        return self.nz_limit_and_z_alpha(0.0, alpha_rad, mach, qbar_psf)[1]

    def nz_limit_and_z_alpha(
        self, alpha_limit_deg: float, alpha_rad: float, mach: float, qbar_psf: float
    ) -> tuple[float, float]:
        """``(nz_at_alpha(alpha_limit_deg, ...), z_alpha(alpha_rad, ...))`` (g, g/rad) in one
        lookup: bilinear in the tables as :func:`interp2_scalar` (the same arithmetic), with the
        Mach interval found once per call and the alpha interval of ``alpha_limit_deg`` once
        per value."""
        j, fc = bracket(self._cols, mach)
        lim = self._limit_rows.get(alpha_limit_deg)
        if lim is None:  # the alpha interval of each limit, found once
            i, fr = bracket(self._rows, alpha_limit_deg)
            lim = self._limit_rows[alpha_limit_deg] = (fr, self._cl[i], self._cl[i + 1])
        fr, d0, d1 = lim
        a = d0[j] + fc * (d0[j + 1] - d0[j])
        cl = a + fr * (d1[j] + fc * (d1[j + 1] - d1[j]) - a)
        i, fr = bracket(self._rows, math.degrees(alpha_rad))
        d0, d1 = self._data[i], self._data[i + 1]
        a = d0[j] + fc * (d0[j + 1] - d0[j])
        cla = a + fr * (d1[j] + fc * (d1[j + 1] - d1[j]) - a)
        qs = qbar_psf * self.s_over_w
        za = qs * (0.5 if 0.5 > cla else cla)
        return qs * cl, (0.5 if 0.5 > za else za)


class CommandAugmentation:
    """State of the outer loop and the attitude commands (x_c, x_c', x_c'') of one episode.

    The state is held in plain floats: the per-step path (:meth:`advance`, :meth:`hedge_values`)
    avoids numpy's per-call cost on 3-vectors, the 3x3 products included; :meth:`update` and
    :meth:`hedge` are thin wrappers taking and returning arrays."""

    def __init__(self, config: CASConfig, model: F18Model):
        self.config = config
        self.tau_nz = reference_time_constant(config.nz_settling_s, config.nz_lag_s)
        self._tau_rates = np.array(config.rate_prefilter_s, dtype=float)
        dt = config.dt_s
        self._rate_den = tuple((self._tau_rates + dt).tolist())
        self._nz_den = config.nz_lag_s + dt
        self._xddot_den = config.xddot_filter_s + dt
        w = config.hedge_recovery_rad_s
        self._hedge_k1, self._hedge_k0 = -2.0 * w, w * w
        a_lo, a_hi = config.envelope.alpha_deg
        self._alpha_hi_deg = a_hi
        self._alpha_lo_rad, self._alpha_hi_rad = a_lo * RAD_PER_DEG, a_hi * RAD_PER_DEG
        self.lift = LiftSlopeTable(model)
        self.reset()

    def reset(self) -> None:
        zero = (0.0, 0.0, 0.0)
        self.started = False
        self._x_c = self._xdot_c = self._xddot_c = zero
        self.nz_m = 1.0
        self.nz_d = 1.0
        self.nz_int = 0.0
        self._omega_cf = zero
        self.omega_c_values: tuple[float, float, float] = zero
        """Body-rate command ``w_c`` of the last step (rad/s), before the prefilter."""
        self.psi_prev = 0.0
        self.psi_turns = 0.0
        self._h = self._h_dot = self._nu_h = self._h_ddot = zero
        self._hedged = False

    # The state as arrays (rad, rad/s, rad/s^2), for inspection.
    x_c = property(lambda self: np.array(self._x_c), doc="Attitude command x_c (rad).")
    xdot_c = property(lambda self: np.array(self._xdot_c), doc="x_c' (rad/s).")
    xddot_c = property(lambda self: np.array(self._xddot_c), doc="x_c'' filtered (rad/s^2).")
    omega_c = property(lambda self: np.array(self.omega_c_values), doc="w_c (rad/s).")
    omega_cf = property(lambda self: np.array(self._omega_cf), doc="Prefiltered w_c (rad/s).")
    h = property(lambda self: np.array(self._h), doc="Hedge offset of x_c (rad).")
    h_dot = property(lambda self: np.array(self._h_dot), doc="Its rate (rad/s).")
    nu_h = property(lambda self: np.array(self._nu_h), doc="Last hedge input (rad/s^2).")

    def hedge(self, nu_h: np.ndarray) -> None:
        """Pseudo-control hedging (Johnson & Calise): slow the attitude reference by the
        Euler-angle acceleration ``nu_h`` (rad/s^2) the surfaces could not deliver this step,
        so neither the PD loops nor NN2 chase what the actuators cannot do. The offset of the
        hedged reference from the CAS command obeys ``h'' = -k1 h' - k0 h - nu_h`` and returns
        to zero (double pole at ``hedge_recovery_rad_s``) once the actuators catch up."""
        self.hedge_values(*np.broadcast_to(np.asarray(nu_h, dtype=float), (3,)).tolist())

    def hedge_values(self, n0: float, n1: float, n2: float) -> None:
        """:meth:`hedge` with the three channels of ``nu_h`` (rad/s^2) as floats."""
        dt = self.config.dt_s
        k1, k0 = self._hedge_k1, self._hedge_k0
        (h0, h1, h2), (d0, d1, d2) = self._h, self._h_dot
        a0 = k1 * d0 - k0 * h0 - n0
        a1 = k1 * d1 - k0 * h1 - n1
        a2 = k1 * d2 - k0 * h2 - n2
        d0, d1, d2 = d0 + a0 * dt, d1 + a1 * dt, d2 + a2 * dt
        h = self._h = (h0 + d0 * dt, h1 + d1 * dt, h2 + d2 * dt)
        self._h_dot = (d0, d1, d2)
        self._hedged = bool(h[0] or h[1] or h[2] or d0 or d1 or d2)  # any(h) or any(h')
        self._h_ddot = (a0, a1, a2)
        self._nu_h = (n0, n1, n2)

    def _unwrap(self, psi: float) -> float:
        """psi (rad) unwrapped along the episode."""
        if self.started:
            d = psi - self.psi_prev
            if d > math.pi:
                self.psi_turns -= 2.0 * math.pi
            elif d < -math.pi:
                self.psi_turns += 2.0 * math.pi
        self.psi_prev = psi
        return psi + self.psi_turns

    def attitude(self, s: Signals) -> np.ndarray:
        """Euler angles (rad) with psi unwrapped along the episode."""
        return np.array([s.euler[0], s.euler[1], self._unwrap(s.euler[2])])

    def update(self, s: Signals) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Advance one step; return (x, x_c, x_c', x_c'') in rad, rad/s, rad/s^2."""
        p, q, r = s.omega.tolist()
        phi, theta, psi = s.euler.tolist()
        trig = attitude_trig(phi, theta)
        out = self.advance(
            s.p_cmd, s.nz_cmd, p, q, r, s.alpha, s.beta, phi, theta, psi, s.nz, s.mach,
            s.qbar_psf, s.vt_fps, trig, euler_rate_rows(trig),
        )  # fmt: skip
        return tuple(np.array(v) for v in out)  # type: ignore[return-value]

    def advance(
        self, p_cmd: float, nz_cmd: float, p: float, q: float, r: float, alpha: float,
        beta: float, phi: float, theta: float, psi: float, nz: float, mach: float,
        qbar_psf: float, vt_fps: float, trig: Trig, rows: Rows,
    ) -> tuple[tuple[float, float, float], ...]:  # fmt: skip
        """:meth:`update` in plain floats (the per-step path): the signals of
        :class:`Signals` one by one (rad, rad/s, g, psf, ft/s), the attitude's
        :func:`attitude_trig` and ``T`` (:func:`euler_rate_rows`); returns (x, x_c, x_c',
        x_c'') as 3-tuples. Stages: the outer loop's body-rate command (:meth:`rate_command`),
        the prefilter and the attitude command (:meth:`attitude_command`), the hedge offset."""
        x = (phi, theta, self._unwrap(psi))
        if not self.started:
            self.started = True
            self._x_c = x
            self._xdot_c = mat3_vec(rows, p, q, r)  # T w
            self.nz_m = nz
            self.nz_d = nz
            self._omega_cf = (p, q, r)
        q_c, r_c = self.rate_command(nz_cmd, p, alpha, beta, nz, mach, qbar_psf, vt_fps, trig)
        self.omega_c_values = (p_cmd, q_c, r_c)
        x_c, xdot_c, xddot_c = self.attitude_command(p_cmd, q_c, r_c, rows)
        if not self._hedged:
            return x, x_c, xdot_c, xddot_c
        h, hd = self._h, self._h_dot
        # The hedge enters through its states only: feeding h'' (which holds this step's
        # shortfall) straight into the acceleration command closes an algebraic loop of gain
        # about -1 per step that oscillates between the surface limits and diverges.
        return (
            x,
            (x_c[0] + h[0], x_c[1] + h[1], x_c[2] + h[2]),
            (xdot_c[0] + hd[0], xdot_c[1] + hd[1], xdot_c[2] + hd[2]),
            xddot_c,
        )

    def release_roll(self, phi_rad: float, phi_dot_rad_s: float) -> None:
        """Give up the roll attitude reference (a degraded mode's stage): the roll channel's
        ``x_c``, ``x_c'`` become the measured bank angle (rad) and its rate (rad/s), ``x_c''``
        and the roll hedge offset zero, so neither the PD law nor the hedge nor NN2 winds up
        on a roll the surfaces cannot stop. Pitch and yaw are untouched."""
        (_, c1, c2), (_, d1, d2), (_, a1, a2) = self._x_c, self._xdot_c, self._xddot_c
        self._x_c, self._xdot_c = (phi_rad, c1, c2), (phi_dot_rad_s, d1, d2)
        self._xddot_c = (0.0, a1, a2)
        (_, h1, h2), (_, hd1, hd2) = self._h, self._h_dot
        self._h, self._h_dot = (0.0, h1, h2), (0.0, hd1, hd2)

    def rate_command(
        self, nz_cmd: float, p: float, alpha: float, beta: float, nz: float, mach: float,
        qbar_psf: float, vt_fps: float, trig: Trig,
    ) -> tuple[float, float]:  # fmt: skip
        """The outer loop: AOA limiter, nz reference model and PI, coordination; advances the
        nz states one step and returns the pitch and yaw rate commands ``(q_c, r_c)`` (rad/s)."""
        cfg = self.config
        dt = cfg.dt_s
        sp, cp, _, ct, _ = trig
        v = 50.0 if 50.0 > vt_fps else vt_fps  # max(vt_fps, 50.0)
        nz_max, z_alpha = self.lift.nz_limit_and_z_alpha(self._alpha_hi_deg, alpha, mach, qbar_psf)
        nz_cmd = cfg.envelope.nz_command(nz_cmd, self.lift, mach, qbar_psf, nz_max)
        nz_dot_m = (nz_cmd - self.nz_m) / self.tau_nz
        self.nz_m += nz_dot_m * dt
        self.nz_d += (self.nz_m - self.nz_d) * dt / self._nz_den
        w = cfg.nz_pi_bandwidth_rad_s
        e_nz = self.nz_d - nz
        self.nz_int += e_nz * dt
        q_c = (
            (G0_FPS2 / v) * (self.nz_m - ct * cp)
            + nz_dot_m / z_alpha
            + (2.0 * w * e_nz + w * w * self.nz_int) / z_alpha
        )
        q_lim = self.alpha_protection(q_c, (G0_FPS2 / v) * (nz - ct * cp), alpha)
        if q_lim != q_c and (q_c - q_lim) * e_nz > 0.0:
            self.nz_int -= e_nz * dt  # anti-windup: the PI does not push into the limit
        q_c = q_lim
        ca = math.cos(alpha)
        ca = 0.2 if 0.2 > ca else ca  # max(cos(alpha), 0.2)
        r_c = p * math.tan(alpha) + G0_FPS2 * ct * sp / (v * ca) + cfg.beta_gain * beta
        return q_c, r_c

    def alpha_protection(self, q_c: float, q_path: float, alpha: float) -> float:
        """The pitch-rate command (rad/s) bounded so that the angle of attack ``alpha`` (rad)
        approaches neither AOA limit faster than at ``alpha_protect_rad_s``: with the
        flight-path rate ``q_path = (g/V)(nz - cos theta cos phi)`` (rad/s, measured nz),
        ``alpha' = q - q_path``, so ``q_c`` is held in ``q_path + k (alpha_min - alpha)`` ..
        ``q_path + k (alpha_limit - alpha)`` (``EnvelopeLimits.alpha_deg``). Inactive while the
        command stays clear of them (the paper's maneuvers fly alpha -1..8 deg against limits
        -10 and 22 deg)."""
        k = self.config.alpha_protect_rad_s
        hi = q_path + k * (self._alpha_hi_rad - alpha)
        lo = q_path + k * (self._alpha_lo_rad - alpha)
        return lo if q_c < lo else (hi if q_c > hi else q_c)

    def attitude_command(
        self, p_c: float, q_c: float, r_c: float, rows: Rows
    ) -> tuple[tuple[float, float, float], ...]:
        """Prefilter the body-rate command (rad/s), map it to Euler rates through ``T`` and
        advance ``x_c``, ``x_c'`` and the filtered ``x_c''``; returns them (rad, rad/s,
        rad/s^2) without the hedge offset."""
        dt = self.config.dt_s
        (f0, f1, f2), (k0, k1, k2) = self._omega_cf, self._rate_den
        f0 += (p_c - f0) * dt / k0
        f1 += (q_c - f1) * dt / k1
        f2 += (r_c - f2) * dt / k2
        self._omega_cf = (f0, f1, f2)
        xd0, xd1, xd2 = mat3_vec(rows, f0, f1, f2)
        (p0, p1, p2), (a0, a1, a2) = self._xdot_c, self._xddot_c
        k = self._xddot_den
        a0 += ((xd0 - p0) / dt - a0) * dt / k
        a1 += ((xd1 - p1) / dt - a1) * dt / k
        a2 += ((xd2 - p2) / dt - a2) * dt / k
        xdot_c = self._xdot_c = (xd0, xd1, xd2)
        xddot_c = self._xddot_c = (a0, a1, a2)
        c0, c1, c2 = self._x_c
        x_c = self._x_c = (c0 + xd0 * dt, c1 + xd1 * dt, c2 + xd2 * dt)
        return x_c, xdot_c, xddot_c
