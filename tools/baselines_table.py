"""The comparison table of README.md and docs/baselines.md, from an ``nnfc-bench run`` results.json.

    python tools/baselines_table.py docs/baselines/results.json

The results come from ONE ``nnfc-bench run`` over every agent and scenario with ``--seeds N
--deterministic-once`` (docs/baselines.md gives the command): the scenarios no seed changes
are flown once (seed 0), the stochastic ones (randomized ``rl-train``, sensor noise,
turbulence) at each seed. Several files may still be given; their runs are taken together.

Columns: runs that flew to the end (``stable``) out of all; the paper's high-g turn (roll-phase
RMS roll-rate error in deg/s, the same from 0.8 s after the roll command's step, i.e. without
the designed rise: ``nnfc_gym.metrics.settled_mask``; RMS nz error in g, nz overshoot in %, nz
1% settling time in s, max abs sideslip in deg, nMAE in %: ``nnfc_gym.metrics.nmae_pct``);
RMS nz error under the 30% left-stabilator loss (g); max abs sideslip with the stuck rudder
(deg); RMS nz error in turbulence (g); the mean nMAE (%) over every run that flew to the end;
the median of the per-run mean policy time per step (us, measured inside the bench); and the
runs that departed, with their end reasons. Agents appear in the order of the results file.

For a learned agent, three more columns come from its training record, which the bench copies
into ``meta.agents[name].training`` (``agents.rl.policies.training_facts``): the plant and env
steps it was trained on; its training cost in hours per 1e7 env steps (the record's
``wall_time_s``, training with its evaluations and checkpoints, over its ``timesteps``, on the
record's machine: the cell names the CPU count when it is not 2); and its twin-to-JSBSim gap
(the record's ``twin_gap``: the final policy's high-g-turn nMAE on the twin minus on JSBSim, in
percentage points, written by ``nnfc-train --plant twin``, or for a policy trained on JSBSim
measured afterwards by ``agents.rl.train.measure_twin_gap``; "-" when the record has none).

A run over several seeds (``nnfc-bench run --seeds N``) gives each cell as the mean over the
seeds with its 95 % Student-t interval in brackets where the seeds differ (the bench's
``aggregates``); "stable runs" then counts every (scenario, seed) run.
"""

from __future__ import annotations

import json
import statistics
import sys
from pathlib import Path

from nnfc_gym.bench.report import mean_interval


def _fmt(v: float | None, digits: int = 3) -> str:
    if v is None:
        return "-"
    return f"{v:.{digits}g}"


def _cell(stats: dict | None, digits: int = 3) -> str:
    """Mean over seeds, with its interval when the seeds differ."""
    if stats is None or stats.get("mean") is None:
        return "-"
    lo, hi = stats.get("low"), stats.get("high")
    if lo is None or hi is None or _fmt(lo, digits) == _fmt(hi, digits):
        return _fmt(stats["mean"], digits)
    return f"{_fmt(stats['mean'], digits)} [{_fmt(lo, digits)}, {_fmt(hi, digits)}]"


def _by_scenario(doc: dict) -> dict[tuple[str, str], dict[str, dict]]:
    """(agent, scenario) -> metric -> mean over the seeds with its 95 % interval
    (:func:`nnfc_gym.bench.report.mean_interval`; one seed: the run's value)."""
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in doc["runs"]:
        groups.setdefault((r["agent"], r["scenario"]), []).append(r["metrics"])
    out = {}
    for key, runs in groups.items():
        numeric = {k for m in runs for k, v in m.items() if isinstance(v, int | float)}
        out[key] = {
            k: mean_interval([m[k] for m in runs if isinstance(m.get(k), int | float)])
            for k in numeric
        }
    return out


def _departure(run: dict, seeded: bool) -> str:
    """``scenario (end reason)``, with the seed when the results hold several."""
    seed = f" seed {run.get('seed', 0)}" if seeded else ""
    return f"{run['scenario']}{seed} ({run['metrics']['end_reason']})"


