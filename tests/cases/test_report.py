"""propnoise.cases.report: the docs' results tables come from the results files."""

import json
import re
from pathlib import Path

import numpy as np
import pytest

from propnoise.cases import report

ROOT = Path(__file__).resolve().parents[2]
GUIDE = ROOT / "docs" / "guide"


def _sweep_point(target, delta, eta, chord_tip, diameter=1.5, omega=236.0, success=True):
    radii = np.linspace(0.2, 0.7, 5)
    chord = np.array([0.05, 0.08, 0.07, 0.04, chord_tip])
    return {"delta_target_db": target, "delta_oaspl_db": delta, "oaspl_db": 90.0 + delta,
            "efficiency": eta, "thrust_n": 700.0, "power_w": 1.0e5, "omega_rad_s": omega,
            "diameter_m": diameter, "radii_m": radii.tolist(), "chord_m": chord.tolist(),
            "theta_rad": np.deg2rad(np.linspace(60, 25, 5)).tolist(),
            "np_n_per_m": [1.0] * 5, "tp_n_per_m": [1.0] * 5, "success": success,
            "iterations": 17, "wall_s": 2.5, "message": "", "model_evaluations": 23,
            "backward_pass": None}


def _write(path, data):
    path.mkdir(parents=True)
    (path / "results.json").write_text(json.dumps(data))


@pytest.fixture
def results(tmp_path):
    res = tmp_path / "results"
    _write(res / "x57_case1", {
        "case": 1, "oaspl_ref_db": 91.2345,
        "versions": {"propnoise": "9.8.7", "numpy": "1.2.3", "scipy": "4.5.6",
                     "openmdao": "7.8.9"},
        "points": [_sweep_point(0.0, 0.0, 0.912345, 0.0171),
                   _sweep_point(-0.5, -0.4987, 0.876543, 0.0123, success=False)]})
    # no "versions": an older results file
    _write(res / "x57_case2", {
        "case": 2, "oaspl_ref_db": 88.7766,
        "points": [_sweep_point(0.0, 0.0, 0.951111, 0.01, diameter=2.25, omega=179.25),
                   _sweep_point(-5.0, -5.0, 0.946666, 0.01, diameter=2.25, omega=123.75)]})
    trade = res / "x57_trade"
    (trade / "points").mkdir(parents=True)
    keys = []
    for i, (b, lim, ok) in enumerate([(3, None, True), (2, 91.0, False)]):
        rec = {"inputs": {"num_blades": b, "diameter_m": 1.8, "oaspl_max_db": lim},
               "outputs": {"efficiency": 0.934567, "oaspl_db": 88.4321} if ok else None,
               "success": ok, "message": "" if ok else "no start reached 700 N",
               "wall_s": 3.0}
        keys.append(f"k{i}")
        (trade / "points" / f"k{i}.json").write_text(json.dumps(rec))
    (trade / "study.json").write_text(json.dumps({"keys": keys}))
    return res


def _levels(point):
    eta = point["efficiency"]
    return {"efficiency": eta, "oaspl": 91.111, "oaspl_a": 74.444, "oaspl_a_broadband": 68.777,
            "oaspl_a_total": 75.888}


