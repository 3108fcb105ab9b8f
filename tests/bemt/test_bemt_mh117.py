"""BEMTGroup with the project's MH117 table airfoil (skipped until that airfoil is available)."""

import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from propnoise.testing import assert_all_totals

from bemt_cases import ideal_efficiency, x57_problem

airfoils = pytest.importorskip("propnoise.airfoils")
if not hasattr(airfoils, "load_airfoil"):
    pytest.skip("propnoise.airfoils.load_airfoil not available", allow_module_level=True)


@pytest.fixture(scope="module")
def mh117():
    return airfoils.load_airfoil("mh117")


def test_x57_with_mh117_partials_totals_and_ideal_bound(mh117):
    p = x57_problem(num_nodes=2, airfoil=mh117)
    p["v"] = [77.2, 50.0]
    p.run_model()
    T, V = p["thrust"], p["v"]
    ideal = ideal_efficiency(T, V, p["rho"], p["Rtip"])
    assert np.all(T > 0) and np.all(p["efficiency"] > 0) and np.all(p["efficiency"] < ideal)
    assert_check_partials(p.check_partials(method="cs", out_stream=None), atol=1e-8, rtol=1e-8)
    data = p.check_totals(of=["thrust", "torque", "efficiency"],
                          wrt=["chord", "theta", "omega", "v", "Rhub", "Rtip"], method="fd",
                          form="central", step=1e-6, step_calc="rel_avg", out_stream=None)
    assert_all_totals(data, atol=1e-5, rtol=1e-5)
