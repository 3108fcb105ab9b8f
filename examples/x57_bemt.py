"""BEMT analysis of the X-57 Maxwell cruise propeller's starting blade.

3 blades, D = 1.5 m, hub diameter 0.3 m, 15 radial elements, chord 10 cm, twist 65 deg at the
hub falling linearly to 25 deg at the tip, V = 77.2 m/s, Omega = 236 rad/s, ISA at 10 m, MH117
sections (the case of Hwang & Ning 2018 used by the propnoise reference paper).

    python examples/x57_bemt.py
"""

import numpy as np
import openmdao.api as om

from propnoise.airfoils import load_airfoil
from propnoise.atmosphere import ISAAtmosphereComp
from propnoise.bemt import BEMTGroup, MeshComp

NUM_RADIAL = 15
NUM_BLADES = 3
DIAMETER = 1.5  # m
HUB_DIAMETER = 0.3  # m
CHORD = 0.10  # m
TWIST_HUB, TWIST_TIP = 65.0, 25.0  # deg
SPEED = 77.2  # m/s
OMEGA = 236.0  # rad/s
ALTITUDE = 10.0  # m


def build_problem(airfoil):
    prob = om.Problem(reports=False)
    model = prob.model
    model.add_subsystem("atmosphere", ISAAtmosphereComp(num_nodes=1), promotes=["*"])
    model.add_subsystem("mesh", MeshComp(num_nodes=1, num_radial=NUM_RADIAL), promotes=["*"])
    model.add_subsystem("bemt", BEMTGroup(num_nodes=1, num_radial=NUM_RADIAL,
                                          num_blades=NUM_BLADES, airfoil=airfoil),
                        promotes=["*"])
    prob.setup()
    prob.set_val("altitude", ALTITUDE, units="m")
    prob.set_val("Rhub", 0.5 * HUB_DIAMETER, units="m")
    prob.set_val("Rtip", 0.5 * DIAMETER, units="m")
    prob.set_val("chord", CHORD, units="m")
    # Linear twist in radius, evaluated at the element centres.
    frac = (np.arange(NUM_RADIAL) + 0.5) / NUM_RADIAL
    prob.set_val("theta", TWIST_HUB + (TWIST_TIP - TWIST_HUB) * frac, units="deg")
    prob.set_val("v", SPEED, units="m/s")
    prob.set_val("omega", OMEGA, units="rad/s")
    return prob


def main():
    prob = build_problem(load_airfoil("mh117"))
    prob.run_model()
    thrust = prob.get_val("thrust", units="N")[0]
    torque = prob.get_val("torque", units="N*m")[0]
    power = prob.get_val("power", units="kW")[0]
    efficiency = prob.get_val("efficiency")[0]
    tip_mach = np.hypot(SPEED, OMEGA * 0.5 * DIAMETER) / prob.get_val("c0", units="m/s")[0]
    # Froude's actuator-disk efficiency for this thrust: the bound no real propeller exceeds.
    rho = prob.get_val("rho", units="kg/m**3")[0]
    disk_loading = thrust / (0.5 * rho * SPEED**2 * np.pi * (0.5 * DIAMETER) ** 2)
    ideal = 2.0 / (1.0 + np.sqrt(1.0 + disk_loading))
    print("X-57 cruise propeller, starting blade (BEMT, MH117, ISA at 10 m)")
    print(f"  thrust      {thrust:10.2f} N")
    print(f"  torque      {torque:10.2f} N*m")
    print(f"  power       {power:10.3f} kW")
    print(f"  efficiency  {efficiency:10.4f}   (actuator-disk ideal {ideal:.4f})")
    print(f"  tip Mach    {tip_mach:10.4f}")
    print("\n  r [m]   theta [deg]  phi [deg]  alpha [deg]    cl       cd      Np [N/m]  Tp [N/m]")
    rows = zip(prob.get_val("radii", units="m")[0], prob.get_val("theta", units="deg")[0],
               prob.get_val("phi", units="deg")[0], prob.get_val("alpha", units="deg")[0],
               prob.get_val("cl")[0], prob.get_val("cd")[0], prob.get_val("Np", units="N/m")[0],
               prob.get_val("Tp", units="N/m")[0])
    for r, th, ph, al, cl, cd, Np, Tp in rows:
        print(f"  {r:5.3f}   {th:8.3f}   {ph:9.3f}   {al:9.3f}   {cl:7.4f}  {cd:7.5f}  "
              f"{Np:9.2f} {Tp:9.2f}")
    return prob


if __name__ == "__main__":
    main()
