"""The comparison table of README.md and docs/baselines.md, from an ``nnfc-bench run`` results.json.

    python tools/baselines_table.py docs/baselines/results.json

Columns: runs that flew to the end (``stable``) out of all; the paper's high-g turn (roll-phase
RMS roll-rate error in deg/s, the same from 0.8 s after the roll command's step, i.e. without
the designed rise: ``nnfc_gym.metrics.settled_mask``; RMS nz error in g, nz overshoot in %, nz
1% settling time in s, max abs sideslip in deg); RMS nz error under the 30% left-stabilator loss
(g); max abs sideslip with the stuck rudder (deg); RMS nz error in turbulence (g); the median of
the per-run mean policy time per step (us, measured inside the bench); and the runs that
departed, with their end reasons. Agents appear in the order of the results file.
"""

from __future__ import annotations

import json
import statistics
import sys
from pathlib import Path


def _fmt(v: float | None, digits: int = 3) -> str:
    if v is None:
        return "-"
    return f"{v:.{digits}g}"


def table(doc: dict) -> str:
    """The Markdown table (header, rule, one row per agent)."""
    by = {(r["agent"], r["scenario"]): r["metrics"] for r in doc["runs"]}
    agents = list(dict.fromkeys(r["agent"] for r in doc["runs"]))
    cols = [
        "agent",
        "stable runs",
        "high-g-turn: RMS p err in roll (deg/s)",
        "same, settled (deg/s)",
        "RMS nz err (g)",
        "nz overshoot (%)",
        "nz 1% settling (s)",
        "max abs beta (deg)",
        "left-stab-loss-30: RMS nz err (g)",
        "stuck-rudder: max abs beta (deg)",
        "turbulence: RMS nz err (g)",
        "policy us/step (median)",
        "departures",
    ]
    lines = ["| " + " | ".join(cols) + " |", "| " + " | ".join("---" for _ in cols) + " |"]
    for a in agents:
        runs = [(s, m) for (ag, s), m in by.items() if ag == a]
        stable = sum(bool(m["stable"]) for _, m in runs)
        hg = by.get((a, "high-g-turn"), {})
        loss = by.get((a, "left-stab-loss-30"), {})
        stuck = by.get((a, "stuck-rudder"), {})
        turb = by.get((a, "turbulence"), {})
        us = [m["policy_us_per_step"] for _, m in runs if m.get("policy_us_per_step") is not None]
        dep = [f"{s} ({m['end_reason']})" for s, m in runs if not m["stable"]]
        row = [
            a,
            f"{stable}/{len(runs)}",
            _fmt(hg.get("rms_p_error_roll_deg_s")),
            _fmt(hg.get("rms_p_error_roll_settled_deg_s")),
            _fmt(hg.get("rms_nz_error_g")),
            _fmt(hg.get("nz_overshoot_pct"), 2),
            _fmt(hg.get("nz_settling_time_s")),
            _fmt(hg.get("max_abs_beta_deg"), 2),
            _fmt(loss.get("rms_nz_error_g")),
            _fmt(stuck.get("max_abs_beta_deg"), 2),
            _fmt(turb.get("rms_nz_error_g")),
            _fmt(statistics.median(us) if us else None, 3),
            "; ".join(dep) or "-",
        ]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    args = sys.argv[1:] if argv is None else argv
    path = Path(args[0] if args else "docs/baselines/results.json")
    print(table(json.loads(path.read_text())))


if __name__ == "__main__":
    main()
