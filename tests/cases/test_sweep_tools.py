"""Sweep bookkeeping and case facts that do not need an optimization run."""

import json
import os

import numpy as np
import pytest

from propnoise.cases import sweep, x57


def test_targets_are_evenly_spaced_from_zero():
    assert sweep.sweep_targets(11, -1.0) == pytest.approx(np.linspace(0, -1, 11))
    assert sweep.sweep_targets(1, -5.0) == [0.0]
    with pytest.raises(ValueError, match="points"):
        sweep.sweep_targets(0, -1.0)


def test_default_output_dirs():
    assert str(sweep.default_output_dir(1)) == os.path.join("results", "x57_case1")
    assert str(sweep.default_output_dir(2)) == os.path.join("results", "x57_case2")
    assert str(sweep.default_output_dir(2, 3.0)) == os.path.join("results", "x57_case2_dmax3")
    assert str(sweep.default_output_dir(1, airfoil="analytic")) == os.path.join(
        "results", "x57_case1_analytic")


def test_analytic_mh117_fit_follows_the_xfoil_table():
    """The closed-form cross-check airfoil against the XFOIL polar it was fitted to."""
    from pathlib import Path

    polar = Path(__file__).resolve().parents[2] / "data" / "airfoils" / "mh117.polar"
    if not polar.exists():
        pytest.skip(f"{polar} not found")
    table = np.loadtxt(polar, comments="#")
    for re_number, cd_rtol in ((5e5, 0.08), (1e6, 0.13)):
        rows = table[(table[:, 0] == re_number) & (table[:, 1] >= -2) & (table[:, 1] <= 6)]
        assert len(rows) > 20
        airfoil, area = x57.analytic_mh117_fit()
        c = airfoil.evaluate(np.deg2rad(rows[:, 1]), np.full(len(rows), re_number),
                             np.zeros(len(rows)))
        assert np.max(np.abs(c.cl - rows[:, 2])) < 0.035
        assert np.max(np.abs(c.cd / rows[:, 3] - 1)) < cd_rtol
    assert 0.05 < area < 0.08  # MH117 is about 9.8% thick


def test_atomic_json_write_replaces_and_leaves_no_temporaries(tmp_path):
    path = tmp_path / "sub" / "results.json"
    sweep.write_json_atomic(path, {"a": [1.0, 2.0]})
    sweep.write_json_atomic(path, {"a": [3.0]})
    assert json.loads(path.read_text()) == {"a": [3.0]}
    assert sorted(p.name for p in path.parent.iterdir()) == ["results.json"]
    # NaN is not JSON: the writer refuses it and keeps the previous file intact.
    with pytest.raises(ValueError):
        sweep.write_json_atomic(path, {"a": float("nan")})
    assert json.loads(path.read_text()) == {"a": [3.0]}
    assert sorted(p.name for p in path.parent.iterdir()) == ["results.json"]


def test_unknown_optimizer_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="unknown optimizer 'COBYLA'.*SLSQP"):
        x57.make_problem(optimizer="COBYLA")
    with pytest.raises(ValueError, match="unknown optimizer"):
        sweep.run_sweep(1, points=2, output_dir=tmp_path / "x", optimizer="nope", stream=False)
    assert not (tmp_path / "x").exists()
    assert sweep.main(["--maxiter", "0", "--output", str(tmp_path / "y")], case=1) == 2
    assert not (tmp_path / "y").exists()


def test_missing_pyoptsparse_message():
    try:
        import pyoptsparse  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pyoptsparse.*--optimizer SLSQP"):
            x57.make_problem(optimizer="SNOPT")
        assert sweep.main(["--optimizer", "IPOPT", "--points", "1"], case=1) == 2
    else:
        pytest.skip("pyoptsparse is installed")


