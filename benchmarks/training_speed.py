"""PPO training steps/s on the F/A-18 env over the same on a trivial env, in the same run.

Both runs use the shipped PPO settings (``agents.rl.train.DEFAULT_HYPERPARAMETERS["ppo"]``: the
network, ``n_steps``, ``batch_size``, ``n_epochs``), the same ``--n-envs`` ``SubprocVecEnv``
workers inside ``VecNormalize`` and the same number of env steps (default 20,480 = 5 updates of
2 x 2048). The F/A-18 env is ``rl-train`` at ``--frame-skip`` (default 4, as trained); the
trivial env has the same observation and action spaces and episode length and returns zeros.
So the ratio is the share of the training time that is not spent simulating the aircraft:
the target is >= 0.8. Creating the envs and the model is not timed; the runs alternate (trivial,
F-18, trivial, F-18, ...) and each keeps its best of ``--repeats``.

    python benchmarks/training_speed.py [--steps 20480] [--n-envs 2] [--repeats 1]
"""

from __future__ import annotations

import argparse
import copy
import functools
import time
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces


class ZeroEnv(gymnasium.Env):
    """The F18Env's observation and action spaces and episode length; all zeros, no physics."""

    def __init__(self, episode_steps: int):
        from nnfc_gym.env import OBS_HIGH, OBS_LOW

        self.observation_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        self.episode_steps = int(episode_steps)
        self._obs = np.zeros(OBS_LOW.shape, dtype=np.float32)
        self._t = 0

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self._t = 0
        return self._obs.copy(), {}

    def step(self, action):
        self._t += 1
        return self._obs.copy(), 0.0, False, self._t >= self.episode_steps, {}


def _f18(frame_skip: int) -> gymnasium.Env:
    from agents.rl.wrappers import make_env

    return make_env("rl-train", frame_skip=frame_skip, monitor=True)


def _zero(episode_steps: int) -> gymnasium.Env:
    from stable_baselines3.common.monitor import Monitor

    return Monitor(ZeroEnv(episode_steps))


def time_ppo(make: Any, n_envs: int, steps: int, seed: int = 0) -> float:
    """Steps/s of ``PPO.learn(steps)`` on ``n_envs`` ``SubprocVecEnv`` copies of ``make()``."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import SubprocVecEnv, VecNormalize

    from agents.rl.train import DEFAULT_HYPERPARAMETERS, _policy_kwargs

    torch.set_num_threads(1)
    hp = copy.deepcopy(DEFAULT_HYPERPARAMETERS["ppo"])
    venv = VecNormalize(SubprocVecEnv([make] * n_envs), gamma=hp["gamma"])
    venv.seed(seed)
    model = PPO(
        "MlpPolicy",
        venv,
        seed=seed,
        device="cpu",
        verbose=0,
        **{**hp, "policy_kwargs": _policy_kwargs(hp["policy_kwargs"])},
    )
    try:
        t = time.perf_counter()
        model.learn(total_timesteps=steps)
        return model.num_timesteps / (time.perf_counter() - t)
    finally:
        venv.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20_480, help="env steps per timed run")
    ap.add_argument("--n-envs", type=int, default=2)
    ap.add_argument("--frame-skip", type=int, default=4)
    ap.add_argument("--repeats", type=int, default=1)
    a = ap.parse_args()

    from nnfc_gym.env import F18Env

    episode = F18Env("rl-train", frame_skip=a.frame_skip).max_episode_steps
    best = {"zero": 0.0, "f18": 0.0}
    for _ in range(a.repeats):
        best["zero"] = max(
            best["zero"], time_ppo(functools.partial(_zero, episode), a.n_envs, a.steps)
        )
        best["f18"] = max(
            best["f18"], time_ppo(functools.partial(_f18, a.frame_skip), a.n_envs, a.steps)
        )
    z, f = best["zero"], best["f18"]
    print(
        f"PPO ({a.n_envs} SubprocVecEnv, {a.steps} env steps, frame_skip {a.frame_skip}, "
        f"episode {episode} steps; best of {a.repeats})"
    )
    print(f"trivial env:  {z:8.0f} steps/s")
    print(f"F/A-18 env:   {f:8.0f} steps/s  ({f * a.frame_skip:.0f} plant steps/s)")
    print(f"ratio F/A-18 / trivial: {f / z:.3f}  (target >= 0.8)")


if __name__ == "__main__":
    main()
