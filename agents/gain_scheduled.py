"""``gain-scheduled``: the classical baseline, a linear CAS designed by LQR on linearizations
of the plant and scheduled in Mach and altitude.

Design points
-------------
Wings-level, constant-altitude trim (:func:`nnfc_gym.plant.trim_level_flight`) at full
throttle (the scenarios' fixed throttle; lift and pitching moment balanced, as the env trims)
on a Mach x altitude grid (:data:`MACH_GRID` x :data:`ALTITUDE_GRID_FT`); a point where no
trim exists (e.g. Mach 0.3 at 40,000 ft) takes the gains of the nearest trimmed Mach at the
same altitude (listed under ``filled`` in the record). Sea level is represented by 1,000 ft
(at 0 ft the gear touches the runway and no flying trim exists).

Linearization (JSBSim itself)
-----------------------------
At each point the 6-DOF rigid-body state ``x = (V ft/s, alpha, beta deg, p, q, r deg/s,
phi, theta deg)`` and the controls ``u = (de, da, dr)`` deg (symmetric stabilator
``de = (left + right) / 2``, differential ``da = (left - right) / 2``, rudder) are perturbed
one at a time, +/- a small step, through :meth:`F18Plant.set_initial_condition` (V via Mach,
alpha, theta via gamma, the symmetric stabilator) plus the ``ic/`` properties it leaves at zero
(beta, phi, p, q, r) and the individual surface commands; JSBSim's own body accelerations
(``accelerations/{u,v,w}dot-ft_sec2``, ``{p,q,r}dot-rad_sec2``) and ``accelerations/Nz`` at
each perturbed initial condition give ``x' = f(x, u)`` and ``nz``. Each evaluation is repeated
so that JSBSim's alpha-dot (which feeds the ``CLadot``/``Cmadot`` terms, and which JSBSim
computes from the previous evaluation's accelerations) has converged, so the derivatives are
those of the implicit alpha-dot dynamics. ``A, B, C_nz, D_nz`` are the least-squares fit of
the differences to the *realized* perturbations (read back from JSBSim). Six passes per
evaluation suffice: twelve give the same derivatives to 1e-6.

Controller structure (all angles deg, rates deg/s, load factor g, time s)
-------------------------------------------------------------------------
*Pitch* (symmetric stabilator) tracks ``nz`` with integral action. Design model: the
short-period part of ``A, B`` (alpha, q), the stabilator actuator ``de' = 30 (de_c - de)``
(rad/s bandwidth of ``systems/f18-fcs.xml``), written in the coordinates
``(dnz, q, dde)`` (``dnz = C_nz dx + D_nz du``, the measured load factor replaces alpha), and
the integrator ``z_n' = nz_ref - nz``. LQR (``scipy.linalg.solve_continuous_are``) gives
``K_pitch`` (1 x 4). The steady state of the design model for a load-factor increment,
``(x_ss, u_ss) = (N_x, N_u) dnz_ref``, gives the command feedforward::

    de_c = de_trim + N_u dnz_ref - K_x (x - lambda_p N_x dnz_ref) - K_z z_n

with ``dnz = nz - nz_trim``, ``dde = de - de_trim`` (``de_trim``: the scheduled trim
stabilator, the trim deflection feedforward). ``lambda_p`` (:attr:`GSConfig.pitch_feedforward`,
0.3) is the fraction of the state feedforward used: with all of it (1) the proportional kick is
about 14 deg/g, the zero it puts at ``-K_z / F`` is slower than the integrator's pole and the
linear step overshoots ~17% even behind the prefilter; with 0.3 it does not overshoot and
the rest of the command is carried by ``N_u`` and the integrator. The q entry of
``x - x_ss`` also subtracts the pitch rate a steady banked turn needs beyond the wings-level
one, ``(g/V)(1 - cos(theta) cos(phi))`` (turn compensation; zero at the design points).

*Roll and yaw* (differential stabilator and rudder together) track ``p`` and hold ``beta = 0``
with one integrator each. Design model: ``(beta, p, r)`` rows of ``A, B`` with the
differential-stabilator (30 rad/s) and rudder (40 rad/s) actuators, ``r`` replaced by the
yaw rate beyond the beta-neutral one, ``r_s = r - p tan(alpha_0)``, and the integrators
``z_p' = p_ref - p``, ``z_b' = 0 - beta``. In these coordinates the gravity term of beta-dot
cancels against the coordinated-turn part of ``r``, so phi leaves the design model; in flight
``r_s = r - p tan(alpha) - (g/V) cos(theta) sin(phi) / cos(alpha)`` (the coordinated-turn rate
of :mod:`agents.cas`, equal to ``r - p tan(alpha_0)`` at the design point). LQR gives
``K_lat`` (2 x 7), and the steady state for ``(p, beta) = (p_ref, 0)`` gives ``N_x, N_u``::

    (da_c, dr_c) = N_u p_ref - K_x (x - lambda_l N_x p_ref) - K_z (z_p, z_b)

with ``lambda_l`` = :attr:`GSConfig.lateral_feedforward` (0.4, chosen as ``lambda_p``).

*Commands*: ``nz_ref`` and ``p_ref`` are first-order prefilters of the pilot's commands
(:attr:`GSConfig.nz_prefilter_s`, :attr:`GSConfig.p_prefilter_s`), so a 4 g step does not
just saturate the 40 deg/s stabilators. *Output*: ``left = de_c + da_c``,
``right = de_c - da_c``, ``rudder = dr_c``, within travel (pitch before roll on the
stabilators, :func:`agents.allocation.stab_pitch_priority`), mapped linearly onto the env's
action ``[-1, 1]^3``. *Anti-windup*: an integrator step that would push its own channel
further beyond travel is not taken: the pitch integrator is judged on the symmetric
stabilator part the allocation cut, the two lateral ones (held together) on the differential
part and the rudder.

Weights (:class:`DesignWeights`, Bryson's rule, the same at every point): pitch
``dnz`` 0.5 g, ``q`` 10 deg/s, ``z_n`` 0.25 g s, stabilator command 4 deg; lateral ``beta``
0.5 deg, ``p`` 10 deg/s, ``r_s`` 5 deg/s, ``z_p`` 1 deg, ``z_b`` 0.5 deg s, differential
stabilator 4 deg, rudder 8 deg (actuator states unweighted). At Mach 0.6, 10,000 ft the
open-loop short period is 1.74 rad/s, zeta 0.53, the dutch roll 1.99 rad/s, zeta 0.14, roll
mode -2.66 1/s; the closed-loop pitch poles are -1.99, -4.49 +/- 2.59j and -32.5 (actuator),
the lateral ones -0.99, -4.35 +/- 3.93j, -7.46 +/- 4.99j, -29.2, -39.7. The linear steps
(:func:`closed_loop_step`, with the prefilters) then settle to 1% in 2.7 s (nz, no overshoot)
and 0.73 s (p, 2.3% overshoot). With fixed weights the pitch loop is slower and less damped
where control power is low (the record's ``linear_step``: Mach <= 0.4 above 20,000 ft and
Mach 0.5 at 40,000 ft overshoot 3-30%), outside the scenarios' envelope.

Gains are designed continuous-time; the integrators and prefilters are integrated by forward
Euler at ``dt_s`` (the env's control step). Every scheduled quantity (trims, gains,
feedforward matrices) is interpolated bilinearly in Mach and altitude; outside the grid the
nearest edge is held.

Regenerate the shipped table with ``python -m agents.gain_scheduled --design`` (about 12 s):
it writes ``agents/data/gain_schedule.npz`` and its record ``gain_schedule.json`` (grid,
weights, design time, open- and closed-loop poles and linear step metrics per point, SHA-256
of the npz), each whole.
``python -m agents.gain_scheduled --modes`` prints the modes of the shipped table.
"""

from __future__ import annotations

import argparse
import hashlib
import io
import json
import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy.linalg import expm, solve_continuous_are

