"""The feedback-linearizing agents' degraded mode once their own surface monitor flags one
stabilator (agents.fl_policy.FLConfig.failed_stab_degraded, agents.allocation.allocate)."""

from __future__ import annotations

from dataclasses import replace

import gymnasium
import pytest

import nnfc_gym
import scenarios
from agents.allocation import allocate
from agents.fl_policy import FSR_LIMITS_G, FeedbackLinearizingPolicy, FLConfig
from nnfc_gym.bench import registry
from scenarios import Failure, Range
from scenarios.families import OVER_G_G

TRAVEL = ((-24.0, 10.5), (-24.0, 10.5), (-30.0, 30.0))


def test_allocate_limits_the_rudder_only_with_one_stabilator_flagged():
    d_des = (-4.0, -2.0, 12.0)
    healthy = allocate(d_des, (0.0, 0.0, 0.0), (False, False, False), TRAVEL, 0.0, 0.5)
    assert healthy[2] == 12.0  # nothing flagged: the rudder limit does not act
    flagged = allocate(d_des, (10.5, 0.0, 0.0), (True, False, False), TRAVEL, 0.0, 0.5)
    assert flagged[2] == 0.5
    assert allocate((-4.0, -2.0, -9.0), (10.5, 0.0, 0.0), (True, False, False), TRAVEL, 0.0,
                    0.5)[2] == -0.5  # fmt: skip
    # without the limit (the old call) the rudder keeps its full travel
    assert allocate(d_des, (10.5, 0.0, 0.0), (True, False, False), TRAVEL, 0.0)[2] == 12.0


@pytest.fixture(scope="module")
def ndi():
    return FeedbackLinearizingPolicy("ndi", FLConfig(inverse="exact", adapt=False))


@pytest.mark.parametrize("failed", [(True, False, False), (False, True, False)])
def test_flagged_stabilator_gives_the_healthy_one_no_roll_share(ndi, failed):
    """Degraded mode: the healthy stabilator takes the whole symmetric (pitch) share, 2 s - x,
    whatever the roll demand; the rudder keeps its travel (``failed_stab_rudder_deg`` None; with
    the flight condition given it is re-solved for yaw, tests/test_fl_protection.py); the CAS's
    g limits become the rolling-pull ones; reset leaves the mode."""
    ndi.reset()
    ndi.monitor.failed = failed  # as the monitor latches it (the agent's own detection)
    x = 10.5  # the failed surface's measured position (deg): a hard-over to the high end
    act = (x, 0.0, 0.0) if failed[0] else (0.0, x, 0.0)
    d_des = (-6.0, 2.0, 8.0)  # symmetric part -2 deg, roll +-4 deg, rudder 8 deg
    d = ndi.allocate(d_des, act)
    healthy = d[1] if failed[0] else d[0]
    assert healthy == pytest.approx(2.0 * -2.0 - x)  # roll weight 0: pitch only
    assert (d[0] if failed[0] else d[1]) == x
    assert d[2] == 8.0
    assert ndi.cas.config.envelope.nz_g == FSR_LIMITS_G
    ndi.reset()
    assert ndi.cas.config.envelope.nz_g == ndi.config.cas.envelope.nz_g != FSR_LIMITS_G


def test_no_degraded_mode_without_a_flag(ndi):
    ndi.reset()
    d = ndi.allocate((-6.0, 2.0, 8.0), (0.0, 0.0, 0.0))
    assert d == (-6.0, 2.0, 8.0)
    assert ndi.cas.config is ndi.config.cas


def test_hard_over_in_a_roll_doublet_stays_inside_the_g_limits():
    """The roll doublet at Mach 0.79, 7,900 ft with the left stabilator driven hard-over to
    +10.5 deg at 3.45 s (failure-campaign sample 12, seed 0): before the degraded mode nn1+nn2
    pulled the healthy stabilator nose-down with the roll demand and ended on -4 g; now it
    flies the 10 s inside the -3.0 / +7.5 g design limits. About 3 s of flight."""
    sc = scenarios.load("roll-doublet")
    initial = replace(sc.initial, mach=Range(0.789, 0.789), altitude_ft=Range(7894.0, 7894.0))
    failure = Failure("left_stabilator", "hard_over", None, 3.455, limit="high")
    sc = replace(sc, initial=initial, failures=(failure,))
    env = gymnasium.make(nnfc_gym.ENV_ID, scenario=sc)
    agent = registry.make("nn1+nn2", dt_s=env.unwrapped.dt, exact_alongside=False)
    obs, _ = env.reset(seed=0)
    agent.reset()
    nz = []
    while True:
        obs, _, terminated, truncated, info = env.step(agent.predict(obs)[0])
        nz.append(info["state"]["nz_g"])
        if terminated or truncated:
            break
    assert agent.monitor.failed == (True, False, False)  # its own detection
    assert info["end_reason"] == "time_limit"
    assert OVER_G_G[0] < min(nz) and max(nz) < OVER_G_G[1]
