"""Soak test: many env steps over many resets on one env (one reused JSBSim instance).

Runs ``--steps`` env steps in episodes of about ``--steps / --resets`` steps (the scenario's
duration is shortened to that), with a simple fixed policy (``zero`` action by default, or
``trim``), so episodes end by departure from the envelope or by truncation. Prints resident
memory (VmRSS) after the first 100 resets and at the end, its growth, the number of
exceptions (must be 0), and whether every episode ended with a reason. Exit status 1 if not.

    python benchmarks/soak.py                              # 1e6 steps, 1,000 resets
    python benchmarks/soak.py --steps 100000 --resets 100  # shorter
"""

from __future__ import annotations

import argparse
import collections
import dataclasses
import math
import sys
import tempfile
import time
import traceback

import numpy as np

import scenarios
from nnfc_gym.env import END_REASONS, F18Env


def rss_kib() -> int:
    with open("/proc/self/status", encoding="ascii") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=1_000_000)
    ap.add_argument("--resets", type=int, default=1_000)
    ap.add_argument("--scenario", default="rl-train")
    ap.add_argument("--policy", choices=("zero", "trim"), default="zero")
    ap.add_argument("--frame-skip", type=int, default=1)
    ap.add_argument("--acmi", action="store_true", help="also write an ACMI track per episode")
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()

    base = scenarios.load(a.scenario)
    per_episode = max(1, a.steps // max(1, a.resets))
    duration = per_episode * base.dt_s * a.frame_skip
    sc = dataclasses.replace(base, duration_s=duration)
    tmp = tempfile.TemporaryDirectory() if a.acmi else None
    acmi = f"{tmp.name}/episode.acmi" if tmp else None
    env = F18Env(sc, frame_skip=a.frame_skip, acmi_path=acmi)
    plant_id = id(env.plant.fdm)

    exceptions = 0
    reasons: collections.Counter[str] = collections.Counter()
    unended = 0
    steps = resets = 0
    rss_100 = None
    rss_start = rss_kib()
    t0 = time.perf_counter()
    seed = a.seed
    zero = np.zeros(3, np.float32)
    while steps < a.steps:
        try:
            env.reset(seed=seed)
        except Exception:
            exceptions += 1
            traceback.print_exc(limit=3)
            seed += 1
            continue
        seed += 1
        resets += 1
        action = zero if a.policy == "zero" else env.trim_action
        ended = False
        while steps < a.steps:
            try:
                _, r, term, trunc, info = env.step(action)
            except Exception:
                exceptions += 1
                traceback.print_exc(limit=3)
                break
            steps += 1
            if not math.isfinite(r):
                exceptions += 1
                print(f"non-finite reward at step {steps}", file=sys.stderr)
            if term or trunc:
                reason = info["end_reason"]
                if reason not in END_REASONS:
                    unended += 1
                reasons[reason] += 1
                ended = True
                break
        if not ended and steps < a.steps:
            unended += 1
        if resets == 100:
            rss_100 = rss_kib()
    elapsed = time.perf_counter() - t0
    rss_end = rss_kib()
    env.close()
    if tmp:
        tmp.cleanup()

    reuse = id(env.plant.fdm) == plant_id
    ref = rss_100 if rss_100 is not None else rss_start
    growth = 100.0 * (rss_end - ref) / ref
    print(
        f"scenario {a.scenario} (duration {duration:.3f} s), policy {a.policy}, frame_skip "
        f"{a.frame_skip}, acmi {a.acmi}"
    )
    print(f"env steps {steps}, resets {resets}, {steps / elapsed:.0f} steps/s, {elapsed:.1f} s")
    print(
        f"RSS at start {rss_start / 1024:.1f} MiB, after 100 resets "
        + (f"{rss_100 / 1024:.1f} MiB" if rss_100 is not None else "n/a")
        + f", at end {rss_end / 1024:.1f} MiB, growth {growth:+.2f} %"
    )
    print(f"exceptions {exceptions}")
    print(f"end reasons {dict(reasons.most_common())}")
    print(
        f"every finished episode ended with a reason: {unended == 0} "
        f"(episodes {sum(reasons.values())}, the last may be cut by --steps)"
    )
    print(f"one JSBSim instance reused: {reuse}")
    return 0 if exceptions == 0 and unended == 0 and reuse else 1


if __name__ == "__main__":
    sys.exit(main())
