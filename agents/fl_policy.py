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
    euler_rate_matrix,
    signals_from_observation,
    wrap_pi,
)
from agents.ndi import control_linearization, exact_deflections
from agents.nn1 import NN1
from agents.nn2 import NN2, NN2Config
from nnfc_gym.env import ACTION_SURFACES, OBS_FIELDS
from nnfc_gym.plant import SURFACE_LIMITS_DEG, F18Model

_IDX = {name: i for i, name in enumerate(OBS_FIELDS)}
_TRAVEL = np.array([SURFACE_LIMITS_DEG[s] for s in ACTION_SURFACES])
_CENTER = _TRAVEL.mean(axis=1)
_HALF = (_TRAVEL[:, 1] - _TRAVEL[:, 0]) / 2.0


@dataclass(frozen=True)
class FLConfig:
    """Which inverse, whether NN2 adapts, and the CAS and NN2 settings."""

    inverse: Literal["nn1", "exact"] = "nn1"
    adapt: bool = True
    cas: CASConfig = field(default_factory=CASConfig)
    nn2: NN2Config = field(default_factory=NN2Config)
    exact_alongside: bool = True
    """Also compute the exact inversion of ``v`` each step (diagnostics, Figs. 8-9)."""


class FeedbackLinearizingPolicy:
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
        self.diagnostics: dict[str, Any] = {}
        self.reset()

    def reset(self) -> None:
        self.cas.reset()
        if self.nn2 is not None:
            self.nn2.reset()
        self.diagnostics = {}

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        """Action in [-1, 1]^3 for one observation (a batch of one is accepted too)."""
        obs = np.asarray(observation, dtype=float)
        batched = obs.ndim == 2
        if batched:
            if obs.shape[0] != 1:
                raise ValueError("this policy is stateful: give one observation at a time")
            obs = obs[0]
        if episode_start is not None and bool(np.asarray(episode_start).ravel()[0]):
            self.reset()
        if not np.all(np.isfinite(obs)):
            bad = [OBS_FIELDS[i] for i in np.flatnonzero(~np.isfinite(obs))]
            raise ValueError(f"non-finite observation entries: {bad}")
        action = self._step(obs)
        return (action[None, :] if batched else action), state

    def _step(self, obs: np.ndarray) -> np.ndarray:
        cfg = self.config
        m = self.model
        s = signals_from_observation(obs, _IDX)
        x, x_c, xdot_c, xddot_c = self.cas.update(s)
        xdot = euler_rate_matrix(x[0], x[1]) @ s.omega
        e = np.asarray(wrap_pi(x_c - x))
        e_dot = xdot_c - xdot
        v = xddot_c + self.kp * e + self.kd * e_dot
        if self.nn2 is not None:
            u_ad, beta, nn2_info = self.nn2.output(s.mach, s.alpha, s.altitude_ft, v)
        else:
            u_ad, beta, nn2_info = np.zeros(3), None, None
        u = v - u_ad
        p, q, r = s.omega
        thrust = float(m.thrust_lbf(s.mach, s.altitude_ft, cfg.cas.throttle))

        def required(pseudo: np.ndarray) -> np.ndarray:
            wdot = body_accel_from_euler_accel(pseudo, s.omega, x[0], x[1])
            return m.required_moment_coefficients(wdot, p, q, r, s.qbar_psf, thrust)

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
            nn1_d = self.nn1.deflections(
                alpha_deg=math.degrees(s.alpha), mach=s.mach, altitude_ft=s.altitude_ft,
                p_rad_s=p, q_rad_s=q, r_rad_s=r, c_required=c_req,
            )  # fmt: skip
            d = nn1_d
        else:
            d = exact_deflections(*lin, c_req)
        d = np.clip(d, _TRAVEL[:, 0], _TRAVEL[:, 1])
        if self.nn2 is not None:
            self.nn2.update(cfg.cas.dt_s, e, e_dot, beta, self.kp, self.kd)
        self.diagnostics = {
            "v": v,
            "u": u,
            "u_ad": np.array(u_ad, dtype=float),
            "nn2_weight_norms": None if self.nn2 is None else self.nn2.weight_norms,
            "nn2_converged": None if nn2_info is None else nn2_info["converged"],
            "deflections_deg": d,
            "nn1_deflections_deg": nn1_d,
            "exact_deflections_deg": exact,
            "attitude_error_rad": e,
            "omega_cmd_rad_s": self.cas.omega_c.copy(),
            "nz_ref_g": self.cas.nz_m,
        }
        return ((d - _CENTER) / _HALF).astype(np.float32)
