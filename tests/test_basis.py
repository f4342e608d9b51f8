"""Tests for agents.basis and the NN2 basis of Eq. 30 (shapes, ordering, vectorization)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from agents.basis import gaussian_rbf, gaussian_rbf_2d, monomials, sigma_pi
from agents.nn2 import (
    MACH_CENTRES,
    NN2,
    NN2Config,
    neighbour_widths,
    nn2_base,
    nn2_basis,
    nn2_basis_channels,
)

RNG = np.random.default_rng(1234)


def test_gaussian_rbf_values_and_shape() -> None:
    c = np.array([0.0, 1.0, 3.0])
    w = np.array([0.5, 1.0, 2.0])
    phi = gaussian_rbf(np.array([[0.0, 1.0], [3.0, 5.0]]), c, w)
    assert phi.shape == (2, 2, 3)
    assert phi[0, 0, 0] == 1.0 and phi[0, 1, 1] == 1.0 and phi[1, 0, 2] == 1.0
    assert gaussian_rbf(1.5, c, w)[1] == pytest.approx(np.exp(-0.5 * 0.25))
    assert gaussian_rbf(5.0, c, w)[2] == pytest.approx(np.exp(-0.5))  # one width away


def test_gaussian_rbf_2d_is_product_of_1d() -> None:
    cxy = RNG.normal(size=(6, 2))
    wxy = RNG.uniform(0.2, 1.0, size=(6, 2))
    x = RNG.normal(size=(4, 3))
    y = RNG.normal(size=(4, 3))
    phi = gaussian_rbf_2d(x, y, cxy, wxy)
    assert phi.shape == (4, 3, 6)
    ref = gaussian_rbf(x, cxy[:, 0], wxy[:, 0]) * gaussian_rbf(y, cxy[:, 1], wxy[:, 1])
    np.testing.assert_allclose(phi, ref, rtol=1e-13)


def test_monomials() -> None:
    x = np.array([0.0, -2.0, 0.5])
    m = monomials(x, 3)
    assert m.shape == (3, 4)
    np.testing.assert_array_equal(m[:, 0], 1.0)  # 0^0 = 1
    np.testing.assert_allclose(m, np.stack([x**0, x, x**2, x**3], -1))
    assert monomials(2.0, 0).shape == (1,)


def test_sigma_pi_ordering_and_broadcasting() -> None:
    a = RNG.normal(size=(5, 3))
    b = RNG.normal(size=(5, 4))
    c = RNG.normal(size=(1, 2))  # broadcasts over the leading dim
    out = sigma_pi(a, b, c)
    assert out.shape == (5, 3 * 4 * 2)
    for i, j, k in itertools.product(range(3), range(4), range(2)):
        np.testing.assert_allclose(out[:, (i * 4 + j) * 2 + k], a[:, i] * b[:, j] * c[0, k])
    np.testing.assert_array_equal(sigma_pi(a), a)


def test_mach_centres_design() -> None:
    c = np.array(MACH_CENTRES)
    assert c.size == 21 and np.all(np.diff(c) > 0)
    assert c[0] == pytest.approx(0.3) and c[-1] == pytest.approx(1.6)
    gaps = np.diff(c)
    transonic = (c[:-1] >= 0.85) & (c[1:] <= 1.15)
    assert gaps[transonic].max() <= 0.05 + 1e-12  # dense near Mach 1
    assert gaps[~transonic].min() >= 0.05 - 1e-12
    w = neighbour_widths(c)
    assert w[0] == pytest.approx(gaps[0]) and w[-1] == pytest.approx(gaps[-1])
    np.testing.assert_allclose(w[1:-1], 0.5 * (gaps[:-1] + gaps[1:]))


def test_nn2_basis_shape_and_k_major_ordering() -> None:
    cfg = NN2Config()
    assert cfg.n_basis == 840 and cfg.n_base == 210
    mach, alpha, h, u = 0.93, 0.12, 23000.0, 1.7
    beta = nn2_basis(mach, alpha, h, u, cfg, channel=1)
    assert beta.shape == (840,)
    phi = np.exp(-0.5 * ((mach - np.array(cfg.mach_centres)) / np.array(cfg.mach_widths)) ** 2)
    hn, un = h / 40000.0, u / cfg.u_scale[1]
    for k, l, m, n in itertools.product(range(21), range(5), range(2), range(4)):
        j = ((k * 5 + l) * 2 + m) * 4 + n
        assert beta[j] == pytest.approx(phi[k] * alpha**l * hn**m * un**n, rel=1e-12, abs=1e-300)


def test_nn2_basis_vectorized_matches_loop() -> None:
    cfg = NN2Config()
    mach = RNG.uniform(0.3, 1.6, size=(4, 5))
    alpha = RNG.uniform(-0.1, 0.5, size=(4, 5))
    h = RNG.uniform(0.0, 40000.0, size=(4, 5))
    u = RNG.uniform(-6.0, 6.0, size=(4, 5, 3))
    beta = nn2_basis_channels(mach, alpha, h, u, cfg)
    assert beta.shape == (4, 5, 3, 840)
    base = nn2_base(mach, alpha, h, cfg)
    assert base.shape == (4, 5, 210)
    for i, j in itertools.product(range(4), range(5)):
        for ch in range(3):
            ref = nn2_basis(mach[i, j], alpha[i, j], h[i, j], u[i, j, ch], cfg, channel=ch)
            np.testing.assert_allclose(beta[i, j, ch], ref, rtol=1e-13, atol=0.0)
        np.testing.assert_allclose(base[i, j], nn2_base(mach[i, j], alpha[i, j], h[i, j], cfg))
    # single-channel vectorized call agrees too
    np.testing.assert_allclose(
        nn2_basis(mach, alpha, h, u[..., 2], cfg, channel=2), beta[..., 2, :], rtol=1e-13
    )


def test_nn2_fast_path_matches_reference_basis() -> None:
    nn = NN2()
    nn.weights[:] = RNG.normal(0.0, 0.01, size=(3, 840))
    v = np.array([2.0, -1.0, 0.3])
    u_ad, beta, info = nn.output(1.02, 0.21, 31000.0, v)
    np.testing.assert_allclose(
        nn.base(1.02, 0.21, 31000.0), nn2_base(1.02, 0.21, 31000.0, nn.config)
    )
    ref = nn2_basis_channels(1.02, 0.21, 31000.0, v - u_ad, nn.config)
    np.testing.assert_allclose(beta, ref, rtol=1e-12, atol=1e-300)
    np.testing.assert_array_equal(info["u"], v - u_ad)