from agents.allocation import (
    RUDDER_LAG_RAD_S,
    STAB_LAG_RAD_S,
    SurfaceMonitor,
    allocate,
    stab_pitch_priority,
)
from agents.cas import FSR_LIMITS_G, ControlLawConfig, EnvelopeLimits, LiftSlopeTable
from agents.policy import Policy, StatefulPolicy
from nnfc_gym.actions import ACTION_SURFACES, surfaces_deg_to_action
from nnfc_gym.env import OBS_FIELDS
from nnfc_gym.fileio import atomic_write
from nnfc_gym.plant import (
    SURFACE_LIMITS_DEG,
    SURFACE_RATE_LIMITS_DEG_S,
    F18Model,
    F18Plant,
    Trim,
    TrimError,
    trim_level_flight,
)
from nnfc_gym.plant.atmosphere import sound_speed_fps
from nnfc_gym.units import DEG_PER_RAD, G0_FPS2, RAD_PER_DEG

__all__ = [
    "ALTITUDE_GRID_FT",
    "MACH_GRID",
    "DesignWeights",
    "GSConfig",
    "GainScheduledPolicy",
    "GainTable",
    "LinearModel",
    "closed_loop_step",
    "design_point",
    "design_table",
    "lateral_design_model",
    "linearize",
    "make_gain_scheduled",
    "pitch_design_model",
    "step_metrics",
]

DATA_DIR = Path(__file__).resolve().parent / "data"
TABLE_FILE = DATA_DIR / "gain_schedule.npz"
RECORD_FILE = DATA_DIR / "gain_schedule.json"
FORMAT_VERSION = 1

MACH_GRID: tuple[float, ...] = tuple(round(0.3 + 0.1 * i, 2) for i in range(13))  # 0.3..1.5
ALTITUDE_GRID_FT: tuple[float, ...] = (1000.0, 10000.0, 20000.0, 30000.0, 40000.0)
DESIGN_THROTTLE = 1.0

D2R, R2D = RAD_PER_DEG, DEG_PER_RAD

STATE_NAMES: tuple[str, ...] = (
    "V_fps",
    "alpha_deg",
    "beta_deg",
    "p_deg_s",
    "q_deg_s",
    "r_deg_s",
    "phi_deg",
    "theta_deg",
)
"""States of :class:`LinearModel` (rows/columns of ``A``)."""
CONTROL_NAMES: tuple[str, ...] = ("de_deg", "da_deg", "dr_deg")
"""Controls of :class:`LinearModel`: symmetric stab, differential stab, rudder positions."""
PITCH_STATES: tuple[str, ...] = ("dnz_g", "q_deg_s", "dde_deg", "z_nz_g_s")
LATERAL_STATES: tuple[str, ...] = (
    "beta_deg",
    "p_deg_s",
    "r_s_deg_s",
    "da_deg",
    "dr_deg",
    "z_p_deg",
    "z_beta_deg_s",
)

# Perturbation steps (units of STATE_NAMES / CONTROL_NAMES) and alpha-dot settling passes.
_DX = (1.0, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2)
_DU = (0.2, 0.2, 0.2)
_SETTLE_PASSES = 6


# ----------------------------------------------------------------------------- linearization
@dataclass(frozen=True)
class LinearModel:
    """``x' = A dx + B du``, ``nz = nz_trim + C_nz dx + D_nz du`` about a trim point.

    States :data:`STATE_NAMES` (ft/s, deg, deg/s), controls :data:`CONTROL_NAMES` (deg); ``A``
    in 1/s (mixed ft/s and deg rows), ``C_nz`` in g per state unit, ``D_nz`` in g/deg."""

    mach: float
    altitude_ft: float
    vt_fps: float
    alpha_deg: float
    theta_deg: float
    stab_deg: float
    nz_g: float
    A: np.ndarray
    B: np.ndarray
    C_nz: np.ndarray
    D_nz: np.ndarray

    def short_period_poles(self) -> np.ndarray:
        """Eigenvalues (1/s) of the (alpha, q) block."""
        i = [1, 4]
        return np.linalg.eigvals(self.A[np.ix_(i, i)])

    def lateral_poles(self) -> np.ndarray:
        """Eigenvalues (1/s) of the (beta, p, r, phi) block: roll, spiral, dutch roll."""
        i = [2, 3, 5, 6]
        return np.linalg.eigvals(self.A[np.ix_(i, i)])


def _apply_perturbation(
    plant: F18Plant, trim: Trim, dx: Sequence[float], du: Sequence[float]
) -> None:
    """Put JSBSim at the trim point ``trim`` perturbed by ``dx`` (:data:`STATE_NAMES` units) and
    ``du`` (:data:`CONTROL_NAMES`, deg): V (through Mach), alpha, theta (through gamma: theta =
    alpha + gamma, the realized deltas are read back) and the symmetric stabilator through
    ``set_initial_condition``, then the ``ic/`` entries it holds at zero (beta, phi, p, q, r) and
    the per-surface commands, evaluated ``_SETTLE_PASSES`` times."""
    f = plant.fdm
    dv, dal, dbe, dp, dq, dr, dph, dth = dx
    de, da, drud = trim.stabilator_deg + du[0], du[1], du[2]
    extra = (
        ("ic/beta-deg", dbe),
        ("ic/phi-deg", dph),
        ("ic/p-rad_sec", dp * D2R),
        ("ic/q-rad_sec", dq * D2R),
        ("ic/r-rad_sec", dr * D2R),
        ("fcs/left-stab-cmd-deg", de + da),
        ("fcs/right-stab-cmd-deg", de - da),
        ("fcs/rudder-cmd-deg", drud),
    )
    plant.set_initial_condition(
        mach=trim.mach + dv / sound_speed_fps(trim.altitude_ft),
        altitude_ft=trim.altitude_ft,
        alpha_deg=trim.alpha_deg + dal,
        gamma_deg=dth,
        stabilator_deg=de,
        rudder_deg=drud,
        throttle=trim.throttle,
    )
    # Each pass evaluates the full perturbed state, so JSBSim's alpha-dot memory converges to
    # the perturbed state's own alpha-dot.
    for _ in range(_SETTLE_PASSES):
        for k, v in extra:
            f[k] = v
        f.set_trim_status(True)
        f.run_ic()
        f.set_trim_status(False)


def _read_state(plant: F18Plant) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """(x, u, x', nz) of JSBSim's current evaluation, in :class:`LinearModel` units."""
    f = plant.fdm
    u, v, w = f["velocities/u-fps"], f["velocities/v-fps"], f["velocities/w-fps"]
    ud = f["accelerations/udot-ft_sec2"]
    vd = f["accelerations/vdot-ft_sec2"]
    wd = f["accelerations/wdot-ft_sec2"]
    vt = math.sqrt(u * u + v * v + w * w)
    uw2 = u * u + w * w
    p, q, r = f["velocities/p-rad_sec"], f["velocities/q-rad_sec"], f["velocities/r-rad_sec"]
    phi, theta = f["attitude/phi-rad"], f["attitude/theta-rad"]
    x = np.array(
        [
            vt,
            f["aero/alpha-deg"],
            f["aero/beta-deg"],
            p * R2D,
            q * R2D,
            r * R2D,
            phi * R2D,
            theta * R2D,
        ]
    )
    ls, rs = f["fcs/left-stab-pos-deg"], f["fcs/right-stab-pos-deg"]
    uu = np.array([(ls + rs) / 2.0, (ls - rs) / 2.0, f["fcs/rudder-pos-deg"]])
    xdot = np.array(
        [
            (u * ud + v * vd + w * wd) / vt,
            (u * wd - w * ud) / uw2 * R2D,
            (vd * uw2 - v * (u * ud + w * wd)) / (vt * vt * math.sqrt(uw2)) * R2D,
            f["accelerations/pdot-rad_sec2"] * R2D,
            f["accelerations/qdot-rad_sec2"] * R2D,
            f["accelerations/rdot-rad_sec2"] * R2D,
            (p + (q * math.sin(phi) + r * math.cos(phi)) * math.tan(theta)) * R2D,
            (q * math.cos(phi) - r * math.sin(phi)) * R2D,
        ]
    )
    return x, uu, xdot, float(f["accelerations/Nz"])