def test_tables_hold_the_results_numbers(results, tmp_path):
    docs = tmp_path / "docs"
    _write(results / "x57_case1_oaspl_a_total", json.loads(
        (results / "x57_case1" / "results.json").read_text()))
    report.generate(results, docs, figures=False, evaluate=_levels)
    case1 = (docs / "results" / "x57_case1.md").read_text()
    assert "91.23" in case1  # reference level
    assert "| +0.0 | +0.000 | 91.23 | +0.00 | 700.00 | 1.71 |" in case1
    assert "| -0.5 | -0.499 | 87.65 | -3.58 |" in case1
    assert "**no**" in case1  # the failed point is flagged
    assert "numpy 1.2.3" in case1 and "openmdao 7.8.9" in case1
    assert "bit for bit only with the same versions" in case1
    assert "Section model" not in case1  # no sweep_settings.json: nothing invented
    assert "`python examples/x57_case1.py`" in case1
    # chord centroid of the synthetic blade, computed here independently
    r, c = np.linspace(0.2, 0.7, 5), np.array([0.05, 0.08, 0.07, 0.04, 0.0171])
    assert f"| {100 * (c @ r) / c.sum():.1f} |" in case1

    case2 = (docs / "results" / "x57_case2.md").read_text()
    assert "88.78" in case2 and "| 2.250 | 179.2 |" in case2 and "| 123.8 |" in case2
    assert "not recorded" in case2  # no versions field: said so, not invented
    # tip helical Mach at 77.2 m/s, ISA at 10 m: c0 = sqrt(1.4 R T), T = 288.15 - 0.0065 * 10 K
    c0 = np.sqrt(1.4 * 287.05287 * (288.15 - 0.0065 * 10.0))
    assert f"| {np.hypot(77.2, 1.125 * 179.25) / c0:.3f} |" in case2

    trade = (docs / "results" / "x57_trade_study.md").read_text()
    assert "| 3 | 1.8 | free | 93.46 | 88.43 | converged |" in trade
    assert "| 2 | 1.8 | 91 | failed | failed | failed: no start reached 700 N |" in trade

    bb = (docs / "results" / "broadband_x57.md").read_text()
    assert "74.44" in bb and "68.78" in bb and "75.89" in bb

    costs = (docs / "results" / "x57_costs.md").read_text()
    assert "| 5.0 | 34 | 46 | 1/2 |" in costs


def test_missing_folders_get_a_note_not_a_table(results, tmp_path):
    docs = tmp_path / "docs"
    report.generate(results, docs, figures=False, evaluate=_levels)
    for name in ("x57_takeoff", "x57_case2_dmax3", "broadband_x57"):
        text = (docs / "results" / f"{name}.md").read_text()
        assert "was absent" in text and "|" not in text


def test_takeoff_table_when_present(results, tmp_path):
    _write(results / "x57_takeoff", {"lamax_ref_db": 70.4321, "points": [
        {"delta_target_db": -1.0, "lamax_limit_db": 69.4321, "lamax_constrained_db": 69.4321,
         "mission_energy_j": 12.3456e6, "climb_energy_j": 2.5e6, "efficiency": 0.9012,
         "lamax_db": {"centreline_2500m": 69.4321, "sideline_450m": 66.789},
         "success": True, "iterations": 12, "wall_s": 3.0}]})
    report.generate(results, tmp_path / "docs", figures=False, evaluate=_levels)
    text = (tmp_path / "docs" / "results" / "x57_takeoff.md").read_text()
    assert "70.43" in text and "| -1.0 | 69.43 | 69.43 | 12.346 | 2.500 | 90.12 |" in text
    assert "LAmax tones centreline 2500 m" in text and "66.79" in text
    assert "centreline_2500m" not in text  # titles in words, not keys
    assert "LAmax total" not in text and "EPNL" not in text  # not recorded: no columns


def test_takeoff_table_shows_the_total_and_epnl_and_the_settings(results, tmp_path):
    _write(results / "x57_takeoff", {"lamax_ref_db": 62.5, "metric": "la_total", "points": [
        {"delta_target_db": 0.0, "lamax_constrained_db": 62.5, "metric": "la_total",
         "ground": "impedance", "flow_resistivity_pa_s_m2": 2.0e5, "incidence": True,
         "lamax_db": {"centreline_2500m": 57.123}, "lamax_total_db": {"centreline_2500m": 62.456},
         "epnl_db": {"centreline_2500m": 71.987}, "success": True}]})
    report.generate(results, tmp_path / "docs", figures=False, evaluate=_levels)
    text = (tmp_path / "docs" / "results" / "x57_takeoff.md").read_text()
    assert "LAmax total centreline 2500 m, dB(A)" in text and "EPNL centreline 2500 m" in text
    assert "| 57.12 | 62.46 | 71.99 |" in text
    assert "metric la_total" in text and "ground impedance" in text


