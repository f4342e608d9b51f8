"""On-line adaptive network NN2 (Kim & Calise 1997, Sec. II.B and III.C).

Per attitude channel ``i in (phi, theta, psi)`` the controller applies the pseudo-control
(Eq. 7)

    u_i = v_i - u_ad_i,        v_i = u_pd_i + x''_c_i,
    u_pd_i = kp_i (x_c_i - x_i) + kd_i (x'_c_i - x'_i)          (Eq. 8)

and the plant is ``x''_i = u_i + Delta_i`` (Eq. 5), so the tracking error
``e_i = [x_c_i - x_i, x'_c_i - x'_i]`` (Eq. 9) obeys ``e' = A e + b (u_ad - Delta)``
(Eqs. 10-11). NN2 is linear in its weights, ``u_ad_i = w_i^T beta(M, alpha, h, u_i)``
(Eqs. 17, 29-30); because ``u_i`` itself contains ``u_ad_i`` the output is the fixed point of
Eq. 16. The weights follow Eq. 31, ``w_i' = -gamma_i s_i beta_i`` with ``s_i = e_i^T P_i b``
(Eq. 32), optionally with the dead zone of Eq. 22/25 and two robustness modifications that are
*not* in the paper (e-modification, projection onto a ball). By default the e-modification
(:data:`SIGMA_DEFAULT`) and the projection (radius :data:`W_MAX_DEFAULT`, never reached on the
shipped scenarios) are on and the dead zone is off; the controller also screens the sensed
rates for outliers before NN2 sees them (``agents.fl_policy.FLConfig.rate_outlier_deg_s``).

Why e-modification (issue 13, measured with ``benchmarks/long_flight.py``): sensor noise
enters both ``s`` (through ``e`` and ``e'``) and the basis (through ``u = v - u_ad``, whose PD
part carries the same noise), so ``E[s beta]`` is not zero and plain Eq. 31 drifts: with 3x the
shipped sensor noise in moderate turbulence the weights reach the projection radius in 20 s.
The paper's dead zone (Eq. 22) cannot be sized to stop that without stopping NN2: with the
shipped noise ``||e||_P`` in wings-level flight has median (0.0027, 0.0028, 0.0005) and 99th
percentile (0.022, 0.010, 0.002) (phi, theta, psi), the same size as the maneuvering errors
NN2 is there to remove (90th percentile (0.015, 0.0023, 0.0018) in noise-free turns), and it
triples at 3x the noise. The e-modification's leakage ``-gamma sigma |s| w`` scales with the
error like the learning term, so it bounds the drift at any noise level; its cost is some of
the learning of large corrections (:data:`SIGMA_DEFAULT`).

Sign of Eq. 31 (checked): with ``e = x_c - x`` and forcing ``u_ad - Delta`` the Lyapunov
derivative (A4-A5) is ``V' = -e^T e / 2 + s w~^T beta + (1/gamma) w~^T w~' + s (Delta*^ - Delta)``,
so ``w' = -gamma s beta`` cancels the cross term exactly: the sign *as printed* is consistent.
Intuition: if ``u_ad`` is too small (``u_ad < Delta``) the error settles at
``x_c - x ~ (u_ad - Delta)/kp < 0``, i.e. ``s < 0``, and ``w' = -gamma s beta`` raises ``u_ad``.
The scalar-plant tests in ``tests/test_nn2.py`` confirm it (the flipped sign diverges).
Flip it only if your error is defined as ``x - x_c``.

Flat basis ordering (Eq. 30), k-major: index ``j = ((k * 5 + l) * 2 + m) * 4 + n`` for
``phi_k(M) * alpha^l * hn^m * un^n`` with ``k = 0..20, l = 0..4, m = 0..1, n = 0..3``,
``hn = h_ft / 40000`` and ``un = u_i / u_scale_i``. The first 210 entries of the (21, 5, 2)
block, ``phi_k(M) alpha^l hn^m``, are the "base" part shared by all channels; ``beta`` is
``base (x) [1, un, un^2, un^3]``. Hence ``w_i^T beta`` is a cubic polynomial in ``un`` whose
four coefficients are ``base @ W_i`` -- this is what makes the fixed point cheap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from agents.basis import GaussianBank, gaussian_exponent_coeffs, gaussian_rbf, monomials, sigma_pi

__all__ = [
    "CHANNELS",
    "MACH_CENTRES",
    "MACH_ORIGIN",
    "NN2",
    "SIGMA_DEFAULT",
    "W_MAX_DEFAULT",
    "FixedPointResult",
    "NN2Config",
    "adaptation_rate",
    "adaptation_terms",
    "error_signal",
    "lyapunov_p",
    "neighbour_widths",
    "newton_fixed_point",
    "nn2_base",
    "nn2_basis",
    "nn2_basis_channels",
    "p_norm",
    "p_norm_from_gains",
    "project_to_ball",
    "solve_fixed_point",
    "solve_u_ad",
    "u_polynomial_coeffs",
]

FloatOrArray = float | np.ndarray
"""A per-channel quantity as a float (the per-step path) or an array (the array API)."""

CHANNELS = ("phi", "theta", "psi")
SIGMA_DEFAULT = (0.3, 0.3, 0.3)
"""Default e-modification gain per channel (beyond the paper; see the module docstring), chosen
between bounding the noise drift and keeping the learning the paper's scenarios need. In
``benchmarks/long_flight.py`` (level turns, moderate turbulence, 3x the shipped sensor noise,
Mach 0.6 at 10,000 ft) plain Eq. 31 reaches the projection radius in 20 s and departs in the
first minute; with sigma 0.1, 0.3 and 1 the largest weight norm over 3 minutes is 0.79, 0.77
and 0.65 (yaw 0.62, 0.39, 0.30); at 0.3 the 30-minute flights of every NN2 agent keep the
largest norm at 0.69-0.80 with the shipped noise and 0.78-0.87 at 3x. The leakage costs
learning where NN2 must learn much: above NN1's Mach range (``high-g-turn-outside``) the
left-stabilator inversion error of nn1+nn2 is 0.242 deg at sigma 0, 0.270 at 0.1, 0.335 at 0.3
and 0.573 at 1 (nn1 alone: 2.07), so 0.3 keeps the paper's five-fold cut (6.2x) and sigma 1
would not (3.6x). At sigma 1 the shipped high-g-turn, left-stab-loss-30, stuck-rudder and
sensor-noise runs moved by less than 0.5 % in RMS roll-rate and nz error."""
W_MAX_DEFAULT = (8.0, 3.0, 7.0)
"""Default radius of each channel's weight ball (projection, beyond the paper): about three
times the largest norm any shipped scenario reaches with either NN1 (2.8 roll, roll-doublet;
0.85 pitch; 2.3 yaw, stuck-rudder with the nominal NN1), so it never acts there and bounds
the weights everywhere else."""
MACH_ORIGIN = 1.0
"""Mach about which the per-step path expands the Gaussians' exponents (see
:func:`agents.basis.gaussian_exponent_coeffs`): within 2e-13 relative of the direct
evaluation over Mach 0.2-1.8 (tested)."""

# 21 Mach centres over 0.3-1.6, denser in the transonic band (Sec. III.C): spacing 0.10 at low
# Mach grading to 0.05 at 0.80-0.90, 0.03 in 0.94-1.06, 0.04-0.05 up to 1.15 and 0.07-0.10 above.
MACH_CENTRES: tuple[float, ...] = (
    0.30, 0.40, 0.50, 0.60, 0.68, 0.75, 0.80,
    0.85, 0.90, 0.94, 0.97, 1.00, 1.03, 1.06, 1.10, 1.15,
    1.22, 1.30, 1.40, 1.50, 1.60,
)  # fmt: skip


# ----------------------------------------------------------------------------- Lyapunov / errors


def _p_entries(kp: ArrayLike, kd: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Entries ``(p11, p12, p22)`` of Eq. 24."""
    kp = np.asarray(kp, dtype=float)
    kd = np.asarray(kd, dtype=float)
    c = 1.0 + 1.0 / kp
    p12 = 0.5 / kp
    p22 = 0.5 * c / kd
    p11 = 0.5 * kd / kp + 0.5 * kp * c / kd
    return p11, p12, p22


