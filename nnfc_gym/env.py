"""The Gymnasium environment: track the pilot's roll-rate and normal-acceleration commands on the
JSBSim F/A-18 with the three primary surfaces (Kim & Calise 1997). See :class:`F18Env`."""

from __future__ import annotations

import math
import os
import struct
from collections.abc import Mapping, Sequence
from dataclasses import asdict, replace
from typing import Any, ClassVar

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.error import ResetNeeded

import scenarios
from nnfc_gym.metrics import RewardConfig
from nnfc_gym.plant import (
    STATE_FIELDS,
    STATE_INDEX,
    SURFACE_LIMITS_DEG,
    F18Plant,
    Trim,
    TrimError,
)

__all__ = [
    "ACTION_SURFACES",
    "END_REASONS",
    "HISTORY_FIELDS",
    "OBS_FIELDS",
    "OBS_HIGH",
    "OBS_LOW",
    "F18Env",
    "RewardConfig",
]

ACTION_SURFACES: tuple[str, ...] = ("left_stabilator", "right_stabilator", "rudder")
"""The surfaces the three action entries command, in order."""

_TRAVEL = np.array([SURFACE_LIMITS_DEG[s] for s in ACTION_SURFACES])
_CENTER_DEG = (_TRAVEL[:, 0] + _TRAVEL[:, 1]) / 2.0
_HALF_DEG = (_TRAVEL[:, 1] - _TRAVEL[:, 0]) / 2.0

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
_NS = len(STATE_FIELDS)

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
_NH = len(HISTORY_FIELDS)
_ROW_BYTES = 8 * _NH
_pack_row = struct.Struct(f"{_NH}d").pack_into
_NOBS = len(OBS_FIELDS)
_pack_obs = struct.Struct(f"{_NOBS}f").pack_into
_F32 = np.dtype(np.float32)
_empty = np.empty
# Runs of the observation that are runs of the state, in the same order.
_OBS_RATES_ANGLES = slice(_P, _THETA + 1)  # p, q, r, alpha, beta, phi, theta
_OBS_SURFACES = slice(_LS, _RUD + 1)  # left stabilator, right stabilator, rudder
if (
    OBS_FIELDS[6:13] != STATE_FIELDS[_OBS_RATES_ANGLES]
    or OBS_FIELDS[19:22] != STATE_FIELDS[_OBS_SURFACES]
):
    raise ImportError("the observation layout no longer matches the state layout")


def _make_state_dict():
    """The function ``x -> {STATE_FIELDS[i]: x[i]}`` (a new dict each call; ``x`` must have one
    value per field): one dict display with the field names as constant keys, which CPython
    builds presized in one instruction, about 0.2 us faster than ``dict(zip(STATE_FIELDS, x))``
    (26 fields, every step)."""
    names = [f"x{i}" for i in range(len(STATE_FIELDS))]
    items = ", ".join(f"{field!r}: {n}" for field, n in zip(STATE_FIELDS, names, strict=True))
    namespace: dict[str, Any] = {}
    exec(f"def state_dict(x):\n    {', '.join(names)} = x\n    return {{{items}}}\n", namespace)
    return namespace["state_dict"]


