"""The BEMT group: inflow solve, blade loads, thrust and torque, power and efficiency."""

import openmdao.api as om

from propnoise.bemt._common import declare_num_azimuths, declare_section_options, section_kwargs
from propnoise.bemt.bemt_comp import BEMTComp, BEMTMatrixFreeComp
from propnoise.bemt.hub_inflow_comp import HubInflowComp
from propnoise.bemt.inflow_comp import InflowComp, declare_solver_options
from propnoise.bemt.loads_comp import LoadsComp
from propnoise.bemt.power_efficiency_comp import PowerEfficiencyComp
from propnoise.bemt.rotor_loads_comp import RotorLoadsComp
from propnoise.bemt.thrust_torque_comp import ThrustTorqueComp
from propnoise.options import INTEGRATION_METHODS, declare_choice, declare_sizes


class BEMTGroup(om.Group):
    """Blade element momentum theory for a propeller (Ning 2014, propeller convention).

    The axial model (``num_azimuths`` = 1) is, with ``fused=False``, the chain ``inflow``
    (:class:`InflowComp`: phi from Ning's residual, with its own bracketing +
    safeguarded-Newton solve and ``solve_linear``, so no Newton solver is needed) ->
    ``loads`` (:class:`LoadsComp`: alpha, cl, cd, Np, Tp) -> ``thrust_torque``
    (:class:`ThrustTorqueComp`) -> ``power_efficiency`` (:class:`PowerEfficiencyComp`, which
    also defines ``efficiency`` outside the propeller state) -- the default. With
    ``fused=True`` the same chain runs in one component, ``bemt`` (:class:`BEMTComp`: the
    same kernels, the same outputs bit for bit, exact partials by the implicit function
    theorem, totals equal to rounding), which saves most of OpenMDAO's per-component cost
    (about 30-40 % of ``run_model`` + ``compute_totals`` for one node,
    ``benchmarks/bench_bemt.py --group-only``); the promoted variables are the same either
    way (``fused`` is ignored with ``num_azimuths`` > 1). Everything is promoted; each
    variable's shape, units and meaning are in its ``desc`` (``list_vars(desc=True)``) and in
    the components' docstrings. The physics and sign conventions are in
    :mod:`propnoise.bemt.kernels`.

    Options: ``num_nodes``, ``num_radial``, ``num_blades``, ``airfoil`` (the airfoil protocol,
    :mod:`propnoise.airfoils.protocol`), ``tip_loss``, ``hub_loss`` (Prandtl, default on),
    ``integration`` (:data:`propnoise.options.INTEGRATION_METHODS`, default "rectangle"),
    ``num_bracket_points`` (default 10) and ``xtol`` (inflow tolerance, rad, default 1e-12),
    forwarded to the components; ``fused`` (default False, see above); ``matrix_free``
    (default False; needs ``fused=True``): the fused model as :class:`BEMTMatrixFreeComp`,
    the same partials applied as Jacobian-vector products, which about halves
    ``compute_totals`` for one node (but a parent ``DirectSolver`` would assemble them
    column by column: keep it off there).

    Propeller at incidence: with ``num_azimuths`` = N > 1 (default 1: the axial model above,
    unchanged) the group takes ``hub_velocity_rotor`` (num_nodes, 3) [m/s], the hub's velocity
    through the air in rotor axes, in place of ``v`` (``hub_inflow``,
    :class:`HubInflowComp`, maps it to the sections' ``axial_inflow`` and
    ``edgewise_inflow`` at the blade azimuths ``psi_j = 2 pi j / N``); ``phi``, ``alpha``,
    ``cl``, ``cd``, ``Np``, ``Tp`` have shape (num_nodes, N, num_radial), and
    ``rotor_loads`` (:class:`RotorLoadsComp`) gives the revolution means ``thrust``,
    ``torque`` and the in-plane ``inplane_force``, ``inplane_moment`` (num_nodes, 2) (y, z
    in rotor axes); ``efficiency`` uses the axial speed ``v_axial`` = V_x. The frame and
    the formulas are in :mod:`propnoise.bemt.azimuth` (quasi-steady sections, no
    skewed-wake correction).
    """

    def initialize(self):
        declare_sizes(self.options, "num_nodes", "num_radial")
        declare_section_options(self.options)
        declare_choice(self.options, "integration", INTEGRATION_METHODS,
                       desc="spanwise integration of thrust and torque")
        declare_solver_options(self.options)
        declare_num_azimuths(self.options)
        self.options.declare("fused", default=False, types=bool,
                             desc="axial model (num_azimuths=1) as one BEMTComp ('bemt'; "
                                  "faster) or as the four components inflow -> loads -> "
                                  "thrust_torque -> power_efficiency (False, default); same "
                                  "outputs bit for bit, totals equal to rounding")
        self.options.declare("matrix_free", default=False, types=bool,
                             desc="with fused=True, apply the partials as Jacobian-vector "
                                  "products (BEMTMatrixFreeComp: faster compute_totals for "
                                  "few nodes; not for a parent DirectSolver or coloring)")

    def setup(self):
        opt = self.options
        if opt["num_azimuths"] > 1:
            return self._setup_azimuths()
        size = dict(num_nodes=opt["num_nodes"], num_radial=opt["num_radial"])
        section = section_kwargs(opt)
        if opt["matrix_free"] and not opt["fused"]:
            raise ValueError(f"{self.msginfo}: option 'matrix_free' needs fused=True (the "
                             "four-component chain has sparse partials only)")
        if opt["fused"]:
            comp = BEMTMatrixFreeComp if opt["matrix_free"] else BEMTComp
            self.add_subsystem("bemt", comp(**size, **section,
                                                integration=opt["integration"],
                                                num_bracket_points=opt["num_bracket_points"],
                                                xtol=opt["xtol"]),
                               promotes=["*"])
            return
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

    def _setup_azimuths(self):
        opt = self.options
        n, na = opt["num_nodes"], opt["num_azimuths"]
        size = dict(num_nodes=n, num_radial=opt["num_radial"], num_azimuths=na)
        section = section_kwargs(opt)
        self.add_subsystem("hub_inflow", HubInflowComp(**size), promotes=["*"])
        self.add_subsystem("inflow", InflowComp(**size, **section,
                                                num_bracket_points=opt["num_bracket_points"],
                                                xtol=opt["xtol"]),
                           promotes=["*"])
        self.add_subsystem("loads", LoadsComp(**size, **section), promotes=["*"])
        self.add_subsystem("rotor_loads",
                           RotorLoadsComp(**size, num_blades=opt["num_blades"],
                                          integration=opt["integration"]),
                           promotes=["*"])
        self.add_subsystem("power_efficiency", PowerEfficiencyComp(num_nodes=n),
                           promotes_inputs=[("v", "v_axial"), "thrust", "torque", "omega"],
                           promotes_outputs=["*"])
