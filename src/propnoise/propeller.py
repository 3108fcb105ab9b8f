"""The coupled propeller model: atmosphere, blade mesh, BEMT and compact-F1A tonal noise.

:class:`PropellerNoiseGroup` is the group to add to a larger model (an aircraft, a mission,
a trade study). It owns no physics of its own beyond two tiny geometric components
(:mod:`propnoise.rotor_radii_comp`, the diameter-to-radii conversion, and
:mod:`propnoise.tip_mach_comp`, the tip helical Mach number); everything else is delegated
to :mod:`propnoise.atmosphere`, :mod:`propnoise.bemt` and :mod:`propnoise.acoustics`.

Data flow (one operating point per node)::

    altitude ──► ISAAtmosphereComp ──► rho, c0, mu ─────────────┐
    diameter, hub_diameter ──► RotorRadiiComp ──► Rhub, Rtip ──► MeshComp ──► radii, dradii
    chord, theta, v, omega, radii, ... ──► BEMTGroup ──► Np, Tp, thrust, power, efficiency
    Np, Tp, chord, radii, omega, v, observer_position ──► F1AGroup ──► p(t), oaspl
    v, omega, Rtip, c0 ──► TipMachComp ──► tip_mach
"""

import numpy as np
import openmdao.api as om

from propnoise.errors import check_positive_option
# Re-exported: they were defined here before getting their own modules.
from propnoise.rotor_radii_comp import RotorRadiiComp
from propnoise.tip_mach_comp import TipMachComp, tip_helical_mach

__all__ = ["PropellerNoiseGroup", "RotorRadiiComp", "TipMachComp", "tip_helical_mach"]