_state_dict = _make_state_dict()
_NOISE_INDEX = {name: _I[name] for name in scenarios.NOISE_SIGNALS}
_D2R = math.pi / 180.0
_RESET_OPTIONS = ("mach", "altitude_ft", "heading_deg")
_MAX_TRIM_DRAWS = 20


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
    (``nnfc_gym.plant.SURFACE_LIMITS_DEG``). So ``a = 0`` is -6.75 deg of stabilator (nose up),
    **not** 0 deg; ``env.unwrapped.surfaces_to_action(deg)`` and ``action_to_surfaces(a)``
    convert, and ``env.unwrapped.trim_action`` is the action holding the trimmed surfaces.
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
    timeline and the envelope checks all use the noise-free truth. psi is observed as its sine
    and cosine; surface entries are the actuator *positions* (after failures).

    ## Rewards

    Per plant step, from the truth state at the end of the step (``nnfc_gym.metrics``)::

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
    heading, command jitter or random segments, turbulence seed), trims wings-level,
    constant-altitude flight there with the scenario's fixed throttle (lift and pitching moment
    balanced; the aircraft then accelerates or decelerates) and starts at t = 0. When a
    randomized initial condition cannot be trimmed it is redrawn (up to 20 draws); a fixed one
    raises `TrimError` naming the scenario. Failures with ``onset_s`` 0 are applied right after
    the trim (the trim is of the healthy aircraft: the failure is unannounced); later ones at
    the end of the first plant step whose time is >= ``onset_s`` (they act from the next step).
    Turbulence is JSBSim's, seeded with the episode's ``plant_seed`` (drawn from
    ``self.np_random``), so a seed gives a bit-identical episode.

    ## Episode End

    Termination (``info["end_reason"]``): ``non_finite_state`` (a NaN/inf state or a plant
    error: the simulation diverged), ``ground_contact`` (height above ground < 10 ft),
    ``altitude_floor`` (below the scenario's ``limits.altitude_floor_ft``), ``alpha_limit``,
    ``beta_limit``, ``nz_limit``, ``mach_limit`` (``limits.violated``). Truncation:
    ``time_limit`` after ``max_episode_steps = ceil(duration_s / (dt_s * frame_skip))`` env
    steps, done by the env itself (no TimeLimit wrapper is needed or registered). Sub-stepping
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

    ``scenario``: a shipped id, a grid member id (``"high-g-turn-grid/m0.7-h10000"``), a
    ``.toml`` path or a `Scenario`; a grid id raises ``ValueError`` listing its member ids.
    ``acmi_path``: each episode's Tacview ACMI 2.2 track is written whole (temporary file, then
    ``os.replace``) at the episode's end, or at ``reset``/``close`` if it did not end (an
    episode without steps is not written); ``{episode}`` in the path is replaced by the
    0-based episode count, otherwise each episode overwrites the file.

    ``reset(options=...)`` may override ``mach``, ``altitude_ft`` and ``heading_deg`` of the
    drawn episode (the draw is still made, so the rest of the episode is unchanged).

    ## Info

    Every step (and reset): ``state`` (truth, ``PlantState.as_dict()`` of the last plant step),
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

    * v0: initial version.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        scenario: str | os.PathLike[str] | scenarios.Scenario = "high-g-turn",
        *,
        frame_skip: int = 1,
        reward: RewardConfig | Mapping[str, Any] | None = None,
        render_mode: str | None = None,
        acmi_path: str | os.PathLike[str] | None = None,
    ):
        sc = scenarios.load(scenario)
        if sc.is_grid:
            ids = ", ".join(m.id for m in sc.members)
            raise scenarios.ScenarioError(
                f"'{sc.id}' is a grid of {len(sc.members)} scenarios; make one env per member: "
                f"{ids}",
                file=sc.source or None,
            )
        self.scenario: scenarios.Scenario = sc
        if isinstance(frame_skip, bool) or not isinstance(frame_skip, int | np.integer):
            raise TypeError(f"frame_skip must be an int >= 1, got {frame_skip!r}")
        if frame_skip < 1:
            raise ValueError(f"frame_skip must be >= 1, got {frame_skip!r}")
        self.frame_skip = int(frame_skip)
        if reward is None:
            reward = RewardConfig()
        elif isinstance(reward, Mapping):
            reward = RewardConfig(**reward)
        elif not isinstance(reward, RewardConfig):
            raise TypeError(f"reward must be a RewardConfig or a mapping, got {reward!r}")
        self.reward_config = reward
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be None or one of {self.metadata['render_modes']}, "
                f"got {render_mode!r}"
            )
        self.render_mode = render_mode
        self.acmi_path = None if acmi_path is None else os.fspath(acmi_path)

        self.plant_dt_s: float = sc.dt_s
        self.dt: float = sc.dt_s * self.frame_skip
        """Simulated seconds per env step."""
        self.max_episode_steps: int = math.ceil(sc.duration_s / self.dt - 1e-9)
        self.plant = F18Plant(dt_s=sc.dt_s)

        self.action_space = spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        self.observation_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)

        self._map = (*(float(v) for v in _CENTER_DEG), *(float(v) for v in _HALF_DEG))
        self._inv_dt = 1.0 / self.plant_dt_s
        cap = min(self.max_episode_steps * self.frame_skip + 1, 1 << 16)
        self._cap = cap
        self._h = np.zeros((cap, _NH))  # the history: its first `_n` rows are filled
        self._n = 0
        self._episode_count = -1
        self._done = True
        self._started = False
        self._acmi_pending = False
        self.episode: scenarios.Episode | None = None
        self.trim: Trim | None = None
        self.end_reason: str | None = None

    # ----------------------------------------------------------------------------- conversions
    def action_to_surfaces(self, action) -> np.ndarray:
        """Surface commands (deg; left stabilator, right stabilator, rudder) for an action, after
        the clip to [-1, 1] that :meth:`step` applies."""
        a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        return _CENTER_DEG + _HALF_DEG * a

    def surfaces_to_action(self, surfaces_deg) -> np.ndarray:
        """The action (float32) that commands these surface positions (deg; left stabilator,
        right stabilator, rudder). Not clipped: entries outside [-1, 1] are beyond travel."""
        d = np.asarray(surfaces_deg, dtype=np.float64)
        return ((d - _CENTER_DEG) / _HALF_DEG).astype(np.float32)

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
        sc = self.scenario
        plant = self.plant
        init = sc.initial
        redraw = not (
            ("mach" in overrides or init.mach.is_fixed)
            and ("altitude_ft" in overrides or init.altitude_ft.is_fixed)
        )
        draws = _MAX_TRIM_DRAWS if redraw else 1
        last_error: TrimError | None = None
        for _ in range(draws):
            ep = sc.sample(self.np_random)
            if overrides:
                ep = replace(ep, **overrides)
            plant.clear_failures()
            plant.set_turbulence("none")
            try:
                trim = plant.reset(ep.mach, ep.altitude_ft, ep.heading_deg, throttle=ep.throttle)
            except TrimError as exc:
                last_error = exc
                continue
            break
        else:
            raise TrimError(
                f"scenario '{sc.id}': no trim with throttle {sc.throttle:g} after {draws} "
                f"draw(s) of the initial condition; last: {last_error}"
            ) from last_error
        self.episode = ep
        self.trim = trim
        if ep.turbulence is not None:
            tb = ep.turbulence
            plant.set_turbulence(
                tb.model, tb.severity_index, tb.wind_speed_20ft_kt, seed=ep.plant_seed
            )
        self._failures = sorted(ep.failures, key=lambda f: f.onset_s)
        self._any_failure = False
        self._apply_failures(0.0)

        sched = ep.commands
        sched.reset()
        self._sched = sched
        req = sorted(sched.required_signals)
        self._req = tuple((name, STATE_INDEX[name]) for name in req)
        lim = ep.limits
        self._limits = lim
        self._env_box = (*lim.alpha_deg, *lim.beta_deg, *lim.nz_g, *lim.mach, lim.altitude_floor_ft)
        noise = ep.sensor_noise
        if noise is not None and any(v > 0 for v in noise.as_dict().values()):
            sd = noise.as_dict()
            self._noise_sd = np.array([sd[n] for n in scenarios.NOISE_SIGNALS])
        else:
            self._noise_sd = None

        xl = tuple(plant.state_array().tolist())
        pc, nc, bc = sched.update(xl[_T], {name: xl[i] for name, i in self._req})
        self._arm_schedule()
        self._cmd = (pc, nc, bc)
        self._last_xl = xl
        self._steps = 0
        self._done = False
        self._started = True
        self.end_reason = None
        self._episode_count += 1
        self._acmi_pending = self.acmi_path is not None
        self._n = 0
        s = trim.stabilator_deg
        self._record(xl, pc, nc, bc, s, s, 0.0, math.nan)
        self._u = (s, s, 0.0)

        obs = self._observe(xl, pc, nc, bc)
        self._last_obs = obs
        zero = {"p": 0.0, "nz": 0.0, "beta": 0.0, "rate": 0.0, "termination": 0.0, "total": 0.0}
        info = self._info(xl, pc, nc, bc, None, self._u, zero)
        info["trim"] = asdict(trim)
        info["episode"] = {
            "mach": ep.mach,
            "altitude_ft": ep.altitude_ft,
            "heading_deg": ep.heading_deg,
            "plant_seed": ep.plant_seed,
        }
        return obs, info

    @property
    def reward_config(self) -> RewardConfig:
        """The reward's weights and scales (`RewardConfig`); may be replaced between steps."""
        return self._reward_config

    @reward_config.setter
    def reward_config(self, config: RewardConfig) -> None:
        if not isinstance(config, RewardConfig):
            raise TypeError(f"reward_config must be a RewardConfig, got {config!r}")
        self._reward_config = config
        c = config
        self._reward_coefs = (
            c.p_scale_deg_s,
            c.nz_scale_g,
            c.beta_scale_deg,
            c.w_p,
            c.w_nz,
            c.w_beta,
            c.w_rate,
            *c.rate_limits_deg_s,
        )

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
            return
        seg = sched.segments[i]
        t_end = math.inf if seg.end_time_s is None else seg.end_time_s - 1e-6
        cond = seg.end_when
        if cond is None:
            self._segment_end = (t_end, None, 0)
        else:  # a "time_s" condition reads update's time argument: state entry 0
            self._segment_end = (t_end, cond.check, STATE_INDEX[cond.signal])

    def _reset_overrides(self, options: Mapping[str, Any] | None) -> dict[str, float]:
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
        return out

    def _apply_failures(self, time_s: float) -> None:
        """Apply every pending failure whose onset has come (time_s >= onset_s - 1e-9)."""
        pending = self._failures
        plant = self.plant
        while pending and time_s >= pending[0].onset_s - 1e-9:
            f = pending.pop(0)
            self._any_failure = True
            if f.kind == "effectiveness":
                plant.set_effectiveness(f.surface, f.value)
            else:
                plant.set_stuck(f.surface, f.position_deg)
        self._next_onset = pending[0].onset_s - 1e-9 if pending else math.inf

    # ------------------------------------------------------------------------------------ step
    def step(self, action):
        if self._done:
            self._raise_done()
        # -- action -> surface commands (deg): validate, clip to [-1, 1], map onto travel
        if type(action) is np.ndarray and action.shape == (3,):
            a0, a1, a2 = action.tolist()
        else:
            a0, a1, a2 = self._action_entries(action)
        # NaN fails every comparison: entries in [-1, 1] need neither the finiteness check nor
        # the clip
        if not (-1.0 <= a0 <= 1.0 and -1.0 <= a1 <= 1.0 and -1.0 <= a2 <= 1.0):
            a0, a1, a2 = self._clip_action(a0, a1, a2)
        c0, c1, c2, h0, h1, h2 = self._map
        u0 = c0 + h0 * a0
        u1 = c1 + h1 * a1
        u2 = c2 + h2 * a2

        plant_step = self.plant._step_fast
        p_scale, nz_scale, beta_scale, w_p, w_nz, w_beta, w_rate, l0, l1, l2 = self._reward_coefs
        inv_dt = self._inv_dt
        alo, ahi, blo, bhi, nlo, nhi, mlo, mhi, floor = self._env_box
        t_end, end_check, end_i = self._segment_end
        xl = self._last_xl
        pc, nc, bc = self._cmd
        sp = sn = sb = su = 0.0
        n = 0
        reason = error = None
        for _ in range(self.frame_skip):
            prev = xl
            try:
                xl = plant_step(u0, u1, u2)
            except (ValueError, RuntimeError, ArithmeticError) as exc:
                reason = "non_finite_state"
                error = f"{type(exc).__name__}: {exc}"
                break
            if not math.isfinite(sum(xl)):
                reason = "non_finite_state"
                self._record(xl, pc, nc, bc, u0, u1, u2, math.nan)
                break
            t = xl[_T]
            if t >= self._next_onset:
                self._apply_failures(t)
            if t >= t_end or (end_check is not None and end_check(xl[end_i])):
                pc, nc, bc = self._sched.update(t, {name: xl[i] for name, i in self._req})
                self._arm_schedule()
                t_end, end_check, end_i = self._segment_end
            # metrics.reward_terms, inlined: the same operations in the same order (the reward
            # is bit-for-bit metrics.step_reward; tests/test_env.py checks)
            ep = (pc - xl[_P]) / p_scale
            en = (nc - xl[_NZ]) / nz_scale
            eb = (bc - xl[_BETA]) / beta_scale
            r0 = (xl[_LS] - prev[_LS]) * inv_dt / l0
            r1 = (xl[_RS] - prev[_RS]) * inv_dt / l1
            r2 = (xl[_RUD] - prev[_RUD]) * inv_dt / l2
            tp = w_p * ep * ep
            tn = w_nz * en * en
            tb = w_beta * eb * eb
            tu = w_rate * (r0 * r0 + r1 * r1 + r2 * r2)
            sp += tp
            sn += tn
            sb += tb
            su += tu
            n += 1
            i = self._n
            if i >= self._cap:
                self._grow()
            _pack_row(self._h, i * _ROW_BYTES, *xl, pc, nc, bc, u0, u1, u2, -(tp + tn + tb + tu))
            self._n = i + 1
            if not (
                alo <= xl[_ALPHA] <= ahi
                and blo <= xl[_BETA] <= bhi
                and nlo <= xl[_NZ] <= nhi
                and mlo <= xl[_MACH] <= mhi
                and xl[_ALT] >= floor
                and xl[_AGL] >= GROUND_CONTACT_AGL_FT
            ):
                reason = self._envelope_exit(xl)
                break

        self._steps += 1
        terminated = reason is not None
        truncated = False
        if not terminated and self._steps >= self.max_episode_steps:
            reason = "time_limit"
            truncated = True
        if n > 1:
            k = 1.0 / n
            sp *= k
            sn *= k
            sb *= k
            su *= k
        pen = self._reward_config.termination_penalty if terminated else 0.0
        reward = -(sp + sn + sb + su) - pen
        self._cmd = (pc, nc, bc)
        if reason == "non_finite_state":
            obs = self._last_obs.copy()
        else:
            self._last_xl = xl
            # The observation: without sensor noise and with the unbounded signals in bounds
            # (then commands, angles, surfaces and the errors cannot leave them either), no clip
            # is needed and the values are packed straight into a new array; otherwise (and
            # for a value beyond float32) `_observe` draws the noise and clips.
            p, nz = xl[_P], xl[_NZ]
            obs = None
            if self._noise_sd is None and (
                -1000.0 < p < 1000.0
                and -1000.0 < xl[_Q] < 1000.0
                and -1000.0 < xl[_R] < 1000.0
                and -50.0 < nz < 50.0
                and xl[_MACH] <= 5.0
                and -1000.0 <= xl[_ALT] <= 100000.0
                and xl[_QBAR] <= 20000.0
            ):
                psi = xl[_PSI] * _D2R
                obs = _empty(_NOBS, _F32)
                try:
                    _pack_obs(
                        obs,
                        0,
                        pc,
                        nc,
                        bc,
                        pc - p,
                        nc - nz,
                        bc - xl[_BETA],
                        *xl[_OBS_RATES_ANGLES],
                        math.sin(psi),
                        math.cos(psi),
                        nz,
                        xl[_MACH],
                        xl[_ALT],
                        xl[_QBAR],
                        *xl[_OBS_SURFACES],
                    )
                except OverflowError:
                    obs = None
            if obs is None:
                obs = self._observe(xl, pc, nc, bc)
            self._last_obs = obs
        info = {
            "state": _state_dict(xl),
            "commands": {"p_cmd_deg_s": pc, "nz_cmd_g": nc, "beta_cmd_deg": bc},
            "failures": self.plant.failures if self._any_failure else {},
            "segment_index": self._sched.segment_index,
            "time_s": xl[_T],
            "end_reason": reason,
            "surfaces_cmd_deg": {"left_stabilator": u0, "right_stabilator": u1, "rudder": u2},
            "reward_terms": {
                "p": sp,
                "nz": sn,
                "beta": sb,
                "rate": su,
                "termination": -pen,
                "total": reward,
            },
        }
        if reason is not None:
            if error is not None:
                info["plant_error"] = error
            self._done = True
            self.end_reason = reason
            if self._acmi_pending:
                self._write_acmi()
        return obs, reward, terminated, truncated, info

    def _raise_done(self) -> None:
        if not self._started:
            raise ResetNeeded("call reset() before step()")
        raise ResetNeeded(
            f"the episode has ended (end_reason={self.end_reason!r}); call reset() first"
        )

    def _envelope_exit(self, xl: Sequence[float]) -> str:
        """The end reason of a state outside the envelope (ground contact first)."""
        if xl[_AGL] < GROUND_CONTACT_AGL_FT:
            return "ground_contact"
        signals = {name: xl[i] for name, i in _LIMIT_SIGNALS}
        return _LIMIT_REASON[self._limits.violated(signals)]

    @staticmethod
    def _action_entries(action) -> list[float]:
        arr = np.asarray(action, dtype=np.float64)
        if arr.shape != (3,):
            raise ValueError(
                f"action must have shape (3,) ({', '.join(ACTION_SURFACES)}), got shape {arr.shape}"
            )
        return arr.tolist()

    @staticmethod
    def _clip_action(a0: float, a1: float, a2: float) -> tuple[float, float, float]:
        """The entries clipped to [-1, 1]; ``ValueError`` naming any non-finite one."""
        entries = (a0, a1, a2)
        bad = ", ".join(
            f"[{i}] {ACTION_SURFACES[i]} = {v!r}"
            for i, v in enumerate(entries)
            if not math.isfinite(v)
        )
        if bad:
            raise ValueError(f"non-finite action entry: {bad}")
        return tuple(-1.0 if a < -1.0 else (1.0 if a > 1.0 else a) for a in entries)

    # ----------------------------------------------------------------------- obs, info, record
    def _observe(self, xl: Sequence[float], pc: float, nc: float, bc: float) -> np.ndarray:
        """The observation: the scenario's sensor noise added, clipped into the bounds (step
        skips this for a noise-free state in bounds, where the clip changes nothing)."""
        p, q, r = xl[_P], xl[_Q], xl[_R]
        alpha, beta, phi, theta, nz = xl[_ALPHA], xl[_BETA], xl[_PHI], xl[_THETA], xl[_NZ]
        if self._noise_sd is not None:
            # NOISE_SIGNALS order: p, q, r, alpha, beta, nz, phi, theta
            w = (self._noise_sd * self.np_random.standard_normal(8)).tolist()
            p += w[0]
            q += w[1]
            r += w[2]
            alpha += w[3]
            beta += w[4]
            nz += w[5]
            phi += w[6]
            theta += w[7]
        psi = xl[_PSI] * _D2R
        o = np.array(
            (
                pc,
                nc,
                bc,
                pc - p,
                nc - nz,
                bc - beta,
                p,
                q,
                r,
                alpha,
                beta,
                phi,
                theta,
                math.sin(psi),
                math.cos(psi),
                nz,
                xl[_MACH],
                xl[_ALT],
                xl[_QBAR],
                xl[_LS],
                xl[_RS],
                xl[_RUD],
            ),
            dtype=np.float32,
        )
        np.maximum(o, OBS_LOW, out=o)
        np.minimum(o, OBS_HIGH, out=o)
        return o

    def _info(self, xl, pc, nc, bc, reason, u, terms) -> dict[str, Any]:
        return {
            "state": _state_dict(xl),
            "commands": {"p_cmd_deg_s": pc, "nz_cmd_g": nc, "beta_cmd_deg": bc},
            "failures": self.plant.failures if self._any_failure else {},
            "segment_index": self._sched.segment_index,
            "time_s": xl[_T],
            "end_reason": reason,
            "surfaces_cmd_deg": {
                "left_stabilator": u[0],
                "right_stabilator": u[1],
                "rudder": u[2],
            },
            "reward_terms": terms,
        }

    def _record(self, x, pc, nc, bc, u0, u1, u2, reward) -> None:
        i = self._n
        if i >= self._cap:
            self._grow()
        _pack_row(self._h, i * _ROW_BYTES, *x, pc, nc, bc, u0, u1, u2, reward)
        self._n = i + 1

    def _grow(self) -> None:
        """Double the history capacity (amortised O(1) per row)."""
        self._h = np.concatenate([self._h, np.zeros_like(self._h)])
        self._cap = self._h.shape[0]

    def history(self) -> dict[str, np.ndarray]:
        """The episode so far, one row per plant step (row 0 = the reset state; its reward is
        NaN): a dict of 1-D float64 arrays keyed by :data:`HISTORY_FIELDS` (copies)."""
        n = self._n
        return {name: self._h[:n, j].copy() for j, name in enumerate(HISTORY_FIELDS)}

    # ---------------------------------------------------------------------------- render, acmi
    def render(self):
        """``rgb_array``: an (H, W, 3) uint8 strip chart of the episode so far (p, nz, beta vs
        their commands, and the surfaces); ``None`` without a render mode."""
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode; returning None")
            return None
        from nnfc_gym.render import strip_chart

        title = f"{self.scenario.id}"
        if self.end_reason:
            title += f" [{self.end_reason}]"
        return strip_chart(self.history(), title=title)

    def acmi_file(self) -> str | None:
        """The path the current episode's ACMI track is (or will be) written to."""
        if self.acmi_path is None:
            return None
        if "{episode}" in self.acmi_path:
            return self.acmi_path.replace("{episode}", str(max(self._episode_count, 0)))
        return self.acmi_path

    def _write_acmi(self) -> None:
        from nnfc_gym.acmi import write_acmi

        self._acmi_pending = False
        h = self.history()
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
                "TAS": h["vt_fps"] * 0.3048,
            },
        )

    def close(self):
        if self._acmi_pending and self._n > 1:
            self._write_acmi()
        super().close()


_LIMIT_SIGNALS = tuple(
    (name, STATE_INDEX[name]) for name in ("alpha_deg", "beta_deg", "nz_g", "mach", "altitude_ft")
)
