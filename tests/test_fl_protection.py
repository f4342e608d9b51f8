"""Envelope protection of the feedback-linearizing agents on failures their surface monitor
cannot name, that leave them rolling, or that delay their feedback
(agents.fl_policy.FLConfig.yaw_balance, failed_stab_release_roll, delay_monitor,
nn2_margin_min; agents.allocation.yaw_balance, FeedbackDelayMonitor): unit checks and short
flights of failure-campaign samples (seed 0) that ended past the g limit before."""

from __future__ import annotations

import math
from dataclasses import replace

import gymnasium
import numpy as np
import pytest

import nnfc_gym
import scenarios
from agents.allocation import FeedbackDelayMonitor, allocate, yaw_balance
from agents.cas import attitude_trig
from agents.fl_policy import nn2_margins
from agents.nn2 import NN2
from nnfc_gym.bench import registry
from scenarios import Failure, Range
from scenarios.families import OVER_G_G

TRAVEL = ((-24.0, 10.5), (-24.0, 10.5), (-30.0, 30.0))
YAW_ROW = (-0.0004, 0.0004, -0.0025)  # dCn per deg (left stab, right stab, rudder)


def test_yaw_balance_keeps_the_yawing_moment_of_the_inverse():
    d_des = (8.0, -30.0, 4.0)
    stabs = (-4.0, -24.0)  # what the allocation gave (pitch before roll)
    rudder = yaw_balance(d_des, stabs, YAW_ROW)
    n_des = sum(n * d for n, d in zip(YAW_ROW, d_des, strict=True))
    n_got = sum(n * d for n, d in zip(YAW_ROW, (*stabs, rudder), strict=True))
    assert n_got == pytest.approx(n_des, abs=1e-15)


def test_allocate_rebalances_the_rudder_only_when_a_stabilator_moved():
    inside = (-4.0, -2.0, 12.0)
    assert allocate(inside, (0.0,) * 3, (False,) * 3, TRAVEL, 0.0, None, YAW_ROW) == inside
    d_des = (8.0, -30.0, 4.0)  # beyond travel: pitch priority cuts the roll part
    d = allocate(d_des, (0.0,) * 3, (False,) * 3, TRAVEL, 0.0, None, YAW_ROW)
    assert d[:2] == allocate(d_des, (0.0,) * 3, (False,) * 3, TRAVEL)[:2]
    assert d[2] == pytest.approx(yaw_balance(d_des, d[:2], YAW_ROW)) != d_des[2]


def _fly(sc: scenarios.Scenario, **config) -> tuple[str, float, float]:
    """nn1+nn2 on ``sc`` (seed 0) with FLConfig overrides: (end reason, min nz, max nz) in g."""
    env = gymnasium.make(nnfc_gym.ENV_ID, scenario=sc)
    agent = registry.make("nn1+nn2", dt_s=env.unwrapped.dt, exact_alongside=False)
    agent.config = replace(agent.config, **config)
    obs, _ = env.reset(seed=0)
    agent.reset()
    lo, hi = 1.0, 1.0
    while True:
        obs, _, terminated, truncated, info = env.step(agent.predict(obs)[0])
        nz = info["state"]["nz_g"]
        lo, hi = min(lo, nz), max(hi, nz)
        if terminated or truncated:
            return info["end_reason"], lo, hi


def _at(name: str, mach: float, altitude_ft: float, heading_deg: float, failure: Failure,
        duration_s: float | None = None) -> scenarios.Scenario:  # fmt: skip
    sc = scenarios.load(name)
    initial = replace(sc.initial, mach=Range.fixed(mach), altitude_ft=Range.fixed(altitude_ft),
                      heading_deg=Range.fixed(heading_deg))  # fmt: skip
    return replace(sc, initial=initial, failures=(failure,),
                   duration_s=duration_s or sc.duration_s)  # fmt: skip


def test_lost_stabilator_effectiveness_in_a_wind_up_turn_stays_inside_the_g_limits():
    """failure-campaign sample 32: the right stabilator loses its effectiveness (x0.005) at
    6.98 s of the wind-up turn (Mach 0.885, 14,738 ft). The monitor cannot see it (the surface
    still moves); pitch priority pins it at -24 deg and the inverse's rudder, solved for the
    roll that surface no longer gives, went to +27 deg: 8 deg of sideslip in a 150 deg/s roll
    and 10 g at 13.3 s. With the rudder re-solved for the yawing moment (``yaw_balance``) the
    18 s complete inside -3.0 / +7.5 g. About 4 s of flight."""
    failure = Failure("right_stabilator", "effectiveness", 0.0048, 6.984)
    end, lo, hi = _fly(_at("wind-up-turn", 0.8854, 14737.8, 344.56, failure))
    assert end == "time_limit"
    assert OVER_G_G[0] < lo and hi < OVER_G_G[1]


