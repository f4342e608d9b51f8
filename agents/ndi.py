"""Exact (model-based) inversion: the deflections that produce given moment coefficients.

The reference the paper compares NN1 against (its Ref. 15, "near exact inversion"). Every
control term of the aircraft model is linear in deflection, so at a flight state the moment
coefficients about the CG are ``C(d) = C0 + B d`` with ``d = (left stab, right stab, rudder)``
(deg); one evaluation of :class:`~nnfc_gym.plant.F18Model` at the state
(:meth:`~nnfc_gym.plant.F18Model.aero_points`, on floats) gives ``C0`` and ``B`` and
the inverse is a 3x3 solve, the exact Newton step (one step is exact for a linear map).
It is "near" exact only because alpha-dot, which the observation lacks, is taken as zero, and
the thrust moment assumes the engines at the CAS's throttle.
"""

from __future__ import annotations

import numpy as np

from nnfc_gym.plant import F18Model

_UNIT = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
"""Zero deflection, then one degree of each surface (deg; left stab, right stab, rudder)."""


def control_linearization(model: F18Model, **flight_state: float) -> tuple[np.ndarray, np.ndarray]:
    """``(C0 (3,), B (3, 3))``: moment coefficients about the CG (roll, pitch, yaw) at zero
    deflection and their derivatives per degree of (left stab, right stab, rudder).
    ``flight_state``: the keyword arguments of :meth:`F18Model.aero` other than the deflections
    (``alpha_deg``, ``beta_deg``, ``mach``, ``p_rad_s``, ``q_rad_s``, ``r_rad_s`` and
    ``qbar_psf`` with ``vt_fps``, or ``altitude_ft``)."""
    c0, *c = (r.coeff_moment_cg for r in model.aero_points(_UNIT, **flight_state))
    b = [[ck[i] - c0[i] for ck in c] for i in range(3)]
    return np.array(c0), np.array(b)


def exact_deflections(c0: np.ndarray, b: np.ndarray, c_required: np.ndarray) -> np.ndarray:
    """Deflections (deg; left stab, right stab, rudder) with ``C0 + B d = C_required``."""
    return np.linalg.solve(b, np.asarray(c_required, dtype=float) - c0)
