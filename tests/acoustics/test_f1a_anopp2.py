"""Validation of the compact F1A against NASA ANOPP2 time histories (shared/reference/anopp2).

2-blade rotor, 11 rotation rates, observer 30.48 m from the hub in the rotor plane, 5 m/s
flight; observer moving with the hub (periodic "const_vel" files) and fixed in the air.
Evaluated at ANOPP2's own reception times; thickness and loading compared separately.
"""

import numpy as np
import openmdao.api as om
import pytest

from _anopp2_reference import (AREA_COEFFICIENT, C0, NUM_BLADES, OBSERVER, RHO, RPMS, V,
                               periodic_mean_square, record, rotor)
from propnoise.acoustics import F1AGroup, f1a_pressure
from propnoise.acoustics.f1a_kernels import P_REF

MOTIONS = ("with_hub", "stationary")


def _ours_at(t, rpm, observer_motion):
    r = rotor(rpm)
    return f1a_pressure(
        t[None, None, :], r["radii"], r["dradii"], AREA_COEFFICIENT * r["chord"] ** 2,
        r["Np"], r["Tp"], r["omega"], np.array([V]), np.array([C0]), np.array([RHO]),
        np.array([[OBSERVER]]), NUM_BLADES, observer_motion)


@pytest.mark.parametrize("observer_motion", MOTIONS)
@pytest.mark.parametrize("rpm", RPMS)
def test_time_histories_match_anopp2(rpm, observer_motion):
    t, pt_ref, pl_ref = record(rpm, observer_motion)
    pt, pl = _ours_at(t, rpm, observer_motion)
    err_t = np.max(np.abs(pt[0, 0] - pt_ref)) / np.ptp(pt_ref)
    err_l = np.max(np.abs(pl[0, 0] - pl_ref)) / np.ptp(pl_ref)
    assert err_t < 5e-3, f"thickness differs by {err_t:.2%} of peak-to-peak"
    assert err_l < 5e-3, f"loading differs by {err_l:.2%} of peak-to-peak"


@pytest.mark.parametrize("rpm", RPMS)
def test_oaspl_over_one_blade_passage_matches_anopp2(rpm):
    """OASPL of the periodic record: ANOPP2's samples (Fourier-fitted over the blade passage,
    since its 512 samples do not span a whole number of passages) vs F1AGroup's own grid."""
    t, pt_ref, pl_ref = record(rpm, "with_hub")
    r = rotor(rpm)
    period = 2.0 * np.pi / (NUM_BLADES * r["omega"][0])
    ms_ref, fit_resid = periodic_mean_square(t, pt_ref + pl_ref, period)
    assert fit_resid < 1e-4  # the fit represents ANOPP2's record
    oaspl_ref = 10.0 * np.log10(ms_ref / P_REF**2)

    nr = r["radii"].shape[1]
    prob = om.Problem()
    prob.model.add_subsystem("f1a", F1AGroup(num_radial=nr, num_blades=NUM_BLADES,
                                             num_times=128, area_coefficient=AREA_COEFFICIENT),
                             promotes=["*"])
    prob.setup()
    for name in ("radii", "dradii", "chord", "Np", "Tp", "omega"):
        prob.set_val(name, r[name])
    prob.set_val("v", V)
    prob.set_val("c0", C0)
    prob.set_val("rho", RHO)
    prob.set_val("observer_position", np.array([[OBSERVER]]))
    prob.run_model()
    assert abs(prob.get_val("oaspl")[0, 0] - oaspl_ref) < 0.02