def lyapunov_p(kp: ArrayLike, kd: ArrayLike) -> NDArray[np.float64]:
    """Closed-form ``P`` (Eq. 24) solving ``P A + A^T P = -I`` (Eq. 23), ``A`` from Eq. 11.

    ``A = [[0, 1], [-kp, -kd]]``; ``kp [1/s^2]``, ``kd [1/s]`` broadcast to ``(...)``, result
    ``(..., 2, 2)``, symmetric positive definite for ``kp, kd > 0``.
    """
    p11, p12, p22 = _p_entries(kp, kd)
    p11, p12, p22 = np.broadcast_arrays(p11, p12, p22)
    return np.stack([np.stack([p11, p12], -1), np.stack([p12, p22], -1)], -2)


def error_signal(e: ArrayLike, e_dot: ArrayLike, kp: ArrayLike, kd: ArrayLike) -> np.ndarray:
    """Training signal ``s = e^T P b`` with ``b = [0, 1]^T`` (Eq. 32).

    ``s = e / (2 kp) + (1 + 1/kp) e_dot / (2 kd)`` with the error ``e = x_c - x`` (Eq. 9) in rad
    and ``e_dot = x'_c - x'`` in rad/s. Broadcasts over channels.
    """
    _, p12, p22 = _p_entries(kp, kd)
    return p12 * np.asarray(e, dtype=float) + p22 * np.asarray(e_dot, dtype=float)


def p_norm(e: ArrayLike, e_dot: ArrayLike, P: ArrayLike) -> np.ndarray:
    """``||e||_P = sqrt(e^T P e)`` for ``e = [e, e_dot]`` (Eq. 22); ``P`` is ``(..., 2, 2)``."""
    P = np.asarray(P, dtype=float)
    e = np.asarray(e, dtype=float)
    e_dot = np.asarray(e_dot, dtype=float)
    q = P[..., 0, 0] * e * e + (P[..., 0, 1] + P[..., 1, 0]) * e * e_dot + P[..., 1, 1] * e_dot**2
    return np.sqrt(np.maximum(q, 0.0))


def p_norm_from_gains(e: ArrayLike, e_dot: ArrayLike, kp: ArrayLike, kd: ArrayLike) -> np.ndarray:
    """``||e||_P`` (Eq. 22) with ``P`` from the PD gains (Eq. 24), without forming ``P``."""
    return _p_norm_of_entries(*_p_entries(kp, kd), e, e_dot)


def _p_norm_of_entries(
    p11: ArrayLike, p12: ArrayLike, p22: ArrayLike, e: ArrayLike, e_dot: ArrayLike
) -> np.ndarray:
    """``||e||_P`` (Eq. 22) from the entries of Eq. 24 (:func:`_p_entries`)."""
    e = np.asarray(e, dtype=float)
    e_dot = np.asarray(e_dot, dtype=float)
    return np.sqrt(np.maximum(p11 * e * e + 2.0 * p12 * e * e_dot + p22 * e_dot * e_dot, 0.0))


# ----------------------------------------------------------------------------- configuration


def neighbour_widths(centres: ArrayLike, factor: float = 1.0) -> NDArray[np.float64]:
    """Gaussian widths (std. dev.) = ``factor`` x mean gap to the neighbouring centres.

    End centres use their single gap. ``centres`` must be strictly increasing.
    """
    c = np.asarray(centres, dtype=float)
    if c.size < 2 or np.any(np.diff(c) <= 0):
        raise ValueError("need >= 2 strictly increasing centres")
    gaps = np.diff(c)
    w = np.empty_like(c)
    w[0], w[-1] = gaps[0], gaps[-1]
    w[1:-1] = 0.5 * (gaps[:-1] + gaps[1:])
    return factor * w


def _tuple3(x: Any, name: str) -> tuple[float, float, float]:
    a = np.broadcast_to(np.asarray(x, dtype=float), (3,))
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite")
    return tuple(float(v) for v in a)  # type: ignore[return-value]


