"""The gain-scheduled LQR baseline: the linear design, its agreement with JSBSim, the shipped
table, the policy's state handling, and the high-g turn grid flown on the real plant."""

import json
import math
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest
from scipy.optimize import least_squares

import nnfc_gym
import scenarios
from agents.gain_scheduled import (
    RECORD_FILE,
    TABLE_FILE,
    GainScheduledPolicy,
    GainTable,
    closed_loop_step,
    lateral_design_model,
    linearize,
    make_gain_scheduled,
    pitch_design_model,
    step_metrics,
)
from agents.policy import Policy
from nnfc_gym.env import OBS_FIELDS
from nnfc_gym.metrics import first_order_step_metrics
from nnfc_gym.plant import F18Plant, flight_condition
from scenarios import Failure, Range
from scenarios.families import OVER_G_G

GRID_MEMBERS = [m.id for m in scenarios.load("high-g-turn-grid").members]


@pytest.fixture(scope="module")
def table() -> GainTable:
    return GainTable.load()


def _augmented(a, b, c):
    n, k = a.shape[0], c.reshape(-1, a.shape[0]).shape[0]
    aa = np.zeros((n + k, n + k))
    aa[:n, :n] = a
    aa[n:, :n] = -c.reshape(k, n)
    bb = np.vstack([b.reshape(n, -1), np.zeros((k, b.reshape(n, -1).shape[1]))])
    return aa, bb


def _sorted(p):
    return np.sort_complex(np.asarray(p, dtype=complex))


# ------------------------------------------------------------------------------ linear design
def test_closed_loop_poles_at_m06_h10k_are_the_designed_ones(table):
    i, j = table.index(0.6, 10000.0)
    lin = table.linear_model(i, j)
    g = table.point(i, j)
    rec = next(
        p
        for p in table.record["points"]
        if math.isclose(p["mach"], 0.6) and p["altitude_ft"] == 10000.0
    )
    for axis, model, k in (
        ("pitch", pitch_design_model, g["K_pitch"]),
        ("lateral", lateral_design_model, g["K_lat"]),
    ):
        aa, bb = _augmented(*model(lin))
        poles = _sorted(np.linalg.eigvals(aa - bb @ k))
        want = _sorted([complex(re, im) for re, im in rec["closed_loop_poles"][axis]])
        np.testing.assert_allclose(poles, want, rtol=1e-6, atol=1e-9)
        assert np.all(poles.real < 0.0), f"{axis}: unstable closed loop {poles}"
        cplx = poles[np.abs(poles.imag) > 1e-6]
        zeta = -cplx.real / np.abs(cplx)
        assert zeta.min() >= 0.7, f"{axis}: damping {zeta.min():.2f} below the design's 0.7"
        assert poles.real.max() <= -0.9, f"{axis}: slowest pole {poles.real.max():.2f} 1/s"
    # The linear step responses with the implemented feedforward and prefilters are what the
    # record says the design intended: nz without overshoot in < 3 s, p within 3% in < 1 s.
    for axis, key, max_os, max_ts in (("pitch", "nz", 1.0, 3.0), ("lateral", "p", 3.0, 1.0)):
        r = closed_loop_step(lin, g, axis)
        m = step_metrics(r["t_s"], r["y"], 1.0)
        intended = rec["linear_step"][key]
        assert m["overshoot_pct"] == pytest.approx(intended["overshoot_pct"], abs=1e-6)
        assert m["settling_1pct_s"] == pytest.approx(intended["settling_1pct_s"], abs=1e-6)
        assert m["overshoot_pct"] <= max_os
        assert m["settling_1pct_s"] <= max_ts
    print(f"\nM0.6/10k closed loop {rec['closed_loop_modes']}; linear steps {rec['linear_step']}")


