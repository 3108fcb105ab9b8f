"""Compact F1A monopole (thickness) noise of the lifting line."""

import numpy as np

from propnoise.errors import check_bound

from ._f1a_base import F1ASourceSumComp
from ._layout import DEFAULTS
from .f1a_kernels import monopole_kernel


class F1AMonopoleComp(F1ASourceSumComp):
    """Thickness noise: paper eqs. (3)-(5), compact monopole of Lopes (2017).

    ``p_T = rho0/(4 pi) sum_{blades, elements} Lambda dl [R(0,2) R''(1,1)
    + R(0,1) R'(0,1) R'(1,1)]_ret`` with constant section area ``Lambda`` and element length
    ``dl = dradii``; the kinematic factors are closed-form in the emission time.

    Inputs
    ------
    emission_time : (num_nodes, num_observers, num_times, num_blades, num_radial) [s]
    t : (num_nodes, num_observers, num_times) [s] observer times
    radii, dradii : (num_nodes, num_radial) [m]; section_area : (num_nodes, num_radial) [m**2]
    omega [rad/s], v [m/s], c0 [m/s], rho [kg/m**3] : (num_nodes,)
    observer_position : (num_nodes, num_observers, 3) [m] at t = 0

    Outputs
    -------
    p_thickness : (num_nodes, num_observers, num_times) [Pa]
    """

    element_inputs = (("dradii", "m", DEFAULTS["dradii"]), ("section_area", "m**2", 0.0))
    node_inputs = (("omega", "rad/s"), ("v", "m/s"), ("c0", "m/s"), ("rho", "kg/m**3"))
    output_name = "p_thickness"

    def _weights(self, inputs):
        return (inputs["rho"][:, None] * inputs["section_area"] * inputs["dradii"]
                / (4.0 * np.pi))[:, None, None, None, :]

    def compute(self, inputs, outputs):
        self._check_common(inputs)
        check_bound("rho", inputs["rho"], lower=0.0, units="kg/m**3", where=self.msginfo)
        check_bound("section_area", inputs["section_area"], lower=0.0, lower_inclusive=True,
                    units="m**2", where=self.msginfo)
        geo = self._geometry(inputs)
        _, _, R, W, V, C = geo[:6]
        wx, wr, wp = geo[8:11]
        kern = monopole_kernel(wx, wr, wp, R, W, V, C)
        outputs["p_thickness"] = np.sum(self._weights(inputs) * kern, axis=(3, 4))

    def compute_partials(self, inputs, partials):
        geo = self._geometry(inputs)
        _, _, R, W, V, C = geo[:6]
        wx, wr, wp = geo[8:11]
        kern, g = monopole_kernel(wx, wr, wp, R, W, V, C, partials=True)
        k = self._weights(inputs)
        g_geom = tuple(k * gi for gi in g[:6])
        rho = inputs["rho"][:, None, None, None, None]
        area = inputs["section_area"][:, None, None, None, :]
        dl = inputs["dradii"][:, None, None, None, :]
        base = rho * kern / (4.0 * np.pi)
        elem = {"dradii": base * area, "section_area": base * dl}
        node = {"c0": k * g[6], "rho": k * kern / rho}
        self._set_partials(partials, inputs, geo, g_geom, elem, node)
