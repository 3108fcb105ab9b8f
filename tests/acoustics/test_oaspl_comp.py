"""OASPL component: closed-form levels of sampled tones."""

import numpy as np
import openmdao.api as om
import pytest

from propnoise.acoustics import OASPLComp, oaspl
from propnoise.errors import InputRangeError


def _run(p):
    nn, no, nt = p.shape
    prob = om.Problem()
    prob.model.add_subsystem("oaspl", OASPLComp(num_nodes=nn, num_observers=no, num_times=nt),
                             promotes=["*"])
    prob.setup()
    prob.set_val("p", p)
    prob.run_model()
    return prob.get_val("oaspl")


def test_tones_and_offset():
    """A + a1 sin + a3 cos(3.): mean square (a1^2 + a3^2)/2, the offset A removed."""
    nt = 32
    phase = 2 * np.pi * np.arange(nt) / nt
    a1, a3 = np.array([2.0, 0.02]), np.array([0.5, 0.0])
    p = (7.0 + a1[:, None] * np.sin(phase + 0.3) + a3[:, None] * np.cos(3 * phase))[None]
    ref = 10 * np.log10((a1**2 + a3**2) / 2 / (20e-6) ** 2)
    assert _run(p)[0] == pytest.approx(ref, abs=1e-12)
    assert oaspl(p)[0] == pytest.approx(ref, abs=1e-12)
    # 1 Pa rms is 93.98 dB re 20 uPa
    assert _run(np.sqrt(2) * np.sin(phase)[None, None])[0, 0] == pytest.approx(93.9794, abs=1e-4)


def test_silent_record_raises():
    with pytest.raises(InputRangeError, match="'p' has no fluctuation"):
        _run(np.full((1, 1, 8), 3.0))
