"""Compact F1A with azimuth-varying blade loads and an in-plane hub velocity (issue 19, item 3).

Frame (as :mod:`propnoise.acoustics.f1a_kernels`): x is the rotation axis, blades rotate
right-handed about +x, blade k has azimuth ``psi = omega tau + 2 pi k / B`` from +y toward +z.
The hub translates through the air at the constant ``hub_velocity_rotor`` ``H = (V_x, V_y,
V_z)`` [m/s] in these axes (the rotor axis stays x; axial flight is ``(v, 0, 0)``), so an element
of radius R is at ``y(tau) = H tau + R e_r(psi)`` with velocity ``u = H + R omega e_psi``,
acceleration ``a = -R omega**2 e_r`` and jerk ``-R omega**3 e_psi`` (``e_r = (0, cos psi,
sin psi)``, ``e_psi = (0, -sin psi, cos psi)``).

Loads: the element force on the fluid is ``F(psi) = f_x(psi) e_x + f_t(psi) e_psi(psi)``, each
component the trigonometric interpolant of its values at the ``N = num_azimuths`` disc azimuths
``psi_j = 2 pi j / N`` (:func:`azimuth_basis`), so that

    dF/dtau = omega (f_x'(psi) e_x - f_t(psi) e_r + f_t'(psi) e_psi)

exactly (' = d/dpsi). The compact F1A loading term then reads (Farassat TM-2007-214853)

    4 pi c0 p_L = [dF/dtau . rhat / (r s**2) + F . rhat (d/dtau (1/(r s))) / s
                   + (q F . rhat - F . u) / (r**2 s**2) + c0 F . rhat / (r**2 s)]_ret

with ``s = 1 - M_r``, ``q = u . rhat``; the thickness term is that of the steady kernel with
the general kinematics (the extra ``a . u`` term of ``d**2 M_r / dtau**2``). The kernels are
written once as functions of a few dot products (:func:`source_dots`) of the Cartesian source
vectors (:func:`source_vectors`). Their exact derivatives (the components' partials) are a
hand-written reverse sweep over those dot products (:func:`monopole_dots_partials`,
:func:`dipole_dots_partials`; checked against forward dual numbers, :func:`dot_gradients`),
chained by hand to the primitive inputs (:func:`source_partials`).
``docs/theory/unsteady_loading.md`` derives the formulas.

With ``H = (v, 0, 0)`` and loads independent of azimuth every formula reduces to the steady
kernels of :mod:`~propnoise.acoustics.f1a_kernels` (the same numbers to rounding).
"""

import numpy as np

from propnoise import _dual as du
from propnoise.errors import InputRangeError, check_bound

from .f1a_kernels import (
    _PLAIN_NEWTON_ITERATIONS,
    MACH_LIMIT,
    SourceSet,
    _prefix,
    blade_phases,
    raise_if_within_tip,
    tip_radius,
    warn_if_undersampled,
)

# ---------------------------------------------------------------------------------------------
# Trigonometric interpolation over the disc azimuth
# ---------------------------------------------------------------------------------------------


def azimuth_stations(num_azimuths):
    """The disc azimuths ``psi_j = 2 pi j / N`` [rad] of the load stations, shape (N,)."""
    return 2.0 * np.pi * np.arange(num_azimuths) / num_azimuths


