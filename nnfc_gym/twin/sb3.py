"""A Stable-Baselines3 ``VecEnv`` over the twin's vector env (needs the ``rl`` extra).

    from nnfc_gym.twin.sb3 import SB3TwinVecEnv
    from stable_baselines3 import PPO
    venv = SB3TwinVecEnv(1024, scenario="rl-train")
    PPO("MlpPolicy", venv).learn(100_000)

SB3's contract: ``step_wait`` returns ``(obs, rewards, dones, infos)`` with the ended
aircraft already reset (Gymnasium's SAME_STEP autoreset underneath), ``infos[i]`` holding
``terminal_observation``, ``TimeLimit.truncated`` and ``end_reason`` for aircraft ``i``.
``seed(s)`` seeds the next reset with ``s`` (aircraft ``i`` from ``SeedSequence(s)``'s
``i``-th child, as :class:`F18TwinVectorEnv`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from nnfc_gym.twin.vector_env import F18TwinVectorEnv


class SB3TwinVecEnv(VecEnv):
    """:class:`F18TwinVectorEnv` (SAME_STEP autoreset) as an SB3 ``VecEnv``; keyword
    arguments go to it (``scenario``, ``frame_skip``, ``reward``, ``before_trim``)."""

    def __init__(self, num_envs: int, **kwargs: Any):
        self.venv = F18TwinVectorEnv(num_envs, autoreset_mode="SameStep", **kwargs)
        super().__init__(num_envs, self.venv.single_observation_space,
                         self.venv.single_action_space)  # fmt: skip
        self._actions: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        seed = self._seeds[0]
        obs, _ = self.venv.reset(seed=seed)
        self._reset_seeds()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self):
        obs, reward, terminated, truncated, info = self.venv.step(self._actions)
        dones = terminated | truncated
        final = info.get("final_obs")
        reasons = info["end_reason"] if final is None else info["final_info"]["end_reason"]
        infos = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(dones):
            cut = bool(truncated[i] and not terminated[i])
            infos[i] = {"terminal_observation": final[i], "end_reason": reasons[i],
                        "TimeLimit.truncated": cut}  # fmt: skip
        return obs, reward.astype(np.float32), dones, infos

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        return [getattr(self.venv, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name: str, *args, indices=None, **kwargs) -> list[Any]:
        fn = getattr(self.venv, method_name)
        return [fn(*args, **kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]
