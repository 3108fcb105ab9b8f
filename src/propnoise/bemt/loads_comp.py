"""Section angle of attack, lift and drag coefficients and blade loads from the inflow angle."""

import numpy as np
import openmdao.api as om

from propnoise.bemt import _dual as d
from propnoise.bemt._common import (add_station_inputs, broadcast_inputs,
                                    declare_section_options, declare_size_options,
                                    loss_dependent_inputs, section_kwargs, station_sparsity,
                                    validate_options)
from propnoise.bemt.kernels import blade_loads, check_station_inputs
from propnoise.errors import check_finite

STATION = ("phi", "radii", "chord", "theta")
NODE = ("Rhub", "Rtip", "v", "omega", "rho", "mu", "c0")
# Inputs the section coefficients depend on (through alpha, Re and Mach).
COEF_INPUTS = ("phi", "radii", "chord", "theta", "v", "omega", "rho", "mu", "c0")


class LoadsComp(om.ExplicitComponent):
    """Angle of attack, cl, cd and loads per unit span ``Np``, ``Tp`` at each station.

    ``Np = cn q c`` and ``Tp = ct q c`` with ``q = rho W^2 / 2`` at the induced relative speed
    ``W`` (see :func:`propnoise.bemt.kernels.blade_loads`); per blade, Np along the thrust axis
    (positive propulsive), Tp in the rotor plane (positive opposing rotation).

    Options
    -------
    num_nodes, num_radial, num_blades : int
    airfoil : object implementing the airfoil protocol
    tip_loss, hub_loss : bool

    Inputs
    ------
    phi, theta : (num_nodes, num_radial), rad
    radii, chord : (num_nodes, num_radial), m
    Rhub, Rtip : (num_nodes,), m
    v : (num_nodes,), m/s
    omega : (num_nodes,), rad/s
    rho : (num_nodes,), kg/m**3
    mu : (num_nodes,), Pa*s
    c0 : (num_nodes,), m/s

    Outputs
    -------
    alpha : (num_nodes, num_radial), rad
    cl, cd : (num_nodes, num_radial), dimensionless
    Np, Tp : (num_nodes, num_radial), N/m
    """

    def initialize(self):
        declare_size_options(self.options)
        declare_section_options(self.options)

    def setup(self):
        validate_options(self.options)
        n, nr = self.options["num_nodes"], self.options["num_radial"]
        self._shape = (n, nr)
        self._section_opts = section_kwargs(self.options)
        self.add_input("phi", val=0.3 * np.ones((n, nr)), units="rad")
        add_station_inputs(self, n, nr)
        self.add_output("alpha", val=np.zeros((n, nr)), units="rad")
        self.add_output("cl", val=np.zeros((n, nr)))
        self.add_output("cd", val=np.zeros((n, nr)))
        self.add_output("Np", val=np.zeros((n, nr)), units="N/m")
        self.add_output("Tp", val=np.zeros((n, nr)), units="N/m")

        diag, node_cols = station_sparsity(n, nr)
        self.declare_partials("alpha", "theta", rows=diag, cols=diag, val=1.0)
        self.declare_partials("alpha", "phi", rows=diag, cols=diag, val=-1.0)
        self._seeds = STATION + loss_dependent_inputs(self.options, NODE)
        self._fill = []
        for out in ("cl", "cd", "Np", "Tp"):
            wrt = COEF_INPUTS if out in ("cl", "cd") else self._seeds
            for slot, name in enumerate(self._seeds):
                if name not in wrt:
                    continue
                cols = diag if name in STATION else node_cols
                self.declare_partials(out, name, rows=diag, cols=cols)
                self._fill.append((out, name, slot))

    def compute(self, inputs, outputs):
        check_station_inputs(*(inputs[k] for k in STATION[1:] + NODE), where=self.msginfo)
        check_finite("phi", inputs["phi"], where=self.msginfo)
        vals = broadcast_inputs(inputs, STATION, NODE, self._shape)
        res = blade_loads(**vals, **self._section_opts)
        for name in ("alpha", "cl", "cd", "Np", "Tp"):
            outputs[name] = res[name]

    def compute_partials(self, inputs, partials):
        vals = broadcast_inputs(inputs, STATION, NODE, self._shape)
        res = blade_loads(**d.seed(vals, self._seeds), **self._section_opts)
        nseed = len(self._seeds)
        grads = {out: res[out].g.reshape(nseed, -1) for out in ("cl", "cd", "Np", "Tp")}
        for out, name, slot in self._fill:
            partials[out, name] = grads[out][slot]
