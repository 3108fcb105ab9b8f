"""BEMTGroup against CCBlade.jl's published analytic propeller case.

The reference numbers are from CCBlade.jl's test suite (A. Ning, byuflowlab/CCBlade.jl,
"propeller" test), which compares against an independent iterative blade-element script
(aerodynamics4students.com): D = 1.6 m, B = 2, 11 stations from r = 0.08 to 0.8 m, chord
0.10 m, theta = atan(1 / (2 pi r)) (1 m pitch), cl = 6.2 alpha, cd = 0.008 - 0.003 cl + 0.01 cl^2,
2100 rpm, rho = 1.225 kg/m^3, no tip or hub loss, rectangular sums with dr = 0.072 m.
"""

import numpy as np
import openmdao.api as om
import pytest

from propnoise.airfoils import AnalyticAirfoil
from propnoise.bemt import BEMTGroup

SPEEDS = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
THRUST = np.array([1045.361193, 1025.630300, 1005.234467, 984.163367, 962.407924])  # N
TORQUE = np.array([80.363869, 80.698457, 80.970929, 81.174369, 81.301502])  # N m
CT20, CQ20, ETA20 = 0.0561102386, 0.0043372030, 0.7353506  # at V = 20 m/s

RPM = 2100.0
D = 1.6


def _problem(num_nodes):
    af = AnalyticAirfoil(cl_alpha=6.2, alpha0=0.0, cd0=0.008, cd1=-0.003, cd2=0.01)
    r = np.linspace(0.08, 0.8, 11)
    p = om.Problem(reports=False)
    # The outermost station sits at r = 0.8 m; with the losses off Rhub/Rtip only bound radii.
    p.model.add_subsystem("bemt", BEMTGroup(num_nodes=num_nodes, num_radial=11, num_blades=2,
                                            airfoil=af, tip_loss=False, hub_loss=False),
                          promotes=["*"])
    p.setup()
    p["radii"] = r
    p["dradii"] = 0.072
    p["chord"] = 0.10
    p["theta"] = np.arctan(1.0 / (2 * np.pi * r))
    p["Rhub"] = 0.01
    p["Rtip"] = 0.9
    p["omega"] = RPM * np.pi / 30.0
    p["rho"] = 1.225
    p["mu"] = 1.81e-5
    p["c0"] = 340.0
    return p


def test_thrust_and_torque_low_speed():
    p = _problem(len(SPEEDS))
    p["v"] = SPEEDS
    p.run_model()
    # CCBlade.jl agrees with the reference script to about 4e-3 N.
    np.testing.assert_allclose(p["thrust"], THRUST, rtol=0, atol=4e-3)
    np.testing.assert_allclose(p["torque"], TORQUE, rtol=0, atol=4e-3)


def test_coefficients_and_efficiency_at_20_mps():
    p = _problem(1)
    p["v"] = 20.0
    p.run_model()
    n = RPM / 60.0
    ct = p["thrust"][0] / (1.225 * n**2 * D**4)
    cq = p["torque"][0] / (1.225 * n**2 * D**5)
    assert ct == pytest.approx(CT20, abs=1e-7)
    assert cq == pytest.approx(CQ20, abs=1e-7)
    # The reference efficiency is published to 7 decimals (rounding alone is 5e-8).
    assert p["efficiency"][0] == pytest.approx(ETA20, abs=2e-7)
    # efficiency = J CT / (2 pi CQ) with J = V / (n D): a consistency check of the outputs.
    J = 20.0 / (n * D)
    assert p["efficiency"][0] == pytest.approx(J * ct / (2 * np.pi * cq), rel=1e-12)
