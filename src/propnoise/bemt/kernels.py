"""Numerical kernels of blade element momentum theory (plain numpy in, numpy out).

The formulation is the single-residual method of

    S. A. Ning, "A simple solution method for the blade element momentum equations with
    guaranteed convergence", Wind Energy 17 (2014) 1327-1345, doi:10.1002/we.1636,

written here in the propeller convention. Inflow at a station is ``Vx = v`` (flight speed,
along the thrust axis) and ``Vy = omega * r`` (rotation); ``phi`` is the inflow angle from the
rotor plane, ``alpha = theta - phi``.

Propeller sign convention
-------------------------
With ``cn = cl cos(phi) - cd sin(phi)`` (thrust, positive forward) and
``ct = cl sin(phi) + cd cos(phi)`` (positive opposing rotation), the induction parameters are

    k  = sigma' cn / (4 F sin^2 phi),     kp = sigma' ct / (4 F sin phi cos phi),
    sigma' = B c / (2 pi r),

and axial and tangential inductions ``a = k / (1 - k)``, ``a' = kp / (1 + kp)`` give the velocity
at the blade ``(Vx (1 + a), Vy (1 - a'))``. A propeller is exactly Ning's turbine with the
section lift and both loads reversed in sign (``k_turbine = -k``, ``kp_turbine = -kp``), so
Ning's regions carry over:

* ``phi > 0`` and ``k >= -2/3`` (momentum region, every normal propeller state):
  ``R = sin(phi) (1 - k) - (Vx / Vy) cos(phi) (1 + kp)``;
* ``phi > 0`` and ``k < -2/3`` (heavily windmilling, Ning's high-induction region): Buhl's
  empirical correction in terms of ``k_t = -k``,
  ``a_t = (g1 - sqrt(g2)) / g3``, ``g1 = 2 F k_t - (10/9 - F)``, ``g2 = 2 F k_t - F (4/3 - F)``,
  ``g3 = 2 F k_t - (25/9 - 2 F)`` (``a_t = 1 - 1/(2 sqrt(g2))`` where ``|g3| < 1e-6``), and
  ``R = sin(phi) / (1 - a_t) - (Vx / Vy) cos(phi) (1 + kp)``;
* ``phi < 0`` (Ning's "propeller brake" region of the turbine frame):
  ``R = sin(phi) (1 + k) - (Vx / Vy) cos(phi) (1 + kp)``.
  As in Ning's method, ``kp`` keeps the signed ``sin(phi)`` here, so the tangential induction
  of this reversed-flow region is not the mirror image of the ``phi > 0`` one: in hover with
  the pitch reversed, ``phi`` mirrors exactly but the loads do not (about 50 % more thrust
  magnitude for the X-57 blade). Normal propeller states never reach this region.

``sin(phi) (1 - k)`` is Ning's ``sin(phi) / (1 - a)`` multiplied out, which removes the
removable singularity at ``k = 1`` (the hover state, ``Vx = 0``). ``cos(phi) (1 + kp)`` is
likewise written ``cos(phi) + sigma' ct / (4 F sin(phi))`` so the residual is finite at
``phi = pi/2``.

Loads use the relative speed ``W = Vy (1 - a') / cos(phi) = Vy / (cos(phi) + sigma' ct /
(4 F sin(phi)))``, which equals Ning's ``sqrt((Vx (1+a))^2 + (Vy (1-a'))^2)`` wherever the residual
vanishes (so totals are identical) and stays regular in hover.

Prandtl's loss factor is ``F = F_tip F_hub``, ``F_tip = (2/pi) arccos(exp(-B (Rtip - r) /
(2 r |sin phi|)))``, ``F_hub = (2/pi) arccos(exp(-B (r - Rhub) / (2 Rhub |sin phi|)))``.

Reynolds and Mach number use the uninduced speed ``W0 = sqrt(Vx^2 + Vy^2)``:
``Re = rho W0 c / mu``, ``Mach = W0 / c0`` (as Ning does; induction barely changes them).

Every kernel is complex-step safe (branches and absolute values act on real parts) and accepts
:class:`propnoise.bemt._dual.Dual` inputs to return exact derivatives.
"""

import numpy as np
import openmdao.api as om

from propnoise.bemt import _dual as d
from propnoise.errors import InputRangeError, check_bound, check_finite

