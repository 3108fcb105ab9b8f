"""Shared fixtures of the airfoil tests: one MH117 fit per test session, in a private cache."""

import pytest

from propnoise.airfoils import load_airfoil


@pytest.fixture(scope="session")
def airfoil_cache(tmp_path_factory):
    return tmp_path_factory.mktemp("airfoil_cache")


@pytest.fixture(scope="session")
def mh117(airfoil_cache):
    """MH117 with Prandtl–Glauert on (fitted once per session into a fresh cache folder)."""
    return load_airfoil("mh117", cache_dir=airfoil_cache)


@pytest.fixture(scope="session")
def mh117_incompressible(airfoil_cache, mh117):
    return load_airfoil("mh117", compressibility=False, cache_dir=airfoil_cache)
