"""Training envs on the batched twin (``nnfc_gym.twin.sb3.SB3TwinVecEnv``), posed as on JSBSim.

:func:`make_twin_venv` builds what :func:`agents.rl.wrappers.make_env` builds per env, for N
aircraft in one numpy batch: the incremental actions
(:func:`agents.rl.wrappers.incremental_to_env_action`, the same array function), the task's
observation additions and extra costs (:class:`agents.rl.wrappers.TaskState`, the same class),
the episode records of SB3's ``Monitor`` (``info["episode"]``, unscaled) and the reward
scale; plus the
task's domain randomization (:class:`TwinTask`), which only the twin can do per aircraft:
model draws (aero axis scales, control power, inertia scale, CG shift, actuator bandwidth)
through ``F18Twin.set_uncertainty``, set before each aircraft's trim (the vector env's
``before_trim`` hook), so every episode starts trimmed as drawn; a partial loss and a
stuck surface at drawn onsets through the twin's public failure API
(``F18Twin.set_effectiveness`` / ``set_stuck``); and sensor noise on the observation. All
draws come from one generator seeded with the run's seed, in a fixed order: a seed repeats
them. Needs the ``rl`` extra.
"""

from __future__ import annotations

import time
from dataclasses import InitVar, dataclass, field
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from agents.rl.wrappers import (
    INCREMENT_DEG,
    NOISE_SD,
    TaskSpec,
    TaskState,
    extended_space,
    incremental_to_env_action,
    training_reward,
)
from nnfc_gym.env import OBS_FIELDS
from nnfc_gym.metrics import RewardConfig
from nnfc_gym.twin.sb3 import SB3TwinVecEnv

__all__ = ["STUCK_SURFACES", "TwinTask", "make_twin_venv"]

STUCK_SURFACES: tuple[str, ...] = ("left_stabilator", "right_stabilator", "rudder")
"""Surfaces a domain-randomized episode may have stuck or partly lost (as the shipped failure
scenarios)."""
_NOISE_IDX = np.array([OBS_FIELDS.index(k) for k in NOISE_SD])
_NOISE_SD = np.array(list(NOISE_SD.values()))
# measured signal -> its error field (command - measured), which sees the noise negated
_ERR_OF = {
    OBS_FIELDS.index("p_deg_s"): OBS_FIELDS.index("p_err_deg_s"),
    OBS_FIELDS.index("nz_g"): OBS_FIELDS.index("nz_err_g"),
    OBS_FIELDS.index("beta_deg"): OBS_FIELDS.index("beta_err_deg"),
}


MODEL_DRAWS = 3
"""Draws of an aircraft's model at a (re)set whose trims fail before it keeps its previous
model (each failed trim also draws the episode anew)."""
_MODEL_KNOBS = ("aero_scale", "control_power", "inertia_scale", "cg_shift_in",
                "actuator_bandwidth")  # fmt: skip


@dataclass
class _Drawn:
    """One drawn failure per aircraft: ``kind`` (``effectiveness`` or ``stuck``), its onset
    (s of the episode, inf: none pending), surface (index in :data:`STUCK_SURFACES`) and
    effectiveness value."""

    kind: str
    n: InitVar[int]
    onset_s: np.ndarray = field(init=False)
    surface: np.ndarray = field(init=False)
    value: np.ndarray = field(init=False)

    def __post_init__(self, n: int) -> None:
        self.onset_s = np.full(n, np.inf)
        self.surface = np.zeros(n, dtype=np.int64)
        self.value = np.ones(n)


