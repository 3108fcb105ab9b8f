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
    abs_s = _abs_real_sign(d.sin(phi))
    F = 1.0
    if tip_loss:
        ftip = 0.5 * num_blades * (Rtip - r) / (r * abs_s)
        F = (2.0 / np.pi) * d.arccos(d.exp(-ftip))
    if hub_loss:
        fhub = 0.5 * num_blades * (r - Rhub) / (Rhub * abs_s)
        F = F * ((2.0 / np.pi) * d.arccos(d.exp(-fhub)))
    return F


# ---------------------------------------------------------------------------------------------
# Section state
# ---------------------------------------------------------------------------------------------
def _airfoil(airfoil, alpha, Re, Mach):
    """Section cl, cd from the airfoil protocol, as duals when the inputs are duals."""
    av, rv, mv = d.value(alpha), d.value(Re), d.value(Mach)
    coef = airfoil.evaluate(av, rv, mv)
    if not isinstance(alpha, d.Dual):
        return coef.cl, coef.cd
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


def _section(phi, radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0, *, num_blades,
             airfoil, tip_loss, hub_loss):
    """Intermediate quantities shared by the residual and the loads."""
    Vy = omega * radii
    W0 = d.sqrt(v * v + Vy * Vy)
    Re = rho * W0 * chord / mu
    Mach = W0 / c0
    alpha = theta - phi
    cl, cd = _airfoil(airfoil, alpha, Re, Mach)
    s = d.sin(phi)
    c = d.cos(phi)
    cn = cl * c - cd * s
    ct = cl * s + cd * c
    F = prandtl_loss(phi, radii, Rhub, Rtip, num_blades, tip_loss, hub_loss)
    # sigma' / (4 F sin(phi)) appears in k, kp, the residual and W.
    q = (num_blades / (8.0 * np.pi)) * chord / (radii * F * s)
    # cos(phi) * (1 + kp), regular at phi = pi/2.
    tang = c + q * ct
    return dict(Vy=Vy, alpha=alpha, cl=cl, cd=cd, s=s, cn=cn, ct=ct, F=F, q=q, tang=tang)


def bemt_residual(phi, radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0, *, num_blades,
                  airfoil, tip_loss=True, hub_loss=True):
    """Ning's residual ``R(phi)`` at each station (propeller convention, module docstring).

    All array arguments broadcast to one shape: ``phi`` [rad], ``radii`` [m], ``chord`` [m],
    ``theta`` [rad], ``Rhub``/``Rtip`` [m], ``v`` [m/s], ``omega`` [rad/s], ``rho`` [kg/m**3],
    ``mu`` [Pa*s], ``c0`` [m/s]. Returns the dimensionless residual of that shape (or a Dual).
    """
    st = _section(phi, radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0,
                  num_blades=num_blades, airfoil=airfoil, tip_loss=tip_loss, hub_loss=hub_loss)
    s, q, cn, F = st["s"], st["q"], st["cn"], st["F"]
    phir = np.real(d.value(phi))
    # k = q * cn / sin(phi)
    qcn = q * cn
    k_real = np.real(d.value(qcn) / d.value(s))
    positive = phir > 0.0
    empirical = positive & (k_real < -_TWO_THIRDS)

    momentum_term = s - qcn          # sin(phi) (1 - k)
    brake_term = s + qcn             # sin(phi) (1 + k)
    axial = d.where(positive, momentum_term, brake_term)
    if np.any(empirical):
        axial = d.where(empirical, _buhl_term(s, qcn, F, empirical), axial)
    return axial - (v / st["Vy"]) * st["tang"]


def _buhl_term(s, qcn, F, mask):
    """``sin(phi) / (1 - a_t)`` with Buhl's empirical ``a_t`` (evaluated safely everywhere)."""
    sv = d.value(s)
    # Where the branch is not selected, substitute values that keep the arithmetic finite.
    kt = -qcn / s
    kt = d.where(mask, kt, np.ones_like(np.real(sv)))
    Fm = d.where(mask, F, np.ones_like(np.real(sv))) if isinstance(F, d.Dual) else F
    g1 = 2.0 * Fm * kt - (10.0 / 9.0 - Fm)
    g2 = 2.0 * Fm * kt - Fm * (4.0 / 3.0 - Fm)
    g3 = 2.0 * Fm * kt - (25.0 / 9.0 - 2.0 * Fm)
    g2 = _abs_real_sign(g2)
    sg2 = d.sqrt(g2)
    near_singular = np.abs(np.real(d.value(g3))) < 1e-6
    g3_safe = d.where(near_singular, np.ones_like(np.real(sv)), g3)
    a_t = d.where(near_singular, 1.0 - 0.5 / sg2, (g1 - sg2) / g3_safe)
    return s / (1.0 - a_t)