def test_trade_versions_from_the_records(results, tmp_path):
    path = results / "x57_trade" / "points" / "k0.json"
    rec = json.loads(path.read_text())
    rec["versions"] = {"propnoise": "0.3.0", "numpy": "2.4.6", "scipy": "1.17.1",
                       "openmdao": "3.45.1"}
    path.write_text(json.dumps(rec))
    report.generate(results, tmp_path / "docs", figures=False, evaluate=_levels)
    text = (tmp_path / "docs" / "results" / "x57_trade_study.md").read_text()
    assert "Versions: propnoise 0.3.0, numpy 2.4.6, scipy 1.17.1, openmdao 3.45.1." in text


def test_cli_refuses_a_missing_results_folder(tmp_path, capsys):
    assert report.main(["--results", str(tmp_path / "nope"), "--output", str(tmp_path)]) == 2
    assert "--results" in capsys.readouterr().err


def test_paper_claims_from_the_results(results):
    case1 = report.load_json(results / "x57_case1")
    case1["points"][1]["success"] = True
    case2 = report.load_json(results / "x57_case2")
    text = report.paper_claims_table(case1, case2)
    # efficiency cost of the synthetic fronts: 91.2345 - 87.6543 and 95.1111 - 94.6666 points
    assert "3.6 points for 0.5 dB" in text
    assert "0.44 points" in text
    assert "179.2 → 123.8 rad/s" in text
    # actuator-disk limit, momentum theory, ISA 10 m: eta = 2 / (1 + sqrt(1 + T / (q A)))
    rho = 1.225 * (1 - 0.0065 * 10 / 288.15) ** 4.2559
    q_a = 0.5 * rho * 77.2**2 * np.pi * 0.75**2
    assert f"{200 / (1 + np.sqrt(1 + 700 / q_a)):.1f}%" in text
    assert "| Case 1: 95.2% unconstrained | 91.23%" in text
    assert report.paper_claims_table().count("|") == 0


def test_incomplete_sweep_is_flagged_and_its_section_named(results, tmp_path):
    (results / "x57_case1" / "sweep_settings.json").write_text(json.dumps(
        {"targets": [0.0, -0.5, -1.0], "airfoil": "naca0012-neuralfoil",
         "airfoil_model": "neuralfoil"}))
    report.generate(results, tmp_path / "docs", figures=False, evaluate=_levels)
    text = (tmp_path / "docs/results/x57_case1.md").read_text()
    assert "Incomplete: 2 of 3 points" in text
    assert "Section model: naca0012-neuralfoil section, NeuralFoil." in text


INCLUDES = {"x57_study.md": ["x57_case1.md", "x57_case2.md", "x57_case2_dmax3.md",
                             "x57_paper_claims.md", "x57_costs.md", "x57_analytic.md"],
            "broadband.md": ["broadband_x57.md", "broadband_x57_tripped.md",
                             "broadband_x57_case2.md"],
            "trade_studies.md": ["x57_trade_study.md"],
            "takeoff_study.md": ["x57_takeoff.md", "x57_takeoff_tones_rigid.md"]}


@pytest.mark.parametrize("page", sorted(INCLUDES))
def test_guide_pages_include_the_generated_tables(page):
    text = (GUIDE / page).read_text()
    for table in INCLUDES[page]:
        assert re.search(r"```\{include\} \.\./results/" + re.escape(table), text), table
        assert (ROOT / "docs" / "results" / table).exists(), table
    assert "python -m propnoise.cases.report" in text


def test_stale_hand_copied_numbers_are_gone():
    x57 = (GUIDE / "x57_study.md").read_text()
    # rows of the old hand-copied case-2 table (OASPL_ref 89.09 dB, 842 iterations)
    assert "| +0.0 | +0.000 | 95.18 | +0.00 | 2.250 | 179.2 |" not in x57
    assert "OASPL<sub>ref</sub> = 89.09" not in x57
    assert "| case 2, D ≤ 2.25 m | 25.0 | 21.4 | 842 |" not in x57
    assert "| +0.0 | +0.000 | 92.19 | +0.00 | 700.00 | 1.7 | 44.9 |" not in x57
    bb = (GUIDE / "broadband.md").read_text()
    assert "| unconstrained optimum (both fronts) | 92.19 |" not in bb
    # the December 2026 hand-copied analytic cross-check and take-off tonal front rows
    assert "| +0.0 | 91.99 | 2.25 | | +0.0 | 95.05 | 2.25 | 181.4 |" not in x57
    assert "the report does not regenerate them" not in x57
    takeoff = (GUIDE / "takeoff_study.md").read_text()
    assert "| +0.0 | 53.90 | 55.41 | 44.82 |" not in takeoff
    assert "not regenerated by the report" not in bb