class PropellerNoiseGroup(om.Group):
    """Propeller aerodynamics (BEMT) and tonal noise (compact F1A) at one or more operating points.

    Add it to any model and connect (or promote) its inputs; every input and output carries
    units, so OpenMDAO converts on connection.

    Options
    -------
    num_nodes : int
        Number of operating points (all arrays below lead with this axis).
    num_radial : int
        Number of radial blade elements (cell-centred, uniform from hub to tip).
    num_blades : int
        Blade count B.
    airfoil : object
        Section model with ``evaluate(alpha, Re, Mach)`` (see
        :mod:`propnoise.airfoils.protocol`), e.g. ``propnoise.airfoils.load_airfoil("mh117")``.
    area_coefficient : float or None
        Blade cross-sectional area divided by chord squared (drives thickness noise). None
        takes ``airfoil.area_coefficient``.
    num_observers : int
        Number of acoustic observers.
    num_times : int
        Observer time samples per blade passage used for the pressure history and OASPL.
    observer_motion : str
        ``"with_hub"`` (observer moves with the aircraft) or ``"stationary"``, passed to
        :class:`propnoise.acoustics.F1AGroup`.

    Inputs (promoted)
    -----------------
    altitude : (num_nodes,) m
        Geometric altitude (ISA troposphere gives rho, c0, mu).
    v : (num_nodes,) m/s
        Flight speed along the rotation axis.
    omega : (num_nodes,) rad/s
        Rotation rate.
    diameter : (num_nodes,) m
        Rotor diameter (tip radius = diameter / 2).
    hub_diameter : (num_nodes,) m
        Hub diameter (where the blade starts).
    chord : (num_nodes, num_radial) m
        Blade chord at each element centre.
    theta : (num_nodes, num_radial) rad
        Blade twist (pitch) at each element centre, from the rotor plane.
    observer_position : (num_nodes, num_observers, 3) m
        Observer positions at t = 0 in the hub frame (x along the flight/thrust direction).

    Outputs (promoted)
    ------------------
    rho : (num_nodes,) kg/m**3, c0 : (num_nodes,) m/s, mu : (num_nodes,) Pa*s
        Air density, speed of sound, dynamic viscosity.
    Rhub, Rtip : (num_nodes,) m
        Hub and tip radius.
    radii, dradii : (num_nodes, num_radial) m
        Element centres and widths.
    phi, alpha : (num_nodes, num_radial) rad
        Inflow angle and angle of attack.
    cl, cd : (num_nodes, num_radial)
        Section lift and drag coefficients.
    Np, Tp : (num_nodes, num_radial) N/m
        Normal (thrust-axis, + propulsive) and tangential (rotor-plane, + opposing rotation)
        load per unit span per blade.
    thrust : (num_nodes,) N, torque : (num_nodes,) N*m, power : (num_nodes,) W
        Rotor totals.
    efficiency : (num_nodes,)
        Propulsive efficiency ``thrust * v / power``.
    tip_mach : (num_nodes,)
        Tip helical Mach number.
    t : (num_nodes, num_observers, num_times) s
        Observer times.
    p_thickness, p_loading, p : (num_nodes, num_observers, num_times) Pa
        Acoustic pressure: thickness (monopole), loading (dipole) and total.
    oaspl : (num_nodes, num_observers) dB
        Overall sound pressure level (re 20 uPa).
    spl_harmonics : (num_nodes, num_observers, num_harmonics) dB and oaspl_a : dB(A)
        When the acoustics group provides them.
    """

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int)
        self.options.declare("num_radial", default=15, types=int)
        self.options.declare("num_blades", default=3, types=int)
        self.options.declare("airfoil", recordable=False,
                             desc="section model with evaluate(alpha, Re, Mach)")
        self.options.declare("area_coefficient", default=None, types=(float, int), allow_none=True,
                             desc="blade section area / chord**2; None uses airfoil.area_coefficient")
        self.options.declare("num_observers", default=1, types=int)
        self.options.declare("num_times", default=64, types=int)
        self.options.declare("observer_motion", default="with_hub",
                             values=("with_hub", "stationary"))

    def setup(self):
        opt = self.options
        for name in ("num_nodes", "num_radial", "num_blades", "num_observers", "num_times"):
            check_positive_option(name, opt[name])
        airfoil = opt["airfoil"]
        if airfoil is None or not hasattr(airfoil, "evaluate"):
            raise ValueError("option 'airfoil' must be an object with evaluate(alpha, Re, Mach); "
                             f"got {airfoil!r}")
        area_coefficient = opt["area_coefficient"]
        if area_coefficient is None:
            area_coefficient = getattr(airfoil, "area_coefficient", None)
            if area_coefficient is None:
                raise ValueError("option 'area_coefficient' is None and the airfoil has no "
                                 "'area_coefficient' attribute; pass area_coefficient=<float>")
        check_positive_option("area_coefficient", float(area_coefficient))

        # Imported here so that `import propnoise` stays light and so this module can be read
        # without the discipline packages.
        from propnoise.acoustics import F1AGroup
        from propnoise.atmosphere import ISAAtmosphereComp
        from propnoise.bemt import BEMTGroup, MeshComp

        nn, nr = opt["num_nodes"], opt["num_radial"]
        nobs = opt["num_observers"]

        self.add_subsystem("atmosphere", ISAAtmosphereComp(num_nodes=nn),
                           promotes_inputs=["altitude"], promotes_outputs=["rho", "c0", "mu"])
        self.add_subsystem("rotor_radii", RotorRadiiComp(num_nodes=nn),
                           promotes_inputs=["diameter", "hub_diameter"],
                           promotes_outputs=["Rhub", "Rtip"])
        self.add_subsystem("mesh", MeshComp(num_nodes=nn, num_radial=nr),
                           promotes_inputs=["Rhub", "Rtip"], promotes_outputs=["radii", "dradii"])
        self.add_subsystem("bemt", BEMTGroup(num_nodes=nn, num_radial=nr,
                                             num_blades=opt["num_blades"], airfoil=airfoil),
                           promotes=["*"])
        self.add_subsystem("acoustics",
                           F1AGroup(num_nodes=nn, num_radial=nr, num_blades=opt["num_blades"],
                                    num_observers=nobs, num_times=opt["num_times"],
                                    observer_motion=opt["observer_motion"],
                                    area_coefficient=float(area_coefficient)),
                           promotes=["*"])
        self.add_subsystem("tip_mach_comp", TipMachComp(num_nodes=nn),
                           promotes_inputs=["v", "omega", "Rtip", "c0"],
                           promotes_outputs=["tip_mach"])

        # One source per promoted input, with units, so that the group can be used standalone
        # (an automatic IVC is created) and so every target agrees on the units.
        self.set_input_defaults("altitude", np.zeros(nn), units="m")
        self.set_input_defaults("v", np.zeros(nn), units="m/s")
        self.set_input_defaults("omega", np.full(nn, 200.0), units="rad/s")
        self.set_input_defaults("diameter", np.full(nn, 1.5), units="m")
        self.set_input_defaults("hub_diameter", np.full(nn, 0.3), units="m")
        self.set_input_defaults("chord", np.full((nn, nr), 0.1), units="m")
        self.set_input_defaults("theta", np.full((nn, nr), np.deg2rad(45.0)), units="rad")
        default_obs = np.zeros((nn, nobs, 3))
        default_obs[:, :, 2] = -10.0
        self.set_input_defaults("observer_position", default_obs, units="m")
