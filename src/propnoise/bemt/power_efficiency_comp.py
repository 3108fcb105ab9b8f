"""Shaft power and propulsive efficiency of the rotor."""

import numpy as np
import openmdao.api as om

from propnoise.bemt._common import declare_size_options, validate_options


class PowerEfficiencyComp(om.ExplicitComponent):
    """``power = torque * omega`` and ``efficiency = thrust * v / power``.

    Options
    -------
    num_nodes : int

    Inputs
    ------
    thrust : (num_nodes,), N
    torque : (num_nodes,), N*m
    v : (num_nodes,), m/s
    omega : (num_nodes,), rad/s

    Outputs
    -------
    power : (num_nodes,), W
        Shaft power.
    efficiency : (num_nodes,), dimensionless
        Propulsive efficiency T V / (Q Omega).
    """

    def initialize(self):
        declare_size_options(self.options, radial=False)

    def setup(self):
        validate_options(self.options, section=False)
        n = self.options["num_nodes"]
        self.add_input("thrust", val=np.ones(n), units="N")
        self.add_input("torque", val=np.ones(n), units="N*m")
        self.add_input("v", val=50.0 * np.ones(n), units="m/s")
        self.add_input("omega", val=200.0 * np.ones(n), units="rad/s")
        self.add_output("power", val=np.ones(n), units="W")
        self.add_output("efficiency", val=np.ones(n))
        nodes = np.arange(n)
        self.declare_partials("power", ["torque", "omega"], rows=nodes, cols=nodes)
        self.declare_partials("efficiency", ["thrust", "torque", "v", "omega"], rows=nodes,
                              cols=nodes)

    def compute(self, inputs, outputs):
        power = inputs["torque"] * inputs["omega"]
        outputs["power"] = power
        outputs["efficiency"] = inputs["thrust"] * inputs["v"] / power

    def compute_partials(self, inputs, partials):
        T, Q, v, om_ = inputs["thrust"], inputs["torque"], inputs["v"], inputs["omega"]
        eff = T * v / (Q * om_)
        partials["power", "torque"] = om_
        partials["power", "omega"] = Q
        partials["efficiency", "thrust"] = v / (Q * om_)
        partials["efficiency", "v"] = T / (Q * om_)
        partials["efficiency", "torque"] = -eff / Q
        partials["efficiency", "omega"] = -eff / om_
