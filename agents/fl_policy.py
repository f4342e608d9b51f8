"""The feedback-linearizing CAS as a policy: ``nn1+nn2`` (the paper), ``nn1`` and ``ndi``.

One step (Fig. 4): the CAS (:mod:`agents.cas`) turns the pilot's commands into attitude
commands; the PD law of Eqs. 7-8 gives the pseudo-control ``v = x_c'' + k_p e + k_d e'``
(Euler-angle accelerations, rad/s^2); NN2 (:mod:`agents.nn2`) supplies ``u_ad`` from the fixed
point of Eq. 16, ``u = v - u_ad``; ``u`` becomes body angular accelerations and, through the
model's Euler equations, the moment coefficients required about the CG; the inverse (NN1,
:mod:`agents.nn1`, or the exact model inverse, :mod:`agents.ndi`) returns the deflections;
NN2's weights then integrate Eq. 31 with ``e = x_c - x``.

Diagnostics of the last step are in ``policy.diagnostics`` (a dict): pseudo-controls ``v``
and ``u``, ``u_ad`` per channel, NN2 weight norms, the applied deflections, NN1's deflections
and the exact inversion of the same desired dynamics ``v`` (the reference of the paper's
Figs. 8-9: with perfect inversion the applied deflections equal it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from agents.cas import (
    CASConfig,
    CommandAugmentation,
    body_accel_from_euler_accel,
    euler_rate_matrix_dot,
    signals_from_observation,
    wrap_pi,
)
from agents.ndi import control_linearization, exact_deflections
from agents.nn1 import NN1
from agents.nn2 import NN2, NN2Config
from agents.policy import StatefulPolicy
from nnfc_gym.env import ACTION_SURFACES, OBS_FIELDS
from nnfc_gym.plant import SURFACE_LIMITS_DEG, SURFACE_RATE_LIMITS_DEG_S, F18Model, flight_condition

_IDX = {name: i for i, name in enumerate(OBS_FIELDS)}
_TRAVEL = np.array([SURFACE_LIMITS_DEG[s] for s in ACTION_SURFACES])
_CENTER = _TRAVEL.mean(axis=1)
_HALF = (_TRAVEL[:, 1] - _TRAVEL[:, 0]) / 2.0
STAB_LAG_RAD_S = 30.0
RUDDER_LAG_RAD_S = 40.0
"""Bandwidths of the plant's actuators (``systems/f18-fcs.xml``), for hedging."""
_ACT_IDX = [_IDX["left_stab_deg"], _IDX["right_stab_deg"], _IDX["rudder_deg"]]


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

    def b(self, alpha_deg: float, mach: float) -> np.ndarray:
        """(3, 3) derivatives at one condition (bilinear, clamped)."""
        al, ma = self.alpha, self.mach
        fa = min(max((alpha_deg - al[0]) / (al[1] - al[0]), 0.0), len(al) - 1.000001)
        fm = min(max((mach - ma[0]) / (ma[1] - ma[0]), 0.0), len(ma) - 1.000001)
        i, j = int(fa), int(fm)
        u, v = fa - i, fm - j
        t = self.table
        return (1 - u) * ((1 - v) * t[i, j] + v * t[i, j + 1]) + u * (
            (1 - v) * t[i + 1, j] + v * t[i + 1, j + 1]
        )


@dataclass(frozen=True)
class FLConfig:
    """Which inverse, whether NN2 adapts, and the CAS and NN2 settings."""

    inverse: Literal["nn1", "exact"] = "nn1"
    adapt: bool = True
    cas: CASConfig = field(default_factory=CASConfig)
    nn2: NN2Config = field(default_factory=NN2Config)
    exact_alongside: bool = True
    """Also compute the exact inversion of ``v`` each step (diagnostics, Figs. 8-9)."""
    hedging: bool = True
    """Pseudo-control hedging (beyond the paper; Johnson & Calise 2000): the part of the
    pseudo-control the rate- and position-limited actuators cannot deliver in a step is taken
    out of the attitude reference (:meth:`agents.cas.CommandAugmentation.hedge`)."""


