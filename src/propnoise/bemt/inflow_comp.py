"""Ning's single BEMT residual in the inflow angle, solved station by station, all at once."""

import numpy as np
import openmdao.api as om

from propnoise.bemt import _dual as d
from propnoise.bemt._common import (add_station_inputs, broadcast_inputs,
                                    declare_section_options, declare_size_options,
                                    loss_dependent_inputs, section_kwargs, station_sparsity,
                                    validate_options)
from propnoise.bemt.kernels import bemt_residual, check_station_inputs, solve_inflow

STATION = ("radii", "chord", "theta")
NODE = ("Rhub", "Rtip", "v", "omega", "rho", "mu", "c0")


class InflowComp(om.ImplicitComponent):
    """Inflow angle ``phi`` from Ning's residual ``R(phi) = 0`` (see :mod:`propnoise.bemt.kernels`).

    ``solve_nonlinear`` brackets every station's root at once (grid in (0, pi/2], then the other
    quadrants in Ning's order) and refines all brackets together with a vectorized
    Chandrupatla method to ``xtol``. The residual of one station depends on that station's
    ``phi`` only, so ``dR/dphi`` is diagonal and ``solve_linear`` is an element-wise division:
    no Newton solver is needed around this component, and total derivatives are exact.

    Options
    -------
    num_nodes, num_radial, num_blades : int
    airfoil : object implementing the airfoil protocol
    tip_loss, hub_loss : bool
    num_bracket_points : int
        Grid points per quadrant when searching for a bracket.
    xtol : float
        Absolute tolerance on ``phi``, rad.

    Inputs
    ------
    radii, chord : (num_nodes, num_radial), m
    theta : (num_nodes, num_radial), rad
        Section pitch from the rotor plane.
    Rhub, Rtip : (num_nodes,), m
    v : (num_nodes,), m/s
        Flight speed (axial inflow), >= 0.
    omega : (num_nodes,), rad/s
        Rotation rate, > 0.
    rho : (num_nodes,), kg/m**3
    mu : (num_nodes,), Pa*s
    c0 : (num_nodes,), m/s

    Outputs
    -------
    phi : (num_nodes, num_radial), rad
        Inflow angle from the rotor plane.
    """

    def initialize(self):
        declare_size_options(self.options)
        declare_section_options(self.options)
        self.options.declare("num_bracket_points", default=20, types=int,
                             desc="grid points per quadrant for the bracket search")
        self.options.declare("xtol", default=1e-12, types=float,
                             desc="absolute tolerance on phi, rad")

    def setup(self):
        validate_options(self.options)
        if self.options["num_bracket_points"] < 2:
            raise ValueError("option 'num_bracket_points' must be >= 2; got "
                             f"{self.options['num_bracket_points']}")
        if not self.options["xtol"] > 0.0:
            raise ValueError(f"option 'xtol' must be > 0; got {self.options['xtol']}")
        n, nr = self.options["num_nodes"], self.options["num_radial"]
        self._shape = (n, nr)
        self._section_opts = section_kwargs(self.options)
        add_station_inputs(self, n, nr)
        self.add_output("phi", val=0.3 * np.ones((n, nr)), units="rad")

        diag, node_cols = station_sparsity(n, nr)
        self.declare_partials("phi", ("phi",) + STATION, rows=diag, cols=diag)
        node = loss_dependent_inputs(self.options, NODE)
        self.declare_partials("phi", node, rows=diag, cols=node_cols)
        # Seed order of the dual evaluation in linearize.
        self._seeds = ("phi",) + STATION + node
        self._dR_dphi = np.ones(n * nr)

    def _station_values(self, inputs, outputs):
        vals = broadcast_inputs(inputs, STATION, NODE, self._shape)
        vals["phi"] = outputs["phi"]
        return vals

    def apply_nonlinear(self, inputs, outputs, residuals):
        # A parent Newton solver may call this without solve_nonlinear: check inputs here too.
        check_station_inputs(*(inputs[k] for k in STATION + NODE), where=self.msginfo)
        vals = self._station_values(inputs, outputs)
        residuals["phi"] = bemt_residual(**vals, **self._section_opts)

    def solve_nonlinear(self, inputs, outputs):
        check_station_inputs(*(inputs[k] for k in STATION + NODE), where=self.msginfo)
        outputs["phi"] = solve_inflow(
            *(inputs[k] for k in STATION + NODE), **self._section_opts,
            num_bracket_points=self.options["num_bracket_points"], xtol=self.options["xtol"],
            where=self.msginfo)

    def linearize(self, inputs, outputs, jacobian):
        vals = self._station_values(inputs, outputs)
        R = bemt_residual(**d.seed(vals, self._seeds), **self._section_opts)
        g = R.g.reshape(len(self._seeds), -1)
        for slot, name in enumerate(self._seeds):
            jacobian["phi", name] = g[slot]
        self._dR_dphi = g[0].copy()

    def solve_linear(self, d_outputs, d_residuals, mode):
        if mode == "fwd":
            d_outputs["phi"] = d_residuals["phi"] / self._dR_dphi.reshape(self._shape)
        else:
            d_residuals["phi"] = d_outputs["phi"] / self._dR_dphi.reshape(self._shape)
