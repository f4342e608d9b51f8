"""Env construction and the frame-skip action hold shared by training and the shipped policies.

- :func:`make_env` / :func:`env_factory`: an ``F18Env`` (``nnfc_gym/F18-v0``) for training or
  evaluation, wrapped in SB3's ``Monitor`` (episode return and length in ``info["episode"]``,
  plus the episode's ``end_reason``), with the training reward (:func:`training_reward`);
- :class:`IncrementalActions` / :func:`incremental_to_env_action`: the agents' action
  parameterisation (symmetric and differential stabilator and rudder *increments* on the
  surfaces' current positions, so a zero action holds the surfaces where they are);
- :class:`TaskSpec` / :class:`TaskState`: the training task's options (observation additions,
  reward terms, domain randomization) and their per-row state on arrays, one implementation
  used by :class:`TaskFeatures` (the JSBSim env), ``agents.rl.twin_env`` (the twin) and
  :class:`agents.rl.policies.RLPolicy` (flying the trained agent);
- :class:`ActionHold`: the counter that holds a policy's action for ``hold`` consecutive env
  calls, so a policy trained at ``frame_skip = F`` flies an env of ``frame_skip = 1`` exactly as
  it was trained (decisions at plant steps 0, F, 2F, ... of each episode).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import gymnasium
import numpy as np

from nnfc_gym.actions import ACTION_CENTER_DEG, ACTION_HALF_RANGE_DEG, surfaces_deg_to_action
from nnfc_gym.env import OBS_FIELDS, F18Env
from nnfc_gym.metrics import RewardConfig

__all__ = [
    "DEFAULT_TERMINATION_PENALTY",
    "INCREMENT_DEG",
    "NOMINAL_MODEL",
    "TASK_NMAE_RANGES",
    "TASK_PRESETS",
    "ActionHold",
    "IncrementalActions",
    "TaskFeatures",
    "TaskObserver",
    "TaskSpec",
    "TaskState",
    "env_factory",
    "hold_steps",
    "incremental_to_env_action",
    "make_env",
    "training_reward",
]

DEFAULT_TERMINATION_PENALTY = 10_000.0
"""Reward units subtracted on a terminating env step (leaving the envelope, ground contact,
divergence) during training. The tracking cost per decision averages ~10 for a poor policy
(a 10 deg/s roll-rate or 1 g error costs 1; a missed 60 deg/s roll command 36), so with
gamma = 0.99 (a ~100-decision horizon) the discounted cost of flying on is a few thousand at
most: with 10,000 a departure always costs more than tracking badly, so ending an episode early
never pays. (1,000 did not suffice: PPO and SAC both learned to depart on 40-55 % of the
training episodes within 2e5 steps.)"""


INCREMENT_DEG: tuple[float, float, float] = (1.5, 1.5, 3.0)
"""Agent action scale (deg): symmetric stabilator, differential stabilator, rudder increments
for an action entry of 1. The actuators lag at 30 rad/s (stabilators) and 40 rad/s (rudder)
into 40 and 82 deg/s rate limits, so an increment of ~1.3 / 2 deg already commands the full
rate: the action spans the surfaces' rate range."""

_SURFACE_OBS = slice(OBS_FIELDS.index("left_stab_deg"), OBS_FIELDS.index("rudder_deg") + 1)


def incremental_to_env_action(
    action: np.ndarray,
    observation: np.ndarray,
    increment_deg: tuple[float, float, float] = INCREMENT_DEG,
) -> np.ndarray:
    """The env action (float32, [-1, 1] over each surface's travel) for an agent action
    ``(sym, diff, rudder)`` in [-1, 1]^3 (clipped) taken on ``observation`` (its surface
    positions, deg): left stabilator = position + k_s (sym + diff), right = position +
    k_s (sym - diff), rudder = position + k_r rudder, with ``(k_s, k_d, k_r) = increment_deg``
    (``k_d`` scales ``diff``). Works row-wise on batches ``(n, 3)`` / ``(n, 22)``."""
    a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
    pos = np.asarray(observation, dtype=np.float64)[..., _SURFACE_OBS]
    ks, kd, kr = increment_deg
    sym, diff = ks * a[..., 0], kd * a[..., 1]
    delta = np.stack([sym + diff, sym - diff, kr * a[..., 2]], axis=-1)
    return np.clip(surfaces_deg_to_action(pos + delta), -1.0, 1.0)


