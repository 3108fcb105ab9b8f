"""Test-wide settings."""

import os

# OpenMDAO writes HTML reports and an ``<name>_out`` folder for every problem; tests need neither.
os.environ.setdefault("OPENMDAO_REPORTS", "0")