def test_delta_needs_reference():
    with pytest.raises(ValueError, match="oaspl_ref_db"):
        x57.make_problem(delta_oaspl_db=-0.5)
    with pytest.raises(ValueError, match="delta_oaspl_db must be finite"):
        x57.make_problem(delta_oaspl_db=float("nan"), oaspl_ref_db=90.0)
    with pytest.raises(ValueError, match="diameter_max"):
        x57.make_problem(case=2, diameter_max=0.5)
    with pytest.raises(ValueError, match="'maxiter'"):
        x57.make_problem(maxiter=0)
    with pytest.raises(ValueError, match="case"):
        x57.make_problem(case=3)


def test_actuator_disk_limit_matches_momentum_theory():
    """Closed form vs. solving the momentum balance T = 2 rho A (v + w) w for the induced w."""
    rho, v, thrust = 1.2238, 77.2, 700.0
    for diameter in (1.5, 2.25, 3.0):
        area = np.pi * diameter**2 / 4
        # quadratic in w: 2 rho A w^2 + 2 rho A v w - T = 0
        w = (-2 * rho * area * v + np.sqrt((2 * rho * area * v) ** 2 + 8 * rho * area * thrust)) / (
            4 * rho * area)
        eta_momentum = thrust * v / (thrust * (v + w))
        assert x57.actuator_disk_efficiency(thrust, v, rho, diameter) == pytest.approx(
            eta_momentum, rel=1e-12)
    # The numbers quoted in the README (ISA 10 m density).
    assert x57.actuator_disk_efficiency(thrust, v, rho, 1.5) == pytest.approx(0.974, abs=5e-4)
    assert x57.actuator_disk_efficiency(thrust, v, rho, 2.25) == pytest.approx(0.988, abs=5e-4)


def test_omega_bound_keeps_tip_below_hard_mach_limit():
    c0 = 340.26
    omega = x57.omega_upper_bound(2.25, c0)
    mach = np.hypot(x57.FLIGHT_SPEED_M_S, omega * 1.125) / c0
    assert mach == pytest.approx(x57.TIP_MACH_HARD_LIMIT, rel=1e-12)
    assert omega > x57.OMEGA_RAD_S  # the cruise rate must stay feasible


def test_resume_refuses_mismatched_targets(tmp_path):
    data = {"case": 1, "oaspl_ref_db": 90.0,
            "points": [{"delta_target_db": 0.0}, {"delta_target_db": -0.5}]}
    sweep.write_json_atomic(tmp_path / "results.json", data)
    with pytest.raises(ValueError, match="same --points"):
        sweep.run_sweep(1, points=4, final_delta=-1.0, output_dir=tmp_path, resume=True,
                        stream=False)
    with pytest.raises(ValueError, match=r"another study \(case 1\), not case 2"):
        sweep.run_sweep(2, points=3, final_delta=-1.0, output_dir=tmp_path, resume=True,
                        stream=False)
    # run with MH117 (the default), resumed with another section model
    sweep.write_json_atomic(tmp_path / sweep.SETTINGS_FILE,
                            {"diameter_max": 2.25, "optimizer": "SLSQP", "airfoil": "mh117"})
    from propnoise.airfoils import AnalyticAirfoil

    with pytest.raises(ValueError, match="airfoil='mh117', now airfoil='AnalyticAirfoil'"):
        sweep.run_sweep(1, points=3, final_delta=-1.0, output_dir=tmp_path, resume=True,
                        stream=False, airfoil=AnalyticAirfoil(), area_coefficient=0.07)


def test_progress_line():
    rec = {"delta_target_db": -0.2, "delta_oaspl_db": -0.19999, "efficiency": 0.93123,
           "iterations": 12, "wall_s": 3.4, "success": True, "message": ""}
    line = sweep.format_point(2, 11, rec)
    for piece in ("3/11", "-0.200", "0.93123", "12", "3.4 s", "ok"):
        assert piece in line