def test_figures_keep_legends_and_the_limit_off_the_data(results, tmp_path, monkeypatch):
    """Issue 20 item 10: no legend inside an axes; a far actuator-disk limit (98.8 % at
    D = 2.25 m) does not stretch the y range (the front fills the plot); titles are words,
    not folder keys."""
    pytest.importorskip("matplotlib")
    import matplotlib.figure

    from propnoise.cases import plotting

    (results / "x57_case2" / "sweep_settings.json").write_text(
        json.dumps({"airfoil": "mh117", "airfoil_model": "auto"}))
    data = report.load_json(results / "x57_case2")
    made = []
    original = matplotlib.figure.Figure.savefig

    def spy(self, *args, **kwargs):
        made.append(self)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", spy)
    plotting.plot_sweep(data, tmp_path)
    assert len(made) == 5  # chord, twist, loads, efficiency, rotation rate
    for fig in made:
        assert all(ax.get_legend() is None for ax in fig.axes)
        title = fig.get_suptitle() or fig.axes[0].get_title()
        assert title.startswith("X-57 case 2") and len(title) > 20
        assert "MH117 section, polar table" in title  # which section and model
    eff = made[3].axes[0]
    assert eff.get_ylim()[1] < 96.0  # the data reach 95.11 %; the limit is 98.8 %
    assert any("actuator-disk limit" in t.get_text() and "98.8" in t.get_text()
               for t in eff.texts)


def test_analytic_cross_check_from_the_results(results, tmp_path):
    _write(results / "x57_case1_analytic", {"case": 1, "points": [
        _sweep_point(0.0, 0.0, 0.9199, 0.0225), _sweep_point(-0.5, -0.5, 0.9142, 0.0100),
        _sweep_point(-1.0, -1.0, 0.8878, 0.0100)]})
    _write(results / "x57_case2_analytic", {"case": 2, "points": [
        _sweep_point(0.0, 0.0, 0.9505, 0.01, diameter=2.25, omega=181.4),
        _sweep_point(-5.0, -5.0, 0.9456, 0.01, diameter=2.25, omega=124.5)]})
    report.generate(results, tmp_path / "docs", figures=False, evaluate=_levels)
    text = (tmp_path / "docs" / "results" / "x57_analytic.md").read_text()
    assert "| +0.0 | 91.99 | 2.25 |  | +0.0 | 95.05 | 2.25 | 181.4 |" in text
    assert "| -1.0 | 88.78 | 1.00 |  |  |  |  |  |" in text
    # efficiency paid, first to last point: 91.99 - 88.78 and 95.05 - 94.56 points; the MH117
    # case-1 fixture has no converged second point (no number), its case 2 pays 95.11 - 94.67
    assert "case 1 pays 3.21 (MH117: —) points" in text
    assert "case 2 pays 0.49 (MH117: 0.44) points" in text
    assert "bound from -0.5 (MH117: —) dB on" in text
    assert "`python examples/x57_case1.py --airfoil analytic`" in text


def test_tripped_and_case2_broadband_tables(results, tmp_path):
    seen = []

    def levels(point):
        seen.append(point["delta_target_db"])
        return _levels(point)

    case2 = json.loads((results / "x57_case2" / "results.json").read_text())
    _write(results / "x57_case2_oaspl_a_total", case2)
    _write(results / "x57_case1_oaspl_a_total_tripped", json.loads(
        (results / "x57_case1" / "results.json").read_text()))
    report.generate(results, tmp_path / "docs", figures=False, evaluate=levels)
    tripped = (tmp_path / "docs" / "results" / "broadband_x57_tripped.md").read_text()
    assert "tripped BPM model" in tripped and "--boundary-layer tripped" in tripped
    assert tripped.count("| unconstrained optimum |") == 1 and "tonal OASPL, the paper" not in \
        tripped
    bb2 = (tmp_path / "docs" / "results" / "broadband_x57_case2.md").read_text()
    assert "| diameter, m | Ω, rad/s |" in bb2 and "| 2.250 | 123.8 |" in bb2
    assert "74.44" in bb2 and "68.78" in bb2
    case1_missing = (tmp_path / "docs" / "results" / "broadband_x57.md").read_text()
    assert "was absent" in case1_missing  # no case-1 front on the total in this fixture