def _training_cells(facts: dict | None) -> list[str]:
    """Trained on (plant, env steps), hours per 1e7 steps, twin-to-JSBSim nMAE gap (pp)."""
    if not facts:
        return ["-", "-", "-"]
    steps = facts.get("timesteps")
    where = f"{facts.get('plant', '-')}, {steps:.2g} steps" if steps else str(facts.get("plant"))
    hours = _fmt(facts.get("hours_per_1e7_steps"))
    cpus = facts.get("cpus")
    if hours != "-" and cpus not in (None, 2):
        hours += f" ({cpus} CPUs)"
    gap = (facts.get("twin_gap") or {}).get("nmae_pct") or {}
    return [where, hours, _fmt(gap.get("difference"), 2)]


def _mean_nmae(runs: list[dict]) -> float | None:
    """Mean ``nmae_pct`` (%) over the runs that flew to the end."""
    vals = [
        r["metrics"]["nmae_pct"]
        for r in runs
        if r["metrics"]["stable"] and isinstance(r["metrics"].get("nmae_pct"), int | float)
    ]
    return statistics.fmean(vals) if vals else None


def table(doc: dict) -> str:
    """The Markdown table (header, rule, one row per agent)."""
    agg = _by_scenario(doc)
    facts = doc.get("meta", {}).get("agents", {})
    seeded = len({r.get("seed", 0) for r in doc["runs"]}) > 1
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
        "nMAE (%)",
        "left-stab-loss-30: RMS nz err (g)",
        "stuck-rudder: max abs beta (deg)",
        "turbulence: RMS nz err (g)",
        "nMAE, stable runs (%)",
        "policy us/step (median)",
        "trained on",
        "training h per 1e7 steps (2 cores)",
        "twin-JSBSim nMAE gap (pp)",
        "departures",
    ]
    lines = ["| " + " | ".join(cols) + " |", "| " + " | ".join("---" for _ in cols) + " |"]
    for a in agents:
        runs = [r for r in doc["runs"] if r["agent"] == a]
        stable = sum(bool(r["metrics"]["stable"]) for r in runs)
        hg = agg.get((a, "high-g-turn"), {})
        loss = agg.get((a, "left-stab-loss-30"), {})
        stuck = agg.get((a, "stuck-rudder"), {})
        turb = agg.get((a, "turbulence"), {})
        us = [
            r["metrics"]["policy_us_per_step"]
            for r in runs
            if r["metrics"].get("policy_us_per_step") is not None
        ]
        dep = [_departure(r, seeded) for r in runs if not r["metrics"]["stable"]]
        row = [
            a,
            f"{stable}/{len(runs)}",
            _cell(hg.get("rms_p_error_roll_deg_s")),
            _cell(hg.get("rms_p_error_roll_settled_deg_s")),
            _cell(hg.get("rms_nz_error_g")),
            _cell(hg.get("nz_overshoot_pct"), 2),
            _cell(hg.get("nz_settling_time_s")),
            _cell(hg.get("max_abs_beta_deg"), 2),
            _cell(hg.get("nmae_pct")),
            _cell(loss.get("rms_nz_error_g")),
            _cell(stuck.get("max_abs_beta_deg"), 2),
            _cell(turb.get("rms_nz_error_g")),
            _fmt(_mean_nmae(runs)),
            _fmt(statistics.median(us) if us else None, 3),
            *_training_cells((facts.get(a) or {}).get("training")),
            "; ".join(dep) or "-",
        ]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Print the table of a results.json (default ``docs/baselines/results.json``), or of
    several taken together."""
    args = sys.argv[1:] if argv is None else argv
    paths = [Path(a) for a in args] or [Path("docs/baselines/results.json")]
    docs = [json.loads(p.read_text()) for p in paths]
    runs = [r for d in docs for r in d["runs"]]
    agents: dict[str, dict] = {}
    for d in docs:  # each agent's facts, from the first file that has any
        for name, info in d.get("meta", {}).get("agents", {}).items():
            agents[name] = agents.get(name) or info
    print(table({"meta": {"agents": agents}, "runs": runs}))


if __name__ == "__main__":
    main()
