"""Wings-level, constant-altitude trim of a batch of twin aircraft at once.

The same problem as :func:`nnfc_gym.plant.trim_level_flight` solves on JSBSim: unknowns the
angle of attack, the symmetric stabilator and (unless fixed) the throttle; residuals the
body accelerations at the initial condition, ``wdot/g``, ``10 qdot`` and ``udot/g``
(the plant's scaling), driven to zero by Newton's method with a finite-difference Jacobian,
every aircraft's 3x3 system solved together. The twin's dynamics are held to JSBSim's by
the fidelity tests, so its trim is the plant's to the solver tolerance.
"""

from __future__ import annotations

import numpy as np

from nnfc_gym.plant import SURFACE_LIMITS_DEG
from nnfc_gym.plant.trim import ALPHA_RANGE_DEG
from nnfc_gym.twin.sim import IC_PASSES
from nnfc_gym.units import G0_FPS2

_STEPS = (1e-6, 1e-6, 1e-7)  # finite-difference steps: alpha deg, stab deg, throttle
DEFAULT_GUESS = (4.0, -2.0, 0.6)
"""Start of the Newton iteration (alpha deg, stabilator deg, throttle) off the guess table."""
GUESS_MACH = np.round(np.arange(0.3, 1.21, 0.1), 10)
GUESS_ALTITUDE_FT = np.arange(0.0, 40_001.0, 5_000.0)
_guess_table: dict[str, np.ndarray] = {}


def guess_table() -> dict[str, np.ndarray]:
    """Level-flight trims of a nominal twin over :data:`GUESS_MACH` x :data:`GUESS_ALTITUDE_FT`
    (throttle trimmed), computed once per process by :func:`trim_batch` itself (one batch):
    ``alpha_deg``, ``stabilator_deg``, ``throttle`` as ``(mach, altitude)`` arrays, NaN where
    no trim exists. Only a starting point: every trim is still solved to its tolerance."""
    if not _guess_table:
        from nnfc_gym.twin.sim import F18Twin

        mm, hh = np.meshgrid(GUESS_MACH, GUESS_ALTITUDE_FT, indexing="ij")
        twin = F18Twin(mm.size)
        t = trim_batch(twin, mach=mm.ravel(), altitude_ft=hh.ravel(), guess=False, iterations=10)
        for key in ("alpha_deg", "stabilator_deg", "throttle"):
            v = np.where(t["ok"], t[key], np.nan)
            _guess_table[key] = v.reshape(mm.shape)
    return _guess_table


def initial_guess(mach, altitude_ft) -> np.ndarray:
    """``(3, m)`` starting points (alpha deg, stabilator deg, throttle): the :func:`guess_table`
    interpolated bilinearly (clamped to its range), :data:`DEFAULT_GUESS` where a corner of the
    cell has no trim."""
    from scipy.interpolate import RegularGridInterpolator

    table = guess_table()
    pts = np.stack(
        [
            np.clip(mach, GUESS_MACH[0], GUESS_MACH[-1]),
            np.clip(altitude_ft, GUESS_ALTITUDE_FT[0], GUESS_ALTITUDE_FT[-1]),
        ],
        axis=-1,
    )
    out = []
    for key, default in zip(("alpha_deg", "stabilator_deg", "throttle"), DEFAULT_GUESS,
                            strict=True):  # fmt: skip
        v = RegularGridInterpolator((GUESS_MACH, GUESS_ALTITUDE_FT), table[key])(pts)
        out.append(np.where(np.isfinite(v), v, default))
    return np.array(out)


def _residual(twin, idx, x, cond, throttle, passes) -> np.ndarray:
    thr = x[2] if throttle is None else throttle
    twin.set_initial_condition(idx, alpha_deg=x[0], stabilator_deg=x[1], throttle=thr,
                               passes=passes, **cond)  # fmt: skip
    r = [twin.uvwdot[2, idx] / G0_FPS2, 10.0 * twin.pqrdot[1, idx]]
    if throttle is None:
        r.append(twin.uvwdot[0, idx] / G0_FPS2)
    return np.array(r)


