"""A closed-form airfoil that implements the airfoil protocol (used by tests and examples)."""

import numpy as np

from propnoise.airfoils.protocol import AirfoilCoefficients, validate_airfoil_inputs


class AnalyticAirfoil:
    """Linear lift and quadratic drag polar, optionally scaled with Reynolds and Mach number.

    ``cl = cl_alpha * (alpha - alpha0) / beta`` with ``beta = sqrt(1 - M**2)`` when
    ``prandtl_glauert`` is on (else 1), and
    ``cd = (cd0 + cd1*cl + cd2*cl**2) * (Re / Re_ref)**(-re_exponent)``.

    Complex-step safe: every operation is analytic in its inputs.

    Parameters
    ----------
    cl_alpha : float
        Lift-curve slope, per radian.
    alpha0 : float
        Zero-lift angle of attack, rad.
    cd0, cd1, cd2 : float
        Drag-polar coefficients.
    re_ref : float or None
        Reference Reynolds number of the drag scaling; None turns the scaling off.
    re_exponent : float
        Exponent of the Reynolds scaling (0.2 is the classic turbulent flat-plate value).
    prandtl_glauert : bool
        Apply the Prandtl–Glauert factor to lift.
    """

    def __init__(self, cl_alpha=2 * np.pi, alpha0=0.0, cd0=0.008, cd1=0.0, cd2=0.0,
                 re_ref=None, re_exponent=0.2, prandtl_glauert=False):
        self.cl_alpha = cl_alpha
        self.alpha0 = alpha0
        self.cd0, self.cd1, self.cd2 = cd0, cd1, cd2
        self.re_ref = re_ref
        self.re_exponent = re_exponent
        self.prandtl_glauert = prandtl_glauert

    def evaluate(self, alpha, Re, Mach):
        alpha, Re, Mach = validate_airfoil_inputs(alpha, Re, Mach, "AnalyticAirfoil.evaluate")
        if self.prandtl_glauert:
            inv_beta = 1.0 / np.sqrt(1.0 - Mach**2)
            dinvbeta_dM = Mach * inv_beta**3
        else:
            inv_beta = np.ones_like(Mach)
            dinvbeta_dM = np.zeros_like(Mach)
        cl_inc = self.cl_alpha * (alpha - self.alpha0)
        cl = cl_inc * inv_beta
        dcl_dalpha = self.cl_alpha * inv_beta
        dcl_dMach = cl_inc * dinvbeta_dM
        dcl_dRe = np.zeros_like(cl)

        cd_polar = self.cd0 + self.cd1 * cl + self.cd2 * cl**2
        dpolar_dcl = self.cd1 + 2 * self.cd2 * cl
        if self.re_ref is None:
            scale = np.ones_like(Re)
            dscale_dRe = np.zeros_like(Re)
        else:
            scale = (Re / self.re_ref) ** (-self.re_exponent)
            dscale_dRe = -self.re_exponent * scale / Re
        cd = cd_polar * scale
        dcd_dalpha = dpolar_dcl * dcl_dalpha * scale
        dcd_dMach = dpolar_dcl * dcl_dMach * scale
        dcd_dRe = cd_polar * dscale_dRe
        return AirfoilCoefficients(cl=cl, cd=cd, dcl_dalpha=dcl_dalpha, dcd_dalpha=dcd_dalpha,
                                   dcl_dRe=dcl_dRe, dcd_dRe=dcd_dRe, dcl_dMach=dcl_dMach,
                                   dcd_dMach=dcd_dMach)
