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
from dataclasses import dataclass

import numpy as np

from agents.gains import AttitudeLoopGains, first_order_time_constant
from nnfc_gym.plant import F18Model, flight_condition
from nnfc_gym.plant.atmosphere import sound_speed_fps
from nnfc_gym.plant.xmlfunc import interp2_scalar

G_FPS2 = 32.174049
D2R = math.pi / 180.0


def euler_rate_matrix(phi_rad: float, theta_rad: float) -> np.ndarray:
    """``T`` with ``(phi', theta', psi') = T (p, q, r)`` (rad, 3x3)."""
    sp, cp = math.sin(phi_rad), math.cos(phi_rad)
    tt, ct = math.tan(theta_rad), math.cos(theta_rad)
    return np.array([[1.0, sp * tt, cp * tt], [0.0, cp, -sp], [0.0, sp / ct, cp / ct]], dtype=float)


def euler_rate_matrix_dot(
    phi_rad: float, theta_rad: float, phi_dot: float, theta_dot: float
) -> np.ndarray:
    """Time derivative of :func:`euler_rate_matrix` (1/s)."""
    sp, cp = math.sin(phi_rad), math.cos(phi_rad)
    tt, ct = math.tan(theta_rad), math.cos(theta_rad)
    sec2 = 1.0 / (ct * ct)
    st = math.sin(theta_rad)
    return np.array(
        [
            [
                0.0,
                cp * tt * phi_dot + sp * sec2 * theta_dot,
                -sp * tt * phi_dot + cp * sec2 * theta_dot,
            ],
            [0.0, -sp * phi_dot, -cp * phi_dot],
            [
                0.0,
                (cp * phi_dot + sp * st * theta_dot / ct) / ct,
                (-sp * phi_dot + cp * st * theta_dot / ct) / ct,
            ],
        ],
        dtype=float,
    )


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
    if tdot_omega is None:
        xdot = euler_rate_matrix(phi_rad, theta_rad) @ omega
        tdot_omega = euler_rate_matrix_dot(phi_rad, theta_rad, xdot[0], xdot[1]) @ omega
    a = xddot - tdot_omega
    sp, cp = math.sin(phi_rad), math.cos(phi_rad)
    st, ct = math.sin(theta_rad), math.cos(theta_rad)
    return np.array([a[0] - st * a[2], cp * a[1] + sp * ct * a[2], -sp * a[1] + cp * ct * a[2]])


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


