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
    D2R,
    CASConfig,
    CommandAugmentation,
    body_accel_values,
    euler_rate_dot_values,
)
from agents.ndi import control_linearization, exact_deflections
from agents.nn1 import NN1
from agents.nn2 import NN2, NN2Config
from agents.policy import StatefulPolicy
from nnfc_gym.env import ACTION_SURFACES, OBS_FIELDS
from nnfc_gym.plant import SURFACE_LIMITS_DEG, SURFACE_RATE_LIMITS_DEG_S, F18Model, flight_condition
from nnfc_gym.plant.atmosphere import sound_speed_fps

_IDX = {name: i for i, name in enumerate(OBS_FIELDS)}
_TRAVEL = np.array([SURFACE_LIMITS_DEG[s] for s in ACTION_SURFACES])
_CENTER = _TRAVEL.mean(axis=1)
_HALF = (_TRAVEL[:, 1] - _TRAVEL[:, 0]) / 2.0
STAB_LAG_RAD_S = 30.0
RUDDER_LAG_RAD_S = 40.0
"""Bandwidths of the plant's actuators (``systems/f18-fcs.xml``), for hedging."""
_ACT_IDX = [_IDX["left_stab_deg"], _IDX["right_stab_deg"], _IDX["rudder_deg"]]
# The per-step path: observation indices and the travel as floats.
_OBS_SHAPE = (len(OBS_FIELDS),)
_PCMD, _NZCMD, _NZ = _IDX["p_cmd_deg_s"], _IDX["nz_cmd_g"], _IDX["nz_g"]
_P, _Q, _R = _IDX["p_deg_s"], _IDX["q_deg_s"], _IDX["r_deg_s"]
_ALPHA, _BETA = _IDX["alpha_deg"], _IDX["beta_deg"]
_PHI, _THETA = _IDX["phi_deg"], _IDX["theta_deg"]
_SINPSI, _COSPSI = _IDX["sin_psi"], _IDX["cos_psi"]
_MACH, _ALT, _QBAR = _IDX["mach"], _IDX["altitude_ft"], _IDX["qbar_psf"]
_LS, _RS, _RUD = _ACT_IDX
_TRAVEL_T = tuple(tuple(row) for row in _TRAVEL.tolist())
_CENTER_T, _HALF_T = tuple(_CENTER.tolist()), tuple(_HALF.tolist())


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
        self._lag_rate = (tuple(self._lag_dt.tolist()), tuple(self._rate_dt.tolist()))
        self._gains = (tuple(self.kp.tolist()), tuple(self.kd.tolist()))
        self.controls = ControlDerivativeTable(m)
        # Thrust along body x split on the nozzles: moment = T * (0, mean z, -mean y) (lbf ft).
        arm = m.nozzles_from_cg_ft.mean(axis=0)
        self._thrust_arm = tuple(np.array([0.0, arm[2], -arm[1]]).tolist())
        self._ref = tuple((np.array([m.span_ft, m.chord_ft, m.span_ft]) * m.wing_area_ft2).tolist())
        self._thrust_key = (math.nan, math.nan)
        self._thrust = 0.0
        self.reset()

    def _control_derivatives(self, alpha_rad: float, mach: float) -> np.ndarray:
        """Control derivatives for the hedge, refreshed when alpha or Mach have moved by more
        than 0.2 deg or 0.005 (they vary slowly; the lookup is a noticeable per-step cost)."""
        a, m = math.degrees(alpha_rad), mach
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

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        """Action in [-1, 1]^3 for one observation (SB3 signature; see
        :meth:`StatefulPolicy.predict`). The common case (one finite float observation, no
        ``episode_start``) skips the array checks; everything else takes the general path."""
        if (
            episode_start is None
            and type(observation) is np.ndarray
            and observation.shape == _OBS_SHAPE
            and observation.dtype.kind == "f"
        ):
            o = observation.tolist()
            if math.isfinite(sum(o)):  # NaN and inf propagate; finite floats cannot overflow
                return self._step_values(o), state
        return super().predict(observation, state, episode_start, deterministic)

    def _step(self, obs: np.ndarray) -> np.ndarray:
        return self._step_values(obs.tolist())

    def _step_values(self, o: list[float]) -> np.ndarray:
        """One control step (Fig. 4) on the observation as floats; returns the action.

        Plain floats throughout, except the 3x3 matrix-vector products, which stay numpy's so
        that every value equals the one the array functions of :mod:`agents.cas` give."""
        cfg = self.config
        arr = np.array
        p, q, r = o[_P] * D2R, o[_Q] * D2R, o[_R] * D2R
        alpha, beta = o[_ALPHA] * D2R, o[_BETA] * D2R
        phi, theta = o[_PHI] * D2R, o[_THETA] * D2R
        mach, alt, qbar = o[_MACH], o[_ALT], o[_QBAR]
        vt = mach * sound_speed_fps(alt)
        cas = self.cas
        x, x_c, xdot_c, xddot_c = cas.advance(
            o[_PCMD] * D2R, o[_NZCMD], p, q, r, alpha, beta, phi, theta,
            math.atan2(o[_SINPSI], o[_COSPSI]), o[_NZ], mach, qbar, vt,
        )  # fmt: skip
        t_euler = cas.t
        sp, cp, st, ct, tt = cas.trig
        w = arr((p, q, r))
        xd0, xd1, xd2 = t_euler.dot(w).tolist()
        tdot = arr(euler_rate_dot_values(sp, cp, st, ct, tt, xd0, xd1)).reshape(3, 3)
        tw0, tw1, tw2 = tdot.dot(w).tolist()
        # PD law (Eqs. 7-8) on e = x_c - x, wrapped to [-pi, pi) as wrap_pi
        two_pi = 2.0 * math.pi
        e = (
            (x_c[0] - x[0] + math.pi) % two_pi - math.pi,
            (x_c[1] - x[1] + math.pi) % two_pi - math.pi,
            (x_c[2] - x[2] + math.pi) % two_pi - math.pi,
        )
        e_dot = (xdot_c[0] - xd0, xdot_c[1] - xd1, xdot_c[2] - xd2)
        (kp0, kp1, kp2), (kd0, kd1, kd2) = self._gains
        v = (
            xddot_c[0] + kp0 * e[0] + kd0 * e_dot[0],
            xddot_c[1] + kp1 * e[1] + kd1 * e_dot[1],
            xddot_c[2] + kp2 * e[2] + kd2 * e_dot[2],
        )
        nn2 = self.nn2
        if nn2 is not None:
            u_ad, converged = nn2.output_values(mach, alpha, alt, *v)
        else:
            u_ad, converged = (0.0, 0.0, 0.0), None
        u = (v[0] - u_ad[0], v[1] - u_ad[1], v[2] - u_ad[2])
        thrust = self._thrust_at(mach, alt)
        a0, a1, a2 = self._thrust_arm
        tm = (a0 * thrust, a1 * thrust, a2 * thrust)
        j = self._j
        jw0, jw1, jw2 = j.dot(w).tolist()
        gyro = (q * jw2 - r * jw1, r * jw0 - p * jw2, p * jw1 - q * jw0)
        f0, f1, f2 = self._ref
        qs_ref = (qbar * f0, qbar * f1, qbar * f2)

        def required(pseudo: tuple[float, float, float]) -> tuple[float, float, float]:
            """Moment coefficients the surfaces must add about the CG for Euler-angle
            accelerations ``pseudo`` (Euler's equations, as
            ``F18Model.required_moment_coefficients``)."""
            wdot = body_accel_values(
                pseudo[0] - tw0, pseudo[1] - tw1, pseudo[2] - tw2, sp, cp, st, ct
            )
            m0, m1, m2 = j.dot(arr(wdot)).tolist()
            return (
                (m0 + gyro[0] - tm[0]) / qs_ref[0],
                (m1 + gyro[1] - tm[1]) / qs_ref[1],
                (m2 + gyro[2] - tm[2]) / qs_ref[2],
            )

        c_req = required(u)
        exact = None
        lin = None
        if cfg.inverse == "exact" or cfg.exact_alongside:
            lin = control_linearization(
                self.model, alpha_deg=math.degrees(alpha), beta_deg=math.degrees(beta),
                mach=mach, p_rad_s=p, q_rad_s=q, r_rad_s=r, qbar_psf=qbar, vt_fps=vt,
            )  # fmt: skip
            exact = exact_deflections(*lin, arr(required(v) if nn2 is not None else c_req))
        nn1_d = None
        if cfg.inverse == "nn1":
            d = nn1_d = self.nn1.deflections_values(math.degrees(alpha), mach, alt, p, q, r, *c_req)
        else:
            d = tuple(exact_deflections(*lin, arr(c_req)).tolist())
        if not (math.isfinite(d[0]) and math.isfinite(d[1]) and math.isfinite(d[2])):
            raise FloatingPointError(
                f"{self.name}: non-finite deflections {arr(d)} (inverse diverged at Mach "
                f"{mach:.3f}, alpha {math.degrees(alpha):.1f} deg)"
            )
        (lo0, hi0), (lo1, hi1), (lo2, hi2) = _TRAVEL_T
        d_des = d
        d = (min(max(d[0], lo0), hi0), min(max(d[1], lo1), hi1), min(max(d[2], lo2), hi2))
        if cfg.hedging:
            (g0, g1, g2), (s0, s1, s2) = self._lag_rate
            act0, act1, act2 = o[_LS], o[_RS], o[_RUD]
            st0 = min(max((d[0] - act0) * g0, -s0), s0)
            st1 = min(max((d[1] - act1) * g1, -s1), s1)
            st2 = min(max((d[2] - act2) * g2, -s2), s2)
            # deg the surfaces will not reach this step
            shortfall = (d_des[0] - (act0 + st0), d_des[1] - (act1 + st1), d_des[2] - (act2 + st2))
            b = lin[1] if lin is not None else self._control_derivatives(alpha, mach)
            b0, b1, b2 = b.dot(arr(shortfall)).tolist()
            dm = arr((qs_ref[0] * b0, qs_ref[1] * b1, qs_ref[2] * b2))  # lbf ft
            cas.hedge_values(*t_euler.dot(self._j_inv.dot(dm)).tolist())
        if nn2 is not None:
            nn2.update_values(cfg.cas.dt_s, e, e_dot, self.kp, self.kd)
        self._last = (v, u, u_ad, converged, d, nn1_d, exact, e, cas._omega_c, cas.nz_m)
        self._diagnostics = None
        (c0, c1, c2), (h0, h1, h2) = _CENTER_T, _HALF_T
        return arr(((d[0] - c0) / h0, (d[1] - c1) / h1, (d[2] - c2) / h2), dtype=np.float32)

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
                }
        return self._diagnostics
