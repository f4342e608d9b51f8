"""Env steps per second over raw plant steps per second, measured in the same run.

Both fly the paper's high-g-turn condition (Mach 0.6, 10,000 ft, full throttle) from the same
trim with the trimmed surfaces held: the raw loop calls ``F18Plant.step`` directly; the env
loop calls ``F18Env.step`` (frame_skip 1, no render, no ACMI) with the action that maps to the
trimmed surfaces, i.e. action parsing, command schedule, reward, envelope checks, history,
observation and info. Repeats alternate raw and env and keep the best of each; resets are not
timed; times are this process's CPU time (``time.process_time``), less sensitive than wall
time to other load on the machine. Target ratio >= 0.7. Also shown: the plant's public
``step_unchecked`` that the env calls (no command checks, no numpy array), and the env's own
time per step over it (the part the env itself can shrink), and the env step with a stand-in
plant that returns one fixed state at no cost: the env's Python alone. The own time less that
is what running the env's code between JSBSim steps costs on top (caches and branch predictors
shared by the two; it tracks how much code and memory the env's step touches).

    python benchmarks/env_speed.py [--steps 5000] [--repeats 7]

Wall times on a shared machine move with its load; instruction counts do not. ``--count LOOP``
runs one of the loops (``raw``, ``fast``, ``env``, ``standin``) once, untimed, with callgrind's
instrumentation switched on around it only, so

    valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file=/dev/null \
        python benchmarks/env_speed.py --count env --steps 1000

reports ("Collected") the loop's instructions, plus about 0.3 M for switching the
instrumentation off again: divide by ``--steps`` for instructions per step.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import time

import gymnasium

import nnfc_gym  # noqa: F401  (registers nnfc_gym/F18-v0)
from nnfc_gym.env import F18Env


class _StandIn:
    """A plant whose ``step_unchecked`` returns one fixed state (a real one): the env's own
    work timed without JSBSim."""

    def __init__(self, state: tuple[float, ...]):
        self.state = state

    def step_unchecked(self, *_surfaces_deg: float) -> tuple[float, ...]:
        return self.state


def _timers(env: F18Env, wrapped, skip4: F18Env, steps: int) -> dict:
    """The timed loops, each returning ``(steps, CPU seconds)``: the raw plant, the plant's
    ``step_unchecked``, the env, the ``gymnasium.make`` env and the frame_skip=4 env (counted
    in plant steps)."""
    plant = env.plant

    def plant_loop(unchecked: bool) -> tuple[int, float]:
        env.reset(seed=0)  # trims `plant` at the scenario's condition
        d = env.trim.stabilator_deg
        step = plant.step_unchecked if unchecked else plant.step
        t = time.process_time()
        for _ in range(steps):
            step(d, d, 0.0)
        return steps, time.process_time() - t

    def env_loop(e, n: int, plant_steps: int) -> tuple[int, float]:
        e.reset(seed=0)
        act = e.unwrapped.trim_action
        step = e.step
        t = time.process_time()
        for _ in range(n):
            step(act)
        return plant_steps * n, time.process_time() - t

    def standin_loop() -> tuple[int, float]:
        env.reset(seed=0)
        act = env.trim_action
        env.plant = _StandIn(plant.step_unchecked(*env.action_to_surfaces(act).tolist()))
        step = env.step
        try:
            t = time.process_time()
            for _ in range(steps):
                step(act)
            return steps, time.process_time() - t
        finally:
            env.plant = plant

    n4 = min(steps // 4, skip4.max_episode_steps - 1)
    return {
        "raw": lambda: plant_loop(False),
        "fast": lambda: plant_loop(True),
        "env": lambda: env_loop(env, steps, 1),
        "make": lambda: env_loop(wrapped, steps, 1),
        "skip4": lambda: env_loop(skip4, n4, 4),
        "standin": standin_loop,
    }


def _count(timers: dict, loop: str) -> None:
    """Run one loop (see ``--count``) with callgrind's instrumentation on around it only."""
    run = timers[loop]
    pid = str(os.getpid())

    def switch(state: str) -> None:
        subprocess.run(["callgrind_control", "-i", state, pid], check=True, capture_output=True)

    states = iter(("on", "off"))  # the loop reads the clock once before and once after

    def clock() -> float:
        switch(next(states, "off"))
        return 0.0

    original = time.process_time
    time.process_time = clock
    try:
        run()
    finally:
        time.process_time = original


def _report(best: dict[str, float], env: F18Env, a: argparse.Namespace, steps: int) -> None:
    t = time.process_time()
    for i in range(20):
        env.reset(seed=i)
    reset_ms = (time.process_time() - t) / 20 * 1e3
    r = best["raw"]
    print(
        f"scenario {a.scenario}, {steps} steps x {a.repeats} repeats (best), dt {env.plant_dt_s} s"
    )
    print(f"raw F18Plant.step():            {r:9.0f} steps/s ({1e6 / r:5.1f} us/step)")
    for key, label in (
        ("fast", "F18Plant.step_unchecked() (env's):"),
        ("env", "F18Env.step() (unwrapped):"),
        ("make", "gymnasium.make(...).step():"),
        ("skip4", "F18Env frame_skip=4 (plant):"),
    ):
        v = best[key]
        print(f"{label:31s} {v:9.0f} steps/s ({1e6 / v:5.1f} us/step)  ratio {v / r:.3f}")
    overhead_us = 1e6 / best["env"] - 1e6 / best["fast"]
    print(f"env's own time per step (env - step_unchecked): {overhead_us:.1f} us")
    alone_us = 1e6 / best["standin"]
    print(
        f"  of which the env's Python alone (stand-in plant): {alone_us:.1f} us, "
        f"sharing the CPU with JSBSim: {overhead_us - alone_us:.1f} us"
    )
    print(f"ratio env/raw: {best['env'] / r:.3f}  (target >= 0.7)")
    print(f"reset (trim) {reset_ms:.1f} ms")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=5000, help="steps per timed run (< 5173)")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--scenario", default="high-g-turn")
    ap.add_argument(
        "--count",
        choices=("raw", "fast", "env", "standin"),
        help="run this loop once under callgrind (see the module docstring); no timing",
    )
    a = ap.parse_args()

    env = F18Env(a.scenario)
    wrapped = gymnasium.make("nnfc_gym/F18-v0", scenario=a.scenario)
    skip4 = F18Env(a.scenario, frame_skip=4)
    steps = min(a.steps, env.max_episode_steps - 1)
    timers = _timers(env, wrapped, skip4, steps)
    if a.count:
        _count(timers, a.count)
        return
    best = dict.fromkeys(timers, 0.0)
    for _ in range(a.repeats):  # alternate the loops; keep each one's best rate
        for key, run in timers.items():
            n, cpu_s = run()
            best[key] = max(best[key], n / cpu_s)
    _report(best, env, a, steps)


if __name__ == "__main__":
    main()