_I_LEFT = OBS_FIELDS.index("left_stab_deg")


def _incremental_one(
    action: Any, observation: np.ndarray, increment_deg: tuple[float, float, float]
) -> np.ndarray:
    """:func:`incremental_to_env_action` for one ``(3,)`` action, in Python floats (the same
    float64 operations in the same order, so bit-identical; a third of the numpy cost)."""
    a0, a1, a2 = action.tolist() if type(action) is np.ndarray else map(float, action)
    a0 = -1.0 if a0 < -1.0 else (1.0 if a0 > 1.0 else a0)
    a1 = -1.0 if a1 < -1.0 else (1.0 if a1 > 1.0 else a1)
    a2 = -1.0 if a2 < -1.0 else (1.0 if a2 > 1.0 else a2)
    ks, kd, kr = increment_deg
    sym, diff = ks * a0, kd * a1
    p0, p1, p2 = observation[_I_LEFT : _I_LEFT + 3].tolist()
    (c0, c1, c2), (h0, h1, h2) = ACTION_CENTER_DEG, ACTION_HALF_RANGE_DEG
    e0 = (p0 + (sym + diff) - c0) / h0
    e1 = (p1 + (sym - diff) - c1) / h1
    e2 = (p2 + kr * a2 - c2) / h2
    return np.array(
        [min(max(e0, -1.0), 1.0), min(max(e1, -1.0), 1.0), min(max(e2, -1.0), 1.0)],
        dtype=np.float32,
    )


class IncrementalActions(gymnasium.Wrapper):
    """Takes agent actions ``(sym, diff, rudder)`` (see :func:`incremental_to_env_action`) and
    steps the wrapped ``F18Env`` with the surface commands they make from the last
    observation's surface positions."""

    def __init__(
        self, env: gymnasium.Env, increment_deg: tuple[float, float, float] = INCREMENT_DEG
    ):
        super().__init__(env)
        self.increment_deg = tuple(float(v) for v in increment_deg)
        self._obs: np.ndarray | None = None

    def reset(self, **kwargs: Any):
        obs, info = self.env.reset(**kwargs)
        self._obs = obs
        return obs, info

    def step(self, action):
        assert self._obs is not None, "reset() first"
        if np.shape(action) == (3,):
            env_action = _incremental_one(action, self._obs, self.increment_deg)
        else:
            env_action = incremental_to_env_action(action, self._obs, self.increment_deg)
        obs, reward, terminated, truncated, info = self.env.step(env_action)
        self._obs = obs
        return obs, reward, terminated, truncated, info


class SlimInfo(gymnasium.Wrapper):
    """Passes on only ``info["end_reason"]`` (what ``Monitor`` and the training need). The
    env's full ``info`` (truth state, commands, reward terms) would otherwise be pickled
    through the ``SubprocVecEnv`` pipe at every step, a cost larger than the plant's."""

    def reset(self, **kwargs: Any):
        obs, info = self.env.reset(**kwargs)
        return obs, {"end_reason": info.get("end_reason")}

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        return obs, reward, terminated, truncated, {"end_reason": info.get("end_reason")}


TASK_NMAE_RANGES: tuple[float, float, float] = (120.0, 7.0, 2.0)
"""Command ranges (deg/s, g, deg) of the ``nmae`` reward: ``rl-train``'s p and nz command
spans (-60..60 deg/s, -1..6 g) and beta's nominal range (``nnfc_gym.metrics.
NMAE_FALLBACK_RANGES``), so the per-decision cost averaged over an episode is that episode's
nMAE (%) against the training distribution's ranges."""

_ERR = slice(OBS_FIELDS.index("p_err_deg_s"), OBS_FIELDS.index("beta_err_deg") + 1)
_CMD = slice(OBS_FIELDS.index("p_cmd_deg_s"), OBS_FIELDS.index("beta_cmd_deg") + 1)
_MEASURED = [OBS_FIELDS.index(k) for k in ("p_deg_s", "nz_g", "beta_deg")]


