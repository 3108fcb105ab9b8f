"""The airfoil protocol: what the BEMT components call for section lift and drag.

Any object with an ``evaluate(alpha, Re, Mach)`` method that returns an
:class:`AirfoilCoefficients` (or anything with the same attributes) can be passed as the
``airfoil`` option of the BEMT group, so users can plug in their own section model.

``alpha`` is in radians; ``Re`` is the chord Reynolds number; ``Mach`` the section Mach number.
All three are arrays of one shape (or broadcastable to it), and every returned attribute has
that shape.
"""

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from propnoise.errors import check_bound, check_finite


@dataclass
class AirfoilCoefficients:
    """Section coefficients and their partial derivatives, each of ``alpha``'s shape.

    Attributes
    ----------
    cl, cd : ndarray
        Lift and drag coefficients.
    dcl_dalpha, dcd_dalpha : ndarray
        Derivatives with respect to angle of attack, per radian.
    dcl_dRe, dcd_dRe : ndarray
        Derivatives with respect to Reynolds number (not its logarithm).
    dcl_dMach, dcd_dMach : ndarray
        Derivatives with respect to Mach number.
    """

    cl: np.ndarray
    cd: np.ndarray
    dcl_dalpha: np.ndarray
    dcd_dalpha: np.ndarray
    dcl_dRe: np.ndarray
    dcd_dRe: np.ndarray
    dcl_dMach: np.ndarray
    dcd_dMach: np.ndarray


@runtime_checkable
class Airfoil(Protocol):
    """Anything BEMT can ask for section coefficients."""

    def evaluate(self, alpha, Re, Mach) -> AirfoilCoefficients:  # pragma: no cover - protocol
        ...


def validate_airfoil_inputs(alpha, Re, Mach, where="airfoil.evaluate"):
    """Broadcast the inputs to one shape and reject non-finite alpha, Re <= 0, Mach outside [0, 1).

    Raises :class:`propnoise.errors.InputRangeError` (an ``AnalysisError`` and a ``ValueError``).
    Returns the three arrays broadcast to a common shape (dtype kept, so complex step passes).
    """
    alpha, Re, Mach = np.broadcast_arrays(np.asarray(alpha), np.asarray(Re), np.asarray(Mach))
    check_finite("alpha", alpha, where)
    check_bound("Re", Re, lower=0.0, where=where)
    check_bound("Mach", Mach, lower=0.0, upper=1.0, lower_inclusive=True, where=where)
    return alpha, Re, Mach