#: Names of the station inputs of :func:`bemt_residual` and :func:`blade_loads`, in the order
#: of the derivative slots the components use.
STATION_INPUTS = ("phi", "radii", "chord", "theta", "Rhub", "Rtip", "v", "omega", "rho", "mu",
                  "c0")

_TWO_THIRDS = 2.0 / 3.0


class BEMTConvergenceError(om.AnalysisError):
    """No bracket of the BEMT residual was found at some station (an ``AnalysisError``)."""


# ---------------------------------------------------------------------------------------------
# Mesh and loss factors
# ---------------------------------------------------------------------------------------------
def cell_centred_radii(Rhub, Rtip, num_radial):
    """Cell-centred radii and element lengths of ``num_radial`` equal elements.

    Parameters
    ----------
    Rhub, Rtip : array_like, shape (num_nodes,)
        Hub and tip radius, m.
    num_radial : int
        Number of elements.

    Returns
    -------
    radii, dradii : ndarray, shape (num_nodes, num_radial)
        Element centres and lengths, m.
    """
    Rhub = np.asarray(Rhub)
    Rtip = np.asarray(Rtip)
    frac = (np.arange(num_radial) + 0.5) / num_radial
    span = (Rtip - Rhub)[..., None]
    radii = Rhub[..., None] + span * frac
    dradii = span * np.ones(num_radial) / num_radial
    return radii, dradii


def _abs_real_sign(x):
    """``|x|`` for real or complex-step (or dual) ``x``: multiply by the sign of the real part."""
    sgn = np.where(np.real(d.value(x)) >= 0.0, 1.0, -1.0)
    return x * sgn


def _loss_from_factors(abs_s, tip_factor, hub_factor):
    """Prandtl ``F`` from ``|sin(phi)|`` and the phi-independent exponent factors (or None)."""
    F = 1.0
    if tip_factor is not None:
        F = (2.0 / np.pi) * d.arccos(d.exp(-(tip_factor / abs_s)))
    if hub_factor is not None:
        F = F * ((2.0 / np.pi) * d.arccos(d.exp(-(hub_factor / abs_s))))
    return F


def prandtl_loss(phi, r, Rhub, Rtip, num_blades, tip_loss=True, hub_loss=True):
    """Prandtl tip and hub loss factor ``F`` (see module docstring).

    Parameters
    ----------
    phi : array_like
        Inflow angle, rad (nonzero).
    r, Rhub, Rtip : array_like
        Station, hub and tip radius, m (broadcast with ``phi``).
    num_blades : int
        Number of blades B.
    tip_loss, hub_loss : bool
        Switch each factor on.

    Returns
    -------
    F : ndarray (or Dual)
        Loss factor in (0, 1]; 1 where both are off. Tends to 0 as r -> Rtip or r -> Rhub.
    """
    tip = 0.5 * num_blades * (Rtip - r) / r if tip_loss else None
    hub = 0.5 * num_blades * (r - Rhub) / Rhub if hub_loss else None
    return _loss_from_factors(_abs_real_sign(d.sin(phi)), tip, hub)


# ---------------------------------------------------------------------------------------------
# Section state
# ---------------------------------------------------------------------------------------------
def _airfoil(airfoil, alpha, Re, Mach):
    """Section cl, cd from the airfoil protocol, as duals when any input is a dual."""
    av, rv, mv = d.value(alpha), d.value(Re), d.value(Mach)
    coef = airfoil.evaluate(av, rv, mv)
    if not any(isinstance(x, d.Dual) for x in (alpha, Re, Mach)):
        return coef.cl, coef.cd
    gcl, gcd = 0.0, 0.0
    if isinstance(alpha, d.Dual):
        gcl = alpha.g * coef.dcl_dalpha
        gcd = alpha.g * coef.dcd_dalpha
    # Re and Mach are constants when only phi/theta are seeded.
    if isinstance(Re, d.Dual):
        gcl = gcl + Re.g * coef.dcl_dRe
        gcd = gcd + Re.g * coef.dcd_dRe
    if isinstance(Mach, d.Dual):
        gcl = gcl + Mach.g * coef.dcl_dMach
        gcd = gcd + Mach.g * coef.dcd_dMach
    return d.Dual(coef.cl, gcl), d.Dual(coef.cd, gcd)