@dataclass(frozen=True)
class NN2Config:
    """Configuration of the three NN2 networks (Eqs. 22, 29-31); defaults follow Sec. III.C.

    Basis (Eq. 30): Gaussians in Mach at ``mach_centres`` with std. dev. ``mach_widths``
    (default: :func:`neighbour_widths` x ``mach_width_factor``), ``alpha [rad]`` powers
    ``0..alpha_max_power``, ``h_ft / altitude_scale_ft`` powers ``0..altitude_max_power``,
    ``u_i / u_scale_i`` powers ``0..u_max_power`` (``u_scale`` in rad/s^2, one per channel,
    chosen so the normalized pseudo-control is O(1)).

    Adaptation: ``gamma`` (3,) learning rates; ``dead_zone`` (3,) ``E_i`` on ``||e||_P``
    (Eq. 22; 0 = off, as in the paper); ``sigma`` (3,) e-modification gain (beyond the paper,
    Narendra-Annaswamy: ``w' += -gamma sigma |s| w``; default :data:`SIGMA_DEFAULT`, 0 = off,
    the paper's law); ``w_max`` radius of the ball
    ``||w_i||_2 <= w_max`` enforced by projection after each update (beyond the paper; default
    :data:`W_MAX_DEFAULT`; None = off); ``s_max`` (3,) clip of the training signal ``s_i`` and
    ``un_max`` of ``|u_i / u_scale_i|`` in the update's basis (both beyond the paper; None =
    off): together they bound one step's weight change. Scalars broadcast to the channels.

    Fixed point (Eq. 16): at most ``fixed_point_iterations`` Newton steps, stop when
    ``|u_ad - w^T beta(v - u_ad)| <= fixed_point_tol`` (rad/s^2).

    Defaults ``u_scale = (60, 10, 5)`` rad/s^2 and ``gamma = (1000, 5000, 6000)`` (phi, theta,
    psi), tuned on this F/A-18 (``nnfc-bench``; the numbers are in docs/paper-reproduction.md):
    the adaptation gain NN2 adds is about ``gamma |beta|^2 (P12 e + P22 e')``, and ``|beta|^2``
    grows as ``un^6`` through the cubic ``u`` terms, so ``u_scale`` is set near the largest
    pseudo-controls the maneuvers need (roll accelerations of tens of rad/s^2 in the roll
    doublet) to keep ``|un| <~ 1``. With the first tuning, ``u_scale = (5, 2, 1)``, any
    ``gamma`` above ~100 diverged (the effective gain exploded with ``|u|``) and 100 left NN2
    nearly idle. These values are stable on every shipped scenario with both NN1s and still at
    twice the gains (gain margin >= 2); with the nominal-model NN1 they cut the inversion error
    7-17x on the transonic high-g turns. Tune per application.
    """

    mach_centres: tuple[float, ...] = MACH_CENTRES
    mach_widths: tuple[float, ...] | None = None
    mach_width_factor: float = 1.0
    alpha_max_power: int = 4
    altitude_max_power: int = 1
    u_max_power: int = 3
    altitude_scale_ft: float = 40000.0
    u_scale: tuple[float, float, float] = (60.0, 10.0, 5.0)
    gamma: tuple[float, float, float] = (1000.0, 5000.0, 6000.0)
    dead_zone: tuple[float, float, float] = (0.0, 0.0, 0.0)
    sigma: tuple[float, float, float] = SIGMA_DEFAULT
    w_max: tuple[float, float, float] | None = W_MAX_DEFAULT
    s_max: tuple[float, float, float] | None = None
    un_max: float | None = None
    fixed_point_iterations: int = 10
    fixed_point_tol: float = 1e-10

    def __post_init__(self) -> None:
        c = tuple(float(v) for v in np.asarray(self.mach_centres, dtype=float).ravel())
        object.__setattr__(self, "mach_centres", c)
        if self.mach_widths is None:
            w = tuple(float(v) for v in neighbour_widths(c, self.mach_width_factor))
        else:
            w = tuple(float(v) for v in np.asarray(self.mach_widths, dtype=float).ravel())
        if len(w) != len(c) or min(w) <= 0:
            raise ValueError("mach_widths must be positive, one per centre")
        object.__setattr__(self, "mach_widths", w)
        for name in ("u_scale", "gamma", "dead_zone", "sigma"):
            object.__setattr__(self, name, _tuple3(getattr(self, name), name))
        for name in ("w_max", "s_max"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _tuple3(getattr(self, name), name))
                if min(getattr(self, name)) <= 0:
                    raise ValueError(f"{name} must be positive")
        if min(self.u_scale) <= 0 or self.altitude_scale_ft <= 0:
            raise ValueError("u_scale and altitude_scale_ft must be positive")
        if min(self.gamma) < 0 or min(self.dead_zone) < 0 or min(self.sigma) < 0:
            raise ValueError("gamma, dead_zone and sigma must be >= 0")
        if self.w_max is not None and min(self.w_max) <= 0:
            raise ValueError("w_max must be positive")
        if self.un_max is not None and not self.un_max > 0:
            raise ValueError("un_max must be positive")
        if self.fixed_point_iterations < 1 or self.fixed_point_tol <= 0:
            raise ValueError("need fixed_point_iterations >= 1 and fixed_point_tol > 0")

    @property
    def n_mach(self) -> int:
        """Number of Mach Gaussians (21)."""
        return len(self.mach_centres)

    @property
    def n_base(self) -> int:
        """Size of the shared ``phi_k(M) alpha^l h^m`` block (210)."""
        return self.n_mach * (self.alpha_max_power + 1) * (self.altitude_max_power + 1)

    @property
    def n_basis(self) -> int:
        """Weights per channel (Eq. 30: 21 * 5 * 2 * 4 = 840)."""
        return self.n_base * (self.u_max_power + 1)

    @cached_property
    def centres_array(self) -> np.ndarray:
        return np.array(self.mach_centres)

    @cached_property
    def widths_array(self) -> np.ndarray:
        return np.array(self.mach_widths)

    @cached_property
    def u_scale_array(self) -> np.ndarray:
        return np.array(self.u_scale)


# ----------------------------------------------------------------------------- basis (Eq. 30)


def nn2_base(
    mach: ArrayLike, alpha_rad: ArrayLike, altitude_ft: ArrayLike, config: NN2Config
) -> NDArray[np.float64]:
    """Shared block ``phi_k(M) alpha^l (h/h_scale)^m``, shape ``(...,) -> (..., 210)``, k-major."""
    phi = gaussian_rbf(mach, config.centres_array, config.widths_array)
    a = monomials(alpha_rad, config.alpha_max_power)
    hn = np.asarray(altitude_ft, dtype=float) / config.altitude_scale_ft
    return sigma_pi(phi, a, monomials(hn, config.altitude_max_power))


def nn2_basis(
    mach: ArrayLike,
    alpha_rad: ArrayLike,
    altitude_ft: ArrayLike,
    u: ArrayLike,
    config: NN2Config,
    *,
    channel: int = 0,
) -> NDArray[np.float64]:
    """One channel's basis ``beta = phi_k(M) alpha^l h^m u^n`` (Eq. 30), ``(...) -> (..., 840)``.

    ``u`` is that channel's pseudo-control in rad/s^2, normalized by ``config.u_scale[channel]``.
    Flat ordering k-major: ``j = ((k*5 + l)*2 + m)*4 + n``.
    """
    base = nn2_base(mach, alpha_rad, altitude_ft, config)
    un = np.asarray(u, dtype=float) / config.u_scale[channel]
    return sigma_pi(base, monomials(un, config.u_max_power))


def nn2_basis_channels(
    mach: ArrayLike, alpha_rad: ArrayLike, altitude_ft: ArrayLike, u: ArrayLike, config: NN2Config
) -> NDArray[np.float64]:
    """All three channels at once: ``u (..., 3)`` -> ``beta (..., 3, 840)`` (Eqs. 29-30).

    ``mach``, ``alpha_rad``, ``altitude_ft`` are scalars or ``(...)``; the shared block is
    computed once and combined with each channel's ``u_i / u_scale_i`` powers.
    """
    base = nn2_base(mach, alpha_rad, altitude_ft, config)
    un = np.asarray(u, dtype=float) / config.u_scale_array
    return sigma_pi(base[..., None, :], monomials(un, config.u_max_power))


