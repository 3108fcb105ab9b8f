"""Bad input to the F1A group: clear errors naming the variable and the bound."""

import numpy as np
import openmdao.api as om
import pytest

from propnoise.acoustics import F1AGroup, F1AMonopoleComp
from propnoise.errors import InputRangeError

NR = 5


def _problem(**options):
    prob = om.Problem()
    prob.model.add_subsystem("f1a", F1AGroup(num_radial=NR, num_blades=3, num_times=16,
                                             **options), promotes=["*"])
    prob.setup()
    prob.set_val("radii", np.linspace(0.2, 0.7, NR)[None, :])
    prob.set_val("dradii", 0.1)
    prob.set_val("chord", 0.1)
    prob.set_val("omega", 230.0)
    prob.set_val("v", 50.0)
    prob.set_val("observer_position", np.array([[[0.0, 0.0, -10.0]]]))
    return prob


def test_valid_problem_runs():
    prob = _problem(area_coefficient=0.08)
    prob.run_model()
    assert np.all(np.isfinite(prob.get_val("oaspl")))


def test_supersonic_tip_raises_analysis_error_with_mach_number():
    prob = _problem(area_coefficient=0.08)
    prob.set_val("omega", 500.0)
    # outermost element (the sources are the element centres): r = 0.7 m, v = 50 m/s
    mach = np.hypot(0.7 * 500.0, 50.0) / 340.0
    with pytest.raises(om.AnalysisError, match=rf"Mach number .*M = {mach:.5f}"):
        prob.run_model()


def test_supersonic_flight_raises_analysis_error():
    prob = _problem(area_coefficient=0.08)
    prob.set_val("omega", 10.0)
    prob.set_val("v", 345.0)
    with pytest.raises(om.AnalysisError, match="Mach number"):
        prob.run_model()


def test_observer_inside_tip_radius_raises():
    prob = _problem(area_coefficient=0.08)
    prob.set_val("observer_position", np.array([[[0.1, 0.3, 0.2]]]))
    with pytest.raises(InputRangeError, match="observer_position.*tip radius"):
        prob.run_model()


@pytest.mark.parametrize("name, value", [("c0", 0.0), ("c0", -340.0), ("rho", 0.0),
                                         ("rho", -1.0), ("omega", 0.0), ("omega", -200.0)])
def test_non_positive_state_raises(name, value):
    prob = _problem(area_coefficient=0.08)
    prob.set_val(name, value)
    with pytest.raises(InputRangeError, match=f"'{name}' must be > 0"):
        prob.run_model()


def test_negative_area_coefficient_rejected_at_setup():
    with pytest.raises(ValueError, match="area_coefficient"):
        _problem(area_coefficient=-0.01)


def test_negative_section_area_raises():
    prob = om.Problem()
    prob.model.add_subsystem("mono", F1AMonopoleComp(num_radial=NR, num_times=4),
                             promotes=["*"])
    prob.setup()
    prob.set_val("section_area", -1e-3)
    with pytest.raises(InputRangeError, match="'section_area' must be >= 0"):
        prob.run_model()


def test_nan_input_raises():
    prob = _problem(area_coefficient=0.08)
    prob.set_val("Np", np.nan)
    with pytest.raises(InputRangeError, match="'Np' must be finite"):
        prob.run_model()


def test_missing_area_coefficient_is_an_error_not_a_silent_zero():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("f1a", F1AGroup(num_radial=NR, num_times=16))
    with pytest.raises(RuntimeError, match="area_coefficient"):
        prob.setup()