def station_constants(radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0, *, num_blades,
                      tip_loss=True, hub_loss=True):
    """Everything at a station that does not depend on ``phi`` (computed once per solve).

    Returns a dict: ``Vy`` = omega r, ``v_over_Vy``, ``Re``, ``Mach``, ``theta``, ``rho_c``
    (rho chord), ``solidity_q`` = B c / (8 pi r) (= sigma'/4), and the Prandtl exponent factors
    ``tip`` = B (Rtip - r) / (2 r), ``hub`` = B (r - Rhub) / (2 Rhub) (None when off).
    """
    Vy = omega * radii
    W0 = d.sqrt(v * v + Vy * Vy)
    return dict(
        Vy=Vy,
        v_over_Vy=v / Vy,
        Re=rho * W0 * chord / mu,
        Mach=W0 / c0,
        theta=theta,
        rho_c=rho * chord,
        solidity_q=(num_blades / (8.0 * np.pi)) * chord / radii,
        tip=0.5 * num_blades * (Rtip - radii) / radii if tip_loss else None,
        hub=0.5 * num_blades * (radii - Rhub) / Rhub if hub_loss else None,
    )


def _phi_state(phi, const, airfoil):
    """phi-dependent quantities shared by the residual and the loads."""
    alpha = const["theta"] - phi
    cl, cd = _airfoil(airfoil, alpha, const["Re"], const["Mach"])
    s = d.sin(phi)
    c = d.cos(phi)
    cn = cl * c - cd * s
    ct = cl * s + cd * c
    F = _loss_from_factors(_abs_real_sign(s), const["tip"], const["hub"])
    # sigma' / (4 F sin(phi)) appears in k, kp, the residual and W.
    q = const["solidity_q"] / (F * s)
    # cos(phi) * (1 + kp), regular at phi = pi/2.
    tang = c + q * ct
    return dict(alpha=alpha, cl=cl, cd=cd, s=s, cn=cn, ct=ct, F=F, q=q, tang=tang)


def residual_from_constants(phi, const, airfoil):
    """Ning's residual given :func:`station_constants` (``phi`` broadcasts against them)."""
    st = _phi_state(phi, const, airfoil)
    s, q, cn, F = st["s"], st["q"], st["cn"], st["F"]
    phir = np.real(d.value(phi))
    qcn = q * cn
    positive = phir > 0.0
    axial = d.where(positive, s - qcn, s + qcn)  # sin(phi)(1 - k), sin(phi)(1 + k)
    # k = q cn / sin(phi); Buhl's region is phi > 0 with k < -2/3.
    empirical = positive & (np.real(d.value(qcn)) < -_TWO_THIRDS * np.real(d.value(s)))
    if np.any(empirical):
        axial = d.where(empirical, _buhl_term(s, qcn, F, empirical), axial)
    return axial - const["v_over_Vy"] * st["tang"]


def bemt_residual(phi, radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0, *, num_blades,
                  airfoil, tip_loss=True, hub_loss=True):
    """Ning's residual ``R(phi)`` at each station (propeller convention, module docstring).

    All array arguments broadcast to one shape: ``phi`` [rad], ``radii`` [m], ``chord`` [m],
    ``theta`` [rad], ``Rhub``/``Rtip`` [m], ``v`` [m/s], ``omega`` [rad/s], ``rho`` [kg/m**3],
    ``mu`` [Pa*s], ``c0`` [m/s]. Returns the dimensionless residual of that shape (or a Dual).
    """
    const = station_constants(radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0,
                              num_blades=num_blades, tip_loss=tip_loss, hub_loss=hub_loss)
    return residual_from_constants(phi, const, airfoil)


def _buhl_term(s, qcn, F, mask):
    """``sin(phi) / (1 - a_t)`` with Buhl's empirical ``a_t`` (evaluated safely everywhere)."""
    ones = np.ones(np.shape(d.value(s)))
    # Where the branch is not selected, substitute values that keep the arithmetic finite.
    kt = d.where(mask, -qcn / s, ones)
    Fm = d.where(mask, F, ones) if isinstance(F, d.Dual) else F
    g1 = 2.0 * Fm * kt - (10.0 / 9.0 - Fm)
    g2 = _abs_real_sign(2.0 * Fm * kt - Fm * (4.0 / 3.0 - Fm))
    g3 = 2.0 * Fm * kt - (25.0 / 9.0 - 2.0 * Fm)
    sg2 = d.sqrt(g2)
    near_singular = np.abs(np.real(d.value(g3))) < 1e-6
    g3_safe = d.where(near_singular, ones, g3)
    a_t = d.where(near_singular, 1.0 - 0.5 / sg2, (g1 - sg2) / g3_safe)
    return s / (1.0 - a_t)


