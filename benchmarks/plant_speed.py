"""Plant steps per second over raw ``FGFDMExec.run()`` steps per second, in one run.

Both fly the same model at the same dt from the same trimmed state: the raw loop only calls
``fdm.run()``; the plant loop calls ``F18Plant.step`` (three surface commands through cached
property nodes, the run, and the state read into a numpy array). Target ratio >= 0.5.
Times are this process's CPU time (``time.process_time``), so other load on the machine
moves them less than wall time would.

    python benchmarks/plant_speed.py [--steps 20000] [--repeats 5]
"""

from __future__ import annotations

import argparse
import time

from nnfc_gym.plant import F18Plant


def best_rate(fn, steps: int, repeats: int) -> float:
    best = 0.0
    for _ in range(repeats):
        t = time.process_time()
        fn(steps)
        best = max(best, steps / (time.process_time() - t))
    return best


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args()
    plant = F18Plant()
    trim = plant.reset(0.6, 10000.0)
    d = trim.stabilator_deg

    def raw(n: int) -> None:
        plant.reset(0.6, 10000.0)
        run = plant.fdm.run
        for _ in range(n):
            run()

    def stepped(n: int) -> None:
        plant.reset(0.6, 10000.0)
        step = plant.step
        for _ in range(n):
            step(d, d, 0.0)

    r_raw = best_rate(raw, a.steps, a.repeats)
    r_plant = best_rate(stepped, a.steps, a.repeats)
    print(f"raw FGFDMExec.run(): {r_raw:10.0f} steps/s ({1e6 / r_raw:.1f} us/step)")
    print(f"F18Plant.step():     {r_plant:10.0f} steps/s ({1e6 / r_plant:.1f} us/step)")
    print(f"ratio plant/raw:     {r_plant / r_raw:10.3f}  (target >= 0.5)")


if __name__ == "__main__":
    main()