def test_stabilator_hard_over_in_a_high_g_turn_releases_the_roll_reference():
    """failure-campaign sample 47: the left stabilator hard-over to +10.5 deg at 0.48 s of the
    high-g turn (Mach 0.729, 14,736 ft). In the degraded mode the aircraft rolls at 100-130
    deg/s for good; tracking the roll reference wound the hedge and NN2's roll channel up and
    crossed 7.5 g at 18.1 s. With the roll reference following the aircraft
    (``failed_stab_release_roll``) the first 18.6 s stay inside the g limits. About 4 s."""
    failure = Failure("left_stabilator", "hard_over", None, 0.484, limit="high")
    end, lo, hi = _fly(_at("high-g-turn", 0.7294, 14736.3, 98.15, failure, duration_s=18.6))
    assert end == "time_limit"
    assert OVER_G_G[0] < lo and hi < OVER_G_G[1]


def test_nn2_margins_are_those_of_the_fixed_point():
    nn2 = NN2()
    rng = np.random.default_rng(0)
    nn2.weights[...] = rng.normal(0.0, 0.3, nn2.weights.shape)
    condition = (0.7, math.radians(4.0), 12000.0)
    _, _, info = nn2.output(*condition, (1.5, -0.4, 0.2))
    got = nn2_margins(nn2, nn2.base(*condition))
    assert got == pytest.approx(info["margin"].tolist(), rel=1e-9, abs=1e-12)
    nn2.weights[...] = 0.0  # weights that do not depend on u: margin 1
    assert nn2_margins(nn2, nn2.base(*condition)) == [1.0, 1.0, 1.0]


def test_nn2_does_not_adapt_into_the_fold_of_its_fixed_point():
    """failure-campaign sample 158: the right stabilator keeps 1.8 % of its effectiveness from
    0.55 s of the high-g turn (Mach 0.879, 8,917 ft), which no monitor sees. Under the
    persistent yaw error NN2's yaw margin (``1 + d u_ad / du``, Eq. 16) fell from 1 to 0 by
    19.9 s, where ``u_ad`` jumped from -4 to +16 rad/s^2 (the other branch of the fixed point)
    and the surfaces banged between their limits: 10 g. With the guard (``nn2_margin_min``)
    the 30 s complete inside -3.0 / +7.5 g. About 3 s of flight."""
    failure = Failure("right_stabilator", "effectiveness", 0.018, 0.549)
    end, lo, hi = _fly(_at("high-g-turn", 0.8786, 8917.1, 174.48, failure))
    assert end == "time_limit"
    assert OVER_G_G[0] < lo and hi < OVER_G_G[1]


def _pitching(delay_s: float = 0.0, bias_deg_s: float = 0.0, seconds: float = 6.0):
    """The monitor on a 1.3 Hz pitch oscillation (theta +-3 deg, wings level) whose measured q
    lags by ``delay_s`` and carries ``bias_deg_s``."""
    dt = 0.0058
    mon = FeedbackDelayMonitor(dt)
    w_rad_s, amp = 8.0, math.radians(3.0)
    for k in range(round(seconds / dt)):
        t = k * dt
        theta = amp * math.sin(w_rad_s * t)
        q = amp * w_rad_s * math.cos(w_rad_s * (t - delay_s)) + math.radians(bias_deg_s)
        mon.update((0.0, theta, 0.0), (0.0, q, 0.0), (0.0, q, 0.0), attitude_trig(0.0, theta))
    return mon


def test_delay_monitor_flags_a_delayed_pitch_rate_and_estimates_it():
    mon = _pitching(delay_s=0.12)
    assert mon.flagged == (False, True, False)
    assert 0.08 < mon.delays_s[1] < 0.14
    assert mon.detected_step[1] * mon.dt_s < 1.5  # s from the start


@pytest.mark.parametrize("bias_deg_s", [0.0, 5.0])
def test_delay_monitor_is_quiet_on_consistent_or_biased_rates(bias_deg_s):
    mon = _pitching(bias_deg_s=bias_deg_s)
    assert mon.flagged == (False, False, False)
    assert max(abs(e) for e in mon.estimates_s()) < 0.02


def test_delayed_pitch_rate_in_a_wind_up_turn_is_predicted_through():
    """failure-campaign sample 18: q reaches the agent 0.123 s late from 3.25 s of the wind-up
    turn (Mach 0.66, 9,438 ft). The 8.8 rad/s attitude loops lose about 60 deg of phase: a
    +-20 deg/s pitch limit cycle and 9.2 g. The delay monitor flags q about 1.2 s after the onset
    (estimate 0.10 s) and the Smith predictor (``FLConfig.delay_monitor``) holds the turn inside
    -3.0 / +7.5 g. About 4 s of flight."""
    failure = Failure(None, "sensor_delay", 0.1231, 3.248, signal="q_deg_s")
    end, lo, hi = _fly(_at("wind-up-turn", 0.6597, 9437.6, 99.52, failure))
    assert end == "time_limit"
    assert OVER_G_G[0] < lo and hi < OVER_G_G[1]
