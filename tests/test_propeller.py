"""Tests of the coupled PropellerNoiseGroup and its two small geometric components."""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from propnoise.airfoils import AnalyticAirfoil
from propnoise.propeller import RotorRadiiComp, TipMachComp, tip_helical_mach


def _single_comp_problem(comp, **values):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("comp", comp, promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for k, v in values.items():
        prob.set_val(k, v)
    prob.run_model()
    return prob


def test_rotor_radii_partials_and_values():
    prob = _single_comp_problem(RotorRadiiComp(num_nodes=3), diameter=[1.5, 2.25, 3.0],
                                hub_diameter=[0.3, 0.3, 0.45])
    assert_near_equal(prob.get_val("Rtip"), [0.75, 1.125, 1.5], 1e-15)
    assert_near_equal(prob.get_val("Rhub"), [0.15, 0.15, 0.225], 1e-15)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-12,
                          rtol=1e-12)


def test_tip_mach_partials_and_value():
    prob = _single_comp_problem(TipMachComp(num_nodes=2), v=[77.2, 0.0], omega=[236.0, 300.0],
                                Rtip=[0.75, 1.0], c0=[340.26, 340.0])
    # Helical tip speed by hand: sqrt(77.2^2 + 177^2) = 193.10 m/s.
    assert_near_equal(prob.get_val("tip_mach"),
                      [np.hypot(77.2, 236.0 * 0.75) / 340.26, 300.0 / 340.0], 1e-12)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10,
                          rtol=1e-10)


def test_tip_mach_kernel_matches_finite_difference():
    args = np.array([77.2, 236.0, 0.75, 340.0])
    _, *grads = tip_helical_mach(*args)
    h = 1e-6
    for i, g in enumerate(grads):
        up, dn = args.copy(), args.copy()
        up[i] += h * args[i]
        dn[i] -= h * args[i]
        fd = (tip_helical_mach(*up)[0] - tip_helical_mach(*dn)[0]) / (2 * h * args[i])
        assert g == pytest.approx(fd, rel=1e-7)


def test_options_are_checked():
    from propnoise.propeller import PropellerNoiseGroup

    prob = om.Problem(reports=False)
    prob.model.add_subsystem("p", PropellerNoiseGroup(airfoil=AnalyticAirfoil()))
    with pytest.raises(ValueError, match="area_coefficient"):
        prob.setup()
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("p", PropellerNoiseGroup(airfoil=None))
    with pytest.raises(ValueError, match="airfoil"):
        prob.setup()
