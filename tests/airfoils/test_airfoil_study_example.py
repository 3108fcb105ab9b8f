"""examples/airfoil_study.py: a user's coordinate file -> section model -> the case-1 sweep."""

from pathlib import Path

import numpy as np
import pytest

from propnoise.airfoils import TableAirfoil
from propnoise.airfoils.surrogate import CACHE_ENV_VAR

REPO = Path(__file__).resolve().parents[2]
DATA = Path(__file__).parent / "data"


@pytest.fixture()
def example(monkeypatch, airfoil_cache, load_script):
    monkeypatch.setenv(CACHE_ENV_VAR, str(airfoil_cache))
    return load_script("examples/airfoil_study.py")


def test_example_passes_the_users_section_to_the_sweep(example, monkeypatch, tmp_path, capsys):
    calls = {}

    def fake_run_sweep(case, **kwargs):
        calls.update(kwargs, case=case)
        return {"points": [{"success": True, "efficiency": 0.9}]}

    monkeypatch.setattr(example, "run_sweep", fake_run_sweep)
    # the default section (data/airfoils/mh117.dat) with NeuralFoil polars; the fit is the one
    # of tests/airfoils/test_neuralfoil_model.py (same cache, same key)
    code = example.main(["--points", "3", "--output", str(tmp_path / "out"), "--no-plots"])
    assert code == 0
    foil = calls["airfoil"]
    assert isinstance(foil, TableAirfoil) and foil.model == "neuralfoil"
    assert foil.area_coefficient == pytest.approx(0.0636, abs=5e-4)
    assert calls["case"] == 1 and calls["points"] == 3
    assert calls["output_dir"] == tmp_path / "out"
    r = foil.evaluate(np.radians([0.0, 4.0]), 1e6, 0.3)
    assert np.all(np.diff(r.cl) > 0)
    assert "area coefficient 0.06" in capsys.readouterr().out


def test_example_bad_coordinate_file_is_one_line_exit_2(example, tmp_path, capsys):
    bad = tmp_path / "open.dat"
    bad.write_text("OPEN\n" + "\n".join(f"{x:.3f} {0.05 * x * (1 - x):.4f}"
                                        for x in np.linspace(1, 0, 15)) + "\n")
    assert example.main([str(bad), "--no-plots", "--output", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "open.dat: the outline is open" in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.slow
def test_example_runs_a_two_point_sweep(example, tmp_path):
    """The real thing (about a minute): NACA 0012 from NeuralFoil, two sweep points."""
    code = example.main([str(DATA / "naca0012.dat"), "--points", "2", "--final-delta", "-0.5",
                         "--output", str(tmp_path / "out"), "--no-plots"])
    assert code == 0
    assert (tmp_path / "out" / "results.json").is_file()
