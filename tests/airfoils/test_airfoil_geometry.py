"""Section area coefficient and thickness against closed-form shapes."""

import numpy as np
import pytest

from propnoise.airfoils.geometry import area_coefficient, max_thickness


def test_ellipse_area():
    # ellipse of chord 2 (semi-axis 1) and thickness 0.24 (semi-axis 0.12): area = pi*1*0.12
    th = np.linspace(0.0, 2 * np.pi, 2001)[:-1]
    xy = np.column_stack([1.0 + np.cos(th), 0.12 * np.sin(th)])
    assert area_coefficient(xy) == pytest.approx(np.pi * 0.12 / 4.0, rel=1e-5)
    assert area_coefficient(xy[::-1]) == pytest.approx(np.pi * 0.12 / 4.0, rel=1e-5)


def _naca00xx(t, n=801):
    # NACA 4-digit thickness distribution (standard, slightly open trailing edge; the shoelace
    # formula closes the contour with the short trailing-edge segment).
    beta = np.linspace(0.0, np.pi, n)
    x = 0.5 * (1 - np.cos(beta))
    yt = 5 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3
                  - 0.1015 * x**4)
    upper = np.column_stack([x[::-1], yt[::-1]])
    lower = np.column_stack([x[1:], -yt[1:]])
    return np.vstack([upper, lower])


@pytest.mark.parametrize("t", [0.06, 0.12, 0.18])
def test_naca_four_digit_area(t):
    # closed form: area = 10 t * integral of the thickness polynomial = 0.68495 t (chord 1)
    coeffs = [0.2969 * 2 / 3, -0.1260 / 2, -0.3516 / 3, 0.2843 / 4, -0.1015 / 5]
    exact = 10 * t * sum(coeffs)
    assert exact == pytest.approx(0.685 * t, rel=1e-3)
    assert area_coefficient(_naca00xx(t)) == pytest.approx(exact, rel=2e-4)
    assert max_thickness(_naca00xx(t)) == pytest.approx(t, rel=1e-3)


def test_mh117_area_coefficient(mh117):
    # A 9.8 % section: between the 0.685 t of a symmetric NACA section and a slender ellipse
    assert 0.60 * 0.098 < mh117.area_coefficient < 0.70 * 0.098
    assert mh117.thickness == pytest.approx(0.098, abs=5e-4)
