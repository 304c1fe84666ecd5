"""Shared fixtures. The library comes from $ISEAM_LIBRARY (ctest sets it to the
freshly built target) or the usual search (iseam.library_candidates())."""

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

import iseam
from iseam import models

REPO = Path(__file__).resolve().parents[3]
HEADER = REPO / "include" / "iseam" / "iseam.h"


@pytest.fixture(scope="session")
def library():
    """Loads the library once; a missing library fails the tests that need it
    (a skip would hide a broken build)."""
    return iseam.load_library()


@pytest.fixture(scope="session")
def torus_arrays():
    return models.torus(8, 6)


@pytest.fixture(scope="session")
def sphere_arrays():
    return models.cube_sphere(3)


@pytest.fixture(scope="session")
def torus_atlas(library, torus_arrays):
    V, F, UV = torus_arrays
    return iseam.build(positions=V, facets=F, uvs=UV, scale=4)


@pytest.fixture
def rng():
    return np.random.default_rng(1234)


def cli_path():
    """The command-line tool: $ISEAM_CLI (must exist when set), else <repo>/build/bin/iseam or None."""
    env = os.environ.get("ISEAM_CLI")
    if env:
        assert Path(env).is_file(), f"ISEAM_CLI={env} does not exist"
        return env
    default = REPO / "build" / "bin" / "iseam"
    return str(default) if default.is_file() else shutil.which("iseam")
