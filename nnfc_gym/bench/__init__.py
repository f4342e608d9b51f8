"""The scenario benchmark: ``nnfc-bench`` (``python -m nnfc_gym.bench``).

Runs agents (``agents.make``) on scenarios (``scenarios.load``/``expand``) in the
``nnfc_gym/F18-v0`` env and writes results.json / results.csv / summary.md, per-run time
histories (npz), figures and the paper-reproduction report. Modules: :mod:`.cli` (the
command), :mod:`.runner` (one run, metrics, the process pool), :mod:`.report` (files, report),
:mod:`.figures` (PNG figures).
"""

__all__ = ["main"]


def main(argv=None) -> int:
    """Run ``nnfc-bench`` with ``argv`` (default ``sys.argv[1:]``); returns the exit code."""
    from nnfc_gym.bench.cli import main as _main

    return _main(argv)
