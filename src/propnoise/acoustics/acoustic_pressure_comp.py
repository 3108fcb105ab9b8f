"""Total acoustic pressure: thickness plus loading."""

import numpy as np
import openmdao.api as om

from propnoise.errors import check_positive_option


class AcousticPressureComp(om.ExplicitComponent):
    """``p = p_thickness + p_loading``.

    Inputs: p_thickness, p_loading (num_nodes, num_observers, num_times) [Pa].
    Output: p (num_nodes, num_observers, num_times) [Pa].
    """

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int)
        self.options.declare("num_observers", default=1, types=int)
        self.options.declare("num_times", default=64, types=int)

    def setup(self):
        o = self.options
        for name in ("num_nodes", "num_observers", "num_times"):
            check_positive_option(name, o[name])
        shape = (o["num_nodes"], o["num_observers"], o["num_times"])
        self.add_input("p_thickness", shape=shape, units="Pa")
        self.add_input("p_loading", shape=shape, units="Pa")
        self.add_output("p", shape=shape, units="Pa")
        ar = np.arange(int(np.prod(shape)))
        self.declare_partials("p", ["p_thickness", "p_loading"], rows=ar, cols=ar, val=1.0)

    def compute(self, inputs, outputs):
        outputs["p"] = inputs["p_thickness"] + inputs["p_loading"]
