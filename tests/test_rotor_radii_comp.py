"""RotorRadiiComp: hub and tip radius from the two diameters."""

import openmdao.api as om
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from propnoise.rotor_radii_comp import RotorRadiiComp


def test_rotor_radii_partials_and_values():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("comp", RotorRadiiComp(num_nodes=3), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("diameter", [1.5, 2.25, 3.0], units="m")
    prob.set_val("hub_diameter", [0.3, 0.3, 0.45], units="m")
    prob.run_model()
    assert_near_equal(prob.get_val("Rtip", units="m"), [0.75, 1.125, 1.5], 1e-15)
    assert_near_equal(prob.get_val("Rhub", units="m"), [0.15, 0.15, 0.225], 1e-15)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-12,
                          rtol=1e-12)
