"""Overall sound pressure level of a pressure record (paper eq. 10)."""

import numpy as np
import openmdao.api as om

from propnoise.errors import InputRangeError, check_finite

from ._layout import declare_record_options, record_shape
from .f1a_kernels import P_REF


def oaspl(p, p_ref=P_REF):
    """OASPL [dB] = 10 log10(mean((p - mean p)**2) / p_ref**2) over the last axis."""
    p = np.asarray(p)
    dev = p - np.mean(p, axis=-1, keepdims=True)
    return 10.0 * np.log10(np.mean(dev * dev, axis=-1) / p_ref**2)


class OASPLComp(om.ExplicitComponent):
    """OASPL of each observer's record over the output window (one blade passage).

    ``OASPL = 10 log10(<(p - <p>)**2> / p_ref**2)``, ``p_ref = 20 uPa``, mean over the
    ``num_times`` uniform samples. For the periodic (with-hub) record this is the exact mean
    over the period of the sampled, band-limited signal.

    Input: p (num_nodes, num_observers, num_times) [Pa].
    Output: oaspl (num_nodes, num_observers) [dB].
    """

    def initialize(self):
        declare_record_options(self.options)

    def setup(self):
        nn, no, nt = record_shape(self.options)
        self.add_input("p", shape=(nn, no, nt), units="Pa")
        # OpenMDAO has no decibel unit: dimensionless, documented as dB re 20 uPa.
        self.add_output("oaspl", shape=(nn, no), units=None, desc="OASPL [dB re 20 uPa]")
        rows = np.repeat(np.arange(nn * no), nt)
        self.declare_partials("oaspl", "p", rows=rows, cols=np.arange(nn * no * nt))

    def compute(self, inputs, outputs):
        p = inputs["p"]
        check_finite("p", p, where=self.msginfo)
        dev = p - np.mean(p, axis=-1, keepdims=True)
        msq = np.mean(dev * dev, axis=-1)
        if np.any(np.real(msq) <= 0.0):
            raise InputRangeError(f"{self.msginfo}: 'p' has no fluctuation (mean square 0); "
                                  "OASPL is -inf")
        outputs["oaspl"] = 10.0 * np.log10(msq / P_REF**2)

    def compute_partials(self, inputs, partials):
        p = inputs["p"]
        nt = p.shape[-1]
        dev = p - np.mean(p, axis=-1, keepdims=True)
        msq = np.mean(dev * dev, axis=-1, keepdims=True)
        # d mean(dev^2)/dp_j = 2 dev_j / N (the mean's own derivative sums to zero)
        partials["oaspl", "p"] = (10.0 / np.log(10.0) * 2.0 * dev / (nt * msq)).ravel()