def _harmonic_table(num_azimuths):
    """(order k, kind) of each basis function: kind 0 = cos(k psi), 1 = sin(k psi)."""
    n = num_azimuths
    orders, kinds = [0], [0]
    for k in range(1, (n - 1) // 2 + 1):
        orders += [k, k]
        kinds += [0, 1]
    if n % 2 == 0 and n > 1:
        orders.append(n // 2)
        kinds.append(0)
    return np.array(orders), np.array(kinds)


def azimuth_basis(psi, num_azimuths, derivatives=1):
    """Real Fourier basis of the N-point trigonometric interpolant and its psi-derivatives.

    Basis functions (N of them): 1, cos psi, sin psi, ..., cos K psi, sin K psi with
    K = (N - 1) // 2, plus cos(N/2 psi) for even N (the Nyquist term, taken as a cosine so the
    interpolant is real and its derivative vanishes at the stations for that term).

    Returns a list ``[phi, phi', ...]`` (``derivatives`` + 1 arrays of shape
    ``psi.shape + (N,)``).
    """
    n = int(num_azimuths)
    psi = np.asarray(psi)
    K, nyquist = (n - 1) // 2, n % 2 == 0 and n > 1
    kmax = K + nyquist
    k = np.arange(1, kmax + 1, dtype=float)
    dtype = np.result_type(psi, float)
    c = np.empty(psi.shape + (kmax,), dtype=dtype)
    s = np.empty(psi.shape + (kmax,), dtype=dtype)
    if kmax:
        # cos k psi, sin k psi by the Chebyshev recurrence (one cos and sin per source; an
        # analytic recurrence, so complex-step safe; error O(k eps))
        c[..., 0], s[..., 0] = np.cos(psi), np.sin(psi)
        two_c = 2.0 * c[..., 0]
        if kmax > 1:
            c[..., 1] = two_c * c[..., 0] - 1.0
            s[..., 1] = two_c * s[..., 0]
        for m in range(2, kmax):
            c[..., m] = two_c * c[..., m - 1] - c[..., m - 2]
            s[..., m] = two_c * s[..., m - 1] - s[..., m - 2]
    shape = psi.shape + (n,)
    out = []
    for d in range(derivatives + 1):
        # d**d/dpsi**d of cos(k psi), sin(k psi) = k**d times (cos, sin)(k psi + d pi/2)
        m = d % 4
        cos_d, sin_d = ((c, s), (-s, c), (-c, -s), (s, -c))[m]
        fac = k**d
        phi = np.zeros(shape, dtype=dtype)
        if d == 0:
            phi[..., 0] = 1.0
        if K:
            phi[..., 1:2 * K + 1:2] = fac[:K] * cos_d[..., :K]
            phi[..., 2:2 * K + 1:2] = fac[:K] * sin_d[..., :K]
        if nyquist:
            phi[..., n - 1] = fac[K] * cos_d[..., K]
        out.append(phi)
    return out


def azimuth_coefficient_matrix(num_azimuths):
    """Matrix A (N, N): Fourier coefficients ``c = A @ f`` of station values ``f`` (axis 0).

    The inverse of ``azimuth_basis(psi_j)[0]`` in closed form (discrete orthogonality): 1/N for
    the mean and the Nyquist cosine, 2/N cos(k psi_j) and 2/N sin(k psi_j) otherwise.
    """
    n = num_azimuths
    orders, kinds = _harmonic_table(n)
    psi = azimuth_stations(n)
    arg = orders[:, None] * psi[None, :]
    rows = np.where(kinds[:, None] == 0, np.cos(arg), np.sin(arg))
    weight = np.where((orders == 0) | (2 * orders == n), 1.0 / n, 2.0 / n)
    return weight[:, None] * rows


def trig_interpolate(values, psi, axis=0):
    """The periodic trigonometric interpolant of equally spaced azimuth stations.

    ``values`` has the N stations ``psi_j = 2 pi j / N`` along ``axis``; returns the
    interpolant and its psi-derivative at ``psi`` (any shape): arrays of shape
    ``psi.shape + (values without axis).shape``.
    """
    values = np.moveaxis(np.asarray(values), axis, 0)
    n = values.shape[0]
    coef = np.tensordot(azimuth_coefficient_matrix(n), values, axes=(1, 0))
    phi, dphi = azimuth_basis(psi, n, 1)
    return np.tensordot(phi, coef, axes=(-1, 0)), np.tensordot(dphi, coef, axes=(-1, 0))


# ---------------------------------------------------------------------------------------------
# Input rules with a hub velocity vector
# ---------------------------------------------------------------------------------------------


def hub_tip_mach(radii, omega, hub_velocity, c0, dradii=None):
    """Largest Mach number over the revolution of each node's blade tip, shape (num_nodes,).

    ``|H + omega R e_psi|`` peaks on the advancing side at
    ``sqrt(V_x**2 + (|V_yz| + omega R)**2)``, ``R`` the :func:`~.f1a_kernels.tip_radius`.
    Real parts only. Reduces to the helical tip Mach number for ``H = (v, 0, 0)``.
    """
    R = tip_radius(radii, dradii)
    H = np.real(np.asarray(hub_velocity))
    W = np.real(np.asarray(omega))
    inplane = np.hypot(H[:, 1], H[:, 2])
    return np.sqrt(H[:, 0] ** 2 + (inplane + W * R) ** 2) / np.real(np.asarray(c0))


def equivalent_axial_speed(radii, omega, hub_velocity, dradii=None):
    """The axial speed whose helical tip Mach number equals :func:`hub_tip_mach` [m/s].

    ``sqrt(V_x**2 + |V_yz|**2 + 2 |V_yz| omega R_tip)`` (the record-sampling check of the steady
    kernels applies unchanged with it). Real parts only.
    """
    R = tip_radius(radii, dradii)
    H = np.real(np.asarray(hub_velocity))
    inplane = np.hypot(H[:, 1], H[:, 2])
    return np.sqrt(H[:, 0] ** 2 + inplane**2 + 2.0 * inplane * np.real(omega) * R)


def check_hub_inputs(radii, dradii, omega, hub_velocity, c0, observer_position, where=""):
    """:func:`~.f1a_kernels.check_rotor_inputs` with ``hub_velocity_rotor`` in place of ``v``.

    ``hub_velocity_rotor`` (num_nodes, 3) [m/s] finite with ``V_x >= 0`` (the rule of ``v``);
    the tip's largest Mach number over the revolution (:func:`hub_tip_mach`, advancing side) at
    ``max(radii + dradii/2)`` < 1. Raises :class:`InputRangeError` naming the input and index.
    """
    station = ("node", "station")
    check_bound("radii", radii, lower=0.0, units="m", where=where, axes=station)
    check_bound("dradii", dradii, lower=0.0, units="m", where=where, axes=station)
    check_bound("omega", omega, lower=0.0, units="rad/s", where=where, axes=("node",))
    check_bound("c0", c0, lower=0.0, units="m/s", where=where, axes=("node",))
    check_bound("hub_velocity_rotor", hub_velocity, units="m/s", where=where,
                axes=("node", "component"))
    check_bound("hub_velocity_rotor[:, 0] (V_x)", np.asarray(hub_velocity)[:, 0], lower=0.0,
                lower_inclusive=True, units="m/s", where=where, axes=("node",))
    check_bound("observer_position", observer_position, units="m", where=where,
                axes=("node", "observer", "component"))
    mach = hub_tip_mach(radii, omega, hub_velocity, c0, dradii)
    bad = ~(mach < MACH_LIMIT)
    if np.any(bad):
        n = int(np.argmax(np.where(bad, mach, -np.inf)))
        H = np.real(np.asarray(hub_velocity))[n]
        raise InputRangeError(
            f"{_prefix(where)}the advancing blade tip's Mach number "
            f"sqrt(V_x**2 + (|V_yz| + omega R)**2)/c0 must be < {MACH_LIMIT:g} (the compact "
            f"F1A's limit); got M = {mach[n]:.6g} at node {n} (R = "
            f"{tip_radius(radii, dradii)[n]:.6g} m, omega = {np.real(omega)[n]:.6g} rad/s, "
            f"hub_velocity_rotor = ({H[0]:.6g}, {H[1]:.6g}, {H[2]:.6g}) m/s)")


def check_hub_observer_clearance(t, radii, dradii, hub_velocity, observer_position,
                                 observer_motion, tau=None, where=""):
    """:func:`~.f1a_kernels.check_observer_clearance` for a hub moving along ``H``.

    A stationary observer is checked along the hub's straight path ``H s`` from the earliest
    emission time (or first observer time) to the last observer time (closest approach in
    closed form); an observer flying with the hub at ``|observer_position|``.
    """
    tip = tip_radius(radii, dradii)[:, None]
    X = np.real(np.asarray(observer_position))
    t = np.real(np.asarray(t))
    if observer_motion == "with_hub":
        closest = np.zeros(X.shape[:2])
        dist = np.linalg.norm(X, axis=2)
    else:
        start = np.min(t, axis=2)
        if tau is not None:
            start = np.minimum(start, np.min(np.real(np.asarray(tau)), axis=(2, 3, 4)))
        stop = np.max(t, axis=2)
        H = np.real(np.asarray(hub_velocity))[:, None, :]
        h2 = np.sum(H * H, axis=-1)
        with np.errstate(divide="ignore", invalid="ignore"):
            s_free = np.where(h2 > 0, np.sum(X * H, axis=-1) / np.where(h2 > 0, h2, 1.0), 0.0)
        closest = np.clip(s_free, start, stop)
        dist = np.linalg.norm(X - H * closest[..., None], axis=-1)
    raise_if_within_tip(dist, closest, tip, observer_motion, where)


# ---------------------------------------------------------------------------------------------
# Sources laid out per pressure point, with a hub velocity vector
# ---------------------------------------------------------------------------------------------


class HubSourceSet(SourceSet):
    """:class:`~.f1a_kernels.SourceSet` with ``H = [Hx, Hy, Hz]`` (P, 1, 1) per pressure point.

    ``V`` holds V_x (unused by the general kernels).
    """

    def __init__(self, t, radii, omega, hub_velocity, c0, observer_position, num_blades,
                 _arrays=None):
        if _arrays is not None:
            self.__dict__.update(_arrays)
            return
        hub_velocity = np.asarray(hub_velocity)
        super().__init__(t, radii, omega, hub_velocity[:, 0], c0, observer_position,
                         num_blades)
        self.H = [hub_velocity[:, k][self.node][:, None, None] for k in range(3)]

    def take(self, sl):
        d = {k: getattr(self, k)[sl] for k in ("T", "R", "W", "V", "C", "node")}
        d["X"] = [x[sl] for x in self.X]
        d["H"] = [h[sl] for h in self.H]
        d["phase"] = self.phase
        return HubSourceSet(None, None, None, None, None, None, None, _arrays=d)


def _relative_observer(X, H, t, tau, observer_motion):
    """Observer minus hub position at emission time: ``X + H (t - tau)`` or ``X - H tau``."""
    if observer_motion == "with_hub":
        return [X[k] + H[k] * (t - tau) for k in range(3)]
    return [X[k] - H[k] * tau for k in range(3)]


def source_vectors(tau, t, R, W, H, X, phase, observer_motion):
    """Cartesian source-to-observer vector, velocity, acceleration and jerk of the elements.

    Arguments are arrays or :class:`propnoise._dual.Dual` (any mix that broadcasts): ``H`` and
    ``X`` are 3-lists. Returns ``(w, u, a, j, cos psi, sin psi)`` with 3-tuples of components.
    """
    psi = W * tau + phase
    cp, sp = du.cos(psi), du.sin(psi)
    xo = _relative_observer(X, H, t, tau, observer_motion)
    w = (xo[0], xo[1] - R * cp, xo[2] - R * sp)
    RW = R * W
    u = (H[0], H[1] - RW * sp, H[2] + RW * cp)
    RWW = RW * W
    a = (0.0 * RWW, -RWW * cp, -RWW * sp)
    RWWW = RWW * W
    j = (0.0 * RWWW, RWWW * sp, -RWWW * cp)
    return w, u, a, j, cp, sp


def _dot(p, q):
    return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]


def source_dots(w, u, a, j=None, F=None, Fd=None):
    """The dot products the compact kernels depend on (arrays of the sources' shape).

    ``r2 = w.w``, ``wu = w.u``, ``uu = u.u``, ``wa = w.a``; with ``j``: ``au = a.u``,
    ``wj = w.j``; with the loads: ``Fw = F.w``, ``Fdw = dF/dtau . w``, ``Fu = F.u``.
    """
    d = {"r2": _dot(w, w), "wu": _dot(w, u), "uu": _dot(u, u), "wa": _dot(w, a)}
    if j is not None:
        d["au"] = _dot(a, u)
        d["wj"] = _dot(w, j)
    if F is not None:
        d["Fw"] = _dot(F, w)
        d["Fdw"] = _dot(Fd, w)
        d["Fu"] = _dot(F, u)
    return d


def _kinematics(d, C):
    r = du.sqrt(d["r2"])
    ir = 1.0 / r
    q = d["wu"] * ir                    # c M_r
    qa = d["wa"] * ir                   # a . rhat
    h = q * q - d["uu"]
    qd = qa + h * ir                    # d(c M_r)/dtau
    ic = 1.0 / C
    s = 1.0 - q * ic
    sd = -qd * ic
    return r, ir, q, qa, h, qd, ic, s, sd


def _monopole_forward(d, C):
    """The thickness kernel's forward sweep: (kinematics, intermediates, value)."""
    k = _kinematics(d, C)
    r, ir, q, qa, h, qd, ic, s, sd = k
    qj = d["wj"] * ir
    qdd = qj + q * qa * ir + 2.0 * q * qd * ir + h * q * ir * ir - 3.0 * d["au"] * ir
    sdd = -qdd * ic
    D = r * s
    Dd = -q * s + r * sd
    Ddd = -qd * s - 2.0 * q * sd + r * sdd
    iD = 1.0 / D
    iD2 = iD * iD
    R1d = -Dd * iD2
    R1dd = 2.0 * Dd * Dd * iD2 * iD - Ddd * iD2
    i_s = 1.0 / s
    is2 = i_s * i_s
    val = R1dd * is2 - sd * R1d * is2 * i_s
    return k, (qdd, sdd, Dd, Ddd, iD, iD2, R1d, R1dd, i_s, is2), val


def monopole_from_dots(d, C):
    """Thickness kernel of :func:`monopole_general` from :func:`source_dots` (duals allowed)."""
    return _monopole_forward(d, C)[2]


def dipole_from_dots(d, C):
    """Loading pressure of :func:`dipole_general` from :func:`source_dots` (duals allowed)."""
    r, ir, q, qa, h, qd, ic, s, sd = _kinematics(d, C)
    D = r * s
    Dd = -q * s + r * sd
    iD = 1.0 / D
    R1d = -Dd * iD * iD
    Fn = d["Fw"] * ir
    A = d["Fdw"] * ir + (q * Fn - d["Fu"]) * ir
    i_s = 1.0 / s
    P = A * ir * i_s * i_s + Fn * R1d * i_s + C * Fn * ir * ir * i_s
    return (0.25 / np.pi) * ic * P


def monopole_general(w, u, a, j, C):
    """Compact F1A thickness kernel ``C_1A`` [1/(m s**2)] for a unit area, any kinematics.

    ``p_T = rho0 Lambda dl C_1A / (4 pi)``; the steady :func:`~.f1a_kernels.monopole_kernel`
    with ``d(a . rhat)/dtau`` and ``d|u|**2/dtau`` carrying the ``a . u`` terms that vanish for
    a purely axial hub velocity.
    """
    return monopole_from_dots(source_dots(w, u, a, j=j), C)


def element_force(fx, ft, fxp, ftp, W, cp, sp):
    """Element force on the fluid ``F`` and its emission-time derivative (Cartesian 3-tuples).

    ``F = fx e_x + ft e_psi``, ``dF/dtau = W (fxp e_x - ft e_r + ftp e_psi)`` with ``fxp``,
    ``ftp`` the psi-derivatives of the loads.
    """
    F = (fx, -ft * sp, ft * cp)
    Fd = (W * fxp, -W * (ft * cp + ftp * sp), W * (ftp * cp - ft * sp))
    return F, Fd


def dipole_general(w, u, a, F, Fd, C):
    """Compact F1A loading pressure ``p_L`` [Pa] of one element, any kinematics and loads."""
    return dipole_from_dots(source_dots(w, u, a, F=F, Fd=Fd), C)


def dot_gradients(kernel, dots, C):
    """Value of ``kernel(dots, C)`` and its derivatives with respect to each dot product and C.

    Forward dual numbers over the handful of dot products (cheaper than over the primitive
    inputs). Returns ``(value, {name: derivative})``.
    """
    names = tuple(dots) + ("C",)
    shape = np.broadcast_shapes(*[np.shape(v) for v in dots.values()], np.shape(C))
    seeded = _seeded({**dots, "C": C}, names, shape)
    val = kernel({k: seeded[k] for k in dots}, seeded["C"])
    return val.v, {n: val.g[i] for i, n in enumerate(names)}


def _kinematics_adjoint(d, C, k, b):
    """Reverse sweep through :func:`_kinematics` given adjoints ``b`` of its outputs (dict with
    any of 'r', 'ir', 'q', 'qa', 'h', 'qd', 'ic', 's', 'sd'); returns the dot-product and C
    adjoints."""
    r, ir, q, qa, h, qd, ic, s, sd = k
    b_qd = b.get("qd", 0.0) - ic * b.get("sd", 0.0)
    b_ic = b.get("ic", 0.0) - qd * b.get("sd", 0.0) - q * b.get("s", 0.0)
    b_q = b.get("q", 0.0) - ic * b.get("s", 0.0)
    b_qa = b.get("qa", 0.0) + b_qd
    b_h = b.get("h", 0.0) + ir * b_qd
    b_ir = b.get("ir", 0.0) + h * b_qd
    b_q = b_q + 2.0 * q * b_h
    b_ir = b_ir + d["wa"] * b_qa + d["wu"] * b_q
    b_r = b.get("r", 0.0) - ir * ir * b_ir
    return {"r2": 0.5 * ir * b_r, "wu": ir * b_q, "uu": -b_h, "wa": ir * b_qa,
            "C": -ic * ic * b_ic}


def dipole_dots_partials(d, C):
    """:func:`dipole_from_dots` and its derivatives with respect to the dot products and C,
    by a hand-written reverse sweep (the same numbers as :func:`dot_gradients`, faster)."""
    k = _kinematics(d, C)
    r, ir, q, qa, h, qd, ic, s, sd = k
    D = r * s
    Dd = -q * s + r * sd
    iD = 1.0 / D
    R1d = -Dd * iD * iD
    Fn = d["Fw"] * ir
    A = d["Fdw"] * ir + (q * Fn - d["Fu"]) * ir
    i_s = 1.0 / s
    is2 = i_s * i_s
    P = A * ir * is2 + Fn * R1d * i_s + C * Fn * ir * ir * i_s
    k4 = 0.25 / np.pi
    val = k4 * ic * P
    b_P = k4 * ic
    b_ic = k4 * P
    b_A = ir * is2 * b_P
    b_ir = (A * is2 + 2.0 * C * Fn * ir * i_s) * b_P
    b_is = (2.0 * A * ir * i_s + Fn * R1d + C * Fn * ir * ir) * b_P
    b_Fn = (R1d * i_s + C * ir * ir * i_s) * b_P
    b_R1d = Fn * i_s * b_P
    b_C = Fn * ir * ir * i_s * b_P
    b_Fdw = ir * b_A
    b_ir = b_ir + (d["Fdw"] + q * Fn - d["Fu"]) * b_A
    b_q = Fn * ir * b_A
    b_Fn = b_Fn + q * ir * b_A
    b_Fu = -ir * b_A
    b_Fw = ir * b_Fn
    b_ir = b_ir + d["Fw"] * b_Fn
    b_s = -is2 * b_is
    b_Dd = -iD * iD * b_R1d
    b_iD = -2.0 * Dd * iD * b_R1d
    b_D = -iD * iD * b_iD
    b_q = b_q - s * b_Dd
    b_s = b_s - q * b_Dd + r * b_D
    b_r = sd * b_Dd + s * b_D
    b_sd = r * b_Dd
    g = _kinematics_adjoint(d, C, k, {"r": b_r, "ir": b_ir, "q": b_q, "ic": b_ic, "s": b_s,
                                       "sd": b_sd})
    g["C"] = g["C"] + b_C
    g.update(Fw=b_Fw, Fdw=b_Fdw, Fu=b_Fu)
    return val, g


def monopole_dots_partials(d, C):
    """:func:`monopole_from_dots` and its derivatives with respect to the dot products and C,
    by a hand-written reverse sweep (the same numbers as :func:`dot_gradients`, faster)."""
    k, (qdd, sdd, Dd, Ddd, iD, iD2, R1d, R1dd, i_s, is2), val = _monopole_forward(d, C)
    r, ir, q, qa, h, qd, ic, s, sd = k
    au = d["au"]
    b_R1dd = is2
    b_R1d = -sd * is2 * i_s
    b_sd = -R1d * is2 * i_s
    b_s = -is2 * (2.0 * R1dd * i_s - 3.0 * sd * R1d * is2)
    b_Dd = 4.0 * Dd * iD2 * iD * b_R1dd - iD2 * b_R1d
    b_iD = (6.0 * Dd * Dd * iD2 - 2.0 * Ddd * iD) * b_R1dd - 2.0 * Dd * iD * b_R1d
    b_Ddd = -iD2 * b_R1dd
    b_D = -iD2 * b_iD
    b_qd = -s * b_Ddd
    b_s = b_s - qd * b_Ddd - q * b_Dd + r * b_D
    b_q = -2.0 * sd * b_Ddd - s * b_Dd
    b_sd = b_sd - 2.0 * q * b_Ddd + r * b_Dd
    b_r = sdd * b_Ddd + sd * b_Dd + s * b_D
    b_sdd = r * b_Ddd
    b_qdd = -ic * b_sdd
    b_ic = -qdd * b_sdd
    b_q = b_q + (qa * ir + 2.0 * qd * ir + h * ir * ir) * b_qdd
    b_qa = q * ir * b_qdd
    b_qd = b_qd + 2.0 * q * ir * b_qdd
    b_h = q * ir * ir * b_qdd
    b_au = -3.0 * ir * b_qdd
    b_ir = (q * qa + 2.0 * q * qd + 2.0 * h * q * ir - 3.0 * au) * b_qdd
    b_wj = ir * b_qdd
    b_ir = b_ir + d["wj"] * b_qdd
    g = _kinematics_adjoint(d, C, k, {"r": b_r, "ir": b_ir, "q": b_q, "qa": b_qa, "h": b_h,
                                       "qd": b_qd, "ic": b_ic, "s": b_s, "sd": b_sd})
    g.update(au=b_au, wj=b_wj)
    return val, g


def _scale(c, v):
    return (c * v[0], c * v[1], c * v[2])


def _add(*vs):
    return tuple(sum(v[k] for v in vs) for k in range(3))


def source_partials(grad, vec, tau, t, R, W, H, observer_motion, loads=None):
    """Chain the dot-product derivatives ``grad`` (:func:`dot_gradients`) to the primitives.

    ``vec`` is :func:`source_vectors`' output at the same point; ``loads`` the tuple
    ``(F, Fd, fx, ft, fxp, ftp, fxpp, ftpp)`` of the dipole (None for the monopole). Returns
    per-source derivatives keyed 'tau', 't', 'R', 'W', 'Hx', 'Hy', 'Hz', 'C', 'x0', 'y0', 'z0'
    (and 'fx', 'ft', 'fxp', 'ftp': a change of the load at a fixed azimuth).
    """
    w, u, a, j, cp, sp = vec
    z = 0.0 * grad["r2"]
    g_w = _add(_scale(2.0 * grad["r2"], w), _scale(grad["wu"], u), _scale(grad["wa"], a))
    g_u = _add(_scale(grad["wu"], w), _scale(2.0 * grad["uu"], u))
    g_a = _scale(grad["wa"], w)
    g_j = (z, z, z)
    if "au" in grad:
        g_w = _add(g_w, _scale(grad["wj"], j))
        g_u = _add(g_u, _scale(grad["au"], a))
        g_a = _add(g_a, _scale(grad["au"], u))
        g_j = _scale(grad["wj"], w)
    if loads is not None:
        F, Fd, fx, ft, fxp, ftp, fxpp, ftpp = loads
        g_w = _add(g_w, _scale(grad["Fw"], F), _scale(grad["Fdw"], Fd))
        g_u = _add(g_u, _scale(grad["Fu"], F))
        g_F = _add(_scale(grad["Fw"], w), _scale(grad["Fu"], u))
        g_Fd = _scale(grad["Fdw"], w)

    def on_r(g):
        return g[1] * cp + g[2] * sp

    def on_p(g):
        return g[2] * cp - g[1] * sp

    RW = R * W
    RWW = RW * W
    # d/dpsi at fixed loads' station values (their azimuth dependence included)
    d_psi = (-R * on_p(g_w) - RW * on_r(g_u) - RWW * on_p(g_a) + RWW * W * on_r(g_j))
    d_W = R * on_p(g_u) - 2.0 * RW * on_r(g_a) - 3.0 * RWW * on_p(g_j)
    d_R = -on_r(g_w) + W * on_p(g_u) - W * W * on_r(g_a) - W * W * W * on_p(g_j)
    out = {}
    if loads is not None:
        d_psi = d_psi + (g_F[0] * fxp + on_p(g_F) * ftp - on_r(g_F) * ft
                         + W * (g_Fd[0] * fxpp - 2.0 * on_r(g_Fd) * ftp
                                + on_p(g_Fd) * (ftpp - ft)))
        d_W = d_W + (g_Fd[0] * fxp - on_r(g_Fd) * ft + on_p(g_Fd) * ftp)
        out["fx"] = g_F[0]
        out["ft"] = on_p(g_F) - W * on_r(g_Fd)
        out["fxp"] = W * g_Fd[0]
        out["ftp"] = W * on_p(g_Fd)
    gwH = g_w[0] * H[0] + g_w[1] * H[1] + g_w[2] * H[2]
    lag = (t - tau) if observer_motion == "with_hub" else -tau
    out["tau"] = -gwH + W * d_psi
    out["t"] = gwH if observer_motion == "with_hub" else z
    out["R"] = d_R
    out["W"] = d_W + tau * d_psi
    for k, key in enumerate(("Hx", "Hy", "Hz")):
        out[key] = g_w[k] * lag + g_u[k]
    for k, key in enumerate(("x0", "y0", "z0")):
        out[key] = g_w[k]
    out["C"] = grad["C"]
    return out


# ---------------------------------------------------------------------------------------------
# Emission times with a hub velocity vector
# ---------------------------------------------------------------------------------------------


def solve_emission_times_hub(t, radii, omega, hub_velocity, c0, observer_position, num_blades,
                             observer_motion="with_hub", max_iter=100):
    """Emission times for a hub moving at ``hub_velocity_rotor`` (num_nodes, 3) [m/s].

    The safeguarded Newton method of :func:`~.f1a_kernels.solve_emission_times` on
    ``g(sigma) = sigma - |x_o - y|/c0`` (``sigma = t - tau``), with ``g' = 1 - M_r`` and the
    bracket ``1 - M <= g' <= 1 + M`` from the largest source Mach number over the revolution;
    started from the exact delay of a source at the hub. Shapes as the steady solver's.
    """
    mach = hub_tip_mach(radii, omega, hub_velocity, c0)
    if not np.all(mach < MACH_LIMIT):
        n = int(np.argmax(np.where(mach < MACH_LIMIT, -np.inf, mach)))
        raise InputRangeError(
            f"solve_emission_times_hub: the outermost source's largest Mach number over the "
            f"revolution must be < {MACH_LIMIT:g}; got {mach[n]:.6g} at node {n} (several "
            "emission times per observer time beyond it)")
    src = HubSourceSet(t, radii, omega, hub_velocity, c0, observer_position, num_blades)
    tau = None
    for sl in src.blocks():
        block = _newton_block(src.take(sl), observer_motion, max_iter)
        if tau is None:
            tau = np.empty((src.num_p,) + block.shape[1:], dtype=block.dtype)
        tau[sl] = block
    return tau.reshape(src.src_shape)


def _newton_block(src, observer_motion, max_iter):
    T, R, W, C, X, H, phase = src.T, src.R, src.W, src.C, src.X, src.H, src.phase
    shape = np.broadcast_shapes(T.shape, R.shape, phase.shape)

    def flat(a):
        return np.ascontiguousarray(np.broadcast_to(a, shape)).ravel()

    # observer minus hub at the observer time t: X (with hub) or X - H t
    Xh = [X[k] + 0.0 * T if observer_motion == "with_hub" else X[k] - H[k] * T
          for k in range(3)]
    a = C**2 - (H[0] ** 2 + H[1] ** 2 + H[2] ** 2)
    b = H[0] * Xh[0] + H[1] * Xh[1] + H[2] * Xh[2]
    x2 = Xh[0] ** 2 + Xh[1] ** 2 + Xh[2] ** 2
    sigma = flat((b + np.sqrt(b * b + a * x2)) / a)
    Tf, Rf, Wf, icf = flat(T), flat(R), flat(W), flat(1.0 / C)
    Xf = [flat(x) for x in Xh]
    Hf = [flat(h) for h in H]
    psi_t = Wf * Tf + flat(phase)
    RWf = Rf * Wf
    inplane = np.hypot(np.real(Hf[1]), np.real(Hf[2]))
    mach = np.sqrt(np.real(Hf[0]) ** 2 + (inplane + np.real(RWf)) ** 2) * np.real(icf)
    lo = hi = None
    scale = np.max(np.abs(np.real(sigma))) + np.max(np.abs(np.real(Tf)))
    tol = 32.0 * np.finfo(float).eps * scale
    step_prev = np.inf
    for iteration in range(max_iter):
        psi = psi_t - Wf * sigma
        cp, sp = np.cos(psi), np.sin(psi)
        wx = Xf[0] + Hf[0] * sigma
        wy = Xf[1] + Hf[1] * sigma - Rf * cp
        wz = Xf[2] + Hf[2] * sigma - Rf * sp
        dist = np.sqrt(wx * wx + wy * wy + wz * wz)
        wu = wx * Hf[0] + wy * (Hf[1] - RWf * sp) + wz * (Hf[2] + RWf * cp)
        g = sigma - dist * icf
        new = sigma - g / (1.0 - wu * icf / dist)
        if iteration >= _PLAIN_NEWTON_ITERATIONS:
            s_re, g_re = np.real(sigma), np.real(g)
            ends_a, ends_b = s_re - g_re / (1.0 + mach), s_re - g_re / (1.0 - mach)
            if lo is None:
                lo, hi = np.minimum(ends_a, ends_b), np.maximum(ends_a, ends_b)
            else:
                lo = np.maximum(lo, np.minimum(ends_a, ends_b))
                hi = np.minimum(hi, np.maximum(ends_a, ends_b))
            new_re = np.real(new)
            outside = ~((new_re >= lo - tol) & (new_re <= hi + tol))
            if np.any(outside):
                new = np.where(outside, 0.5 * (lo + hi), new)
        dsigma = new - sigma
        sigma = new
        step = np.max(np.abs(dsigma))
        if step <= tol or (step <= 1e-10 * scale and step <= 1e-3 * step_prev):
            break
        step_prev = step
    else:
        raise InputRangeError(
            f"F1A emission-time solve did not converge in {max_iter} iterations (largest "
            f"source Mach number {np.max(mach):.6g}); no level is returned")
    if not np.all(np.isfinite(sigma)):
        raise InputRangeError("F1A emission-time solve produced non-finite emission times; no "
                              "level is returned")
    return Tf.reshape(shape) - sigma.reshape(shape)


def _seeded(values, names, shape):
    """Duals of ``values`` broadcast to ``shape`` (one seed per name, in order)."""
    n = len(names)
    out = {}
    for i, name in enumerate(names):
        v = np.broadcast_to(values[name], shape)
        dtype = np.result_type(v, float)
        g = np.zeros((n,) + shape, dtype=dtype)
        g[i] = 1.0
        out[name] = du.Dual(np.array(v, dtype=dtype), g)
    return out


def emission_time_partials_hub(tau, t, radii, omega, hub_velocity, c0, observer_position,
                               num_blades, observer_motion="with_hub", t_depends_on_omega=True):
    """Implicit-function-theorem derivatives of :func:`solve_emission_times_hub`'s roots.

    ``dtau/dtheta = dt/dtheta - (d|w|/c0)/dtheta / (1 - M_r)`` at fixed delay, by forward
    dual numbers. Returns a dict of arrays of ``tau``'s shape flattened to (P, B, nr): 'radii',
    'omega', 'Hx', 'Hy', 'Hz', 'c0', 'x0', 'y0', 'z0'.
    """
    src = HubSourceSet(t, radii, omega, hub_velocity, c0, observer_position, num_blades)
    tau = np.asarray(tau).reshape((src.num_p,) + src.src_shape[3:])
    names = ("R", "W", "Hx", "Hy", "Hz", "C", "x0", "y0", "z0")
    keys = ("radii", "omega", "Hx", "Hy", "Hz", "c0", "x0", "y0", "z0")
    out = {k: np.empty(tau.shape, dtype=tau.dtype) for k in keys}
    for sl in src.blocks():
        b = src.take(sl)
        tb = tau[sl]
        shape = tb.shape
        sigma = np.broadcast_to(b.T, shape) - tb
        d = _seeded({"R": b.R, "W": b.W, "Hx": b.H[0], "Hy": b.H[1], "Hz": b.H[2], "C": b.C,
                     "x0": b.X[0], "y0": b.X[1], "z0": b.X[2]}, names, shape)
        T = np.broadcast_to(b.T, shape)
        if t_depends_on_omega:
            gT = np.zeros_like(d["W"].g)
            gT[1] = -T / b.W
            T = du.Dual(np.array(T), gT)
        tau_d = T - sigma  # tau at fixed delay
        w, u, *_ = source_vectors(tau_d, T, d["R"], d["W"], [d["Hx"], d["Hy"], d["Hz"]],
                                  [d["x0"], d["y0"], d["z0"]], b.phase, observer_motion)
        dist = du.sqrt(_dot(w, w))
        delay = dist / d["C"]
        one_minus_mr = 1.0 - _dot(w, u).v / (dist.v * d["C"].v)
        dtau = -delay.g / one_minus_mr
        if t_depends_on_omega:
            dtau[1] = dtau[1] + gT[1]
        for i, k in enumerate(keys):
            out[k][sl] = dtau[i]
    return out


def load_coefficients(values):
    """Fourier coefficients (num_nodes, N, num_radial) of station loads (num_nodes, N, nr)."""
    values = np.asarray(values)
    return np.einsum("mj,njr->nmr", azimuth_coefficient_matrix(values.shape[1]), values)


def loads_at(coef, psi, node_of_p, derivatives=2, basis=None):
    """Loads and their psi-derivatives at the sources' azimuths.

    ``coef`` (num_nodes, N, nr) Fourier coefficients; ``psi`` (P, B, nr); ``node_of_p`` (P,);
    ``basis`` the :func:`azimuth_basis` at ``psi`` if already computed.
    Returns the basis list (each (P, B, nr, N)) and ``[f, f', ...]`` each (P, B, nr).
    """
    n = coef.shape[1]
    if basis is None:
        basis = azimuth_basis(psi, n, derivatives)
    c = np.moveaxis(coef, 1, 2)[node_of_p][:, None, :, :]  # (P, 1, nr, N)
    return basis, [np.sum(phi * c, axis=-1) for phi in basis]


# ---------------------------------------------------------------------------------------------
# The pressure at arbitrary observer times
# ---------------------------------------------------------------------------------------------


def _as_azimuth_loads(a):
    a = np.asarray(a)
    return a[:, None, :] if a.ndim == 2 else a


def f1a_pressure_unsteady(t, radii, dradii, section_area, Np, Tp, omega, hub_velocity, c0, rho,
                          observer_position, num_blades, observer_motion="with_hub"):
    """Thickness and loading pressure with azimuth-varying loads and a hub velocity vector.

    Parameters as :func:`~.f1a_kernels.f1a_pressure`, except ``Np``, ``Tp`` (num_nodes, N,
    num_radial) [N/m] at the blade azimuths ``psi_j = 2 pi j / N`` (a (num_nodes, num_radial)
    array is N = 1, steady) and ``hub_velocity`` (num_nodes, 3) [m/s] in rotor axes.

    Returns ``p_thickness, p_loading`` (num_nodes, num_observers, num_times) [Pa].
    """
    where = "f1a_pressure"
    check_hub_inputs(radii, dradii, omega, hub_velocity, c0, observer_position, where)
    check_bound("section_area", section_area, lower=0.0, lower_inclusive=True, units="m**2",
                where=where, axes=("node", "station"))
    check_bound("rho", rho, lower=0.0, units="kg/m**3", where=where, axes=("node",))
    Np, Tp = _as_azimuth_loads(Np), _as_azimuth_loads(Tp)
    nn, nr = np.shape(radii)
    for name, val in (("Np", Np), ("Tp", Tp)):
        if val.ndim != 3 or val.shape[0] != nn or val.shape[2] != nr:
            raise ValueError(f"{where}: '{name}' must have shape (num_nodes, num_azimuths, "
                             f"num_radial) = ({nn}, N, {nr}); got {val.shape}")
        check_bound(name, val, units="N/m", where=where, axes=("node", "azimuth", "station"))
    if Np.shape != Tp.shape:
        raise ValueError(f"{where}: 'Np' and 'Tp' shapes differ: {Np.shape} != {Tp.shape}")
    check_bound("t", t, units="s", where=where)
    check_hub_observer_clearance(t, radii, dradii, hub_velocity, observer_position,
                                 observer_motion, where=where)
    tau = solve_emission_times_hub(t, radii, omega, hub_velocity, c0, observer_position,
                                   num_blades, observer_motion)
    check_hub_observer_clearance(t, radii, dradii, hub_velocity, observer_position,
                                 observer_motion, tau, where)
    warn_if_undersampled(tau, radii, omega, equivalent_axial_speed(radii, omega, hub_velocity,
                                                                   dradii), c0, dradii, where)
    src = HubSourceSet(t, radii, omega, hub_velocity, c0, observer_position, num_blades)
    tau = tau.reshape((src.num_p,) + tau.shape[3:])
    dr = np.asarray(dradii)
    kt = src.per_element(np.asarray(rho)[:, None] * np.asarray(section_area) * dr
                         / (4.0 * np.pi))
    cx = load_coefficients(-Np * dr[:, None, :])
    ct = load_coefficients(Tp * dr[:, None, :])
    p_t = np.empty(src.num_p, dtype=tau.dtype)
    p_l = np.empty(src.num_p, dtype=tau.dtype)
    for sl in src.blocks():
        b = src.take(sl)
        w, u, a, j, cp, sp = source_vectors(tau[sl], b.T, b.R, b.W, b.H, b.X, b.phase,
                                            observer_motion)
        psi = b.W * tau[sl] + b.phase
        basis, (fx, fxp) = loads_at(cx, psi, b.node, 1)
        _, (ft, ftp) = loads_at(ct, psi, b.node, 1, basis)
        F, Fd = element_force(fx, ft, fxp, ftp, b.W, cp, sp)
        p_t[sl] = np.sum(kt[sl] * monopole_general(w, u, a, j, b.C), axis=(1, 2))
        p_l[sl] = np.sum(dipole_general(w, u, a, F, Fd, b.C), axis=(1, 2))
    return p_t.reshape(np.shape(t)), p_l.reshape(np.shape(t))


__all__ = ["azimuth_stations", "azimuth_basis", "azimuth_coefficient_matrix",
           "trig_interpolate", "hub_tip_mach", "equivalent_axial_speed", "check_hub_inputs",
           "check_hub_observer_clearance", "solve_emission_times_hub",
           "emission_time_partials_hub", "source_vectors", "monopole_general",
           "dipole_general", "element_force", "load_coefficients", "loads_at",
           "f1a_pressure_unsteady", "blade_phases", "source_dots", "monopole_from_dots",
           "dipole_from_dots", "dot_gradients", "source_partials", "HubSourceSet",
           "monopole_dots_partials", "dipole_dots_partials"]
