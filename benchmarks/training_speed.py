"""PPO training steps/s on the F/A-18 env over the same on a trivial env, in the same run.

Both runs use the shipped PPO settings (``agents.rl.train.DEFAULT_HYPERPARAMETERS["ppo"]``: the
network, ``n_steps``, ``batch_size``, ``n_epochs``), the same ``--n-envs`` workers
(``SubprocVecEnv`` as trained, or ``--vec-env dummy``) inside ``VecNormalize``, the same CPU
pinning as ``nnfc-train`` (by default, with ``SubprocVecEnv`` on Linux: the learner and each
worker on its own CPU, :mod:`agents.rl.cpus`; ``--no-pin-cpus`` leaves placement to the
kernel) and the same number of env steps (default 20,480 = 5 updates of 2 x 2048). The F/A-18
env is ``rl-train`` at ``--frame-skip`` (default 4, as trained); the trivial env has the same
observation and action spaces and episode length and returns zeros. So the ratio is the share
of the training time that is not spent simulating the aircraft: the target is >= 0.8.
Creating the envs and the model is not timed; the runs alternate (trivial, F-18, busy,
trivial, ...) and each keeps its best of ``--repeats``.

A third run explains the ratio: the trivial env made to busy-wait, at every step, the F/A-18
env's own CPU time per step (measured in-process first: the wrapped env as trained, resets
included, under an untrained policy's actions). Any env of that cost gets about the ratio it
shows. A fourth, untimed run reads the F/A-18 env's CPU time per step inside training (a
``CPUTimer`` wrapper in each worker). It is about twice the in-process figure: each worker
sleeps while the learner works and wakes to cold caches, where the busy-wait costs the same
warm or cold. The last measurement shows it without the learner: the env in-process again,
sleeping ``SLEEP_S`` before every step.

Last, PPO on the batched twin (``nnfc-train --plant twin``: ``--twin-envs`` aircraft in one
numpy batch, :func:`agents.rl.twin_env.make_twin_venv`) beside PPO on the F/A-18 (JSBSim) env,
both with the hyperparameters ``nnfc-train --plant twin`` trains with
(:func:`agents.rl.train.resolve_config`: :data:`agents.rl.train.TWIN_DEFAULTS` over the shipped
ones, 64 x 256 = 16,384 samples per update in minibatches of 2,048, 10 epochs), the JSBSim run
collecting the same samples per update from its ``--n-envs`` workers (``n_steps = 16,384 /
n_envs``), over ``--twin-steps`` env steps each (default 2 updates). Each run says where its
time went per env step: SGD (``PPO.train``), the env's ``step`` (the JSBSim workers or the
twin, with the task adapter and ``VecNormalize``), and the rest of the rollout (the policy's
forward pass, the rollout buffer). The SGD costs the same per sample on both plants (same
network, epochs and minibatches), so the ratio can never exceed JSBSim's time per step over
that SGD time: the run prints that ceiling. The last line is ``twin/jsbsim PPO training ratio:
X`` (issue 17's target >= 10). ``--twin-ratio-only`` times just those two, once each.

    python benchmarks/training_speed.py [--steps 20480] [--n-envs 2] [--repeats 3]
        [--vec-env subproc|dummy] [--no-pin-cpus] [--loop-steps 20000] [--twin-envs 256]
        [--twin-steps 32768] [--twin-ratio-only]
"""

from __future__ import annotations

import argparse
import copy
import functools
import time
from dataclasses import dataclass
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

SLEEP_S = 0.8e-3
"""Sleep (s) before each step in the cold in-process measurement: about the learner's time per
PPO step with 2 envs on 2 cores, while a worker waits."""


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


class BusyEnv(ZeroEnv):
    """:class:`ZeroEnv` that busy-waits ``busy_us`` microseconds of wall time per step."""

    def __init__(self, episode_steps: int, busy_us: float):
        super().__init__(episode_steps)
        self.busy_s = float(busy_us) * 1e-6

    def step(self, action):
        end = time.perf_counter() + self.busy_s
        while time.perf_counter() < end:
            pass
        return super().step(action)


