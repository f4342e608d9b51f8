"""Fly one agent on one scenario and score it; run many in a process pool with a progress bar.

:func:`run_one` is the unit of work (it never raises for a failing run: the error becomes the
run's ``end_reason``); :func:`run_all` runs a list of :class:`RunSpec` in-process or in a
``ProcessPoolExecutor`` (``forkserver``/``spawn`` context, each worker builds its own env and
agent), reports progress on stderr and stops cleanly on Ctrl-C, keeping finished runs.
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import multiprocessing
import signal
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, TextIO

import numpy as np

import scenarios
from nnfc_gym.metrics import (
    OUTER_SETTLE_S,
    first_order_step_metrics,
    rms,
    settled_mask,
    surface_rates_deg_s,
)
from nnfc_gym.plant import SURFACE_LIMITS_DEG

__all__ = [
    "METRIC_KEYS",
    "Progress",
    "RunResult",
    "RunSpec",
    "compute_metrics",
    "run_all",
    "run_one",
    "run_stem",
]

METRIC_KEYS: tuple[str, ...] = (
    "stable",
    "end_reason",
    "duration_s",
    "rms_p_error_deg_s",
    "rms_p_error_roll_deg_s",
    "rms_p_error_roll_settled_deg_s",
    "rms_nz_error_g",
    "max_abs_beta_deg",
    "nz_overshoot_pct",
    "nz_settling_time_s",
    "rms_left_stab_inversion_error_deg",
    "rms_left_stab_inversion_error_settled_deg",
    "rms_surface_rate_deg_s",
    "max_mach",
    "final_mach",
    "policy_us_per_step",
)
"""Keys of every run's ``metrics`` (values ``None`` where not applicable or not finite):
``stable`` (ended by the ``time_limit`` truncation), ``end_reason`` (the env's, or ``error: ...``),
``duration_s`` (s flown), RMS errors command minus response over the run (``rms_p_error_roll``:
while ``|p_cmd| > 0``; ``rms_p_error_roll_settled``: the same from
``nnfc_gym.metrics.INNER_SETTLE_S`` = 0.8 s after each change of the roll command, i.e. without the
designed rise to the step), ``max_abs_beta_deg``, ``nz_overshoot_pct`` / ``nz_settling_time_s``
(largest nz command step, 1 % band; settling ``None`` when not settled within the step's
window), ``rms_left_stab_inversion_error_deg`` (applied left-stabilator command minus the
agent's ``exact_deflections_deg[0]`` clipped to the travel; ``..._settled_deg``: the same over
the agent steps at least ``nnfc_gym.metrics.OUTER_SETTLE_S`` = 2.4 s after the last change of
any command, the persistent part of the error), ``rms_surface_rate_deg_s`` (all
three surface position rates), ``max_mach``, ``final_mach``, ``policy_us_per_step`` (mean wall
time of ``predict``, us)."""

_DIAG_KEYS = ("deflections_deg", "exact_deflections_deg", "u_ad", "nn2_weight_norms")
"""Agent diagnostics recorded per step (3-vectors; NaN where the agent gives ``None``)."""


@dataclass(frozen=True)
class RunSpec:
    """One run: agent name, a concrete (non-grid) scenario and the reset seed."""

    agent: str
    scenario: scenarios.Scenario
    seed: int = 0

    @property
    def scenario_id(self) -> str:
        return self.scenario.id


@dataclass
class RunResult:
    """What a run produced: the results.json entry and the time histories for the npz."""

    agent: str
    scenario: str
    seed: int
    metrics: dict[str, Any]
    initial: dict[str, float | None]
    grid: str | None
    arrays: dict[str, np.ndarray] = field(default_factory=dict)

    def entry(self) -> dict[str, Any]:
        """The ``runs`` entry of results.json."""
        return {
            "agent": self.agent,
            "scenario": self.scenario,
            "seed": self.seed,
            "grid": self.grid,
            "initial": self.initial,
            "metrics": self.metrics,
        }


def run_stem(agent: str, scenario_id: str, seed: int) -> str:
    """File stem of a run's time history: ``<agent>__<scenario, / -> _>__s<seed>``."""
    return f"{agent}__{scenario_id.replace('/', '_')}__s{seed}"


def _finite(x: Any) -> float | None:
    """``float(x)`` or ``None`` when it is missing or not finite."""
    if x is None:
        return None
    v = float(x)
    return v if math.isfinite(v) else None


def _vec3(x: Any) -> np.ndarray:
    if x is None:
        return np.full(3, np.nan)
    a = np.asarray(x, dtype=float).ravel()
    return a if a.shape == (3,) else np.full(3, np.nan)


def compute_metrics(
    history: dict[str, np.ndarray],
    end_reason: str,
    *,
    plant_dt_s: float,
    applied_left_stab_deg: np.ndarray | None = None,
    exact_left_stab_deg: np.ndarray | None = None,
    policy_s: np.ndarray | None = None,
    step_t_s: np.ndarray | None = None,
    step_commands: np.ndarray | None = None,
) -> dict[str, Any]:
    """The run's metrics (see :data:`METRIC_KEYS`) from the env's ``history()``.

    Rows with a non-finite state (a diverged last step) are dropped; errors are RMS over the
    plant steps after the reset row. ``applied_left_stab_deg`` / ``exact_left_stab_deg``: the
    left stabilator command the env applied and the agent's exact inversion, per agent step
    (deg); ``policy_s``: seconds per ``predict`` call; ``step_t_s`` / ``step_commands``: the
    time (s) and the ``(p_cmd_deg_s, nz_cmd_g, beta_cmd_deg)`` commands of those agent steps
    (``(n, 3)``), for the settled inversion error.
    """
    m: dict[str, Any] = dict.fromkeys(METRIC_KEYS)
    m["stable"] = end_reason == "time_limit"
    m["end_reason"] = end_reason
    t = np.asarray(history.get("time_s", np.zeros(0)), dtype=float)
    if policy_s is not None and len(policy_s):
        m["policy_us_per_step"] = _finite(np.mean(policy_s) * 1e6)
    if applied_left_stab_deg is not None and exact_left_stab_deg is not None:
        err = np.asarray(applied_left_stab_deg, float) - np.asarray(exact_left_stab_deg, float)
        ok_err = np.isfinite(err)
        if ok_err.any():
            m["rms_left_stab_inversion_error_deg"] = _finite(rms(err[ok_err]))
        if step_t_s is not None and step_commands is not None and len(step_t_s) == err.size:
            cmds = np.asarray(step_commands, float).reshape(err.size, -1)
            settled = ok_err.copy()
            for j in range(cmds.shape[1]):
                settled &= settled_mask(step_t_s, cmds[:, j], OUTER_SETTLE_S)
            if settled.any():
                m["rms_left_stab_inversion_error_settled_deg"] = _finite(rms(err[settled]))
    if t.size == 0:
        return m
    from nnfc_gym.plant import STATE_FIELDS

    states = np.column_stack([history[f] for f in STATE_FIELDS])
    ok = np.all(np.isfinite(states), axis=1)
    n = int(np.argmin(ok)) if not ok.all() else t.size  # rows before the first bad one
    h = {k: np.asarray(v, float)[:n] for k, v in history.items()}
    t = h["time_s"]
    if n == 0:
        return m
    m["duration_s"] = _finite(t[-1])
    m["max_abs_beta_deg"] = _finite(np.max(np.abs(h["beta_deg"])))
    m["max_mach"] = _finite(np.max(h["mach"]))
    m["final_mach"] = _finite(h["mach"][-1])
    if n < 2:
        return m
    p_err = (h["p_cmd_deg_s"] - h["p_deg_s"])[1:]
    m["rms_p_error_deg_s"] = _finite(rms(p_err))
    rolling = np.abs(h["p_cmd_deg_s"][1:]) > 0.0
    if rolling.any():
        m["rms_p_error_roll_deg_s"] = _finite(rms(p_err[rolling]))
        settled = rolling & settled_mask(t, h["p_cmd_deg_s"])[1:]
        if settled.any():
            m["rms_p_error_roll_settled_deg_s"] = _finite(rms(p_err[settled]))
    m["rms_nz_error_g"] = _finite(rms((h["nz_cmd_g"] - h["nz_g"])[1:]))
    surf = np.column_stack([h["left_stab_deg"], h["right_stab_deg"], h["rudder_deg"]])
    m["rms_surface_rate_deg_s"] = _finite(rms(surface_rates_deg_s(surf, plant_dt_s)))
    try:
        sm = first_order_step_metrics(t, h["nz_cmd_g"], h["nz_g"], band=0.01)
    except ValueError:  # no nz step (scenario has none, or the run ended before it)
        pass
    else:
        m["nz_overshoot_pct"] = _finite(sm.overshoot_pct)
        m["nz_settling_time_s"] = _finite(sm.settling_time_s)  # None: not settled in window
    return m


def _history_arrays(history: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    from nnfc_gym.env import HISTORY_FIELDS

    if not history:
        n = 0
        states = np.zeros((0, len(HISTORY_FIELDS)))
    else:
        states = np.column_stack([history[f] for f in HISTORY_FIELDS])
        n = states.shape[0]
    col = {f: j for j, f in enumerate(HISTORY_FIELDS)}

    def cols(*names: str) -> np.ndarray:
        return states[:, [col[c] for c in names]] if n else np.zeros((0, len(names)))

    return {
        "t": states[:, col["time_s"]] if n else np.zeros(0),
        "states": states,
        "state_fields": np.array(HISTORY_FIELDS),
        "commands": cols("p_cmd_deg_s", "nz_cmd_g", "beta_cmd_deg"),
        "command_fields": np.array(["p_cmd_deg_s", "nz_cmd_g", "beta_cmd_deg"]),
        "surfaces": cols("left_stab_deg", "right_stab_deg", "rudder_deg"),
        "surfaces_cmd": cols("left_stab_cmd_deg", "right_stab_cmd_deg", "rudder_cmd_deg"),
        "surface_fields": np.array(["left_stabilator", "right_stabilator", "rudder"]),
    }


def run_one(spec: RunSpec) -> RunResult:
    """Fly ``spec`` to its end and score it. Never raises (``Exception`` subclasses become
    ``end_reason = "error: <type>: <message>"``, ``stable = False``); Ctrl-C propagates."""
    import gymnasium

    import agents
    import nnfc_gym  # registers the env

    sc = spec.scenario
    init = sc.initial
    initial: dict[str, float | None] = {
        "mach": init.mach.low if init is not None and init.mach.is_fixed else None,
        "altitude_ft": (
            init.altitude_ft.low if init is not None and init.altitude_ft.is_fixed else None
        ),
    }
    step_t: list[float] = []
    step_cmd: list[tuple[float, float, float]] = []
    step_u: list[tuple[float, float, float]] = []
    diag: dict[str, list[np.ndarray]] = {k: [] for k in _DIAG_KEYS}
    policy_s: list[float] = []
    history: dict[str, np.ndarray] = {}
    env = None
    has_diag = False
    end_reason = "error: not started"
    plant_dt = sc.dt_s
    try:
        env = gymnasium.make(nnfc_gym.ENV_ID, scenario=sc)
        base = env.unwrapped
        plant_dt = base.plant_dt_s
        agent = agents.make(spec.agent, dt_s=base.dt)
        obs, info = env.reset(seed=spec.seed)
        initial = {"mach": info["episode"]["mach"], "altitude_ft": info["episode"]["altitude_ft"]}
        agent.reset()
        clock = time.perf_counter
        while True:
            t0 = clock()
            action, _ = agent.predict(obs)
            policy_s.append(clock() - t0)
            d = getattr(agent, "diagnostics", None)
            if isinstance(d, dict) and d:
                has_diag = True
                for k in _DIAG_KEYS:
                    diag[k].append(_vec3(d.get(k)))
            obs, _reward, terminated, truncated, info = env.step(action)
            step_t.append(info["time_s"])
            c = info["commands"]
            step_cmd.append((c["p_cmd_deg_s"], c["nz_cmd_g"], c["beta_cmd_deg"]))
            s = info["surfaces_cmd_deg"]
            step_u.append((s["left_stabilator"], s["right_stabilator"], s["rudder"]))
            if terminated or truncated:
                end_reason = str(info["end_reason"])
                break
    except Exception as exc:  # a failing run is a result, never a crash of the bench
        msg = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
        end_reason = f"error: {type(exc).__name__}: {msg}"[:300]
    finally:
        if env is not None:
            try:
                history = env.unwrapped.history()
            except Exception:
                history = {}
            env.close()
    n = len(step_t)
    if has_diag and any(len(v) != n for v in diag.values()):  # error between predict and step
        for k in _DIAG_KEYS:
            diag[k] = diag[k][:n]
    u = np.array(step_u, dtype=float).reshape(n, 3)
    arrays = _history_arrays(history)
    arrays.update(
        step_t=np.array(step_t, dtype=float),
        step_commands=np.array(step_cmd, dtype=float).reshape(n, 3),
        step_surfaces_cmd_deg=u,
        policy_us=np.array(policy_s[:n], dtype=float) * 1e6,
    )
    for k in _DIAG_KEYS:
        arrays[k] = (
            np.array(diag[k], dtype=float).reshape(n, 3) if has_diag else np.full((n, 3), np.nan)
        )
    # the exact inversion as it could be applied: clipped to the travel like the agent's output,
    # so saturation both would hit does not count as inversion error
    lo, hi = SURFACE_LIMITS_DEG["left_stabilator"]
    exact = np.clip(arrays["exact_deflections_deg"][:, 0], lo, hi)
    has_exact = has_diag and bool(np.isfinite(exact).any())
    metrics = compute_metrics(
        history,
        end_reason,
        plant_dt_s=plant_dt,
        applied_left_stab_deg=u[:, 0] if has_exact else None,
        exact_left_stab_deg=exact if has_exact else None,
        policy_s=np.array(policy_s, dtype=float),
        step_t_s=arrays["step_t"],
        step_commands=arrays["step_commands"],
    )
    arrays["meta"] = np.array([spec.agent, sc.id, str(spec.seed), end_reason])
    return RunResult(
        agent=spec.agent,
        scenario=sc.id,
        seed=spec.seed,
        metrics=metrics,
        initial=initial,
        grid=getattr(sc, "grid_id", None),
        arrays=arrays,
    )


# ------------------------------------------------------------------------------------ progress
def _hms(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "--:--"
    s = round(seconds)
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """A plain-text progress bar on a stream (stderr): runs done / total, elapsed, ETA.

    On a terminal it redraws one line in place (``\\r``); otherwise it writes a line per
    finished run."""

    def __init__(self, total: int, stream: TextIO | None = None, width: int = 24):
        self.total = total
        self.done = 0
        self.stream = stream if stream is not None else sys.stderr
        self.width = width
        self.start = time.monotonic()
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._last = ""

    def text(self) -> str:
        """The bar's current text (no control characters)."""
        elapsed = time.monotonic() - self.start
        frac = self.done / self.total if self.total else 1.0
        fill = round(frac * self.width)
        eta = elapsed / self.done * (self.total - self.done) if self.done else math.nan
        bar = "#" * fill + "-" * (self.width - fill)
        return f"[{bar}] {self.done}/{self.total} runs | elapsed {_hms(elapsed)} | ETA {_hms(eta)}"

    def update(self, done: int | None = None, *, force: bool = False) -> None:
        """Set the count (if given) and redraw; off a terminal only when the count changed."""
        changed = done is not None and done != self.done
        if done is not None:
            self.done = done
        line = self.text()
        if self.tty:
            pad = " " * max(0, len(self._last) - len(line))
            self.stream.write("\r" + line + pad)
        elif changed or force:
            self.stream.write(line + "\n")
        else:
            return
        self._last = line
        self.stream.flush()

    def close(self) -> None:
        """End the in-place line."""
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


# ------------------------------------------------------------------------------------ pool
def _ignore_sigint() -> None:
    """Worker initializer: Ctrl-C is handled by the parent, which stops the workers."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _context() -> multiprocessing.context.BaseContext:
    if "forkserver" in multiprocessing.get_all_start_methods():
        ctx = multiprocessing.get_context("forkserver")
        ctx.set_forkserver_preload(["nnfc_gym.bench.runner", "agents.fl_policy", "nnfc_gym.env"])
        return ctx
    return multiprocessing.get_context("spawn")


def run_all(
    specs: Sequence[RunSpec],
    *,
    workers: int = 1,
    progress: Progress | None = None,
    on_result: Callable[[int, RunResult], None] | None = None,
) -> tuple[list[RunResult | None], bool]:
    """Run every spec; ``workers`` > 1 uses a process pool of that many workers.

    Returns the results in ``specs`` order (``None`` for runs that did not finish) and whether
    the batch was interrupted (Ctrl-C: pending runs are cancelled, running workers stopped).
    ``on_result(index, result)`` is called in the parent as each run finishes.
    """
    results: list[RunResult | None] = [None] * len(specs)
    done = 0

    def finish(i: int, r: RunResult) -> None:
        nonlocal done
        if on_result is not None:  # first: a run interrupted while saved is not finished
            on_result(i, r)
        results[i] = r
        done += 1
        if progress is not None:
            progress.update(done)

    if progress is not None:
        progress.update(0, force=True)
    if workers <= 1 or len(specs) <= 1:
        try:
            for i, spec in enumerate(specs):
                finish(i, run_one(spec))
        except KeyboardInterrupt:
            return results, True
        finally:
            if progress is not None:
                progress.close()
        return results, False

    pool = cf.ProcessPoolExecutor(
        max_workers=min(workers, len(specs)), mp_context=_context(), initializer=_ignore_sigint
    )
    interrupted = False
    try:
        futures = {pool.submit(run_one, s): i for i, s in enumerate(specs)}
        pending = set(futures)
        while pending:
            finished, pending = cf.wait(pending, timeout=1.0, return_when=cf.FIRST_COMPLETED)
            for fut in finished:
                i = futures[fut]
                try:
                    r = fut.result()
                except Exception as exc:  # a worker died: record the run as failed
                    spec = specs[i]
                    m = dict.fromkeys(METRIC_KEYS)
                    m.update(stable=False, end_reason=f"error: {type(exc).__name__}: {exc}")
                    r = RunResult(spec.agent, spec.scenario_id, spec.seed, m, {}, None)
                finish(i, r)
            if progress is not None and not finished:
                progress.update()
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if progress is not None:
            progress.close()
        if interrupted:
            procs = list((getattr(pool, "_processes", None) or {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for p in procs:  # our own workers, stopped by their process handle
                if p.is_alive():
                    p.terminate()
            for p in procs:
                p.join(timeout=5)
        else:
            pool.shutdown(wait=True)
    return results, interrupted