# ----------------------------------------------------------------------------- adaptation law


def _is_zero(x: Any) -> bool:
    if isinstance(x, (int, float)):
        return x == 0
    return not np.any(x)


def adaptation_terms(
    dt_s: float, s: FloatOrArray, gamma: FloatOrArray, sigma: FloatOrArray,
    active: bool | np.ndarray = True,
) -> tuple[FloatOrArray, FloatOrArray]:  # fmt: skip
    """The adaptation law of NN2 over a span of ``dt_s`` seconds, per channel: the one place it
    is written. Eq. 31 (``w' = -gamma s beta``, Eq. 25's form with ``s = e^T P b`` of Eq. 32)
    with the e-modification (``-gamma sigma |s| w``, beyond the paper) is linear in the weights,

        w' dt_s = learn beta + leak w,   learn = -gamma s dt_s,   leak = -gamma sigma |s| dt_s,

    and both terms are zero where ``active`` is False (inside the dead zone of Eq. 22). Returns
    ``(learn, leak)``. At ``dt_s = 1`` they are the coefficients of ``w'`` itself
    (:func:`adaptation_rate`); one control step (:meth:`NN2.update_values`) integrates the
    leakage exactly, ``w <- exp(leak) w`` (stable for any step), then adds ``learn beta``
    (explicit Euler of the learning term). Floats (the per-step path: ``active`` a bool) or
    arrays broadcast together (``active`` a bool array)."""
    learn = -(gamma * s) * dt_s
    leak = -dt_s * gamma * sigma * abs(s)
    if isinstance(active, (bool, np.bool_)):
        return (learn, leak) if active else (0.0, 0.0)
    return np.where(active, learn, 0.0), np.where(active, leak, 0.0)


def adaptation_rate(
    s: ArrayLike,
    beta: ArrayLike,
    gamma: ArrayLike,
    *,
    weights: ArrayLike | None = None,
    e_norm_p: ArrayLike | None = None,
    dead_zone: ArrayLike = 0.0,
    sigma: ArrayLike = 0.0,
) -> NDArray[np.float64]:
    """Weight rate ``w' = -gamma s beta`` (Eqs. 25, 31), zero inside the dead zone (Eq. 22):
    :func:`adaptation_terms` per unit time.

    ``s (...)`` from :func:`error_signal` (error ``e = x_c - x``), ``beta (..., N)``,
    ``gamma`` broadcast to ``(...)``. The sign is the paper's as printed; it is the one that
    makes the cross term of the Lyapunov derivative (A4-A5) vanish for the error dynamics
    ``e' = A e + b (u_ad - Delta)`` (Eq. 10) with ``u = v - u_ad`` (Eq. 7), see module doc.

    Options: ``sigma > 0`` adds the e-modification ``-gamma sigma |s| w`` (needs ``weights``);
    if ``e_norm_p`` (``||e||_P``, Eq. 22) is given, ``w'`` is exactly 0 where
    ``e_norm_p <= dead_zone`` (required when any ``dead_zone > 0``).
    """
    if not _is_zero(sigma) and weights is None:
        raise ValueError("e-modification (sigma > 0) needs the current weights")
    if e_norm_p is None and not _is_zero(dead_zone):
        raise ValueError("a dead zone needs e_norm_p = ||e||_P")
    active = True if e_norm_p is None else np.asarray(e_norm_p) > dead_zone
    s, gamma, sigma = (np.asarray(x, dtype=float) for x in (s, gamma, sigma))
    learn, leak = adaptation_terms(1.0, s, gamma, sigma, active)
    w_dot = np.asarray(learn)[..., None] * beta
    if not _is_zero(sigma):
        w_dot += np.asarray(leak)[..., None] * weights
    return w_dot


def project_to_ball(w: ArrayLike, w_max: ArrayLike | None) -> NDArray[np.float64]:
    """Radial projection onto ``{||w_i||_2 <= w_max}`` along the last axis (beyond the paper).

    ``w_max`` broadcasts to ``w.shape[:-1]``; ``None`` returns ``w`` unchanged. Rows inside the
    ball are returned bit-identical.
    """
    w = np.asarray(w, dtype=float)
    if w_max is None:
        return w
    norm = np.sqrt(np.einsum("...i,...i->...", w, w))
    outside = np.asarray(norm > w_max)
    if not outside.any():
        return w
    scale = np.where(outside, np.divide(w_max, np.where(outside, norm, 1.0)), 1.0)
    return w * scale[..., None]


# ----------------------------------------------------------------------------- fixed point (16)


class FixedPointResult(NamedTuple):
    """Solution of Eq. 16 per channel.

    ``u_ad`` (rad/s^2); ``converged`` (bool); ``residual = u_ad - w^T beta(v - u_ad)``;
    ``iterations`` (max Newton steps over channels); ``margin = 1 + d(w^T beta)/du`` at the
    solution, i.e. ``dG/du_ad``: the fixed point is locally unique and well conditioned while
    ``margin`` is well above 0 (it is 1 for weights that do not depend on ``u``). As it goes to
    0 the solution folds (Assumption 1 fails locally) and ``u_ad ~ 1/margin`` blows up.
    """

    u_ad: np.ndarray
    converged: np.ndarray
    residual: np.ndarray
    iterations: int
    margin: np.ndarray


def u_polynomial_coeffs(
    weights: ArrayLike, base: ArrayLike, u_max_power: int
) -> NDArray[np.float64]:
    """Coefficients ``c_n`` of ``w^T beta = sum_n c_n un^n`` for a ``base (x) un^n`` basis.

    ``weights (..., B*(u_max_power+1))`` in k-major order with ``n`` fastest, ``base (..., B)``
    (broadcast against the weights' leading dims) -> ``(..., u_max_power + 1)``.
    """
    w = np.asarray(weights, dtype=float)
    b = np.asarray(base, dtype=float)
    W = w.reshape(*w.shape[:-1], b.shape[-1], u_max_power + 1)
    return np.matmul(b[..., None, :], W)[..., 0, :]