def blade_loads(phi, radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0, *, num_blades,
                airfoil, tip_loss=True, hub_loss=True):
    """Section angle of attack, coefficients and loads per unit span for a given ``phi``.

    Inputs as :func:`bemt_residual`. Returns a dict with ``alpha`` [rad], ``cl``, ``cd``,
    ``Np`` [N/m] (along the thrust axis, positive propulsive) and ``Tp`` [N/m] (in the rotor
    plane, positive opposing rotation), per blade; values are arrays or Duals.
    """
    st = _section(phi, radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0,
                  num_blades=num_blades, airfoil=airfoil, tip_loss=tip_loss, hub_loss=hub_loss)
    # W = Vy / (cos(phi) (1 + kp)); dynamic pressure times chord:
    W_over = st["Vy"] / st["tang"]
    qc = 0.5 * rho * chord * W_over * W_over
    return dict(alpha=st["alpha"], cl=st["cl"], cd=st["cd"], Np=st["cn"] * qc,
                Tp=st["ct"] * qc)


# ---------------------------------------------------------------------------------------------
# Input checks
# ---------------------------------------------------------------------------------------------
def check_station_inputs(radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0, where=""):
    """Reject non-finite or out-of-range BEMT inputs with :class:`InputRangeError`.

    Shapes: per-station arrays ``(num_nodes, num_radial)``; per-node arrays ``(num_nodes,)``.
    """
    check_finite("theta", theta, where)
    check_bound("chord", chord, lower=0.0, units="m", where=where)
    check_bound("Rhub", Rhub, lower=0.0, units="m", where=where)
    check_finite("Rtip", Rtip, where)
    check_finite("radii", radii, where)
    check_bound("v", v, lower=0.0, lower_inclusive=True, units="m/s", where=where)
    check_bound("omega", omega, lower=0.0, units="rad/s", where=where)
    check_bound("rho", rho, lower=0.0, units="kg/m**3", where=where)
    check_bound("mu", mu, lower=0.0, units="Pa*s", where=where)
    check_bound("c0", c0, lower=0.0, units="m/s", where=where)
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
        ``f(x)`` with ``x`` of shape (num_points, m) returns values of that shape (m
        independent scalar functions evaluated on the grid in one call).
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
    change = fx[:-1] * fx[1:] <= 0.0
    change &= np.isfinite(fx[:-1]) & np.isfinite(fx[1:])
    found = change.any(axis=0)
    j = np.argmax(change, axis=0)
    cols = np.arange(fx.shape[1])
    return found, grid[j], grid[j + 1], fx[j, cols], fx[j + 1, cols]