NOMINAL_MODEL: dict[str, tuple[float, float]] = {
    "aero_scale_range": (1.0, 1.0), "effectiveness_range": (1.0, 1.0),
    "inertia_scale_range": (1.0, 1.0), "cg_shift_in_range": (0.0, 0.0),
    "actuator_bandwidth_range": (1.0, 1.0),
}  # fmt: skip
"""The :class:`TaskSpec` model-uncertainty ranges that draw nothing (the nominal aircraft)."""
_RANGE_BOUNDS: dict[str, tuple[float, float]] = {
    "aero_scale_range": (0.1, 10.0), "effectiveness_range": (0.0, 2.0),
    "inertia_scale_range": (0.1, 10.0), "cg_shift_in_range": (-50.0, 50.0),
    "actuator_bandwidth_range": (0.05, 10.0), "loss_effectiveness_range": (0.0, 2.0),
}  # fmt: skip


@dataclass(frozen=True)
class TaskSpec:
    """The training task's options beyond ``F18-v0`` (all off by default: today's task).

    Observation additions (appended to the 22 fields, in this order):
    ``integrals``: leaky integrals of the p, nz, beta tracking errors (deg, g s, deg;
    ``integral_tau_s`` leak, s); ``prev_action``: the agent's previous action (3);
    ``filtered_commands``: the p, nz, beta commands through first-order filters of
    ``filter_tau_s`` (s) and the measured signals' errors from them (6).
    Reward: ``reward="quadratic"`` (the env's ``RewardConfig`` cost) or ``"nmae"`` (the env's
    tracking terms off, its surface-rate term kept, plus ``100 * mean_i |e_i| / R_i`` per
    decision, ``R`` = :data:`TASK_NMAE_RANGES`); ``w_smooth``: cost per decision of
    ``w_smooth * |a - a_prev|^2`` (agent action units). Terminations: the env's, with the
    training termination penalty.
    Domain randomization (twin only, ``agents.rl.twin_env``; all nominal by default), drawn
    per aircraft at each (auto)reset, each ``*_range`` a uniform ``(lo, hi)``: the model
    (``F18Twin.set_uncertainty``, set before the aircraft's trim) with ``aero_scale_range``
    (each of the six aerodynamic axes its own draw), ``effectiveness_range`` (the control
    power of each stabilator and the rudder, its own draw), ``inertia_scale_range`` (the
    whole inertia tensor), ``cg_shift_in_range`` (in, + aft) and
    ``actuator_bandwidth_range`` (each of the three actuators its own draw); failures with
    a uniform onset over the episode: with probability ``loss_probability`` one surface's
    effectiveness drops to a draw in ``loss_effectiveness_range`` (``set_effectiveness``),
    with probability ``stuck_probability`` one surface sticks where it is (``set_stuck``);
    ``noise_scale`` times :data:`NOISE_SD` Gaussian sensor noise on the observed rates,
    angles and nz.
    """

    integrals: bool = False
    prev_action: bool = False
    filtered_commands: bool = False
    integral_tau_s: float = 2.0
    filter_tau_s: tuple[float, float, float] = (0.17, 0.52, 0.17)
    reward: str = "quadratic"
    w_smooth: float = 0.0
    effectiveness_range: tuple[float, float] = (1.0, 1.0)
    stuck_probability: float = 0.0
    noise_scale: float = 0.0
    nmae_ranges: tuple[float, float, float] = field(default=TASK_NMAE_RANGES)
    aero_scale_range: tuple[float, float] = (1.0, 1.0)
    inertia_scale_range: tuple[float, float] = (1.0, 1.0)
    cg_shift_in_range: tuple[float, float] = (0.0, 0.0)
    actuator_bandwidth_range: tuple[float, float] = (1.0, 1.0)
    loss_probability: float = 0.0
    loss_effectiveness_range: tuple[float, float] = (0.3, 0.9)

    def __post_init__(self) -> None:
        if self.reward not in ("quadratic", "nmae"):
            raise ValueError(f"TaskSpec.reward must be 'quadratic' or 'nmae', got {self.reward!r}")
        for name, (lo_ok, hi_ok) in _RANGE_BOUNDS.items():
            lo, hi = getattr(self, name)
            if not lo_ok <= lo <= hi <= hi_ok:
                raise ValueError(f"{name} must be {lo_ok:g} <= lo <= hi <= {hi_ok:g}, "
                                 f"got {(lo, hi)}")  # fmt: skip
        for name in ("stuck_probability", "loss_probability"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"{name} must be in [0, 1], got {getattr(self, name)}")
        if self.integral_tau_s <= 0 or min(self.filter_tau_s) <= 0:
            raise ValueError("integral_tau_s and filter_tau_s must be > 0 (s)")

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None) -> TaskSpec:
        """The spec of a ``training.json`` ``task`` entry (None: today's task)."""
        if not d:
            return cls()
        d = dict(d)
        for k in ("filter_tau_s", "nmae_ranges", *_RANGE_BOUNDS):
            if k in d:
                d[k] = tuple(d[k])
        return cls(**d)

    @property
    def extra_fields(self) -> tuple[str, ...]:
        """Names of the observation entries appended to ``OBS_FIELDS`` (units in the names)."""
        out: list[str] = []
        if self.integrals:
            out += ["int_p_err_deg", "int_nz_err_g_s", "int_beta_err_deg"]
        if self.prev_action:
            out += ["prev_action_sym", "prev_action_diff", "prev_action_rudder"]
        if self.filtered_commands:
            out += [
                "p_cmd_filtered_deg_s",
                "nz_cmd_filtered_g",
                "beta_cmd_filtered_deg",
                "p_err_filtered_deg_s",
                "nz_err_filtered_g",
                "beta_err_filtered_deg",
            ]
        return tuple(out)

    @property
    def randomizes(self) -> bool:
        """Whether the spec asks for domain randomization."""
        return self.randomizes_model or self.stuck_probability > 0 or (
            self.loss_probability > 0 or self.noise_scale > 0)  # fmt: skip

    @property
    def randomizes_model(self) -> bool:
        """Whether the spec draws model uncertainty (``F18Twin.set_uncertainty`` knobs)."""
        return any(getattr(self, k) != v for k, v in NOMINAL_MODEL.items())

    def env_reward(self, reward: RewardConfig) -> RewardConfig:
        """The env's ``RewardConfig`` under this spec (``nmae``: tracking weights 0)."""
        if self.reward == "quadratic":
            return reward
        return RewardConfig(**{**asdict(reward), "w_p": 0.0, "w_nz": 0.0, "w_beta": 0.0})


