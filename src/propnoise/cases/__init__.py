"""Worked cases: the X-57 cruise propeller study (`x57`), its Pareto sweeps (`sweep`) and figures
(`plotting`)."""
