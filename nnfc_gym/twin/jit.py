"""numba, the twin's compiler: :func:`njit` compiles a stage when numba is installed.

The twin's per-aircraft loops (the fused XML kernel, the Earth and frames, the air data, the
actuators) are static numba functions, compiled on first call and cached on disk
(``cache=True``: later processes load them instead of compiling). numba is the ``twin`` extra
(``pip install 'nnfc-gym[twin]'``, also pulled in by ``rl``); without it ``import nnfc_gym`` and
``import nnfc_gym.twin`` still work and the first twin call raises :class:`ImportError` saying
what to install.
"""

from __future__ import annotations

from collections.abc import Callable

try:
    import numba
except ImportError:  # pragma: no cover - exercised by the no-numba test in a subprocess
    numba = None

MISSING = (
    "nnfc_gym.twin needs numba (the twin's compiled kernels): pip install 'nnfc-gym[twin]' "
    "(or the 'rl' extra, which includes it)"
)


def require() -> None:
    """Raise :class:`ImportError` naming the extra to install when numba is missing."""
    if numba is None:
        raise ImportError(MISSING)


def njit(fn: Callable | None = None, *, inline: bool = False) -> Callable:
    """``numba.njit(cache=True, error_model="numpy")`` of ``fn`` (division by zero gives
    inf/NaN as in numpy; ``inline``: inlined into its callers, for a small per-element
    helper); without numba a stand-in that raises :class:`ImportError` (:data:`MISSING`)
    when called. Use as ``@njit`` or ``@njit(inline=True)``."""
    if fn is None:
        return lambda f: njit(f, inline=inline)
    if numba is None:

        def missing(*args, **kwargs):
            raise ImportError(MISSING)

        missing.__name__ = fn.__name__
        missing.__doc__ = fn.__doc__
        missing.py_func = fn
        return missing
    return numba.njit(cache=True, error_model="numpy", inline="always" if inline else "never")(fn)
