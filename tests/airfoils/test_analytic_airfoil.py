"""The analytic airfoil: closed-form values, derivatives against complex step, bad inputs."""

import numpy as np
import pytest

from propnoise.airfoils import Airfoil, AnalyticAirfoil
from propnoise.errors import InputRangeError

FULL = dict(cl_alpha=5.9, alpha0=-0.04, cd0=0.008, cd1=-0.002, cd2=0.012, re_ref=5e5,
            re_exponent=0.2, prandtl_glauert=True)
DERIVATIVES = ("dcl_dalpha", "dcd_dalpha", "dcl_dRe", "dcd_dRe", "dcl_dMach", "dcd_dMach")


def test_thin_airfoil_defaults():
    """Default: thin-airfoil lift slope 2 pi, constant drag, no Re or Mach effect."""
    foil = AnalyticAirfoil()
    assert isinstance(foil, Airfoil)
    r = foil.evaluate(np.radians([0.0, 5.0]), 1e6, 0.5)
    np.testing.assert_allclose(r.cl, [0.0, 2 * np.pi * np.radians(5.0)], rtol=1e-15)
    np.testing.assert_allclose(r.cd, 0.008, rtol=1e-15)
    for name in ("dcl_dRe", "dcd_dRe", "dcl_dMach", "dcd_dMach"):
        assert np.all(getattr(r, name) == 0.0)


def test_prandtl_glauert_and_reynolds_scaling():
    foil = AnalyticAirfoil(**FULL)
    alpha = np.array([0.06, 0.06, 0.06])
    mach = np.array([0.0, 0.6, 0.8])           # beta = 1, 0.8, 0.6
    re_number = np.array([5e5, 5e5 * 32.0, 5e5 / 32.0])   # scale 1, 1/2, 2 for exponent 0.2
    r = foil.evaluate(alpha, re_number, mach)
    cl_inc = 5.9 * (0.06 + 0.04)
    np.testing.assert_allclose(r.cl, cl_inc / np.array([1.0, 0.8, 0.6]), rtol=1e-14)
    polar = 0.008 - 0.002 * r.cl + 0.012 * r.cl**2
    np.testing.assert_allclose(r.cd, polar * np.array([1.0, 0.5, 2.0]), rtol=1e-14)


def test_derivatives_match_complex_step():
    foil = AnalyticAirfoil(**FULL)
    rng = np.random.default_rng(0)
    n = 50
    alpha, re_number, mach = (rng.uniform(-0.3, 0.4, n), 10 ** rng.uniform(5, 6.5, n),
                              rng.uniform(0.0, 0.9, n))
    base = foil.evaluate(alpha, re_number, mach)
    h = 1e-30
    for k, name in enumerate(("alpha", "Re", "Mach")):
        args = [alpha.astype(complex), re_number.astype(complex), mach.astype(complex)]
        step = h * (re_number if name == "Re" else 1.0)
        args[k] = args[k] + 1j * step
        r = foil.evaluate(*args)
        for out in ("cl", "cd"):
            np.testing.assert_allclose(getattr(base, f"d{out}_d{name}"),
                                       getattr(r, out).imag / step, rtol=1e-12, atol=1e-300,
                                       err_msg=f"d{out}_d{name}")


def test_shapes_broadcast():
    r = AnalyticAirfoil(**FULL).evaluate(np.zeros((2, 3)), 1e6, np.full(3, 0.3))
    for name in ("cl", "cd", *DERIVATIVES):
        assert getattr(r, name).shape == (2, 3)


@pytest.mark.parametrize("alpha, re_number, mach, match", [
    (np.nan, 1e6, 0.3, "alpha"), (0.1, 0.0, 0.3, "Re"), (0.1, 1e6, 1.0, "Mach")])
def test_bad_inputs_raise(alpha, re_number, mach, match):
    with pytest.raises(InputRangeError, match=match):
        AnalyticAirfoil(**FULL).evaluate(np.array([0.0, alpha]), re_number, mach)
