"""Metrics and reward functions against analytic signals."""

import math

import numpy as np
import pytest

from nnfc_gym import metrics
from nnfc_gym.metrics import RewardConfig, settled_mask


def test_tracking_errors_floats_and_arrays():
    assert metrics.tracking_errors(10.0, 4.0, 5.0, 1.0, 0.0, 0.5) == (6.0, 4.0, -0.5)
    p_err, nz_err, b_err = metrics.tracking_errors(
        np.array([1.0, 2.0]), np.array([0.5, 3.0]), 1.0, np.array([1.0, 0.0]), 0.0, 0.0
    )
    np.testing.assert_array_equal(p_err, [0.5, -1.0])
    np.testing.assert_array_equal(nz_err, [0.0, 1.0])
    assert b_err == 0.0


def test_reward_terms_at_the_scales_are_the_weights():
    cfg = RewardConfig()
    # errors equal to the scales and rates equal to the rate limits
    terms = metrics.reward_terms(10.0, -1.0, 2.0, 40.0, -40.0, 82.0, cfg)
    assert terms == pytest.approx((1.0, 1.0, 0.5, 0.03))
    assert metrics.step_reward(10.0, -1.0, 2.0, 40.0, -40.0, 82.0, cfg) == pytest.approx(-2.53)
    assert metrics.step_reward(0.0, 0.0, 0.0, 0.0, 0.0, 0.0) == 0.0
    # quadratic: twice the error costs four times as much
    assert metrics.reward_terms(20.0, 0, 0, 0, 0, 0)[0] == pytest.approx(4.0)


def test_reward_vectorised_matches_scalar():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(6, 50)) * np.array([[10], [1], [2], [40], [40], [80]])
    cfg = RewardConfig(w_beta=2.0, p_scale_deg_s=5.0)
    vec = metrics.step_reward(*x, cfg)
    scal = [metrics.step_reward(*x[:, i], cfg) for i in range(x.shape[1])]
    np.testing.assert_allclose(vec, scal, rtol=1e-14)


@pytest.mark.parametrize(
    "kwargs",
    [{"p_scale_deg_s": 0.0}, {"w_nz": -1.0}, {"rate_limits_deg_s": (40.0, 0.0, 82.0)}],
)
def test_reward_config_rejects_bad_values(kwargs):
    with pytest.raises(ValueError, match=next(iter(kwargs))):
        RewardConfig(**kwargs)


def test_rms():
    t = np.linspace(0.0, 2.0, 20001)[:-1]  # whole periods of a 1 Hz sine
    assert metrics.rms(3.0 * np.sin(2 * np.pi * t)) == pytest.approx(3.0 / math.sqrt(2), 1e-6)
    assert metrics.rms([-2.0, 2.0]) == 2.0
    assert math.isnan(metrics.rms([]))


def _first_order(tau, t0, c0, c1, dt=1e-3, t_end=6.0):
    t = np.arange(0.0, t_end, dt)
    cmd = np.where(t >= t0 - 1e-12, c1, c0)
    y = np.where(t >= t0, c1 + (c0 - c1) * np.exp(-(t - t0) / tau), c0)
    return t, cmd, y


@pytest.mark.parametrize("tau", [0.2, 0.5])
@pytest.mark.parametrize(("c0", "c1"), [(1.0, 5.0), (0.0, -30.0)])
def test_first_order_settling_time_is_tau_ln_100(tau, c0, c1):
    dt = 1e-3
    t, cmd, y = _first_order(tau, 1.0, c0, c1, dt)
    m = metrics.first_order_step_metrics(t, cmd, y)
    assert m.step_time_s == pytest.approx(1.0)
    assert m.step_size == pytest.approx(c1 - c0)
    assert m.overshoot_pct == pytest.approx(0.0, abs=1e-9)
    assert abs(m.settling_time_s - tau * math.log(100.0)) < dt


def test_second_order_overshoot():
    zeta, wn, dt = 0.3, 4.0, 1e-4
    t = np.arange(0.0, 8.0, dt)
    t0 = 0.5
    tau = np.clip(t - t0, 0.0, None)
    wd = wn * math.sqrt(1 - zeta**2)
    phi = math.acos(zeta)
    y = 1.0 - np.exp(-zeta * wn * tau) * np.sin(wd * tau + phi) / math.sqrt(1 - zeta**2)
    cmd = (t >= t0).astype(float)
    m = metrics.first_order_step_metrics(t, cmd, y)
    expected = 100.0 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))  # 37.23 %
    assert m.overshoot_pct == pytest.approx(expected, abs=0.01)
    # 1 % band: the envelope exp(-zeta wn t)/sqrt(1-zeta^2) bounds the settling time
    envelope_bound = -math.log(0.01 * math.sqrt(1 - zeta**2)) / (zeta * wn)
    peak_time = math.pi / wd
    assert peak_time < m.settling_time_s <= envelope_bound


def test_largest_step_and_window_end():
    t = np.arange(0.0, 6.0, 0.01)
    cmd = np.select([t < 1.0, t < 3.0], [0.0, 1.0], -1.0)  # +1 step at 1 s, -2 step at 3 s
    y = np.where(t >= 3.0, -1.0, np.where(t >= 1.0, 1.0, 0.0))
    m = metrics.first_order_step_metrics(t, cmd, y)
    assert m.step_time_s == pytest.approx(3.0)
    assert m.step_size == pytest.approx(-2.0)
    assert m.settling_time_s == 0.0
    # a response still far off at the end of its window has not settled
    m2 = metrics.first_order_step_metrics(t, cmd, np.zeros_like(t))
    assert math.isnan(m2.settling_time_s)
    with pytest.raises(ValueError, match="no step"):
        metrics.first_order_step_metrics(t, np.ones_like(t), y)


def test_surface_rate_rms():
    dt = 0.01
    t = np.arange(201) * dt  # 200 differences over exactly two periods
    ramp = 10.0 * t  # 10 deg/s
    assert metrics.surface_rate_rms_deg_s(ramp, dt) == pytest.approx(10.0)
    sine = 5.0 * np.sin(2 * np.pi * t)  # rate amplitude 10 pi deg/s
    two = metrics.surface_rate_rms_deg_s(np.column_stack([ramp, sine]), dt)
    assert two.shape == (2,)
    assert two[0] == pytest.approx(10.0)
    assert two[1] == pytest.approx(10.0 * math.pi / math.sqrt(2), rel=2e-3)
    with pytest.raises(ValueError):
        metrics.surface_rate_rms_deg_s(ramp, 0.0)


def test_settled_mask_starts_settle_s_after_each_command_change():
    t = np.arange(0.0, 5.0, 0.125)  # exact in binary
    cmd = np.where(t < 1.0, 0.0, np.where(t < 3.0, 10.0, -10.0))  # changes at 1.0 and 3.0 s
    m = settled_mask(t, cmd, 0.75)
    since = np.where(t < 1.0, t, np.where(t < 3.0, t - 1.0, t - 3.0))
    np.testing.assert_array_equal(m, since >= 0.75)
    assert m.sum() == 40 - 3 * 6  # six samples (0.75 s) after each of the 3 changes
    assert settled_mask(t, cmd, 0.0).all()
    assert not settled_mask(t, np.full_like(t, 3.0), 10.0).any()
    assert settled_mask(np.zeros(0), np.zeros(0)).shape == (0,)
    with pytest.raises(ValueError, match="equal length"):
        settled_mask(t, cmd[:-1])
    with pytest.raises(ValueError, match="settle_s"):
        settled_mask(t, cmd, -1.0)