def _root_fallback(
    cs: list[float], v: float, u_scale: float, a0: float, tol: float
) -> tuple[float, float, bool, float] | None:
    """Fallback when Newton fails: the real roots of the polynomial form of Eq. 16.

    With ``u_ad = v - u_scale z`` Eq. 16 reads ``p(z) + u_scale z - v = 0``; solve it by the
    companion matrix, take the real root whose ``u_ad`` is nearest ``a0`` and polish it with
    Newton. Returns ``(u_ad, residual, converged, margin)`` or None if there is no real root.
    """
    q = np.array(cs, dtype=float)
    q[0] -= v
    if q.size > 1:
        q[1] += u_scale
    if not np.all(np.isfinite(q)) or q.size < 2:
        return None
    nz = np.nonzero(q)[0]
    q = q[: nz[-1] + 1] if nz.size else q[:1]
    if q.size < 2:
        return None
    roots = np.polynomial.polynomial.polyroots(q)
    scale = 1.0 + np.abs(roots)
    real = roots[np.abs(roots.imag) <= 1e-7 * scale].real
    if real.size == 0:
        return None
    cand = v - u_scale * real
    a = float(cand[np.argmin(np.abs(cand - a0))])
    inv_s = 1.0 / u_scale
    dc = [n * cs[n] * inv_s for n in range(1, len(cs))]
    g = gp = 0.0
    for _ in range(3):
        z = (v - a) * inv_s
        g = a - float(np.polynomial.polynomial.polyval(z, cs))
        gp = 1.0 + (float(np.polynomial.polynomial.polyval(z, dc)) if dc else 0.0)
        if abs(g) <= tol or gp == 0.0:
            break
        a -= g / gp
    return a, g, abs(g) <= tol, gp


def solve_fixed_point(
    coeffs: ArrayLike,
    v: ArrayLike,
    u_scale: ArrayLike,
    *,
    u_ad0: ArrayLike | None = None,
    max_iter: int = 10,
    tol: float = 1e-10,
) -> FixedPointResult:
    """Solve ``u_ad = p((v - u_ad) / u_scale)`` with ``p(z) = sum_n coeffs[..., n] z^n`` (Eq. 16).

    Newton's method on the scalar residual ``G(a) = a - p((v - a)/u_scale)``,
    ``G'(a) = 1 + p'(z)/u_scale``, per channel (:func:`newton_fixed_point`, broadcast over the
    leading dimensions of ``coeffs``, ``v``, ``u_scale`` and ``u_ad0``), warm-started at ``u_ad0``
    (previous step's solution; 0 if None); each channel stops when ``|G| <= tol`` or after
    ``max_iter`` steps (``iterations`` is the most any channel took). Newton is used rather than
    the plain iteration ``a <- p(z)`` because it also converges where ``|p'(z)| >= u_scale`` (no
    contraction) and needs 1-2 steps from a warm start. If Newton does not converge (far from
    the warm start, strongly nonlinear weights), the real roots of the polynomial form
    ``p(z) + u_scale z - v = 0`` are computed (companion matrix) and the one nearest ``u_ad0`` is
    taken; if that fails too (no real root, possible only for even ``u_max_power``) the last
    Newton iterate is returned with ``converged = False`` (non-finite iterates are replaced by
    ``u_ad0``).
    """
    c = np.asarray(coeffs, dtype=float)
    a0 = 0.0 if u_ad0 is None else u_ad0
    shape = np.broadcast_shapes(c.shape[:-1], np.shape(v), np.shape(u_scale), np.shape(a0))
    cb = np.broadcast_to(c, (*shape, c.shape[-1]))
    kb = np.broadcast_to(1.0 / np.asarray(u_scale, dtype=float), shape)
    vb, ab = (np.broadcast_to(np.asarray(x, dtype=float), shape) for x in (v, a0))
    out = np.empty((4, *shape))
    conv = np.empty(shape, dtype=bool)
    iterations = 0
    for idx in np.ndindex(shape):
        a, g, ok, margin, it = newton_fixed_point(
            cb[idx].tolist(), float(vb[idx]), float(kb[idx]), float(ab[idx]), max_iter, tol
        )
        out[(slice(None), *idx)] = (a, g, margin, 0.0)
        conv[idx] = ok
        iterations = max(iterations, it)
    return FixedPointResult(out[0], conv, out[1], iterations, out[2])


def newton_fixed_point(
    cs: list[float], vi: float, ki: float, ai0: float, max_iter: int, tol: float
) -> tuple[float, float, bool, float, int]:
    """Eq. 16 for one channel in Python floats (the kernel of :func:`solve_fixed_point` and of
    NN2's per-step path): coefficients ``cs`` (c_0 ..), ``v``, ``1 / u_scale``, warm start
    (rad/s^2); returns ``(u_ad, residual, converged, margin, iterations)``, with the root
    fallback of :func:`solve_fixed_point`."""
    ai = ai0
    it = 0
    if len(cs) == 4:  # the paper's cubic in u (Eq. 30), unrolled
        c0, c1, c2, c3 = cs
        d1, d2, d3 = c1 * ki, 2.0 * c2 * ki, 3.0 * c3 * ki
        while True:
            z = (vi - ai) * ki
            g = ai - (((c3 * z + c2) * z + c1) * z + c0)
            if abs(g) <= tol or it >= max_iter:
                break
            gp = 1.0 + (d3 * z + d2) * z + d1
            ai -= g / (gp if gp != 0.0 else 1e-12)
            it += 1
        gp = 1.0 + (d3 * z + d2) * z + d1
    else:
        rc = cs[::-1]  # c_deg .. c_0 (Horner order)
        dc = [n * cs[n] * ki for n in range(len(cs) - 1, 0, -1)]  # p'(z)/u_scale
        while True:
            z = (vi - ai) * ki
            p = 0.0
            for cn in rc:
                p = p * z + cn
            g = ai - p
            if abs(g) <= tol or it >= max_iter:
                break
            dp = 0.0
            for cn in dc:
                dp = dp * z + cn
            gp = 1.0 + dp
            ai -= g / (gp if gp != 0.0 else 1e-12)
            it += 1
        dp = 0.0
        for cn in dc:
            dp = dp * z + cn
        gp = 1.0 + dp
    ok = abs(g) <= tol
    if not ok:  # rare: real roots of the polynomial form, nearest the warm start
        fb = _root_fallback(cs, vi, 1.0 / ki, ai0, tol)
        if fb is not None and (fb[2] or not math.isfinite(ai)):
            ai, g, ok, gp = fb
        if not math.isfinite(ai):
            ai = ai0
    return ai, g, ok, gp, it


def solve_u_ad(
    weights: ArrayLike,
    base_basis_parts: ArrayLike,
    u_pd_plus_xddot_c: ArrayLike,
    config: NN2Config,
    *,
    u_ad0: ArrayLike | None = None,
) -> FixedPointResult:
    """Fixed point of Eq. 16 for the three channels: ``u_ad = w^T beta(M, alpha, h, v - u_ad)``.

    ``weights (3, 840)``, ``base_basis_parts`` = :func:`nn2_base` ``(210,)`` (or ``(3, 210)``),
    ``v = u_pd + x''_c`` ``(3,)`` in rad/s^2. See :func:`solve_fixed_point` for the method and
    the non-convergence behaviour.
    """
    c = u_polynomial_coeffs(weights, base_basis_parts, config.u_max_power)
    return solve_fixed_point(
        c,
        u_pd_plus_xddot_c,
        config.u_scale_array,
        u_ad0=u_ad0,
        max_iter=config.fixed_point_iterations,
        tol=config.fixed_point_tol,
    )


