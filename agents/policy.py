"""Common interface for controllers/agents evaluated on the nnfc-gym environments."""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np

__all__ = ["Policy"]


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