def test_make_problem_encodes_tables_1_to_3():
    from propnoise.airfoils import AnalyticAirfoil

    fast = {"airfoil": AnalyticAirfoil(), "area_coefficient": 0.07, "num_times": 16}
    prob = x57.make_problem(case=2, delta_oaspl_db=-2.0, oaspl_ref_db=90.0, diameter_max=3.0,
                            **fast)
    prob.final_setup()
    assert prob.get_val("altitude", units="m")[0] == 10.0
    assert prob.get_val("v", units="m/s")[0] == 77.2
    assert prob.get_val("hub_diameter", units="m")[0] == 0.3
    assert prob.get_val("observer_position", units="m").tolist() == [[[0.0, 0.0, -10.0]]]
    theta = np.rad2deg(prob.get_val("theta", units="rad")[0])
    assert theta[0] == pytest.approx(65.0) and theta[-1] == pytest.approx(25.0)
    assert np.all(prob.get_val("chord", units="m") == 0.10)
    dvs = prob.model.get_design_vars(use_prom_ivc=True)
    assert set(dvs) == {"chord", "theta", "diameter", "omega"}
    assert np.all(dvs["chord"]["lower"] == 0.01) and np.all(dvs["chord"]["upper"] == 0.5)
    assert np.allclose(np.rad2deg(dvs["theta"]["lower"]), 20.0)
    assert np.allclose(np.rad2deg(dvs["theta"]["upper"]), 90.0)
    assert dvs["diameter"]["lower"] == 0.75 and dvs["diameter"]["upper"] == 3.0
    # the starting rotation rate is moved onto its (tip Mach 0.97 at D = 3 m) upper bound
    assert prob.get_val("omega", units="rad/s")[0] == pytest.approx(dvs["omega"]["upper"])
    cons = prob.model.get_constraints(use_prom_ivc=True)
    assert cons["thrust"]["equals"] == 700.0
    assert cons["oaspl"]["equals"] == pytest.approx(88.0)
    assert cons["tip_mach"]["upper"] == pytest.approx(0.9)
    case1 = x57.make_problem(case=1, **fast)
    case1.final_setup()
    assert set(case1.model.get_design_vars(use_prom_ivc=True)) == {"chord", "theta"}
    assert set(case1.model.get_constraints(use_prom_ivc=True)) == {"thrust"}
    assert case1.get_val("omega", units="rad/s")[0] == 236.0
    assert case1.get_val("diameter", units="m")[0] == 1.5


def test_scaled_design_variables_and_responses_are_order_one():
    """What SLSQP sees: chord in 10 cm, twist in rad, omega in cruise units, -10 efficiency,
    thrust over its target, OASPL in dB from the reference."""
    from propnoise.airfoils import AnalyticAirfoil

    prob = x57.make_problem(case=2, delta_oaspl_db=-2.0, oaspl_ref_db=90.0,
                            airfoil=AnalyticAirfoil(), area_coefficient=0.07, num_times=16)
    prob.run_model()
    driver = prob.driver
    dvs = driver.get_design_var_values(driver_scaling=True)
    assert dvs["chord"] == pytest.approx(np.full(15, 1.0))
    assert dvs["theta"] == pytest.approx(prob.get_val("theta", units="rad")[0])
    assert dvs["omega"] == pytest.approx(prob.get_val("omega", units="rad/s") / 236.0)
    for value in dvs.values():
        assert np.all((0.1 < np.abs(value)) & (np.abs(value) < 10))
    obj = driver.get_objective_values(driver_scaling=True)["efficiency"]
    assert obj == pytest.approx(-10.0 * prob.get_val("efficiency"))
    cons = driver.get_constraint_values(driver_scaling=True)
    assert cons["thrust"] == pytest.approx(prob.get_val("thrust", units="N") / 700.0)
    assert cons["oaspl"] == pytest.approx(prob.get_val("oaspl")[0] - 90.0)
    assert cons["tip_mach"] == pytest.approx(prob.get_val("tip_mach"))
    # the equality targets in scaled units: 1 (700 N) and the ΔOASPL itself
    prob.final_setup()
    meta = prob.model.get_constraints(use_prom_ivc=True)

    def scaled_target(m):
        ref0 = m["ref0"] or 0.0
        return (m["equals"] - ref0) / (m["ref"] - ref0)

    assert scaled_target(meta["thrust"]) == pytest.approx(1.0)
    assert scaled_target(meta["oaspl"]) == pytest.approx(-2.0)


