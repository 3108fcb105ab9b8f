"""Tests of the take-off noise study (propnoise.cases.takeoff)."""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from propnoise.cases import x57
from propnoise.cases.takeoff import aircraft
from propnoise.cases.takeoff.clearance_comp import ClearanceComp
from propnoise.cases.takeoff.flight_dynamics_comp import FlightDynamicsComp

dm = pytest.importorskip("dymos")


# ---------------------------------------------------------------------------------------------
# aircraft facts
# ---------------------------------------------------------------------------------------------
def test_aircraft_facts_follow_from_the_stated_numbers():
    assert aircraft.ASPECT_RATIO == pytest.approx(9.63**2 / 6.2)
    # Raymer's straight-wing estimate at AR 14.96, computed by hand: 0.636
    assert aircraft.OSWALD == pytest.approx(0.636, abs=1e-3)
    # level cruise at the paper's point: 2 x 700 N = q S (CD0 + k CL^2), q at rho(10 m)
    rho = 1.225 * (1 - 2.25577e-5 * 10.0) ** 4.25588
    q = 0.5 * rho * 77.2**2
    cl = 1360.0 * 9.80665 / (q * 6.2)
    assert q * 6.2 * (aircraft.CD0 + aircraft.INDUCED_DRAG_FACTOR * cl**2) == pytest.approx(
        1400.0, rel=1e-4)
    # 1.2 Vs with CL_max 2 at sea level
    assert 1.2 * np.sqrt(2 * 1360 * 9.80665 / (1.225 * 6.2 * 2.0)) == pytest.approx(
        aircraft.SPEED_MARGIN * aircraft.stall_speed())


# ---------------------------------------------------------------------------------------------
# components
# ---------------------------------------------------------------------------------------------
def _dynamics_problem(nn=5):
    prob = om.Problem()
    prob.model.add_subsystem("dyn", FlightDynamicsComp(num_nodes=nn), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    rng = np.random.default_rng(1)
    prob.set_val("v", rng.uniform(40, 80, nn))
    prob.set_val("gamma", rng.uniform(-0.1, 0.3, nn))
    prob.set_val("gamma_rate", rng.uniform(-0.02, 0.02, nn))
    prob.set_val("rho", rng.uniform(1.0, 1.25, nn))
    prob.set_val("thrust", rng.uniform(300, 1200, nn))
    prob.set_val("power", rng.uniform(1e4, 6e4, nn))
    prob.run_model()
    return prob


def test_flight_dynamics_partials_complex_step():
    prob = _dynamics_problem()
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-8,
                          rtol=1e-8)


def test_flight_dynamics_against_hand_calculation():
    prob = _dynamics_problem(nn=1)
    v, g, gd, rho, T = (prob.get_val(n)[0] for n in ("v", "gamma", "gamma_rate", "rho",
                                                      "thrust"))
    m, S = 1360.0, 6.2
    lift = m * (9.80665 * np.cos(g) + v * gd)
    cl = lift / (0.5 * rho * v**2 * S)
    drag = 0.5 * rho * v**2 * S * (aircraft.CD0 + aircraft.INDUCED_DRAG_FACTOR * cl**2)
    assert prob.get_val("CL")[0] == pytest.approx(cl)
    assert prob.get_val("drag")[0] == pytest.approx(drag)
    assert prob.get_val("v_dot")[0] == pytest.approx((2 * T - drag) / m - 9.80665 * np.sin(g))
    assert prob.get_val("h_dot")[0] == pytest.approx(v * np.sin(g))


