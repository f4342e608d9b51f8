"""The Gymnasium environment: track the pilot's roll-rate and normal-acceleration commands on the
JSBSim F/A-18 with the three primary surfaces (Kim & Calise 1997). See :class:`F18Env`.

A step is a short sequence of named stages, each a method of its own: :meth:`F18Env._act`
(action -> surface commands), :meth:`F18Env._integrate` (the plant sub-steps: plant step,
failures and command timeline, per-plant-step reward from `nnfc_gym.metrics.reward_terms`,
history record, envelope check), :meth:`F18Env._terminate` (end flags), :meth:`F18Env._reward`
(the env step's reward), :meth:`F18Env._sense` (the observation: sensor noise and failures) and
:meth:`F18Env._info`.
"""

from __future__ import annotations

import math
import os
import struct
import tempfile
import warnings
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any, ClassVar

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.error import ResetNeeded

import scenarios
from nnfc_gym.acmi import write_acmi
from nnfc_gym.actions import (
    ACTION_CENTER_DEG,
    ACTION_HALF_RANGE_DEG,
    ACTION_SURFACES,
    action_to_surfaces_deg,
    surfaces_deg_to_action,
)
from nnfc_gym.faults import HardOverDriver
from nnfc_gym.metrics import RewardConfig, reward_terms
from nnfc_gym.plant import (
    MODEL_ENVELOPE,
    STATE_FIELDS,
    STATE_INDEX,
    F18Plant,
    Trim,
    TrimError,
)
from nnfc_gym.render import StripChart
from nnfc_gym.sensors import SensorFailures
from nnfc_gym.units import M_PER_FT, RAD_PER_DEG

__all__ = [
    "ACTION_SURFACES",
    "END_REASONS",
    "HISTORY_FIELDS",
    "OBS_FIELDS",
    "OBS_HIGH",
    "OBS_LOW",
    "F18Env",
    "RewardConfig",
    "StateView",
]

# (name, low, high): the observation, in order. Physical units (no scaling).
_OBS_SPEC: tuple[tuple[str, float, float], ...] = (
    ("p_cmd_deg_s", -500.0, 500.0),
    ("nz_cmd_g", -15.0, 20.0),
    ("beta_cmd_deg", -30.0, 30.0),
    ("p_err_deg_s", -1500.0, 1500.0),
    ("nz_err_g", -80.0, 80.0),
    ("beta_err_deg", -210.0, 210.0),
    ("p_deg_s", -1000.0, 1000.0),
    ("q_deg_s", -1000.0, 1000.0),
    ("r_deg_s", -1000.0, 1000.0),
    ("alpha_deg", -180.0, 180.0),
    ("beta_deg", -180.0, 180.0),
    ("phi_deg", -180.0, 180.0),
    ("theta_deg", -90.0, 90.0),
    ("sin_psi", -1.0, 1.0),
    ("cos_psi", -1.0, 1.0),
    ("nz_g", -50.0, 50.0),
    ("mach", 0.0, 5.0),
    ("altitude_ft", -1000.0, 100000.0),
    ("qbar_psf", 0.0, 20000.0),
    ("left_stab_deg", -30.0, 30.0),
    ("right_stab_deg", -30.0, 30.0),
    ("rudder_deg", -30.0, 30.0),
)
OBS_FIELDS: tuple[str, ...] = tuple(s[0] for s in _OBS_SPEC)
"""Names (units in the names; ``sin_psi``/``cos_psi`` of the true heading) of the observation."""
OBS_LOW = np.array([s[1] for s in _OBS_SPEC], dtype=np.float32)
OBS_HIGH = np.array([s[2] for s in _OBS_SPEC], dtype=np.float32)

END_REASONS: tuple[str, ...] = (
    "time_limit",
    "altitude_floor",
    "ground_contact",
    "non_finite_state",
    "alpha_limit",
    "beta_limit",
    "nz_limit",
    "mach_limit",
)
"""Values of ``info["end_reason"]`` on the last step (``None`` before). Only ``time_limit`` is a
truncation; the others are terminations."""

_LIMIT_REASON = {
    "alpha_deg": "alpha_limit",
    "beta_deg": "beta_limit",
    "nz_g": "nz_limit",
    "mach": "mach_limit",
    "altitude_floor_ft": "altitude_floor",
}
GROUND_CONTACT_AGL_FT = 10.0
"""Height above ground (ft) below which the episode ends with ``ground_contact``."""

HISTORY_FIELDS: tuple[str, ...] = (
    *STATE_FIELDS,
    "p_cmd_deg_s",
    "nz_cmd_g",
    "beta_cmd_deg",
    "left_stab_cmd_deg",
    "right_stab_cmd_deg",
    "rudder_cmd_deg",
    "reward",
)
"""Columns of :meth:`F18Env.history` (one row per plant step, row 0 = the reset state)."""

_I = STATE_INDEX
_T, _P, _Q, _R = _I["time_s"], _I["p_deg_s"], _I["q_deg_s"], _I["r_deg_s"]
_ALPHA, _BETA, _PHI, _THETA, _PSI = (
    _I["alpha_deg"],
    _I["beta_deg"],
    _I["phi_deg"],
    _I["theta_deg"],
    _I["psi_deg"],
)
_NZ, _MACH, _ALT, _AGL, _QBAR = (
    _I["nz_g"],
    _I["mach"],
    _I["altitude_ft"],
    _I["altitude_agl_ft"],
    _I["qbar_psf"],
)
_LS, _RS, _RUD = _I["left_stab_deg"], _I["right_stab_deg"], _I["rudder_deg"]
# History rows and observations are written straight into the bytes of (C-contiguous) numpy
# arrays: struct's pack_into takes Python floats much faster than numpy's conversion of a
# sequence, with the same values (float64 copied; float32 rounded to nearest, as numpy casts).
# A row is the state's bytes (``pack`` takes the state tuple itself as its arguments) and then
# the commands, surface commands and reward.
_NH = len(HISTORY_FIELDS)
_ROW_BYTES = 8 * _NH
_STATE_BYTES = 8 * len(STATE_FIELDS)
_pack_state = struct.Struct(f"{len(STATE_FIELDS)}d").pack
_pack_tail = struct.Struct(f"{_NH - len(STATE_FIELDS)}d").pack_into
_NOBS = len(OBS_FIELDS)
_pack_obs = struct.Struct(f"{_NOBS}f").pack
_F32 = np.dtype(np.float32)
_LOW = tuple(OBS_LOW.tolist())
_HIGH = tuple(OBS_HIGH.tolist())
_OBS_BYTES = 4 * _NOBS
_OBS_BLOCK = 256  # observations per block (see F18Env._new_observations)
# Where the sensed signals (scenarios.NOISE_SIGNALS order: the noise's order) sit in the state.
_SENSED = tuple(_I[name] for name in scenarios.NOISE_SIGNALS)
_RESET_OPTIONS = ("mach", "altitude_ft", "heading_deg")
_MAX_TRIM_DRAWS = 20
_ZERO_TERMS = {"p": 0.0, "nz": 0.0, "beta": 0.0, "rate": 0.0, "termination": 0.0, "total": 0.0}
_LIMIT_SIGNALS = tuple(
    (name, STATE_INDEX[name]) for name in ("alpha_deg", "beta_deg", "nz_g", "mach", "altitude_ft")
)