def _one_line_error(capsys, *pieces):
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for piece in pieces:
        assert piece in err, err
    return err


def test_rerun_into_a_folder_with_results_is_refused(tmp_path, capsys):
    """Exit 2, a message naming --resume and --overwrite, and every file left as it was."""
    out = tmp_path / "case1"
    data = {"case": 1, "oaspl_ref_db": 91.0,
            "points": [{"delta_target_db": -0.1 * k, "success": True} for k in range(11)]}
    sweep.write_json_atomic(out / sweep.RESULTS_FILE, data)
    (out / "point_10.sqlite").write_bytes(b"history")
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert sweep.main(["--points", "1", "--output", str(out), "--no-plots"], case=1) == 2
    _one_line_error(capsys, "--resume", "--overwrite", str(out))
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    with pytest.raises(ValueError, match="--resume"):
        sweep.run_sweep(1, points=1, output_dir=out, stream=False)
    # --resume and --overwrite together are a usage error
    assert sweep.main(["--resume", "--overwrite", "--output", str(out)], case=1) == 2
    _one_line_error(capsys, "--overwrite", "--resume")


def test_overwrite_clears_only_the_folders_own_files(tmp_path, capsys):
    out = tmp_path / "case1"
    stale = {"case": 1, "oaspl_ref_db": 91.0,
             "points": [{"delta_target_db": -0.1 * k, "success": True} for k in range(11)]}
    sweep.write_json_atomic(out / sweep.RESULTS_FILE, stale)
    for name in ("point_07.sqlite", "point_03_repair.sqlite", "x57_case1_chord.png"):
        (out / name).write_bytes(b"stale")
    (out / "notes.txt").write_text("the user's")
    (out / "x57_case2_chord.png").write_bytes(b"another case's figure")
    code = sweep.main(["--overwrite", "--points", "1", "--maxiter", "2", "--airfoil", "analytic",
                       "--no-plots", "--output", str(out)], case=1)
    assert code == 1  # two iterations do not converge; the point is recorded anyway
    data = json.loads((out / sweep.RESULTS_FILE).read_text())
    assert len(data["points"]) == 1 and data["points"][0]["iterations"] > 0
    names = sorted(p.name for p in out.iterdir())
    assert "point_07.sqlite" not in names and "point_03_repair.sqlite" not in names
    assert "x57_case1_chord.png" not in names
    assert (out / "notes.txt").read_text() == "the user's"
    assert (out / "x57_case2_chord.png").exists()


def test_output_that_is_a_file_is_a_one_line_error(tmp_path, capsys):
    blocker = tmp_path / "results.txt"
    blocker.write_text("not a folder")
    assert sweep.main(["--output", str(blocker)], case=1) == 2
    _one_line_error(capsys, "--output", "is a file")
    assert sweep.main(["--output", str(blocker / "sub")], case=2) == 2
    _one_line_error(capsys, "--output", "cannot be created")
    assert blocker.read_text() == "not a folder"


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_non_finite_final_delta_is_a_one_line_error(tmp_path, capsys, value):
    out = tmp_path / "x"
    assert sweep.main([f"--final-delta={value}", "--output", str(out)], case=1) == 2
    _one_line_error(capsys, "--final-delta", "finite")
    assert not out.exists()
    with pytest.raises(ValueError, match="final_delta must be a finite"):
        sweep.run_sweep(1, points=3, final_delta=float(value), output_dir=out, stream=False)
    assert not out.exists()


