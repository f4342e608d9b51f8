"""Common interface for controllers/agents evaluated on the nnfc-gym environments."""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np

__all__ = ["Policy", "StatefulPolicy"]


@runtime_checkable
class Policy(Protocol):
    """A controller usable wherever a Stable-Baselines3 model is.

    ``predict`` mirrors Stable-Baselines3's ``BaseAlgorithm.predict``: it maps an observation
    to ``(action, state)``, where ``state`` is an optional recurrent/internal state that is
    passed back on the next call and ``episode_start`` flags the first step of an episode.
    Classical controllers (e.g. the NN-adaptive feedback-linearization controller) may keep
    their state internally and return ``None``; ``reset()`` clears it between episodes.
    """

    name: str

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        """Action for ``observation`` and the next ``state`` (SB3 signature)."""
        ...

    def reset(self) -> None:
        """Clear all internal state (start of an episode)."""
        ...


class StatefulPolicy:
    """Base of the project's stateful controllers: SB3-style ``predict`` for one observation
    of the env (``nnfc_gym.env.OBS_FIELDS``; a batch of one is accepted too), which checks the
    observation, resets on ``episode_start`` and calls ``self._step(obs) -> action``; ``state``
    is passed through unchanged. Subclasses implement ``_step`` and ``reset``."""

    name: str = ""

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        """Action in [-1, 1]^3 for one observation (SB3 signature)."""
        from nnfc_gym.env import OBS_FIELDS

        obs = np.asarray(observation, dtype=float)
        batched = obs.ndim == 2
        if batched:
            if obs.shape[0] != 1:
                raise ValueError("this policy is stateful: give one observation at a time")
            obs = obs[0]
        if obs.shape != (len(OBS_FIELDS),):
            raise ValueError(f"observation must have shape ({len(OBS_FIELDS)},), got {obs.shape}")
        if episode_start is not None and bool(np.asarray(episode_start).ravel()[0]):
            self.reset()
        if not np.all(np.isfinite(obs)):
            bad = [OBS_FIELDS[i] for i in np.flatnonzero(~np.isfinite(obs))]
            raise ValueError(f"non-finite observation entries: {bad}")
        action = self._step(obs)
        return (action[None, :] if batched else action), state

    def reset(self) -> None:  # pragma: no cover - overridden
        raise NotImplementedError

    def _step(self, obs: np.ndarray) -> np.ndarray:  # pragma: no cover - overridden
        raise NotImplementedError
