"""Lifting-line geometry and kinematics: section areas, observer times and emission times."""

import numpy as np
import openmdao.api as om

from propnoise.errors import InputRangeError, check_bound

from ._layout import (DEFAULTS, SourceLayout, check_sizes, declare_source_options,
                      default_observer)
from .f1a_kernels import (check_subsonic, emission_time_partials, observer_times,
                          solve_emission_times)


class LiftingLineComp(om.ExplicitComponent):
    """Geometry and motion of the rotating, translating lifting line as seen by the observers.

    Each blade is a radial lifting line of ``num_radial`` compact elements; blade k sits at
    azimuth ``psi = omega tau + 2 pi k / B`` (from +y toward +z, right-handed about the flight
    axis +x) and the hub at ``(v tau, 0, 0)``. For every observer time of one blade passage this
    component solves, by Newton's method to machine precision, the emission time of every
    element (unique for subsonic sources); its derivatives come from the implicit-function
    theorem, so they are smooth in every input.

    Options: num_nodes, num_radial, num_blades, num_observers, num_times, observer_motion,
    area_coefficient (section area / chord**2, >= 0).

    Inputs
    ------
    radii, dradii, chord : (num_nodes, num_radial) [m]
        Element centre radii, element lengths (used only for the tip-radius check) and chords.
    omega : (num_nodes,) [rad/s]; v, c0 : (num_nodes,) [m/s]
    observer_position : (num_nodes, num_observers, 3) [m], at t = 0 (hub at the origin).

    Outputs
    -------
    section_area : (num_nodes, num_radial) [m**2] = area_coefficient * chord**2
    t : (num_nodes, num_observers, num_times) [s]
        Observer times ``t_j = j T / num_times``, ``T = 2 pi / (B omega)`` (no endpoint). For a
        stationary observer the window is the first blade passage of reception time after
        t = 0 (sound emitted shortly before t = 0); the record is then not periodic.
    emission_time : (num_nodes, num_observers, num_times, num_blades, num_radial) [s]
    """

    def initialize(self):
        declare_source_options(self.options)
        self.options.declare("area_coefficient", default=0.0, types=(int, float),
                             desc="blade section area / chord**2")

    def setup(self):
        check_sizes(self.options)
        if not self.options["area_coefficient"] >= 0.0:
            raise ValueError("option 'area_coefficient' (section area / chord**2) must be "
                             f">= 0; got {self.options['area_coefficient']!r}")
        o = self.options
        nn, nr, nb, no, nt = (o["num_nodes"], o["num_radial"], o["num_blades"],
                              o["num_observers"], o["num_times"])
        lay = self.layout = SourceLayout(nn, no, nt, nb, nr)
        self.add_input("radii", val=DEFAULTS["radii"], shape=(nn, nr), units="m")
        self.add_input("dradii", val=DEFAULTS["dradii"], shape=(nn, nr), units="m")
        self.add_input("chord", val=DEFAULTS["chord"], shape=(nn, nr), units="m")
        for name, units in (("omega", "rad/s"), ("v", "m/s"), ("c0", "m/s")):
            self.add_input(name, val=DEFAULTS[name], shape=(nn,), units=units)
        self.add_input("observer_position", val=default_observer(nn, no), units="m")
        self.add_output("section_area", shape=(nn, nr), units="m**2")
        self.add_output("t", shape=(nn, no, nt), units="s")
        self.add_output("emission_time", shape=lay.src_shape, units="s")

        ar = np.arange(nn * nr)
        self.declare_partials("section_area", "chord", rows=ar, cols=ar)
        self.declare_partials("t", "omega", rows=lay.p_rows, cols=lay.p_node)
        self.declare_partials("emission_time", "radii", rows=lay.src_rows, cols=lay.src_elem)
        for name in ("omega", "v", "c0"):
            self.declare_partials("emission_time", name, rows=lay.src_rows, cols=lay.src_node)
        r, c = lay.xyz_pattern(lay.src_obs, lay.src_rows)
        self.declare_partials("emission_time", "observer_position", rows=r, cols=c)

    def _check(self, inputs):
        where = self.msginfo
        check_bound("omega", inputs["omega"], lower=0.0, units="rad/s", where=where)
        check_bound("c0", inputs["c0"], lower=0.0, units="m/s", where=where)
        check_bound("v", inputs["v"], units="m/s", where=where)
        check_bound("radii", inputs["radii"], lower=0.0, units="m", where=where)
        check_bound("observer_position", inputs["observer_position"], where=where)
        tip = np.max(np.real(inputs["radii"] + 0.5 * inputs["dradii"]), axis=1)
        dist = np.linalg.norm(np.real(inputs["observer_position"]), axis=2)
        bad = dist <= tip[:, None]
        if np.any(bad):
            n, k = np.argwhere(bad)[0]
            raise InputRangeError(
                f"{where}: 'observer_position' must be farther from the hub than the tip radius "
                f"({tip[n]:.6g} m) at t = 0; observer {k} of node {n} is {dist[n, k]:.6g} m "
                "away (the compact far-field source model does not apply)")
        check_subsonic(inputs["radii"], inputs["omega"], inputs["v"], inputs["c0"], where)

    def compute(self, inputs, outputs):
        self._check(inputs)
        o = self.options
        outputs["section_area"] = o["area_coefficient"] * inputs["chord"] ** 2
        t = observer_times(inputs["omega"], o["num_blades"], o["num_times"])
        t = np.broadcast_to(t[:, None, :], self.layout.p_shape)
        outputs["t"] = t
        outputs["emission_time"] = self._emission_times(inputs, t)

    def _emission_times(self, inputs, t):
        # The Newton solve is the costly part: reuse it in compute_partials when the inputs are
        # the ones of the last real-valued compute.
        key = [inputs[n] for n in ("radii", "omega", "v", "c0", "observer_position")]
        cache = getattr(self, "_tau_cache", None)
        if cache is not None and all(np.array_equal(a, b) for a, b in zip(cache[0], key)):
            return cache[1]
        o = self.options
        tau = solve_emission_times(t, inputs["radii"], inputs["omega"], inputs["v"],
                                   inputs["c0"], inputs["observer_position"], o["num_blades"],
                                   o["observer_motion"])
        if not np.iscomplexobj(tau):
            self._tau_cache = ([np.array(a) for a in key], tau)
        return tau

    def compute_partials(self, inputs, partials):
        o = self.options
        lay = self.layout
        partials["section_area", "chord"] = (2.0 * o["area_coefficient"]
                                             * inputs["chord"]).ravel()
        t = observer_times(inputs["omega"], o["num_blades"], o["num_times"])
        t = np.broadcast_to(t[:, None, :], lay.p_shape)
        partials["t", "omega"] = (-t / inputs["omega"][:, None, None]).ravel()
        d = emission_time_partials(
            self._emission_times(inputs, t), t, inputs["radii"],
            inputs["omega"], inputs["v"], inputs["c0"], inputs["observer_position"],
            o["num_blades"], o["observer_motion"], t_depends_on_omega=True)
        for name in ("radii", "omega", "v", "c0"):
            partials["emission_time", name] = d[name].ravel()
        partials["emission_time", "observer_position"] = np.stack(
            [d[k] for k in ("x0", "y0", "z0")], axis=-1).ravel()