NOISE_SD: dict[str, float] = {
    "p_deg_s": 0.3,
    "q_deg_s": 0.3,
    "r_deg_s": 0.3,
    "alpha_deg": 0.2,
    "beta_deg": 0.2,
    "phi_deg": 0.2,
    "theta_deg": 0.2,
    "nz_g": 0.03,
}
"""Sensor noise SDs (units in the names) that :attr:`TaskSpec.noise_scale` multiplies: the
order of an air-data and rate-gyro package's noise (deg/s, deg, g)."""


TASK_PRESETS: dict[str, TaskSpec] = {
    "default": TaskSpec(),
    "posed": TaskSpec(
        integrals=True,
        prev_action=True,
        filtered_commands=True,
        reward="nmae",
        w_smooth=1.0,
        effectiveness_range=(0.7, 1.3),
        stuck_probability=0.1,
        noise_scale=1.0,
    ),
}
TASK_PRESETS["randomized"] = replace(
    TASK_PRESETS["posed"], aero_scale_range=(0.85, 1.15), inertia_scale_range=(0.9, 1.1),
    cg_shift_in_range=(-6.0, 6.0), actuator_bandwidth_range=(0.5, 1.0), loss_probability=0.1,
)  # fmt: skip
"""Named tasks (``nnfc-train --task``): ``default`` is ``F18-v0``'s as trained so far;
``posed`` turns every option on (docs/baselines.md, "How the RL task is posed", gives each
choice and the ablation commands, ``--task posed --task-set KEY=VALUE`` turning one off);
``randomized`` is ``posed`` with the model drawn too, over the uncertainty campaign's ranges
(``scenarios/families/uncertainty-campaign.toml``: aero x0.85-1.15, control power x0.7-1.3,
CG +/-6 in, actuators 0.5-1x as fast) plus inertia x0.9-1.1 and a 10 % chance of a partial
loss of one surface. ``posed`` keeps its model nominal: its results in docs/baselines.md
were measured so, and no run has yet shown that the model draws help the transfer."""