def _jacobian(twin, idx, x, r, cond, throttle, passes) -> np.ndarray:
    """Finite-difference Jacobian ``(m, nx, nx)`` of :func:`_residual` at ``x``."""
    nx = len(x)
    jac = np.empty((len(idx), nx, nx))
    for j in range(nx):
        xp = x.copy()
        xp[j] += _STEPS[j]
        jac[:, :, j] = ((_residual(twin, idx, xp, cond, throttle, passes) - r) / _STEPS[j]).T
    return jac


def trim_batch(
    twin, idx=slice(None), *, mach, altitude_ft, heading_deg=0.0, throttle=None,
    iterations: int = 30, tol: float = 1e-10, guess: bool = True,
) -> dict[str, np.ndarray]:  # fmt: skip
    """Trim aircraft ``idx`` of ``twin`` for level flight and leave them there (time 0).

    ``mach``, ``altitude_ft`` (ft), ``heading_deg`` and a fixed ``throttle`` (0..1, or None
    to trim it) broadcast over the selection. Returns arrays over the selection:
    ``alpha_deg``, ``stabilator_deg``, ``throttle``, ``residual`` (max abs, in g and
    10 rad/s^2) and ``ok`` (converged within alpha -10..35 deg, stabilator travel and
    throttle 0..1, as the plant's trim requires). ``guess``: start from
    :func:`initial_guess` (else from :data:`DEFAULT_GUESS`); the solution is the same to
    the tolerance, in about half the iterations."""
    idx = twin.indices(idx)
    m = len(idx)
    cond = {
        "mach": np.broadcast_to(np.asarray(mach, float), (m,)),
        "altitude_ft": np.broadcast_to(np.asarray(altitude_ft, float), (m,)),
        "heading_deg": np.broadcast_to(np.asarray(heading_deg, float), (m,)),
    }
    fixed = None if throttle is None else np.broadcast_to(np.asarray(throttle, float), (m,))
    nx = 2 if fixed is not None else 3
    if guess:
        x = initial_guess(cond["mach"], cond["altitude_ft"])[:nx]
    else:
        x = np.array([np.full(m, v) for v in DEFAULT_GUESS])[:nx]
    passes = 2  # alpha-dot memory one pass deep while far from the root, then converged
    jac, last, at_x = None, np.inf, False
    for _ in range(iterations):
        r = _residual(twin, idx, x, cond, fixed, passes)
        err = np.max(np.abs(r))
        if err < tol and passes == IC_PASSES:
            at_x = True  # the aircraft are already at the solution, evaluated in full
            break
        if err < 1e-6 and passes < IC_PASSES:
            passes = IC_PASSES
            continue
        if jac is None or err > 0.1 * last:  # chord steps while they contract 10x, else anew
            jac = _jacobian(twin, idx, x, r, cond, fixed, passes)
        last = err
        try:
            dx = np.linalg.solve(jac, -r.T[..., None])[..., 0].T
        except np.linalg.LinAlgError:  # an aircraft with no trim (a saturated unknown)
            dx = (np.linalg.pinv(jac) @ -r.T[..., None])[..., 0].T
        dx = np.clip(dx, -5.0, 5.0)  # deg, deg, throttle: a damped step far from the root
        x = x + dx
        x[0] = np.clip(x[0], -15.0, 40.0)
    if not at_x:
        r = _residual(twin, idx, x, cond, fixed, IC_PASSES)  # leave the aircraft at the solution
    thr = x[2] if fixed is None else fixed
    lo, hi = SURFACE_LIMITS_DEG["left_stabilator"]
    err = np.max(np.abs(r), axis=0)
    ok = (
        (err < 1e-5)
        & (x[0] >= ALPHA_RANGE_DEG[0]) & (x[0] <= ALPHA_RANGE_DEG[1])
        & (x[1] >= lo) & (x[1] <= hi) & (thr >= 0.0) & (thr <= 1.0)
    )  # fmt: skip
    return {"alpha_deg": x[0], "stabilator_deg": x[1], "throttle": np.array(thr),
            "residual": err, "ok": ok}  # fmt: skip
