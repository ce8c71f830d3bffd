"""Shared fixtures. Peers (Pinocchio, example-robot-data) are test extras: a test needing one is
skipped when it is missing, unless FTARM_REQUIRE_PEERS=1 (as in CI), where that is a failure."""

from __future__ import annotations

import json
import os
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest

import ftarm

REFERENCE = Path(__file__).resolve().parent.parent / "crates" / "ftarm-model" / "tests" / "data" / "ur5_dynamics_pinocchio.json"


def require(module: str):
    """Import a peer package, skipping (or failing under FTARM_REQUIRE_PEERS=1) if absent."""
    try:
        return __import__(module)
    except ImportError as e:
        if os.environ.get("FTARM_REQUIRE_PEERS") == "1":
            pytest.fail(f"peer package {module!r} is required (FTARM_REQUIRE_PEERS=1): {e}")
        pytest.skip(f"{module} not installed")


def erd_share_dir() -> Path:
    """The `share` folder that holds example-robot-data/robots (a data-only wheel)."""
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError as e:
        if os.environ.get("FTARM_REQUIRE_PEERS") == "1":
            pytest.fail(f"example-robot-data is required (FTARM_REQUIRE_PEERS=1): {e}")
        pytest.skip("example-robot-data not installed")
    for f in dist.files or []:
        s = str(f).replace("\\", "/")
        if s.endswith("example-robot-data/robots/ur_description/urdf/ur5_robot.urdf"):
            p = Path(dist.locate_file(f)).resolve()
            return p.parents[4]
    pytest.fail("example-robot-data is installed but its robots folder was not found")


@pytest.fixture(scope="session")
def erd_share() -> Path:
    return erd_share_dir()


@pytest.fixture(scope="session")
def ur5() -> ftarm.Robot:
    return ftarm.Robot.builtin("ur5")


@pytest.fixture(scope="session")
def reference() -> dict:
    return json.loads(REFERENCE.read_text())


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(0)
