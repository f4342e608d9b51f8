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

from agents.cas import D2R, CASConfig, CommandAugmentation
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


def _required_coefficients(
    xddot: tuple[float, float, float],
    tdot_w: tuple[float, float, float],
    trig: tuple[float, float, float, float, float],
    j: tuple[float, ...],
    bias: tuple[float, float, float],
    qs: tuple[float, float, float],
) -> tuple[float, float, float]:
    """Moment coefficients the surfaces must add about the CG for Euler-angle accelerations
    ``xddot`` (rad/s^2), as ``F18Model.required_moment_coefficients`` in floats: body
    accelerations ``w' = T^-1 (x'' - T' w)`` (:func:`agents.cas.body_accel_values`), then
    ``(J w' + bias) / qs`` with ``J`` row by row (slug ft^2), ``bias = w x (J w) - M_thrust``
    (lbf ft) and ``qs = qbar S (b, c, b)`` (lbf ft)."""
    sp, cp, st, ct, _ = trig
    b0, b1, b2 = xddot[0] - tdot_w[0], xddot[1] - tdot_w[1], xddot[2] - tdot_w[2]
    w0, w1, w2 = b0 - st * b2, cp * b1 + sp * ct * b2, -sp * b1 + cp * ct * b2
    j00, j01, j02, j10, j11, j12, j20, j21, j22 = j
    return (
        (j00 * w0 + j01 * w1 + j02 * w2 + bias[0]) / qs[0],
        (j10 * w0 + j11 * w1 + j12 * w2 + bias[1]) / qs[1],
        (j20 * w0 + j21 * w1 + j22 * w2 + bias[2]) / qs[2],
    )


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

    def b_values(self, alpha_deg: float, mach: float) -> tuple[float, ...]:
        """:meth:`b` row by row (9 floats, per deg) in plain floats: the same arithmetic
        element by element (the per-step path)."""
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
        self._j_t = tuple(self._j.ravel().tolist())  # row by row, for the per-step path
        self._j_inv_t = tuple(self._j_inv.ravel().tolist())
        # read-only copies: NN2 caches its Eq. 24 P entries for the same read-only gain arrays
        self._kp_ro, self._kd_ro = self.kp.copy(), self.kd.copy()
        self._kp_ro.setflags(write=False)
        self._kd_ro.setflags(write=False)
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
        self._thrust_fn = m.thrust_function(self.config.cas.throttle)
        self._gaussians = self._shared_gaussians()
        self.reset()

    def _shared_gaussians(self) -> tuple | None:
        """With NN2 and NN1 both in the loop, their Gaussians (NN2's 21 in Mach, Eq. 30; NN1's
        49 units in (alpha, Mach) and its constant unit, Eqs. 26-28) are evaluated together
        each step: one product of their exponent quadratics with ``(1, dM, dM^2, da, da^2)``
        and one ``exp`` (:func:`agents.basis.gaussian_exponent_coeffs`). Returns
        ``(Q, buffer, NN2's phi view, NN1's units view, origins, NN1, NN2)`` or None."""
        nn1, nn2 = self.nn1, self.nn2
        if nn2 is None or nn1 is None or self.config.inverse != "nn1":
            return None
        alpha0, mach0 = nn1._origin
        if nn2._mach_origin != mach0:
            return None
        q2 = nn2._phi_q  # (n, 3): (1, dM, dM^2)
        q1 = nn1._units_q[:, [0, 3, 4, 1, 2]]  # (N + 1, 5): (1, da, da^2, dM, dM^2) reordered
        q = np.vstack([np.column_stack([q2, np.zeros((len(q2), 2))]), q1])
        g = np.empty(len(q))
        return q, g, g[: len(q2)].reshape(-1, 1), g[len(q2) :], (alpha0, mach0), nn1, nn2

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

        Plain floats throughout, the 3x3 products (``T w``, ``T' w``, ``J w``, ``J w'``,
        ``J^-1``, the control derivatives) included; equal to the array functions of
        :mod:`agents.cas` and ``F18Model.required_moment_coefficients`` to rounding."""
        cfg = self.config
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
        t_rows = cas.t_rows
        _, t01, t02, _, t11, t12, _, t21, t22 = t_rows
        trig = sp, cp, st, ct, tt = cas.trig
        # Euler rates x' = T w, then T' w with T' = euler_rate_dot_values(..., x'_0, x'_1)
        xd0, xd1, xd2 = p + t01 * q + t02 * r, t11 * q + t12 * r, t21 * q + t22 * r
        sec2 = 1.0 / (ct * ct)
        tw = (
            (cp * tt * xd0 + sp * sec2 * xd1) * q + (-sp * tt * xd0 + cp * sec2 * xd1) * r,
            -sp * xd0 * q - cp * xd0 * r,
            ((cp * xd0 + sp * st * xd1 / ct) / ct) * q
            + ((-sp * xd0 + cp * st * xd1 / ct) / ct) * r,
        )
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
        gs = self._gaussians
        if gs is not None and (gs[5] is not self.nn1 or gs[6] is not nn2):  # replaced
            gs = self._gaussians = self._shared_gaussians()
        if gs is not None:  # NN2's and NN1's Gaussians in one pass (see _shared_gaussians)
            q_g, g, nn2_phi, nn1_units, (alpha0, mach0), _, _ = gs
            dm, da = mach - mach0, math.degrees(alpha) - alpha0
            np.dot(q_g, (1.0, dm, dm * dm, da, da * da), out=g)
            np.exp(g, out=g)
            u_ad, converged = nn2._output_from_phi(nn2_phi, alpha, alt, *v)
        elif nn2 is not None:
            u_ad, converged = nn2.output_values(mach, alpha, alt, *v)
        else:
            u_ad, converged = (0.0, 0.0, 0.0), None
        u = (v[0] - u_ad[0], v[1] - u_ad[1], v[2] - u_ad[2])
        # Euler's equations about the CG: J w' + w x (J w) - thrust moment, per qbar S (b, c, b)
        thrust = self._thrust_at(mach, alt)
        a0, a1, a2 = self._thrust_arm
        j00, j01, j02, j10, j11, j12, j20, j21, j22 = self._j_t
        jw0, jw1, jw2 = (
            j00 * p + j01 * q + j02 * r,
            j10 * p + j11 * q + j12 * r,
            j20 * p + j21 * q + j22 * r,
        )
        f0, f1, f2 = self._ref
        qs = (qbar * f0, qbar * f1, qbar * f2)
        bias = (
            q * jw2 - r * jw1 - a0 * thrust,
            r * jw0 - p * jw2 - a1 * thrust,
            p * jw1 - q * jw0 - a2 * thrust,
        )
        c_req = _required_coefficients(u, tw, trig, self._j_t, bias, qs)
        exact = None
        lin = None
        if cfg.inverse == "exact" or cfg.exact_alongside:
            lin = control_linearization(
                self.model, alpha_deg=math.degrees(alpha), beta_deg=math.degrees(beta),
                mach=mach, p_rad_s=p, q_rad_s=q, r_rad_s=r, qbar_psf=qbar, vt_fps=vt,
            )  # fmt: skip
            c_v = c_req if nn2 is None else _required_coefficients(v, tw, trig, self._j_t, bias, qs)
            exact = exact_deflections(*lin, np.array(c_v))
        nn1_d = None
        if gs is not None:
            d = nn1_d = self.nn1._deflections_from_units(nn1_units, alt, p, q, r, *c_req)
        elif cfg.inverse == "nn1":
            d = nn1_d = self.nn1.deflections_values(math.degrees(alpha), mach, alt, p, q, r, *c_req)
        elif nn2 is None:  # exact inverse of u = v: the diagnostics' exact inversion is it
            d = tuple(exact.tolist())
        else:
            d = tuple(exact_deflections(*lin, np.array(c_req)).tolist())
        if not (math.isfinite(d[0]) and math.isfinite(d[1]) and math.isfinite(d[2])):
            raise FloatingPointError(
                f"{self.name}: non-finite deflections {np.array(d)} (inverse diverged at Mach "
                f"{mach:.3f}, alpha {math.degrees(alpha):.1f} deg)"
            )
        (lo0, hi0), (lo1, hi1), (lo2, hi2) = _TRAVEL_T
        d_des = d
        d0, d1, d2 = d  # clipped to the travel (finite, so the same as min(max(...)))
        d = (
            lo0 if d0 < lo0 else (hi0 if d0 > hi0 else d0),
            lo1 if d1 < lo1 else (hi1 if d1 > hi1 else d1),
            lo2 if d2 < lo2 else (hi2 if d2 > hi2 else d2),
        )
        if cfg.hedging:
            (g0, g1, g2), (s0, s1, s2) = self._lag_rate
            act0, act1, act2 = o[_LS], o[_RS], o[_RUD]
            # this step's travel: the lag's, clipped to the rate limit
            st0, st1, st2 = (d[0] - act0) * g0, (d[1] - act1) * g1, (d[2] - act2) * g2
            st0 = -s0 if st0 < -s0 else (s0 if st0 > s0 else st0)
            st1 = -s1 if st1 < -s1 else (s1 if st1 > s1 else st1)
            st2 = -s2 if st2 < -s2 else (s2 if st2 > s2 else st2)
            # deg the surfaces will not reach this step
            sf0, sf1, sf2 = (
                d_des[0] - (act0 + st0),
                d_des[1] - (act1 + st1),
                d_des[2] - (act2 + st2),
            )
            b = (
                tuple(lin[1].ravel().tolist())
                if lin is not None
                else self._control_derivatives(alpha, mach)
            )
            b00, b01, b02, b10, b11, b12, b20, b21, b22 = b
            # moment shortfall (lbf ft) -> body accelerations J^-1 dm -> Euler accelerations T .
            m0 = qs[0] * (b00 * sf0 + b01 * sf1 + b02 * sf2)
            m1 = qs[1] * (b10 * sf0 + b11 * sf1 + b12 * sf2)
            m2 = qs[2] * (b20 * sf0 + b21 * sf1 + b22 * sf2)
            i00, i01, i02, i10, i11, i12, i20, i21, i22 = self._j_inv_t
            w0, w1, w2 = (
                i00 * m0 + i01 * m1 + i02 * m2,
                i10 * m0 + i11 * m1 + i12 * m2,
                i20 * m0 + i21 * m1 + i22 * m2,
            )
            cas.hedge_values(w0 + t01 * w1 + t02 * w2, t11 * w1 + t12 * w2, t21 * w1 + t22 * w2)
        if nn2 is not None:
            nn2.update_values(cfg.cas.dt_s, e, e_dot, self._kp_ro, self._kd_ro)
        self._last = (v, u, u_ad, converged, d, nn1_d, exact, e, cas._omega_c, cas.nz_m)
        self._diagnostics = None
        (c0, c1, c2), (h0, h1, h2) = _CENTER_T, _HALF_T
        return np.array(((d[0] - c0) / h0, (d[1] - c1) / h1, (d[2] - c2) / h2), dtype=np.float32)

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
