"""Common machinery of the F1A monopole and dipole components."""

import numpy as np
import openmdao.api as om

from propnoise.errors import check_bound

from ._layout import (DEFAULTS, SourceLayout, check_sizes, declare_source_options,
                      default_observer)
from .f1a_kernels import broadcast_source, chain_to_inputs, local_vector


class F1ASourceSumComp(om.ExplicitComponent):
    """Base: a pressure summed over blades and elements of a kernel at the emission times."""

    #: names of the (num_nodes, num_radial) element inputs beyond 'radii' (with units)
    element_inputs = ()
    output_name = ""

    def initialize(self):
        declare_source_options(self.options)

    def setup(self):
        check_sizes(self.options)
        o = self.options
        nn, nr, nb, no, nt = (o["num_nodes"], o["num_radial"], o["num_blades"],
                              o["num_observers"], o["num_times"])
        lay = self.layout = SourceLayout(nn, no, nt, nb, nr)
        self.add_input("emission_time", shape=lay.src_shape, units="s")
        self.add_input("t", shape=lay.p_shape, units="s")
        self.add_input("radii", val=DEFAULTS["radii"], shape=(nn, nr), units="m")
        for name, units, val in self.element_inputs:
            self.add_input(name, val=val, shape=(nn, nr), units=units)
        for name, units in self.node_inputs:
            self.add_input(name, val=DEFAULTS[name], shape=(nn,), units=units)
        self.add_input("observer_position", val=default_observer(nn, no), units="m")
        self.add_output(self.output_name, shape=lay.p_shape, units="Pa")

        out = self.output_name
        self.declare_partials(out, "emission_time", rows=lay.src_p, cols=lay.src_rows)
        if o["observer_motion"] == "with_hub":
            self.declare_partials(out, "t", rows=lay.p_rows, cols=lay.p_rows)
        self.declare_partials(out, ["radii"] + [e[0] for e in self.element_inputs],
                              rows=lay.pe_rows, cols=lay.pe_cols)
        self.declare_partials(out, [n[0] for n in self.node_inputs], rows=lay.p_rows,
                              cols=lay.p_node)
        r, c = lay.xyz_pattern(lay.p_obs, lay.p_rows)
        self.declare_partials(out, "observer_position", rows=r, cols=c)

    _geometry_keys = ("emission_time", "t", "radii", "omega", "v", "c0", "observer_position")

    def _geometry(self, inputs):
        # compute_partials follows compute at the same point: reuse the trigonometry then.
        key = [inputs[n] for n in self._geometry_keys]
        cache = getattr(self, "_geometry_cache", None)
        if cache is not None and all(np.array_equal(a, b) for a, b in zip(cache[0], key)):
            return cache[1]
        geo = self._compute_geometry(inputs)
        if not np.iscomplexobj(geo[8]):
            self._geometry_cache = ([np.array(a) for a in key], geo)
        return geo

    def _compute_geometry(self, inputs):
        o = self.options
        T, R, W, V, C, X, phase = broadcast_source(
            inputs["t"], inputs["radii"], inputs["omega"], inputs["v"], inputs["c0"],
            inputs["observer_position"], o["num_blades"])
        tau = inputs["emission_time"]
        wx, wr, wp, cp, sp = local_vector(tau, T, R, W, V, X, phase, o["observer_motion"])
        return tau, T, R, W, V, C, X, phase, wx, wr, wp, cp, sp

    def _check_common(self, inputs):
        check_bound("omega", inputs["omega"], lower=0.0, units="rad/s", where=self.msginfo)
        check_bound("c0", inputs["c0"], lower=0.0, units="m/s", where=self.msginfo)

    def _set_partials(self, partials, inputs, geo, g_geom, elem_partials, node_extra):
        """Fill partials from per-source derivatives wrt (wx, wr, wp, R, W, V) and extras.

        ``g_geom``: tuple of 6 per-source arrays already multiplied by the element weights;
        ``elem_partials``: {input name: per-source array} summed over blades;
        ``node_extra``: {input name: per-source array} summed over blades and elements.
        """
        tau, T, R, W, V, C, X, phase, wx, wr, wp, cp, sp = geo
        lay = self.layout
        out = self.output_name
        shape = lay.src_shape
        d = chain_to_inputs(g_geom, tau, T, R, W, V, X, phase, wr, wp, cp, sp,
                            self.options["observer_motion"])
        full = {k: np.broadcast_to(v, shape) for k, v in d.items() if v is not None}
        partials[out, "emission_time"] = full["tau"].ravel()
        if "t" in full:
            partials[out, "t"] = full["t"].sum(axis=(3, 4)).ravel()
        partials[out, "radii"] = full["radii"].sum(axis=3).ravel()
        for name, val in elem_partials.items():
            partials[out, name] = np.broadcast_to(val, shape).sum(axis=3).ravel()
        partials[out, "omega"] = full["omega"].sum(axis=(3, 4)).ravel()
        partials[out, "v"] = full["v"].sum(axis=(3, 4)).ravel()
        for name, val in node_extra.items():
            partials[out, name] = np.broadcast_to(val, shape).sum(axis=(3, 4)).ravel()
        partials[out, "observer_position"] = np.stack(
            [full[k].sum(axis=(3, 4)) for k in ("x0", "y0", "z0")], axis=-1).ravel()
