"""Rotor broadband self-noise with azimuth-resolved section loads (a propeller at incidence).

The kernel of :func:`propnoise.broadband.rotor.rotor_broadband` when its inputs carry
``hub_velocity_rotor`` (num_nodes, 3) [m/s] in place of ``v`` and the section states
``alpha``, ``phi``, ``Np``, ``Tp``, ``cl``, ``cd`` of shape (num_nodes, num_azimuths,
num_radial): the BEMT's values at the blade azimuths ``phi_j = 2 pi j / N_a``
(``num_azimuths`` = N_a of :class:`propnoise.bemt.BEMTGroup`). Frame, source stations, Doppler
factor, time weight, directivity and section frame are those of
:mod:`propnoise.broadband.rotor`; what changes:

* Section state at a source station. Blade k at source station s is at the azimuth
  psi = 2 pi (s / N + k / B). Its section state is the periodic (trigonometric) interpolant of
  the N_a BEMT azimuths, ``X(psi) = sum_j L(psi - psi_j) X_j`` with the cardinal function
  ``L(x) = (1 + 2 sum_{m=1}^{M} cos(m x) [+ cos(N_a x / 2) for even N_a]) / N_a``,
  M = ceil(N_a / 2) - 1 (exact at the azimuths, and for every harmonic below N_a / 2). It is
  applied to alpha, to the pitch theta = alpha + phi and to the induction ratio
  ``W_j / Vt_j``: the section speed is

      U(psi) = Vt(r, psi) sum_j L(psi - psi_j) W_j / Vt_j,
      Vt(r, psi) = Omega r - V_y sin psi + V_z cos psi,

  with W_j the BEMT's induced relative speed recovered from the loads at azimuth j (as in the
  axial model) and Vt the in-plane inflow of :mod:`propnoise.bemt.azimuth`: the once-per-rev
  change of the in-plane inflow is carried exactly, whatever N_a, and U = W_j at psi_j.
* Source kinematics. The hub moves with V = ``hub_velocity_rotor`` = (V_x, V_y, V_z): a source
  at y(tau) = V tau + r e_r(psi), moving at V + Omega r e_psi; a "with_hub" observer moves at
  V. The reception of a "with_hub" observer solves A sigma^2 - 2 (V . d) sigma - |d|^2 = 0,
  A = c0^2 - |V|^2, d = X0 - r e_r, R = d + V sigma; a "stationary" one has
  R = X0 - V tau - r e_r. m_s = (V . R + Omega r R . e_psi) / (c0 |R|), m_o = V . R / (c0 |R|).
  The radial component of the inflow is ignored (as in the BEMT).

With an azimuth-independent state and V = (v, 0, 0) this is the axial model (to rounding).

Derivatives: the section stage's duals are seeded per source with the interpolated alpha and
U (and chord, span, c0, rho, mu); the observer geometry's are forward duals of
:func:`observer_geometry_incidence` per source. The band stage's per-(source, band)
derivatives with respect to alpha, theta and U are contracted with the interpolation matrix
(one matrix product over the blades and stations) to the BEMT azimuths, and the rest of the
chain (U from the loads, the in-plane inflow) is applied by hand.
"""

import numpy as np

from propnoise._dual import cos, sin
from propnoise.errors import InputRangeError, check_bound, check_finite

from . import _ops as o
from .bpm import (
    ALPHA_STAR_MAX_DEG,
    LEVEL_TO_LN,
    band_mean_squares,
    source_mechanisms,
    tip_mechanism,
    warn_low_reynolds,
    warn_near_field,
)
from .rotor import (
    OBSERVER_INPUTS,
    _accumulate,
    _band_arguments,
    _contract_sources,
    _forward_total,
    _seeded,
    _sum_stations,
    _tip_slice,
    check_sections,
    check_subsonic,
)