def loads_from_constants(phi, const, airfoil):
    """Loads given :func:`station_constants`; see :func:`blade_loads`."""
    st = _phi_state(phi, const, airfoil)
    # W = Vy / (cos(phi) (1 + kp)); dynamic pressure times chord:
    W_over = const["Vy"] / st["tang"]
    qc = 0.5 * const["rho_c"] * W_over * W_over
    return dict(alpha=st["alpha"], cl=st["cl"], cd=st["cd"], Np=st["cn"] * qc,
                Tp=st["ct"] * qc)


def blade_loads(phi, radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0, *, num_blades,
                airfoil, tip_loss=True, hub_loss=True):
    """Section angle of attack, coefficients and loads per unit span for a given ``phi``.

    Inputs as :func:`bemt_residual`. Returns a dict with ``alpha`` [rad], ``cl``, ``cd``,
    ``Np`` [N/m] (along the thrust axis, positive propulsive) and ``Tp`` [N/m] (in the rotor
    plane, positive opposing rotation), per blade; values are arrays or Duals.
    """
    const = station_constants(radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0,
                              num_blades=num_blades, tip_loss=tip_loss, hub_loss=hub_loss)
    return loads_from_constants(phi, const, airfoil)


# ---------------------------------------------------------------------------------------------
# Input checks
# ---------------------------------------------------------------------------------------------
def _inputs_ok(radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0):
    """Cheap all-good test (a few reductions); the detailed checks run only when it fails."""
    radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0 = (
        np.real(x) for x in (radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0))
    if not np.isfinite(np.concatenate([radii.ravel(), chord.ravel(), theta.ravel(), Rhub, Rtip,
                                       v, omega, rho, mu, c0])).all():
        return False
    per_node_min = np.minimum(np.minimum(np.minimum(Rhub, omega), np.minimum(rho, mu)),
                              np.minimum(c0, Rtip - Rhub))
    return bool(per_node_min.min() > 0.0 and v.min() >= 0.0 and chord.min() > 0.0
                and (radii - Rhub[:, None]).min() > 0.0 and (Rtip[:, None] - radii).min() > 0.0)


def check_station_inputs(radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0, where=""):
    """Reject non-finite or out-of-range BEMT inputs with :class:`InputRangeError`.

    Shapes: per-station arrays ``(num_nodes, num_radial)``; per-node arrays ``(num_nodes,)``.
    """
    if _inputs_ok(radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0):
        return
    station, node = ("node", "station"), ("node",)
    check_finite("theta", theta, where, station)
    check_bound("chord", chord, lower=0.0, units="m", where=where, axes=station)
    check_bound("Rhub", Rhub, lower=0.0, units="m", where=where, axes=node)
    check_finite("Rtip", Rtip, where, node)
    check_finite("radii", radii, where, station)
    check_bound("v", v, lower=0.0, lower_inclusive=True, units="m/s", where=where, axes=node)
    check_bound("omega", omega, lower=0.0, units="rad/s", where=where, axes=node)
    check_bound("rho", rho, lower=0.0, units="kg/m**3", where=where, axes=node)
    check_bound("mu", mu, lower=0.0, units="Pa*s", where=where, axes=node)
    check_bound("c0", c0, lower=0.0, units="m/s", where=where, axes=node)
    hub, tip = np.real(Rhub), np.real(Rtip)
    bad = hub >= tip
    if np.any(bad):
        i = int(np.argmax(bad))
        raise InputRangeError(f"{where}: 'Rhub' must be < 'Rtip'; got Rhub={hub[i]} m >= "
                              f"Rtip={tip[i]} m at node {i}")
    r = np.real(radii)
    bad = (r <= hub[:, None]) | (r >= tip[:, None])
    if np.any(bad):
        i, j = (int(x) for x in np.argwhere(bad)[0])
        raise InputRangeError(f"{where}: 'radii' must lie strictly inside (Rhub, Rtip) = "
                              f"({hub[i]}, {tip[i]}) m; got {r[i, j]} m at node {i}, "
                              f"station {j}")


