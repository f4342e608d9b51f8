"""``nnfc-train``: train the PPO / SAC baselines on the ``rl-train`` scenario.

    nnfc-train --algo ppo --timesteps 1000000 --seed 0 --out runs/ppo [--n-envs 2]
               [--vec-env subproc|dummy] [--no-pin-cpus] [--frame-skip 4]
               [--eval-freq 50000] [--set KEY=VALUE ...]
    python -m agents.rl.train --algo sac --timesteps 200000 --out runs/sac

Training: ``rl-train`` (random initial condition, random p / nz command segments, no failures)
with ``frame_skip`` plant steps per decision (default 4: 0.0232 s, 43 Hz), in ``SubprocVecEnv``
(PPO, ``--n-envs`` processes, each pinned to a CPU beside the learner's:
:mod:`agents.rl.cpus`, ``--no-pin-cpus`` to leave placement to the kernel) or ``DummyVecEnv``
(SAC, one env; or PPO with ``--vec-env dummy``), inside ``VecNormalize`` (running
observation normalisation; PPO's reward scaled by the running return std, SAC's by a fixed
0.1).
The agent's action is an increment on the surfaces' current positions (symmetric and
differential stabilator, rudder: :class:`agents.rl.wrappers.IncrementalActions`), so a zero
action holds the surfaces and the policy acts through the surface rates (integral action).

Reward shaping (part of the agent, recorded in ``training.json``): the env's tracking cost
(``nnfc_gym.metrics.RewardConfig`` defaults) with ``termination_penalty`` (default 10,000 reward
units, ``--termination-penalty``) on a step that leaves the envelope, hits the ground or
diverges, so ending an episode early never pays.

Evaluation every ``--eval-freq`` env steps (SB3 ``EvalCallback``, deterministic actions): on
``--eval-episodes`` held-out ``rl-train`` episodes (an env seeded ``seed + 10000``, reseeded
before each evaluation so every evaluation flies the same episodes) and on ``high-g-turn``;
each records mean return, departures (terminations) and RMS p / nz errors. The best held-out
model (with its normalisation) is kept in ``OUT/best/``. At the end the final agent flies,
through :class:`agents.rl.policies.RLPolicy` at frame_skip 1 (how the bench runs it),
``high-g-turn`` and the held-out episodes.

Output folder: ``model.zip`` (SB3), ``vecnormalize.pkl`` (SB3 ``VecNormalize``, for resuming),
``training.json`` (hyperparameters, reward, normalisation statistics, versions, seed,
timesteps, wall time, steps/s, evaluations; what :func:`agents.rl.policies.make_ppo` reads),
``best/``, ``checkpoints/``, ``tb/`` (TensorBoard, when installed), ``eval_*/evaluations.npz``.
Every file this module writes is written whole (temporary file, then ``os.replace``).
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import importlib.util
import json
import math
import os
import platform
import sys
import tempfile
import time
from collections import Counter, deque
from collections.abc import Callable, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from agents.rl.cpus import learner_pinned, pinned_factories, training_layout

__all__ = ["DEFAULT_HYPERPARAMETERS", "REQUIRED_KEYS", "fly", "main", "train"]

DEFAULT_HYPERPARAMETERS: dict[str, dict[str, Any]] = {
    "ppo": {
        "learning_rate": 3e-4,
        "n_steps": 2048,  # per env: 2048 * n_envs samples per update
        "batch_size": 256,
        "n_epochs": 10,
        "gamma": 0.99,  # ~100 decisions (2.3 s at 43 Hz) horizon
        "gae_lambda": 0.95,
        "clip_range": 0.2,
        "ent_coef": 0.0,
        "vf_coef": 0.5,
        "max_grad_norm": 0.5,
        "policy_kwargs": {
            "net_arch": {"pi": [128, 128], "vf": [128, 128]},
            "activation_fn": "tanh",
            "log_std_init": -1.0,  # initial exploration std 0.37 of half travel
        },
    },
    "sac": {
        "learning_rate": 3e-4,
        "buffer_size": 300_000,
        "learning_starts": 5000,
        "batch_size": 256,
        "tau": 0.005,
        "gamma": 0.99,
        "train_freq": 2,  # one gradient step per 2 env steps (CPU budget)
        "gradient_steps": 1,
        "ent_coef": "auto",
        "policy_kwargs": {"net_arch": [128, 128], "activation_fn": "relu"},
    },
}
"""SB3 keyword arguments per algorithm (``--set KEY=VALUE`` overrides; JSON values)."""

DEFAULT_NORM_REWARD = {"ppo": True, "sac": False}
"""Whether ``VecNormalize`` also scales rewards (by a running return std), per algorithm."""

DEFAULT_REWARD_SCALE = {"ppo": 1.0, "sac": 0.1}
"""Fixed training-reward multiplier per algorithm (SAC: a fixed scale instead of the running
one, whose drift its replay buffer would see; the two did equally within 2e5 steps)."""

EVAL_SEED_OFFSET = 10_000
"""Held-out evaluation episodes are drawn by an env seeded ``seed + EVAL_SEED_OFFSET``."""

REQUIRED_KEYS: tuple[str, ...] = (
    "algo",
    "nnfc_gym_version",
    "versions",
    "seed",
    "timesteps",
    "n_envs",
    "frame_skip",
    "plant_dt_s",
    "control_dt_s",
    "scenario",
    "eval_scenario",
    "hyperparameters",
    "norm_reward",
    "reward",
    "normalization",
    "wall_time_s",
    "steps_per_s",
    "evaluations",
    "final_evaluation",
)
"""Keys every ``training.json`` has."""


# --------------------------------------------------------------------------------------- files
_UMASK = os.umask(0)
os.umask(_UMASK)


def write_atomic(path: str | os.PathLike[str], write: Callable[[str], None]) -> None:
    """Call ``write(tmp)`` on a temporary path beside ``path``, then rename it onto ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes it 0600; give it a normal file's mode
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_json(path: str | os.PathLike[str], data: Any) -> None:
    """Write ``data`` as indented JSON, whole."""

    def w(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(data, f, indent=2, allow_nan=False, default=_jsonable)
            f.write("\n")

    write_atomic(path, w)


def _jsonable(x: Any) -> Any:
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def save_model(model: Any, path: str | os.PathLike[str]) -> None:
    """``model.save`` to ``path`` (a ``.zip``), whole."""
    write_atomic(path, model.save)


def save_vecnormalize(venv: Any, path: str | os.PathLike[str]) -> None:
    """``VecNormalize.save`` to ``path``, whole."""
    write_atomic(path, venv.save)


def normalization_record(venv: Any) -> dict[str, Any]:
    """``VecNormalize``'s statistics as JSON: observation mean and variance per entry
    (physical units, squared), clip, epsilon; the reward's return variance if it scales."""
    rms = venv.obs_rms
    from nnfc_gym.env import OBS_FIELDS

    out: dict[str, Any] = {
        "fields": list(OBS_FIELDS),
        "obs_mean": [float(v) for v in rms.mean],
        "obs_var": [float(v) for v in rms.var],
        "obs_count": float(rms.count),
        "clip_obs": float(venv.clip_obs),
        "epsilon": float(venv.epsilon),
        "norm_reward": bool(venv.norm_reward),
    }
    if venv.norm_reward:
        out["ret_var"] = float(venv.ret_rms.var)
        out["clip_reward"] = float(venv.clip_reward)
    return out


def versions() -> dict[str, str]:
    """Versions of the packages training depends on."""
    import gymnasium
    import jsbsim
    import stable_baselines3
    import torch

    import nnfc_gym

    return {
        "nnfc_gym": nnfc_gym.__version__,
        "stable_baselines3": stable_baselines3.__version__,
        "torch": torch.__version__,
        "gymnasium": gymnasium.__version__,
        "numpy": np.__version__,
        "jsbsim": getattr(jsbsim, "__version__", "unknown"),
        "python": platform.python_version(),
    }


# ------------------------------------------------------------------------------------ flying
def fly(
    policy: Any,
    scenario: str = "high-g-turn",
    *,
    seed: int = 0,
    frame_skip: int = 1,
    max_steps: int | None = None,
) -> dict[str, Any]:
    """Fly ``policy`` (an :class:`agents.policy.Policy`) on ``scenario`` from ``reset(seed)``
    to the end (or ``max_steps`` env steps) with the env's default reward; returns
    ``end_reason``, ``duration_s``, ``steps``, ``return`` (sum of env rewards), RMS errors over
    the plant steps (``rms_p_error_deg_s``, ``rms_nz_error_g``, ``rms_beta_deg``), ``max_abs_
    beta_deg``, ``final_mach``, and whether every action was finite and inside the box."""
    from nnfc_gym.env import F18Env
    from nnfc_gym.metrics import rms

    env = F18Env(scenario, frame_skip=frame_skip)
    obs, _ = env.reset(seed=seed)
    policy.reset()
    total, steps, in_box, end = 0.0, 0, True, None
    try:
        while max_steps is None or steps < max_steps:
            action, _ = policy.predict(obs)
            a = np.asarray(action)
            in_box &= bool(a.shape == (3,) and np.all(np.isfinite(a)) and np.all(np.abs(a) <= 1))
            obs, r, terminated, truncated, info = env.step(action)
            total += float(r)
            steps += 1
            if terminated or truncated:
                end = info["end_reason"]
                break
        h = env.history()
    finally:
        env.close()
    ok = np.all(np.isfinite(h["time_s"])) and np.all(np.isfinite(h["p_deg_s"]))
    sl = slice(1, None) if ok else slice(1, -1)
    p_err = (h["p_cmd_deg_s"] - h["p_deg_s"])[sl]
    nz_err = (h["nz_cmd_g"] - h["nz_g"])[sl]
    beta = h["beta_deg"][sl]
    return {
        "scenario": scenario,
        "seed": seed,
        "end_reason": end if end is not None else "not_ended",
        "duration_s": float(h["time_s"][sl][-1]) if p_err.size else 0.0,
        "steps": steps,
        "return": total,
        "rms_p_error_deg_s": _finite_or_none(rms(p_err)) if p_err.size else None,
        "rms_nz_error_g": _finite_or_none(rms(nz_err)) if nz_err.size else None,
        "rms_beta_deg": _finite_or_none(rms(beta)) if beta.size else None,
        "max_abs_beta_deg": _finite_or_none(float(np.max(np.abs(beta)))) if beta.size else None,
        "final_mach": _finite_or_none(float(h["mach"][sl][-1])) if p_err.size else None,
        "actions_finite_in_box": in_box,
    }


# --------------------------------------------------------------------------------- callbacks
def _fmt_opt(x: float | None, digits: int) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


def _callbacks() -> Any:
    """The SB3 callback classes (defined on first use, so this module imports without SB3)."""
    from stable_baselines3.common.callbacks import BaseCallback, EvalCallback

    class FlightEvalCallback(EvalCallback):
        """``EvalCallback`` that also records per evaluation the end reasons and the RMS p / nz
        errors (sampled at the decisions) and reseeds its env so every evaluation flies the
        same episodes."""

        def __init__(self, label: str, eval_seed: int, *args: Any, **kwargs: Any):
            super().__init__(*args, **kwargs)
            self.label = label
            self.eval_seed = eval_seed
            self.history: list[dict[str, Any]] = []
            self._reasons: list[str] = []
            self._sq = np.zeros(2)
            self._n = 0

        def _log_success_callback(self, locals_: dict[str, Any], globals_: dict[str, Any]) -> None:
            super()._log_success_callback(locals_, globals_)
            info = locals_["info"]
            c, s = info.get("commands"), info.get("state")
            if c is not None and s is not None:
                e = (c["p_cmd_deg_s"] - s["p_deg_s"], c["nz_cmd_g"] - s["nz_g"])
                if math.isfinite(e[0]) and math.isfinite(e[1]):
                    self._sq += np.square(e)
                    self._n += 1
            if locals_["done"]:
                self._reasons.append(str(info.get("end_reason")))

        def _on_step(self) -> bool:
            if not (self.eval_freq > 0 and self.n_calls % self.eval_freq == 0):
                return True
            self._reasons, self._sq, self._n = [], np.zeros(2), 0
            self.eval_env.seed(self.eval_seed)
            t0 = time.perf_counter()
            cont = super()._on_step()
            # no decision with a finite state and its commands: None, never a false zero
            rms = np.sqrt(self._sq / self._n).tolist() if self._n else [None, None]
            counts = Counter(self._reasons)
            departures = sum(v for k, v in counts.items() if k != "time_limit")
            entry = {
                "timesteps": int(self.num_timesteps),
                "mean_return": float(self.last_mean_reward),
                "episodes": len(self._reasons),
                "departures": int(departures),
                "end_reasons": dict(counts),
                "rms_p_error_deg_s": rms[0],
                "rms_nz_error_g": rms[1],
                "eval_wall_s": time.perf_counter() - t0,
            }
            self.history.append(entry)
            self.logger.record(f"{self.label}/mean_return", entry["mean_return"])
            self.logger.record(
                f"{self.label}/departure_rate", departures / max(len(self._reasons), 1)
            )
            if self._n:
                self.logger.record(f"{self.label}/rms_p_error_deg_s", rms[0])
                self.logger.record(f"{self.label}/rms_nz_error_g", rms[1])
            if self.verbose:
                print(
                    f"[{self.label}] t={entry['timesteps']} return {entry['mean_return']:.1f} "
                    f"departures {departures}/{len(self._reasons)} "
                    f"rms p {_fmt_opt(rms[0], 2)} deg/s nz {_fmt_opt(rms[1], 3)} g "
                    f"{dict(counts)}",
                    flush=True,
                )
            return cont

    class SaveWithNormalization(BaseCallback):
        """Saves the model and its ``VecNormalize`` whole into ``folder`` (``prefix.zip``,
        ``prefix_vecnormalize.pkl`` and ``prefix.json``: ``meta`` plus the normalisation, so
        :func:`agents.rl.policies.make_ppo` loads the zip); every ``save_freq`` calls, or when
        triggered by a parent (``EvalCallback``'s new best)."""

        def __init__(
            self,
            folder: Path,
            prefix: str,
            meta: dict[str, Any],
            save_freq: int = 0,
            keep_steps: bool = False,
        ):
            super().__init__(verbose=0)
            self.folder, self.prefix, self.meta = folder, prefix, meta
            self.save_freq, self.keep_steps = save_freq, keep_steps
            self.saved_at: int | None = None

        def _save(self) -> None:
            stem = f"{self.prefix}_{self.num_timesteps}_steps" if self.keep_steps else self.prefix
            save_model(self.model, self.folder / f"{stem}.zip")
            venv = self.model.get_vec_normalize_env()
            if venv is not None:
                save_vecnormalize(venv, self.folder / f"{stem}_vecnormalize.pkl")
                record = {**self.meta, "timesteps": int(self.num_timesteps)}
                record["normalization"] = normalization_record(venv)
                write_json(self.folder / f"{stem}.json", record)  # what make_ppo(path=zip) reads
            self.saved_at = int(self.num_timesteps)

        def _on_step(self) -> bool:
            if self.parent is not None:  # called as callback_on_new_best
                self._save()
            elif self.save_freq > 0 and self.n_calls % self.save_freq == 0:
                self._save()
            return True

    class EpisodeStats(BaseCallback):
        """Logs the training episodes' departure rate (terminations / episodes, last 100)."""

        def __init__(self) -> None:
            super().__init__(verbose=0)
            self.recent: deque[bool] = deque(maxlen=100)
            self.reasons: Counter[str] = Counter()

        def _on_step(self) -> bool:
            for done, info in zip(self.locals["dones"], self.locals["infos"], strict=True):
                if done:
                    reason = str(info.get("end_reason"))
                    self.reasons[reason] += 1
                    self.recent.append(reason != "time_limit")
            if self.recent:
                self.logger.record("rollout/departure_rate", float(np.mean(self.recent)))
            return True

    return FlightEvalCallback, SaveWithNormalization, EpisodeStats


# ---------------------------------------------------------------------------------- training
def _policy_kwargs(pk: dict[str, Any]) -> dict[str, Any]:
    import torch.nn as nn

    out = copy.deepcopy(pk)
    act = out.get("activation_fn")
    if isinstance(act, str):
        table = {"tanh": nn.Tanh, "relu": nn.ReLU, "elu": nn.ELU, "silu": nn.SiLU}
        try:
            out["activation_fn"] = table[act.lower()]
        except KeyError:
            raise ValueError(f"unknown activation_fn {act!r}; one of {sorted(table)}") from None
    return out


def _set_nested(d: dict[str, Any], key: str, value: Any) -> None:
    parts = key.split(".")
    for p in parts[:-1]:
        d = d.setdefault(p, {})
    d[parts[-1]] = value


def _parse_value(text: str) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def train(
    algo: str,
    timesteps: int,
    out: str | os.PathLike[str],
    *,
    seed: int = 0,
    n_envs: int | None = None,
    vec_env: str | None = None,
    frame_skip: int = 4,
    eval_freq: int = 50_000,
    eval_episodes: int = 5,
    checkpoint_freq: int = 0,
    termination_penalty: float | None = None,
    norm_reward: bool | None = None,
    reward_scale: float | None = None,
    scenario: str = "rl-train",
    eval_scenario: str = "high-g-turn",
    final_eval_episodes: int = 5,
    overrides: dict[str, Any] | None = None,
    torch_threads: int = 1,
    pin_cpus: bool | None = None,
    progress_bar: bool | None = None,
    verbose: int = 1,
) -> dict[str, Any]:
    """Train ``algo`` (``"ppo"``/``"sac"``) for ``timesteps`` env steps into ``out``; returns
    the training record (also written to ``out/training.json``). ``vec_env``: ``"subproc"``
    (``SubprocVecEnv``, one process per env: the default for PPO with several envs) or
    ``"dummy"`` (``DummyVecEnv``, the envs in turn in this process: the default otherwise, and
    the faster choice on a 2-core machine, where the workers' pipe round trips cost more than
    the simulation; ``benchmarks/training_speed.py --vec-env``). ``pin_cpus`` (``SubprocVecEnv``
    only; default: on where the platform can pin and there are two or more CPUs): the learner
    on its own CPU(s) and each worker on one (:mod:`agents.rl.cpus`; the caller's affinity is
    restored at the end). ``eval_freq`` and
    ``checkpoint_freq`` are in env steps (0: off); ``overrides``: hyperparameters (dotted keys
    for nested ones, e.g. ``policy_kwargs.net_arch``)."""
    import stable_baselines3
    import torch
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.callbacks import CallbackList
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

    import nnfc_gym
    import scenarios
    from agents.rl.policies import policy_from
    from agents.rl.wrappers import (
        DEFAULT_TERMINATION_PENALTY,
        INCREMENT_DEG,
        env_factory,
        training_reward,
    )

    if algo not in DEFAULT_HYPERPARAMETERS:
        raise ValueError(
            f"unknown algorithm {algo!r}; expected one of {list(DEFAULT_HYPERPARAMETERS)}"
        )
    if timesteps < 1:
        raise ValueError(f"timesteps must be >= 1, got {timesteps}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(max(1, int(torch_threads)))
    n_envs = int(n_envs if n_envs is not None else (2 if algo == "ppo" else 1))
    if vec_env is None:
        vec_env = "subproc" if algo == "ppo" and n_envs > 1 else "dummy"
    if vec_env not in ("subproc", "dummy"):
        raise ValueError(f"vec_env must be 'subproc' or 'dummy', got {vec_env!r}")
    hp = copy.deepcopy(DEFAULT_HYPERPARAMETERS[algo])
    for key, value in (overrides or {}).items():
        _set_nested(hp, key, value)
    if algo == "ppo" and n_envs * hp["n_steps"] % hp["batch_size"]:
        raise ValueError("n_envs * n_steps must be a multiple of batch_size")
    if termination_penalty is None:
        termination_penalty = DEFAULT_TERMINATION_PENALTY
    norm_reward = DEFAULT_NORM_REWARD[algo] if norm_reward is None else bool(norm_reward)
    reward_scale = DEFAULT_REWARD_SCALE[algo] if reward_scale is None else float(reward_scale)
    reward = training_reward(termination_penalty)
    plant_dt_s = scenarios.load(scenario).dt_s
    if progress_bar is None:
        progress_bar = all(importlib.util.find_spec(m) is not None for m in ("tqdm", "rich"))
    tb_dir = out / "tb" if importlib.util.find_spec("tensorboard") is not None else None

    # -- envs
    fns = [
        env_factory(
            scenario, frame_skip=frame_skip, reward=reward, seed=seed + i, reward_scale=reward_scale
        )
        for i in range(n_envs)
    ]
    layout = training_layout(pin_cpus, vec_env, n_envs, max(1, int(torch_threads)))
    fns = pinned_factories(fns, layout)
    # the workers start here, before the learner is pinned (they must not inherit its CPUs)
    raw = SubprocVecEnv(fns) if vec_env == "subproc" else DummyVecEnv(fns)
    raw.seed(seed)
    venv = VecNormalize(
        raw, norm_obs=True, norm_reward=norm_reward, clip_obs=10.0, gamma=hp["gamma"]
    )

    def eval_env(name: str, s: int) -> VecNormalize:
        e = DummyVecEnv(
            [
                env_factory(
                    name,
                    frame_skip=frame_skip,
                    reward=reward,
                    seed=s,
                    reward_scale=reward_scale,
                    slim_info=False,  # the eval callback reads info["state"], ["commands"]
                )
            ]
        )
        return VecNormalize(e, training=False, norm_obs=True, norm_reward=False, clip_obs=10.0)

    FlightEval, SaveWithNorm, EpisodeStats = _callbacks()
    calls = lambda steps: max(int(steps) // n_envs, 1)  # noqa: E731  (callback calls)
    callbacks: list[Any] = [EpisodeStats()]
    evals: list[Any] = []
    action_record = {
        "mode": "incremental",
        "increment_deg": list(INCREMENT_DEG),
        "description": (
            "agent action (sym, diff, rudder) in [-1, 1]^3: left stabilator command = position "
            "+ k_s*sym + k_d*diff, right = position + k_s*sym - k_d*diff, rudder = position + "
            "k_r*rudder (deg; increment_deg = k_s, k_d, k_r), clipped to travel"
        ),
    }
    meta = {
        "algo": algo,
        "action": action_record,
        "frame_skip": frame_skip,
        "plant_dt_s": plant_dt_s,
        "control_dt_s": plant_dt_s * frame_skip,
        "seed": seed,
    }
    best = SaveWithNorm(out / "best", "best_model", meta)
    if eval_freq > 0:
        held_seed = seed + EVAL_SEED_OFFSET
        evals.append(
            FlightEval(
                "eval_heldout", held_seed, eval_env(scenario, held_seed),
                callback_on_new_best=best, n_eval_episodes=eval_episodes,
                eval_freq=calls(eval_freq), log_path=str(out / "eval_heldout"),
                deterministic=True, verbose=verbose, warn=False,
            )
        )  # fmt: skip
        evals.append(
            FlightEval(
                "eval_high_g", seed, eval_env(eval_scenario, seed), n_eval_episodes=1,
                eval_freq=calls(eval_freq), log_path=str(out / "eval_high_g"),
                deterministic=True, verbose=verbose, warn=False,
            )
        )  # fmt: skip
        callbacks += evals
    if checkpoint_freq > 0:
        callbacks.append(
            SaveWithNorm(
                out / "checkpoints", algo, meta, save_freq=calls(checkpoint_freq), keep_steps=True
            )
        )

    cls = PPO if algo == "ppo" else SAC
    model = cls(
        "MlpPolicy",
        venv,
        seed=seed,
        device="cpu",
        verbose=verbose,
        tensorboard_log=None if tb_dir is None else str(tb_dir),
        **{**hp, "policy_kwargs": _policy_kwargs(hp["policy_kwargs"])},
    )
    if verbose:
        print(
            f"nnfc-train: {algo} {timesteps} steps, {n_envs} env(s) on {scenario!r}, "
            f"frame_skip {frame_skip} ({plant_dt_s * frame_skip:g} s), seed {seed} -> {out}",
            flush=True,
        )
    t0 = time.perf_counter()
    with learner_pinned(layout):
        model.learn(
            total_timesteps=int(timesteps),
            callback=CallbackList(callbacks),
            progress_bar=progress_bar,
            tb_log_name=algo,
        )
    wall = time.perf_counter() - t0
    done_steps = int(model.num_timesteps)
    save_model(model, out / "model.zip")
    save_vecnormalize(venv, out / "vecnormalize.pkl")
    norm = normalization_record(venv)
    venv.close()
    for cb in evals:
        cb.eval_env.close()

    record: dict[str, Any] = {
        "algo": algo,
        "model_file": "model.zip",
        "nnfc_gym_version": nnfc_gym.__version__,
        "versions": versions(),
        "seed": seed,
        "timesteps": done_steps,
        "timesteps_requested": int(timesteps),
        "n_envs": n_envs,
        "vec_env": type(raw).__name__,
        "cpu_pinning": None if layout is None else {"learner": layout[0], "workers": layout[1]},
        "frame_skip": frame_skip,
        "plant_dt_s": plant_dt_s,
        "control_dt_s": plant_dt_s * frame_skip,
        "scenario": scenario,
        "eval_scenario": eval_scenario,
        "eval_seed": seed + EVAL_SEED_OFFSET,
        "eval_freq": eval_freq,
        "eval_episodes": eval_episodes,
        "hyperparameters": hp,
        "action": action_record,
        "norm_reward": norm_reward,
        "reward_scale": reward_scale,
        "reward": asdict(reward),
        "reward_shaping": (
            "env tracking cost (RewardConfig defaults) minus termination_penalty on a "
            f"terminating step, times reward_scale {reward_scale:g}; VecNormalize reward "
            f"scaling {'on' if norm_reward else 'off'}; Monitor/eval returns are unscaled"
        ),
        "normalization": norm,
        "wall_time_s": wall,
        "steps_per_s": done_steps / wall,
        "plant_steps_per_s": done_steps * frame_skip / wall,
        "torch_threads": torch.get_num_threads(),
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform()},
        "command": sys.argv,
        "sb3": stable_baselines3.__version__,
        "evaluations": {cb.label: cb.history for cb in evals},
        "best_model": None if best.saved_at is None else {
            "file": "best/best_model.zip", "timesteps": best.saved_at,
            "selected_on": "eval_heldout mean return",
        },
    }  # fmt: skip

    # -- final evaluation, as the bench flies it: RLPolicy at frame_skip 1 (hold = frame_skip)
    policy = policy_from(algo, model, record, plant_dt_s)
    final: dict[str, Any] = {"frame_skip": 1, eval_scenario: fly(policy, eval_scenario, seed=0)}
    held = [
        fly(policy, scenario, seed=seed + EVAL_SEED_OFFSET + i) for i in range(final_eval_episodes)
    ]
    if held:
        final["heldout"] = {
            "episodes": len(held),
            "departures": sum(h["end_reason"] != "time_limit" for h in held),
            "mean_return": float(np.mean([h["return"] for h in held])),
            "end_reasons": dict(Counter(h["end_reason"] for h in held)),
            "mean_rms_p_error_deg_s": float(
                np.mean([h["rms_p_error_deg_s"] or math.nan for h in held])
            ),
            "mean_rms_nz_error_g": float(np.mean([h["rms_nz_error_g"] or math.nan for h in held])),
            "runs": held,
        }
    record["final_evaluation"] = _nan_to_none(final)
    write_json(out / "training.json", record)
    if verbose:
        hg = final[eval_scenario]
        print(
            f"nnfc-train: done in {wall:.0f} s ({done_steps / wall:.0f} steps/s); "
            f"{eval_scenario}: {hg['end_reason']} after {hg['duration_s']:.1f} s, "
            f"RMS p {hg['rms_p_error_deg_s']} deg/s, nz {hg['rms_nz_error_g']} g",
            flush=True,
        )
    return record


def _nan_to_none(x: Any) -> Any:
    if isinstance(x, dict):
        return {k: _nan_to_none(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_nan_to_none(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


# --------------------------------------------------------------------------------------- CLI
def build_parser() -> argparse.ArgumentParser:
    """The ``nnfc-train`` argument parser."""
    ap = argparse.ArgumentParser(
        prog="nnfc-train",
        description="Train a PPO or SAC baseline on the rl-train scenario (Stable-Baselines3).",
    )
    ap.add_argument("--algo", required=True, choices=sorted(DEFAULT_HYPERPARAMETERS))
    ap.add_argument("--timesteps", type=int, required=True, help="env steps to train for")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--n-envs", type=int, default=None, help="parallel envs (PPO 2, SAC 1)")
    ap.add_argument(
        "--vec-env",
        choices=("subproc", "dummy"),
        default=None,
        help="SubprocVecEnv (default for PPO with several envs) or DummyVecEnv (default "
        "otherwise; faster on 2 cores)",
    )
    ap.add_argument("--frame-skip", type=int, default=4, help="plant steps per decision")
    ap.add_argument("--eval-freq", type=int, default=50_000, help="env steps between evals (0 off)")
    ap.add_argument("--eval-episodes", type=int, default=5, help="held-out episodes per eval")
    ap.add_argument("--checkpoint-freq", type=int, default=100_000, help="env steps (0 off)")
    ap.add_argument(
        "--termination-penalty",
        type=float,
        default=None,
        help="reward units subtracted on a terminating step (default 10000)",
    )
    ap.add_argument(
        "--norm-reward",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="VecNormalize reward scaling (default: on for PPO, off for SAC)",
    )
    ap.add_argument(
        "--reward-scale",
        type=float,
        default=None,
        help="training reward multiplier after shaping (default: PPO 1, SAC 0.1)",
    )
    ap.add_argument("--scenario", default="rl-train", help="training scenario")
    ap.add_argument("--eval-scenario", default="high-g-turn")
    ap.add_argument("--final-eval-episodes", type=int, default=5, help="held-out, at the end")
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="hyperparameter override (JSON value; dotted keys: policy_kwargs.net_arch=[64,64])",
    )
    ap.add_argument("--torch-threads", type=int, default=1)
    ap.add_argument(
        "--pin-cpus",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="pin the learner and each SubprocVecEnv worker to its own CPU (default: on with "
        "SubprocVecEnv on Linux with 2+ CPUs; PPO 1.1-1.2x faster on 2 cores)",
    )
    ap.add_argument(
        "--progress-bar",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="SB3's progress bar (default: when tqdm and rich are installed)",
    )
    ap.add_argument("--quiet", action="store_true")
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``nnfc-train`` with ``argv`` (default ``sys.argv[1:]``); returns the exit code."""
    a = build_parser().parse_args(argv)
    overrides = {}
    for item in a.set:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise SystemExit(f"nnfc-train: --set expects KEY=VALUE, got {item!r}")
        overrides[key] = _parse_value(value)
    train(
        a.algo,
        a.timesteps,
        a.out,
        seed=a.seed,
        n_envs=a.n_envs,
        vec_env=a.vec_env,
        frame_skip=a.frame_skip,
        eval_freq=a.eval_freq,
        eval_episodes=a.eval_episodes,
        checkpoint_freq=a.checkpoint_freq,
        termination_penalty=a.termination_penalty,
        norm_reward=a.norm_reward,
        reward_scale=a.reward_scale,
        scenario=a.scenario,
        eval_scenario=a.eval_scenario,
        final_eval_episodes=a.final_eval_episodes,
        overrides=overrides,
        torch_threads=a.torch_threads,
        pin_cpus=a.pin_cpus,
        progress_bar=a.progress_bar,
        verbose=0 if a.quiet else 1,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
