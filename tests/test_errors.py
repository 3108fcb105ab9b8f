"""The shared input checks: every message names the variable, the bound, the value and where."""

import numpy as np
import openmdao.api as om
import pytest

from propnoise.errors import InputRangeError, check_bound, check_finite, check_positive_option


def test_input_range_error_is_both_an_analysis_error_and_a_value_error():
    assert issubclass(InputRangeError, om.AnalysisError)
    assert issubclass(InputRangeError, ValueError)


def test_bound_message_names_variable_bound_value_and_named_position():
    chord = np.array([[0.1, 0.2], [0.1, -0.1]])
    with pytest.raises(InputRangeError,
                       match=r"bemt: 'chord' must be > 0.0 m; got -0.1 m at node 1, station 1"):
        check_bound("chord", chord, lower=0.0, units="m", where="bemt", axes=("node", "station"))


@pytest.mark.parametrize("value, match", [
    (1.0, r"'Mach' must be < 1.0; got 1.0"),
    (-0.1, r"'Mach' must be >= 0.0; got -0.1"),
])
def test_inclusive_and_exclusive_bounds(value, match):
    with pytest.raises(InputRangeError, match=match):
        check_bound("Mach", value, lower=0.0, upper=1.0, lower_inclusive=True)
    check_bound("Mach", 0.0, lower=0.0, upper=1.0, lower_inclusive=True)  # on the closed end


def test_non_finite_is_reported_with_its_index_and_count():
    with pytest.raises(InputRangeError, match=r"'p' must be finite; got nan at index \(2,\) "
                                              r"\(2 non-finite entries\)"):
        check_finite("p", np.array([1.0, 2.0, np.nan, np.inf]))


def test_complex_values_are_checked_by_their_real_part():
    check_bound("rho", np.array([1.2 + 1e-30j]), lower=0.0)
    with pytest.raises(InputRangeError):
        check_bound("rho", np.array([-1.2 + 1e-30j]), lower=0.0)


@pytest.mark.parametrize("value", [0, -3, np.nan])
def test_bad_options_raise_value_error(value):
    with pytest.raises(ValueError, match="option 'num_nodes' must be > 0"):
        check_positive_option("num_nodes", value)
