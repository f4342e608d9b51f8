"""``python -m nnfc_gym.bench``: the ``nnfc-bench`` command."""

from nnfc_gym.bench.cli import main

if __name__ == "__main__":
    raise SystemExit(main())