def test_airfoil_model_flag(tmp_path, capsys):
    args = sweep.build_parser(case=1).parse_args([])
    assert args.airfoil == "mh117" and args.airfoil_model == "auto"
    assert sweep.main(["--airfoil-model", "wind-tunnel"], case=1) == 2
    _one_line_error(capsys, "--airfoil-model", "neuralfoil")
    assert str(sweep.default_output_dir(1, airfoil_model="neuralfoil")).endswith(
        "x57_case1_neuralfoil")
    assert str(sweep.default_output_dir(1, airfoil_model="table")).endswith("x57_case1")
    # auto/table load the polar table with today's call; other models are passed through
    from propnoise.cases import cli

    calls = []

    def fake_load(name, **kwargs):
        calls.append((name, kwargs))
        return "airfoil"

    import propnoise.airfoils

    monkey = pytest.MonkeyPatch()
    monkey.setattr(propnoise.airfoils, "load_airfoil", fake_load)
    try:
        for model in cli.AIRFOIL_MODELS:
            assert cli.load_airfoil_arg("naca0012", model) == "airfoil"
    finally:
        monkey.undo()
    assert calls == [("naca0012", {}), ("naca0012", {}), ("naca0012", {"model": "xfoil"}),
                     ("naca0012", {"model": "neuralfoil"})]


def test_run_sweep_accepts_an_airfoil_object_a_name_or_a_path():
    from propnoise.airfoils import AnalyticAirfoil

    obj = AnalyticAirfoil()
    assert sweep.resolve_airfoil(obj) == (obj, None)
    assert sweep.resolve_airfoil(None) == (None, None)
    table, area = sweep.resolve_airfoil("mh117")
    assert table is x57.default_airfoil() and area is None
    analytic, area = sweep.resolve_airfoil("analytic")
    assert isinstance(analytic, AnalyticAirfoil) and 0.05 < area < 0.08
    from pathlib import Path

    polar = Path(__file__).resolve().parents[2] / "data" / "airfoils" / "mh117.polar"
    by_path, _ = sweep.resolve_airfoil(polar)
    assert by_path.name == "mh117"


def test_bad_diameter_max_is_refused_before_any_point(tmp_path, capsys):
    assert sweep.main(["--diameter-max", "0.5", "--output", str(tmp_path / "x")], case=2) == 2
    _one_line_error(capsys, "--diameter-max", "0.75")
    with pytest.raises(ValueError, match="diameter_max must be"):
        sweep.run_sweep(2, points=2, diameter_max=0.5, output_dir=tmp_path / "x", stream=False)
    assert not (tmp_path / "x").exists()


def test_boundary_layer_flag_names_its_folder_and_needs_the_total_metric(capsys, monkeypatch):
    assert str(sweep.default_output_dir(1, metric="oaspl_a_total",
                                        boundary_layer="tripped")).endswith(
        "x57_case1_oaspl_a_total_tripped")
    # refused with the tonal metric, before any work (no sweep is started)
    monkeypatch.setattr(sweep, "run_sweep", lambda *a, **k: pytest.fail("sweep started"))
    assert sweep.main(["--boundary-layer", "tripped"], case=1) == 2
    assert "--metric oaspl_a_total" in capsys.readouterr().err
    # with the total metric, the option reaches the problem as a broadband option
    seen = {}

    def fake_run_sweep(case, **kwargs):
        seen.update(kwargs)
        raise KeyboardInterrupt

    monkeypatch.setattr(sweep, "run_sweep", fake_run_sweep)
    assert sweep.main(["--metric", "oaspl_a_total", "--boundary-layer", "tripped",
                       "--no-plots"], case=1) == 130
    assert seen["broadband_options"] == {"boundary_layer": "tripped"}
    assert str(seen["output_dir"]).endswith("x57_case1_oaspl_a_total_tripped")


def test_tripped_front_records_its_boundary_layer():
    study = sweep.X57Front(1, metric="oaspl_a_total",
                           problem_kwargs={"broadband_options": {"boundary_layer": "tripped"}})
    assert study.settings()["boundary_layer"] == "tripped"
    assert "boundary_layer" not in sweep.X57Front(1, metric="oaspl_a_total").settings()
