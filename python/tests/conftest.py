"""Shared fixtures: the golden data of the authors' Matlab code (crates/hill-core/tests/data/golden)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import hill

# The tests' helper modules beside this file (_close.py) import under every import mode:
# `--import-mode=importlib`, with which scripts/test runs these tests against the installed
# wheel, does not put the test folder on sys.path. The folder holds no package named hill,
# so the installed one is still what the tests import.
sys.path.insert(0, str(Path(__file__).resolve().parent))

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "crates" / "hill-core" / "tests" / "data" / "golden"


def _load(name: str) -> dict[str, np.ndarray]:
    path = GOLDEN / name
    if not path.exists():
        pytest.skip(f"golden file {path} not found")
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=np.float64)
    return {key: np.asarray(data[key]) for key in data.dtype.names or ()}


@pytest.fixture(scope="session")
def mtc_reference() -> dict[str, np.ndarray]:
    """Columns of mtc_reference.csv (2000 states, both muscles)."""
    return _load("mtc_reference.csv")


@pytest.fixture(scope="session")
def equilibrium_reference() -> dict[str, np.ndarray]:
    """Columns of equilibrium_reference.csv."""
    return _load("equilibrium_reference.csv")


MUSCLES = {1: hill.Params.flexor_2014(), 2: hill.Params.extensor_2014()}