@dataclass(frozen=True)
class CASConfig:
    """Gains and timings of the CAS (seconds, rad, g). Defaults: the paper's Sec. III.C."""

    dt_s: float = 0.0058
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
    alpha_limit_deg: float = 22.0
    """Angle-of-attack limiter: the nz command is capped at the load factor the wing gives at
    this alpha (``qbar S CL(alpha_limit, M) / W``), as fighter CASs limit AOA; inside NN1's
    training range (alpha <= 25 deg) and below the HARV lift peak (38 deg)."""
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
        p_cmd=o[index["p_cmd_deg_s"]] * D2R,
        nz_cmd=o[index["nz_cmd_g"]],
        omega=np.array([o[index["p_deg_s"]], o[index["q_deg_s"]], o[index["r_deg_s"]]]) * D2R,
        alpha=o[index["alpha_deg"]] * D2R,
        beta=o[index["beta_deg"]] * D2R,
        euler=np.array(
            [
                o[index["phi_deg"]] * D2R,
                o[index["theta_deg"]] * D2R,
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

    def nz_at_alpha(self, alpha_deg: float, mach: float, qbar_psf: float) -> float:
        """Load factor (g) of the zero-deflection lift at ``alpha_deg``."""
        return (
            qbar_psf
            * self.s_over_w
            * interp2_scalar(alpha_deg, mach, self._rows, self._cols, self._cl)
        )

    def z_alpha(self, alpha_rad: float, mach: float, qbar_psf: float) -> float:
        cla = interp2_scalar(math.degrees(alpha_rad), mach, self._rows, self._cols, self._data)
        return max(qbar_psf * self.s_over_w * max(cla, 0.5), 0.5)


class CommandAugmentation:
    """State of the outer loop and the attitude commands (x_c, x_c', x_c'') of one episode."""

    def __init__(self, config: CASConfig, model: F18Model):
        self.config = config
        self.tau_nz = reference_time_constant(config.nz_settling_s, config.nz_lag_s)
        self._tau_rates = np.array(config.rate_prefilter_s, dtype=float)
        self.lift = LiftSlopeTable(model)
        self.reset()

    def reset(self) -> None:
        self.started = False
        self.x_c = np.zeros(3)
        self.xdot_c = np.zeros(3)
        self.xddot_c = np.zeros(3)
        self.nz_m = 1.0
        self.nz_d = 1.0
        self.nz_int = 0.0
        self.omega_cf = np.zeros(3)
        self.psi_prev = 0.0
        self.psi_turns = 0.0
        self.omega_c = np.zeros(3)
        self.h = np.zeros(3)
        self.h_dot = np.zeros(3)
        self.nu_h = np.zeros(3)
        self._h_ddot = np.zeros(3)

    def hedge(self, nu_h: np.ndarray) -> None:
        """Pseudo-control hedging (Johnson & Calise): slow the attitude reference by the
        Euler-angle acceleration ``nu_h`` (rad/s^2) the surfaces could not deliver this step,
        so neither the PD loops nor NN2 chase what the actuators cannot do. The offset of the
        hedged reference from the CAS command obeys ``h'' = -k1 h' - k0 h - nu_h`` and returns
        to zero (double pole at ``hedge_recovery_rad_s``) once the actuators catch up."""
        w = self.config.hedge_recovery_rad_s
        dt = self.config.dt_s
        self.nu_h = np.asarray(nu_h, dtype=float)
        h_ddot = -2.0 * w * self.h_dot - w * w * self.h - self.nu_h
        self.h_dot = self.h_dot + h_ddot * dt
        self.h = self.h + self.h_dot * dt
        self._h_ddot = h_ddot

    def attitude(self, s: Signals) -> np.ndarray:
        """Euler angles (rad) with psi unwrapped along the episode."""
        psi = s.euler[2]
        if self.started:
            d = psi - self.psi_prev
            if d > math.pi:
                self.psi_turns -= 2.0 * math.pi
            elif d < -math.pi:
                self.psi_turns += 2.0 * math.pi
        self.psi_prev = psi
        return np.array([s.euler[0], s.euler[1], psi + self.psi_turns])

    def update(self, s: Signals) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Advance one step; return (x, x_c, x_c', x_c'') in rad, rad/s, rad/s^2."""
        cfg = self.config
        dt = cfg.dt_s
        x = self.attitude(s)
        phi, theta = x[0], x[1]
        t = euler_rate_matrix(phi, theta)
        self.t = t
        if not self.started:
            self.started = True
            self.x_c = x.copy()
            self.xdot_c = t @ s.omega
            self.nz_m = s.nz
            self.nz_d = s.nz
            self.omega_cf = s.omega.copy()
        v = max(s.vt_fps, 50.0)
        # Outer loop: AOA limiter, nz reference model and PI, coordination, rate prefilter.
        nz_cmd = min(s.nz_cmd, self.lift.nz_at_alpha(cfg.alpha_limit_deg, s.mach, s.qbar_psf))
        nz_dot_m = (nz_cmd - self.nz_m) / self.tau_nz
        self.nz_m += nz_dot_m * dt
        z_alpha = self.lift.z_alpha(s.alpha, s.mach, s.qbar_psf)
        self.nz_d += (self.nz_m - self.nz_d) * dt / (cfg.nz_lag_s + dt)
        w = cfg.nz_pi_bandwidth_rad_s
        e_nz = self.nz_d - s.nz
        self.nz_int += e_nz * dt
        cth = math.cos(theta)
        q_c = (
            (G_FPS2 / v) * (self.nz_m - cth * math.cos(phi))
            + nz_dot_m / z_alpha
            + (2.0 * w * e_nz + w * w * self.nz_int) / z_alpha
        )
        ca = max(math.cos(s.alpha), 0.2)
        r_c = (
            s.omega[0] * math.tan(s.alpha)
            + G_FPS2 * cth * math.sin(phi) / (v * ca)
            + cfg.beta_gain * s.beta
        )
        self.omega_c = np.array([s.p_cmd, q_c, r_c])
        self.omega_cf += (self.omega_c - self.omega_cf) * dt / (self._tau_rates + dt)
        xdot_c = t @ self.omega_cf
        xddot_raw = (xdot_c - self.xdot_c) / dt
        self.xddot_c += (xddot_raw - self.xddot_c) * dt / (cfg.xddot_filter_s + dt)
        self.xdot_c = xdot_c
        self.x_c = self.x_c + xdot_c * dt
        if not self.h.any() and not self.h_dot.any():
            return x, self.x_c, self.xdot_c, self.xddot_c
        # The hedge enters through its states only: feeding h'' (which holds this step's
        # shortfall) straight into the acceleration command closes an algebraic loop of gain
        # about -1 per step that oscillates between the surface limits and diverges.
        return x, self.x_c + self.h, self.xdot_c + self.h_dot, self.xddot_c
