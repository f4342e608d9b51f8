"""Plant demo: trim the F/A-18 at Mach 0.6 / 10,000 ft and fly it.

``python -m nnfc_gym.plant.demo`` (or ``nnfc-plant-demo``) trims level flight, holds it for 5 s
with the trimmed controls, then goes to full afterburner under a simple flight-path hold and
prints the state every 5 s until Mach 1.0 or 40 s.
"""

from __future__ import annotations

import argparse
import time

from nnfc_gym.plant import STATE_INDEX as I
from nnfc_gym.plant import F18Plant


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mach", type=float, default=0.6)
    ap.add_argument("--altitude-ft", type=float, default=10_000.0)
    args = ap.parse_args(argv)
    plant = F18Plant()
    t0 = time.perf_counter()
    trim = plant.reset(args.mach, args.altitude_ft)
    print(
        f"trim at Mach {trim.mach:g}, {trim.altitude_ft:,.0f} ft: alpha {trim.alpha_deg:.2f} deg, "
        f"stabilator {trim.stabilator_deg:.2f} deg, throttle {trim.throttle:.3f}"
    )
    print(
        f"{'t_s':>6} {'mach':>6} {'alt_ft':>8} {'alpha':>6} {'nz_g':>6} {'stab':>6} {'thrust':>7}"
    )
    x = plant.state_array()
    steps = round(45.0 / plant.dt_s)
    every = round(5.0 / plant.dt_s)
    for k in range(steps + 1):
        if k % every == 0:
            print(
                f"{x[I['time_s']]:6.1f} {x[I['mach']]:6.3f} {x[I['altitude_ft']]:8.0f} "
                f"{x[I['alpha_deg']]:6.2f} {x[I['nz_g']]:6.3f} {x[I['left_stab_deg']]:6.2f} "
                f"{x[I['thrust_lbf']]:7.0f}"
            )
        if x[I["mach"]] >= 1.0:
            print(f"Mach 1.0 at t = {x[I['time_s']]:.1f} s")
            break
        if x[I["time_s"]] < 5.0:
            x = plant.step(trim.stabilator_deg, trim.stabilator_deg, 0.0)
        else:  # full afterburner, flight-path hold (deg per deg, deg per deg/s)
            d = trim.stabilator_deg + 2.0 * x[I["gamma_deg"]] + 0.8 * x[I["q_deg_s"]]
            x = plant.step(d, d, 0.0, throttle=1.0)
    print(f"wall time {time.perf_counter() - t0:.2f} s")


if __name__ == "__main__":
    main()
