"""``nnfc-bench``: run agents on scenarios, list them, reproduce the paper.

    nnfc-bench run --agents nn1,nn1+nn2,ndi --scenarios high-g-turn,high-g-turn-grid --out DIR
    nnfc-bench run --agents nn1,ppo:runs/ppo --scenario-file my.toml --out DIR --seeds 5
    nnfc-bench run --agents ndi,ppo --scenarios high-g-turn,turbulence --seeds 5 \
        --deterministic-once --out DIR   # high-g-turn once, turbulence at seeds 0-4
    nnfc-bench list
    nnfc-bench paper --out DIR [--quick] [--report docs/paper-reproduction.md]

Outputs in DIR: results.json, results.csv, summary.md, runs/*.npz (time histories),
figures/*.png, and for ``paper`` paper-reproduction.md. A run writes into a fresh folder beside
DIR (``DIR.partial-*``) and replaces DIR as a whole only when every run has finished (so DIR
must be empty, new, or an earlier bench output: anything else in it is refused); an
interrupted run leaves DIR (and ``--report``) as they were and says where its partial results
are; ``--resume`` keeps the finished runs of DIR and of its partial folders and flies only the
rest. Exit codes: 0 done, 1 done but some run failed with an error (not a departure: an
exception, e.g. an untrimmable start; one line per failed run on stderr), 2 bad arguments,
scenario files or outputs (nothing is written), 130 interrupted.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import os
import platform
import shlex
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import nnfc_gym
import scenarios
from nnfc_gym.bench import campaign, registry
from nnfc_gym.bench import figures as figs
from nnfc_gym.bench import hq as bench_hq
from nnfc_gym.bench import report as rep
from nnfc_gym.bench.runner import (
    PLANTS,
    Progress,
    RunResult,
    RunSpec,
    is_error,
    pool_size,
    run_all,
    run_stem,
)
from nnfc_gym.bench.staging import OutputError, Staging, check_replaceable, check_writable

__all__ = ["PAPER_FIGURES", "PAPER_FULL", "PAPER_QUICK", "UsageError", "main", "parse_seeds"]

PAPER_AGENTS = ("nn1", "nn1+nn2", "ndi", "nn1-nominal", "nn1-nominal+nn2")
PAPER_FULL: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("high-g-turn-grid", (*PAPER_AGENTS, "ndi+nn2")),  # Figs. 8-9 (+ the floor)
    ("high-g-turn", PAPER_AGENTS),  # Fig. 10
    ("high-g-turn-outside", PAPER_AGENTS),  # Fig. 11
    ("left-stab-loss-30", PAPER_AGENTS),  # Fig. 12
)
"""(scenario, agents) of ``nnfc-bench paper``."""
PAPER_QUICK: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("high-g-turn", PAPER_AGENTS),
    ("high-g-turn-outside", ("nn1", "nn1+nn2", "nn1-nominal", "nn1-nominal+nn2")),
    ("left-stab-loss-30", ("nn1", "nn1+nn2")),
)
"""(scenario, agents) of ``nnfc-bench paper --quick`` (no grid; ndi only on high-g-turn)."""
PAPER_FIGURES: dict[str, str] = {
    "high-g-turn-grid (Figs. 8-9)": "Figs. 8-9: inversion error over the grid",
    "high-g-turn": "Fig. 10: high-g turn inside NN1's envelope",
    "high-g-turn-outside": "Fig. 11: high-g turn above NN1's Mach range (from Mach 1.3)",
    "left-stab-loss-30": "Fig. 12: 30 % left-stabilator loss",
}
"""Figures linked from the paper report (figure label -> caption); the rest stay in OUT."""
MAX_SEEDS = 10_000
"""The most seeds one ``--seeds`` may ask for."""


class UsageError(Exception):
    """A bad argument, scenario or output: reported on stderr, exit code 2, nothing written."""


# ----------------------------------------------------------------------------- arguments
def _default_workers() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


def _int_at_least(lowest: int):
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected an integer >= {lowest}, got {text!r}"
            ) from None
        if v < lowest:
            raise argparse.ArgumentTypeError(f"expected an integer >= {lowest}, got {text!r}")
        return v

    return parse


def parse_seeds(text: str) -> list[int]:
    """``--seeds``: a count ``N`` (seeds 0 .. N-1) or an inclusive range ``A-B`` (A <= B,
    both >= 0); at most :data:`MAX_SEEDS` seeds."""
    a, sep, b = text.partition("-")
    try:
        lo, hi = (int(a), int(b)) if sep else (0, int(a) - 1)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a count N or a range A-B of seeds >= 0, got {text!r}"
        ) from None
    if lo < 0 or hi < lo:
        raise argparse.ArgumentTypeError(
            f"expected a count N >= 1 or a range A-B with 0 <= A <= B, got {text!r}"
        )
    if hi - lo + 1 > MAX_SEEDS:
        raise argparse.ArgumentTypeError(f"at most {MAX_SEEDS} seeds, got {text!r}")
    return list(range(lo, hi + 1))


def _common(sp: argparse.ArgumentParser) -> None:
    sp.add_argument("--out", required=True, type=Path, help="output folder")
    seeds = sp.add_mutually_exclusive_group()
    seeds.add_argument(
        "--seed", type=_int_at_least(0), default=None, help="reset seed of every run (0)"
    )
    seeds.add_argument(
        "--seeds",
        type=parse_seeds,
        default=None,
        metavar="N|A-B",
        help="fly every run with each of N seeds (0..N-1) or the seeds A..B; the summary "
        "gives per-agent means and 95%% intervals",
    )
    sp.add_argument(
        "--workers",
        type=_int_at_least(1),
        default=_default_workers(),
        help="parallel worker processes (default: all cores; never more than the runs)",
    )
    sp.add_argument(
        "--resume",
        action="store_true",
        help="keep the finished runs in OUT (and its interrupted OUT.partial-* folders) and "
        "fly only the others",
    )
    sp.add_argument("--quiet", action="store_true", help="no progress bar, only errors")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="nnfc-bench",
        description="Benchmark flight-control agents on nnfc-gym scenarios "
        "(Kim & Calise 1997, F/A-18 on JSBSim).",
    )
    p.add_argument("--version", action="version", version=f"nnfc-bench {nnfc_gym.__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="{run,list,paper,hq,campaign}")
    r = sub.add_parser("run", help="run agents on scenarios")
    r.add_argument(
        "--agents",
        default=",".join(PAPER_AGENTS),
        help="comma-separated agent names, or NAME:PATH for a trained model (e.g. "
        "ppo:runs/ppo, an nnfc-train output) (default: %(default)s)",
    )
    r.add_argument(
        "--trust-model",
        action="store_true",
        help="allow NAME:PATH to load a Stable-Baselines3 zip, which runs code stored in it "
        "(only for files from a source you trust; safe weights need no trust)",
    )
    r.add_argument(
        "--scenarios",
        default="",
        help="comma-separated scenario ids (grids expand into their members)",
    )
    r.add_argument(
        "--scenario-file",
        action="append",
        default=[],
        type=Path,
        metavar="PATH",
        help="a scenario TOML file (repeatable)",
    )
    r.add_argument(
        "--plant",
        choices=PLANTS,
        default="jsbsim",
        help="what flies the runs: jsbsim (the reference) or twin (the batched numpy twin "
        "of nnfc_gym.twin, one aircraft per run) (default: %(default)s)",
    )
    r.add_argument(
        "--deterministic-once",
        action="store_true",
        help="with --seeds: fly a scenario no seed changes (fixed start and commands, no "
        "turbulence, no sensor noise: scenarios.Scenario.depends_on_seed) only at the first "
        "seed, so one command covers deterministic and stochastic scenarios",
    )
    _common(r)
    sub.add_parser("list", help="list agents and scenarios")
    pp = sub.add_parser("paper", help="reproduce the paper's Sec. IV (Figs. 8-12)")
    pp.add_argument(
        "--quick",
        action="store_true",
        help="a subset: high-g-turn (all five paper agents), high-g-turn-outside (the four "
        "NN1 agents) and left-stab-loss-30 (nn1, nn1+nn2); no grid",
    )
    pp.add_argument(
        "--report",
        type=Path,
        default=None,
        help="also write the report here (it is always written to OUT/paper-reproduction.md)",
    )
    _common(pp)
    bench_hq.add_parser(sub)
    campaign.add_campaign_parser(sub)
    return p


def _split(text: str) -> list[str]:
    return [s.strip() for s in text.split(",") if s.strip()]


# ----------------------------------------------------------------------------- the plan
@dataclass(frozen=True)
class AgentChoice:
    """An agent as given on the command line: its label in the results, the registry name
    and the options it is built with (``NAME:PATH`` adds ``path``, and ``trusted``)."""

    label: str
    factory: str
    options: tuple[tuple[str, Any], ...] = ()


def _check_agents(names: Sequence[str], *, trust: bool = False) -> list[AgentChoice]:
    """The agents named (``NAME`` or ``NAME:PATH``), each checked against the registry; a
    ``NAME:PATH`` agent is built once here so that a bad path fails before any run."""
    if not names:
        raise UsageError("no agents given (--agents)")
    known = [n for n, _ in registry.available()]
    out = []
    for text in dict.fromkeys(names):
        name, sep, path = text.partition(":")
        if name not in known:
            raise UsageError(f"unknown agent {name!r}; available: {', '.join(known)}")
        if not sep:
            out.append(AgentChoice(text, name))
            continue
        if not path or not Path(path).exists():
            raise UsageError(f"agent {text!r}: no model at {path!r}")
        options: tuple[tuple[str, Any], ...] = (("path", path),)
        if trust:
            options += (("trusted", True),)
        try:
            registry.make(name, **dict(options))
        except Exception as exc:
            raise UsageError(f"agent {text!r}: {type(exc).__name__}: {exc}") from None
        out.append(AgentChoice(text, name, options))
    return out


def _load_scenarios(ids: Sequence[str], files: Sequence[Path]) -> list[Any]:
    """Every concrete scenario to fly (grids expanded), validated; ids must be unique."""
    out: dict[str, Any] = {}
    where: dict[str, str] = {}
    sources: list[tuple[str, Any]] = []
    try:
        for sid in ids:
            sources.append((f"scenario '{sid}'", scenarios.load(sid)))
        for f in files:
            if f.is_dir():
                raise scenarios.ScenarioError("is a folder, not a scenario file", file=str(f))
            sources.append((f"file {f}", scenarios.load_file(f)))
    except scenarios.ScenarioError as exc:
        raise UsageError(str(exc)) from None
    for origin, sc in sources:
        for member in scenarios.expand(sc):
            prev = out.get(member.id)
            if prev is not None:
                if prev == member:
                    continue
                raise UsageError(
                    f"duplicate scenario id '{member.id}' from {origin} and {where[member.id]}"
                )
            out[member.id] = member
            where[member.id] = origin
    if not out:
        raise UsageError("no scenarios given (--scenarios and/or --scenario-file)")
    return list(out.values())


@dataclass
class Plan:
    """What one command flies and where it writes."""

    specs: list[RunSpec]
    out: Path
    seeds: list[int]
    workers: int
    paper: bool = False
    report: Path | None = None
    resume: bool = False
    quiet: bool = False
    command: str = ""
    agent_labels: list[str] = field(default_factory=list)


def _plan(args: argparse.Namespace, command: str) -> Plan:
    """The runs of a ``run`` or ``paper`` command, every input checked."""
    args.out = args.out.absolute()  # OUT.partial-* sits beside it, also for "."
    if args.out.exists() and not args.out.is_dir():
        raise UsageError(f"--out {args.out} exists and is not a folder")
    seeds = args.seeds if args.seeds is not None else [0 if args.seed is None else args.seed]
    if args.command == "run":
        choices = _check_agents(_split(args.agents), trust=args.trust_model)
        scs = _load_scenarios(_split(args.scenarios), args.scenario_file)
        table = [(sc, choices) for sc in scs]
        report = None
    else:
        table = []
        for sid, names in PAPER_QUICK if args.quick else PAPER_FULL:
            table += [(sc, _check_agents(names)) for sc in _load_scenarios([sid], [])]
        report = args.report
    plant = getattr(args, "plant", "jsbsim")
    once = getattr(args, "deterministic_once", False)
    specs = [
        RunSpec(a.label, sc, seed, factory=a.factory, options=a.options, plant=plant)
        for sc, choices in table
        for a in choices
        for seed in (seeds if sc.depends_on_seed or not once else seeds[:1])
    ]
    check_writable(args.out, "--out")
    check_replaceable(args.out)
    if report is not None:
        check_writable(report, "--report")
    labels = list(dict.fromkeys(s.agent for s in specs))
    return Plan(
        specs, args.out, seeds, pool_size(specs, args.workers),
        paper=args.command == "paper", report=report, resume=args.resume, quiet=args.quiet,
        command=command, agent_labels=labels,
    )  # fmt: skip


# ----------------------------------------------------------------------------- running
def _meta(plan: Plan, wall: float, done: int, interrupted: bool) -> dict[str, Any]:
    seed_meta: dict[str, Any] = {"seed": plan.seeds[0]} if len(plan.seeds) == 1 else {}
    return {
        "version": nnfc_gym.__version__,
        "command": plan.command,
        "date": _dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "wall_time_s": round(wall, 3),
        "workers": plan.workers,
        **seed_meta,
        "seeds": plan.seeds,
        "plant": plan.specs[0].plant if plan.specs else "jsbsim",
        "runs_total": len(plan.specs),
        "runs_done": done,
        "interrupted": interrupted,
        "agents": {a: _agent_info(a, plan) for a in plan.agent_labels},
    }


def _agent_info(label: str, plan: Plan) -> dict[str, Any]:
    spec = next(s for s in plan.specs if s.agent == label)
    # a NAME:PATH agent is not the provider's own NAME: the name's facts do not describe it
    return {} if spec.options else registry.info(spec.factory)


def _write_outputs(folder: Path, plan: Plan, doc: dict[str, Any]) -> tuple[dict, dict]:
    """results.*, figures and (paper) the report into ``folder``; (written doc, figures)."""
    doc = rep.write_results(folder, doc)
    made = figs.make_figures(folder, doc)
    if plan.paper:
        path = folder / "paper-reproduction.md"
        rep.atomic_write(path, rep.paper_report(doc, figures=_figure_links(made, folder)))
    return doc, made


def _figure_links(made: dict[str, Path], where: Path) -> dict[str, str]:
    return {
        cap: os.path.relpath(made[k].resolve(), where.resolve())
        for k, cap in PAPER_FIGURES.items()
        if k in made
    }


def _finish(plan: Plan, staging: Staging, doc: dict[str, Any], made: dict) -> list[Path]:
    """Move the complete run onto OUT and write ``--report``; returns the reports written."""
    staging.commit()
    made = {k: plan.out / "figures" / p.name for k, p in made.items()}
    reports = [plan.out / "paper-reproduction.md"] if plan.paper else []
    if plan.paper and plan.report is not None:
        plan.report.parent.mkdir(parents=True, exist_ok=True)
        links = _figure_links(made, plan.report.parent)
        rep.atomic_write(plan.report, rep.paper_report(doc, figures=links))
        reports.append(plan.report)
    return reports


def _say_end(
    plan: Plan, results: list[RunResult], wall: float, where: Path, *, kept: int, stop: bool
) -> None:
    errors = [r for r in results if is_error(r.metrics)]
    for r in errors:
        print(
            f"nnfc-bench: error: run {r.agent} on {r.scenario} (seed {r.seed}) failed: "
            f"{r.metrics['end_reason']}",
            file=sys.stderr,
        )
    if plan.quiet:
        return
    n = plan.workers
    flown = f"{len(results)} flown in {wall:.1f} s, {kept} kept from earlier runs" if kept else ""
    print(
        f"nnfc-bench: {len(results) + kept}/{len(plan.specs)} runs "
        + (f"({flown}) " if kept else f"in {wall:.1f} s ")
        + f"({n} worker{'s' if n != 1 else ''})"
        + (f", {len(errors)} failed with an error" if errors else "")
        + (", interrupted" if stop else "")
        + f" -> {where}"
    )


def _execute(plan: Plan) -> int:
    """Fly the plan into a fresh folder; on success it replaces OUT. Exit code 0/1/130."""
    staging = Staging(plan.out)
    reused = staging.resume_runs(plan.specs) if plan.resume else {}
    todo = [s for s in plan.specs if run_stem(s.agent, s.scenario_id, s.seed) not in reused]

    def save(_i: int, r: RunResult) -> None:
        rep.write_npz(staging.runs_dir / f"{run_stem(r.agent, r.scenario, r.seed)}.npz", r.arrays)
        r.arrays = {}

    t0 = time.monotonic()
    progress = None if plan.quiet else Progress(len(todo), sys.stderr)
    results, interrupted = run_all(todo, workers=plan.workers, progress=progress, on_result=save)
    wall = time.monotonic() - t0
    by_stem = {**reused, **{run_stem(r.agent, r.scenario, r.seed): r.entry() for r in results if r}}
    entries = [
        e for s in plan.specs if (e := by_stem.get(run_stem(s.agent, s.scenario_id, s.seed)))
    ]
    doc = {"meta": _meta(plan, wall, len(entries), interrupted), "runs": entries}
    doc["aggregates"] = rep.aggregate(doc["runs"]) if len(plan.seeds) > 1 else []
    doc, made = _write_outputs(staging.folder, plan, doc)
    finished = [r for r in results if r is not None]
    if interrupted:
        _say_end(plan, finished, wall, staging.folder, kept=len(reused), stop=True)
        print(
            f"nnfc-bench: interrupted: {plan.out} left as it was; the partial results are in "
            f"{staging.folder} (--resume flies only the missing runs)",
            file=sys.stderr,
        )
        return 130
    reports = _finish(plan, staging, doc, made)
    _say_end(plan, finished, wall, plan.out, kept=len(reused), stop=False)
    if not plan.quiet:
        for path in reports:
            print(f"nnfc-bench: report {path}")
    return 1 if any(is_error(r.metrics) for r in finished) else 0


# ----------------------------------------------------------------------------- commands
def _cmd_list() -> int:
    ag = registry.available()
    sc = scenarios.available()
    w = max(len(n) for n, _ in [*ag, *sc])
    print("Agents:")
    for name, desc in ag:
        print(f"  {name:<{w}}  {desc}")
    print("Scenarios:")
    for sid, desc in sc:
        print(f"  {sid:<{w}}  {desc}")
        grid = scenarios.load(sid)
        if grid.is_grid:
            print(f"  {'':<{w}}    members: {', '.join(m.id for m in grid.members)}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``nnfc-bench`` / ``python -m nnfc_gym.bench``; returns the exit code."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    try:
        args = _parser().parse_args(args_list)
    except SystemExit as exc:  # --help, --version or an argparse error (already printed)
        return int(exc.code or 0)
    try:
        if args.command == "list":
            return _cmd_list()
        if args.command == "hq":
            return bench_hq.main(args)
        if args.command == "campaign":
            return campaign.campaign_from_args(args, shlex.join(["nnfc-bench", *args_list]))
        return _execute(_plan(args, shlex.join(["nnfc-bench", *args_list])))
    except (UsageError, OutputError, registry.RegistryError) as exc:
        print(f"nnfc-bench: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # a second Ctrl-C while writing the outputs (each file is whole)
        print("nnfc-bench: interrupted", file=sys.stderr)
        return 130


def console() -> None:
    """Entry point of the ``nnfc-bench`` script and ``python -m nnfc_gym.bench``.

    After a Ctrl-C the results of the finished runs are already written (each file whole);
    the process then leaves at once with ``os._exit``, because Python's exit handlers join the
    process pool's threads and can wait on a worker stopped in the middle of a JSBSim step."""
    code = main()
    if code == 130:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(130)
    raise SystemExit(code)