def test_clearance_partials_and_value():
    prob = om.Problem()
    prob.model.add_subsystem("c", ClearanceComp(num_nodes=3), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("x", [600.0, 1600.0, 2600.0])
    prob.set_val("h", [15.0, 48.0, 10.0])
    prob.run_model()
    np.testing.assert_allclose(prob.get_val("clearance"), [0.0, 0.0, 10.0 - 15.0 - 66.0])
    assert_check_partials(prob.check_partials(method="cs", out_stream=None))


# ---------------------------------------------------------------------------------------------
# a short trajectory solves and obeys the physics
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def short_climb():
    from propnoise.cases.takeoff.trajectory import make_climb_problem

    airfoil, _ = x57.analytic_mh117_fit()
    prob, phase = make_climb_problem(airfoil, x57.initial_design(8), num_segments=3, order=3,
                                     num_radial=8, maxiter=150)
    result = prob.run_driver()
    return prob, phase, result


def _ts(prob, name, units=None):
    return prob.get_val(f"traj.climb.timeseries.{name}", units=units).ravel()


def test_short_trajectory_solves_and_meets_its_constraints(short_climb):
    from propnoise.cases.takeoff import trajectory as tr

    prob, phase, result = short_climb
    assert result.success
    x, h, v = _ts(prob, "x"), _ts(prob, "h"), _ts(prob, "v")
    assert x[0] == pytest.approx(tr.RUNWAY_LENGTH_M) and x[-1] == pytest.approx(tr.X_FINAL_M)
    assert h[0] == pytest.approx(tr.SCREEN_HEIGHT_M) and h[-1] >= tr.H_FINAL_M - 1e-3
    assert v[-1] >= tr.V_INITIAL_M_S - 1e-3
    tol = 1e-4
    assert np.all(_ts(prob, "CL") <= aircraft.CL_CLIMB_MAX + tol)
    assert np.all(_ts(prob, "tip_mach") <= tr.TIP_MACH_MAX + tol)
    assert np.all(_ts(prob, "power") <= aircraft.MOTOR_POWER_MAX_W * (1 + tol))
    omega = _ts(prob, "omega")
    lo, hi = tr.OMEGA_BOUNDS_RAD_S
    assert np.all((omega >= lo - tol) & (omega <= hi + tol))
    # the altitude at the certification microphone, interpolated from the nodes
    assert np.interp(2500.0, x, h) > 15.0 + 0.033 * (2500.0 - 600.0) - 1e-3


def test_short_trajectory_force_balance_within_collocation_defect(short_climb):
    """Item 7: thrust - drag - W sin(gamma) = m dv/dt, where dv/dt is the derivative of the
    collocated speed polynomial (not the ODE's own v_dot), and it is >= 0 at every node."""
    prob, phase, _ = short_climb
    T, D = _ts(prob, "thrust"), _ts(prob, "drag")
    gamma, v_rate = _ts(prob, "gamma"), _ts(prob, "v_rate")
    m, W = aircraft.MASS_KG, aircraft.MASS_KG * aircraft.G0
    excess = 2 * T - D - W * np.sin(gamma)
    # Radau collocates at every node but the last of each segment
    gd = phase.options["transcription"].grid_data
    colloc = np.ones(gd.num_nodes, bool)
    colloc[gd.subset_node_indices["segment_ends"][1::2]] = False
    np.testing.assert_allclose(excess[colloc] / W, m * v_rate[colloc] / W, atol=1e-5)
    assert np.all(excess >= -1e-4 * W)


# ---------------------------------------------------------------------------------------------
# certification context
# ---------------------------------------------------------------------------------------------
def test_chapter10_limits_match_the_published_formula():
    from propnoise.cases.takeoff.certification import (
        chapter10_limit_db,
        chapter10_single_engine_limit_db,
    )

    # LSV Anlage 1: 76 dB(A) <= 600 kg, 88 dB(A) >= 1400 kg, 83.23 + 32.67 log10(M / 1 t) between
    assert chapter10_limit_db(500.0) == pytest.approx(76.0)
    assert chapter10_limit_db(3000.0) == pytest.approx(88.0)
    for m in (700.0, 1000.0, 1360.0):
        assert chapter10_limit_db(m) == pytest.approx(83.23 + 32.67 * np.log10(m / 1000.0),
                                                      abs=0.05)  # its rounding
    assert chapter10_single_engine_limit_db(570.0) == pytest.approx(70.0)
    assert chapter10_single_engine_limit_db(1500.0) == pytest.approx(85.0)


# ---------------------------------------------------------------------------------------------
# noise: totals of the metrics (the flyover acoustics after the phase)
# ---------------------------------------------------------------------------------------------
def test_noise_metric_totals_complex_step():
    """LAmax and SEL of the standalone noise group w.r.t. the blade, a control (omega), the path
    and time, and LAmax of the whole multipoint model (through om.SubmodelComp and the Dymos
    timeseries) w.r.t. the blade and both controls: analytic vs complex step, pair by pair."""
    from propnoise.cases.takeoff import problem as P
    from propnoise.cases.takeoff import trajectory
    from propnoise.testing import assert_all_totals

    airfoil, area = x57.analytic_mh117_fit()
    gd = trajectory.climb_transcription(2, 3).grid_data
    grid = np.linspace(-0.4, 0.6, 6)
    mics = np.array([[2500.0, 0.0, 1.2], [2500.0, -450.0, 1.2]])
    sub = P.noise_problem(gd, grid, mics, airfoil=airfoil, area_coefficient=area, num_radial=5,
                          num_times=8)
    sub.setup(mode="rev", force_alloc_complex=True)
    tau = gd.node_ptau
    sub.set_val("time_in", 35.0 * (tau + 1.0))
    sub.set_val("x_in", 600.0 + 1700.0 * (tau + 1.0))
    sub.set_val("h_in", 15.0 + 60.0 * (tau + 1.0) + 5.0 * tau**2)
    sub.set_val("v_in", 50.0 + 2.0 * tau)
    sub.set_val("gamma_in", 0.05 - 0.01 * tau)
    sub.set_val("omega_in", 210.0 + 15.0 * tau**2)
    d = x57.initial_design(5)
    sub.set_val("chord", d["chord"])
    sub.set_val("theta", d["theta"])
    sub.run_model()
    data = sub.check_totals(of=["lamax", "sel"],
                            wrt=["chord", "theta", "omega_in", "x_in", "h_in", "time_in"],
                            method="cs", out_stream=None)
    assert assert_all_totals(data, atol=1e-9, rtol=1e-7) == 12

    prob, _ = P.make_takeoff_problem(60.0, None, airfoil=airfoil, area_coefficient=area,
                                     num_radial=5, num_segments=2, force_alloc_complex=True,
                                     noise_grid=grid)
    prob.run_model()
    data = prob.check_totals(of=["noise.lamax"], wrt=["blade.chord", "blade.theta",
                                                      "traj.climb.controls:omega",
                                                      "traj.climb.controls:gamma"],
                             method="cs", out_stream=None)
    assert assert_all_totals(data, atol=1e-9, rtol=1e-7) == 4


# ---------------------------------------------------------------------------------------------
# the example's --points 2 path (coarse: 3 segments, 6 stations, analytic section model)
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def tiny_front(tmp_path_factory):
    import json

    from propnoise.cases.takeoff.study import main

    out = tmp_path_factory.mktemp("takeoff")
    code = main(["--points", "2", "--final-delta", "-4", "--segments", "3", "--radial", "6",
                 "--airfoil", "analytic", "--output", str(out), "--no-plots", "--metric", "la",
                 "--ground", "rigid", "--incidence", "off"])
    with open(out / "results.json") as f:
        return code, json.load(f), out


def test_example_points_2_writes_every_field(tiny_front):
    code, data, out = tiny_front
    assert code == 0
    assert data["lamax_ref_db"] == pytest.approx(data["points"][0]["lamax_constrained_db"])
    assert len(data["points"]) == 2 and list(out.glob("point_*.sqlite"))
    for p in data["points"]:
        assert p["success"] and p["iterations"] > 0
        for key in ("radii_m", "chord_m", "theta_rad", "diameter_m", "num_blades", "airfoil",
                    "time_s", "position_m", "velocity_m_s", "omega_rad_s", "thrust_n",
                    "microphone_position_m", "atmosphere", "lamax_db", "sel_db", "efficiency",
                    "lamax_total_db", "sel_total_db", "epnl_db"):
            assert p[key] is not None, key
        assert (p["metric"], p["ground"], p["incidence"]) == ("la", "rigid", False)
        assert p["flow_resistivity_pa_s_m2"] is None and p["axial"] is None
        # the total holds the tones: never below them
        for mic in p["lamax_db"]:
            assert p["lamax_total_db"][mic] >= p["lamax_db"][mic] - 1e-6
        n = len(p["time_s"])
        assert np.shape(p["position_m"]) == (n, 3) and np.shape(p["velocity_m_s"]) == (n, 3)
        assert len(p["lamax_db"]) == len(p["sel_db"]) == len(p["microphone_position_m"]) == 3
        # SEL >= LAmax - 10 log10(1 s / T0) for any history whose peak lasts >= 1 s
        for mic in p["lamax_db"]:
            assert p["sel_db"][mic] > p["lamax_db"][mic] - 1.0
        # below the ideal (actuator-disk) efficiency of the cruise point
        assert 0.5 < p["efficiency"] < p["actuator_disk_efficiency"]
    tight = data["points"][1]
    assert tight["lamax_constrained_db"] <= tight["lamax_limit_db"] + 0.01
    # (issue 21 item 13) the 4 dB step is wider than the default front's 2 dB spacing: it was
    # solved through a hidden target at -2 dB, not reported, its cost charged to the point
    assert "hidden_targets" not in data["points"][0]
    assert [h["target"] for h in tight["hidden_targets"]] == [-2.0]
    assert tight["hidden_targets"][0]["success"]
    assert tight["iterations"] > tight["hidden_targets"][0]["iterations"]
    assert (out / "point_01_step1.sqlite").exists()
    for name in ("propnoise", "numpy", "scipy", "openmdao", "dymos"):
        assert data["versions"][name], name
    assert tight["mission_energy_j"] >= data["points"][0]["mission_energy_j"] - 1.0


def test_reported_optimum_meets_every_constraint_when_rerun(tiny_front):
    """Re-build the model from the records alone (blade and trajectory nodes), run it once and
    check every constraint, and that it reproduces the reported LAmax and efficiency."""
    from propnoise.cases.takeoff import problem as P
    from propnoise.cases.takeoff.study import TakeoffFront, check_constraints

    _, data, _ = tiny_front
    airfoil, area = x57.analytic_mh117_fit()
    study = TakeoffFront(airfoil=airfoil, num_segments=3, num_radial=6)
    for p in data["points"]:
        limit = p["lamax_limit_db"]
        prob, _ = P.make_takeoff_problem(limit, study.design_from_record(p), airfoil=airfoil,
                                         area_coefficient=area, num_radial=6, num_segments=3)
        prob.run_model()
        assert check_constraints(prob, limit) == []
        assert prob.get_val("noise.lamax")[0] == pytest.approx(p["lamax_constrained_db"],
                                                               abs=1e-6)
        assert prob.get_val("cruise.efficiency")[0] == pytest.approx(p["efficiency"], abs=1e-9)


# ---------------------------------------------------------------------------------------------
# the small components of the study
# ---------------------------------------------------------------------------------------------
def _component_cases():
    from propnoise.blade_broadcast_comp import BladeBroadcastComp
    from propnoise.cases.takeoff.hub_kinematics_comp import HubKinematicsComp
    from propnoise.cases.takeoff.mission_energy_comp import MissionEnergyComp
    from propnoise.cases.takeoff.propeller_pair_comp import PropellerPairComp
    from propnoise.cases.takeoff.resample_comp import ResampleComp
    from propnoise.cases.takeoff.trajectory import climb_transcription

    gd = climb_transcription(3, 3).grid_data
    return {
        "hub": (HubKinematicsComp(num_nodes=4, lateral_offset=4.8),
                {"x": [700, 900, 1200, 1500], "h": [20, 30, 45, 60], "v": [50, 51, 52, 53],
                 "gamma": [0.1, 0.05, 0.02, 0.0]}),
        "pair": (PropellerPairComp(num_nodes=3, num_microphones=2),
                 {"la_pair": [[50, 40, 52, 30], [60, 61, 59, 45], [10, 80, 11, 79]],
                  "reception_time_pair": [[1, 2, 1.01, 2.02], [3, 4, 3.01, 4.0], [5, 6, 5, 6]]}),
        "mission": (MissionEnergyComp(), {"climb_energy": 7e6, "cruise_thrust": 690.0,
                                          "cruise_efficiency": 0.9}),
        "broadcast": (BladeBroadcastComp(num_nodes=3, num_radial=4),
                      {"chord": [0.1, 0.2, 0.15, 0.05], "theta": [1.0, 0.8, 0.6, 0.4]}),
        "resample": (ResampleComp(num_nodes=7, node_ptau=gd.node_ptau,
                                  segment_indices=gd.segment_indices,
                                  variables=[("x", "m", "range")]),
                     {"x_in": np.sin(gd.node_ptau) * 1000.0}),
    }


@pytest.mark.parametrize("name", ["hub", "pair", "mission", "broadcast", "resample"])
def test_study_component_partials_complex_step(name):
    comp, values = _component_cases()[name]
    prob = om.Problem()
    prob.model.add_subsystem("c", comp, promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for key, val in values.items():
        prob.set_val(key, np.asarray(val, dtype=float))
    prob.run_model()
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-8,
                          rtol=1e-8)


def test_pair_sum_and_resample_values():
    from propnoise.cases.takeoff.propeller_pair_comp import energy_sum_db
    from propnoise.cases.takeoff.resample_comp import resample_matrix
    from propnoise.cases.takeoff.trajectory import climb_transcription

    assert energy_sum_db(60.0, 60.0)[0] == pytest.approx(60.0 + 10 * np.log10(2.0))
    assert energy_sum_db(80.0, 20.0)[0] == pytest.approx(80.0, abs=1e-5)
    gd = climb_transcription(4, 3).grid_data
    mat = resample_matrix(gd.node_ptau, gd.segment_indices, 23)
    out = np.linspace(-1, 1, 23)
    # a cubic in tau is reproduced exactly by the segments' (cubic) Lagrange polynomials
    poly = lambda t: 2.0 + t - 3.0 * t**2 + 0.5 * t**3  # noqa: E731
    np.testing.assert_allclose(mat @ poly(gd.node_ptau), poly(out), atol=1e-12)


def test_figures_from_results(tiny_front, tmp_path):
    pytest.importorskip("matplotlib")
    from propnoise.cases.takeoff import plotting

    _, data, out = tiny_front
    airfoil, _ = x57.analytic_mh117_fit()
    files = plotting.plot_front(data, tmp_path, airfoil=airfoil, num_segments=3,
                                map_spacing=1500.0, map_nodes=12)
    assert [f.name for f in files] == ["takeoff_trajectory.png", "takeoff_la_history.png",
                                       "takeoff_front.png", "takeoff_ground_map.png",
                                       "takeoff_la_total_history.png",
                                       "takeoff_spectrogram.png"]
    assert all(f.stat().st_size > 10_000 for f in files)


def test_a_record_re_evaluated_reproduces_its_levels(tiny_front):
    """noise_from_record with the record's own model (rigid, axial, broadband on) gives back
    the LAmax of tones and total the study recorded (the recorded trajectory nodes and blade
    are the only state it needs): the re-evaluation behind the report's heard columns."""
    from propnoise.cases.takeoff import noise_group as ng
    from propnoise.cases.takeoff import plotting

    _, data, _ = tiny_front
    point = data["points"][-1]
    airfoil, _ = x57.analytic_mh117_fit()
    out = plotting.noise_from_record(point, np.asarray(point["microphone_position_m"]),
                                     num_segments=3, airfoil=airfoil, broadband=True,
                                     num_times=ng.NUM_TIMES)
    names = point["microphone_names"]
    np.testing.assert_allclose(out["lamax"], [point["lamax_db"][m] for m in names], atol=0.02)
    np.testing.assert_allclose(out["lamax_total"], [point["lamax_total_db"][m] for m in names],
                               atol=0.02)


def test_example_refuses_existing_results_and_resumes(tiny_front, capsys):
    """The example's folder safety and --resume (the engine's): a second run without --resume
    is refused (exit 2, nothing written); --resume finds both points done and re-solves
    nothing."""
    import json

    from propnoise.cases.takeoff.study import main

    _, data, out = tiny_front
    before = (out / "results.json").read_text()
    args = ["--points", "2", "--final-delta", "-4", "--segments", "3", "--radial", "6",
            "--airfoil", "analytic", "--output", str(out), "--no-plots", "--metric", "la",
            "--ground", "rigid", "--incidence", "off"]
    assert main(args) == 2
    assert (out / "results.json").read_text() == before
    assert main(args + ["--resume"]) == 0
    after = json.loads((out / "results.json").read_text())
    assert [p["iterations"] for p in after["points"]] == [p["iterations"]
                                                          for p in data["points"]]
    # another section model or grid is another study: --resume refuses it
    assert main([a if a != "3" else "4" for a in args] + ["--resume"]) == 2
    # so is a front on the total (another metric) in the same folder
    assert main([a if a != "la" else "la_total" for a in args] + ["--resume"]) == 2


def test_without_dymos_the_study_says_which_extra_to_install(monkeypatch, tmp_path, capsys):
    """Every point would fail without Dymos: the script refuses up front (exit 2) instead."""
    import sys

    from propnoise.cases.takeoff import study

    monkeypatch.setitem(sys.modules, "dymos", None)  # import dymos now raises ImportError
    assert study.main(["--points", "2", "--output", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "trajectory" in err and "pip install" in err
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------------------------------------
# what a listener hears: the flags, the angle-of-attack model, the results fields
# ---------------------------------------------------------------------------------------------
def test_lift_curve_slope_limits_and_alpha_model():
    """Helmbold/DATCOM slope against its closed-form limits (2 pi eta for an infinite wing,
    pi AR / 2 slender-wing theory as AR -> 0), and alpha from CL by hand."""
    assert aircraft.lift_curve_slope(1e6) == pytest.approx(2 * np.pi * 0.95, rel=1e-5)
    assert aircraft.lift_curve_slope(1e-4) == pytest.approx(np.pi * 1e-4 / 2, rel=1e-3)
    a = 2 * np.pi * 14.96 / (2 + np.sqrt(4 + (14.96 / 0.95) ** 2))
    assert aircraft.lift_curve_slope(14.96) == pytest.approx(a, rel=1e-12)
    assert 5.0 < aircraft.LIFT_CURVE_SLOPE < 5.5
    # at the climb's CL limit: (1.39 - 0.6) / 5.26 rad = 8.6 deg, inside 5-15 deg
    alpha = np.rad2deg(aircraft.angle_of_attack(aircraft.CL_CLIMB_MAX))
    assert alpha == pytest.approx(np.rad2deg((2.0 / 1.44 - 0.6) / aircraft.LIFT_CURVE_SLOPE))
    assert 5.0 < alpha < 15.0


def test_incidence_comp_values_and_partials():
    from propnoise.cases.takeoff.incidence_comp import IncidenceComp

    prob = om.Problem(reports=False)
    prob.model.add_subsystem("inc", IncidenceComp(num_nodes=4), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    cl = np.array([0.6, 1.0, 1.39, 0.3])
    gamma = np.deg2rad([0.0, 3.0, 2.5, -1.0])
    prob.set_val("CL", cl)
    prob.set_val("gamma", gamma)
    prob.run_model()
    alpha = (cl - aircraft.CL0) / aircraft.LIFT_CURVE_SLOPE
    assert np.allclose(prob.get_val("aircraft_alpha"), alpha)
    axis = prob.get_val("rotor_axis")
    assert np.allclose(np.linalg.norm(axis, axis=1), 1.0) and np.allclose(axis[:, 1], 0.0)
    # the axis is the path direction pitched up by alpha: its angle to the velocity is alpha
    path = np.stack([np.cos(gamma), np.zeros(4), np.sin(gamma)], axis=1)
    assert np.allclose(np.arccos(np.clip(np.sum(axis * path, axis=1), -1, 1)), np.abs(alpha))
    assert np.all(np.cross(path, axis)[:, 1] * np.sign(alpha) <= 1e-12)  # up, not down
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10,
                          rtol=1e-10)


def test_cli_flags_defaults_and_bad_values(tmp_path, capsys):
    from propnoise.cases.takeoff.study import build_parser, main

    args = build_parser().parse_args([])
    assert (args.metric, args.ground, args.incidence) == ("la_total", "impedance", "on")
    for flag, bad in (("--metric", "lamax"), ("--ground", "grass"), ("--incidence", "yes")):
        assert main([flag, bad, "--output", str(tmp_path / "x")]) == 2
        assert flag in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


@pytest.fixture(scope="module")
def heard_record():
    """One record of the default model (la_total, grass, incidence) on a small problem: the
    initial design, not optimized (the fields, not the optimum, are under test)."""
    from propnoise.cases.takeoff.study import TakeoffFront

    airfoil, _ = x57.analytic_mh117_fit()
    study = TakeoffFront(airfoil=airfoil, num_segments=2, num_radial=5,
                         noise_grid=np.linspace(0.3, 0.75, 10))
    prob = study.make_problem(0.0, None, None, None)
    prob.run_model()
    return study, prob, study.record(prob, 0.0, None)


def test_results_record_the_heard_model(heard_record):
    from propnoise.cases.takeoff import noise_group as ng

    study, prob, rec = heard_record
    assert rec["metric"] == "la_total" and rec["ground"] == "impedance"
    assert rec["flow_resistivity_pa_s_m2"] == pytest.approx(2.0e5)
    assert rec["incidence"] and "alpha = (CL - CL0)/CLalpha" in rec["incidence_model"]
    assert rec["noise_wall_evaluations"] == 0
    # the constrained value is the total at the centreline microphone
    assert rec["lamax_constrained_db"] == pytest.approx(float(prob.get_val("noise.lamax_total")[0]))
    names = list(ng.MICROPHONES)
    for key in ("lamax_total_db", "sel_total_db", "epnl_db", "lamax_db", "sel_db"):
        assert list(rec[key]) == names, key
    for mic in names:
        assert rec["lamax_total_db"][mic] >= rec["lamax_db"][mic] - 1e-6
        # SEL of a history lasting >= 1 s is above LAmax - 1 dB (T0 = 1 s)
        assert rec["sel_total_db"][mic] > rec["lamax_total_db"][mic] - 1.0
        # EPNL is there, or the reason it is not
        assert (rec["epnl_db"][mic] is None) == (mic in rec["epnl_notes"])
    h = rec["noise_history"]
    nn = len(h["time_s"])
    assert np.shape(h["spl_total_centreline_db"]) == (nn, 24)
    assert np.shape(h["la_total_dba"]) == (nn, 3)
    # alpha at the noise nodes from the resampled CL
    assert np.all(np.abs(np.asarray(h["aircraft_alpha_rad"])) < np.deg2rad(20.0))
    ax = rec["axial"]
    assert set(ax["lamax_total_db"]) == set(names)
    assert ax["lamax_total_db"]["centreline_2500m"] != rec["lamax_total_db"]["centreline_2500m"]
    # mean thrust at incidence differs from the axial BEMT's at second order in alpha only
    t_inc, t_ax = np.asarray(h["thrust_n"]), np.asarray(ax["thrust_n"])
    a = np.asarray(h["aircraft_alpha_rad"])
    assert np.all(np.abs(t_inc - t_ax) <= 2.0 * a**2 * np.abs(t_ax) + 1e-6)


def test_heard_figures_from_a_record(heard_record, tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from propnoise.cases.takeoff import plotting

    _, _, rec = heard_record
    files = plotting.plot_heard([(rec, "a", "C0"), (rec, "b", "C3")], tmp_path, plt)
    assert [f.name for f in files] == ["takeoff_la_total_history.png", "takeoff_spectrogram.png"]
    assert all(f.stat().st_size > 10_000 for f in files)


def test_guarded_noise_model_turns_a_range_error_into_a_wall(heard_record):
    from propnoise.cases.takeoff import problem as P

    _, prob, _ = heard_record
    noise = prob.model.noise
    prob.set_val("blade.theta", np.full(5, np.deg2rad(89.0)))  # far beyond BPM's 25 deg
    prob.run_model()
    assert noise.failures >= 1
    assert prob.get_val("noise.lamax_total")[0] == P.OUT_OF_RANGE_LAMAX_DB


def test_heard_noise_group_totals_central_differences():
    """LAmax of the total (grass, incidence) w.r.t. the blade, the lift coefficient (the
    angle of attack), the path angle and a control: analytic vs central differences (the
    impedance ground is not complex-step safe)."""
    from propnoise.cases.takeoff import problem as P
    from propnoise.cases.takeoff import trajectory
    from propnoise.testing import assert_all_totals

    airfoil, area = x57.analytic_mh117_fit()
    gd = trajectory.climb_transcription(2, 3).grid_data
    grid = np.linspace(0.3, 0.7, 5)
    sub = P.noise_problem(gd, grid, np.array([[2500.0, 0.0, 1.2]]), airfoil=airfoil,
                          area_coefficient=area, num_radial=5, num_times=8,
                          ground="impedance", broadband=True, incidence=True)
    tau = gd.node_ptau
    sub.set_val("time_in", 35.0 * (tau + 1.0))
    sub.set_val("x_in", 600.0 + 1700.0 * (tau + 1.0))
    sub.set_val("h_in", 15.0 + 60.0 * (tau + 1.0) + 5.0 * tau**2)
    sub.set_val("v_in", 50.0 + 2.0 * tau)
    sub.set_val("gamma_in", 0.05 - 0.01 * tau)
    sub.set_val("omega_in", 210.0 + 15.0 * tau**2)
    sub.set_val("CL_in", 1.3 - 0.1 * tau)
    d = x57.initial_design(5)
    sub.set_val("chord", d["chord"])
    # 0.05 rad less twist: at the initial design a hub station's angle of attack sits on a
    # breakpoint of the BPM correlations (piecewise in alpha*), where a central difference
    # straddles the kink (0.4 % off in that one element); away from it they agree to 1e-9
    sub.set_val("theta", d["theta"] - 0.05)
    sub.run_model()
    data = sub.check_totals(of=["lamax_total", "sel_total"],
                            wrt=["theta", "CL_in", "gamma_in", "omega_in"],
                            method="fd", form="central", step=1e-6, out_stream=None)
    assert assert_all_totals(data, atol=1e-5, rtol=2e-4) == 8
