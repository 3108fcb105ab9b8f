"""Radial mesh of a blade: cell-centred stations of equal length between hub and tip."""

import numpy as np
import openmdao.api as om

from propnoise.bemt._common import declare_size_options, validate_options
from propnoise.bemt.kernels import cell_centred_radii
from propnoise.errors import InputRangeError, check_bound


class MeshComp(om.ExplicitComponent):
    """Cell-centred radii and uniform element lengths from the hub and tip radius.

    ``radii[i, j] = Rhub + (j + 1/2) (Rtip - Rhub) / num_radial``,
    ``dradii[i, j] = (Rtip - Rhub) / num_radial``.

    Options
    -------
    num_nodes : int
        Operating points.
    num_radial : int
        Blade elements.

    Inputs
    ------
    Rhub, Rtip : (num_nodes,), m
        Hub and tip radius.

    Outputs
    -------
    radii, dradii : (num_nodes, num_radial), m
        Element centres and lengths.
    """

    def initialize(self):
        declare_size_options(self.options)

    def setup(self):
        validate_options(self.options, section=False)
        n, nr = self.options["num_nodes"], self.options["num_radial"]
        self.add_input("Rhub", val=0.15 * np.ones(n), units="m")
        self.add_input("Rtip", val=0.75 * np.ones(n), units="m")
        self.add_output("radii", val=np.ones((n, nr)), units="m")
        self.add_output("dradii", val=np.ones((n, nr)), units="m")

        rows = np.arange(n * nr)
        cols = np.repeat(np.arange(n), nr)
        frac = np.tile((np.arange(nr) + 0.5) / nr, n)
        self.declare_partials("radii", "Rhub", rows=rows, cols=cols, val=1.0 - frac)
        self.declare_partials("radii", "Rtip", rows=rows, cols=cols, val=frac)
        self.declare_partials("dradii", "Rhub", rows=rows, cols=cols, val=-1.0 / nr)
        self.declare_partials("dradii", "Rtip", rows=rows, cols=cols, val=1.0 / nr)

    def compute(self, inputs, outputs):
        Rhub, Rtip = inputs["Rhub"], inputs["Rtip"]
        check_bound("Rhub", Rhub, lower=0.0, units="m", where=self.msginfo)
        check_bound("Rtip", Rtip, lower=0.0, units="m", where=self.msginfo)
        bad = np.real(Rhub) >= np.real(Rtip)
        if np.any(bad):
            i = int(np.argmax(bad))
            raise InputRangeError(f"{self.msginfo}: 'Rhub' must be < 'Rtip'; got "
                                  f"Rhub={np.real(Rhub[i])} m >= Rtip={np.real(Rtip[i])} m "
                                  f"at node {i}")
        outputs["radii"], outputs["dradii"] = cell_centred_radii(Rhub, Rtip,
                                                                 self.options["num_radial"])