class CPUTimer(gymnasium.Wrapper):
    """Accumulates this process's CPU time in ``step`` (resets excluded): ``cpu_us_per_step``."""

    def __init__(self, env: gymnasium.Env):
        super().__init__(env)
        self.cpu_s, self.steps = 0.0, 0

    @property
    def cpu_us_per_step(self) -> float:
        return self.cpu_s / max(self.steps, 1) * 1e6

    def step(self, action):
        t = time.process_time()
        out = self.env.step(action)
        self.cpu_s += time.process_time() - t
        self.steps += 1
        return out


def f18_step_us(frame_skip: int, steps: int = 20_000, seed: int = 0, sleep_s: float = 0.0) -> float:
    """CPU time (us) per step of the F/A-18 training env in this process, resets included, with
    the actions of an untrained PPO policy (unit normal, clipped to [-1, 1]), as in the timed
    runs. With ``sleep_s`` > 0 the process sleeps that long (s) before every step, as a
    training worker waits for the learner, and only the steps are timed."""
    env = _f18(frame_skip)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    actions = np.clip(rng.standard_normal((steps, 3)), -1.0, 1.0).astype(np.float32)
    clock = time.process_time
    if sleep_s > 0.0:
        cpu = 0.0
        for a in actions:
            time.sleep(sleep_s)
            t = clock()
            _, _, terminated, truncated, _ = env.step(a)
            if terminated or truncated:
                env.reset()
            cpu += clock() - t
        return cpu / steps * 1e6
    t = clock()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return (clock() - t) / steps * 1e6


def _f18(frame_skip: int) -> gymnasium.Env:
    from agents.rl.wrappers import make_env

    return make_env("rl-train", frame_skip=frame_skip, monitor=True)


def _f18_timed(frame_skip: int) -> gymnasium.Env:
    return CPUTimer(_f18(frame_skip))


def _zero(episode_steps: int) -> gymnasium.Env:
    from stable_baselines3.common.monitor import Monitor

    return Monitor(ZeroEnv(episode_steps))


def _busy(episode_steps: int, busy_us: float) -> gymnasium.Env:
    from stable_baselines3.common.monitor import Monitor

    return Monitor(BusyEnv(episode_steps, busy_us))


@dataclass
class Timing:
    """One timed ``PPO.learn``: env steps, wall time (s), and the seconds spent in SGD
    (``PPO.train``) and in the vec env's ``step`` (inside ``VecNormalize``)."""

    steps: int
    wall_s: float
    sgd_s: float
    env_s: float

    @property
    def rate(self) -> float:
        """Env steps per second."""
        return self.steps / self.wall_s

    def us_per_step(self) -> tuple[float, float, float, float]:
        """Per env step (us): all, SGD, env, the rest (rollout: policy forward, buffer)."""
        k = 1e6 / self.steps
        rest = self.wall_s - self.sgd_s - self.env_s
        return self.wall_s * k, self.sgd_s * k, self.env_s * k, rest * k


def _timed(fn: Any, acc: list[float]) -> Any:
    """``fn`` adding its wall time (s) to ``acc[0]`` at each call."""

    def call(*args: Any, **kwargs: Any) -> Any:
        t = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            acc[0] += time.perf_counter() - t

    return call


def _learn_timed(model: Any, venv: Any, steps: int, layout: Any = None) -> Timing:
    """``model.learn(steps)`` timed, with its SGD and ``venv.venv.step_wait`` time apart."""
    from agents.rl.cpus import learner_pinned

    sgd, env = [0.0], [0.0]
    model.train = _timed(model.train, sgd)
    venv.venv.step_wait = _timed(venv.venv.step_wait, env)
    t = time.perf_counter()
    with learner_pinned(layout):
        model.learn(total_timesteps=steps)
    return Timing(int(model.num_timesteps), time.perf_counter() - t, sgd[0], env[0])


def _ppo(venv: Any, hp: dict[str, Any], seed: int) -> Any:
    from stable_baselines3 import PPO

    from agents.rl.policies import sb3_policy_kwargs

    return PPO("MlpPolicy", venv, seed=seed, device="cpu", verbose=0,
               **{**hp, "policy_kwargs": sb3_policy_kwargs(hp["policy_kwargs"])})  # fmt: skip