class TwinTask(VecEnv):
    """:class:`SB3TwinVecEnv` with agent actions (incremental), a :class:`TaskSpec`'s
    observation additions and costs, its domain randomization (per aircraft episode), the
    episode records (``info["episode"]``: return before ``reward_scale``, length, time) and
    rewards times ``reward_scale``. One ``VecEnv``, not a wrapper chain, so that SB3's
    evaluation syncs its ``VecNormalize`` with the JSBSim eval env's (one wrapper each).

    ``control_dt_s``: the decision interval (s); ``duration_s``: the episode length (s, the
    stuck-surface onset is uniform over it); ``seed``: the randomization's generator."""

    def __init__(
        self,
        venv: SB3TwinVecEnv,
        spec: TaskSpec,
        control_dt_s: float,
        duration_s: float,
        seed: int = 0,
        increment_deg: tuple[float, float, float] = INCREMENT_DEG,
        reward_scale: float = 1.0,
    ):
        k = len(spec.extra_fields)
        space = extended_space(venv.observation_space, k)
        super().__init__(venv.num_envs, space, venv.action_space)
        self.venv, self.reward_scale = venv, float(reward_scale)
        self._return = np.zeros(venv.num_envs)
        self._length = np.zeros(venv.num_envs, dtype=np.int64)
        self._t0 = time.time()
        self.task, self.increment_deg = spec, increment_deg
        self.control_dt_s, self.duration_s = float(control_dt_s), float(duration_s)
        self.state = TaskState(spec, self.num_envs, control_dt_s)
        self.rng = np.random.default_rng(seed)
        self.twin = venv.get_attr("twin")[0]
        self._all = np.arange(self.num_envs)
        self._base = np.zeros((self.num_envs, len(OBS_FIELDS)), dtype=np.float32)
        self._actions = np.zeros((self.num_envs, 3))
        self._t = np.zeros(self.num_envs)
        self._failures = (_Drawn("effectiveness", self.num_envs), _Drawn("stuck", self.num_envs))
        self._kept = self.model_draws()
        if spec.randomizes_model:  # each (re)set aircraft's model drawn before its trim
            venv.venv.before_trim = self.before_trim

    # ------------------------------------------------------------------ randomization
    def draw_model(self, idx: np.ndarray) -> None:
        """Draw the model of aircraft ``idx`` (:class:`TaskSpec`'s ranges, uniform) and set
        it (``F18Twin.set_uncertainty``); acts from the aircraft's next trim or step."""
        s, n, r = self.task, len(idx), self.rng
        if n == 0 or not s.randomizes_model:
            return
        power, bandwidth = np.ones((4, n)), np.ones((4, n))  # the aileron stays nominal
        aero = r.uniform(*s.aero_scale_range, (6, n))
        power[:3] = r.uniform(*s.effectiveness_range, (3, n))
        inertia = r.uniform(*s.inertia_scale_range, n)
        cg = r.uniform(*s.cg_shift_in_range, n)
        bandwidth[:3] = r.uniform(*s.actuator_bandwidth_range, (3, n))
        self.twin.set_uncertainty(idx, aero_scale=aero, control_power=power,
                                  inertia_scale=inertia, cg_shift_in=cg,
                                  actuator_bandwidth=bandwidth)  # fmt: skip

    def model_draws(self, idx=slice(None)) -> dict[str, np.ndarray]:
        """The model knobs aircraft ``idx`` fly (copies, ``F18Twin.set_uncertainty``'s
        names and shapes)."""
        return {k: getattr(self.twin, k)[..., idx].copy() for k in _MODEL_KNOBS}

    def before_trim(self, idx: np.ndarray, attempt: int) -> None:
        """The vector env's hook (``F18TwinVectorEnv.before_trim``) at every reset and
        autoreset: aircraft ``idx`` get a new model (:meth:`draw_model`) that their trim
        then starts from; after :data:`MODEL_DRAWS` attempts without a trim, the model they
        had before."""
        if attempt == 0:
            self._kept = self.model_draws()
        if attempt < MODEL_DRAWS:
            self.draw_model(idx)
        else:
            self.twin.set_uncertainty(idx, **{k: v[..., idx] for k, v in self._kept.items()})

    def _draw_failures(self, idx: np.ndarray) -> None:
        """New episodes on aircraft ``idx``: a partial-loss and a stuck-surface onset."""
        s, n = self.task, len(idx)
        self._t[idx] = 0.0
        for f in self._failures:
            f.onset_s[idx] = np.inf
        if n == 0:
            return
        for f, prob in zip(self._failures, (s.loss_probability, s.stuck_probability),
                           strict=True):  # fmt: skip
            if prob <= 0:
                continue
            hit = self.rng.random(n) < prob
            f.onset_s[idx[hit]] = self.rng.uniform(0.0, self.duration_s, int(hit.sum()))
            f.surface[idx] = self.rng.integers(0, len(STUCK_SURFACES), n)
            f.value[idx] = self.rng.uniform(*s.loss_effectiveness_range, n)

    def _apply_failures(self) -> None:
        for f in self._failures:
            due = np.flatnonzero(self._t >= f.onset_s)
            for k, surface in enumerate(STUCK_SURFACES):
                rows = due[f.surface[due] == k]
                if not len(rows):
                    continue
                if f.kind == "stuck":
                    self.twin.set_stuck(rows, surface)
                else:
                    self.twin.set_effectiveness(rows, surface, f.value[rows])
            f.onset_s[due] = np.inf

    @property
    def stuck_onset_s(self) -> np.ndarray:
        """Per aircraft the episode time (s) its drawn surface sticks (inf: none pending)."""
        return self._failures[1].onset_s

    @property
    def loss_onset_s(self) -> np.ndarray:
        """Per aircraft the episode time (s) its drawn surface loses effectiveness (inf:
        none pending)."""
        return self._failures[0].onset_s

    def _noisy(self, obs: np.ndarray) -> np.ndarray:
        if self.task.noise_scale <= 0:
            return obs
        w = self.rng.standard_normal((obs.shape[0], len(_NOISE_IDX))) * (
            _NOISE_SD * self.task.noise_scale
        )
        out = obs.copy()
        out[:, _NOISE_IDX] += w
        for j, col in enumerate(_NOISE_IDX):
            if col in _ERR_OF:
                out[:, _ERR_OF[col]] -= w[:, j]
        return out

    # ------------------------------------------------------------------------- VecEnv
    def reset(self) -> np.ndarray:
        obs = self.venv.reset()  # models drawn before the trims (before_trim)
        self._return[:], self._length[:] = 0.0, 0
        self._draw_failures(self._all)
        self._base = self._noisy(obs)
        self.state.reset_rows(self._all, self._base)
        return self.state.features_rows(self._all, self._base)

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0)
        env_action = incremental_to_env_action(self._actions, self._base, self.increment_deg)
        self.venv.step_async(env_action)

    def step_wait(self):
        obs, reward, dones, infos = self.venv.step_wait()
        ended = np.flatnonzero(dones)
        seen = obs.copy()
        for i in ended:  # the last observation of an ended episode, for the costs
            seen[i] = infos[i]["terminal_observation"]
        seen = self._noisy(seen)
        cost = self.state.advance_rows(self._all, seen, self._actions)
        if len(ended):
            last = self.state.features_rows(ended, seen[ended])
            for j, i in enumerate(ended):
                infos[i]["terminal_observation"] = last[j]
            fresh = self._noisy(obs[ended])
            seen[ended] = fresh
            self.state.reset_rows(ended, fresh)
            self._draw_failures(ended)
        self._t += self.control_dt_s
        self._t[ended] = 0.0
        self._apply_failures()
        self._base = seen
        out = self.state.features_rows(self._all, seen)
        reward = reward - cost
        self._record_episodes(reward, ended, infos)
        return out, (reward * self.reward_scale).astype(np.float32), dones, infos

    def _record_episodes(self, reward: np.ndarray, ended: np.ndarray, infos: list) -> None:
        """``info["episode"]`` on the ended rows, as SB3's ``Monitor`` writes it."""
        self._return += reward
        self._length += 1
        t = round(time.time() - self._t0, 6)
        for i in ended:
            infos[i]["episode"] = {"r": float(self._return[i]), "l": int(self._length[i]), "t": t}
        self._return[ended] = 0.0
        self._length[ended] = 0

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        return self.venv.get_attr(attr_name, indices)

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        self.venv.set_attr(attr_name, value, indices)

    def env_method(self, method_name: str, *args, indices=None, **kwargs) -> list[Any]:
        return self.venv.env_method(method_name, *args, indices=indices, **kwargs)

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return self.venv.env_is_wrapped(wrapper_class, indices)

    def seed(self, seed: int | None = None):
        self.venv.seed(seed)
        return [seed] * self.num_envs


def make_twin_venv(
    n_envs: int,
    scenario: str = "rl-train",
    *,
    frame_skip: int = 4,
    reward: RewardConfig | None = None,
    task: TaskSpec | None = None,
    reward_scale: float = 1.0,
    seed: int = 0,
) -> TwinTask:
    """``n_envs`` twin aircraft on ``scenario`` at ``frame_skip`` plant steps per decision,
    posed as :func:`agents.rl.wrappers.make_env` poses one JSBSim env (``reward``: default
    :func:`agents.rl.wrappers.training_reward`; ``task``: default today's task), in a
    with episode records; seeded with ``seed`` (aircraft episodes and the randomization)."""
    spec = task or TaskSpec()
    reward = spec.env_reward(reward or training_reward())
    base = SB3TwinVecEnv(int(n_envs), scenario=scenario, frame_skip=frame_skip, reward=reward)
    base.seed(seed)
    inner = base.venv  # the Gymnasium vector env (its dt and scenario)
    return TwinTask(base, spec, inner.dt, inner.scenario.duration_s, seed=seed,
                    reward_scale=reward_scale)  # fmt: skip
