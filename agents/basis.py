"""Basis-function building blocks for the NN1/NN2 networks (Kim & Calise 1997).

Pure, vectorized numpy functions; every function broadcasts over arbitrary leading
dimensions and appends one trailing "feature" axis.

* :func:`gaussian_rbf`     -- 1-D Gaussian radial basis functions (NN2 Mach units, Eq. 30).
* :func:`gaussian_rbf_2d`  -- 2-D axis-aligned Gaussians (NN1 units phi_j(alpha, M), Eqs. 26-28).
* :func:`monomials`        -- polynomial ("sigma-pi") terms x^0 .. x^p.
* :func:`sigma_pi`         -- all products of one term from each feature group (flattened
  outer product, first group most significant).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["gaussian_rbf", "gaussian_rbf_2d", "monomials", "sigma_pi"]

_EXPONENTS: dict[int, np.ndarray] = {}


def gaussian_rbf(x: ArrayLike, centres: ArrayLike, widths: ArrayLike) -> NDArray[np.float64]:
    """1-D Gaussians ``exp(-0.5 ((x - c_k) / w_k)^2)``, shape ``(...,) -> (..., K)``.

    ``centres`` and ``widths`` are ``(K,)`` (same units as ``x``); ``widths`` is the standard
    deviation of each Gaussian (not the half-width). Peak value 1 at ``x == c_k``.
    """
    x = np.asarray(x, dtype=float)
    d = (x[..., None] - centres) / widths
    return np.exp(-0.5 * d * d)


def gaussian_rbf_2d(
    x: ArrayLike, y: ArrayLike, centres_xy: ArrayLike, widths_xy: ArrayLike
) -> NDArray[np.float64]:
    """Axis-aligned 2-D Gaussians, ``(...,), (...,) -> (..., K)``.

    ``phi_k = exp(-0.5 [((x - cx_k)/wx_k)^2 + ((y - cy_k)/wy_k)^2])`` with ``centres_xy`` and
    ``widths_xy`` of shape ``(K, 2)`` (column 0 for ``x``, column 1 for ``y``). Used for the NN1
    units phi_j(alpha, M) of Eqs. 26-28.
    """
    c = np.asarray(centres_xy, dtype=float)
    w = np.asarray(widths_xy, dtype=float)
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    dx = (x[..., None] - c[:, 0]) / w[:, 0]
    dy = (y[..., None] - c[:, 1]) / w[:, 1]
    return np.exp(-0.5 * (dx * dx + dy * dy))


def monomials(x: ArrayLike, max_power: int) -> NDArray[np.float64]:
    """Powers ``[x^0, x^1, ..., x^max_power]``, shape ``(...,) -> (..., max_power + 1)``.

    ``x^0`` is exactly 1 (also for ``x == 0``); integer exponents, so negative ``x`` is fine.
    """
    exps = _EXPONENTS.get(max_power)
    if exps is None:
        exps = _EXPONENTS.setdefault(max_power, np.arange(max_power + 1))
    return np.asarray(x, dtype=float)[..., None] ** exps


def sigma_pi(*features: ArrayLike) -> NDArray[np.float64]:
    """Sigma-pi products: the flattened outer product over the last axis of each group.

    For groups ``f1 (..., K1), f2 (..., K2), ...`` returns ``(..., K1*K2*...)`` with element
    ``f1[k1] * f2[k2] * ...`` at flat index ``((k1*K2 + k2)*K3 + k3)...`` (C order: the first
    group is the most significant / slowest index). Leading dimensions broadcast.
    """
    if not features:
        raise ValueError("sigma_pi needs at least one feature group")
    out = np.asarray(features[0], dtype=float)
    for j, f in enumerate(features[1:], start=1):
        f = np.asarray(f, dtype=float)
        # f's feature axis goes to trailing position j: (..., 1 x j, K_j)
        out = out[..., None] * f.reshape(*f.shape[:-1], *((1,) * j), f.shape[-1])
    return out.reshape(*out.shape[: out.ndim - len(features)], -1)