# ---------------------------------------------------------------------------------------------
# Vectorized bracketing solver
# ---------------------------------------------------------------------------------------------
_EPS_PHI = 1e-6
#: Ning's search order for Vx >= 0, Vy > 0, each quadrant scanned outward from phi = 0.
QUADRANTS = (
    (_EPS_PHI, 0.5 * np.pi),
    (-_EPS_PHI, -0.5 * np.pi),
    (0.5 * np.pi, np.pi - _EPS_PHI),
    (-0.5 * np.pi, -np.pi + _EPS_PHI),
)


def first_bracket(f, start, stop, num_points):
    """First sign change of ``f`` along a grid from ``start`` to ``stop``, for many functions.

    Parameters
    ----------
    f : callable
        ``f(x)`` with ``x`` of shape (num_points, 1) returns values of shape (num_points, m)
        (m independent scalar functions evaluated on the grid in one call).
    start, stop : float
        Grid ends; the scan runs from ``start`` toward ``stop``.
    num_points : int
        Grid points including both ends.

    Returns
    -------
    found : bool ndarray (m,)
    xa, xb, fa, fb : ndarray (m,)
        Bracket ends and values (meaningful where ``found``).
    """
    grid = np.linspace(start, stop, num_points)
    fx = f(grid[:, None])
    change = (fx[:-1] * fx[1:] <= 0.0) & np.isfinite(fx[:-1]) & np.isfinite(fx[1:])
    found = change.any(axis=0)
    j = np.argmax(change, axis=0)
    cols = np.arange(fx.shape[1])
    return found, grid[j], grid[j + 1], fx[j, cols], fx[j + 1, cols]


def chandrupatla(f, xa, xb, fa, fb, xtol=1e-12, maxiter=100):
    """Vectorized Chandrupatla root finder on brackets ``[xa, xb]`` (``fa * fb <= 0``).

    A safeguarded inverse-quadratic-interpolation / bisection method (T. R. Chandrupatla,
    "A new hybrid quadratic/bisection algorithm for finding the zero of a nonlinear function
    without using derivatives", Advances in Engineering Software 28 (1997) 145-149). All
    brackets advance together, one call of ``f`` on all of them per iteration; finished ones
    are frozen. The bracket always contains a sign change, so the method cannot diverge.

    Parameters
    ----------
    f : callable
        ``f(x)``: values of the m functions at ``x`` (shape (m,)).
    xa, xb, fa, fb : ndarray (m,)
    xtol : float
        Absolute tolerance on the root (plus 4 eps |x|).
    maxiter : int

    Returns
    -------
    x : ndarray (m,)
        Best root estimates.
    converged : bool ndarray (m,)
        False where the bracket did not shrink to ``xtol`` within ``maxiter`` or where ``f``
        returned a non-finite value inside it (the estimate is then not a root).
    """
    eps = np.finfo(float).eps
    # a: newest point, b: other end of the bracket, c: previous point.
    a, b = np.array(xa, dtype=float), np.array(xb, dtype=float)
    fa_, fb_ = np.array(fa, dtype=float), np.array(fb, dtype=float)
    c, fc = a.copy(), fa_.copy()
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        x = np.where(np.abs(fa_) < np.abs(fb_), a, b)
        done = (fa_ == 0.0) | (fb_ == 0.0)
        # A non-finite f inside the bracket stops that bracket without a root.
        failed = np.zeros(done.shape, dtype=bool)
        x = np.where(fa_ == 0.0, a, np.where(fb_ == 0.0, b, x))
        # First step: false position (cheap and usually much better than bisection).
        t = np.clip(fa_ / (fa_ - fb_), 0.1, 0.9)
        t = np.where(np.isfinite(t), t, 0.5)
        for _ in range(maxiter):
            any_done = done.any()
            if any_done and done.all():
                break
            xt = a + t * (b - a)
            if any_done:
                xt = np.where(done, x, xt)
            ft = f(xt)
            same = np.sign(ft) == np.sign(fa_)
            c_new = np.where(same, a, b)
            fc_new = np.where(same, fa_, fb_)
            b_new = np.where(same, b, a)
            fb_new = np.where(same, fb_, fa_)
            use_a = np.abs(ft) < np.abs(fb_new)
            xm = np.where(use_a, xt, b_new)
            fm = np.where(use_a, ft, fb_new)
            tl = (4.0 * eps * np.abs(xm) + xtol) / np.abs(b_new - c_new)
            xi = (xt - b_new) / (c_new - b_new)
            ph = (ft - fb_new) / (fc_new - fb_new)
            iqi = (ph * ph < xi) & ((1.0 - ph) ** 2 < 1.0 - xi)
            tn = (ft / (fb_new - ft) * fc_new / (fb_new - fc_new)
                  + (c_new - xt) / (b_new - xt) * ft / (fc_new - ft)
                  * fb_new / (fc_new - fb_new))
            tn = np.where(iqi & np.isfinite(tn), tn, 0.5)
            t = np.minimum(np.maximum(tn, tl), 1.0 - tl)
            # Besides Chandrupatla's bracket test, stop when the newest two iterates are close
            # and their secant slope puts the best point within xtol of the root
            # (|f| / |f'| < xtol): this saves the iterations that only shrink the far side of
            # the bracket.
            step = np.abs(xt - c_new)
            small = (step < 1e-3) & (np.abs(fm) * step < xtol * np.abs(ft - fc_new))
            nonfinite = ~np.isfinite(ft)
            finished = (tl > 0.5) | (fm == 0.0) | small | nonfinite
            if any_done:
                keep = ~done
                failed = failed | (keep & nonfinite)
                a, b, c = np.where(keep, xt, a), np.where(keep, b_new, b), np.where(keep, c_new, c)
                fa_, fb_ = np.where(keep, ft, fa_), np.where(keep, fb_new, fb_)
                fc, x = np.where(keep, fc_new, fc), np.where(keep, xm, x)
                done = done | finished
            else:
                a, b, c, fa_, fb_, fc, x = xt, b_new, c_new, ft, fb_new, fc_new, xm
                done = finished
                failed = nonfinite
    converged = done & ~failed & np.isfinite(x)
    return x, converged