def chandrupatla(f, xa, xb, fa, fb, xtol=1e-13, maxiter=100):
    """Vectorized Chandrupatla root finder on brackets ``[xa, xb]`` (``fa * fb <= 0``).

    A safeguarded inverse-quadratic-interpolation / bisection method (T. R. Chandrupatla,
    "A new hybrid quadratic/bisection algorithm for finding the zero of a nonlinear function
    without using derivatives", Advances in Engineering Software 28 (1997) 145-149). All
    brackets advance together; each iteration costs one call of ``f`` on the unconverged ones.

    Parameters
    ----------
    f : callable
        ``f(x, idx)``: values at ``x`` (shape (len(idx),)) of functions ``idx``.
    xa, xb, fa, fb : ndarray (m,)
    xtol : float
        Absolute tolerance on the root (plus 4 eps |x|).

    Returns
    -------
    x : ndarray (m,)
        Roots.
    converged : bool ndarray (m,)
    """
    a, b = xb.astype(float), xa.astype(float)
    fa_, fb_ = fb.astype(float), fa.astype(float)
    c, fc = b.copy(), fb_.copy()
    m = a.size
    x = np.where(np.abs(fa_) < np.abs(fb_), a, b)
    converged = (fa_ == 0.0) | (fb_ == 0.0)
    x = np.where(fa_ == 0.0, a, np.where(fb_ == 0.0, b, x))
    t = np.full(m, 0.5)
    active = np.flatnonzero(~converged)
    eps = np.finfo(float).eps
    for _ in range(maxiter):
        if active.size == 0:
            break
        aa, bb, cc = a[active], b[active], c[active]
        faa, fbb, fcc = fa_[active], fb_[active], fc[active]
        xt = aa + t[active] * (bb - aa)
        ft = f(xt, active)
        same = np.sign(ft) == np.sign(faa)
        # New (a, b, c): keep the bracket [a, b] with a the newest point.
        cc = np.where(same, aa, bb)
        fcc = np.where(same, faa, fbb)
        bb = np.where(same, bb, aa)
        fbb = np.where(same, fbb, faa)
        aa, faa = xt, ft
        use_a = np.abs(faa) < np.abs(fbb)
        xm = np.where(use_a, aa, bb)
        fm = np.where(use_a, faa, fbb)
        tol = 4.0 * eps * np.abs(xm) + xtol
        width = np.abs(bb - cc)
        with np.errstate(divide="ignore", invalid="ignore"):
            tl = tol / width
        done = (tl > 0.5) | (fm == 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = (aa - bb) / (cc - bb)
            ph = (faa - fbb) / (fcc - fbb)
            iqi = (ph * ph < xi) & ((1.0 - ph) ** 2 < 1.0 - xi)
            tn = (faa / (fbb - faa) * fcc / (fbb - fcc)
                  + (cc - aa) / (bb - aa) * faa / (fcc - faa) * fbb / (fcc - fbb))
        tn = np.where(iqi & np.isfinite(tn), tn, 0.5)
        tn = np.clip(tn, tl, 1.0 - tl)
        a[active], b[active], c[active] = aa, bb, cc
        fa_[active], fb_[active], fc[active] = faa, fbb, fcc
        t[active] = tn
        x[active] = xm
        converged[active] = done
        active = active[~done]
    return x, converged


def solve_inflow(radii, chord, theta, Rhub, Rtip, v, omega, rho, mu, c0, *, num_blades, airfoil,
                 tip_loss=True, hub_loss=True, num_bracket_points=20, xtol=1e-13, maxiter=100,
                 where="BEMT"):
    """Solve Ning's residual for ``phi`` at every station at once.

    Per-station arrays have shape (num_nodes, num_radial), per-node arrays (num_nodes,).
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
    per_node = {"Rhub": Rhub, "Rtip": Rtip, "v": v, "omega": omega, "rho": rho, "mu": mu,
                "c0": c0}
    full = {"radii": radii, "chord": chord, "theta": theta}
    full.update({k: np.broadcast_to(np.asarray(val)[:, None], shape)
                 for k, val in per_node.items()})
    flat = {k: np.real(np.asarray(val)).ravel() for k, val in full.items()}
    m = flat["radii"].size
    opts = dict(num_blades=num_blades, airfoil=airfoil, tip_loss=tip_loss, hub_loss=hub_loss)

    def resid(phi, idx):
        sub = {k: val[idx] for k, val in flat.items()}
        return bemt_residual(phi, **sub, **opts)

    phi = np.full(m, np.nan)
    unresolved = np.arange(m)
    for start, stop in QUADRANTS:
        if unresolved.size == 0:
            break
        idx = unresolved
        with np.errstate(all="ignore"):
            found, xa, xb, fa, fb = first_bracket(lambda x: resid(x, idx), start, stop,
                                                  num_bracket_points)
        if not np.any(found):
            continue
        sel = idx[found]

        def f_sub(x, active, sel=sel):
            with np.errstate(all="ignore"):
                return resid(x, sel[active])

        root, ok = chandrupatla(f_sub, xa[found], xb[found], fa[found], fb[found], xtol=xtol,
                                maxiter=maxiter)
        good = ok & np.isfinite(root)
        phi[sel[good]] = root[good]
        unresolved = np.setdiff1d(unresolved, sel[good], assume_unique=True)
    if unresolved.size:
        i, j = np.unravel_index(unresolved[0], shape)
        vals = ", ".join(f"{k}={flat[k][unresolved[0]]:.6g}" for k in flat)
        raise BEMTConvergenceError(
            f"{where}: no bracket of the BEMT residual at node {i}, station {j} "
            f"({unresolved.size} station(s) unresolved); inputs there: {vals}")
    phi = phi.reshape(shape)

    if any(np.iscomplexobj(val) for val in list(full.values())):
        # One Newton step on the complex residual: Im(phi) = -Im(R) / (dR/dphi).
        real_inputs = {k: np.real(np.asarray(val)) for k, val in full.items()}
        dual_phi = d.Dual(phi, np.ones((1,) + shape))
        dR = bemt_residual(dual_phi, **real_inputs, **opts).g[0]
        Rc = bemt_residual(phi.astype(complex), **full, **opts)
        phi = phi - Rc / dR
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
