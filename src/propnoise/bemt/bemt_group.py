"""The BEMT group: inflow solve, blade loads, thrust and torque, power and efficiency."""

import openmdao.api as om

from propnoise.bemt._common import (declare_section_options, declare_size_options,
                                    section_kwargs, validate_options)
from propnoise.bemt.inflow_comp import InflowComp
from propnoise.bemt.loads_comp import LoadsComp
from propnoise.bemt.power_efficiency_comp import PowerEfficiencyComp
from propnoise.bemt.thrust_torque_comp import INTEGRATION_METHODS, ThrustTorqueComp


class BEMTGroup(om.Group):
    """Blade element momentum theory for a propeller (Ning 2014, propeller convention).

    Needs no Newton solver: :class:`InflowComp` solves its own residual and provides
    ``solve_linear``; the rest is explicit.

    Options
    -------
    num_nodes : int
        Operating points (solved together).
    num_radial : int
        Blade elements.
    num_blades : int
        Number of blades B.
    airfoil : object
        Implements the airfoil protocol (:mod:`propnoise.airfoils.protocol`).
    tip_loss, hub_loss : bool
        Prandtl tip and hub loss (default on).
    integration : {"rectangle", "trapezoid"}
        Spanwise integration of thrust and torque (default "rectangle").
    num_bracket_points : int
        Grid points per quadrant when bracketing the residual (default 20).
    xtol : float
        Absolute tolerance on phi, rad (default 1e-12).

    Promoted inputs
    ---------------
    radii, dradii, chord : (num_nodes, num_radial), m
    theta : (num_nodes, num_radial), rad
        Section pitch from the rotor plane.
    Rhub, Rtip : (num_nodes,), m
    v : (num_nodes,), m/s
    omega : (num_nodes,), rad/s
    rho : (num_nodes,), kg/m**3
    mu : (num_nodes,), Pa*s
    c0 : (num_nodes,), m/s

    Promoted outputs
    ----------------
    phi, alpha : (num_nodes, num_radial), rad
    cl, cd : (num_nodes, num_radial)
    Np, Tp : (num_nodes, num_radial), N/m
        Loads per unit span per blade: Np along the thrust axis (positive propulsive), Tp in
        the rotor plane (positive opposing rotation).
    thrust : (num_nodes,), N
    torque : (num_nodes,), N*m
    power : (num_nodes,), W
    efficiency : (num_nodes,)
        T V / (Q Omega).
    """

    def initialize(self):
        declare_size_options(self.options)
        declare_section_options(self.options)
        self.options.declare("integration", default="rectangle", values=INTEGRATION_METHODS,
                             desc="spanwise integration of thrust and torque")
        self.options.declare("num_bracket_points", default=20, types=int)
        self.options.declare("xtol", default=1e-12, types=float)

    def setup(self):
        validate_options(self.options)
        opt = self.options
        size = dict(num_nodes=opt["num_nodes"], num_radial=opt["num_radial"])
        section = section_kwargs(opt)
        self.add_subsystem("inflow", InflowComp(**size, **section,
                                                num_bracket_points=opt["num_bracket_points"],
                                                xtol=opt["xtol"]),
                           promotes=["*"])
        self.add_subsystem("loads", LoadsComp(**size, **section), promotes=["*"])
        self.add_subsystem("thrust_torque",
                           ThrustTorqueComp(**size, num_blades=opt["num_blades"],
                                            integration=opt["integration"]),
                           promotes=["*"])
        self.add_subsystem("power_efficiency", PowerEfficiencyComp(num_nodes=opt["num_nodes"]),
                           promotes=["*"])
