"""Shared pytest configuration."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

# Keep numeric libraries to one thread per test process: the CI machine has 2 cores.
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

REPO = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO


@pytest.fixture(scope="session")
def broad_dir() -> Path:
    path = REPO / "data" / "broad"
    assert path.is_dir(), f"BROAD data missing at {path}"
    return path