class StateView(Mapping):
    """``info["state"]``: the truth state of one plant step as a read-only mapping
    :data:`~nnfc_gym.plant.STATE_FIELDS` -> float (units in the names), over the plant's state
    tuple. Built in O(1) per step; reading, iterating, ``dict(view)`` and ``==`` with a dict
    behave as for the dict ``PlantState.as_dict()``, which :meth:`as_dict` returns."""

    __slots__ = ("_x",)

    def __init__(self, values: Sequence[float]):
        self._x = values

    def __getitem__(self, name: str) -> float:
        return self._x[STATE_INDEX[name]]

    def __iter__(self) -> Iterator[str]:
        return iter(STATE_FIELDS)

    def __len__(self) -> int:
        return len(STATE_FIELDS)

    def __contains__(self, name: object) -> bool:
        return name in STATE_INDEX

    def __repr__(self) -> str:
        return f"StateView({self.as_dict()!r})"

    def __reduce__(self):
        return StateView, (tuple(self._x),)

    def as_dict(self) -> dict[str, float]:
        """A plain dict copy (``STATE_FIELDS`` order)."""
        return dict(zip(STATE_FIELDS, self._x, strict=True))


_new_object = object.__new__  # a StateView made without running __init__ (F18Env._info)


class F18Env(gymnasium.Env):
    """
    ## Description

    Command tracking on a 6-DOF F/A-18 (the project's JSBSim aircraft, `nnfc_gym.plant`), as in
    Kim & Calise (1997), "Nonlinear flight control using neural networks". A *scenario*
    (`scenarios` package) gives the initial flight condition, the pilot's timeline of roll-rate
    ``p`` and normal-acceleration ``nz`` commands (the sideslip command is always 0 deg),
    failures, turbulence, sensor noise and the flight envelope. The agent moves the left
    stabilator, right stabilator and rudder to make ``p``, ``nz`` and ``beta`` follow their
    commands. The throttle is the scenario's, held fixed (the paper's "maintained at 100%").

    Each env step applies the action for ``frame_skip`` plant steps of the scenario's ``dt_s``
    (0.0058 s, the paper's step, by default).

    ## Action Space

    ``Box(-1, 1, (3,), float32)``: left stabilator, right stabilator, rudder commands, each
    mapped *linearly onto its full travel*: ``deg = lo + (a + 1) / 2 * (hi - lo)``, with
    [lo, hi] = [-24, 10.5] deg for the stabilators and [-30, 30] deg for the rudder
    (``nnfc_gym.plant.SURFACE_LIMITS_DEG``; the map is `nnfc_gym.actions`). So ``a = 0`` is
    -6.75 deg of stabilator (nose up), **not** 0 deg; ``env.unwrapped.surfaces_to_action(deg)``
    and ``action_to_surfaces(a)`` convert, and ``env.unwrapped.trim_action`` is the action
    holding the trimmed surfaces.
    The commands go through the plant's first-order actuators with rate limits (40, 40,
    82 deg/s). Actions outside [-1, 1] are clipped to it; a non-finite entry raises
    ``ValueError`` naming its index and surface.

    ## Observation Space

    ``Box(OBS_LOW, OBS_HIGH, (22,), float32)``, physical units (no normalisation), fields
    ``OBS_FIELDS``; values are clipped into the bounds:

    | Num | Observation      | Unit  | Min     | Max     |
    |-----|------------------|-------|---------|---------|
    | 0   | p_cmd_deg_s      | deg/s | -500    | 500     |
    | 1   | nz_cmd_g         | g     | -15     | 20      |
    | 2   | beta_cmd_deg     | deg   | -30     | 30      |
    | 3   | p_err_deg_s      | deg/s | -1500   | 1500    |
    | 4   | nz_err_g         | g     | -80     | 80      |
    | 5   | beta_err_deg     | deg   | -210    | 210     |
    | 6-8 | p, q, r _deg_s   | deg/s | -1000   | 1000    |
    | 9   | alpha_deg        | deg   | -180    | 180     |
    | 10  | beta_deg         | deg   | -180    | 180     |
    | 11  | phi_deg          | deg   | -180    | 180     |
    | 12  | theta_deg        | deg   | -90     | 90      |
    | 13  | sin_psi          | -     | -1      | 1       |
    | 14  | cos_psi          | -     | -1      | 1       |
    | 15  | nz_g             | g     | -50     | 50      |
    | 16  | mach             | -     | 0       | 5       |
    | 17  | altitude_ft      | ft    | -1000   | 100000  |
    | 18  | qbar_psf         | psf   | 0       | 20000   |
    | 19  | left_stab_deg    | deg   | -30     | 30      |
    | 20  | right_stab_deg   | deg   | -30     | 30      |
    | 21  | rudder_deg       | deg   | -30     | 30      |

    Errors are command minus sensed value. The scenario's Gaussian sensor noise (on p, q, r,
    alpha, beta, phi, theta, nz) is drawn from ``self.np_random`` and added to the observation
    only (including the errors built from it); ``info["state"]``, the reward, the command
    timeline and the envelope checks all use the noise-free truth. A scenario's sensor
    failures (``spike``, ``sensor_bias``, ``sensor_delay``: `nnfc_gym.sensors`) change one
    observed signal the same way (the observation only). psi is observed as its sine and cosine;
    surface entries are the actuator *positions* (after failures).

    ## Rewards

    Per plant step, from the truth state at the end of the step (``nnfc_gym.metrics.reward_terms``,
    called by the env)::

        r = -( w_p   * (p_err / p_scale)^2 + w_nz * (nz_err / nz_scale)^2
             + w_b   * (beta_err / beta_scale)^2
             + w_u   * sum_i (du_i/dt / rate_limit_i)^2 )

    with ``p_err = p_cmd - p`` (deg/s), ``nz_err = nz_cmd - nz`` (g), ``beta_err = 0 - beta``
    (deg), ``du_i/dt`` the backward-difference *position* rate (deg/s) of the left stabilator,
    right stabilator and rudder over the plant step. Defaults (`RewardConfig`): scales
    10 deg/s, 1 g, 2 deg; weights 1, 1, 0.5, 0.01; rate limits 40, 40, 82 deg/s. The env
    step's reward is the mean over its executed plant sub-steps, minus
    ``RewardConfig.termination_penalty`` (default 0) on a terminating step. The terms are in
    ``info["reward_terms"]``.

    ## Starting State

    ``reset`` draws an `Episode` from the scenario with ``self.np_random`` (Mach, altitude,
    heading, command jitter or random segments, turbulence seed), trims wings-level at the
    scenario's latitude and longitude,
    constant-altitude flight there with the scenario's fixed throttle (lift and pitching moment
    balanced; the aircraft then accelerates or decelerates) and starts at t = 0. When a
    randomized initial condition cannot be trimmed it is redrawn (up to 20 draws); a fixed one
    raises `TrimError` naming the scenario. Failures with ``onset_s`` 0 are applied right after
    the trim (the trim is of the healthy aircraft: the failure is unannounced); later ones at
    the end of the first plant step whose time is >= ``onset_s`` (they act from the next step);
    a ``hard_over`` then moves its surface at the rate limit each plant step until it reaches
    the end of travel (`nnfc_gym.faults.HardOverDriver`).
    Turbulence is JSBSim's, seeded with the episode's ``plant_seed`` (drawn from
    ``self.np_random``), so a seed gives a bit-identical episode.

    ## Episode End

    Termination (``info["end_reason"]``): ``non_finite_state`` (a NaN/inf state or a plant
    error: the simulation diverged), ``ground_contact`` (height above ground < 10 ft),
    ``altitude_floor`` (below the scenario's ``limits.altitude_floor_ft``), ``alpha_limit``,
    ``beta_limit``, ``nz_limit``, ``mach_limit`` (``limits.violated``). Truncation:
    ``time_limit`` after ``max_episode_steps = ceil(duration_s / (dt_s * frame_skip))`` env
    steps, done by the env itself (no TimeLimit wrapper is needed or registered; through
    ``gymnasium.make`` the env's ``spec.max_episode_steps`` is this number, so wrappers such as
    ``TimeAwareObservation`` see it, and no ``TimeLimit`` is added). Sub-stepping
    stops at the plant step that ends the episode. The env never raises on a diverging
    simulation. After the end, ``step`` raises ``gymnasium.error.ResetNeeded`` until ``reset``.
    On a ``non_finite_state`` end the observation is the last finite one.

    ## Arguments

    ```python
    >>> import gymnasium, nnfc_gym
    >>> env = gymnasium.make("nnfc_gym/F18-v0", scenario="high-g-turn")
    >>> obs, info = env.reset(seed=0, options={"mach": 0.7})
    ```

    | Parameter     | Type                    | Default          | Description              |
    |---------------|-------------------------|------------------|--------------------------|
    | `scenario`    | id, `.toml` path or     | `"high-g-turn"`  | what to fly (see below)  |
    |               | `scenarios.Scenario`    |                  |                          |
    | `frame_skip`  | int >= 1                | 1                | plant steps per env step |
    | `reward`      | `RewardConfig` or dict  | `RewardConfig()` | reward weights, scales   |
    | `render_mode` | None or `"rgb_array"`   | None             | strip chart              |
    | `acmi_path`   | str or path             | None             | Tacview track (below)    |
    | `acmi_rate_hz`| float > 0 or None       | None             | ACMI sample rate         |

    ``scenario``: a shipped id, a grid member id (``"high-g-turn-grid/m0.7-h10000"``), a
    ``.toml`` path or a `Scenario`; a grid id raises ``ValueError`` listing its member ids.
    ``acmi_path``: each episode's Tacview ACMI 2.2 track is written whole
    (`nnfc_gym.fileio.atomic_open`) at the episode's end, or at ``reset``/``close`` if it did
    not end (an episode without steps is not written); ``{episode}`` in the path is replaced by
    the 0-based episode count, otherwise each episode overwrites the file. Its folder must be
    writable (checked when the env is made: ``ValueError`` naming ``acmi_path``); a write that
    fails later is reported as a warning and ``info["acmi_error"]``, never raised from ``step``.
    ``acmi_rate_hz`` thins the track to at most that many frames per second (None: every plant
    step; the last sample is always kept).

    ``render_mode="rgb_array"``: an 800 x 800 strip chart (``nnfc_gym.render.StripChart``,
    redrawn incrementally, a few ms a frame), fast enough for ``RecordVideo`` at the control
    rate; ``metadata["render_fps"]`` is the env step rate ``1 / dt``.

    ``reset(options=...)`` may override ``mach``, ``altitude_ft`` and ``heading_deg`` of the
    drawn episode (the draw is still made, so the rest of the episode is unchanged). Mach and
    altitude must lie in the model's stated envelope (``nnfc_gym.plant.MODEL_ENVELOPE``, Mach
    0.1..2.0, 0..70,000 ft), the altitude above the scenario's floor and the Mach inside its
    limits; otherwise ``ValueError`` names the option. A scenario whose initial ranges leave
    the model's envelope is refused when the env is made (``ScenarioError`` naming the file and
    field).

    ## Info

    Every step (and reset): ``state`` (the truth of the last plant step: a read-only
    :class:`StateView` mapping ``STATE_FIELDS`` -> float over the plant's state tuple, made in
    O(1) per step instead of a 26-entry dict; it reads, iterates, pickles and compares like
    ``PlantState.as_dict()``, and ``.as_dict()`` gives that plain dict, e.g. for JSON; a
    Gymnasium vector env gathers it as an object array rather than a dict of arrays),
    ``commands`` (``p_cmd_deg_s``, ``nz_cmd_g``, ``beta_cmd_deg``), ``failures``
    (``plant.failures``), ``segment_index`` (of the command timeline), ``time_s``,
    ``end_reason``, ``surfaces_cmd_deg`` (per surface, after clipping), ``reward_terms``
    (``p``, ``nz``, ``beta``, ``rate`` costs averaged over the sub-steps, ``termination``,
    ``total`` = the reward). Reset adds ``trim`` (the `Trim` as a dict) and ``episode``
    (mach, altitude_ft, heading_deg, plant_seed); a step ended by a plant exception adds
    ``plant_error``.

    ``env.unwrapped.history()`` returns the episode so far, one row per plant step
    (``HISTORY_FIELDS``: the truth state, commands, surface commands, per-plant-step reward),
    used by ``render`` and the ACMI writer and for scoring with ``nnfc_gym.metrics``.

    ## Version History

    * v0: initial version. ``info["state"]`` is a :class:`StateView` (was a dict: the same
      keys and values; trajectories unchanged). Each observation is a row of a block of 256
      the env makes ahead (``obs.base`` is the block; it was an array of its own): a fresh
      array each step, sharing memory with no other observation and never written again by
      the env (values unchanged).
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array"], "render_fps": 30}

    # The env's private state lives in slots: the instance dict keeps only the public
    # attributes (few enough for CPython's compact per-class layout), so the step's attribute
    # reads and method calls take the interpreter's fast paths.
    __slots__ = (
        "_acmi_pending", "_any_failure", "_cap", "_chart", "_cmd", "_corrupt_from", "_done",
        "_env_box", "_episode_count", "_failures", "_h", "_hard_overs", "_hbytes", "_inv_dt",
        "_last_obs", "_last_xl", "_limits", "_n", "_next_event", "_next_onset", "_noise_sd",
        "_obs_bytes", "_obs_next", "_obs_rows", "_req", "_reward_config", "_sched", "_segment_end",
        "_sensor_failures", "_started", "_steps",
    )  # fmt: skip

    def __init__(
        self,
        scenario: str | os.PathLike[str] | scenarios.Scenario = "high-g-turn",
        *,
        frame_skip: int = 1,
        reward: RewardConfig | Mapping[str, Any] | None = None,
        render_mode: str | None = None,
        acmi_path: str | os.PathLike[str] | None = None,
        acmi_rate_hz: float | None = None,
    ):
        sc = _load_flyable(scenario)
        self.scenario: scenarios.Scenario = sc
        if isinstance(frame_skip, bool) or not isinstance(frame_skip, int | np.integer):
            raise TypeError(f"frame_skip must be an int >= 1, got {frame_skip!r}")
        if frame_skip < 1:
            raise ValueError(f"frame_skip must be >= 1, got {frame_skip!r}")
        self.frame_skip = int(frame_skip)
        self.reward_config = _reward_config(reward)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be None or one of {self.metadata['render_modes']}, "
                f"got {render_mode!r}"
            )
        self.render_mode = render_mode
        self.acmi_path = None if acmi_path is None else os.fspath(acmi_path)
        if self.acmi_path is not None:
            _check_writable(self.acmi_path.replace("{episode}", "0"))
        if acmi_rate_hz is not None and not (math.isfinite(acmi_rate_hz) and acmi_rate_hz > 0):
            raise ValueError(f"acmi_rate_hz must be finite and > 0, got {acmi_rate_hz!r}")
        self.acmi_rate_hz = acmi_rate_hz

        self.plant_dt_s: float = sc.dt_s
        self.dt: float = sc.dt_s * self.frame_skip
        """Simulated seconds per env step."""
        self.max_episode_steps: int = math.ceil(sc.duration_s / self.dt - 1e-9)
        self.metadata = {**type(self).metadata, "render_fps": 1.0 / self.dt}
        self.plant = F18Plant(dt_s=sc.dt_s)

        self.action_space = spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        self.observation_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)

        self._inv_dt = 1.0 / self.plant_dt_s
        self._new_history(min(self.max_episode_steps * self.frame_skip + 1, 1 << 16))
        self._n = 0  # history rows written
        self._new_observations()
        self._episode_count = -1
        self._done = True
        self._started = False
        self._acmi_pending = False
        self._chart: StripChart | None = None
        self.episode: scenarios.Episode | None = None
        self.trim: Trim | None = None
        self.end_reason: str | None = None

    # ---------------------------------------------------------------------------------- spec
    @property
    def spec(self) -> gymnasium.envs.registration.EnvSpec | None:
        """The spec ``gymnasium.make`` gave the env, with ``max_episode_steps`` filled in from
        the scenario (the env truncates itself there: no ``TimeLimit`` is registered)."""
        return self._spec

    @spec.setter
    def spec(self, value: gymnasium.envs.registration.EnvSpec | None) -> None:
        if value is not None and value.max_episode_steps is None:
            value = replace(value, max_episode_steps=self.max_episode_steps)
        self._spec = value

    _spec: gymnasium.envs.registration.EnvSpec | None = None

    # ----------------------------------------------------------------------------- conversions
    def action_to_surfaces(self, action) -> np.ndarray:
        """Surface commands (deg; left stabilator, right stabilator, rudder) for an action, after
        the clip to [-1, 1] that :meth:`step` applies (`nnfc_gym.actions`)."""
        return action_to_surfaces_deg(action)

    def surfaces_to_action(self, surfaces_deg) -> np.ndarray:
        """The action (float32) that commands these surface positions (deg; left stabilator,
        right stabilator, rudder). Not clipped: entries outside [-1, 1] are beyond travel."""
        return surfaces_deg_to_action(surfaces_deg)

    @property
    def trim_action(self) -> np.ndarray:
        """The action holding the current episode's trimmed stabilators and a centred rudder."""
        if self.trim is None:
            raise ResetNeeded("no trim yet: call reset() first")
        s = self.trim.stabilator_deg
        return self.surfaces_to_action((s, s, 0.0))

    # ----------------------------------------------------------------------------------- reset
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        overrides = self._reset_overrides(options)
        if self._acmi_pending and self._n > 1:
            self._write_acmi()
        self._done = True  # until this reset succeeds
        ep, trim = self._draw_and_trim(overrides)
        self.episode = ep
        self.trim = trim
        self._arm_episode(ep)
        xl = tuple(self.plant.state_array().tolist())
        self._cmd = self._sched.update(xl[_T], {name: xl[i] for name, i in self._req})
        self._arm_schedule()
        self._last_xl = xl
        self._steps = 0
        self._done = False
        self._started = True
        self.end_reason = None
        self._episode_count += 1
        self._acmi_pending = self.acmi_path is not None
        self._n = 0
        s = trim.stabilator_deg
        self._record(xl, *self._cmd, s, s, 0.0, math.nan)
        obs = self._sense(xl, None)
        info = self._info(xl, None, (s, s, 0.0), dict(_ZERO_TERMS))
        info["trim"] = asdict(trim)
        info["episode"] = {
            "mach": ep.mach,
            "altitude_ft": ep.altitude_ft,
            "heading_deg": ep.heading_deg,
            "plant_seed": ep.plant_seed,
        }
        return obs, info

    def _draw_and_trim(self, overrides: Mapping[str, float]) -> tuple[scenarios.Episode, Trim]:
        """Draw the episode (with the reset options) and trim the plant there, redrawing a
        random initial condition that cannot be trimmed (up to 20 draws)."""
        sc = self.scenario
        init = sc.initial
        redraw = not (
            ("mach" in overrides or init.mach.is_fixed)
            and ("altitude_ft" in overrides or init.altitude_ft.is_fixed)
        )
        draws = _MAX_TRIM_DRAWS if redraw else 1
        last_error: TrimError | None = None
        plant = self.plant
        for _ in range(draws):
            ep = sc.sample(self.np_random)
            if overrides:
                ep = replace(ep, **overrides)
            plant.clear_failures()
            plant.set_turbulence("none")
            try:
                trim = plant.reset(
                    ep.mach,
                    ep.altitude_ft,
                    ep.heading_deg,
                    throttle=ep.throttle,
                    latitude_deg=ep.latitude_deg,
                    longitude_deg=ep.longitude_deg,
                )
            except TrimError as exc:
                last_error = exc
                continue
            return ep, trim
        raise TrimError(
            f"scenario '{sc.id}': no trim with throttle {sc.throttle:g} after {draws} "
            f"draw(s) of the initial condition; last: {last_error}"
        ) from last_error

    def _arm_episode(self, ep: scenarios.Episode) -> None:
        """Set up the drawn episode on the trimmed plant: turbulence, failures due at 0, the
        command schedule, the envelope, sensor noise and sensor failures."""
        if ep.turbulence is not None:
            tb = ep.turbulence
            self.plant.set_turbulence(
                tb.model, tb.severity, tb.wind_speed_20ft_kt, seed=ep.plant_seed
            )
        self._failures = sorted((f for f in ep.failures if not f.is_sensor), key=_onset)
        self._hard_overs: list[HardOverDriver] = []
        self._any_failure = False
        self._apply_failures(0.0)
        sensor = [f for f in ep.failures if f.is_sensor]
        self._sensor_failures = SensorFailures(sensor, _I, self.dt) if sensor else None
        sched = ep.commands
        sched.reset()
        self._sched = sched
        self._req = tuple((name, STATE_INDEX[name]) for name in sorted(sched.required_signals))
        lim = ep.limits
        self._limits = lim
        self._env_box = (*lim.alpha_deg, *lim.beta_deg, *lim.nz_g, *lim.mach, lim.altitude_floor_ft)
        noise = ep.sensor_noise
        if noise is not None and any(v > 0 for v in noise.as_dict().values()):
            sd = noise.as_dict()
            self._noise_sd = np.array([sd[n] for n in scenarios.NOISE_SIGNALS])
        else:
            self._noise_sd = None
        self._arm_sensing()

    @property
    def reward_config(self) -> RewardConfig:
        """The reward's weights and scales (`RewardConfig`); may be replaced between steps."""
        return self._reward_config

    @reward_config.setter
    def reward_config(self, config: RewardConfig) -> None:
        if not isinstance(config, RewardConfig):
            raise TypeError(f"reward_config must be a RewardConfig, got {config!r}")
        self._reward_config = config

    def _arm_schedule(self) -> None:
        """Note when the current command segment can end: ``step`` calls the schedule's
        ``update`` only at a plant step where it may (until then ``update`` would return the
        same commands and change nothing). ``(t_end, check, index)``: the segment may end once
        ``time_s >= t_end`` (its ``end_time_s``, 1 us early: a spare call is harmless) or when
        ``check(state[index])`` holds (its ``end_when``)."""
        sched = self._sched
        i = sched.segment_index
        if i == len(sched.segments) - 1:  # the last segment's commands hold
            self._segment_end = (math.inf, None, 0)
        else:
            seg = sched.segments[i]
            t_end = math.inf if seg.end_time_s is None else seg.end_time_s - 1e-6
            cond = seg.end_when
            if cond is None:
                self._segment_end = (t_end, None, 0)
            else:  # a "time_s" condition reads update's time argument: state entry 0
                self._segment_end = (t_end, cond.check, STATE_INDEX[cond.signal])
        self._arm_events()

    def _arm_events(self) -> None:
        """``_next_event = (t, check, index)``: :meth:`_integrate` calls :meth:`_events` at the
        first plant step with ``time_s >= t`` (a failure due or the segment's end time, the
        earlier) or where ``check(state[index])`` holds (the segment's ``end_when``)."""
        t_end, check, i = self._segment_end
        self._next_event = (min(t_end, self._next_onset), check, i)

    def _reset_overrides(self, options: Mapping[str, Any] | None) -> dict[str, float]:
        """The reset options as floats; ``ValueError`` naming an unknown option, a non-finite
        value, or a Mach or altitude outside the model's envelope or the scenario's limits."""
        if not options:
            return {}
        out = {}
        for key, value in options.items():
            if key not in _RESET_OPTIONS:
                raise ValueError(
                    f"unknown reset option {key!r}; allowed: {', '.join(_RESET_OPTIONS)}"
                )
            v = float(value)
            if not math.isfinite(v):
                raise ValueError(f"reset option {key!r} must be finite, got {value!r}")
            out[key] = v
        lim = self.scenario.limits
        bounds = {
            "mach": _intersect(MODEL_ENVELOPE["mach"], lim.mach),
            "altitude_ft": MODEL_ENVELOPE["altitude_ft"],
        }
        for key, (lo, hi) in bounds.items():
            if key in out and not lo <= out[key] <= hi:
                raise ValueError(
                    f"reset option {key!r} = {out[key]:g} is outside [{lo:g}, {hi:g}], the "
                    "aircraft model's stated envelope (nnfc_gym.plant.MODEL_ENVELOPE) and the "
                    f"scenario's limits"
                )
        if out.get("altitude_ft", math.inf) <= lim.altitude_floor_ft:
            raise ValueError(
                f"reset option 'altitude_ft' = {out['altitude_ft']:g} is at or below the "
                f"scenario's limits.altitude_floor_ft {lim.altitude_floor_ft:g}"
            )
        return out

    def _apply_failures(self, time_s: float) -> None:
        """Apply every pending surface failure whose onset has come (time_s >= onset_s - 1e-9)
        and move each running hard-over one plant step (`nnfc_gym.faults.HardOverDriver`; then
        this runs every plant step until the surface is at its limit)."""
        pending = self._failures
        plant = self.plant
        while pending and time_s >= pending[0].onset_s - 1e-9:
            f = pending.pop(0)
            self._any_failure = True
            if f.kind == "effectiveness":
                plant.set_effectiveness(f.surface, f.value)
            elif f.kind == "stuck":
                plant.set_stuck(f.surface, f.position_deg)
            else:
                self._hard_overs.append(HardOverDriver(f, plant, self.plant_dt_s))
        if self._hard_overs:
            self._hard_overs = [d for d in self._hard_overs if not d.advance()]
        self._next_onset = pending[0].onset_s - 1e-9 if pending else math.inf
        if self._hard_overs:
            self._next_onset = -math.inf

    # ------------------------------------------------------------------------------------ step
    def step(self, action):
        """One env step: :meth:`_act`, :meth:`_integrate`, :meth:`_terminate`, :meth:`_reward`,
        :meth:`_sense`, :meth:`_info` (and, at the end, :meth:`_end`)."""
        if self._done:
            self._raise_done()
        u = self._act(action)
        xl, sp, sn, sb, su, n, reason, error = self._integrate(u)
        terminated, truncated, reason = self._terminate(reason)
        reward, terms = self._reward(sp, sn, sb, su, n, terminated)
        obs = self._sense(xl, reason)
        info = self._info(xl, reason, u, terms)
        if reason is not None:
            self._end(reason, error, info)
        return obs, reward, terminated, truncated, info

    @staticmethod
    def _act(action) -> tuple[float, float, float]:
        """Stage *act*: the surface commands (deg; left stabilator, right stabilator, rudder) of
        an action: its shape checked, clipped to [-1, 1] (``ValueError`` naming a non-finite
        entry), mapped onto each surface's travel (`nnfc_gym.actions`)."""
        if type(action) is np.ndarray and action.shape == (3,):
            a0, a1, a2 = action.tolist()
        else:
            a0, a1, a2 = _action_entries(action)
        # NaN fails every comparison: entries in [-1, 1] need neither the finiteness check nor
        # the clip
        if not (-1.0 <= a0 <= 1.0 and -1.0 <= a1 <= 1.0 and -1.0 <= a2 <= 1.0):
            a0, a1, a2 = _clip_action(a0, a1, a2)
        return _C0 + _H0 * a0, _C1 + _H1 * a1, _C2 + _H2 * a2

    def _integrate(self, u: tuple[float, float, float]):
        """Stage *integrate*: fly ``frame_skip`` plant steps holding the surface commands ``u``
        (deg). Each plant step: `F18Plant.step_unchecked`, failures due and the command
        timeline (:meth:`_events`, only at a plant step where one may act), the plant step's
        reward terms (`nnfc_gym.metrics.reward_terms` of the truth), the history row, the
        envelope box (:meth:`_exit_reason` names a way out); it stops at the step that ends the
        episode. Returns ``(state, p, nz, beta, rate costs summed over the plant steps, plant
        steps counted, end reason or None, plant error text or None)``; the state is the last
        one (the last finite one after a plant exception)."""
        u0, u1, u2 = u
        plant = self.plant
        left = self.frame_skip  # plant steps still to fly
        row = self._n
        if row + left > self._cap:
            self._grow()
        hbytes = self._hbytes
        cfg = self._reward_config
        inv_dt = self._inv_dt
        alo, ahi, blo, bhi, nlo, nhi, mlo, mhi, floor = self._env_box
        t_next, end_check, end_i = self._next_event
        xl = self._last_xl
        pc, nc, bc = self._cmd
        sp = sn = sb = su = 0.0
        n = 0
        reason = error = None
        while left:
            left -= 1
            prev = xl
            try:
                xl = plant.step_unchecked(u0, u1, u2)
            except (ValueError, RuntimeError, ArithmeticError) as exc:
                reason, error = "non_finite_state", f"{type(exc).__name__}: {exc}"
                break
            if not math.isfinite(sum(xl, 0.0)):  # a float start: sum's float loop from the start
                reason = "non_finite_state"
                self._n = row
                self._record(xl, pc, nc, bc, u0, u1, u2, math.nan)
                row += 1
                break
            if xl[_T] >= t_next or (end_check is not None and end_check(xl[end_i])):
                pc, nc, bc = self._events(xl)
                t_next, end_check, end_i = self._next_event
            tp, tn, tb, tu = reward_terms(
                pc - xl[_P],
                nc - xl[_NZ],
                bc - xl[_BETA],
                (xl[_LS] - prev[_LS]) * inv_dt,
                (xl[_RS] - prev[_RS]) * inv_dt,
                (xl[_RUD] - prev[_RUD]) * inv_dt,
                cfg,
            )
            sp += tp
            sn += tn
            sb += tb
            su += tu
            n += 1
            at = row * _ROW_BYTES
            hbytes[at : at + _STATE_BYTES] = _pack_state(*xl)
            _pack_tail(hbytes, at + _STATE_BYTES, pc, nc, bc, u0, u1, u2, -(tp + tn + tb + tu))
            row += 1
            if not (
                alo <= xl[_ALPHA] <= ahi
                and blo <= xl[_BETA] <= bhi
                and nlo <= xl[_NZ] <= nhi
                and mlo <= xl[_MACH] <= mhi
                and xl[_ALT] >= floor
                and xl[_AGL] >= GROUND_CONTACT_AGL_FT
            ):
                reason = self._exit_reason(xl)
                break
        self._n = row
        if reason != "non_finite_state":
            self._last_xl = xl
        return xl, sp, sn, sb, su, n, reason, error

    def _events(self, xl: Sequence[float]) -> tuple[float, float, float]:
        """At a plant step where something may change (:meth:`_arm_events`): apply the failures
        due, move the command timeline on if its segment ended; the commands now."""
        t = xl[_T]
        if t >= self._next_onset:
            self._apply_failures(t)
        t_end, check, i = self._segment_end
        if t >= t_end or (check is not None and check(xl[i])):
            self._cmd = self._sched.update(t, {name: xl[j] for name, j in self._req})
            self._arm_schedule()
        else:
            self._arm_events()
        return self._cmd

    def _exit_reason(self, xl: Sequence[float]) -> str:
        """The end reason of a state outside the scenario's envelope box (the test in
        :meth:`_integrate`), ground contact first."""
        if xl[_AGL] < GROUND_CONTACT_AGL_FT:
            return "ground_contact"
        signals = {name: xl[i] for name, i in _LIMIT_SIGNALS}
        return _LIMIT_REASON[self._limits.violated(signals)]

    def _terminate(self, reason: str | None) -> tuple[bool, bool, str | None]:
        """Stage *terminate*: ``(terminated, truncated, end reason)`` of this env step, given
        the plant steps' end reason (a truncation at ``max_episode_steps``)."""
        self._steps += 1
        if reason is not None:
            return True, False, reason
        if self._steps >= self.max_episode_steps:
            return False, True, "time_limit"
        return False, False, None

    def _reward(
        self, sp: float, sn: float, sb: float, su: float, n: int, terminated: bool
    ) -> tuple[float, dict[str, float]]:
        """Stage *reward*: the env step's reward (minus the mean over its ``n`` plant steps of
        the summed p, nz, beta and rate costs, minus the termination penalty) and its terms for
        the info."""
        if n > 1:
            k = 1.0 / n
            sp *= k
            sn *= k
            sb *= k
            su *= k
        pen = self._reward_config.termination_penalty if terminated else 0.0
        reward = -(sp + sn + sb + su) - pen
        terms = {"p": sp, "nz": sn, "beta": sb, "rate": su, "termination": -pen, "total": reward}
        return reward, terms

    def _end(self, reason: str, error: str | None, info: dict[str, Any]) -> None:
        """The episode ends: note the reason, write the pending ACMI track (a failed write is
        reported in ``info["acmi_error"]`` and as a warning, not raised)."""
        if error is not None:
            info["plant_error"] = error
        self._done = True
        self.end_reason = reason
        if self._acmi_pending:
            problem = self._write_acmi()
            if problem is not None:
                info["acmi_error"] = problem

    def _raise_done(self) -> None:
        if not self._started:
            raise ResetNeeded("call reset() before step()")
        raise ResetNeeded(
            f"the episode has ended (end_reason={self.end_reason!r}); call reset() first"
        )

    # ----------------------------------------------------------------------- sense, info, record
    def _arm_sensing(self) -> None:
        """Note from when the observation needs more than the truth: always with sensor noise,
        else from when a sensor failure may act (never without either)."""
        if self._noise_sd is not None:
            self._corrupt_from = -math.inf
        elif self._sensor_failures is not None:
            self._corrupt_from = self._sensor_failures.active_from_s
        else:
            self._corrupt_from = math.inf

    def _sense(self, xl: Sequence[float], reason: str | None) -> np.ndarray:
        """Stage *sense*: the observation of the truth state ``xl`` under the current commands:
        sensor noise and sensor failures added (:meth:`_sensed`), the errors built from the sensed
        values, clipped into the bounds. After a non-finite state, a copy of the last one."""
        if reason == "non_finite_state":
            return self._last_obs.copy()
        clip = xl[_T] >= self._corrupt_from
        x = self._sensed(xl) if clip else xl
        pc, nc, bc = self._cmd
        p, q, r, nz, beta = x[_P], x[_Q], x[_R], x[_NZ], x[_BETA]
        psi = x[_PSI] * RAD_PER_DEG
        mach, alt, qbar = x[_MACH], x[_ALT], x[_QBAR]
        values = (
            pc, nc, bc, pc - p, nc - nz, bc - beta, p, q, r, x[_ALPHA], beta, x[_PHI], x[_THETA],
            math.sin(psi), math.cos(psi), nz, mach, alt, qbar, x[_LS], x[_RS], x[_RUD],
        )  # fmt: skip
        # the truth (no noise or sensor failure) can leave the bounds only in these signals:
        # commands, angles, surfaces and the errors cannot
        if clip or not (
            -1000.0 < p < 1000.0
            and -1000.0 < q < 1000.0
            and -1000.0 < r < 1000.0
            and -50.0 < nz < 50.0
            and mach <= 5.0
            and -1000.0 <= alt <= 100000.0
            and qbar <= 20000.0
        ):  # NaN fails both tests and stays NaN (as numpy's clip keeps it)
            values = [
                lo if v < lo else (hi if v > hi else v)
                for v, lo, hi in zip(values, _LOW, _HIGH, strict=True)
            ]
        k = self._obs_next
        if k == _OBS_BLOCK:
            self._new_observations()
            k = 0
        at = k * _OBS_BYTES
        self._obs_bytes[at : at + _OBS_BYTES] = _pack_obs(*values)
        self._obs_next = k + 1
        obs = self._last_obs = self._obs_rows[k]
        return obs

    def _new_observations(self) -> None:
        """A block of fresh observation arrays: the rows of one new ``(256, 22)`` float32
        array, packed one per step through a byte view of the block (no numpy call per step).
        Each row is returned once and never written again; a row keeps its block alive."""
        block = np.empty((_OBS_BLOCK, _NOBS), _F32)
        self._obs_bytes = memoryview(block).cast("B")
        self._obs_rows = list(block)
        self._obs_next = 0

    def _sensed(self, xl: Sequence[float]) -> list[float]:
        """The sensed state: the truth ``xl`` with the `scenarios.NOISE_SIGNALS` entries plus
        the scenario's Gaussian noise (drawn from ``self.np_random``), then changed by the
        scenario's sensor failures due now (`nnfc_gym.sensors.SensorFailures`: delays, biases,
        spikes)."""
        sensed = list(xl)
        if self._noise_sd is not None:
            w = (self._noise_sd * self.np_random.standard_normal(len(_SENSED))).tolist()
            for i, e in zip(_SENSED, w, strict=True):
                sensed[i] += e
        if self._sensor_failures is not None:
            self._sensor_failures.apply(sensed, xl[_T])
            self._arm_sensing()
        return sensed

    def _info(self, xl, reason, u, terms) -> dict[str, Any]:
        """Stage *info*: the step's info dict (see the class docstring)."""
        pc, nc, bc = self._cmd
        u0, u1, u2 = u
        state = _new_object(StateView)  # StateView(xl) without a Python-level __init__ call
        state._x = xl
        return {
            "state": state,
            "commands": {"p_cmd_deg_s": pc, "nz_cmd_g": nc, "beta_cmd_deg": bc},
            "failures": self.plant.failures if self._any_failure else {},
            "segment_index": self._sched.segment_index,
            "time_s": xl[_T],
            "end_reason": reason,
            "surfaces_cmd_deg": {"left_stabilator": u0, "right_stabilator": u1, "rudder": u2},
            "reward_terms": terms,
        }

    def _record(self, x, pc, nc, bc, u0, u1, u2, reward) -> None:
        """Write one history row: the state tuple ``x`` (``STATE_FIELDS``), the commands, the
        surface commands (deg), the reward (:meth:`_integrate` packs its rows the same way)."""
        if self._n >= self._cap:
            self._grow()
        at = self._n * _ROW_BYTES
        self._hbytes[at : at + _STATE_BYTES] = _pack_state(*x)
        _pack_tail(self._hbytes, at + _STATE_BYTES, pc, nc, bc, u0, u1, u2, reward)
        self._n += 1

    def _new_history(self, cap: int) -> None:
        """A history array of ``cap`` rows and the byte view rows are packed through (CPython's
        own buffer: no numpy call per row)."""
        self._h = np.zeros((cap, _NH))
        self._hbytes = memoryview(self._h).cast("B")
        self._cap = cap

    def _packed_history(self) -> np.ndarray:
        """The history array's filled rows (a view)."""
        return self._h[: self._n]

    def _grow(self) -> None:
        """Double the history capacity (amortised O(1) per row)."""
        old = self._h[: self._n]
        self._new_history(2 * self._cap)
        self._h[: len(old)] = old

    def history(self) -> dict[str, np.ndarray]:
        """The episode so far, one row per plant step (row 0 = the reset state; its reward is
        NaN): a dict of 1-D float64 arrays keyed by :data:`HISTORY_FIELDS` (copies)."""
        h = self._packed_history()
        return {name: h[:, j].copy() for j, name in enumerate(HISTORY_FIELDS)}

    # ---------------------------------------------------------------------------- render, acmi
    def render(self):
        """``rgb_array``: an (H, W, 3) uint8 strip chart of the episode so far (p, nz, beta vs
        their commands, and the surfaces); ``None`` without a render mode."""
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode; returning None")
            return None
        if self._chart is None:
            self._chart = StripChart()
        title = f"{self.scenario.id}"
        if self.end_reason:
            title += f" [{self.end_reason}]"
        hist = self._packed_history()
        h = {name: hist[:, j] for j, name in enumerate(HISTORY_FIELDS)}
        return self._chart.draw(h, title=title, duration_s=self.scenario.duration_s)

    def acmi_file(self) -> str | None:
        """The path the current episode's ACMI track is (or will be) written to."""
        if self.acmi_path is None:
            return None
        if "{episode}" in self.acmi_path:
            return self.acmi_path.replace("{episode}", str(max(self._episode_count, 0)))
        return self.acmi_path

    def _write_acmi(self) -> str | None:
        """Write the episode's track; None, or the error text (also warned) if it failed."""
        self._acmi_pending = False
        h = self.history()
        try:
            write_acmi(
                self.acmi_file(),
                h["time_s"],
                h["latitude_deg"],
                h["longitude_deg"],
                h["altitude_ft"],
                h["phi_deg"],
                h["theta_deg"],
                h["psi_deg"],
                title=f"nnfc_gym {self.scenario.id} episode {self._episode_count}"
                + (f" ({self.end_reason})" if self.end_reason else ""),
                properties={
                    "AOA": h["alpha_deg"],
                    "Mach": h["mach"],
                    "TAS": h["vt_fps"] * M_PER_FT,
                },
                rate_hz=self.acmi_rate_hz,
            )
        except OSError as exc:
            problem = f"ACMI track not written to {self.acmi_file()!r}: {exc}"
            warnings.warn(problem, RuntimeWarning, stacklevel=3)
            return problem
        return None

    def close(self):
        if self._acmi_pending and self._n > 1:
            self._write_acmi()
        super().close()