#: Geometry inputs (num_nodes, num_radial), azimuth-resolved inputs (num_nodes, num_azimuths,
#: num_radial), node inputs (num_nodes,) of the incidence model; plus ``hub_velocity_rotor``
#: (num_nodes, 3) and ``observer_position``.
GEOMETRY_INPUTS = ("radii", "dradii", "chord")
AZIMUTH_INPUTS = ("alpha", "phi", "Np", "Tp", "cl", "cd")
INCIDENCE_NODE_INPUTS = ("omega", "c0", "rho", "mu")
HUB_INPUT = "hub_velocity_rotor"

#: Per-source seeds of the observer geometry (forward duals).
GEOMETRY_SEEDS = ("radii", "theta", "U", "omega", "vx", "vy", "vz", "c0") + OBSERVER_INPUTS
#: Per-source seeds of the section stage.
SECTION_SEEDS = ("alpha", "U", "chord", "dradii", "c0", "rho", "mu")


def source_azimuths(num_blades, num_source_azimuths):
    """psi = 2 pi (s / N + k / B) of blade k at source station s, shape (B, N) [rad]."""
    k = np.arange(num_blades)[:, None]
    s = np.arange(num_source_azimuths)[None, :]
    return 2.0 * np.pi * (s / num_source_azimuths + k / num_blades)


