"""``nnfc_gym/F18Twin-v0``: the F/A-18 tracking task on N twin aircraft, one numpy batch.

:class:`F18TwinVectorEnv` is a native :class:`gymnasium.vector.VectorEnv` over
:class:`nnfc_gym.twin.F18Twin`; :class:`SB3TwinVecEnv` presents it to Stable-Baselines3.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Any, ClassVar

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode

import scenarios
from nnfc_gym.actions import ACTION_SURFACES, action_to_surfaces_deg
from nnfc_gym.env import END_REASONS, GROUND_CONTACT_AGL_FT, OBS_FIELDS, OBS_HIGH, OBS_LOW
from nnfc_gym.metrics import RewardConfig, reward_terms, tracking_errors
from nnfc_gym.plant import TURBULENCE_SEVERITY_INDEX, TrimError
from nnfc_gym.twin.sim import F18Twin
from nnfc_gym.units import FPS_PER_KT

MAX_TRIM_DRAWS = 20
"""Draws of a randomized initial condition before a reset gives up (as ``F18Env``)."""
_NOISE_OBS = {"p_deg_s": 6, "q_deg_s": 7, "r_deg_s": 8, "alpha_deg": 9, "beta_deg": 10,
              "nz_g": 15, "phi_deg": 11, "theta_deg": 12}  # fmt: skip
_REASON_CODE = {None: 0, **{r: i + 1 for i, r in enumerate(END_REASONS)}}
_CODE_REASON = np.array([None, *END_REASONS], dtype=object)
_OPS = {">=": np.greater_equal, "<=": np.less_equal, ">": np.greater, "<": np.less}


class F18TwinVectorEnv(gymnasium.vector.VectorEnv):
    """
    ## Description

    ``num_envs`` copies of ``nnfc_gym/F18-v0``'s task flown on the batched twin: the same
    scenario files, observation (``nnfc_gym.env.OBS_FIELDS``, 22 float32 in physical units),
    action (``Box(-1, 1, (3,))`` over each surface's travel, ``nnfc_gym.actions``), reward
    (``nnfc_gym.metrics.reward_terms`` on arrays, mean over the ``frame_skip`` plant steps,
    minus ``termination_penalty`` on a terminating step), terminations and end reasons
    (``nnfc_gym.env.END_REASONS``: ``non_finite_state``, ``ground_contact``,
    ``altitude_floor``, ``alpha_limit``, ``beta_limit``, ``nz_limit``, ``mach_limit``;
    truncation ``time_limit``). Each aircraft has its own episode: draw, trim (on the twin),
    command timeline, failures and sensor noise. One aircraft that ends ends only its own
    episode. The physics is the twin's, held to JSBSim by the tests, so values agree with
    ``F18-v0`` to the twin's fidelity, not bit for bit.

    ## Autoreset

    ``autoreset_mode="NextStep"`` (Gymnasium's default): the step after an aircraft's episode
    ended resets that aircraft, ignores its action and returns its first observation with
    reward 0 and ``terminated = truncated = False``. ``"SameStep"``: the aircraft is reset
    within the ending step; the returned observation is the new episode's and the last one
    is ``info["final_obs"]`` (rows where ``info["_final_obs"]``), with ``final_info`` alike.
    ``before_trim`` (constructor argument and attribute) is called before each (re)set
    aircraft's trim, e.g. to draw its model there: the first observation is then that model's
    trim.

    ## Seeding

    ``reset(seed=s)`` seeds aircraft ``i`` with ``numpy.random.SeedSequence(s).spawn(N)[i]``
    (episode draws and sensor noise): a seed gives a bit-for-bit repeatable run on one
    machine. Later resets of an aircraft continue its own generator.

    ## Info

    Arrays over the aircraft, no per-aircraft dicts: ``time_s``, ``end_reason`` (object
    array, ``None`` while running), ``p_cmd_deg_s``, ``nz_cmd_g``, ``beta_cmd_deg``,
    ``segment_index``, ``reward_p``, ``reward_nz``, ``reward_beta``, ``reward_rate``,
    ``reward_termination`` and one array per state field (``nnfc_gym.plant.STATE_FIELDS``,
    units in the names) under ``state``.

    ## Errors

    A non-finite action raises ``ValueError`` naming the aircraft index and the surface.
    Turbulence is the twin's batched Dryden filters (``milspec`` only; ``tustin`` is
    refused), matched to JSBSim's in spectrum, not in sequence; its noise comes from one
    generator per env, seeded with the rest.
    """

    metadata: ClassVar[dict[str, Any]] = {"autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int = 1,
        scenario: str | os.PathLike[str] | scenarios.Scenario = "rl-train",
        *,
        frame_skip: int = 1,
        reward: RewardConfig | Mapping[str, Any] | None = None,
        autoreset_mode: str | AutoresetMode = AutoresetMode.NEXT_STEP,
        before_trim: Callable[[np.ndarray, int], None] | None = None,
    ):
        sc = scenarios.load(scenario)
        if sc.is_grid:
            ids = ", ".join(m.id for m in sc.members)
            raise scenarios.ScenarioError(
                f"'{sc.id}' is a grid of {len(sc.members)} scenarios; make one env per "
                f"member: {ids}", file=sc.source or None)  # fmt: skip
        if int(frame_skip) != frame_skip or frame_skip < 1:
            raise ValueError(f"frame_skip must be an int >= 1, got {frame_skip!r}")
        self.scenario = sc
        self.num_envs = int(num_envs)
        self.frame_skip = int(frame_skip)
        self.reward_config = RewardConfig(**reward) if isinstance(reward, Mapping) else (
            reward or RewardConfig())  # fmt: skip
        self.autoreset_mode = AutoresetMode(autoreset_mode)
        self.metadata = {"autoreset_mode": self.autoreset_mode}
        self.plant_dt_s = sc.dt_s
        self.dt = sc.dt_s * self.frame_skip
        self.max_episode_steps = math.ceil(sc.duration_s / self.dt - 1e-9)
        self.twin = F18Twin(self.num_envs, dt_s=sc.dt_s)
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        self.single_observation_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)
        batch = gymnasium.vector.utils.batch_space
        self.action_space = batch(self.single_action_space, self.num_envs)
        self.observation_space = batch(self.single_observation_space, self.num_envs)
        n = self.num_envs
        self._rngs: list[np.random.Generator] = [np.random.default_rng() for _ in range(n)]
        self._episodes: list[scenarios.Episode | None] = [None] * n
        self._sched = [None] * n
        self._pending: list[list] = [[] for _ in range(n)]
        self._next_onset = np.full(n, math.inf)
        self._cmd = np.zeros((3, n))
        self._seg_end = np.full(n, math.inf)
        self._cond = [None] * n
        self._limits = np.zeros((9, n))
        self._noise_sd = np.zeros((n, 8))
        self._steps = np.zeros(n, dtype=np.int64)
        self._ended = np.zeros(n, dtype=bool)
        self._obs = np.zeros((n, len(OBS_FIELDS)), dtype=np.float32)
        self._reason = np.zeros(n, dtype=np.int8)
        self._cond_groups = None
        self._overrides: dict[str, float] = {}
        self.before_trim = before_trim
        """None, or called as ``before_trim(idx, attempt)`` just before the trim of aircraft
        ``idx`` (int array) at every reset and autoreset, so that a caller can set the model
        they fly (``F18Twin.set_uncertainty``) and have it trimmed as it is: ``attempt`` 0, then
        1, 2, ... for the aircraft whose last draw had no trim (each attempt draws their
        episode anew; with a hook, a fixed initial condition is also tried up to
        :data:`MAX_TRIM_DRAWS` times)."""

    # ---------------------------------------------------------------------------------- reset
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Reset every aircraft (``options`` may override ``mach``, ``altitude_ft``,
        ``heading_deg`` for all, as ``F18Env``; ``options["uncertainty"]``, a mapping of
        :meth:`F18Twin.set_uncertainty` knobs to values broadcast over the aircraft (per
        aircraft: ``(N,)`` or ``(rows, N)``), is set before the trims and stays through
        autoresets until changed). Returns ``(obs (N, 22), info)``."""
        if seed is not None:
            seqs = np.random.SeedSequence(seed).spawn(self.num_envs + 1)
            self._rngs = [np.random.default_rng(s) for s in seqs[:-1]]
            self.twin.turbulence.rng = np.random.default_rng(seqs[-1])
        overrides = {}
        options = dict(options or {})
        uncertainty = options.pop("uncertainty", None)
        if uncertainty is not None:
            self.twin.set_uncertainty(slice(None), **uncertainty)
        for key, value in options.items():
            if key not in ("mach", "altitude_ft", "heading_deg"):
                raise ValueError(f"unknown reset option {key!r}")
            overrides[key] = float(value)
        self._overrides = overrides
        idx = np.arange(self.num_envs)
        self._reset_idx(idx)
        return self._obs.copy(), self._info(np.zeros(self.num_envs), np.zeros((5, self.num_envs)))

    def _reset_idx(self, idx: np.ndarray) -> None:
        """Draw, trim (after :attr:`before_trim`) and start new episodes on aircraft ``idx``."""
        sc, tw = self.scenario, self.twin
        todo, tries = np.asarray(idx), 0
        while len(todo):
            eps = [self._draw(i) for i in todo]
            if any(e.turbulence is not None and e.turbulence.model != "milspec" for e in eps):
                raise NotImplementedError(
                    f"scenario '{sc.id}': the twin has only the milspec (Dryden) turbulence"
                )
            if any(f.is_sensor or f.kind == "hard_over" for e in eps for f in e.failures):
                raise NotImplementedError(
                    f"scenario '{sc.id}': the twin has no sensor failures (spike, sensor_bias, "
                    "sensor_delay) and no hard_over; fly it on JSBSim (nnfc_gym/F18-v0)"
                )
            tw.clear_failures(todo)
            tw.set_turbulence(todo, 0, 0.0)
            if self.before_trim is not None:
                self.before_trim(todo, tries)
            t = tw.trim(todo, mach=[e.mach for e in eps], altitude_ft=[e.altitude_ft for e in eps],
                        heading_deg=[e.heading_deg for e in eps],
                        throttle=[e.throttle for e in eps])  # fmt: skip
            for i, e in zip(todo[t["ok"]], np.array(eps, dtype=object)[t["ok"]], strict=True):
                self._start(int(i), e)
            todo, tries = todo[~t["ok"]], tries + 1
            retry = self._random_ic() or self.before_trim is not None
            if len(todo) and tries >= (MAX_TRIM_DRAWS if retry else 1):
                raise TrimError(f"scenario '{sc.id}': no trim for aircraft {todo.tolist()} "
                                f"after {tries} draw(s) of the initial condition")  # fmt: skip
        self._steps[idx] = 0
        self._ended[idx] = False
        self._reason[idx] = 0
        x = tw.report
        self._obs[idx] = self._observe(x, idx)

    def episode(self, i: int) -> scenarios.Episode:
        """The episode aircraft ``i`` flies (drawn at its last reset)."""
        ep = self._episodes[i]
        if ep is None:
            raise RuntimeError("no episode yet: call reset() first")
        return ep

    def _random_ic(self) -> bool:
        init, o = self.scenario.initial, self._overrides
        return not (("mach" in o or init.mach.is_fixed)
                    and ("altitude_ft" in o or init.altitude_ft.is_fixed))  # fmt: skip

    def _draw(self, i: int) -> scenarios.Episode:
        ep = self.scenario.sample(self._rngs[i])
        return replace(ep, **self._overrides) if self._overrides else ep

    def _start(self, i: int, ep: scenarios.Episode) -> None:
        """Per-aircraft episode bookkeeping after its trim (failures at onset 0 applied)."""
        self._episodes[i] = ep
        tb = ep.turbulence
        if tb is not None:
            sev = tb.severity
            sev = TURBULENCE_SEVERITY_INDEX[sev] if isinstance(sev, str) else int(sev)
            self.twin.set_turbulence([i], sev, tb.wind_speed_20ft_kt * FPS_PER_KT)
        self._pending[i] = sorted(ep.failures, key=lambda f: f.onset_s)
        self._apply_failures(i, 0.0)
        sched = ep.commands
        sched.reset()
        self._sched[i] = sched
        lim = ep.limits
        self._limits[:, i] = (*lim.alpha_deg, *lim.beta_deg, *lim.nz_g, *lim.mach,
                              lim.altitude_floor_ft)  # fmt: skip
        sd = ep.sensor_noise.as_dict() if ep.sensor_noise is not None else {}
        self._noise_sd[i] = [sd.get(name, 0.0) for name in scenarios.NOISE_SIGNALS]
        self._update_commands(i)

    def _apply_failures(self, i: int, time_s: float) -> None:
        pending = self._pending[i]
        while pending and time_s >= pending[0].onset_s - 1e-9:
            f = pending.pop(0)
            if f.kind == "effectiveness":
                self.twin.set_effectiveness([i], f.surface, f.value)
            else:
                self.twin.set_stuck([i], f.surface, f.position_deg)
        self._next_onset[i] = pending[0].onset_s - 1e-9 if pending else math.inf

    def _update_commands(self, i: int) -> None:
        """Call aircraft ``i``'s command schedule and arm its next segment end."""
        x = self.twin.report
        sched = self._sched[i]
        signals = {name: float(x[name][i]) for name in sched.required_signals}
        self._cmd[:, i] = sched.update(float(x["time_s"][i]), signals)
        k = sched.segment_index
        if k == len(sched.segments) - 1:
            self._seg_end[i], self._cond[i] = math.inf, None
            return
        seg = sched.segments[k]
        self._seg_end[i] = math.inf if seg.end_time_s is None else seg.end_time_s - 1e-6
        self._cond[i] = seg.end_when
        self._cond_groups = None

    def _segments_due(self, t: np.ndarray, x: dict[str, np.ndarray]) -> np.ndarray:
        """Aircraft whose current command segment may end now (its end time or its
        ``end_when`` condition, evaluated on arrays grouped by signal and operator)."""
        due = t >= self._seg_end
        if self._cond_groups is None:
            groups: dict[tuple, list[int]] = {}
            for i, c in enumerate(self._cond):
                if c is not None:
                    groups.setdefault((c.signal, c.op, c.use_abs), []).append(i)
            self._cond_groups = [
                (k, np.array(v), np.array([self._cond[i].threshold for i in v]))
                for k, v in groups.items()
            ]
        for (signal, op, use_abs), idx, thr in self._cond_groups:
            v = (t if signal == "time_s" else x[signal])[idx]
            due[idx] |= _OPS[op](np.abs(v) if use_abs else v, thr)
        return due

    # ----------------------------------------------------------------------------------- step
    def step(self, actions):
        """Advance every aircraft one env step (``frame_skip`` plant steps) with ``(N, 3)``
        actions. Returns ``(obs, reward, terminated, truncated, info)`` arrays."""
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != (self.num_envs, 3):
            raise ValueError(f"actions must have shape ({self.num_envs}, 3), got {a.shape}")
        bad = ~np.isfinite(a)
        if bad.any():
            i, j = map(int, np.argwhere(bad)[0])
            raise ValueError(f"non-finite action for aircraft {i}: [{j}] {ACTION_SURFACES[j]}"
                             f" = {a[i, j]!r} ({int(bad.any(axis=1).sum())} aircraft)")  # fmt: skip
        fresh = self._ended.copy() if self.autoreset_mode == AutoresetMode.NEXT_STEP else None
        if fresh is not None and fresh.any():
            self._reset_idx(np.flatnonzero(fresh))
        u = action_to_surfaces_deg(a).T
        started = None if fresh is None or not fresh.any() else np.flatnonzero(fresh)
        saved = None if started is None else self.twin.save(started)
        terms, live = self._substeps(u, fresh)
        if saved is not None:  # the aircraft reset this step stay at their first state
            self.twin.restore(started, saved)
        self._steps += 1
        n_sub = np.maximum(live, 1)
        terms = terms / n_sub
        terminated = self._reason > 0
        truncated = ~terminated & (self._steps >= self.max_episode_steps)
        self._reason[truncated] = _REASON_CODE["time_limit"]
        pen = np.where(terminated, self.reward_config.termination_penalty, 0.0)
        reward = -terms.sum(axis=0) - pen
        if fresh is not None:
            reward[fresh], terminated[fresh], truncated[fresh] = 0.0, False, False
        self._ended = terminated | truncated
        info = self._info(pen, terms)
        obs = self._obs.copy()
        if self.autoreset_mode == AutoresetMode.SAME_STEP and self._ended.any():
            info = self._reset_same_step(obs, info)
        return obs, reward, terminated, truncated, info

    def _substeps(self, u: np.ndarray, fresh) -> tuple[np.ndarray, np.ndarray]:
        """The plant steps of one env step: returns the summed cost terms ``(4, N)`` (p, nz,
        beta, rate; the aircraft that ended in a sub-step stop adding) and the number of
        plant steps each aircraft ran."""
        tw, n = self.twin, self.num_envs
        x = tw.report
        running = np.ones(n, dtype=bool) if fresh is None else ~fresh
        terms = np.zeros((4, n))
        live = np.zeros(n)
        c = self.reward_config
        for _ in range(self.frame_skip):
            prev = np.stack([x["left_stab_deg"], x["right_stab_deg"], x["rudder_deg"]])
            with np.errstate(all="ignore"):
                tw.step(u)
            t = x["time_s"]
            for i in np.flatnonzero(running & (t >= self._next_onset)):
                self._apply_failures(int(i), float(t[i]))
            for i in np.flatnonzero(running & self._segments_due(t, x)):
                self._update_commands(int(i))
            rates = (np.stack([x["left_stab_deg"], x["right_stab_deg"], x["rudder_deg"]])
                     - prev) * (1.0 / self.plant_dt_s)  # fmt: skip
            err = tracking_errors(self._cmd[0], x["p_deg_s"], self._cmd[1], x["nz_g"],
                                  self._cmd[2], x["beta_deg"])  # fmt: skip
            step_terms = np.array(reward_terms(*err, *rates, c))
            reason = self._end_reasons(x)
            ok = running & (reason != _REASON_CODE["non_finite_state"])
            terms[:, ok] += step_terms[:, ok]
            live[ok] += 1
            self._obs[ok] = self._observe(x, np.flatnonzero(ok))
            ended = running & (reason > 0)
            self._reason[ended] = reason[ended]
            running &= ~ended
            if not running.any():
                break
        return terms, live

    def _end_reasons(self, x: dict[str, np.ndarray]) -> np.ndarray:
        """Per aircraft the end-reason code of its state (0: inside the envelope), in
        ``F18Env``'s order: non-finite, ground contact, alpha, beta, nz, Mach, floor."""
        lim = self._limits
        code = np.zeros(self.num_envs, dtype=np.int8)
        checks = (
            ("altitude_floor", x["altitude_ft"] < lim[8]),
            ("mach_limit", ~((lim[6] <= x["mach"]) & (x["mach"] <= lim[7]))),
            ("nz_limit", ~((lim[4] <= x["nz_g"]) & (x["nz_g"] <= lim[5]))),
            ("beta_limit", ~((lim[2] <= x["beta_deg"]) & (x["beta_deg"] <= lim[3]))),
            ("alpha_limit", ~((lim[0] <= x["alpha_deg"]) & (x["alpha_deg"] <= lim[1]))),
            ("ground_contact", x["altitude_agl_ft"] < GROUND_CONTACT_AGL_FT),
        )
        for name, hit in checks:  # later entries take precedence
            code[hit] = _REASON_CODE[name]
        finite = np.logical_and.reduce([np.isfinite(v) for v in x.values()])
        code[~finite] = _REASON_CODE["non_finite_state"]
        return code

    def _observe(self, x: dict[str, np.ndarray], idx: np.ndarray) -> np.ndarray:
        """Observations ``(len(idx), 22)`` float32: sensor noise (per-aircraft generators)
        added, clipped into the bounds, as ``F18Env``."""
        names = ("p_deg_s", "q_deg_s", "r_deg_s", "alpha_deg", "beta_deg", "phi_deg",
                 "theta_deg", "nz_g")  # fmt: skip
        sig = {k: x[k][idx] for k in names}
        sd = self._noise_sd[idx]
        noisy = np.flatnonzero((sd > 0).any(axis=1))
        if len(noisy):
            w = np.stack([self._rngs[idx[j]].standard_normal(8) for j in noisy]) * sd[noisy]
            for k, name in enumerate(scenarios.NOISE_SIGNALS):
                sig[name] = sig[name].copy()
                sig[name][noisy] += w[:, k]
        pc, nc, bc = self._cmd[:, idx]
        psi = np.radians(x["psi_deg"][idx])
        o = np.stack([pc, nc, bc, pc - sig["p_deg_s"], nc - sig["nz_g"], bc - sig["beta_deg"],
                      sig["p_deg_s"], sig["q_deg_s"], sig["r_deg_s"], sig["alpha_deg"],
                      sig["beta_deg"], sig["phi_deg"], sig["theta_deg"], np.sin(psi),
                      np.cos(psi), sig["nz_g"], x["mach"][idx], x["altitude_ft"][idx],
                      x["qbar_psf"][idx], x["left_stab_deg"][idx], x["right_stab_deg"][idx],
                      x["rudder_deg"][idx]], axis=1).astype(np.float32)  # fmt: skip
        return np.clip(o, OBS_LOW, OBS_HIGH)

    def _info(self, pen: np.ndarray, terms: np.ndarray) -> dict[str, Any]:
        x = self.twin.report
        return {
            "time_s": x["time_s"].copy(),
            "end_reason": _CODE_REASON[self._reason],
            "p_cmd_deg_s": self._cmd[0].copy(), "nz_cmd_g": self._cmd[1].copy(),
            "beta_cmd_deg": self._cmd[2].copy(),
            "segment_index": np.array([s.segment_index for s in self._sched]),
            "reward_p": terms[0], "reward_nz": terms[1], "reward_beta": terms[2],
            "reward_rate": terms[3], "reward_termination": -pen,
            "state": {k: v.copy() for k, v in x.items()},
        }  # fmt: skip

    def _reset_same_step(self, obs: np.ndarray, info: dict[str, Any]) -> dict[str, Any]:
        """SAME_STEP autoreset: reset the ended aircraft now; the last observation and info
        go to ``final_obs`` / ``final_info`` (masks ``_final_obs`` / ``_final_info``)."""
        ended = self._ended.copy()
        info = dict(info, final_obs=obs.copy(), _final_obs=ended, final_info=dict(info),
                    _final_info=ended)  # fmt: skip
        self._reset_idx(np.flatnonzero(ended))
        obs[ended] = self._obs[ended]
        self._ended[:] = False
        return info

    def close_extras(self, **kwargs: Any) -> None:
        """Nothing to release (the twin holds only arrays)."""
