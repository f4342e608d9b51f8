"""The F/A-18 plant: JSBSim aircraft, trim, failures, and the batched model evaluator.

- :class:`F18Plant`: the 6-DOF aircraft on JSBSim, stepped at a fixed dt (default 0.0058 s);
- :func:`trim_level_flight`: wings-level constant-altitude trim (alpha, stabilator, throttle);
- :class:`F18Model`: aerodynamic forces, moments and angular accelerations over numpy batches,
  evaluated from the same XML that JSBSim flies.
"""

from nnfc_gym.plant.atmosphere import flight_condition, standard_atmosphere
from nnfc_gym.plant.f18 import (
    DEFAULT_DT_S,
    STATE_FIELDS,
    STATE_INDEX,
    SURFACE_LIMITS_DEG,
    SURFACE_RATE_LIMITS_DEG_S,
    SURFACES,
    F18Plant,
    PlantState,
)
from nnfc_gym.plant.model import AeroResult, F18Model
from nnfc_gym.plant.trim import Trim, TrimError, trim_level_flight

__all__ = [
    "DEFAULT_DT_S",
    "STATE_FIELDS",
    "STATE_INDEX",
    "SURFACES",
    "SURFACE_LIMITS_DEG",
    "SURFACE_RATE_LIMITS_DEG_S",
    "AeroResult",
    "F18Model",
    "F18Plant",
    "PlantState",
    "Trim",
    "TrimError",
    "flight_condition",
    "standard_atmosphere",
    "trim_level_flight",
]
