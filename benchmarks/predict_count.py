"""Instructions (or CPU microseconds) per ``predict`` of one agent, on recorded observations.

The agent flies ``high-g-turn`` in the env for ``--warmup`` + ``--calls`` steps (so NN2 and the
monitors see the maneuver's inputs); a fresh agent then replays those observations, the first
``--warmup`` untimed, the next ``--calls`` measured. The diagnostics-only exact inversion
alongside NN1 is off (``exact_alongside=False``), as in ``benchmarks/policy_speed.py``.
Instruction counts do not move with the machine's load, so they compare two commits on a shared
machine:

    python benchmarks/predict_count.py --count [--agent nn1+nn2]

runs this script again under ``valgrind --tool=callgrind --instr-atstart=no``, switches the
instrumentation on around the measured calls only (``callgrind_control -i on/off``) and prints
the instructions per call from the "Collected" total valgrind reports at exit (about 0.5 M of
it, 1 k per call at 500 calls, is the switching itself). Needs valgrind. Without ``--count``
it prints the best CPU time (``time.process_time``) per call over ``--repeats`` replays.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time

import gymnasium as gym
import numpy as np

import agents
import nnfc_gym  # noqa: F401  (registers the env)
from nnfc_gym.units import DEFAULT_DT_S


def _make(name: str):
    return agents.make(name, dt_s=DEFAULT_DT_S, exact_alongside=False)


def record_observations(name: str, n: int) -> list[np.ndarray]:
    """The first ``n`` observations of agent ``name`` flying ``high-g-turn`` (seed 0)."""
    env = gym.make("nnfc_gym/F18-v0", scenario="high-g-turn").unwrapped
    agent = _make(name)
    obs, _ = env.reset(seed=0)
    out = []
    for _ in range(n):
        out.append(obs)
        a, _ = agent.predict(obs)
        obs, _, term, trunc, _ = env.step(a)
        if term or trunc:
            raise RuntimeError(f"{name} ended high-g-turn within {len(out)} steps")
    return out


def _switch(state: str) -> None:
    """callgrind's instrumentation ``on`` or ``off`` for this process."""
    cmd = ["callgrind_control", "-i", state, str(os.getpid())]
    subprocess.run(cmd, check=True, capture_output=True)


def replay(name: str, observations: list[np.ndarray], warmup: int, count: bool) -> float:
    """A fresh agent over ``observations``: CPU seconds of the calls after ``warmup`` (with
    ``count``, callgrind's instrumentation on around them instead, and 0.0)."""
    agent = _make(name)
    for o in observations[:warmup]:
        agent.predict(o)
    if count:
        _switch("on")
    t = time.process_time()
    for o in observations[warmup:]:
        agent.predict(o)
    t = time.process_time() - t
    if count:
        _switch("off")
        return 0.0
    return t


def count_under_callgrind(args: list[str]) -> int:
    """This script's replay under callgrind (``args``: its options): the instructions counted."""
    cmd = ["valgrind", "--tool=callgrind", "--instr-atstart=no", "--callgrind-out-file=/dev/null",
           sys.executable, os.path.abspath(__file__), *args, "--counted"]  # fmt: skip
    run = subprocess.run(cmd, capture_output=True, text=True)
    found = re.search(r"Collected\s*:\s*(\d+)", run.stderr)
    if run.returncode != 0 or found is None:
        raise RuntimeError(f"callgrind run failed ({run.returncode}):\n{run.stderr[-2000:]}")
    return int(found.group(1))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--agent", default="nn1+nn2")
    ap.add_argument("--calls", type=int, default=500, help="measured predicts")
    ap.add_argument("--warmup", type=int, default=100, help="predicts before them")
    ap.add_argument("--repeats", type=int, default=5, help="timed replays (best kept)")
    ap.add_argument("--count", action="store_true", help="instructions (callgrind), not time")
    ap.add_argument("--counted", action="store_true", help=argparse.SUPPRESS)  # the inner run
    a = ap.parse_args()
    if a.count:
        opts = ["--agent", a.agent, "--calls", str(a.calls), "--warmup", str(a.warmup)]
        n = count_under_callgrind(opts)
        print(f"{a.agent}: {n / a.calls / 1e3:.1f} k instructions per predict "
              f"({n:,} over {a.calls} calls, callgrind)")  # fmt: skip
        return
    obs = record_observations(a.agent, a.warmup + a.calls)
    if a.counted:
        replay(a.agent, obs, a.warmup, count=True)
        return
    best = min(replay(a.agent, obs, a.warmup, count=False) for _ in range(a.repeats))
    print(f"{a.agent}: {best / a.calls * 1e6:.1f} us per predict (best of {a.repeats})")


if __name__ == "__main__":
    main()