# ----------------------------------------------------------------------------- stateful network


class NN2:
    """The three on-line networks NN2_phi, NN2_theta, NN2_psi (Eqs. 29-31) and their state.

    Per control step: ``u_ad, beta, info = nn2.output(M, alpha, h, v)`` with
    ``v = u_pd + x''_c`` (3,), apply ``u = v - u_ad`` (Eq. 7), then
    ``nn2.update(dt, e, e_dot, beta, kp, kd)`` with ``e = x_c - x`` (Eq. 9) at the same step.

    Diagnostics after each call: ``weights`` (3, 840), ``weight_norms`` (3,), ``u_ad`` (3,),
    ``u`` (3,), ``converged`` (3,), ``s`` (3,), ``e_norm_p`` (3,), ``dead_zone_active`` (3,).

    Caveat (u in the basis, Eq. 30): the learned slope ``d u_ad / d u`` is only weakly
    identifiable when ``u`` is nearly a function of the other inputs along the trajectory; if
    it drifts to 1 the fixed point of Eq. 16 folds (``info["margin"] -> 0``) and ``u_ad``
    blows up. Too large ``gamma`` or too small ``u_scale`` make this likely; e-modification,
    projection and persistent excitation help. Monitor ``info["margin"]``.
    """

    def __init__(self, config: NN2Config | None = None) -> None:
        self.config = config if config is not None else NN2Config()
        cfg = self.config
        self._centres = cfg.centres_array
        self._widths = cfg.widths_array
        self._neg_half_inv_w2 = -0.5 / self._widths**2
        n_l, n_m = cfg.alpha_max_power + 1, cfg.altitude_max_power + 1
        self._l_exp = np.repeat(np.arange(n_l), n_m)  # (l, m) of the alpha^l h^m terms, m fastest
        self._m_exp = np.tile(np.arange(n_m), n_l)
        self._inv_h = 1.0 / cfg.altitude_scale_ft
        self._u_scale = cfg.u_scale_array
        self._inv_u = 1.0 / self._u_scale
        self._inv_u_t = tuple(self._inv_u.tolist())
        self._dead_zone = np.array(cfg.dead_zone)
        self._dead_zone_on = any(cfg.dead_zone)
        self._p_key: Any = None
        self._p: tuple[np.ndarray, ...] = _p_entries(np.ones(3), np.ones(3))
        self._p_gains: tuple[Any, Any] = (None, None)
        self._p_values: tuple[tuple[float, ...], ...] = ((), (), ())
        self._leaky = any(cfg.sigma)  # the e-modification is on in some channel
        self._w_max = None if cfg.w_max is None else np.array(cfg.w_max)
        # The per-step path (output_values, update_values) keeps all 21 Mach Gaussians, so the
        # forward pass and the Eq. 31 update are the full ones. (Restricting both to the rows
        # with phi_k >= 1e-16 would not pay: the wide low- and high-Mach Gaussians stay active
        # while the narrow transonic ones drop out, so that set is not contiguous, and on the
        # high-g turn it still spans 19-21 of the 21 rows.)
        nb, n_u = cfg.n_base, cfg.u_max_power + 1
        self._n_u = n_u
        self._paper_powers = cfg.alpha_max_power == 4 and cfg.altitude_max_power == 1
        self._fp_settings = (cfg.fixed_point_iterations, cfg.fixed_point_tol)
        # phi_k(M) = exp(Q @ (1, dM, dM^2)), dM = M - MACH_ORIGIN (gaussian_exponent_coeffs)
        self._phi_q = gaussian_exponent_coeffs(self._centres, self._widths, MACH_ORIGIN)
        self._bank = GaussianBank([self._phi_q], (MACH_ORIGIN,))
        self._phi_col = self._bank.values.reshape(-1, 1)  # phi_k(M) as a column
        # X (3, 3 nb) is block diagonal, X[i, i nb + b] = base[b]: then X @ W.reshape(3 nb, n_u)
        # is every channel's cubic coefficients (Eq. 30) and X^T @ C the rank-one update
        # base (x) C_i of each channel (Eq. 31), each one BLAS product. X is a view of a
        # (3, 4 nb) buffer whose first nb columns are exactly its diagonal blocks (so those are
        # written in one assignment).
        buf = np.zeros(12 * nb)
        self._x = buf[: 9 * nb].reshape(3, 3 * nb)
        self._x_t = self._x.T
        self._x_blocks = buf.reshape(3, 4 * nb)[:, :nb]
        self._base_2d = np.empty((cfg.n_mach, n_l * n_m))  # the base, k-major (scratch)
        self._base_view = self._base_2d.reshape(nb)
        self._c = np.empty((3, n_u))  # the update's C (scratch)
        self._c_flat = self._c.reshape(3 * n_u)
        self._w_step = np.empty((3 * nb, n_u))  # dt * w' of one step, rows (channel, base)
        self._w_step_flat = self._w_step.reshape(3, cfg.n_basis)
        self.weights = np.zeros((3, cfg.n_basis))
        self._w_src: np.ndarray | None = None  # the weights array self._w2 views
        self._w2: np.ndarray | None = None
        self.reset()

    def reset(self) -> None:
        """Zero the weights and all diagnostics (start of an episode)."""
        self.weights[...] = 0.0
        zero = (0.0, 0.0, 0.0)
        self._u_ad = self._u = self._s = self._e = self._e_dot = self._un = zero
        self._converged = (True, True, True)
        self._e_norm: np.ndarray | None = None
        self._x[...] = 0.0
        self._base_2d[...] = 0.0
        self._fp: tuple = ()  # newton_fixed_point's results per channel

    u_ad = property(lambda self: np.array(self._u_ad, dtype=float), doc="Last u_ad (3,).")
    u = property(lambda self: np.array(self._u, dtype=float), doc="Last u = v - u_ad (3,).")
    converged = property(
        lambda self: np.array(self._converged, dtype=bool), doc="Eq. 16 solved, per channel."
    )
    s = property(lambda self: np.array(self._s, dtype=float), doc="Last s = e^T P b (3,).")

    @property
    def weight_norms(self) -> np.ndarray:
        """``||w_i||_2`` per channel (3,)."""
        return np.sqrt(np.einsum("ij,ij->i", self.weights, self.weights))

    def base(self, mach: float, alpha_rad: float, altitude_ft: float) -> np.ndarray:
        """Shared block ``phi_k(M) alpha^l h^m`` (210,) at one flight condition.

        Same values as :func:`nn2_base` (tested), specialised for scalar inputs: the
        ``alpha^l h^m`` sigma-pi terms come from precomputed (l, m) exponent tables and are
        combined with the Mach Gaussians in one outer product.
        """
        t = np.subtract(mach, self._centres)
        phi = np.exp(t * t * self._neg_half_inv_w2)
        power = np.power
        ah = power(alpha_rad, self._l_exp) * power(altitude_ft * self._inv_h, self._m_exp)
        return (phi[:, None] * ah).ravel()

    def output(
        self, mach: float, alpha_rad: float, altitude_ft: float, v: ArrayLike
    ) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
        """``u_ad`` (3,) [rad/s^2] solving Eq. 16, the basis ``beta`` (3, 840) at ``u = v - u_ad``
        and ``info`` (converged, residual, iterations, margin, u); ``v = u_pd + x''_c`` (3,).

        Newton on Eq. 16 per channel (see :func:`solve_fixed_point`), warm-started at the
        previous ``u_ad``; on non-convergence the last iterate is used and
        ``info["converged"]`` is False. Watch ``info["margin"]`` (see
        :class:`FixedPointResult`): values near 0 mean the learned ``d u_ad / d u`` approaches 1.
        """
        v0, v1, v2 = np.broadcast_to(np.asarray(v, dtype=float), (3,)).tolist()
        self.output_values(mach, alpha_rad, altitude_ft, v0, v1, v2)
        r = self._fp
        info = {
            "converged": self.converged,
            "residual": np.array([ri[1] for ri in r]),
            "iterations": max(ri[4] for ri in r),
            "margin": np.array([ri[3] for ri in r]),
            "u": self.u,
        }
        return self.u_ad, self._beta(), info

    def _alpha_h_terms(self, alpha_rad: float, hn: float) -> list[float]:
        """The ``alpha^l hn^m`` sigma-pi terms (m fastest) by repeated products (Eq. 30)."""
        cfg = self.config
        ap = [1.0]
        for _ in range(cfg.alpha_max_power):
            ap.append(ap[-1] * alpha_rad)
        hp = [1.0]
        for _ in range(cfg.altitude_max_power):
            hp.append(hp[-1] * hn)
        return [a * h for a in ap for h in hp]

    def output_values(
        self, mach: float, alpha_rad: float, altitude_ft: float, v0: float, v1: float, v2: float
    ) -> tuple[tuple[float, float, float], tuple[bool, bool, bool]]:
        """:meth:`output` in plain floats (the per-step path): ``(u_ad, converged)`` as
        3-tuples for ``v = (v0, v1, v2)`` (rad/s^2); the base is kept for
        :meth:`update_values`.

        The base ``phi_k(M) alpha^l h^m`` (Eq. 30; all 21 Gaussians, see ``__init__``) is
        written into the block-diagonal ``X``, every channel's cubic coefficients in ``u``
        are ``X @ W`` in one product, and the Eq. 16 Newton solve runs per channel in floats
        (:func:`newton_fixed_point`)."""
        self._bank.evaluate(mach)  # phi_k = exp(-0.5 ((M - c_k) / w_k)^2), expanded
        return self.output_from_gaussians(self._phi_col, alpha_rad, altitude_ft, v0, v1, v2)

    def mach_exponents(self, with_alpha: bool = False) -> np.ndarray:
        """The Mach Gaussians' exponents (n_mach, 3) as quadratics ``(1, dM, dM^2)`` in
        ``dM = M - MACH_ORIGIN`` (:class:`agents.basis.GaussianBank`); ``with_alpha`` appends
        two zero columns for a bank over ``(1, dM, dM^2, da, da^2)`` shared with NN1."""
        q = self._phi_q
        return np.column_stack([q, np.zeros((len(q), 2))]) if with_alpha else q.copy()

    def output_from_gaussians(
        self, phi: np.ndarray, alpha_rad: float, altitude_ft: float, v0: float, v1: float,
        v2: float,
    ) -> tuple[tuple[float, float, float], tuple[bool, bool, bool]]:  # fmt: skip
        """:meth:`output_values` with the Mach Gaussians ``phi`` (n_mach, 1) already evaluated
        (``exp`` of :meth:`mach_exponents` at the point, e.g. in a
        :class:`agents.basis.GaussianBank` shared with NN1); rad, ft, rad/s^2."""
        hn = altitude_ft * self._inv_h
        if self._paper_powers:  # the paper's alpha^0..4 h^0..1, unrolled
            al2 = alpha_rad * alpha_rad
            al3, al4 = al2 * alpha_rad, al2 * al2
            ah: Any = (1.0, hn, alpha_rad, alpha_rad * hn, al2, al2 * hn, al3, al3 * hn, al4,
                       al4 * hn)  # fmt: skip
        else:
            ah = self._alpha_h_terms(alpha_rad, hn)
        np.multiply(phi, ah, out=self._base_2d)  # the base
        self._x_blocks[...] = self._base_view  # ... in each channel's block of X
        w = self.weights
        if w is not self._w_src:  # the weights array was replaced
            self._w_src = w
            self._w2 = w.reshape(-1, self._n_u) if w.flags.c_contiguous else None
        w2 = self._w2 if self._w2 is not None else w.reshape(-1, self._n_u)
        # = u_polynomial_coeffs(weights, base) for the three channels
        c0, c1, c2 = self._x.dot(w2).tolist()
        n_iter, tol = self._fp_settings
        (k0, k1, k2), (a0, a1, a2) = self._inv_u_t, self._u_ad
        r0 = newton_fixed_point(c0, v0, k0, a0, n_iter, tol)
        r1 = newton_fixed_point(c1, v1, k1, a1, n_iter, tol)
        r2 = newton_fixed_point(c2, v2, k2, a2, n_iter, tol)
        self._fp = (r0, r1, r2)
        u_ad = self._u_ad = (r0[0], r1[0], r2[0])
        conv = self._converged = (r0[2], r1[2], r2[2])
        u0, u1, u2 = self._u = (v0 - u_ad[0], v1 - u_ad[1], v2 - u_ad[2])
        self._un = (u0 * k0, u1 * k1, u2 * k2)  # u / u_scale
        return u_ad, conv

    def hold(self) -> tuple[tuple[float, float, float], tuple[bool, bool, bool]]:
        """The last ``(u_ad, converged)`` again, without solving Eq. 16: for a step whose
        inputs are not trusted (skip :meth:`update_values` on it too)."""
        return self._u_ad, self._converged

    def _beta(self) -> np.ndarray:
        """The basis ``beta`` (3, 840) of the last output: ``base (x) un^n`` (Eq. 30), the one
        :meth:`update_values` adapts along (``un`` saturated at ``un_max``)."""
        un_pow = np.array(self._u_powers(1.0, 1.0, 1.0)).reshape(3, self._n_u)
        return np.einsum("b,cn->cbn", self._base_view, un_pow).reshape(3, -1)

    def _u_powers(self, g0: float, g1: float, g2: float) -> list[float]:
        """``g_i un_i^n`` for ``n = 0..u_max_power``, channel after channel (3 * n_u): the u
        factor of the basis (Eq. 30) of the last output, scaled by ``g_i``, by repeated
        products ``((g u) u) u``; ``un = u / u_scale`` saturates at ``un_max``
        (:class:`NN2Config`). ``g = 1`` gives the powers themselves."""
        u0, u1, u2 = self._un
        m = self.config.un_max
        if m is not None:
            u0, u1, u2 = (min(max(x, -m), m) for x in (u0, u1, u2))
        if self._n_u == 4:  # the paper's cubic in u, unrolled
            v0, v1, v2 = g0 * u0 * u0, g1 * u1 * u1, g2 * u2 * u2
            return [g0, g0 * u0, v0, v0 * u0, g1, g1 * u1, v1, v1 * u1,
                    g2, g2 * u2, v2, v2 * u2]  # fmt: skip
        out = []
        for g, u in ((g0, u0), (g1, u1), (g2, u2)):
            for _ in range(self._n_u):
                out.append(g)
                g *= u
        return out

    def update(
        self, dt_s: float, e: ArrayLike, e_dot: ArrayLike, beta: ArrayLike | None,
        kp: ArrayLike, kd: ArrayLike,
    ) -> None:  # fmt: skip
        """One step of ``dt_s`` seconds of the adaptation law (Eq. 31, :func:`adaptation_terms`)
        for the basis ``beta`` (3, 840) of the last :meth:`output` (array API of
        :meth:`update_values`; a ``beta`` given must be that one, None takes it): errors
        ``e = x_c - x`` (3,) [rad] and ``e_dot`` (3,) [rad/s], PD gains ``kp, kd`` (3,) defining
        ``P`` (Eq. 24)."""
        if beta is not None and not np.allclose(beta, self._beta(), rtol=1e-9, atol=1e-12):
            raise ValueError("NN2.update: beta is not the basis of the last output")
        ro = []
        for g in (kp, kd):
            a = np.array(np.broadcast_to(np.asarray(g, dtype=float), (3,)))
            a.setflags(write=False)
            ro.append(a)
        e3 = tuple(np.broadcast_to(np.asarray(e, dtype=float), (3,)).tolist())
        ed3 = tuple(np.broadcast_to(np.asarray(e_dot, dtype=float), (3,)).tolist())
        self.update_values(dt_s, e3, ed3, ro[0], ro[1])

    def update_values(
        self,
        dt_s: float,
        e: tuple[float, float, float],
        e_dot: tuple[float, float, float],
        kp: np.ndarray,
        kd: np.ndarray,
    ) -> None:
        """One step of the adaptation law (:func:`adaptation_terms`: Eq. 31 with Eq. 32, the
        e-modification and the dead zone of Eq. 22) over ``dt_s`` seconds for the ``beta`` of
        the last :meth:`output_values`, the errors ``e`` [rad] and ``e_dot`` [rad/s] as
        3-tuples (the per-step path). Stages: ``s_i`` (Eq. 32; ``s_max`` clips it), the law's
        ``(learn_i, leak_i)`` (zero for a channel inside its dead zone, ``||e_i||_P <= E_i``),
        the leakage integrated exactly (``w_i *= exp(leak_i)``), the learning term by explicit
        Euler (``w_i += learn_i beta_i = base (x) learn_i un_i^n``, one product ``X^T C``, see
        ``__init__``, in place), then projection onto ``||w_i|| <= w_max_i``.
        ``P`` (Eq. 24) is cached while ``kp`` and ``kd`` are the same read-only arrays."""
        if (
            kp is not self._p_gains[0]
            or kd is not self._p_gains[1]
            or kp.flags.writeable
            or kd.flags.writeable
        ):
            p11, p12, p22 = self._p_cached(kp, kd)
            self._p_gains = (kp, kd)
            self._p_values = (tuple(p12.tolist()), tuple(p22.tolist()), tuple(p11.tolist()))
        (p0, p1, p2), (q0, q1, q2), _ = self._p_values
        s = self._s = (p0 * e[0] + q0 * e_dot[0], p1 * e[1] + q1 * e_dot[1],
                       p2 * e[2] + q2 * e_dot[2])  # fmt: skip
        self._e, self._e_dot, self._e_norm = e, e_dot, None
        cfg = self.config
        if cfg.s_max is not None:
            s = tuple(min(max(si, -m), m) for si, m in zip(s, cfg.s_max, strict=True))
        active = (True, True, True)
        if self._dead_zone_on:
            active = tuple((self.e_norm_p > self._dead_zone).tolist())
        (l0, k0), (l1, k1), (l2, k2) = (
            adaptation_terms(dt_s, si, gi, sg, a)
            for si, gi, sg, a in zip(s, cfg.gamma, cfg.sigma, active, strict=True)
        )
        if self._leaky:  # w <- exp(leak) w: the e-modification over the step, exactly
            self.weights *= np.array((math.exp(k0), math.exp(k1), math.exp(k2)))[:, None]
        self._add_step(l0, l1, l2)
        if self._w_max is not None:
            w = project_to_ball(self.weights, self._w_max)
            if w is not self.weights:
                self.weights[...] = w

    def _add_step(self, g0: float, g1: float, g2: float) -> None:
        """``w_i += base (x) (g_i un_i^n)`` = ``g_i beta_i`` (in place, one product): the learning
        term of one step, ``g_i`` the ``learn`` of :func:`adaptation_terms`, ``g_i un_i^n``
        from :meth:`_u_powers`."""
        self._c_flat[:] = self._u_powers(g0, g1, g2)
        np.dot(self._x_t, self._c, out=self._w_step)
        w = self.weights
        np.add(w, self._w_step_flat, out=w)

    def _p_cached(self, kp: ArrayLike, kd: ArrayLike) -> tuple[np.ndarray, ...]:
        """Eq. 24 entries, recomputed only when the gain values change."""
        key = (np.asarray(kp, dtype=float).tolist(), np.asarray(kd, dtype=float).tolist())
        if key != self._p_key:
            self._p_key = key
            self._p = _p_entries(kp, kd)
        return self._p

    @property
    def e_norm_p(self) -> np.ndarray:
        """``||e_i||_P`` (Eq. 22) at the last :meth:`update` (3,)."""
        if self._e_norm is None:
            self._e_norm = _p_norm_of_entries(*self._p, self._e, self._e_dot)
        return self._e_norm

    @property
    def dead_zone_active(self) -> np.ndarray:
        """Per channel: was ``||e||_P <= E`` (no adaptation) at the last :meth:`update` (3,)."""
        return self.e_norm_p <= self._dead_zone