def _subset(const, idx):
    return {k: (None if val is None else val[idx]) for k, val in const.items()}


def _quiet_residual(const, airfoil):
    """The residual as a function of phi alone, without warnings for trial points."""
    def resid(x):
        with np.errstate(all="ignore"):
            return residual_from_constants(x, const, airfoil)
    return resid


def _raise_with_station_index(err, airfoil, const, shape, where):
    """Re-raise an airfoil range error so that its index is (node, station).

    During bracketing the airfoil sees (grid point, station) arrays, so its index would be
    meaningless to the user. Re and Mach do not depend on phi: re-evaluating at the stations'
    own shape (alpha = theta) reproduces a Re/Mach error with the right index.
    """
    try:
        airfoil.evaluate(const["theta"].reshape(shape), const["Re"].reshape(shape),
                         const["Mach"].reshape(shape))
    except InputRangeError as station_err:
        raise InputRangeError(f"{where}: {station_err} (index = (node, station))") from err
    raise err


def solve_inflow(radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0, *, num_blades, airfoil,
                 tip_loss=True, hub_loss=True, num_bracket_points=20, xtol=1e-12, maxiter=100,
                 where="BEMT"):
    """Solve Ning's residual for ``phi`` at every station at once.

    Per-station arrays have shape (num_nodes, num_radial), per-node arrays (num_nodes,).
    Each quadrant (Ning's order, :data:`QUADRANTS`) is scanned on a grid of
    ``num_bracket_points`` for the first sign change, for all unresolved stations in one
    vectorized evaluation; the brackets are refined together by :func:`chandrupatla`.
    Complex inputs (complex step) are solved on the real part, then corrected by one Newton
    step on the complex residual, which gives the exact first-order imaginary part.

    Returns
    -------
    phi : ndarray (num_nodes, num_radial)
        Inflow angle, rad.

    Raises
    ------
    BEMTConvergenceError
        If some station has no bracket in any quadrant (message names node, station, inputs).
    """
    shape = np.shape(radii)
    args = dict(radii=radii, chord=chord, theta=theta)
    for k, val in (("Rhub", Rhub), ("Rtip", Rtip), ("v", v), ("omega", omega), ("rho", rho),
                   ("mu", mu), ("c0", c0)):
        args[k] = np.broadcast_to(np.asarray(val)[:, None], shape)
    is_complex = any(np.iscomplexobj(val) for val in args.values())
    real = {k: np.real(val).ravel() for k, val in args.items()}
    loss = dict(num_blades=num_blades, tip_loss=tip_loss, hub_loss=hub_loss)
    const = station_constants(**real, **loss)
    m = real["radii"].size

    phi = np.empty(m)
    unresolved = np.arange(m)
    try:
        for start, stop in QUADRANTS:
            sub = const if unresolved.size == m else _subset(const, unresolved)
            found, xa, xb, fa, fb = first_bracket(_quiet_residual(sub, airfoil), start, stop,
                                                  num_bracket_points)
            if not np.any(found):
                continue
            if not found.all():
                sub = _subset(sub, found)
                xa, xb, fa, fb = xa[found], xb[found], fa[found], fb[found]
            root, ok = chandrupatla(_quiet_residual(sub, airfoil), xa, xb, fa, fb, xtol=xtol,
                                    maxiter=maxiter)
            sel = unresolved[found]
            phi[sel[ok]] = root[ok]
            unresolved = np.setdiff1d(unresolved, sel[ok], assume_unique=True)
            if unresolved.size == 0:
                break
    except InputRangeError as err:
        _raise_with_station_index(err, airfoil, const, shape, where)
    if unresolved.size:
        i, j = np.unravel_index(unresolved[0], shape)
        vals = ", ".join(f"{k}={real[k][unresolved[0]]:.6g}" for k in real)
        raise BEMTConvergenceError(
            f"{where}: no bracket of the BEMT residual at node {i}, station {j} "
            f"({unresolved.size} station(s) unresolved); inputs there: {vals}")
    phi = phi.reshape(shape)

    if is_complex:
        # One Newton step on the complex residual: Im(phi) = -Im(R) / (dR/dphi).
        const_r = station_constants(**{k: val.reshape(shape) for k, val in real.items()}, **loss)
        dR = residual_from_constants(d.Dual(phi, np.ones((1,) + shape)), const_r, airfoil).g[0]
        const_c = station_constants(**args, **loss)
        phi = phi - residual_from_constants(phi.astype(complex), const_c, airfoil) / dR
    return phi


