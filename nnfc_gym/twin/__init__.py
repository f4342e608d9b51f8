"""A batched F/A-18 twin: thousands of aircraft per call, held to JSBSim.

Its per-aircraft stages are compiled by numba (the ``twin`` extra, also in ``rl``:
``pip install 'nnfc-gym[twin]'``; :mod:`nnfc_gym.twin.jit`); without numba this package still
imports and :class:`F18Twin` raises :class:`ImportError` saying what to install.

- :class:`F18Twin`: N aircraft stepped together (:mod:`nnfc_gym.twin.sim`), from the same
  XML as the JSBSim plant through a fused kernel (:mod:`nnfc_gym.twin.kernel`), on JSBSim's
  Earth (:mod:`nnfc_gym.twin.earth`) and integrators, with batched Dryden turbulence
  (:mod:`nnfc_gym.twin.turbulence`) and trim (:mod:`nnfc_gym.twin.trim`);
- :class:`F18TwinVectorEnv`: ``nnfc_gym/F18Twin-v0``, the tracking task as a Gymnasium
  vector env (:mod:`nnfc_gym.twin.vector_env`); ``nnfc_gym.twin.sb3.SB3TwinVecEnv`` for
  Stable-Baselines3 (``rl`` extra);
- :func:`nnfc_gym.twin.closed_loop.fly`: controllers flown on the twin, scored as the bench
  scores JSBSim runs; :mod:`nnfc_gym.twin.verify`: the JSBSim state copy of the tests.
"""

from nnfc_gym.twin.kernel import FusedFunctions
from nnfc_gym.twin.sim import F18Twin
from nnfc_gym.twin.vector_env import F18TwinVectorEnv

__all__ = ["F18Twin", "F18TwinVectorEnv", "FusedFunctions"]