class FeedbackLinearizingPolicy(StatefulPolicy):
    """Kim & Calise's CAS on the env's observation; Stable-Baselines3-style ``predict``.

    Stateful: it keeps the CAS integrators and NN2's weights across calls and resets them at
    ``reset()`` or when ``episode_start`` is true. ``dt_s`` of the CAS must equal the env's
    control step (scenario ``dt_s`` x ``frame_skip``)."""

    def __init__(self, name: str, config: FLConfig | None = None, *, model: F18Model | None = None,
                 nn1: NN1 | None = None):  # fmt: skip
        self.name = name
        self.config = config or FLConfig()
        self.model = model or F18Model()
        self.nn1 = (
            nn1 if nn1 is not None else (NN1.load() if self.config.inverse == "nn1" else None)
        )
        self.cas = CommandAugmentation(self.config.cas, self.model)
        gains = self.config.cas.attitude_gains
        self.kp, self.kd = np.asarray(gains.kp, float), np.asarray(gains.kd, float)
        self.nn2 = NN2(self.config.nn2) if self.config.adapt else None
        self._last: tuple | None = None
        self._diagnostics: dict[str, Any] | None = None
        m = self.model
        self._j = m.inertia_slug_ft2
        self._j_inv = np.linalg.inv(self._j)
        dt = self.config.cas.dt_s
        lags = np.array([STAB_LAG_RAD_S, STAB_LAG_RAD_S, RUDDER_LAG_RAD_S])
        self._lag_dt = 1.0 - np.exp(-lags * dt)
        self._rate_dt = np.array([SURFACE_RATE_LIMITS_DEG_S[a] for a in ACTION_SURFACES]) * dt
        self.controls = ControlDerivativeTable(m)
        # Thrust along body x split on the nozzles: moment = T * (0, mean z, -mean y) (lbf ft).
        arm = m.nozzles_from_cg_ft.mean(axis=0)
        self._thrust_arm = np.array([0.0, arm[2], -arm[1]])
        self._ref = np.array([m.span_ft, m.chord_ft, m.span_ft]) * m.wing_area_ft2
        self._thrust_key = (math.nan, math.nan)
        self._thrust = 0.0
        self.reset()

    def _control_derivatives(self, s) -> np.ndarray:
        """Control derivatives for the hedge, refreshed when alpha or Mach have moved by more
        than 0.2 deg or 0.005 (they vary slowly; the lookup is a noticeable per-step cost)."""
        a, m = math.degrees(s.alpha), s.mach
        ka, km = self._b_key
        if not (abs(a - ka) <= 0.2 and abs(m - km) <= 0.005):
            self._b = self.controls.b(a, m)
            self._b_key = (a, m)
        return self._b

    def _thrust_at(self, mach: float, altitude_ft: float) -> float:
        """Thrust (lbf) at the CAS's throttle, refreshed when Mach or altitude have moved by
        more than 0.002 or 20 ft (it varies slowly; the table lookup is the costly part)."""
        km, kh = self._thrust_key
        if not (abs(mach - km) <= 0.002 and abs(altitude_ft - kh) <= 20.0):
            self._thrust = float(self.model.thrust_lbf(mach, altitude_ft, self.config.cas.throttle))
            self._thrust_key = (mach, altitude_ft)
        return self._thrust

    def reset(self) -> None:
        self._b_key = (math.nan, math.nan)
        self._thrust_key = (math.nan, math.nan)
        self.cas.reset()
        if self.nn2 is not None:
            self.nn2.reset()
        self._last = None
        self._diagnostics = None

    def _step(self, obs: np.ndarray) -> np.ndarray:
        cfg = self.config
        m = self.model
        s = signals_from_observation(obs, _IDX)
        x, x_c, xdot_c, xddot_c = self.cas.update(s)
        t_euler = self.cas.t
        xdot = t_euler @ s.omega
        tdot_omega = euler_rate_matrix_dot(x[0], x[1], xdot[0], xdot[1]) @ s.omega
        e = np.asarray(wrap_pi(x_c - x))
        e_dot = xdot_c - xdot
        v = xddot_c + self.kp * e + self.kd * e_dot
        if self.nn2 is not None:
            u_ad, beta, nn2_info = self.nn2.output(s.mach, s.alpha, s.altitude_ft, v)
        else:
            u_ad, beta, nn2_info = np.zeros(3), None, None
        u = v - u_ad
        p, q, r = s.omega
        thrust_moment = self._thrust_arm * self._thrust_at(s.mach, s.altitude_ft)
        w = s.omega
        jw = self._j @ w
        gyro = np.array(
            [w[1] * jw[2] - w[2] * jw[1], w[2] * jw[0] - w[0] * jw[2], w[0] * jw[1] - w[1] * jw[0]]
        )
        qs_ref = s.qbar_psf * self._ref

        def required(pseudo: np.ndarray) -> np.ndarray:
            """Moment coefficients the surfaces must add about the CG for Euler-angle
            accelerations ``pseudo`` (Euler's equations, as
            ``F18Model.required_moment_coefficients``)."""
            wdot = body_accel_from_euler_accel(pseudo, w, x[0], x[1], tdot_omega)
            return (self._j @ wdot + gyro - thrust_moment) / qs_ref

        c_req = required(u)
        exact = None
        lin = None
        if cfg.inverse == "exact" or cfg.exact_alongside:
            lin = control_linearization(
                m, alpha_deg=math.degrees(s.alpha), beta_deg=math.degrees(s.beta), mach=s.mach,
                p_rad_s=p, q_rad_s=q, r_rad_s=r, qbar_psf=s.qbar_psf, vt_fps=s.vt_fps,
            )  # fmt: skip
            exact = exact_deflections(*lin, required(v) if self.nn2 is not None else c_req)
        nn1_d = None
        if cfg.inverse == "nn1":
            nn1_d = self.nn1.deflections_one(
                math.degrees(s.alpha), s.mach, s.altitude_ft, p, q, r, c_req
            )
            d = nn1_d
        else:
            d = exact_deflections(*lin, c_req)
        if not np.all(np.isfinite(d)):
            raise FloatingPointError(
                f"{self.name}: non-finite deflections {d} (inverse diverged at Mach "
                f"{s.mach:.3f}, alpha {math.degrees(s.alpha):.1f} deg)"
            )
        d_des = d
        d = np.minimum(np.maximum(d, _TRAVEL[:, 0]), _TRAVEL[:, 1])
        if cfg.hedging:
            act = obs[_ACT_IDX]
            step = np.minimum(np.maximum((d - act) * self._lag_dt, -self._rate_dt), self._rate_dt)
            shortfall = d_des - (act + step)  # deg the surfaces will not reach this step
            b = lin[1] if lin is not None else self._control_derivatives(s)
            dm = qs_ref * (b @ shortfall)  # lbf ft
            self.cas.hedge(t_euler @ (self._j_inv @ dm))
        if self.nn2 is not None:
            self.nn2.update(cfg.cas.dt_s, e, e_dot, beta, self.kp, self.kd)
        self._last = (v, u, u_ad, nn2_info, d, nn1_d, exact, e, self.cas.omega_c, self.cas.nz_m)
        self._diagnostics = None
        return ((d - _CENTER) / _HALF).astype(np.float32)

    @property
    def diagnostics(self) -> dict[str, Any]:
        """Internals of the last step (built on first access): pseudo-controls ``v`` and ``u``
        and ``u_ad`` (rad/s^2, phi/theta/psi channels), ``nn2_weight_norms``,
        ``nn2_converged``, the applied ``deflections_deg``, ``nn1_deflections_deg`` and
        ``exact_deflections_deg`` (left stab, right stab, rudder), ``attitude_error_rad``,
        ``omega_cmd_rad_s`` and ``nz_ref_g``. Empty before the first step."""
        if self._diagnostics is None:
            if self._last is None:
                self._diagnostics = {}
            else:
                v, u, u_ad, nn2_info, d, nn1_d, exact, e, omega_c, nz_m = self._last
                self._diagnostics = {
                    "v": v,
                    "u": u,
                    "u_ad": np.array(u_ad, dtype=float),
                    "nn2_weight_norms": None if self.nn2 is None else self.nn2.weight_norms,
                    "nn2_converged": None if nn2_info is None else nn2_info["converged"],
                    "deflections_deg": d,
                    "nn1_deflections_deg": nn1_d,
                    "exact_deflections_deg": exact,
                    "attitude_error_rad": e,
                    "omega_cmd_rad_s": omega_c,
                    "nz_ref_g": nz_m,
                }
        return self._diagnostics