def linearize(mach: float, altitude_ft: float, plant: F18Plant | None = None) -> LinearModel:
    """Trim at full throttle and linearize JSBSim's 6-DOF dynamics there by central
    differences (see the module docstring). Raises :class:`TrimError` without a trim."""
    plant = plant or F18Plant()
    tr = trim_level_flight(mach, altitude_ft, throttle=DESIGN_THROTTLE, plant=plant)

    def evaluate(dx: np.ndarray, du: np.ndarray) -> tuple[np.ndarray, ...]:
        _apply_perturbation(plant, tr, dx.tolist(), du.tolist())
        return _read_state(plant)

    n, m = len(STATE_NAMES), len(CONTROL_NAMES)
    x0, u0, f0, nz0 = evaluate(np.zeros(n), np.zeros(m))
    rows, outs = [], []
    steps = np.r_[_DX, _DU]
    for i in range(n + m):
        for sign in (1.0, -1.0):
            d = np.zeros(n + m)
            d[i] = sign * steps[i]
            x, u, fx, nz = evaluate(d[:n], d[n:])
            rows.append(np.r_[x - x0, u - u0])
            outs.append(np.r_[fx - f0, nz - nz0])
    sol = np.linalg.lstsq(np.array(rows), np.array(outs), rcond=None)[0].T  # (n+1, n+m)
    # Exact kinematic zeros (the fit leaves ~1e-12 noise there).
    sol[np.abs(sol) < 1e-9] = 0.0
    return LinearModel(
        mach=float(mach),
        altitude_ft=float(altitude_ft),
        vt_fps=float(x0[0]),
        alpha_deg=float(x0[1]),
        theta_deg=float(x0[7]),
        stab_deg=float(tr.stabilator_deg),
        nz_g=float(nz0),
        A=sol[:n, :n],
        B=sol[:n, n:],
        C_nz=sol[n, :n],
        D_nz=sol[n, n:],
    )


# ------------------------------------------------------------------------------ design models
def pitch_design_model(lin: LinearModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C) of the pitch design model: states :data:`PITCH_STATES` without the
    integrator, ``(dnz g, q deg/s, dde deg)``, input the stabilator command (deg), output
    ``dnz``; short period (alpha, q) plus the 30 rad/s actuator, in load-factor coordinates."""
    i = [1, 4]
    a = np.zeros((3, 3))
    a[:2, :2] = lin.A[np.ix_(i, i)]
    a[:2, 2] = lin.B[i, 0]
    a[2, 2] = -STAB_LAG_RAD_S
    b = np.array([0.0, 0.0, STAB_LAG_RAD_S])
    c_alpha = np.array([lin.C_nz[1], lin.C_nz[4], lin.D_nz[0]])
    # (dnz, q, dde) = T (dalpha, q, dde)
    t = np.array([c_alpha, [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    ti = np.linalg.inv(t)
    return t @ a @ ti, t @ b, np.array([1.0, 0.0, 0.0])


def lateral_design_model(lin: LinearModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C) of the lateral design model: states ``(beta, p, r_s, da, dr)`` (deg, deg/s),
    inputs the differential-stabilator and rudder commands (deg), outputs ``(p, beta)``;
    ``r_s = r - p tan(alpha_0)``, actuators 30 and 40 rad/s."""
    i = [2, 3, 5]
    a = np.zeros((5, 5))
    a[:3, :3] = lin.A[np.ix_(i, i)]
    a[:3, 3:] = lin.B[np.ix_(i, [1, 2])]
    a[3, 3] = -STAB_LAG_RAD_S
    a[4, 4] = -RUDDER_LAG_RAD_S
    b = np.zeros((5, 2))
    b[3, 0] = STAB_LAG_RAD_S
    b[4, 1] = RUDDER_LAG_RAD_S
    # (beta, p, r_s, ...) = T (beta, p, r, ...), r_s = r - p tan(alpha_0)
    t = np.eye(5)
    t[2, 1] = -math.tan(lin.alpha_deg * D2R)
    ti = np.linalg.inv(t)
    c = np.zeros((2, 5))
    c[0, 1] = 1.0
    c[1, 0] = 1.0
    return t @ a @ ti, t @ b, c @ ti


