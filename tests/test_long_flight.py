"""Long flights and sensor glitches of the adaptive agents (issue 13).

Item 1: each adaptive agent flies 10 simulated minutes of ``benchmarks/long_flight.py``'s repeated
level turns (60 deg bank at 2 g both ways, 70 deg at 3 g) in moderate turbulence with the shipped
sensor noise: no departure, NN2's weight norms below half the projection radius (so the
projection never acts) and the tracking of the last three minutes within 10 % of the first
three minutes'. The three agents fly in parallel processes (the flights are independent;
100k plant steps each; ndi+nn2, whose exact inversion runs the aerodynamic tables each step,
is the slowest).
Item 2: one bad sample (or five) does not bring NN2 down."""

from __future__ import annotations

import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from functools import cache
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import agents
import nnfc_gym  # noqa: F401  (registers the env)
from agents.nn2 import W_MAX_DEFAULT
from nnfc_gym.env import OBS_FIELDS

ROOT = Path(__file__).resolve().parents[1]
ADAPTIVE = ["nn1+nn2", "nn1-nominal+nn2", "ndi+nn2"]
LONG_FLIGHT_MINUTES = 10.0


def _long_flight(agent: str) -> subprocess.CompletedProcess:
    """``benchmarks/long_flight.py`` for one agent: 10 minutes at Mach 0.6, 10,000 ft, shipped
    noise. ``exact_alongside`` off: that exact inversion is a diagnostic, not in the loop."""
    cmd = [
        sys.executable, str(ROOT / "benchmarks" / "long_flight.py"), "--agents", agent,
        "--minutes", str(LONG_FLIGHT_MINUTES), "--noise", "1", "--conditions", "0.6@10000",
        "--w-bound", str(0.5 * min(W_MAX_DEFAULT)), "--options", '{"exact_alongside": false}',
    ]  # fmt: skip
    return subprocess.run(cmd, capture_output=True, text=True, timeout=1800, cwd=ROOT)


def test_adaptive_agents_fly_ten_minutes_without_departure_and_with_bounded_weights():
    """No departure, every NN2 weight norm below 1.5 (half the smallest projection radius),
    RMS tracking error over the last three full minutes within 10 % (+ a small floor) of the
    first three minutes'."""
    with ThreadPoolExecutor(len(ADAPTIVE)) as pool:
        runs = dict(zip(ADAPTIVE, pool.map(_long_flight, ADAPTIVE), strict=True))
    for name, r in runs.items():
        assert r.returncode == 0, (name, r.stdout[-3000:], r.stderr[-3000:])
        verdict = r.stdout.strip().splitlines()[-1]
        assert verdict.startswith("PASS end time_limit"), (name, verdict)
        assert f"{60 * LONG_FLIGHT_MINUTES:.0f} s simulated" in r.stdout, (name, r.stdout[-500:])


@cache  # the clean flight is the same for every spike case: fly it once per process
def _fly_with_spike(name: str, q_spike_deg_s: float, samples: int, rates: bool = False):
    env = gym.make("nnfc_gym/F18-v0", scenario="high-g-turn").unwrapped
    agent = agents.make(name).bind(env)
    obs, _ = env.reset(seed=0)
    k0 = round(5.0 / env.dt)  # 5 s into the turn
    norms = []
    while True:
        k = len(norms)
        if k0 <= k < k0 + samples:
            obs = obs.copy()
            for f in ("p_deg_s", "q_deg_s", "r_deg_s") if rates else ("q_deg_s",):
                obs[OBS_FIELDS.index(f)] = q_spike_deg_s
        a, _ = agent.predict(obs)
        norms.append(agent.nn2.weight_norms.max())
        obs, _, term, trunc, info = env.step(a)
        if term or trunc:
            return info["end_reason"], np.array(norms), k0


@pytest.mark.parametrize(("value", "samples", "rates"), [(100.0, 1, False), (300.0, 5, False),
                                                         (900.0, 1, True)])  # fmt: skip
def test_a_sensor_spike_does_not_bring_nn2_down(value, samples, rates):
    """One sample (or five) of q = 100-300 deg/s, or p = q = r = 900 deg/s, 5 s into the high-g
    turn: nn1+nn2 flies on, and the spike moves the weights by less than the normal
    adaptation of the next second does."""
    end, norms, k0 = _fly_with_spike("nn1+nn2", value, samples, rates)
    assert end == "time_limit"
    _, clean, _ = _fly_with_spike("nn1+nn2", 0.0, 0)
    jump = abs(norms[k0 + samples + 1] - clean[k0 + samples + 1])
    assert jump < 0.05 * max(clean.max(), 1e-3), (jump, clean.max())
    assert norms.max() < 2.0 * clean.max() + 0.05