def test_takeoff_tones_table_interpolates_the_path_at_the_microphone(results, tmp_path):
    x = [2000.0, 2400.0, 2600.0, 3000.0]
    h = [80.0, 95.0, 99.0, 120.0]
    omega = [210.0, 200.0, 180.0, 190.0]
    _write(results / "x57_takeoff_tones_rigid", {"lamax_ref_db": 53.9, "metric": "la",
                                                 "points": [{
        "delta_target_db": 0.0, "lamax_constrained_db": 53.9, "metric": "la",
        "ground": "rigid", "incidence": False, "efficiency": 0.92169,
        "actuator_disk_efficiency": 0.9741, "lamax_db": {"centreline_2500m": 53.9},
        "sel_db": {"centreline_2500m": 55.41}, "sel_total_db": {"centreline_2500m": 60.0},
        "position_m": [[xi, 0.0, hi] for xi, hi in zip(x, h, strict=True)],
        "omega_rad_s": omega, "microphone_names": ["centreline_2500m"],
        "microphone_position_m": [[2500.0, 0.0, 1.2]], "chord_m": [0.1] * 5, "success": True,
        "iterations": 122, "wall_s": 56.0}]})
    asked = []

    def heard(point):
        asked.append(point["delta_target_db"])
        return {"centreline_2500m": 62.7654}

    report.generate(results, tmp_path / "docs", figures=False, evaluate=_levels, heard=heard)
    assert asked == [0.0]
    text = (tmp_path / "docs" / "results" / "x57_takeoff_tones_rigid.md").read_text()
    assert "rigid ground, axial propellers" in text and "--ground rigid" in text
    assert "SEL tones centreline 2500 m, dB(A)" in text
    assert "LAmax total centreline 2500 m, grass + incidence, dB(A)" in text
    # at x = 2500 m, half way between the 2400 m and 2600 m nodes
    assert "SEL total centreline 2500 m, dB(A)" in text
    assert ("| 92.17 | 97.4 | 53.90 | 55.41 | 60.00 | 62.77 | 190.0 | 97.0 | 122 | 56.0 | yes |"
            in text)


def test_takeoff_axial_against_pitched(results, tmp_path):
    point = {"delta_target_db": 0.0, "lamax_constrained_db": 62.76, "metric": "la_total",
             "lamax_db": {"centreline_2500m": 57.19, "sideline_1000m_left": 42.70},
             "lamax_total_db": {"centreline_2500m": 62.76, "sideline_1000m_left": 44.74},
             "epnl_db": {"centreline_2500m": 73.77},
             "noise_history": {"thrust_n": [101.0, 110.0]},
             "axial": {"model": "axial BEMT", "lamax_db": {"centreline_2500m": 53.98},
                       "lamax_total_db": {"centreline_2500m": 57.36,
                                          "sideline_1000m_left": 43.30},
                       "epnl_db": {"centreline_2500m": 69.32}, "thrust_n": [100.0, 100.0]},
             "success": True}
    _write(results / "x57_takeoff", {"lamax_ref_db": 62.76, "metric": "la_total",
                                     "points": [point]})
    report.generate(results, tmp_path / "docs", figures=False, evaluate=_levels)
    text = (tmp_path / "docs" / "results" / "x57_takeoff.md").read_text()
    assert "LAmax total centreline 2500 m, axial rotor, dB(A)" in text and "| 57.36 |" in text
    assert ("| +0.0 | 57.36 → 62.76 (+5.40) | 43.30 → 44.74 (+1.44) | 53.98 → 57.19 (+3.21) "
            "| 69.32 → 73.77 (+4.45) | +1.00 … +10.00 |") in text
