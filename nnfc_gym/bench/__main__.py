"""``python -m nnfc_gym.bench``: the ``nnfc-bench`` command."""

from nnfc_gym.bench.cli import console

if __name__ == "__main__":
    console()