class TaskState:
    """Per-row state of a :class:`TaskSpec`'s observation additions and extra costs, on arrays
    ``(n, ...)``: :meth:`reset_rows` at an episode's first observation, :meth:`advance_rows`
    after each decision (returns the extra cost), :meth:`features_rows` (the observation the
    agent sees). ``control_dt_s``: the decision interval (s)."""

    def __init__(self, spec: TaskSpec, n: int, control_dt_s: float):
        self.spec, self.n, self.dt = spec, int(n), float(control_dt_s)
        self.integral = np.zeros((self.n, 3))
        self.prev = np.zeros((self.n, 3))
        self.filt = np.zeros((self.n, 3))
        self._leak = math.exp(-self.dt / spec.integral_tau_s)
        self._gain = 1.0 - np.exp(-self.dt / np.asarray(spec.filter_tau_s, dtype=float))

    def reset_rows(self, idx: Any, obs: np.ndarray) -> None:
        """Start rows ``idx`` on their first observations ``obs`` (``(len(idx), 22)``)."""
        o = np.asarray(obs, dtype=np.float64).reshape(-1, len(OBS_FIELDS))
        self.integral[idx] = 0.0
        self.prev[idx] = 0.0
        self.filt[idx] = o[:, _CMD]

    def advance_rows(self, idx: Any, obs: np.ndarray, action: np.ndarray) -> np.ndarray:
        """Rows ``idx`` took ``action`` (agent units) and see ``obs``: update the integrals,
        filters and previous action; returns each row's extra cost (reward units, >= 0)."""
        o = np.asarray(obs, dtype=np.float64).reshape(-1, len(OBS_FIELDS))
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(-1, 3), -1.0, 1.0)
        s = self.spec
        err = o[:, _ERR]
        cost = np.zeros(o.shape[0])
        if s.reward == "nmae":
            cost += 100.0 * np.mean(np.abs(err) / np.asarray(s.nmae_ranges), axis=1)
        if s.w_smooth:
            cost += s.w_smooth * np.sum((a - self.prev[idx]) ** 2, axis=1)
        self.integral[idx] = self._leak * self.integral[idx] + self.dt * err
        self.filt[idx] += self._gain * (o[:, _CMD] - self.filt[idx])
        self.prev[idx] = a
        return cost

    def features_rows(self, idx: Any, obs: np.ndarray) -> np.ndarray:
        """The agent's observation of rows ``idx`` (float32, 22 + ``len(extra_fields)``)."""
        o = np.asarray(obs, dtype=np.float32).reshape(-1, len(OBS_FIELDS))
        parts = [o]
        if self.spec.integrals:
            parts.append(self.integral[idx])
        if self.spec.prev_action:
            parts.append(self.prev[idx])
        if self.spec.filtered_commands:
            f = self.filt[idx]
            parts += [f, f - o[:, _MEASURED]]
        return np.concatenate(parts, axis=1).astype(np.float32)


class TaskObserver:
    """A flying policy's side of a :class:`TaskSpec` (:class:`agents.rl.policies.RLPolicy`):
    at each decision :meth:`observe` gives the network's observations of the deciding rows
    (a row's first decision, or one flagged by ``episode_start``, starts it anew; the others
    advance with the action :meth:`acted` stored), as the training env computed them."""

    def __init__(self, spec: TaskSpec, control_dt_s: float):
        self.spec, self.control_dt_s = spec, float(control_dt_s)
        self.reset()

    def reset(self) -> None:
        """Forget every row (the next decision starts each anew)."""
        self.state: TaskState | None = None
        self._last = np.zeros((0, 3))

    def observe(self, rows: np.ndarray, due: np.ndarray, episode_start: Any = None) -> np.ndarray:
        """Network observations of the rows where ``due`` (``rows``: all ``(n, 22)``)."""
        n = rows.shape[0]
        fresh = np.zeros(n, dtype=bool)
        if self.state is None or self.state.n != n:
            self.state, self._last, fresh[:] = TaskState(self.spec, n, self.control_dt_s), (
                np.zeros((n, 3))), True  # fmt: skip
        elif episode_start is not None:
            start = np.asarray(episode_start, dtype=bool).reshape(-1)
            fresh |= np.repeat(start, n) if start.size == 1 else start
        idx = np.flatnonzero(due)
        new, old = idx[fresh[idx]], idx[~fresh[idx]]
        self.state.reset_rows(new, rows[new])
        self.state.advance_rows(old, rows[old], self._last[old])
        return self.state.features_rows(idx, rows[idx])

    def acted(self, due: np.ndarray, actions: np.ndarray) -> None:
        """The network's actions (agent units) of the rows where ``due``."""
        self._last[np.flatnonzero(due)] = actions