_C0, _C1, _C2 = ACTION_CENTER_DEG
_H0, _H1, _H2 = ACTION_HALF_RANGE_DEG


def _onset(f: scenarios.Failure) -> float:
    return f.onset_s


def _action_entries(action) -> list[float]:
    arr = np.asarray(action, dtype=np.float64)
    if arr.shape != (3,):
        raise ValueError(
            f"action must have shape (3,) ({', '.join(ACTION_SURFACES)}), got shape {arr.shape}"
        )
    return arr.tolist()


def _clip_action(a0: float, a1: float, a2: float) -> tuple[float, float, float]:
    """The entries clipped to [-1, 1]; ``ValueError`` naming any non-finite one."""
    entries = (a0, a1, a2)
    bad = ", ".join(
        f"[{i}] {ACTION_SURFACES[i]} = {v!r}" for i, v in enumerate(entries) if not math.isfinite(v)
    )
    if bad:
        raise ValueError(f"non-finite action entry: {bad}")
    return tuple(-1.0 if a < -1.0 else (1.0 if a > 1.0 else a) for a in entries)


def _intersect(a: tuple[float, float], b: tuple[float, float]) -> tuple[float, float]:
    return max(a[0], b[0]), min(a[1], b[1])


def _load_flyable(scenario: str | os.PathLike[str] | scenarios.Scenario) -> scenarios.Scenario:
    """The scenario, refused (`scenarios.ScenarioError` naming the file and field) if it is a
    grid or its initial condition can leave the model's stated envelope."""
    sc = scenarios.load(scenario)
    where = sc.source or None
    if sc.is_grid:
        ids = ", ".join(m.id for m in sc.members)
        raise scenarios.ScenarioError(
            f"'{sc.id}' is a grid of {len(sc.members)} scenarios; make one env per member: {ids}",
            file=where,
        )
    for name in ("mach", "altitude_ft"):
        rng = getattr(sc.initial, name)
        lo, hi = MODEL_ENVELOPE[name]
        if rng.low < lo or rng.high > hi:
            raise scenarios.ScenarioError(
                f"[{rng.low:g}, {rng.high:g}] leaves the aircraft model's stated envelope "
                f"[{lo:g}, {hi:g}] (nnfc_gym.plant.MODEL_ENVELOPE)",
                file=where,
                field=f"initial.{name}",
            )
    return sc


def _reward_config(reward: RewardConfig | Mapping[str, Any] | None) -> RewardConfig:
    if reward is None:
        return RewardConfig()
    if isinstance(reward, Mapping):
        return RewardConfig(**reward)
    if not isinstance(reward, RewardConfig):
        raise TypeError(f"reward must be a RewardConfig or a mapping, got {reward!r}")
    return reward


def _check_writable(path: str) -> None:
    """``ValueError`` naming ``acmi_path`` unless a file can be created in ``path``'s folder
    (made if missing, as the writer would): tried with a temporary file, removed at once."""
    folder = Path(path).parent
    try:
        if Path(path).is_dir():
            raise IsADirectoryError(f"{path!r} is a folder")
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise ValueError(f"acmi_path {path!r} cannot be written: {exc}") from exc
