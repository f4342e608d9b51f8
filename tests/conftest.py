"""Shared fixtures: one JSBSim plant per test module (building one takes ~50 ms)."""

import pytest

from nnfc_gym.plant import F18Model, F18Plant


@pytest.fixture(scope="module")
def plant() -> F18Plant:
    return F18Plant()


@pytest.fixture(scope="session")
def model() -> F18Model:
    return F18Model()


def pytest_addoption(parser):
    parser.addoption("--runslow", action="store_true", default=False, help="run slow tests")


def pytest_collection_modifyitems(config, items):
    if config.getoption("--runslow"):
        return
    skip = pytest.mark.skip(reason="slow: run with --runslow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)
