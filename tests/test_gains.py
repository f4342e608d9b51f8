"""Tests for agents.gains: PD and first-order loop design (Kim & Calise 1997, Sec. III.C)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from agents.gains import AttitudeLoopGains, first_order_time_constant, pd_gains

SPECS = [(0.8, 0.707), (2.4, 0.5), (1.0, 0.9), (0.5, 0.3)]


def _free_response(kp: float, kd: float, t: np.ndarray) -> np.ndarray:
    """Exact e(t) of e'' + kd e' + kp e = 0, e(0) = 1, e'(0) = 0 (matrix exponential)."""
    A = np.array([[0.0, 1.0], [-kp, -kd]])
    step = expm(A * (t[1] - t[0]))
    x = np.array([1.0, 0.0])
    out = np.empty(t.size)
    for i in range(t.size):
        out[i] = x[0]
        x = step @ x
    return out


def test_default_attitude_gains_values() -> None:
    kp, kd = pd_gains(0.8, 0.707)
    wn = math.sqrt(kp)
    assert kd / (2.0 * wn) == pytest.approx(0.707, rel=1e-12)
    # ts = -ln(0.01 sqrt(1 - 0.707^2)) / (0.707 wn) = 0.8 s  ->  wn ~ 8.755 rad/s
    assert wn == pytest.approx(-math.log(0.01 * math.sqrt(1 - 0.707**2)) / (0.707 * 0.8))
    assert wn == pytest.approx(8.755, abs=1e-3)


@pytest.mark.parametrize(("ts", "zeta"), SPECS)
def test_pd_gains_envelope_and_simulated_settling(ts: float, zeta: float) -> None:
    kp, kd = pd_gains(ts, zeta)
    wn = math.sqrt(kp)
    assert kd == pytest.approx(2.0 * zeta * wn, rel=1e-12)
    # the exponential envelope exp(-zeta wn t)/sqrt(1 - zeta^2) reaches the 1% band at ts
    envelope_ts = math.exp(-zeta * wn * ts) / math.sqrt(1.0 - zeta**2)
    assert envelope_ts == pytest.approx(0.01, rel=1e-10)

    t = np.linspace(0.0, 3.0 * ts, 30001)
    e = _free_response(kp, kd, t)
    envelope = np.exp(-zeta * wn * t) / math.sqrt(1.0 - zeta**2)
    assert np.all(np.abs(e) <= envelope + 1e-9)
    outside = np.nonzero(np.abs(e) > 0.01)[0]
    t_settle = t[outside[-1] + 1]  # first instant after the last exit from the 1% band
    assert t_settle <= ts + 1e-3
    # and not absurdly early (the gains are not simply too high): within 35% of the envelope ts
    assert t_settle >= 0.65 * ts


def test_pd_gains_rejects_bad_damping() -> None:
    for zeta in (0.0, 1.0, 1.2, -0.5):
        with pytest.raises(ValueError):
            pd_gains(0.8, zeta)
    with pytest.raises(ValueError):
        pd_gains(-1.0, 0.7)


def test_first_order_time_constant_reaches_one_percent_at_ts() -> None:
    ts = 2.4
    tau = first_order_time_constant(ts)
    assert tau == pytest.approx(ts / math.log(100.0))
    # simulate y' = (1 - y)/tau from y(0) = 0 with a fine explicit-RK4 integration
    dt = 1e-4
    n = round(ts / dt)
    y = 0.0
    ys = np.empty(n + 1)
    ys[0] = y
    for i in range(n):
        k1 = (1 - y) / tau
        k2 = (1 - (y + 0.5 * dt * k1)) / tau
        k3 = (1 - (y + 0.5 * dt * k2)) / tau
        k4 = (1 - (y + dt * k3)) / tau
        y += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        ys[i + 1] = y
    err = 1.0 - ys
    assert err[-1] == pytest.approx(0.01, rel=1e-6)
    assert np.all(err[:-2] > 0.01)  # enters the band only at ts, monotonically (no overshoot)
    assert np.all(np.diff(ys) > 0)


def test_attitude_loop_gains_from_spec() -> None:
    g = AttitudeLoopGains.from_spec()
    kp, kd = pd_gains(0.8, 0.707)
    assert g.kp.shape == (3,) and g.kd.shape == (3,)
    np.testing.assert_array_equal(g.kp, np.full(3, kp))
    np.testing.assert_array_equal(g.kd, np.full(3, kd))
    with pytest.raises(ValueError):
        g.kp[0] = 1.0  # read-only
    g2 = AttitudeLoopGains.from_spec(settling_time_s=1.6, damping=0.5)
    assert np.all(g2.kp < g.kp)