def test_fresh_linearization_reproduces_the_table_and_modes_are_plausible(table):
    lin = linearize(0.6, 10000.0)
    stored = table.linear_model(*table.index(0.6, 10000.0))
    np.testing.assert_allclose(lin.A, stored.A, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(lin.B, stored.B, rtol=1e-6, atol=1e-9)
    sp = lin.short_period_poles()
    wn, zeta = abs(sp[0]), -sp[0].real / abs(sp[0])
    lat = lin.lateral_poles()
    dr = lat[np.argmax(lat.imag)]
    roll = lat[np.abs(lat.imag) < 1e-9].real.min()
    print(
        f"\nM0.6/10k: short period wn {wn:.2f} rad/s zeta {zeta:.2f}; dutch roll wn "
        f"{abs(dr):.2f} zeta {-dr.real / abs(dr):.2f}; roll mode {roll:.2f} 1/s"
    )
    # A fighter at Mach 0.6 / 10,000 ft: short period ~1-3 rad/s, well damped; lightly damped
    # dutch roll ~1-3 rad/s; roll subsidence a few tenths of a second.
    assert 1.0 < wn < 3.0 and 0.3 < zeta < 0.9
    assert 1.0 < abs(dr) < 3.0 and 0.05 < -dr.real / abs(dr) < 0.4
    assert -5.0 < roll < -1.0


def test_short_period_matches_a_jsbsim_stabilator_step():
    """A -0.5 deg stabilator step from steady (throttle-trimmed) level flight: the damped
    frequency and damping fitted to JSBSim's q response match the linear short period."""
    lin = linearize(0.6, 10000.0)
    sp = lin.short_period_poles()
    sp = sp[np.argmax(sp.imag)]
    plant = F18Plant()
    trim = plant.reset(0.6, 10000.0, throttle=None)  # steady: no speed change in the window
    s = trim.stabilator_deg - 0.5
    rows = np.array([plant.step(s, s, 0.0)[[0, 2]] for _ in range(round(5.0 / plant.dt_s))])
    keep = rows[:, 0] > 0.15  # after the actuator has moved
    t, q = rows[keep, 0], rows[keep, 1]

    def residual(theta):
        sigma, wd = theta
        e = np.exp(-sigma * t)
        basis = np.c_[np.ones_like(t), t, e * np.cos(wd * t), e * np.sin(wd * t)]
        coef = np.linalg.lstsq(basis, q, rcond=None)[0]
        return basis @ coef - q

    fit = least_squares(residual, [1.0, 1.5])
    sigma, wd = fit.x
    assert np.sqrt(np.mean(fit.fun**2)) < 0.01 * np.ptp(q)  # a second-order response
    print(
        f"\nshort period: linear wd {sp.imag:.3f} rad/s sigma {-sp.real:.3f}; JSBSim step fit "
        f"wd {wd:.3f} sigma {sigma:.3f}"
    )
    assert wd == pytest.approx(sp.imag, rel=0.2)
    assert math.hypot(sigma, wd) == pytest.approx(abs(sp), rel=0.2)
    assert sigma == pytest.approx(-sp.real, rel=0.3)


# ------------------------------------------------------------------------------- the table
def test_shipped_table_checksum_and_roundtrip(table, tmp_path):
    rec = json.loads(RECORD_FILE.read_text())
    assert rec["table_file"] == TABLE_FILE.name
    assert {"grid", "weights", "design_time_utc", "points", "table_sha256"} <= set(rec)
    assert table.schedule.shape[:2] == (len(rec["grid"]["mach"]), len(rec["grid"]["altitude_ft"]))
    assert np.all(np.isfinite(table.schedule))
    w, r = tmp_path / "gs.npz", tmp_path / "gs.json"
    table.save(w, r)
    again = GainTable.load(w, r)
    np.testing.assert_array_equal(again.schedule, table.schedule)
    policy = make_gain_scheduled(table=w, record=r)
    assert isinstance(policy, GainScheduledPolicy)
    w.write_bytes(w.read_bytes()[:-10] + b"0123456789")
    with pytest.raises(ValueError, match="checksum"):
        GainTable.load(w, r)
    with pytest.raises(ValueError, match="checksum"):
        make_gain_scheduled(table=w, record=r)


def test_schedule_is_bilinear_and_held_outside_the_grid(table):
    i, j = table.index(0.6, 10000.0)
    np.testing.assert_allclose(table.interpolate(0.6, 10000.0), table.schedule[i, j])
    mid = table.interpolate(0.65, 15000.0)
    corners = table.schedule[i : i + 2, j : j + 2].reshape(4, -1).mean(axis=0)
    np.testing.assert_allclose(mid, corners)
    np.testing.assert_allclose(table.interpolate(0.1, -500.0), table.schedule[0, 0])
    np.testing.assert_allclose(table.interpolate(3.0, 80000.0), table.schedule[-1, -1], atol=1e-8)
    np.testing.assert_allclose(table.interpolate(0.6, 90000.0), table.schedule[i, -1], atol=1e-8)


# ------------------------------------------------------------------------------ the policy
def test_factory_options_and_protocol():
    p = make_gain_scheduled(dt_s=0.0116, nz_prefilter_s=0.0)
    assert isinstance(p, Policy)
    assert p.name == "gain-scheduled"
    assert p.config.dt_s == 0.0116 and p.config.nz_prefilter_s == 0.0
    with pytest.raises(TypeError, match="unknown options"):
        make_gain_scheduled(gain=3)


def test_reset_semantics_and_diagnostics():
    env = gym.make("nnfc_gym/F18-v0", scenario="high-g-turn").unwrapped
    obs, _ = env.reset(seed=0)
    policy = make_gain_scheduled().bind(env)
    a0, state = policy.predict(obs)
    assert state is None and a0.shape == (3,) and a0.dtype == np.float32
    d = policy.diagnostics
    # At the trim the command is the trimmed stabilator (the scheduled trim feedforward).
    assert d["de_cmd_deg"] == pytest.approx(env.trim.stabilator_deg, abs=0.3)
    for key in ("deflections_cmd_deg", "z_nz_g_s", "z_p_deg", "z_beta_deg_s", "nz_ref_g"):
        assert key in d
    for _ in range(200):
        a, _ = policy.predict(obs)
        obs, *_ = env.step(a)
    assert policy.z_lat[0] != 0.0  # the roll-rate integrator has run
    obs0, _ = env.reset(seed=0)
    a1, _ = policy.predict(obs0, episode_start=np.array([True]))
    np.testing.assert_array_equal(a0, a1)
    for _ in range(20):
        policy.predict(obs)
    policy.reset()
    assert policy.z_nz == 0.0 and not policy.z_lat.any() and policy.diagnostics == {}
    a2, _ = policy.predict(obs0[None, :], episode_start=np.array([False]))  # batch of one
    np.testing.assert_array_equal(a0, a2[0])
    bad = obs0.copy()
    bad[4] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        policy.predict(bad)
    # a batch keeps one state per row: two fresh copies, each starting at this observation
    a3, _ = policy.predict(np.stack([obs0, obs0]), episode_start=np.array([True, True]))
    np.testing.assert_array_equal(a3, np.stack([a0, a0]))
    assert len(policy.batch_members) == 2


def _held_observation(**fields: float) -> np.ndarray:
    """An observation (``OBS_FIELDS``) of level flight at Mach 0.6, 10,000 ft, 1 g, with the
    given commands; fed again and again, the aircraft never answers, so the laws saturate."""
    _, qbar = flight_condition(0.6, 10000.0)
    o = dict.fromkeys(OBS_FIELDS, 0.0)
    o.update(mach=0.6, altitude_ft=10000.0, qbar_psf=float(qbar), alpha_deg=3.0, theta_deg=3.0,
             cos_psi=1.0, nz_g=1.0, left_stab_deg=-3.0, right_stab_deg=-3.0, **fields)  # fmt: skip
    return np.array([o[k] for k in OBS_FIELDS], dtype=np.float32)


def test_anti_windup_judges_pitch_on_the_symmetric_part_and_roll_on_the_differential(table):
    """Issue 16: the allocation cuts roll to keep pitch; that must hold the lateral
    integrators only, while the pitch integrator goes on (it used to stop, since one of the two
    stabilators was always beyond travel in its direction). A symmetric command beyond travel
    holds the pitch integrator. (The held observation's surfaces never move, which the surface
    monitor would rightly flag: it is off here.)"""
    policy = make_gain_scheduled(table=table, dt_s=0.0058, surface_monitor=False)
    obs = _held_observation(p_cmd_deg_s=200.0, nz_cmd_g=2.0)
    for _ in range(20):
        policy.predict(obs)
        d = policy.diagnostics
        cmd, sent = d["deflections_unclipped_deg"], d["deflections_cmd_deg"]
        assert cmd[0] - cmd[1] > sent[0] - sent[1] + 1.0  # roll cut ...
        assert sent[0] + sent[1] == pytest.approx(cmd[0] + cmd[1], abs=1e-9)  # ... pitch kept
        assert d["integrators_held"] == (False, True)
    assert policy.z_nz > 0.0  # the nz error (2 g command, 1 g flown) was integrated
    policy.reset()
    obs = _held_observation(nz_cmd_g=7.0)
    held = []
    for _ in range(80):
        z_before = policy.z_nz
        policy.predict(obs)
        d = policy.diagnostics
        saturated = d["deflections_unclipped_deg"][0] < d["deflections_cmd_deg"][0]  # -24 deg
        held.append((saturated, d["integrators_held"][0], policy.z_nz == z_before))
    assert held[0] == (False, False, False) and held[-1] == (True, True, True)
    assert all(s == h == frozen for s, h, frozen in held)


# ----------------------------------------------------------------------------- the plant
@pytest.mark.parametrize("member", GRID_MEMBERS)
def test_holds_the_high_g_turn_grid(member):
    env = gym.make("nnfc_gym/F18-v0", scenario=member).unwrapped
    policy = make_gain_scheduled(dt_s=env.dt)
    obs, _ = env.reset(seed=0)
    policy.reset()
    while True:
        a, _ = policy.predict(obs)
        obs, _, term, trunc, info = env.step(a)
        if term or trunc:
            break
    assert info["end_reason"] == "time_limit"
    h = env.history()
    t = h["time_s"]
    assert np.max(np.abs(h["beta_deg"])) < 2.0
    last = t >= t[-1] - 5.0
    assert np.all(h["nz_cmd_g"][last] == 5.0)
    assert np.max(np.abs(h["nz_g"][last] - 5.0)) <= 0.5  # within 10% of the 5 g command
    m = first_order_step_metrics(t, h["nz_cmd_g"], h["nz_g"])
    roll = h["p_cmd_deg_s"] > 5.0
    p_rms = np.sqrt(np.mean((h["p_cmd_deg_s"][roll] - h["p_deg_s"][roll]) ** 2))
    print(
        f"\n{member}: nz overshoot {m.overshoot_pct:.1f}% settling(1%) {m.settling_time_s:.2f} s; "
        f"RMS p error in the roll {p_rms:.2f} deg/s; max |beta| "
        f"{np.max(np.abs(h['beta_deg'])):.2f} deg"
    )
    assert m.overshoot_pct < 10.0


@pytest.mark.parametrize("monitor", [True, False])
def test_stabilator_hard_over_in_a_pitch_doublet_stays_inside_the_g_limits(monitor):
    """failure-campaign sample 146 (seed 0): the right stabilator goes hard over to +10.5 deg
    at 0.55 s of the pitch doublet (Mach 0.891, 13,033 ft). Without the surface monitor the
    linear laws keep asking the failed surface for pitch and roll and the flight ends at the
    env's 10 g limit; with it (``GSConfig.surface_monitor``) the healthy stabilator takes the
    pitch and the 10 s complete inside -3.0 / +7.5 g. About 1 s of flight each."""
    sc = scenarios.load("pitch-doublet")
    initial = replace(sc.initial, mach=Range.fixed(0.8906), altitude_ft=Range.fixed(13033.4),
                      heading_deg=Range.fixed(3.77))  # fmt: skip
    failure = Failure("right_stabilator", "hard_over", None, 0.5546, limit="high")
    env = gym.make(nnfc_gym.ENV_ID, scenario=replace(sc, initial=initial, failures=(failure,)))
    policy = make_gain_scheduled(dt_s=env.unwrapped.dt, surface_monitor=monitor)
    obs, _ = env.reset(seed=0)
    lo = hi = 1.0
    while True:
        obs, _, terminated, truncated, info = env.step(policy.predict(obs)[0])
        lo, hi = min(lo, info["state"]["nz_g"]), max(hi, info["state"]["nz_g"])
        if terminated or truncated:
            break
    inside = info["end_reason"] == "time_limit" and OVER_G_G[0] < lo and hi < OVER_G_G[1]
    assert inside == monitor
    assert policy.degraded == monitor
