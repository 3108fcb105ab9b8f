"""Compact F1A tonal noise of a propeller: the acoustics half of the paper's Fig. 2 XDSM."""

import openmdao.api as om

from .acoustic_pressure_comp import AcousticPressureComp
from .blade_loads_comp import BladeLoadsComp
from .f1a_dipole_comp import F1ADipoleComp
from .f1a_kernels import OBSERVER_MOTIONS
from .f1a_monopole_comp import F1AMonopoleComp
from .harmonics_comp import HarmonicsComp
from .lifting_line_comp import LiftingLineComp
from .oaspl_comp import OASPLComp


class F1AGroup(om.Group):
    """Thickness and loading noise, total pressure and OASPL at a set of observers.

    Options
    -------
    num_nodes, num_radial, num_blades, num_observers, num_times : int
    observer_motion : "with_hub" (observer fixed to the aircraft; periodic record) or
        "stationary" (observer fixed in the air; the window is the first blade passage of
        reception time after t = 0)
    area_coefficient : float, section area / chord**2 (>= 0)
    num_harmonics : int or None, blade-passing harmonics in ``spl_harmonics`` (default None:
        all fully resolved ones, (num_times - 1)//2; see :class:`HarmonicsComp`)

    Promoted inputs
    ---------------
    radii, dradii, chord : (num_nodes, num_radial) [m]
    Np, Tp : (num_nodes, num_radial) [N/m], loads per unit span on the blade (BEMT convention)
    omega [rad/s], v [m/s], c0 [m/s], rho [kg/m**3] : (num_nodes,)
    observer_position : (num_nodes, num_observers, 3) [m], at t = 0 (hub at the origin)

    Promoted outputs
    ----------------
    t : (num_nodes, num_observers, num_times) [s], one blade passage 2 pi/(B omega), no endpoint
    p_thickness, p_loading, p : (num_nodes, num_observers, num_times) [Pa]
    oaspl : (num_nodes, num_observers) [dB]
    spl_harmonics : (num_nodes, num_observers, num_harmonics) [dB], blade-passing harmonics
    oaspl_a : (num_nodes, num_observers) [dB(A)], A-weighted OASPL

    ``spl_harmonics`` and ``oaspl_a`` come from :class:`HarmonicsComp` and are meaningful for
    the periodic ``"with_hub"`` record only (a stationary observer's record is not periodic).
    The Jacobian of ``spl_harmonics`` is dense per record (num_harmonics x num_times), so with
    the default num_harmonics = (num_times - 1)//2 its storage grows as num_times**2 per
    observer (at 1024 times it equals that of all the F1A components together); pass a small
    ``num_harmonics`` for long records.

    Radial quadrature: each element is a compact source at its centre radius with length
    ``dradii`` (the midpoint rule over the blade when the elements tile Rhub..Rtip). A
    lifting line integrated by the trapezoidal rule over its nodes, as NASA ANOPP2 does, is
    reproduced by passing the trapezoid weights as ``dradii`` (see tests/acoustics).
    """

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int)
        self.options.declare("num_radial", default=15, types=int)
        self.options.declare("num_blades", default=3, types=int)
        self.options.declare("num_observers", default=1, types=int)
        self.options.declare("num_times", default=64, types=int)
        self.options.declare("observer_motion", default="with_hub", values=OBSERVER_MOTIONS)
        # Required: a silent default of 0 would drop the thickness noise without a word.
        self.options.declare("area_coefficient", types=(int, float),
                             desc="section area / chord**2 (e.g. airfoil.area_coefficient; "
                                  "0 turns thickness noise off)")
        self.options.declare("num_harmonics", default=None, allow_none=True)

    def setup(self):
        o = self.options
        src = {k: o[k] for k in ("num_nodes", "num_radial", "num_blades", "num_observers",
                                 "num_times", "observer_motion")}
        rec = {k: o[k] for k in ("num_nodes", "num_observers", "num_times")}
        self.add_subsystem("lifting_line",
                           LiftingLineComp(area_coefficient=o["area_coefficient"], **src),
                           promotes_inputs=["radii", "dradii", "chord", "omega", "v", "c0",
                                            "observer_position"],
                           promotes_outputs=["t"])
        self.add_subsystem("blade_loads",
                           BladeLoadsComp(num_nodes=o["num_nodes"], num_radial=o["num_radial"]),
                           promotes_inputs=["Np", "Tp", "dradii"])
        self.add_subsystem("monopole", F1AMonopoleComp(**src),
                           promotes_inputs=["t", "radii", "dradii", "omega", "v", "c0", "rho",
                                            "observer_position"],
                           promotes_outputs=["p_thickness"])
        self.add_subsystem("dipole", F1ADipoleComp(**src),
                           promotes_inputs=["t", "radii", "omega", "v", "c0",
                                            "observer_position"],
                           promotes_outputs=["p_loading"])
        self.add_subsystem("pressure", AcousticPressureComp(**rec),
                           promotes_inputs=["p_thickness", "p_loading"], promotes_outputs=["p"])
        self.add_subsystem("oaspl", OASPLComp(**rec), promotes_inputs=["p"],
                           promotes_outputs=["oaspl"])
        # Internal quantities stay unpromoted so an enclosing promotes=["*"] sees only the
        # public interface.
        self.connect("lifting_line.emission_time", ["monopole.emission_time",
                                                    "dipole.emission_time"])
        self.connect("lifting_line.section_area", "monopole.section_area")
        self.connect("blade_loads.force_axial", "dipole.force_axial")
        self.connect("blade_loads.force_tangential", "dipole.force_tangential")
        self.add_subsystem("harmonics",
                           HarmonicsComp(num_blades=o["num_blades"],
                                         num_harmonics=o["num_harmonics"], **rec),
                           promotes_inputs=["p", "omega"],
                           promotes_outputs=["spl_harmonics", "oaspl_a"])