def trig_interpolation_matrix(psi, num_azimuths):
    """Weights ``L(psi - psi_j)`` of the periodic interpolant through the ``num_azimuths``
    equally spaced values at ``psi_j = 2 pi j / N_a``: shape ``np.shape(psi) + (N_a,)``.

    ``sum_j L(psi - psi_j) X_j`` is the trigonometric polynomial of degree < N_a / 2 (plus,
    for even N_a, the cosine of degree N_a / 2) through the X_j; its weights sum to 1.
    """
    na = num_azimuths
    x = np.asarray(psi)[..., None] - 2.0 * np.pi * np.arange(na) / na
    out = np.ones_like(x)
    for m in range(1, (na + 1) // 2):
        out += 2.0 * np.cos(m * x)
    if na % 2 == 0:
        out += np.cos((na // 2) * x)
    return out / na


def in_plane_inflow(omega, radii, hub_velocity, psi):
    """Vt = Omega r - V_y sin psi + V_z cos psi for every (node, psi..., station).

    ``omega`` (nn,), ``radii`` (nn, nr), ``hub_velocity`` (nn, 3), ``psi`` any shape S:
    returns (nn,) + S + (nr,)."""
    V = np.asarray(hub_velocity)
    psi = np.asarray(psi)
    extra = (1,) * psi.ndim
    nn = np.shape(radii)[0]
    edge = (-V[:, 1].reshape((nn,) + extra) * np.sin(psi)
            + V[:, 2].reshape((nn,) + extra) * np.cos(psi))
    return (np.asarray(omega).reshape((nn,) + extra + (1,))
            * np.asarray(radii).reshape((nn,) + extra + (-1,)) + edge[..., None])


def section_speed(x):
    """W = sqrt(2 |F'| / (rho c |C|)) from the loads (arrays or duals; as the axial model)."""
    load = o.sqrt(x["Np"] * x["Np"] + x["Tp"] * x["Tp"])
    coef = o.sqrt(x["cl"] * x["cl"] + x["cd"] * x["cd"])
    return o.sqrt(2.0 * load / (x["rho"] * x["chord"] * coef))


def _azimuth_layout(inputs):
    """Azimuth-resolved inputs with broadcastable node and station axes: (nn, Na, nr)."""
    nn, nr = np.shape(inputs["radii"])
    x = {name: np.asarray(inputs[name]) for name in AZIMUTH_INPUTS}
    x["chord"] = np.asarray(inputs["chord"]).reshape(nn, 1, nr)
    x["rho"] = np.asarray(inputs["rho"]).reshape(nn, 1, 1)
    return x


def check_incidence_inputs(inputs, zero_lift_alpha=0.0, where=""):
    """:class:`InputRangeError` naming the input and the index for bad incidence-model inputs.

    Beyond the checks of the axial model: ``hub_velocity_rotor`` finite, slower than sound
    (|V| < c0) and with an in-plane part below the slowest blade section's speed
    (Omega r_min > sqrt(V_y^2 + V_z^2): no reversed flow anywhere on the revolution)."""
    ax2 = ("node", "station")
    ax3 = ("node", "azimuth", "station")
    nn, nr = np.shape(inputs["radii"])
    for name in GEOMETRY_INPUTS:
        check_bound(name, inputs[name], lower=0.0, units="m", where=where, axes=ax2)
    for name in AZIMUTH_INPUTS:
        check_finite(name, inputs[name], where=where, axes=ax3)
        if np.shape(inputs[name])[0] != nn or np.shape(inputs[name])[2:] != (nr,):
            raise InputRangeError(f"{where}: '{name}' must have shape (num_nodes, "
                                  f"num_azimuths, num_radial) = ({nn}, N, {nr}); got "
                                  f"{np.shape(inputs[name])}")
    for name, units in (("omega", "rad/s"), ("c0", "m/s"), ("rho", "kg/m**3"), ("mu", "Pa*s")):
        check_bound(name, inputs[name], lower=0.0, units=units, where=where, axes=("node",))
    check_finite(HUB_INPUT, inputs[HUB_INPUT], where=where, axes=("node", "component"))
    check_finite("observer_position", inputs["observer_position"], where=where,
                 axes=("node", "observer", "coordinate"))
    pre = f"{where}: " if where else ""
    V = np.real(np.asarray(inputs[HUB_INPUT]))
    c0 = np.real(np.asarray(inputs["c0"]))
    speed = np.linalg.norm(V, axis=1)
    bad = speed >= c0
    if np.any(bad):
        i = int(np.argmax(bad))
        raise InputRangeError(f"{pre}'{HUB_INPUT}' must be slower than sound: |V| = "
                              f"{speed[i]:.6g} m/s >= c0 = {c0[i]:.6g} m/s at node {i}")
    inplane = np.hypot(V[:, 1], V[:, 2])
    slow = (np.real(np.asarray(inputs["omega"]))[:, None] * np.real(np.asarray(inputs["radii"]))
            - inplane[:, None])
    bad = ~(slow > 0.0)
    if np.any(bad):
        i, k = (int(x) for x in np.argwhere(bad)[0])
        raise InputRangeError(
            f"{pre}'{HUB_INPUT}' reverses the flow at the blade: the in-plane inflow omega*r - "
            f"V_y sin(psi) + V_z cos(psi) must be > 0 m/s at every azimuth, i.e. omega*r > "
            f"sqrt(V_y^2 + V_z^2) = {inplane[i]:.6g} m/s; got omega*r = "
            f"{slow[i, k] + inplane[i]:.6g} m/s at node {i}, station {k}")
    check_sections(inputs, zero_lift_alpha, pre, ("node", "azimuth", "station"))
    x = {k: np.real(v) for k, v in _azimuth_layout(inputs).items()}
    with np.errstate(divide="ignore", invalid="ignore"):
        W = section_speed(x)
    omega_r = np.real(np.asarray(inputs["omega"]))[:, None] * np.real(np.asarray(
        inputs["radii"]))
    # the fastest an element moves through the air over a revolution
    source = np.sqrt(speed[:, None] ** 2 + omega_r ** 2 + 2.0 * omega_r * inplane[:, None])
    check_subsonic(W, 0.0, c0[:, None, None], where,
                   axes=("node", "azimuth", "station"))
    check_subsonic(0.0, source, c0[:, None], where)


def _check_source_states(alpha_star, U, psi, c0, where=""):
    """The interpolated states at the source stations: |alpha*| within range, U > 0 (the
    interpolant may overshoot between the BEMT azimuths)."""
    pre = f"{where}: " if where else "rotor_broadband: "
    a = np.real(alpha_star)
    lim = np.deg2rad(ALPHA_STAR_MAX_DEG)
    bad = np.abs(a) > lim
    if np.any(bad):
        n, _, k, s, e, _ = (int(i) for i in np.argwhere(bad)[0])
        raise InputRangeError(
            f"{pre}alpha* = alpha - zero_lift_alpha, interpolated between the azimuths of "
            f"'alpha', must be within +-{ALPHA_STAR_MAX_DEG} deg; got "
            f"{np.rad2deg(a[n, 0, k, s, e, 0]):.4g} deg at node {n}, blade azimuth psi = "
            f"{np.rad2deg(psi[k, s]) % 360.0:.6g} deg (source station {s}), station {e}: "
            "use more azimuths in the BEMT")
    bad = ~((np.real(U) > 0.0) & (np.real(U) < np.real(c0)))
    if np.any(bad):
        n, _, k, s, e, _ = (int(i) for i in np.argwhere(bad)[0])
        raise InputRangeError(
            f"{pre}the section speed interpolated between the azimuths (from 'Np', 'Tp', "
            f"'cl', 'cd') must be > 0 and below the speed of sound; got "
            f"{np.real(U)[n, 0, k, s, e, 0]:.6g} m/s at node {n}, "
            f"blade azimuth psi = {np.rad2deg(psi[k, s]) % 360.0:.6g} deg, station {e}")


def warn_incidence_range(inputs, where="rotor_broadband"):
    """:func:`propnoise.broadband.rotor.warn_rotor_range` for the incidence model's inputs
    (Reynolds number per (node, azimuth, station); near field as the axial model)."""
    x = {k: np.real(v) for k, v in _azimuth_layout(inputs).items()}
    nn = np.shape(inputs["radii"])[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        rc = section_speed(x) * x["chord"] * x["rho"] / np.real(
            np.asarray(inputs["mu"])).reshape(nn, 1, 1)
    warn_low_reynolds(rc, "W chord / nu", where, axes=("node", "azimuth", "station"))
    obs = np.real(np.asarray(inputs["observer_position"]))
    radii = np.real(np.asarray(inputs["radii"]))
    chord = np.real(np.asarray(inputs["chord"]))
    rho_o = np.hypot(obs[..., 1], obs[..., 2])[..., None]
    ring = np.hypot(obs[..., 0][..., None], rho_o - radii[:, None, :])
    warn_near_field(ring / chord[:, None, :],
                    "distance from 'observer_position' to the blade element's circle / chord",
                    where, axes=("node", "observer", "station"))


def observer_geometry_incidence(g, num_blades, num_source_azimuths, observer_motion):
    """Directivity over r_e^2, Doppler factor and time weight of every source, the hub moving
    with (``vx``, ``vy``, ``vz``) (module docstring). ``g`` holds :data:`GEOMETRY_SEEDS`
    (arrays or duals) in the source layout; returns ``amp_h``, ``amp_l``, ``log_doppler``,
    ``weight`` as :func:`propnoise.broadband.rotor.observer_geometry`."""
    B, N = num_blades, num_source_azimuths
    k = np.arange(B).reshape(1, 1, B, 1, 1, 1)
    j = np.arange(N).reshape(1, 1, 1, N, 1, 1)
    psi = 2.0 * np.pi * (j / N + k / B)
    cp, sp = np.cos(psi), np.sin(psi)
    r, omega, c0 = g["radii"], g["omega"], g["c0"]
    vx, vy, vz = g["vx"], g["vy"], g["vz"]
    dy = g["observer_y"] - r * cp
    dz = g["observer_z"] - r * sp
    if observer_motion == "with_hub":
        dx = g["observer_x"] + 0.0 * dy
        vd = vx * dx + vy * dy + vz * dz
        a = c0 * c0 - (vx * vx + vy * vy + vz * vz)
        d2 = dx * dx + dy * dy + dz * dz
        root = o.sqrt(vd * vd + a * d2)
        sigma = (vd + root) / a
        rx, ry, rz = dx + vx * sigma, dy + vy * sigma, dz + vz * sigma
        dist = c0 * sigma
    else:
        tau = (2.0 * np.pi / N) * j / omega
        rx, ry, rz = g["observer_x"] - vx * tau, dy - vy * tau, dz - vz * tau
        dist = o.sqrt(rx * rx + ry * ry + rz * rz)
    r_r = ry * cp + rz * sp
    r_p = -ry * sp + rz * cp
    inv_kd = 1.0 / (c0 * dist)
    m_hub = (vx * rx + vy * ry + vz * rz) * inv_kd
    m_s = m_hub + omega * r * r_p * inv_kd
    if observer_motion == "with_hub":
        doppler = (1.0 - m_hub) / (1.0 - m_s)
    else:
        doppler = 1.0 / (1.0 - m_s)
    ct, st = cos(g["theta"]), sin(g["theta"])
    r_xe = -(ct * r_p + st * rx)
    r_ze = -st * r_p + ct * rx
    cos_te = r_xe / dist
    sin2_phi = r_ze * r_ze / (r_r * r_r + r_ze * r_ze)
    M = g["U"] / c0
    conv = 1.0 + M * cos_te
    gfac = 1.0 + 0.2 * M * cos_te
    d_h = (1.0 - cos_te) * sin2_phi / (conv * gfac * gfac)
    conv2 = conv * conv
    d_l = (1.0 - cos_te * cos_te) * sin2_phi / (conv2 * conv2)
    inv_r2 = 1.0 / (dist * dist)
    inv_doppler = 1.0 / doppler
    weight = inv_doppler / _sum_stations(inv_doppler)
    return dict(amp_h=d_h * inv_r2, amp_l=d_l * inv_r2, log_doppler=o.log10(doppler),
                weight=weight)


def _geometry_gradients(g, num_blades, num_source_azimuths, observer_motion):
    """Values and per-source gradients (seeds :data:`GEOMETRY_SEEDS`) of ln amp_h + ln w,
    ln amp_l + ln w and log10 D (0 for an amplitude where it vanishes), by forward duals."""
    geo = observer_geometry_incidence(_seeded(g, GEOMETRY_SEEDS), num_blades,
                                      num_source_azimuths, observer_motion)
    w = geo["weight"]
    ln_w = w.g / w.v
    grads = []
    for name in ("amp_h", "amp_l"):
        a = geo[name]
        on = np.real(a.v) > 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            grads.append(np.where(on, a.g / np.where(on, a.v, 1.0), 0.0) + ln_w)
    grads.append(geo["log_doppler"].g)
    return {k: o.value(v) for k, v in geo.items()}, grads


def _contract_azimuths(coef, P):
    """sum over blades and stations of coef (nn, no, B, N, ne, nb) x P (B, N, Na):
    (nn, no, Na, ne, nb)."""
    nn, no, B, N, ne, nb = coef.shape
    c = coef.reshape(nn, no, B * N, ne, nb).transpose(0, 1, 3, 4, 2)
    out = c @ P.reshape(B * N, -1)  # (nn, no, ne, nb, Na)
    return out.transpose(0, 1, 4, 2, 3)


def rotor_broadband_incidence_block(inputs, frequencies, *, num_blades, num_azimuths,
                                    observer_motion="with_hub", boundary_layer="untripped",
                                    h=0.0, psi_deg=14.0, tip=None, zero_lift_alpha=0.0,
                                    with_derivatives=False, state=None, workspace=None):
    """Band mean squares [Pa^2] (num_nodes, num_observers, nb) of the incidence model.

    ``num_azimuths`` is the number of source-time stations (as in
    :func:`propnoise.broadband.rotor.rotor_broadband`); the BEMT azimuths are the second axis
    of ``alpha``. With ``with_derivatives`` also a dict: ``"station"`` (3, nn, no, nr, nb)
    for :data:`GEOMETRY_INPUTS`, ``"azimuth"`` (6, nn, no, Na, nr, nb) for
    :data:`AZIMUTH_INPUTS`, ``"node"`` (4, nn, no, nb) for :data:`INCIDENCE_NODE_INPUTS`,
    ``"hub"`` (3, nn, no, nb) for ``hub_velocity_rotor``, ``"observer"`` (3, nn, no, nb).
    ``state`` is not used (the derivative pass evaluates the values again).
    """
    del state
    log_f = np.log10(np.asarray(frequencies))
    nn, nr = np.shape(inputs["radii"])
    obs = np.asarray(inputs["observer_position"])
    no = obs.shape[1]
    na = np.shape(inputs["alpha"])[1]
    B, N = num_blades, num_azimuths
    factor = 1
    if observer_motion == "with_hub" and N % B == 0:
        factor, B = B, 1
    psi = source_azimuths(B, N)  # (B, N)
    P = trig_interpolation_matrix(psi, na)  # (B, N, Na)
    V = np.asarray(inputs[HUB_INPUT])
    omega = np.asarray(inputs["omega"])
    radii = np.asarray(inputs["radii"])
    # Per BEMT azimuth: the section speed from the loads and the induction ratio W / Vt.
    xa = _azimuth_layout(inputs)
    if with_derivatives:
        names = ("Np", "Tp", "cl", "cd", "rho", "chord")
        xa = _seeded(xa, names)
    W_j = section_speed(xa)
    Vt_j = in_plane_inflow(omega, radii, V, 2.0 * np.pi * np.arange(na) / na)  # (nn, Na, nr)
    ratio_j = W_j / Vt_j
    Vt_s = in_plane_inflow(omega, radii, V, psi)  # (nn, B, N, nr)
    ratio_s = np.einsum("bsj,njr->nbsr", P, o.value(ratio_j))
    theta_j = np.asarray(inputs["alpha"]) + np.asarray(inputs["phi"])

    def to_source(x):  # (nn, B, N, nr) -> (nn, 1, B, N, nr, 1)
        return x.reshape(nn, 1, B, N, nr, 1)

    alpha_s = to_source(np.einsum("bsj,njr->nbsr", P, np.asarray(inputs["alpha"])))
    theta_s = to_source(np.einsum("bsj,njr->nbsr", P, theta_j))
    U_s = to_source(Vt_s * ratio_s)
    _check_source_states(alpha_s - zero_lift_alpha, U_s, psi,
                         np.asarray(inputs["c0"]).reshape(nn, 1, 1, 1, 1, 1))

    elem = {name: np.asarray(inputs[name]).reshape(nn, 1, 1, 1, nr, 1)
            for name in GEOMETRY_INPUTS}
    node = {name: np.asarray(inputs[name]).reshape(nn, 1, 1, 1, 1, 1)
            for name in INCIDENCE_NODE_INPUTS}
    sx = dict(alpha=alpha_s, U=U_s, chord=elem["chord"], dradii=elem["dradii"], c0=node["c0"],
              rho=node["rho"], mu=node["mu"])
    if with_derivatives:
        sx = _seeded(sx, SECTION_SEEDS)
    sec_U = sx["U"]
    alpha_deg = o.absolute((sx["alpha"] - zero_lift_alpha) * (180.0 / np.pi))
    nu = sx["mu"] / sx["rho"]
    g = dict(radii=elem["radii"], theta=theta_s, U=U_s, omega=node["omega"], c0=node["c0"],
             vx=V[:, 0].reshape(nn, 1, 1, 1, 1, 1), vy=V[:, 1].reshape(nn, 1, 1, 1, 1, 1),
             vz=V[:, 2].reshape(nn, 1, 1, 1, 1, 1))
    for i, name in enumerate(OBSERVER_INPUTS):
        g[name] = obs[..., i].reshape(nn, no, 1, 1, 1, 1)
    if with_derivatives:
        geo, geo_grads = _geometry_gradients(g, B, N, observer_motion)
    else:
        geo = observer_geometry_incidence(g, B, N, observer_motion)
    mechs = source_mechanisms(sec_U, alpha_deg, sx["chord"], sx["dradii"], sx["c0"], nu, 1.0,
                              1.0, boundary_layer=boundary_layer, h=h, psi_deg=psi_deg)
    mechs = [m for name, m in mechs.items() if m is not None and name != "tip_vortex"]
    parts = [(mechs, slice(None))]
    if tip is not None:
        t = {"U": _tip_slice(sec_U), "alpha_deg": _tip_slice(alpha_deg),
             "chord": _tip_slice(sx["chord"])}
        parts.append(([tip_mechanism(t["U"], t["alpha_deg"], t["chord"], sx["c0"], 1.0, tip)],
                      slice(-1, None)))
    w, amp_h, amp_l, log_d = (o.value(geo[k]) for k in ("weight", "amp_h", "amp_l",
                                                         "log_doppler"))
    ln_w = np.log(w)
    works = (lambda i: None) if workspace is None else workspace.part
    if not with_derivatives:
        return factor * _forward_total(parts, log_f, (amp_h, amp_l, log_d, ln_w), works)

    nb = log_f.size
    k_ln = LEVEL_TO_LN
    src_shape = (nn, no, B, N, nr, nb)
    dtype = np.result_type(w, float)
    # d ms / d (per-source alpha, theta, U), per (source, band); the element and node seeds
    # of the section stage and the geometry, summed over blades and stations.
    G_alpha = np.zeros(src_shape, dtype)
    G_theta = np.zeros(src_shape, dtype)
    G_U = np.zeros(src_shape, dtype)
    other_sec = [i for i, n in enumerate(SECTION_SEEDS) if n not in ("alpha", "U")]
    other_geo = [i for i, n in enumerate(GEOMETRY_SEEDS) if n not in ("theta", "U")]
    J_sec = np.zeros((len(other_sec), nn, no, nr, nb), dtype)
    J_geo = np.zeros((len(other_geo), nn, no, nr, nb), dtype)
    i_alpha, i_Us = SECTION_SEEDS.index("alpha"), SECTION_SEEDS.index("U")
    i_theta, i_Ug = GEOMETRY_SEEDS.index("theta"), GEOMETRY_SEEDS.index("U")
    geo_grads[2] = (-k_ln) * geo_grads[2]
    total = 0.0
    next_mech = 0

    def section_term(coef, dual, el):
        grad = np.broadcast_to(dual.g, (len(SECTION_SEEDS), nn, 1, B, N, nr, 1)
                               if el == slice(None) else
                               (len(SECTION_SEEDS), nn, 1, B, N, 1, 1))
        G_alpha[..., el, :] += coef * grad[i_alpha]
        G_U[..., el, :] += coef * grad[i_Us]
        J_sec[:, :, :, el, :] += _contract_sources(coef, grad[other_sec])

    for group, el in parts:
        g_args = _band_arguments((amp_h, amp_l, log_d, ln_w), el)
        acc = [0.0, 0.0, 0.0]
        for m in group:
            ms, ms_su, terms = band_mean_squares(m, log_f, with_derivatives=True,
                                                 work=works(next_mech), **g_args)
            next_mech += 1
            total = total + ms.sum(axis=(2, 3, 4))
            if isinstance(m.level, o.Dual):
                section_term(k_ln * ms, m.level, el)
            if isinstance(m.log_peak, o.Dual):
                section_term((-k_ln) * ms_su, m.log_peak, el)
            for coef, dual in terms:
                section_term(k_ln * coef, dual, el)
            low = m.low_directivity
            if np.any(low):
                _accumulate(acc, 1, np.where(low, ms, 0.0))
                _accumulate(acc, 0, np.where(low, 0.0, ms))
            else:
                _accumulate(acc, 0, ms)
            _accumulate(acc, 2, ms_su)
        for coef, grad in zip(acc, geo_grads, strict=True):
            if np.isscalar(coef):
                continue
            grad = grad[..., el, :]
            G_theta[..., el, :] += coef * grad[i_theta]
            G_U[..., el, :] += coef * grad[i_Ug]
            J_geo[:, :, :, el, :] += _contract_sources(coef, grad[other_geo])

    # The chain to the component inputs.
    J_station = np.zeros((3, nn, no, nr, nb), dtype)
    J_az = np.zeros((6, nn, no, na, nr, nb), dtype)
    J_node = np.zeros((4, nn, no, nb), dtype)
    J_hub = np.zeros((3, nn, no, nb), dtype)
    st_i = {n: i for i, n in enumerate(GEOMETRY_INPUTS)}
    az_i = {n: i for i, n in enumerate(AZIMUTH_INPUTS)}
    nd_i = {n: i for i, n in enumerate(INCIDENCE_NODE_INPUTS)}
    # alpha_s = I[alpha], theta_s = I[alpha + phi].
    g_theta = _contract_azimuths(G_theta, P)
    J_az[az_i["alpha"]] = _contract_azimuths(G_alpha, P) + g_theta
    J_az[az_i["phi"]] = g_theta
    # Section-stage element and node seeds.
    for slot, i in enumerate(other_sec):
        name = SECTION_SEEDS[i]
        if name in st_i:
            J_station[st_i[name]] += J_sec[slot]
        else:
            J_node[nd_i[name]] += J_sec[slot].sum(axis=2)
    # Geometry seeds.
    for slot, i in enumerate(other_geo):
        name = GEOMETRY_SEEDS[i]
        if name == "radii":
            J_station[st_i["radii"]] += J_geo[slot]
        elif name in nd_i:
            J_node[nd_i[name]] += J_geo[slot].sum(axis=2)
        elif name in ("vx", "vy", "vz"):
            J_hub["xyz".index(name[1])] += J_geo[slot].sum(axis=2)
    # U_s = Vt_s * I[W_j / Vt_j]: through the induction ratio at the BEMT azimuths ...
    Vt_src = Vt_s.reshape(nn, 1, B, N, nr, 1)
    Q = _contract_azimuths(G_U * Vt_src, P)  # (nn, no, Na, nr, nb) d ms / d ratio_j
    # ratio_j = W_j / Vt_j: W_j's seeds, then Vt_j = omega r - V_y sin psi_j + V_z cos psi_j.
    dW = W_j.g / o.value(Vt_j)[None]  # (6, nn, Na, nr)
    for slot, name in enumerate(("Np", "Tp", "cl", "cd", "rho", "chord")):
        term = Q * dW[slot][:, None, :, :, None]
        if name in az_i:
            J_az[az_i[name]] += term
        elif name == "chord":
            J_station[st_i["chord"]] += term.sum(axis=2)
        else:
            J_node[nd_i["rho"]] += term.sum(axis=(2, 3))
    d_ratio_d_vt = -(o.value(ratio_j) / Vt_j)  # (nn, Na, nr)
    Qv = Q * d_ratio_d_vt[:, None, :, :, None]
    psi_j = 2.0 * np.pi * np.arange(na) / na
    J_node[nd_i["omega"]] += np.einsum("nojrb,nr->nob", Qv, radii)
    J_station[st_i["radii"]] += Qv.sum(axis=2) * omega[:, None, None, None]
    J_hub[1] += np.einsum("nojrb,j->nob", Qv, -np.sin(psi_j))
    J_hub[2] += np.einsum("nojrb,j->nob", Qv, np.cos(psi_j))
    # ... and through the in-plane inflow at the source azimuth.
    H = G_U * ratio_s.reshape(nn, 1, B, N, nr, 1)
    J_node[nd_i["omega"]] += np.einsum("nobsrf,nr->nof", H, radii)
    J_station[st_i["radii"]] += H.sum(axis=(2, 3)) * omega[:, None, None, None]
    J_hub[1] += np.einsum("nobsrf,bs->nof", H, -np.sin(psi))
    J_hub[2] += np.einsum("nobsrf,bs->nof", H, np.cos(psi))
    J_observer = J_geo[[other_geo.index(GEOMETRY_SEEDS.index(n)) for n in OBSERVER_INPUTS]]
    jac = {"station": J_station, "azimuth": J_az, "node": J_node, "hub": J_hub,
           "observer": J_observer.sum(axis=3)}
    if factor != 1:
        total = factor * total
        jac = {k: factor * v for k, v in jac.items()}
    return total, jac


__all__ = [
    "AZIMUTH_INPUTS",
    "GEOMETRY_INPUTS",
    "HUB_INPUT",
    "INCIDENCE_NODE_INPUTS",
    "check_incidence_inputs",
    "in_plane_inflow",
    "observer_geometry_incidence",
    "rotor_broadband_incidence_block",
    "source_azimuths",
    "trig_interpolation_matrix",
    "warn_incidence_range",
]