def time_ppo(
    make: Any,
    n_envs: int,
    steps: int,
    seed: int = 0,
    vec_env: str = "subproc",
    read_attr: str | None = None,
    pin_cpus: bool | None = None,
    hp: dict[str, Any] | None = None,
) -> Timing | tuple[Timing, list[Any]]:
    """``PPO.learn(steps)`` (:class:`Timing`) on ``n_envs`` copies of ``make()`` in a
    ``SubprocVecEnv`` (``vec_env="subproc"``) or a ``DummyVecEnv`` (``"dummy"``), pinned as
    ``nnfc-train`` pins (``pin_cpus``: :func:`agents.rl.cpus.training_layout`), with ``hp``
    (default the shipped PPO hyperparameters; a ``steps`` budget under one rollout of
    ``n_steps`` per env shortens the rollout to it); with ``read_attr``, also that attribute of
    every env at the end."""
    import torch
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

    from agents.rl.cpus import pinned_factories, training_layout
    from agents.rl.train import DEFAULT_HYPERPARAMETERS

    torch.set_num_threads(1)
    hp = copy.deepcopy(hp or DEFAULT_HYPERPARAMETERS["ppo"])
    per_env = max(steps // n_envs, 1)
    if hp["n_steps"] > per_env:  # a budget under one rollout (a smoke run): one shorter rollout
        hp["n_steps"], hp["batch_size"] = per_env, min(hp["batch_size"], per_env * n_envs)
    cls = {"subproc": SubprocVecEnv, "dummy": DummyVecEnv}[vec_env]
    layout = training_layout(pin_cpus, vec_env, n_envs)
    venv = VecNormalize(cls(pinned_factories([make] * n_envs, layout)), gamma=hp["gamma"])
    venv.seed(seed)
    model = _ppo(venv, hp, seed)
    try:
        timing = _learn_timed(model, venv, steps, layout)
        return timing if read_attr is None else (timing, venv.venv.get_attr(read_attr))
    finally:
        venv.close()


def twin_hyperparameters(twin_envs: int) -> dict[str, Any]:
    """The PPO hyperparameters ``nnfc-train --plant twin --n-envs twin_envs`` trains with."""
    from agents.rl.train import resolve_config

    return resolve_config("ppo", 1, plant="twin", n_envs=twin_envs).hp


def time_ppo_twin(n_envs: int, steps: int, hp: dict[str, Any], *, frame_skip: int = 4,
                  seed: int = 0) -> Timing:  # fmt: skip
    """``PPO.learn(steps)`` (:class:`Timing`) on ``n_envs`` twin aircraft (``nnfc-train
    --plant twin``'s env, inside ``VecNormalize``) with ``hp``."""
    import torch
    from stable_baselines3.common.vec_env import VecNormalize

    from agents.rl.twin_env import make_twin_venv

    torch.set_num_threads(1)
    venv = VecNormalize(make_twin_venv(n_envs, frame_skip=frame_skip, seed=seed), gamma=hp["gamma"])
    try:
        return _learn_timed(_ppo(venv, hp, seed), venv, steps)
    finally:
        venv.close()


def _breakdown(label: str, t: Timing) -> str:
    total, sgd, env, rest = t.us_per_step()
    return (f"{label}: {t.rate:8.0f} env steps/s; per env step {total:.0f} us = SGD {sgd:.0f} "
            f"+ env {env:.0f} + rest of the rollout {rest:.0f}")  # fmt: skip


def twin_ratio(a: argparse.Namespace) -> None:
    """Time PPO on JSBSim and on the twin with the twin's training hyperparameters; print
    both with their breakdowns, the ratio's ceiling and the ratio (the last line)."""
    hp = twin_hyperparameters(a.twin_envs)
    samples = hp["n_steps"] * a.twin_envs
    jsb_hp = {**hp, "n_steps": max(1, samples // a.n_envs)}
    make = functools.partial(_f18, a.frame_skip)
    jsb = time_ppo(make, a.n_envs, a.twin_steps, vec_env=a.vec_env, pin_cpus=a.pin_cpus,
                   hp=jsb_hp)  # fmt: skip
    twin = time_ppo_twin(a.twin_envs, a.twin_steps, hp, frame_skip=a.frame_skip)
    print(
        f"PPO with nnfc-train --plant twin's hyperparameters ({samples} samples per update, "
        f"minibatches of {hp['batch_size']}, {hp['n_epochs']} epochs, 1 torch thread):"
    )
    print(_breakdown(f"  JSBSim ({a.n_envs} {a.vec_env} envs)", jsb))
    print(_breakdown(f"  twin ({a.twin_envs} aircraft)", twin))
    ceiling = jsb.us_per_step()[0] / max(twin.us_per_step()[1], 1e-9)
    print(f"ceiling of the ratio with this SGD (JSBSim us per step / twin SGD us per step): "
          f"{ceiling:.2f}")  # fmt: skip
    print(f"twin/jsbsim PPO training ratio: {twin.rate / jsb.rate:.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20_480, help="env steps per timed run")
    ap.add_argument("--n-envs", type=int, default=2)
    ap.add_argument("--frame-skip", type=int, default=4)
    ap.add_argument("--repeats", type=int, default=3, help="timed runs of each env (best kept)")
    ap.add_argument(
        "--loop-steps",
        type=int,
        default=20_000,
        help="env steps of the in-process measurement (a quarter of them for the cold one)",
    )
    ap.add_argument("--vec-env", choices=("subproc", "dummy"), default="subproc")
    ap.add_argument(
        "--pin-cpus",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="pin learner and workers as nnfc-train does (default: on for subproc on Linux)",
    )
    ap.add_argument("--twin-envs", type=int, default=256, help="twin aircraft (one batch)")
    ap.add_argument("--twin-steps", type=int, default=32_768,
                    help="env steps of each twin-ratio run (default 2 updates)")  # fmt: skip
    ap.add_argument("--twin-ratio-only", action="store_true",
                    help="time only PPO on JSBSim and on the twin, once each")  # fmt: skip
    a = ap.parse_args()
    if a.twin_ratio_only:
        twin_ratio(a)
        return
    from agents.rl.cpus import training_layout

    layout = training_layout(a.pin_cpus, a.vec_env, a.n_envs)

    from nnfc_gym.env import F18Env

    episode = F18Env("rl-train", frame_skip=a.frame_skip).max_episode_steps
    busy_us = f18_step_us(a.frame_skip, steps=a.loop_steps)
    cold_us = f18_step_us(a.frame_skip, steps=max(a.loop_steps // 4, 1), sleep_s=SLEEP_S)
    makers = {
        "zero": functools.partial(_zero, episode),
        "f18": functools.partial(_f18, a.frame_skip),
        "busy": functools.partial(_busy, episode, busy_us),
    }
    best = dict.fromkeys(makers, 0.0)
    for _ in range(a.repeats):
        for name, make in makers.items():
            timing = time_ppo(make, a.n_envs, a.steps, vec_env=a.vec_env, pin_cpus=a.pin_cpus)
            best[name] = max(best[name], timing.rate)
    z, f, b = best["zero"], best["f18"], best["busy"]
    _, worker_us = time_ppo(
        functools.partial(_f18_timed, a.frame_skip),
        a.n_envs,
        a.steps,
        vec_env=a.vec_env,
        read_attr="cpu_us_per_step",
        pin_cpus=a.pin_cpus,
    )
    pinning = (
        "not pinned"
        if layout is None
        else f"pinned: learner on CPU {layout[0]}, workers on CPUs {layout[1]}"
    )
    print(
        f"PPO ({a.n_envs} {a.vec_env} envs, {a.steps} env steps, frame_skip {a.frame_skip}, "
        f"episode {episode} steps; best of {a.repeats}; {pinning})"
    )
    print(f"trivial env:  {z:8.0f} steps/s")
    print(f"F/A-18 env:   {f:8.0f} steps/s  ({f * a.frame_skip:.0f} plant steps/s)")
    print(
        f"busy env:     {b:8.0f} steps/s  (trivial env + {busy_us:.1f} us busy-wait per step, "
        "the F/A-18 env's in-process CPU time)"
    )
    print(
        "F/A-18 env CPU per step inside training (a fourth run, resets excluded): "
        + ", ".join(f"{u:.1f}" for u in worker_us)
        + f" us per env; the in-process loop above: {busy_us:.1f} us with resets"
    )
    print(
        f"F/A-18 env CPU per step in-process with a {SLEEP_S * 1e3:g} ms sleep before each step "
        f"(cold caches, as in a worker): {cold_us:.1f} us"
    )
    print(f"ratio busy / trivial:   {b / z:.3f}  (any env of the F/A-18 env's cost)")
    print(f"ratio F/A-18 / trivial: {f / z:.3f}  (target >= 0.8)")
    twin_ratio(a)


if __name__ == "__main__":
    main()
