"""Test-wide settings and fixtures."""

import importlib.util
import os
from pathlib import Path

import pytest

# OpenMDAO writes HTML reports and an ``<name>_out`` folder for every problem; tests need neither.
os.environ.setdefault("OPENMDAO_REPORTS", "0")

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def load_script():
    """``load_script("examples/x57_bemt.py")``: a repository script (examples/, scripts/),
    imported as a module from its path relative to the repository root."""

    def load(relative_path):
        path = REPO / relative_path
        spec = importlib.util.spec_from_file_location(path.stem, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module

    return load
