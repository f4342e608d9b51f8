"""Common interface for controllers/agents evaluated on the nnfc-gym environments."""

from __future__ import annotations

import math
import warnings
from typing import Any, Protocol, runtime_checkable

import numpy as np

from nnfc_gym.env import OBS_FIELDS

__all__ = ["Policy", "StatefulPolicy", "checked_control_step_s", "env_control_step_s"]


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


def env_control_step_s(env: Any) -> float:
    """The control step (s) of ``env``: a Gymnasium env (``env.unwrapped.dt``, the scenario's
    ``dt_s`` x ``frame_skip``) or a vectorized one (SB3 ``VecEnv.get_attr("dt")`` or Gymnasium's
    ``VectorEnv``), whose members must agree."""
    if hasattr(env, "get_attr"):  # SB3 VecEnv
        dts = [float(d) for d in env.get_attr("dt")]
    elif hasattr(env, "envs"):  # Gymnasium SyncVectorEnv
        dts = [float(e.unwrapped.dt) for e in env.envs]
    else:
        dts = [float(getattr(env, "unwrapped", env).dt)]
    if max(dts) - min(dts) > 1e-12 * max(dts):
        raise ValueError(f"the envs step at different control steps {sorted(set(dts))} s")
    return dts[0]


def checked_control_step_s(name: str, env: Any, dt_s: float, dt_source: str | None) -> float:
    """The control step (s) of ``env`` (:func:`env_control_step_s`) for binding a policy
    ``name`` whose step is ``dt_s`` (s): ``ValueError`` if it is not positive, or if ``dt_s``
    was given at ``agents.make`` (``dt_source == "make"``) and differs from it."""
    dt = env_control_step_s(env)
    if not (math.isfinite(dt) and dt > 0.0):
        raise ValueError(f"{name}: the env's control step {dt!r} s is not positive")
    if dt_source == "make" and abs(dt - dt_s) > 1e-12 * dt:
        raise ValueError(
            f"{name}: made with dt_s={dt_s:g} s but the env steps at {dt:g} s "
            "(scenario dt_s x frame_skip); make it without dt_s and bind it, or give the "
            "env's step"
        )
    return dt


class StatefulPolicy:
    """Base of the project's stateful controllers: SB3-style ``predict``, which checks the
    observation (``nnfc_gym.env.OBS_FIELDS``), resets on ``episode_start`` and calls
    ``self._step(obs) -> action``; ``state`` is passed through unchanged.

    Batches: one observation ``(22,)`` or a batch of one ``(1, 22)`` steps this policy; a batch
    of ``n > 1`` rows (an SB3 ``VecEnv``) steps ``n`` independent copies
    (:attr:`batch_members`, built fresh on the first such call), copy ``i`` stepped through its
    own :meth:`predict` on row ``i`` (resetting on its own ``episode_start[i]``).

    Control step: the controller integrates at ``dt_s`` (s), which must be the env's
    (scenario ``dt_s`` x ``frame_skip``). :meth:`bind` takes it from the env; ``dt_s`` given at
    ``agents.make`` is checked against it (a mismatch raises). A policy neither bound nor given
    ``dt_s`` warns once, at its first step, that it assumes the paper's 0.0058 s.

    Subclasses implement ``_step``, ``reset``, ``dt_s``, ``_set_dt`` and ``_fresh_copy``."""

    name: str = ""
    dt_source: str | None = None
    """Where ``dt_s`` came from: ``"make"`` (given explicitly), ``"env"`` (:meth:`bind`) or
    None (the default, unchecked)."""
    batch_members: list[StatefulPolicy] = []  # noqa: RUF012 (replaced per instance)
    """The per-env copies stepping the rows of the last batch of more than one observation."""

    @property
    def dt_s(self) -> float:  # pragma: no cover - overridden
        """The control step (s)."""
        raise NotImplementedError

    def bind(self, env: Any) -> StatefulPolicy:
        """Fly ``env`` (a Gymnasium env, a wrapper of one or a vectorized env): take its control
        step, or check it against a ``dt_s`` given at ``make`` (``ValueError`` if they differ),
        and reset. Returns the policy."""
        dt = checked_control_step_s(self.name, env, self.dt_s, self.dt_source)
        if dt != self.dt_s:
            self._set_dt(dt)
        self.dt_source = self.dt_source or "env"
        for member in self.batch_members:
            member.bind(env)
        self.reset()
        return self

    def _check_dt(self) -> None:
        if self.dt_source is None:
            warnings.warn(
                f"{self.name}: not bound to an env; integrating at the default {self.dt_s:g} s. "
                "If the env steps otherwise (frame_skip > 1), call policy.bind(env) or give "
                "dt_s=env.unwrapped.dt to agents.make",
                RuntimeWarning,
                stacklevel=3,
            )
            self.dt_source = "default"

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        """Action in [-1, 1]^3 for one observation ``(22,)`` or a batch ``(n, 22)`` (SB3
        signature; ``episode_start`` one flag per row)."""
        self._check_dt()
        obs = np.asarray(observation, dtype=float)
        if obs.ndim == 2 and obs.shape[0] > 1:
            return self._predict_batch(obs, episode_start), state
        batched = obs.ndim == 2
        if batched:
            obs = obs[0]
        _check_observation(obs)
        if episode_start is not None and bool(np.asarray(episode_start).ravel()[0]):
            self.reset()
        action = self._step(obs)
        return (action[None, :] if batched else action), state

    def _predict_batch(self, obs: np.ndarray, episode_start: Any) -> np.ndarray:
        n = obs.shape[0]
        if len(self.batch_members) != n:
            self.batch_members = [self._fresh_copy() for _ in range(n)]
            for member in self.batch_members:
                member.dt_source = self.dt_source
        starts = (
            np.zeros(n, dtype=bool)
            if episode_start is None
            else np.broadcast_to(np.asarray(episode_start, dtype=bool).ravel(), (n,))
        )
        out = np.empty((n, 3), dtype=np.float32)
        for i, (member, row) in enumerate(zip(self.batch_members, obs, strict=True)):
            out[i] = member.predict(row, None, starts[i : i + 1] if starts[i] else None)[0]
        return out

    def reset(self) -> None:  # pragma: no cover - overridden
        raise NotImplementedError

    def _step(self, obs: np.ndarray) -> np.ndarray:  # pragma: no cover - overridden
        raise NotImplementedError

    def _set_dt(self, dt_s: float) -> None:  # pragma: no cover - overridden
        raise NotImplementedError

    def _fresh_copy(self) -> StatefulPolicy:  # pragma: no cover - overridden
        """A new policy like this one (same configuration, shared read-only tables), reset."""
        raise NotImplementedError


def _check_observation(obs: np.ndarray) -> None:
    if obs.shape != (len(OBS_FIELDS),):
        raise ValueError(f"observation must have shape ({len(OBS_FIELDS)},), got {obs.shape}")
    if not np.all(np.isfinite(obs)):
        bad = [OBS_FIELDS[i] for i in np.flatnonzero(~np.isfinite(obs))]
        raise ValueError(f"non-finite observation entries: {bad}")
