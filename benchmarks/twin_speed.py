"""Batched-twin aircraft-steps per second beside ``F18Plant.step``, measured in one run.

The plant steps one JSBSim F/A-18 from a trim at Mach 0.6 / 10,000 ft; the twin steps N
aircraft trimmed over Mach 0.5-0.9 and 5,000-30,000 ft with held surfaces. Rates are best of
``--repeats`` in this process's CPU time (``time.process_time``, one core), so load on a
shared machine moves them less than wall time would; the ratio is of two rates measured side
by side: the plant and the twin at N = 4096 take turns in each round, so a burst of load
falls on both. BLAS is held to one thread (the kernel's small matrix products;
``OPENBLAS_NUM_THREADS``/``OMP_NUM_THREADS`` unless already set): process time would
otherwise charge a second core's BLAS thread to a one-core rate. Memory per aircraft: the
twin's state arrays plus the peak of one step's temporaries (``tracemalloc``), divided by N.

    python benchmarks/twin_speed.py [--steps-plant 5000] [--seconds 1.0] [--repeats 5]
                                    [--profile] [--sizes 1 64 1024 4096 8192]

The last line is ``twin/plant ratio at N=4096: X`` (the issue's target: >= 20, at least 10).
``--profile`` prints the top functions of a cProfile of the twin at N = 4096.

The twin's per-aircraft stages are numba functions (the ``twin`` extra, also in ``rl``). What
numba costs, measured on the 2-core CI-sized machine: numba 0.68 + llvmlite 0.50 are 3.8 +
59.7 MB of wheels, 35 + 173 MB installed; the first process after an install compiles every
stage once, about 20 s of CPU (23 s wall at load 5), and writes the result beside the sources
(``cache=True``); every later process loads it, and its first ``F18Twin`` + trim + step takes
0.7-1.3 s (the trim table's 0.4 s included). ``import numba`` adds about 0.5 s to importing
``nnfc_gym.twin``. The rates below are measured after the compile (a warm-up step).
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):  # before numpy loads its BLAS
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import cProfile  # noqa: E402
import pstats  # noqa: E402
import time  # noqa: E402
import tracemalloc  # noqa: E402

import numpy as np  # noqa: E402

from nnfc_gym.plant import F18Plant  # noqa: E402
from nnfc_gym.twin import F18Twin  # noqa: E402

SIZES = (1, 64, 1024, 4096, 8192)


def plant_timer(steps: int):
    """A function timing ``steps`` calls of ``F18Plant.step``: returns steps per CPU second."""
    plant = F18Plant()
    d = plant.reset(0.6, 10_000.0).stabilator_deg

    def run() -> float:
        plant.reset(0.6, 10_000.0)
        t = time.process_time()
        for _ in range(steps):
            plant.step(d, d, 0.0)
        return steps / (time.process_time() - t)

    return run


def trimmed_twin(n: int) -> tuple[F18Twin, np.ndarray]:
    twin = F18Twin(n)
    t = twin.trim(mach=np.linspace(0.5, 0.9, n), altitude_ft=np.linspace(5_000, 30_000, n))
    s = t["stabilator_deg"]
    return twin, np.stack([s, s, np.zeros(n)])


def twin_timer(n: int, seconds: float):
    """A function timing about ``seconds`` of CPU of ``F18Twin.step`` at ``n`` aircraft:
    returns aircraft-steps per CPU second."""
    twin, cmd = trimmed_twin(n)
    t = time.process_time()
    twin.step(cmd)  # warm-up (and the compiled stages' first call)
    steps = max(3, int(seconds / max(time.process_time() - t, 1e-6)))

    def run() -> float:
        t = time.process_time()
        for _ in range(steps):
            twin.step(cmd)
        return n * steps / (time.process_time() - t)

    return run


def best_interleaved(timers, repeats: int) -> list[float]:
    """The best rate of each timer over ``repeats`` rounds, the timers taking turns in each
    round, so on a shared machine a burst of load falls on all of them alike."""
    best = [0.0] * len(timers)
    for _ in range(repeats):
        for k, run in enumerate(timers):
            best[k] = max(best[k], run())
    return best


def bytes_per_aircraft(n: int = 4096) -> tuple[float, float]:
    """(state arrays, peak of one step's temporaries) in bytes per aircraft."""
    twin, cmd = trimmed_twin(n)
    state = sum(v.nbytes for v in vars(twin).values() if isinstance(v, np.ndarray))
    state += sum(v.nbytes for v in twin.report.values())
    state += sum(a.nbytes for s in (twin.act, twin.pla_state) for a in vars(s).values())
    tracemalloc.start()
    twin.step(cmd)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return state / n, peak / n


def profile(n: int = 4096, steps: int = 20) -> None:
    twin, cmd = trimmed_twin(n)
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(steps):
        twin.step(cmd)
    prof.disable()
    pstats.Stats(prof).sort_stats("tottime").print_stats(12)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps-plant", type=int, default=5000)
    ap.add_argument("--seconds", type=float, default=1.0, help="CPU seconds per twin size")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--sizes", type=int, nargs="+", default=list(SIZES),
                    help="twin sizes (4096 is always measured: the last line's)")  # fmt: skip
    a = ap.parse_args()
    # the ratio's two rates are timed in turns, round by round (best of --repeats each)
    r_plant, r_ratio = best_interleaved(
        [plant_timer(a.steps_plant), twin_timer(4096, a.seconds)], a.repeats
    )
    print(f"F18Plant.step:       {r_plant:12.0f} steps/s ({1e6 / r_plant:.1f} us/step)")
    rates = {4096: r_ratio}
    for n in sorted(set(a.sizes) | {4096}):
        if n != 4096:
            rates[n] = best_interleaved([twin_timer(n, a.seconds)], a.repeats)[0]
        us = 1e6 / rates[n]
        print(f"F18Twin.step N={n:5d}: {rates[n]:12.0f} aircraft-steps/s "
              f"({us:.2f} us per aircraft, x{rates[n] / r_plant:.1f} the plant)")  # fmt: skip
    state, peak = bytes_per_aircraft()
    print(f"memory per aircraft: {state:.0f} B of state + {peak:.0f} B peak step temporaries")
    if a.profile:
        profile()
    print(f"twin/plant ratio at N=4096: {rates[4096] / r_plant:.1f}")


if __name__ == "__main__":
    main()
