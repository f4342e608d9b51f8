"""Learned baselines: PPO and SAC (Stable-Baselines3) trained on the ``rl-train`` scenario.

- :mod:`agents.rl.train`: ``nnfc-train`` (``python -m agents.rl.train``), the training run;
- :mod:`agents.rl.policies`: :func:`make_ppo` / :func:`make_sac` load the shipped agents
  (``agents/data/ppo.zip`` + ``ppo.json``, ``sac.zip`` + ``sac.json``) as
  :class:`agents.policy.Policy` objects (:class:`RLPolicy`);
- :mod:`agents.rl.wrappers`: env construction, the training reward and the frame-skip hold.

Needs the ``rl`` extra (``torch``, ``stable-baselines3``); importing this package does not.
"""

from __future__ import annotations

from typing import Any

__all__ = ["RLPolicy", "make_ppo", "make_sac"]


def make_ppo(path: Any = None, **options: Any) -> Any:
    """The shipped PPO baseline (see :func:`agents.rl.policies.make_ppo`)."""
    from agents.rl.policies import make_ppo as _make

    return _make(path, **options)


def make_sac(path: Any = None, **options: Any) -> Any:
    """The shipped SAC baseline (see :func:`agents.rl.policies.make_sac`)."""
    from agents.rl.policies import make_sac as _make

    return _make(path, **options)


def __getattr__(name: str) -> Any:
    if name == "RLPolicy":
        from agents.rl.policies import RLPolicy

        return RLPolicy
    raise AttributeError(f"module 'agents.rl' has no attribute {name!r}")
