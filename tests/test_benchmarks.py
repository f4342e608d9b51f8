"""The speed benchmarks run end to end on short budgets and print what they promise (their
figures are not asserted: speed goals live in the benchmarks, not in tests)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_training_speed_prints_the_ratio_and_its_explanation():
    pytest.importorskip("stable_baselines3")
    out = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "training_speed.py"), "--steps", "1024",
         "--loop-steps", "400", "--repeats", "1", "--twin-envs", "32", "--twin-steps", "2048",
         "--vec-env", "dummy"],  # in-process envs: the same code, without 8 worker start-ups
        capture_output=True, text=True, timeout=600, check=True,
    ).stdout  # fmt: skip
    rates = {
        name: float(m.group(1))
        for name in ("trivial env", "F/A-18 env", "busy env")
        if (m := re.search(rf"^{name}:\s+(\d+) steps/s", out, re.M))
    }
    assert len(rates) == 3 and all(r > 0 for r in rates.values()), out
    ratio = float(re.search(r"ratio F/A-18 / trivial:\s+([\d.]+)", out).group(1))
    assert ratio == pytest.approx(rates["F/A-18 env"] / rates["trivial env"], abs=2e-3)
    worker_us = re.search(r"inside training .*?: ([\d.]+), ([\d.]+) us per env", out)
    assert worker_us and all(float(u) > 0 for u in worker_us.groups()), out
    assert re.search(r"0\.8 ms sleep before each step .*: [\d.]+ us", out), out
    assert ("pinned: learner on CPU" in out) or ("not pinned" in out), out
    parts = re.findall(r"^  (JSBSim|twin) .*per env step (\d+) us = SGD (\d+) \+ env (\d+) \+ "
                       r"rest of the rollout (-?\d+)", out, re.M)  # fmt: skip
    assert [p[0] for p in parts] == ["JSBSim", "twin"], out
    for _, total, *shares in parts:  # the shares add up to the whole (rounding aside)
        assert abs(sum(map(int, shares)) - int(total)) <= 2, out
    assert re.search(r"^ceiling of the ratio .*: [\d.]+$", out, re.M), out
    assert re.fullmatch(r"twin/jsbsim PPO training ratio: [\d.]+", out.strip().splitlines()[-1])


@pytest.mark.slow
def test_worker_overlap_prints_both_placements():
    pytest.importorskip("stable_baselines3")
    out = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "worker_overlap.py"), "--steps", "1024"],
        capture_output=True, text=True, timeout=600, check=True,
    ).stdout  # fmt: skip
    rows = re.findall(r"^\s*(pinned|not pinned): .*both stepping (\d+) us \((\d+)%", out, re.M)
    assert [r[0] for r in rows] == ["pinned", "not pinned"], out
    assert all(0 <= int(pct) <= 100 for _, _, pct in rows), out