# ---------------------------------------------------------------------------------------------
# Integration
# ---------------------------------------------------------------------------------------------
def integrate_loads(Np, Tp, radii, dradii, Rhub, Rtip, num_blades, method="rectangle"):
    """Rotor thrust and torque from per-blade loads per unit span.

    ``method="rectangle"``: ``T = B sum(Np dr)``, ``Q = B sum(Tp r dr)`` (the same element
    forces ``Np dr`` the acoustic elements carry). ``method="trapezoid"``: trapezoidal rule over
    ``[Rhub, radii..., Rtip]`` with zero load at hub and tip (as CCBlade does).

    Shapes: ``Np``, ``Tp``, ``radii``, ``dradii`` (num_nodes, num_radial) [N/m, N/m, m, m];
    ``Rhub``, ``Rtip`` (num_nodes,) [m]. Returns ``thrust`` [N], ``torque`` [N*m] (num_nodes,).
    """
    if method == "rectangle":
        thrust = num_blades * np.sum(Np * dradii, axis=-1)
        torque = num_blades * np.sum(Tp * radii * dradii, axis=-1)
        return thrust, torque
    if method == "trapezoid":
        x = _padded(radii, Rhub, Rtip)
        zeros = np.zeros_like(Np[..., :1])
        yT = np.concatenate([zeros, Np, zeros], axis=-1)
        yQ = np.concatenate([zeros, Tp * radii, zeros], axis=-1)
        dx = np.diff(x, axis=-1)
        thrust = num_blades * np.sum(0.5 * dx * (yT[..., 1:] + yT[..., :-1]), axis=-1)
        torque = num_blades * np.sum(0.5 * dx * (yQ[..., 1:] + yQ[..., :-1]), axis=-1)
        return thrust, torque
    raise ValueError(f"integration method must be 'rectangle' or 'trapezoid'; got {method!r}")


def _padded(radii, Rhub, Rtip):
    return np.concatenate([np.asarray(Rhub)[..., None], radii, np.asarray(Rtip)[..., None]],
                          axis=-1)
