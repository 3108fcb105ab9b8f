"""TipMachComp and its kernel: the tip helical Mach number."""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from propnoise.tip_mach_comp import TipMachComp, tip_helical_mach


def test_tip_mach_partials_and_value():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("comp", TipMachComp(num_nodes=2), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for name, value in (("v", [77.2, 0.0]), ("omega", [236.0, 300.0]), ("Rtip", [0.75, 1.0]),
                        ("c0", [340.26, 340.0])):
        prob.set_val(name, value)
    prob.run_model()
    # Helical tip speed by hand: sqrt(77.2^2 + 177^2) = 193.10 m/s; in hover just omega R.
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