def _augment(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Append integrators ``z' = r - C x`` to ``(A, B)``."""
    b = b.reshape(a.shape[0], -1)
    c = c.reshape(-1, a.shape[0])
    n, k = a.shape[0], c.shape[0]
    aa = np.zeros((n + k, n + k))
    aa[:n, :n] = a
    aa[n:, :n] = -c
    bb = np.vstack([b, np.zeros((k, b.shape[1]))])
    return aa, bb


def _steady_state(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(N_x, N_u)`` with ``A N_x r + B N_u r = 0`` and ``C N_x r = r`` (per unit command)."""
    b = b.reshape(a.shape[0], -1)
    c = c.reshape(-1, a.shape[0])
    n, m, k = a.shape[0], b.shape[1], c.shape[0]
    big = np.block([[a, b], [c, np.zeros((k, m))]])
    rhs = np.vstack([np.zeros((n, k)), np.eye(k)])
    sol = np.linalg.solve(big, rhs)
    return sol[:n], sol[n:]


def lqr(a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Continuous LQR gain ``K = R^-1 B' P`` (``u = -K x``) from the algebraic Riccati
    equation."""
    p = solve_continuous_are(a, b, q, r)
    return np.linalg.solve(r, b.T @ p)


@dataclass(frozen=True)
class DesignWeights:
    """Diagonal LQR weights, as Bryson's-rule maxima (the weight is ``1 / max^2``; ``inf``
    means no weight). Pitch states :data:`PITCH_STATES`, lateral :data:`LATERAL_STATES`."""

    pitch_state_max: tuple[float, ...] = (0.5, 10.0, math.inf, 0.25)
    pitch_input_max: tuple[float, ...] = (4.0,)
    lateral_state_max: tuple[float, ...] = (0.5, 10.0, 5.0, math.inf, math.inf, 1.0, 0.5)
    lateral_input_max: tuple[float, ...] = (4.0, 8.0)

    @staticmethod
    def _diag(maxima: Sequence[float]) -> np.ndarray:
        return np.diag([0.0 if math.isinf(v) else 1.0 / (v * v) for v in maxima])

    def matrices(self) -> dict[str, np.ndarray]:
        """``Q_pitch, R_pitch, Q_lat, R_lat`` (weights on deg, deg/s, g, g s, deg s)."""
        return {
            "Q_pitch": self._diag(self.pitch_state_max),
            "R_pitch": self._diag(self.pitch_input_max),
            "Q_lat": self._diag(self.lateral_state_max),
            "R_lat": self._diag(self.lateral_input_max),
        }


def design_point(lin: LinearModel, weights: DesignWeights | None = None) -> dict[str, Any]:
    """LQR gains, feedforward and closed-loop poles at one design point."""
    w = (weights or DesignWeights()).matrices()
    ap, bp, cp = pitch_design_model(lin)
    aap, bbp = _augment(ap, bp, cp)
    kp = lqr(aap, bbp, w["Q_pitch"], w["R_pitch"])
    nxp, nup = _steady_state(ap, bp, cp)
    al, bl, cl = lateral_design_model(lin)
    aal, bbl = _augment(al, bl, cl)
    kl = lqr(aal, bbl, w["Q_lat"], w["R_lat"])
    nxl, nul = _steady_state(al, bl, cl)
    return {
        "K_pitch": kp,
        "Nx_pitch": nxp[:, 0],
        "Nu_pitch": nup[:, 0],
        "K_lat": kl,
        "Nx_lat": nxl[:, 0],  # per deg/s of p_ref (the beta column is not used: beta_ref = 0)
        "Nu_lat": nul[:, 0],
        "poles_pitch": np.linalg.eigvals(aap - bbp @ kp),
        "poles_lat": np.linalg.eigvals(aal - bbl @ kl),
    }


@dataclass(frozen=True)
class GSConfig(ControlLawConfig):
    """Runtime settings of the gain-scheduled CAS (s, deg), with the control step and the
    envelope limits of :class:`agents.cas.ControlLawConfig` (the same as the
    feedback-linearizing CAS's)."""

    nz_prefilter_s: float = 0.3
    """Time constant (s) of the first-order prefilter on the nz command (0 = none)."""
    p_prefilter_s: float = 0.05
    """Time constant (s) of the first-order prefilter on the roll-rate command (0 = none)."""
    pitch_feedforward: float = 0.3
    """Fraction (0..1) of the steady-state feedforward ``K_x N_x dnz_ref`` used (0: the
    command acts through ``N_u`` and the integrator only)."""
    lateral_feedforward: float = 0.4
    """The same for the roll-rate command (``K_x N_x p_ref``)."""
    turn_compensation: bool = True
    """Use the coordinated-turn yaw rate and the banked-turn pitch rate (module docstring);
    off: ``r_s = r - p tan(alpha_trim)`` and the wings-level pitch rate only."""
    anti_windup: bool = True
    """Skip integrator steps that push their own channel (symmetric stabilator for pitch;
    differential stabilator and rudder for the lateral pair) further beyond travel."""
    aoa_limiter: bool = True
    """Hold the nz command between the load factors the wing gives at ``envelope.alpha_deg``
    (:class:`agents.cas.LiftSlopeTable`, the plant model's lift at zero deflection), as the
    feedback-linearizing CAS does; False: the g limits only."""
    pitch_priority: bool = True
    """Stabilator commands with pitch before roll (:func:`agents.allocation.stab_pitch_priority`)
    when the pitch and roll laws together ask for more than travel; False clips each surface."""
    surface_monitor: bool = True
    """Detect a surface that does not follow its command (stuck, hard-over) from the measured
    positions (:class:`agents.allocation.SurfaceMonitor`, the feedback-linearizing agents'
    monitor: a hard-over is flagged about 0.03 s after its onset) and, once exactly one
    stabilator is flagged, fly the degraded mode for the rest of the episode: the healthy
    stabilator takes the whole symmetric (pitch) part and no roll
    (:func:`agents.allocation.allocate` with roll weight 0), the roll reference follows the
    measured roll rate and its integrator holds, and the g limits become the rolling-pull
    limits :data:`agents.cas.FSR_LIMITS_G`. The agent is never told of a failure; the monitor
    never fires on healthy actuators, so nominal flights are unchanged bit for bit."""


def step_metrics(t_s: np.ndarray, y: np.ndarray, target: float) -> dict[str, float]:
    """Overshoot (% of ``target``, from 0) and 1% settling time (s) of a step response."""
    y = np.asarray(y, dtype=float)
    over = float(max(0.0, (np.max(y) - target) / target * 100.0))
    out = np.flatnonzero(np.abs(y - target) > 0.01 * abs(target))
    settle = float(t_s[out[-1] + 1]) if out.size and out[-1] + 1 < len(t_s) else 0.0
    if out.size and out[-1] + 1 >= len(t_s):
        settle = math.inf
    return {"overshoot_pct": over, "settling_1pct_s": settle}


def _loop_design(
    lin: LinearModel, gains: dict[str, np.ndarray], axis: str, cfg: GSConfig
) -> tuple[np.ndarray, ...]:
    """The design model and gains of one axis as matrices: ``(A, B, C, K, Nx, Nu)`` and the
    feedforward fraction and prefilter time constant (s) that go with it."""
    if axis == "pitch":
        a, b, c = pitch_design_model(lin)
        k = gains["K_pitch"].reshape(1, -1)
        nx, nu = gains["Nx_pitch"].reshape(-1, 1), gains["Nu_pitch"].reshape(1, 1)
        b, c = b.reshape(-1, 1), c.reshape(1, -1)
        return a, b, c, k, nx, nu, cfg.pitch_feedforward, cfg.nz_prefilter_s
    if axis == "lateral":
        a, b, c = lateral_design_model(lin)
        k = gains["K_lat"].reshape(2, -1)
        nx, nu = gains["Nx_lat"].reshape(-1, 1), gains["Nu_lat"].reshape(2, 1)
        return a, b, c, k, nx, nu, cfg.lateral_feedforward, cfg.p_prefilter_s
    raise ValueError(f"axis must be 'pitch' or 'lateral', got {axis!r}")


def _closed_loop_matrices(
    a: np.ndarray, b: np.ndarray, c: np.ndarray, k: np.ndarray, nx: np.ndarray,
    nu: np.ndarray, lam: float, tau: float,
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """``(A_cl, B_cl)`` of the closed loop on the states ``(x, z, r_f)`` (plant, integrators
    of ``ref - C x``, prefiltered reference) with input ``r``: ``u = F r_f - Kx x - Kz z``,
    ``F = Nu + lam Kx Nx``; the command enters the first output's integrator (nz or p)."""
    n, ni = a.shape[0], c.shape[0]
    kx, kz = k[:, :n], k[:, n:]
    f = nu + lam * (kx @ nx)
    e_r = np.zeros((ni, 1))
    e_r[0, 0] = 1.0
    nn = n + ni + 1
    acl = np.zeros((nn, nn))
    acl[:n, :n] = a - b @ kx
    acl[:n, n : n + ni] = -b @ kz
    acl[:n, -1:] = b @ f
    acl[n : n + ni, :n] = -c
    acl[n : n + ni, -1:] = e_r
    bcl = np.zeros((nn, 1))
    if tau > 0.0:
        acl[-1, -1] = -1.0 / tau
        bcl[-1, 0] = 1.0 / tau
    return acl, bcl


def _zoh_step_response(
    acl: np.ndarray, bcl: np.ndarray, tau: float, t_end_s: float, dt_s: float
) -> tuple[np.ndarray, np.ndarray]:
    """States (steps + 1, n) and times (s) of the unit-step response of ``x' = A x + B r``,
    propagated exactly with a zero-order hold of ``dt_s`` (s); with no prefilter (``tau`` 0)
    the reference state starts at 1 and is held."""
    nn = acl.shape[0]
    steps = round(t_end_s / dt_s)
    big = np.zeros((nn + 1, nn + 1))
    big[:nn, :nn] = acl * dt_s
    big[:nn, nn:] = bcl * dt_s
    phi = expm(big)
    ad, bd = phi[:nn, :nn], phi[:nn, nn:]
    xs = np.zeros((steps + 1, nn))
    x = np.zeros(nn)
    if tau <= 0.0:
        x[-1] = 1.0  # r_f = r, held (its derivative row is zero)
    r = 1.0 if tau > 0.0 else 0.0
    for i in range(steps):
        x = ad @ x + bd[:, 0] * r
        xs[i + 1] = x
    return xs, np.arange(steps + 1) * dt_s


def closed_loop_step(
    lin: LinearModel,
    gains: dict[str, np.ndarray],
    axis: str,
    config: GSConfig | None = None,
    *,
    t_end_s: float = 8.0,
    dt_s: float = 0.005,
) -> dict[str, np.ndarray]:
    """Step response of the linear closed loop (design model, gains, feedforward fraction and
    prefilter of ``config``, exact zero-order-hold propagation) to a unit command step:
    ``axis="pitch"`` (1 g of nz) returns ``t_s, y`` (dnz g) and ``u`` (stabilator deg);
    ``axis="lateral"`` (1 deg/s of p) returns ``y`` (p deg/s), ``beta`` (deg) and ``u``
    (differential stabilator and rudder actuator positions, deg). Stages: the axis's design
    (:func:`_loop_design`), the closed-loop matrices (:func:`_closed_loop_matrices`), the
    propagation (:func:`_zoh_step_response`)."""
    a, b, c, k, nx, nu, lam, tau = _loop_design(lin, gains, axis, config or GSConfig())
    acl, bcl = _closed_loop_matrices(a, b, c, k, nx, nu, lam, tau)
    xs, t = _zoh_step_response(acl, bcl, tau, t_end_s, dt_s)
    n = a.shape[0]
    out = {"t_s": t, "y": xs[:, :n] @ c[0]}
    if axis == "pitch":
        out["u"] = xs[:, 2]
    else:
        out["beta"] = xs[:, :n] @ c[1]
        out["u"] = xs[:, 3:5]
    return out


# ------------------------------------------------------------------------------ gain table
# The runtime schedule: one vector per grid point, interpolated whole.
_LAYOUT: tuple[tuple[str, int], ...] = (
    ("alpha_deg", 1),
    ("stab_deg", 1),
    ("nz_g", 1),
    ("K_pitch", 4),
    ("Nx_pitch", 3),
    ("Nu_pitch", 1),
    ("K_lat", 14),
    ("Nx_lat", 5),
    ("Nu_lat", 2),
)
_SLICES: dict[str, slice] = {}
_o = 0
for _name, _n in _LAYOUT:
    _SLICES[_name] = slice(_o, _o + _n)
    _o += _n
SCHEDULE_SIZE = _o
del _o, _name, _n


def _poles_json(p: np.ndarray) -> list[list[float]]:
    p = np.sort_complex(np.asarray(p))
    return [[float(v.real), float(v.imag)] for v in p]


def _mode_summary(p: np.ndarray) -> list[dict[str, float]]:
    """Frequency (rad/s) and damping of each pole (one of each complex pair)."""
    out = []
    for v in np.sort_complex(np.asarray(p)):
        if v.imag < -1e-9:
            continue
        wn = abs(v)
        out.append(
            {
                "re": float(v.real),
                "im": float(v.imag),
                "wn_rad_s": float(wn),
                "zeta": float(-v.real / wn) if wn > 0 else 1.0,
            }
        )
    return out


@dataclass
class GainTable:
    """The shipped schedule: linear models, gains and trims on the Mach x altitude grid.

    ``schedule`` (n_mach, n_alt, :data:`SCHEDULE_SIZE`) holds what the policy interpolates;
    ``A, B, C_nz, D_nz`` (per point) the linear models the gains were designed on; ``trimmed``
    is False where no trim existed and the point holds a neighbour's design."""

    mach: np.ndarray
    altitude_ft: np.ndarray
    trimmed: np.ndarray
    vt_fps: np.ndarray
    theta_deg: np.ndarray
    schedule: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C_nz: np.ndarray
    D_nz: np.ndarray
    record: dict[str, Any] = field(default_factory=dict)

    def arrays(self) -> dict[str, np.ndarray]:
        """Every field but ``record``, by name (what the npz holds)."""
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "record"}

    def point(self, i: int, j: int) -> dict[str, np.ndarray]:
        """Unpacked schedule entries at grid point (Mach index i, altitude index j)."""
        return self.unpack(self.schedule[i, j])

    @staticmethod
    def unpack(vec: np.ndarray) -> dict[str, np.ndarray]:
        out = {k: vec[s] for k, s in _SLICES.items()}
        out["K_pitch"] = out["K_pitch"].reshape(1, 4)
        out["K_lat"] = out["K_lat"].reshape(2, 7)
        return out

    def linear_model(self, i: int, j: int) -> LinearModel:
        """The stored linear model at grid point (i, j)."""
        s = self.point(i, j)
        return LinearModel(
            mach=float(self.mach[i]),
            altitude_ft=float(self.altitude_ft[j]),
            vt_fps=float(self.vt_fps[i, j]),
            alpha_deg=float(s["alpha_deg"][0]),
            theta_deg=float(self.theta_deg[i, j]),
            stab_deg=float(s["stab_deg"][0]),
            nz_g=float(s["nz_g"][0]),
            A=self.A[i, j],
            B=self.B[i, j],
            C_nz=self.C_nz[i, j],
            D_nz=self.D_nz[i, j],
        )

    def index(self, mach: float, altitude_ft: float) -> tuple[int, int]:
        """Grid indices of an exact design point (``ValueError`` if it is not one)."""
        i = np.flatnonzero(np.isclose(self.mach, mach))
        j = np.flatnonzero(np.isclose(self.altitude_ft, altitude_ft))
        if not (i.size and j.size):
            raise ValueError(f"(Mach {mach}, {altitude_ft} ft) is not a design point")
        return int(i[0]), int(j[0])

    def interpolate(self, mach: float, altitude_ft: float) -> np.ndarray:
        """The schedule vector at (Mach, altitude ft): bilinear, edges held outside."""
        fi = _fraction(self.mach, mach)
        fj = _fraction(self.altitude_ft, altitude_ft)
        i, j = int(fi), int(fj)
        u, v = fi - i, fj - j
        s = self.schedule
        return (1.0 - u) * ((1.0 - v) * s[i, j] + v * s[i, j + 1]) + u * (
            (1.0 - v) * s[i + 1, j] + v * s[i + 1, j + 1]
        )

    # ------------------------------------------------------------------------------ files
    def save(self, table: Path = TABLE_FILE, record: Path = RECORD_FILE) -> None:
        """Write the table and its record, each whole (:mod:`nnfc_gym.fileio`, with the
        umask's mode); the record carries the SHA-256 of the npz."""
        table, record = Path(table), Path(record)
        table.parent.mkdir(parents=True, exist_ok=True)
        buf = io.BytesIO()
        np.savez(buf, **self.arrays())
        data = buf.getvalue()
        rec = {**self.record, "format_version": FORMAT_VERSION}
        rec["table_sha256"] = hashlib.sha256(data).hexdigest()
        rec["table_file"] = table.name
        atomic_write(table, data)
        atomic_write(record, _record_json(rec))
        self.record = rec

    @classmethod
    def load(cls, table: Path = TABLE_FILE, record: Path = RECORD_FILE) -> GainTable:
        """Load a table, checking the record's format version and the npz's SHA-256."""
        table, record = Path(table), Path(record)
        rec = json.loads(record.read_text())
        if rec.get("format_version") != FORMAT_VERSION:
            raise ValueError(f"{record}: format_version {rec.get('format_version')!r} unsupported")
        data = table.read_bytes()
        if hashlib.sha256(data).hexdigest() != rec.get("table_sha256"):
            raise ValueError(
                f"{table}: checksum mismatch with {record} "
                "(rerun `python -m agents.gain_scheduled --design` or restore the files)"
            )
        with np.load(table) as d:
            arrays = {k: d[k] for k in d.files}
        if arrays["schedule"].shape[-1] != SCHEDULE_SIZE:
            raise ValueError(f"{table}: schedule layout does not match this module")
        return cls(record=rec, **arrays)


def _record_json(rec: dict[str, Any]) -> str:
    """The record as JSON: one top-level key per line, one design point per line."""
    parts = []
    for k, v in rec.items():
        if k in ("points", "filled") and isinstance(v, list):
            body = ",\n".join(f"  {json.dumps(p)}" for p in v)
            parts.append(f"{json.dumps(k)}: [\n{body}\n ]" if v else f"{json.dumps(k)}: []")
        else:
            parts.append(f"{json.dumps(k)}: {json.dumps(v)}")
    return "{\n " + ",\n ".join(parts) + "\n}\n"


def _fraction(grid: np.ndarray, x: float) -> float:
    """Fractional index of ``x`` in an increasing grid, clamped to [0, n - 1 - 1e-9]."""
    n = len(grid)
    k = int(np.searchsorted(grid, x, side="right")) - 1
    if k < 0:
        return 0.0
    if k >= n - 1:
        return n - 1 - 1e-9
    return k + (x - grid[k]) / (grid[k + 1] - grid[k])


def _point_record(mc: float, h: float, lin: LinearModel, d: dict[str, Any]) -> dict[str, Any]:
    """The design record of one trimmed grid point (trim, open- and closed-loop modes, linear
    step metrics)."""
    return {
        "mach": mc,
        "altitude_ft": h,
        "trimmed": True,
        "trim": {
            "alpha_deg": lin.alpha_deg,
            "stab_deg": lin.stab_deg,
            "nz_g": lin.nz_g,
            "vt_fps": lin.vt_fps,
        },
        "open_loop": {
            "short_period": _mode_summary(lin.short_period_poles()),
            "lateral": _mode_summary(lin.lateral_poles()),
        },
        "closed_loop_poles": {
            "pitch": _poles_json(d["poles_pitch"]),
            "lateral": _poles_json(d["poles_lat"]),
        },
        "closed_loop_modes": {
            "pitch": _mode_summary(d["poles_pitch"]),
            "lateral": _mode_summary(d["poles_lat"]),
        },
        "linear_step": _linear_steps(lin, d),
    }


def _fill_untrimmed(
    arrays: Sequence[np.ndarray],
    trimmed: np.ndarray,
    mach: Sequence[float],
    altitude_ft: Sequence[float],
) -> list[dict[str, float]]:
    """Copy into each untrimmed grid point (in place, every array indexed ``[i, j]``) the
    nearest trimmed point's values: the same altitude's nearest Mach, else the nearest point
    of the grid. Returns which point filled which."""
    filled = []
    nm, na = trimmed.shape
    for j in range(na):
        ok = np.flatnonzero(trimmed[:, j])
        for i in range(nm):
            if trimmed[i, j]:
                continue
            if ok.size:
                src = (int(ok[np.argmin(np.abs(ok - i))]), j)
            else:
                ii, jj = np.nonzero(trimmed)
                k = int(np.argmin(np.abs(ii - i) + np.abs(jj - j)))
                src = (int(ii[k]), int(jj[k]))
            for a in arrays:
                a[i, j] = a[src]
            filled.append(
                {
                    "mach": mach[i],
                    "altitude_ft": altitude_ft[j],
                    "from_mach": mach[src[0]],
                    "from_altitude_ft": altitude_ft[src[1]],
                }
            )
    return filled


def _table_record(
    mach: Sequence[float], altitude_ft: Sequence[float], weights: DesignWeights, t0: float
) -> dict[str, Any]:
    """The design record's settings (grid, linearization, weights, defaults, time)."""
    mats = weights.matrices()
    return {
        "description": "gain-scheduled LQR CAS (agents/gain_scheduled.py)",
        "grid": {"mach": list(mach), "altitude_ft": list(altitude_ft)},
        "design_throttle": DESIGN_THROTTLE,
        "linearization": "JSBSim accelerations at perturbed initial conditions (central "
        f"differences, steps {list(_DX)} state / {list(_DU)} control, least squares on the "
        "realized perturbations)",
        "states": {"linear": list(STATE_NAMES), "controls": list(CONTROL_NAMES)},
        "pitch_states": list(PITCH_STATES),
        "lateral_states": list(LATERAL_STATES),
        "actuators_rad_s": {"stabilator": STAB_LAG_RAD_S, "rudder": RUDDER_LAG_RAD_S},
        "weights": {
            **{
                k: [None if math.isinf(x) else x for x in v]  # None: not weighted
                for k, v in asdict(weights).items()
            },
            **{f"{k}_diag": np.diag(v).tolist() for k, v in mats.items()},
        },
        "runtime_defaults": asdict(GSConfig()),
        "layout": [[k, s] for k, s in _LAYOUT],
        "design_time_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "design_duration_s": round(time.time() - t0, 2),
    }


def design_table(
    mach: Sequence[float] = MACH_GRID,
    altitude_ft: Sequence[float] = ALTITUDE_GRID_FT,
    weights: DesignWeights | None = None,
    *,
    verbose: bool = False,
) -> GainTable:
    """Trim, linearize and design at every grid point (see the module docstring)."""
    weights = weights or DesignWeights()
    t0 = time.time()
    plant = F18Plant()
    nm, na = len(mach), len(altitude_ft)
    per_point: dict[str, np.ndarray] = {}  # GainTable's per-point fields, NaN where untrimmed
    trimmed = np.zeros((nm, na), dtype=bool)
    points: list[dict[str, Any]] = []
    for j, h in enumerate(altitude_ft):
        for i, mc in enumerate(mach):
            try:
                lin = linearize(mc, h, plant)
            except TrimError as exc:
                points.append({"mach": mc, "altitude_ft": h, "trimmed": False, "why": str(exc)})
                if verbose:
                    print(f"M {mc:4.2f} h {h:7.0f}: no trim ({exc})")
                continue
            d = design_point(lin, weights)
            for k, v in _point_arrays(lin, d).items():
                if k not in per_point:
                    per_point[k] = np.full((nm, na, *np.shape(v)), np.nan)
                per_point[k][i, j] = v
            trimmed[i, j] = True
            points.append(_point_record(mc, h, lin, d))
            if verbose:
                print(_describe(points[-1]))
    if not trimmed.any():
        raise TrimError("no design point could be trimmed")
    filled = _fill_untrimmed(list(per_point.values()), trimmed, mach, altitude_ft)
    record = {**_table_record(mach, altitude_ft, weights, t0), "filled": filled, "points": points}
    return GainTable(
        mach=np.asarray(mach, dtype=float),
        altitude_ft=np.asarray(altitude_ft, dtype=float),
        trimmed=trimmed,
        record=record,
        **per_point,
    )


def _point_arrays(lin: LinearModel, d: dict[str, Any]) -> dict[str, Any]:
    """The table's per-point fields (:class:`GainTable` names) at one trimmed design point: the
    schedule vector in the order of ``_LAYOUT``, the linear model and its trim speed and pitch
    attitude."""
    layout = (
        [lin.alpha_deg, lin.stab_deg, lin.nz_g],
        *(d[k].ravel() for k, _ in _LAYOUT[3:]),
    )
    return {
        "vt_fps": lin.vt_fps,
        "theta_deg": lin.theta_deg,
        "schedule": np.concatenate(layout),
        "A": lin.A,
        "B": lin.B,
        "C_nz": lin.C_nz,
        "D_nz": lin.D_nz,
    }


def _linear_steps(lin: LinearModel, gains: dict[str, np.ndarray]) -> dict[str, Any]:
    """Linear closed-loop step metrics with the default :class:`GSConfig` (1 g of nz, 1 deg/s
    of p): overshoot, 1% settling, peak actuator rate (deg/s), peak |beta| per deg/s of p."""
    out: dict[str, Any] = {}
    for axis in ("pitch", "lateral"):
        r = closed_loop_step(lin, gains, axis)
        m: dict[str, float | None] = dict(step_metrics(r["t_s"], r["y"], 1.0))
        if m["settling_1pct_s"] == math.inf:
            m["settling_1pct_s"] = None  # not settled within the simulated 8 s
        rate = np.abs(np.diff(r["u"], axis=0)) / np.diff(r["t_s"])[:, None][: len(r["u"]) - 1]
        m["peak_actuator_rate_deg_s"] = float(np.max(rate))
        if axis == "lateral":
            m["peak_abs_beta_deg"] = float(np.max(np.abs(r["beta"])))
        out["nz" if axis == "pitch" else "p"] = m
    return out


def _secs(v: float | None) -> str:
    return "  >8 s" if v is None else f"{v:4.2f} s"


def _describe(pt: dict[str, Any]) -> str:
    sp = pt["open_loop"]["short_period"][0]
    lat = pt["open_loop"]["lateral"]
    dr = max(lat, key=lambda d: d["im"])
    real = [d["re"] for d in lat if abs(d["im"]) < 1e-9]
    cl = pt["closed_loop_poles"]
    slow_p = max(v[0] for v in cl["pitch"])
    slow_l = max(v[0] for v in cl["lateral"])
    ls = pt["linear_step"]
    return (
        f"M {pt['mach']:4.2f} h {pt['altitude_ft']:7.0f}: alpha {pt['trim']['alpha_deg']:5.2f} "
        f"stab {pt['trim']['stab_deg']:6.2f} | short period wn {sp['wn_rad_s']:5.2f} zeta "
        f"{sp['zeta']:5.2f} | dutch roll wn {dr['wn_rad_s']:5.2f} zeta {dr['zeta']:5.2f} | "
        f"roll/spiral {', '.join(f'{r:6.3f}' for r in sorted(real))} | slowest closed-loop "
        f"pitch {slow_p:6.2f} lat {slow_l:6.2f} | linear steps nz "
        f"{ls['nz']['overshoot_pct']:4.1f}% {_secs(ls['nz']['settling_1pct_s'])}, "
        f"p {ls['p']['overshoot_pct']:4.1f}% {_secs(ls['p']['settling_1pct_s'])}"
    )


# ----------------------------------------------------------------------------------- policy
_IDX = {name: i for i, name in enumerate(OBS_FIELDS)}
_TRAVEL = np.array([SURFACE_LIMITS_DEG[s] for s in ACTION_SURFACES])
_LO = _TRAVEL[:, 0]
_HI = _TRAVEL[:, 1]
_OBS_ORDER = (
    "p_cmd_deg_s",
    "nz_cmd_g",
    "p_deg_s",
    "q_deg_s",
    "r_deg_s",
    "alpha_deg",
    "beta_deg",
    "phi_deg",
    "theta_deg",
    "nz_g",
    "mach",
    "altitude_ft",
    "left_stab_deg",
    "right_stab_deg",
    "rudder_deg",
    "qbar_psf",
)
_OBS_PICK = [_IDX[n] for n in _OBS_ORDER]


_ROUNDING_DEG = 1e-9
"""Below this (deg) a stabilator part's cut is the rounding of the split into symmetric and
differential parts (a few 1e-15 deg), not a saturation."""


def _cut(excess_deg: float) -> float:
    """A part's excess over travel (deg), zero where it is only rounding."""
    return excess_deg if abs(excess_deg) > _ROUNDING_DEG else 0.0


class GainScheduledPolicy(StatefulPolicy):
    """The gain-scheduled LQR CAS on the env's observation; Stable-Baselines3-style
    ``predict``. Stateful (prefilters, integrators): ``reset()`` or ``episode_start`` clears
    it. ``diagnostics`` holds the last step's commanded deflections (deg), integrator states,
    references and scheduled trim."""

    name = "gain-scheduled"

    def __init__(self, table: GainTable, config: GSConfig | None = None):
        self.table = table
        self.config = config or GSConfig()
        if not (0.0 < self.config.dt_s <= 0.1):
            raise ValueError(f"dt_s must be in (0, 0.1] s, got {self.config.dt_s!r}")
        self.diagnostics: dict[str, Any] = {}
        self.lift = LiftSlopeTable(F18Model()) if self.config.aoa_limiter else None
        self.monitor: SurfaceMonitor | None = None
        """The surface monitor (``GSConfig.surface_monitor``, fresh at each reset), else None."""
        self.reset()

    @property
    def dt_s(self) -> float:
        """The control step (s)."""
        return self.config.dt_s

    def _set_dt(self, dt_s: float) -> None:
        self.config = replace(self.config, dt_s=dt_s)
        self.reset()

    def _make_monitor(self) -> SurfaceMonitor | None:
        if not self.config.surface_monitor:
            return None
        lags = (STAB_LAG_RAD_S, STAB_LAG_RAD_S, RUDDER_LAG_RAD_S)
        rates = tuple(float(SURFACE_RATE_LIMITS_DEG_S[a]) for a in ACTION_SURFACES)
        return SurfaceMonitor(lags, rates, self.config.dt_s)

    def _fresh_copy(self) -> GainScheduledPolicy:
        return GainScheduledPolicy(self.table, self.config)

    def reset(self) -> None:
        """Clear the prefilters and integrators (start of an episode)."""
        self._started = False
        self.nz_ref = 1.0
        self.p_ref = 0.0
        self.z_nz = 0.0
        self.z_lat = np.zeros(2)
        self.diagnostics = {}
        self.envelope = self.config.envelope
        """The g and AOA limits in force (the degraded mode's g limits once it is entered)."""
        self.degraded = False
        """Whether the degraded mode (``GSConfig.surface_monitor``) is on."""
        self.monitor = self._make_monitor()

    def _step(self, obs: np.ndarray) -> np.ndarray:
        """One step: the g and AOA limiters (:meth:`_protect`), scheduled trim and gains,
        prefiltered references, the pitch and lateral LQR laws (:meth:`_pitch_law`,
        :meth:`_lateral_law`), the allocation within travel (:meth:`_allocate`) and the
        integrators (with anti-windup)."""
        (p_cmd, nz_cmd, p, q, r, alpha, beta, phi, theta, nz, mach, h, ls, rs, rud, qbar) = obs[
            _OBS_PICK
        ].tolist()
        act = (ls, rs, rud)
        failed = (False, False, False) if self.monitor is None else self.monitor.update(act)
        if failed[0] != failed[1] and not self.degraded:
            self.enter_degraded_mode()
        nz_cmd = self._protect(nz_cmd, mach, qbar)
        s = GainTable.unpack(self.table.interpolate(mach, h))
        v = max(mach * sound_speed_fps(h), 100.0)
        if not self._started:  # the prefilters start from the measured state
            self._started = True
            self.nz_ref = nz
            self.p_ref = p
        if self.degraded:  # the roll reference follows the aircraft
            self.p_ref = p_cmd = p
        nz_ref, p_ref = self._prefilter(nz_cmd, p_cmd)
        g_v = G0_FPS2 / v * R2D  # deg/s per g
        de_c = self._pitch_law(s, nz_ref, nz, q, 0.5 * (ls + rs), theta, phi, g_v)
        r_s = self._stability_yaw_rate(s, p, r, alpha, theta, phi, g_v)
        da_c, dr_c = self._lateral_law(s, p_ref, (beta, p, r_s, 0.5 * (ls - rs), rud))
        cmd = np.array([de_c + da_c, de_c - da_c, dr_c])
        clipped = self._allocate(cmd, act, (failed[0], failed[1], False))  # a stuck rudder: as is
        if self.monitor is not None:
            self.monitor.commanded(tuple(clipped.tolist()))
        e_lat = np.array([0.0 if self.degraded else p_ref - p, -beta])
        held = self._integrate(cmd, clipped, nz_ref - nz, e_lat, s)
        self.diagnostics = {
            "deflections_cmd_deg": clipped,
            "deflections_unclipped_deg": cmd,
            "de_cmd_deg": de_c,
            "da_cmd_deg": da_c,
            "dr_cmd_deg": dr_c,
            "trim_stab_deg": s["stab_deg"][0],
            "trim_alpha_deg": s["alpha_deg"][0],
            "nz_ref_g": nz_ref,
            "p_ref_deg_s": p_ref,
            "r_s_deg_s": r_s,
            "z_nz_g_s": self.z_nz,
            "z_p_deg": float(self.z_lat[0]),
            "z_beta_deg_s": float(self.z_lat[1]),
            "integrators_held": held,
        }
        return surfaces_deg_to_action(clipped)

    def _lateral_law(
        self, s: dict[str, np.ndarray], p_ref: float, x_lat: tuple[float, ...]
    ) -> tuple[float, float]:
        """Differential stabilator and rudder commands (deg) of the lateral LQR law for the
        roll-rate reference (deg/s) on the state ``(beta, p, r_s, da, dr)`` (deg, deg/s)."""
        kl = s["K_lat"]
        x_ss = s["Nx_lat"] * (self.config.lateral_feedforward * p_ref)
        lat_c = s["Nu_lat"] * p_ref - kl[:, :5] @ (np.array(x_lat) - x_ss) - kl[:, 5:] @ self.z_lat
        return float(lat_c[0]), float(lat_c[1])

    def enter_degraded_mode(self) -> None:
        """The degraded mode (``GSConfig.surface_monitor``) from this step to the episode's
        end: the rolling-pull g limits :data:`agents.cas.FSR_LIMITS_G` (g) on the nz command,
        the roll reference on the measured roll rate, allocation around the flagged
        stabilator (:meth:`reset` leaves it)."""
        self.degraded = True
        self.envelope = replace(self.envelope, nz_g=FSR_LIMITS_G)

    def _allocate(
        self, cmd: np.ndarray, act: tuple[float, float, float] | None = None,
        failed: tuple[bool, bool, bool] = (False, False, False),
    ) -> np.ndarray:  # fmt: skip
        """Surface commands (deg) within travel for the laws' ``cmd`` (deg): around the
        surfaces the monitor flags (``failed``; measured positions ``act``, deg;
        :func:`agents.allocation.allocate`, roll weight 0), else pitch before roll on the
        stabilators (``pitch_priority``), or each surface clipped."""
        if any(failed) and act is not None:
            travel = [tuple(t) for t in _TRAVEL.tolist()]
            return np.array(allocate(tuple(cmd.tolist()), act, failed, travel, 0.0))
        clipped = np.minimum(np.maximum(cmd, _LO), _HI)
        if self.config.pitch_priority:
            left, right = stab_pitch_priority(float(cmd[0]), float(cmd[1]), _LO[0], _HI[0])
            clipped[0], clipped[1] = left, right
        return clipped

    def _protect(self, nz_cmd: float, mach: float, qbar_psf: float) -> float:
        """The g and AOA limiters (:meth:`agents.cas.EnvelopeLimits.nz_command`) on the nz
        command (g) at Mach and dynamic pressure (psf)."""
        return self.envelope.nz_command(nz_cmd, self.lift, mach, qbar_psf)

    def _prefilter(self, nz_cmd: float, p_cmd: float) -> tuple[float, float]:
        """The references (g, deg/s): first-order prefilters of the commands (forward Euler;
        an exact hold with a zero time constant)."""
        cfg, dt = self.config, self.config.dt_s
        for attr, cmd, tau in (
            ("nz_ref", nz_cmd, cfg.nz_prefilter_s),
            ("p_ref", p_cmd, cfg.p_prefilter_s),
        ):
            ref = getattr(self, attr)
            setattr(self, attr, cmd if tau <= 0.0 else ref + (cmd - ref) * min(dt / tau, 1.0))
        return self.nz_ref, self.p_ref

    def _pitch_law(
        self, s: dict[str, np.ndarray], nz_ref: float, nz: float, q: float, de_act: float,
        theta: float, phi: float, g_v: float,
    ) -> float:  # fmt: skip
        """Symmetric stabilator command (deg) of the pitch LQR law about the scheduled trim on
        the state ``(nz - nz0, q, de - de0)``."""
        cfg = self.config
        de0, nz0 = s["stab_deg"][0], s["nz_g"][0]
        dnz_ref = nz_ref - nz0
        kp = s["K_pitch"][0]
        x_ss = s["Nx_pitch"] * (cfg.pitch_feedforward * dnz_ref)
        if cfg.turn_compensation:
            x_ss[1] += g_v * (1.0 - math.cos(theta * D2R) * math.cos(phi * D2R))
        x_p = np.array([nz - nz0, q, de_act - de0])
        return de0 + s["Nu_pitch"][0] * dnz_ref - kp[:3] @ (x_p - x_ss) - kp[3] * self.z_nz

    def _stability_yaw_rate(
        self, s: dict[str, np.ndarray], p: float, r: float, alpha: float, theta: float,
        phi: float, g_v: float,
    ) -> float:  # fmt: skip
        """The yaw rate (deg/s) the lateral law regulates: the body rate less the
        coordinated-turn rate (or the stability-axis rate at the trim alpha)."""
        if self.config.turn_compensation:
            a_r = alpha * D2R
            ca = max(math.cos(a_r), 0.2)
            return r - p * math.tan(a_r) - g_v * math.cos(theta * D2R) * math.sin(phi * D2R) / ca
        return r - p * math.tan(s["alpha_deg"][0] * D2R)

    def _integrate(
        self, cmd: np.ndarray, clipped: np.ndarray, e_nz: float, e_lat: np.ndarray,
        s: dict[str, np.ndarray],
    ) -> tuple[bool, bool]:  # fmt: skip
        """Advance the integrators (forward Euler) by the errors ``e_nz`` (g) and ``e_lat``
        (deg/s of p, deg of beta), skipping a step that pushes a saturated channel further
        beyond travel (anti-windup); returns whether the pitch and lateral ones were held.
        Each law is judged on its own channel of the allocation (``left = de + da``,
        ``right = de - da``): pitch on the stabilators' symmetric part ``de`` (what was cut of
        it, deg), roll on the differential part ``da`` and the rudder, so cutting roll to keep
        pitch (``pitch_priority``) does not stop the pitch integrator."""
        dt = self.config.dt_s
        dz_n = e_nz * dt
        dz_l = e_lat * dt
        excess = cmd - clipped
        held = [False, False]
        if self.config.anti_windup and np.any(excess != 0.0):
            ex_left, ex_right, ex_rudder = excess.tolist()
            cut_de, cut_da = _cut(0.5 * (ex_left + ex_right)), _cut(0.5 * (ex_left - ex_right))
            d_de = -s["K_pitch"][0][3] * dz_n
            if cut_de * d_de > 0.0:
                dz_n = 0.0
                held[0] = True
            d_da, d_dr = (-s["K_lat"][:, 5:] @ dz_l).tolist()
            if cut_da * d_da > 0.0 or ex_rudder * d_dr > 0.0:
                dz_l = np.zeros(2)
                held[1] = True
        self.z_nz += dz_n
        self.z_lat = self.z_lat + dz_l
        return held[0], held[1]


def make_gain_scheduled(**options: Any) -> Policy:
    """The ``gain-scheduled`` agent on the shipped table.

    Options: ``dt_s`` (control step, s; default 0.0058; the env's ``dt_s * frame_skip``) and
    the other :class:`GSConfig` fields (``nz_prefilter_s``, ``p_prefilter_s``,
    ``pitch_feedforward``, ``lateral_feedforward``, ``turn_compensation``, ``anti_windup``,
    ``envelope``, ``aoa_limiter``, ``pitch_priority``);
    ``table`` / ``record`` (paths of another npz and its JSON record, or ``table`` a
    :class:`GainTable`)."""
    table = options.pop("table", None)
    record = options.pop("record", None)
    dt_given = "dt_s" in options
    fields = set(GSConfig.__dataclass_fields__)
    unknown = sorted(set(options) - fields)
    if unknown:
        raise TypeError(f"agent 'gain-scheduled': unknown options {unknown}")
    kw = {}
    for k, v in options.items():
        default = GSConfig.__dataclass_fields__[k].default
        kw[k] = v if isinstance(default, EnvelopeLimits) else type(default)(v)  # bool or float
    config = GSConfig(**kw)
    if not isinstance(table, GainTable):
        tpath = Path(table) if table is not None else TABLE_FILE
        rpath = Path(record) if record is not None else tpath.with_suffix(".json")
        table = GainTable.load(tpath, rpath)
    policy = GainScheduledPolicy(table, config)
    policy.dt_source = "make" if dt_given else None
    return policy


# -------------------------------------------------------------------------------------- CLI
def main(argv: Sequence[str] | None = None) -> int:
    """``--design``: recompute and write the table; ``--modes``: print the shipped one's."""
    ap = argparse.ArgumentParser(prog="python -m agents.gain_scheduled", description=__doc__)
    ap.add_argument("--design", action="store_true", help="recompute and write the gain table")
    ap.add_argument("--modes", action="store_true", help="print modes of the shipped table")
    ap.add_argument("--table", type=Path, default=TABLE_FILE)
    ap.add_argument("--record", type=Path, default=RECORD_FILE)
    args = ap.parse_args(argv)
    if args.design:
        t = design_table(verbose=True)
        t.save(args.table, args.record)
        print(f"wrote {args.table} and {args.record} ({t.record['design_duration_s']} s)")
    elif args.modes:
        t = GainTable.load(args.table, args.record)
        for pt in t.record["points"]:
            if pt["trimmed"]:
                print(_describe(pt))
    else:
        ap.print_help()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