def extended_space(base: gymnasium.spaces.Box, k: int) -> gymnasium.spaces.Box:
    """``base`` (the env's observation box) with ``k`` unbounded float32 entries appended."""
    low = np.concatenate([base.low, np.full(k, -np.inf, np.float32)])
    high = np.concatenate([base.high, np.full(k, np.inf, np.float32)])
    return gymnasium.spaces.Box(low, high, dtype=np.float32)


class TaskFeatures(gymnasium.Wrapper):
    """One env (agent actions, e.g. over :class:`IncrementalActions`) under a
    :class:`TaskSpec`: observations with its additions, rewards minus its extra costs."""

    def __init__(self, env: gymnasium.Env, spec: TaskSpec, control_dt_s: float):
        super().__init__(env)
        self.task = spec
        self.state = TaskState(spec, 1, control_dt_s)
        k = len(spec.extra_fields)
        base = env.observation_space
        self.observation_space = extended_space(base, k)

    def reset(self, **kwargs: Any):
        obs, info = self.env.reset(**kwargs)
        self.state.reset_rows([0], obs)
        return self.state.features_rows([0], obs)[0], info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        cost = self.state.advance_rows([0], obs, action)
        return self.state.features_rows([0], obs)[0], reward - float(cost[0]), terminated, (
            truncated), info  # fmt: skip


def training_reward(termination_penalty: float = DEFAULT_TERMINATION_PENALTY) -> RewardConfig:
    """The training reward: the env's default tracking cost (``RewardConfig``) plus a
    ``termination_penalty`` (reward units) on a terminating step."""
    return RewardConfig(termination_penalty=float(termination_penalty))


def make_env(
    scenario: str = "rl-train",
    *,
    frame_skip: int = 4,
    reward: RewardConfig | dict[str, Any] | None = None,
    seed: int | None = None,
    monitor: bool = True,
    incremental: bool = True,
    reward_scale: float = 1.0,
    slim_info: bool = True,
    task: TaskSpec | dict[str, Any] | None = None,
) -> gymnasium.Env:
    """An ``F18Env`` on ``scenario`` at ``frame_skip`` plant steps per env step, with ``reward``
    (default :func:`training_reward`), with :class:`IncrementalActions` (``incremental``),
    optionally in a ``Monitor`` (which records the unscaled return) and then multiplying the
    reward by ``reward_scale`` (1: none); with ``slim_info`` only ``info["end_reason"]`` is
    passed on (:class:`SlimInfo`); ``task`` (:class:`TaskSpec`, default today's task) adds
    its observations and reward terms (:class:`TaskFeatures`; its domain randomization is the
    twin's and is ignored here); ``seed`` seeds the action
    space (the env itself is seeded by its first ``reset(seed=...)``, which the VecEnv does)."""
    if reward is None:
        reward = training_reward()
    elif isinstance(reward, dict):
        reward = RewardConfig(**reward)
    spec = task if isinstance(task, TaskSpec) else TaskSpec.from_dict(task)
    env: gymnasium.Env = F18Env(scenario, frame_skip=frame_skip, reward=spec.env_reward(reward))
    if incremental:
        env = IncrementalActions(env)
    if spec != TaskSpec():
        env = TaskFeatures(env, spec, env.unwrapped.dt)
    if slim_info:
        env = SlimInfo(env)
    if seed is not None:
        env.action_space.seed(seed)
    if monitor:
        from stable_baselines3.common.monitor import Monitor

        env = Monitor(env, info_keywords=("end_reason",))
    if reward_scale != 1.0:
        env = gymnasium.wrappers.TransformReward(
            env, functools.partial(_scale, float(reward_scale))
        )
    return env


def _scale(k: float, r: float) -> float:
    return k * r


def env_factory(
    scenario: str = "rl-train",
    *,
    frame_skip: int = 4,
    reward: RewardConfig | None = None,
    seed: int | None = None,
    reward_scale: float = 1.0,
    slim_info: bool = True,
    task: TaskSpec | None = None,
) -> Callable[[], gymnasium.Env]:
    """A picklable zero-argument callable building :func:`make_env` (for ``SubprocVecEnv``);
    evaluation envs take ``slim_info=False`` (their callbacks read the state and commands)."""
    reward_dict = None if reward is None else asdict(reward)
    return functools.partial(
        make_env,
        scenario,
        frame_skip=frame_skip,
        reward=reward_dict,
        seed=seed,
        reward_scale=reward_scale,
        slim_info=slim_info,
        task=None if task is None else asdict(task),
    )


def hold_steps(train_dt_s: float, env_dt_s: float) -> tuple[int, str | None]:
    """How many env calls of ``env_dt_s`` (s) to hold an action trained at ``train_dt_s`` (s):
    ``(hold, problem)``, ``problem`` being ``None`` when ``train_dt_s / env_dt_s`` is a whole
    number >= 1 (the exact training behaviour), else a message (the nearest hold >= 1 is used
    and the policy flies off its training control rate)."""
    if not (math.isfinite(env_dt_s) and env_dt_s > 0):
        raise ValueError(f"dt_s must be finite and > 0 (s), got {env_dt_s!r}")
    ratio = train_dt_s / env_dt_s
    hold = max(1, round(ratio))
    if abs(ratio - hold) <= 1e-6 * max(ratio, 1.0):
        return hold, None
    return hold, (
        f"the policy was trained at a control step of {train_dt_s:g} s, which is not a whole "
        f"multiple of the env's {env_dt_s:g} s; holding each action for {hold} call(s) "
        f"({hold * env_dt_s:g} s) instead"
    )


class ActionHold:
    """Holds one action per batch row for ``hold`` consecutive calls.

    ``due(episode_start, n)`` says which of the ``n`` rows need a new action this call (a row
    is due on its first call, on an ``episode_start`` flag and every ``hold`` calls);
    ``store(rows, actions)`` keeps the new actions; ``current()`` returns the held ones and
    advances the counters. ``reset()`` forgets everything (the next call decides anew).
    """

    def __init__(self, hold: int):
        if isinstance(hold, bool) or not isinstance(hold, int | np.integer) or hold < 1:
            raise ValueError(f"hold must be an int >= 1, got {hold!r}")
        self.hold = int(hold)
        self.reset()

    def reset(self) -> None:
        """Forget the held actions and counters."""
        self._count: np.ndarray | None = None  # calls since each row's last decision
        self._action: np.ndarray | None = None

    def due(self, episode_start: Any, n: int) -> np.ndarray:
        """Boolean mask of the rows (of ``n``) that need a new action on this call."""
        if self._count is None or self._count.shape[0] != n:
            self._count = np.zeros(n, dtype=np.int64)
            self._action = None
            return np.ones(n, dtype=bool)
        mask = self._count >= self.hold
        if episode_start is not None:
            start = np.asarray(episode_start, dtype=bool).reshape(-1)
            if start.size == 1 and n > 1:
                start = np.repeat(start, n)
            if start.size == n:
                mask |= start
        if self._action is None:
            mask[:] = True
        return mask

    def store(self, mask: np.ndarray, actions: np.ndarray) -> None:
        """Keep ``actions`` (one per row of ``mask`` that is True) and restart their counters."""
        assert self._count is not None
        actions = np.asarray(actions, dtype=np.float32)
        if self._action is None:
            self._action = np.zeros((self._count.shape[0], actions.shape[-1]), dtype=np.float32)
        self._action[mask] = actions
        self._count[mask] = 0

    def current(self) -> np.ndarray:
        """The held actions (a copy), counting this call."""
        assert self._count is not None and self._action is not None
        self._count += 1
        return self._action.copy()
