"""Rotor broadband self-noise (Brooks-Burley approach): plain-numpy kernel over the BPM model.

Every blade element of every blade is a BPM section source (:mod:`propnoise.broadband.bpm`).
Over one revolution of source (emission) time it is evaluated at ``num_azimuths`` equally
spaced stations; its band mean squares are Doppler shifted and time-weighted to the observer,
then summed incoherently over elements, stations and blades (T. F. Brooks and C. L. Burley,
"Rotor broadband noise prediction with comparison to model data", AIAA 2001-2210; C. L.
Burley and T. F. Brooks, J. American Helicopter Society 49(1), 2004).

Frame and motion (those of :mod:`propnoise.acoustics.f1a_kernels`): x is the rotation axis
(flight and thrust direction), the hub is at (v tau, 0, 0), blade k of B at azimuth
psi = Omega tau + 2 pi k / B from +y toward +z. Station j of ``N = num_azimuths`` is the source
time tau_j = j T / N, T = 2 pi / Omega (one revolution), so psi_jk = 2 pi (j / N + k / B).
``observer_position`` is the observer at t = 0 (hub at the origin): "with_hub" observers fly
with the hub, x_o(t) = X0 + (v t, 0, 0); "stationary" ones stay at X0.

For a "with_hub" observer the geometry depends on the azimuth only; when N is a multiple of B
the blades' stations are one set of azimuths, so one blade is computed, times B (exact, and B
times cheaper). Otherwise, and for a "stationary" observer (who sees the hub move), every blade
is evaluated at its own stations; the staggered stations then sample the revolution at B N
distinct azimuths, which is why the average converges faster than N alone suggests.

Per source (node, observer, blade, station, element):

* Reception: the emission-to-observer vector R and distance r = c0 (t - tau) solve
  |x_o(t) - y(tau)| = c0 (t - tau) in closed form (a quadratic for a moving observer).
* Doppler factor D = f_observer / f_source = (1 - M_o . r_hat) / (1 - M_s . r_hat) with the
  source velocity v e_x + Omega r e_psi and observer velocity v e_x ("with_hub") or 0, both
  relative to the air. A band of the observer at centre f is the source band at f / D (a
  one-third-octave band maps onto a band of the same relative width, so band levels carry over).
* Time average: a source interval d tau is heard over dt = d tau / D, so each station is
  weighted by (1/D_j) / sum_j (1/D_j) (the average over the reception window of that source's
  revolution; exactly the received time fraction for a periodic record).
* Convective amplification: the BPM directivity functions D_h, D_l (eqs. B1, B2) at the
  retarded angles in the section's frame with M = U / c0 and M_c = 0.8 M (the report's value).
* Section frame (the report's fig. B3): x_e along the chord from leading to trailing edge,
  -(cos theta e_psi + sin theta e_x) with the pitch theta = alpha + phi from the rotor plane;
  y_e = e_r along the span; z_e = x_e x y_e. theta_e is the angle from x_e to R, Phi_e the
  angle from y_e to R's projection on the y_e-z_e plane.
* Section flow: U = W, the BEMT's induced relative speed, recovered exactly from the loads
  W = sqrt(2 |F'| / (rho c |C|)) with |F'| = sqrt(Np^2 + Tp^2) and |C| = sqrt(cl^2 + cd^2)
  (Np = cn q c, Tp = ct q c is a rotation of (cl, cd) q c). alpha* = alpha - alpha_0, with
  alpha_0 the section's zero-lift angle: BPM's correlations are for the symmetric NACA 0012,
  whose alpha* is the angle from the zero-lift line, so a cambered section enters with its angle
  from its own zero-lift line. Span L = dradii; nu = mu / rho.
* Tip vortex (optional): at the outermost element, alpha_TIP = |alpha*| there.

Derivatives: the per-element section quantities (boundary layer, levels, peak frequencies,
shape parameters) are forward-mode duals seeded with the component inputs; the observer
geometry's per-source gradients (of ln amp + ln w and log10 D) are hand-derived
(:func:`observer_geometry_gradients`, checked against duals of :func:`observer_geometry`);
band levels contribute through the explicit shape derivatives of
:func:`propnoise.broadband.bpm.band_mean_squares`, contracted over blades and stations by one
batched matrix product.

Cost: the band stage (per source and band, a few dozen whole-array operations per mechanism)
dominates. A derivative call may continue from the forward call just before it at the same
inputs (``state``: the band values and the shapes' setup are not evaluated again), and a
component keeps its large band arrays between calls (``workspace``), which spares the page
faults of fresh memory on every iteration.
"""

import numpy as np

from propnoise._dual import cos, sin
from propnoise.errors import InputRangeError, check_bound

from . import _ops as o
from .bpm import (
    ALPHA_STAR_MAX_DEG,
    LEVEL_TO_LN,
    _in_place,
    band_mean_squares,
    check_trailing_edge_angle,
    source_mechanisms,
    tip_mechanism,
    warn_low_reynolds,
    warn_near_field,
)

#: Station inputs (num_nodes, num_radial), node inputs (num_nodes,), observer coordinates.
STATION_INPUTS = ("radii", "dradii", "chord", "alpha", "phi", "Np", "Tp", "cl", "cd")
NODE_INPUTS = ("omega", "v", "c0", "rho", "mu")
OBSERVER_INPUTS = ("observer_x", "observer_y", "observer_z")
SEEDS = STATION_INPUTS + NODE_INPUTS + OBSERVER_INPUTS


def _tip_slice(x):
    """The outermost element of a per-source array or dual (element axis -2)."""
    if isinstance(x, o.Dual):
        return o.Dual(x.v[..., -1:, :], x.g[..., -1:, :])
    return np.asarray(x)[..., -1:, :]


def _contract_sources(coef, grad):
    """sum over blades and stations of coef (nn, no, B, N, ne, nb) x grad (k, ...B, N, ne, 1):
    (k, nn, no, ne, nb), as one batched matrix product over (node, observer, element)."""
    nn, no, B, N, ne, nb = coef.shape
    k = grad.shape[0]
    g = np.broadcast_to(grad, (k, nn, no, B, N, ne, 1)).reshape(k, nn, no, B * N, ne)
    c = coef.reshape(nn, no, B * N, ne, nb)
    # (nn, no, ne, k, S) @ (nn, no, ne, S, nb) -> (nn, no, ne, k, nb)
    out = np.matmul(g.transpose(1, 2, 4, 0, 3), c.transpose(0, 1, 3, 2, 4))
    return out.transpose(3, 0, 1, 2, 4)


def _accumulate(acc, i, x):
    """acc[i] += x, taking ``x`` over (no copy) as the first term: ``x`` is not used after."""
    acc[i] = x if np.isscalar(acc[i]) else _in_place(np.add, acc[i], x)


def _sum_stations(x):
    """Sum over the station axis (axis 3 of the source layout), keeping it."""
    if isinstance(x, o.Dual):
        return o.Dual(x.v.sum(axis=3, keepdims=True), x.g.sum(axis=4, keepdims=True))
    return x.sum(axis=3, keepdims=True)


def _rotor_inputs_ok(inputs, zero_lift_alpha):
    """True when every check of :func:`check_rotor_inputs` passes (a few whole-array tests)."""
    with np.errstate(invalid="ignore"):
        geometry = np.real(np.array([inputs[n] for n in ("radii", "dradii", "chord")]))
        others = np.real(np.array([inputs[n] for n in ("alpha", "phi", "Np", "Tp", "cl", "cd")]))
        node = np.real(np.array([inputs[n] for n in ("omega", "c0", "rho", "mu")]))
        v = np.real(np.asarray(inputs["v"]))
        obs = np.real(np.asarray(inputs["observer_position"]))
        ok = (geometry.min() > 0.0 and node.min() > 0.0 and v.min() >= 0.0
              and np.isfinite(geometry.max() + others.sum() + node.max() + v.max() + obs.sum()))
        if not ok:
            return False
        alpha_star = np.abs(others[0] - zero_lift_alpha).max()
        loads = np.hypot(others[2], others[3]).min()
        if not (alpha_star <= np.deg2rad(ALPHA_STAR_MAX_DEG) and loads > 0.0):
            return False
        W, source, c0 = _subsonic_speeds(inputs)
    return bool(np.all(W < c0) and np.all(source < c0))


def _subsonic_speeds(inputs):
    """Section speed W from the loads, the element's speed through the air
    sqrt(v^2 + (Omega r)^2) (nn, nr), and c0 (nn, 1), real parts."""
    x = {k: np.real(np.asarray(inputs[k])) for k in ("Np", "Tp", "cl", "cd", "chord", "radii")}
    rho, c0, omega, v = (np.real(np.asarray(inputs[k]))[:, None]
                         for k in ("rho", "c0", "omega", "v"))
    with np.errstate(divide="ignore", invalid="ignore"):
        W = np.sqrt(2.0 * np.hypot(x["Np"], x["Tp"]) / (rho * x["chord"]
                                                         * np.hypot(x["cl"], x["cd"])))
    return W, np.hypot(v, omega * x["radii"]), c0


def check_subsonic(W, source, c0, where="", axes=("node", "station")):
    """InputRangeError unless the section speed ``W`` (from the loads) and the blade element's
    speed through the air ``source`` are below the speed of sound ``c0`` (broadcast shapes):
    BPM is a subsonic model, and a supersonic element makes the Doppler factor change sign."""
    pre = f"{where}: " if where else ""
    for value, what, names in (
            (W, "the section speed W = sqrt(2 |(Np, Tp)| / (rho chord |(cl, cd)|)) recovered "
                "from the loads", "'Np', 'Tp', 'cl', 'cd', 'chord', 'rho'"),
            (source, "the blade element's speed through the air (rotation and flight)",
             "'omega', 'radii' and the flight speed")):
        bad = ~(value < c0)
        if np.any(bad):
            idx = tuple(int(i) for i in np.argwhere(bad)[0])
            at = ", ".join(f"{a} {i}" for a, i in zip(axes, idx, strict=True))
            got = np.broadcast_to(value, bad.shape)[idx]
            sound = np.broadcast_to(c0, bad.shape)[idx]
            raise InputRangeError(f"{pre}{what} must be below the speed of sound c0 (BPM is a "
                                  f"subsonic model); got {got:.6g} m/s >= c0 = {sound:.6g} m/s "
                                  f"at {at} (inputs {names})")


def check_rotor_inputs(inputs, zero_lift_alpha=0.0, where=""):
    """Clear errors for bad rotor inputs (InputRangeError naming the input and the index).

    Inputs with ``hub_velocity_rotor`` (the incidence model) are checked by
    :func:`propnoise.broadband.rotor_incidence.check_incidence_inputs`."""
    if "hub_velocity_rotor" in inputs:
        from .rotor_incidence import check_incidence_inputs
        return check_incidence_inputs(inputs, zero_lift_alpha, where)
    if _rotor_inputs_ok(inputs, zero_lift_alpha):
        return
    ax2 = ("node", "station")
    for name in ("radii", "dradii", "chord"):
        check_bound(name, inputs[name], lower=0.0, units="m", where=where, axes=ax2)
    for name in ("alpha", "phi", "Np", "Tp", "cl", "cd"):
        check_bound(name, inputs[name], where=where, axes=ax2)
    for name, units in (("omega", "rad/s"), ("c0", "m/s"), ("rho", "kg/m**3"), ("mu", "Pa*s")):
        check_bound(name, inputs[name], lower=0.0, units=units, where=where, axes=("node",))
    check_bound("v", inputs["v"], lower=0.0, lower_inclusive=True, units="m/s", where=where,
                axes=("node",))
    check_bound("observer_position", inputs["observer_position"], where=where,
                axes=("node", "observer", "coordinate"))
    check_sections(inputs, zero_lift_alpha, f"{where}: ", ax2)
    check_subsonic(*_subsonic_speeds(inputs), where=where)


def check_sections(inputs, zero_lift_alpha, prefix, axes):
    """alpha* within the BPM correlations' range and a non-vanishing section load (Np, Tp),
    else :class:`InputRangeError` (``prefix`` starts the message; ``axes`` names the index
    axes of the section arrays, e.g. ("node", "station"))."""
    def at(mask):
        idx = tuple(int(i) for i in np.argwhere(mask)[0])
        return idx, ", ".join(f"{name} {i}" for name, i in zip(axes, idx, strict=True))

    alpha_star = np.real(np.asarray(inputs["alpha"])) - zero_lift_alpha
    bad = np.abs(alpha_star) > np.deg2rad(ALPHA_STAR_MAX_DEG)
    if np.any(bad):
        idx, where = at(bad)
        raise InputRangeError(
            f"{prefix}alpha* = alpha - zero_lift_alpha must be within +-{ALPHA_STAR_MAX_DEG} "
            f"deg (the range of the BPM boundary-layer correlations); got "
            f"{np.rad2deg(alpha_star[idx]):.4g} deg at {where} (input 'alpha')")
    loads = np.hypot(np.real(inputs["Np"]), np.real(inputs["Tp"]))
    if np.any(loads <= 0.0):
        raise InputRangeError(f"{prefix}the section load (Np, Tp) must not vanish (it sets the "
                              f"inflow speed W); got Np = Tp = 0 at {at(loads <= 0.0)[1]}")


def warn_rotor_range(inputs, where="rotor_broadband"):
    """:class:`propnoise.errors.ModelRangeWarning` (at most one of each kind) where the rotor's
    sections are outside the BPM model's range but still computable:

    * a chord Reynolds number W c / nu below :data:`propnoise.broadband.bpm.REYNOLDS_MIN_DATA`
      (4e4, the smallest of the report's data), W the section speed from the loads;
    * an observer (at t = 0) closer to an element's circle of revolution than
      `propnoise.broadband.bpm.FAR_FIELD_CHORDS` (2) of that element's chords: its
      distance sqrt(x^2 + (rho - r)^2), rho = sqrt(y^2 + z^2), bounds the emission distance of
      every station of that element from below (hub at the origin), and BPM is a far-field
      model (its data were taken at >= 2 chords).

    Inputs with ``hub_velocity_rotor``: see
    :func:`propnoise.broadband.rotor_incidence.warn_incidence_range`.
    """
    if "hub_velocity_rotor" in inputs:
        from .rotor_incidence import warn_incidence_range
        return warn_incidence_range(inputs, where)
    x = {k: np.real(np.asarray(inputs[k])) for k in STATION_INPUTS}
    x.update({k: np.real(np.asarray(inputs[k]))[:, None] for k in NODE_INPUTS})
    with np.errstate(divide="ignore", invalid="ignore"):
        sec = section_flow(x)
        rc = sec["U"] * x["chord"] * x["rho"] / x["mu"]
    warn_low_reynolds(rc, "W chord / nu", where, axes=("node", "station"))
    obs = np.real(np.asarray(inputs["observer_position"]))  # (nn, no, 3)
    rho_o = np.hypot(obs[..., 1], obs[..., 2])[..., None]  # (nn, no, 1)
    ring = np.hypot(obs[..., 0][..., None], rho_o - x["radii"][:, None, :])  # (nn, no, nr)
    warn_near_field(ring / x["chord"][:, None, :],
                    "distance from 'observer_position' to the blade element's circle / chord",
                    where, axes=("node", "observer", "station"))


def section_flow(x, zero_lift_alpha=0.0):
    """Per-element BPM section inputs from the component inputs (arrays or duals).

    Returns ``U`` = W from the loads, ``theta`` = alpha + phi (pitch), ``alpha_deg`` = |alpha*|
    [deg], ``chord``, ``span`` (= dradii), ``c0``, ``nu`` = mu / rho.
    """
    load = o.sqrt(x["Np"] * x["Np"] + x["Tp"] * x["Tp"])
    coef = o.sqrt(x["cl"] * x["cl"] + x["cd"] * x["cd"])
    U = o.sqrt(2.0 * load / (x["rho"] * x["chord"] * coef))
    alpha_star = x["alpha"] - zero_lift_alpha
    return dict(U=U, theta=x["alpha"] + x["phi"],
                alpha_deg=o.absolute(alpha_star * (180.0 / np.pi)), chord=x["chord"],
                span=x["dradii"], c0=x["c0"], nu=x["mu"] / x["rho"])


#: Inputs of the observer geometry (per source), in the order of its own derivative seeds.
GEOMETRY_SEEDS = ("radii", "theta", "U", "omega", "v", "c0") + OBSERVER_INPUTS


def observer_geometry(g, num_blades, num_azimuths, observer_motion, keep=None):
    """Directivity over r_e^2, Doppler factor and time weight of every source.

    ``g`` holds :data:`GEOMETRY_SEEDS` (arrays or duals): ``radii``, ``theta`` (pitch),
    ``U`` per element (nn, 1, 1, 1, nr, 1); ``omega``, ``v``, ``c0`` per node; the observer
    coordinates (nn, no, 1, 1, 1, 1). Sources are (nn, no, B, N, nr, 1). Returns ``amp_h``,
    ``amp_l`` (D_h / r_e^2, D_l / r_e^2), ``log_doppler`` (log10 D) and ``weight``. ``keep``
    (a dict, optional) receives the intermediate quantities (for
    :func:`observer_geometry_gradients`).
    """
    B, N = num_blades, num_azimuths
    k = np.arange(B).reshape(1, 1, B, 1, 1, 1)
    j = np.arange(N).reshape(1, 1, 1, N, 1, 1)
    psi = 2.0 * np.pi * (j / N + k / B)
    cp, sp = np.cos(psi), np.sin(psi)
    r, omega, v, c0 = g["radii"], g["omega"], g["v"], g["c0"]
    dy = g["observer_y"] - r * cp
    dz = g["observer_z"] - r * sp
    if observer_motion == "with_hub":
        dx = g["observer_x"] + 0.0 * dy
        a = c0 * c0 - v * v
        d2 = dx * dx + dy * dy + dz * dz
        root = o.sqrt(v * v * dx * dx + a * d2)
        sigma = (v * dx + root) / a
        rx = dx + v * sigma
        dist = c0 * sigma
    else:
        tau = (2.0 * np.pi / N) * j / omega
        rx = g["observer_x"] - v * tau
        dist = o.sqrt(rx * rx + dy * dy + dz * dz)
    # Components of R in the element's cylindrical basis (e_x, e_r, e_psi).
    r_r = dy * cp + dz * sp
    r_p = -dy * sp + dz * cp
    inv_kd = 1.0 / (c0 * dist)
    m_s = (v * rx + omega * r * r_p) * inv_kd
    if observer_motion == "with_hub":
        m_o = v * rx * inv_kd
        doppler = (1.0 - m_o) / (1.0 - m_s)
    else:
        doppler = 1.0 / (1.0 - m_s)
    ct, st = cos(g["theta"]), sin(g["theta"])
    r_xe = -(ct * r_p + st * rx)
    r_ze = -st * r_p + ct * rx
    cos_te = r_xe / dist
    hyp = r_r * r_r + r_ze * r_ze
    sin2_phi = r_ze * r_ze / hyp
    M = g["U"] / c0
    conv = 1.0 + M * cos_te
    gfac = 1.0 + 0.2 * M * cos_te
    d_h = (1.0 - cos_te) * sin2_phi / (conv * gfac * gfac)
    conv2 = conv * conv
    d_l = (1.0 - cos_te * cos_te) * sin2_phi / (conv2 * conv2)
    inv_r2 = 1.0 / (dist * dist)
    inv_doppler = 1.0 / doppler
    weight = inv_doppler / _sum_stations(inv_doppler)
    out = dict(amp_h=d_h * inv_r2, amp_l=d_l * inv_r2, log_doppler=o.log10(doppler),
               weight=weight)
    if keep is not None:
        keep.update({name: value for name, value in locals().items()
                     if name not in ("g", "keep", "out")})
    return out


def observer_geometry_gradients(g, num_blades, num_azimuths, observer_motion, forward=None):
    """Values of :func:`observer_geometry` and the per-source gradients the band stage needs.

    ``g`` holds plain :data:`GEOMETRY_SEEDS` arrays. Returns ``(geo, grads)``: ``geo`` as from
    :func:`observer_geometry`; ``grads`` three arrays (len(GEOMETRY_SEEDS),) + source shape, the
    gradients of ln(amp_h) + ln(weight), ln(amp_l) + ln(weight) and log10(Doppler factor)
    (0 where an amplitude vanishes: its sources radiate nothing). ``forward``: the ``(geo,
    intermediates)`` of an :func:`observer_geometry` call at the same inputs, if at hand.

    Hand-derived reverse mode over the intermediates of :func:`observer_geometry`, for the
    three per-source outputs ln amp_h, ln amp_l and ln D at once (each adjoint below has a
    leading axis of 3):

    * ln amp_h = ln(1 - C) + ln sin^2 Phi - ln(1 + M C) - 2 ln(1 + 0.2 M C) - 2 ln dist,
      ln amp_l = ln(1 - C^2) + ln sin^2 Phi - 4 ln(1 + M C) - 2 ln dist, with C = r_xe / dist,
      sin^2 Phi = r_ze^2 / (r_r^2 + r_ze^2), M = U / c0;
    * ln D = ln(1 - m_o) - ln(1 - m_s), m_s = (v rx + Omega r r_psi) / (c0 dist),
      m_o = v rx / (c0 dist) (with_hub; 0 when stationary);
    * r_xe = -(cos th r_psi + sin th rx), r_ze = -sin th r_psi + cos th rx; r_r, r_psi the
      radial and azimuthal components of (dx, dy, dz) = x_o - (0, r cos psi, r sin psi);
    * with_hub: sigma solves A sigma^2 - 2 v dx sigma - |d|^2 = 0 (A = c0^2 - v^2), so
      d sigma = (rx d dx + dy d dy + dz d dz + sigma rx d v - c0 sigma^2 d c0) / Q with
      Q = A sigma - v dx; rx = dx + v sigma, dist = c0 sigma. stationary: rx = x_o - v tau,
      tau = 2 pi j / (N Omega), dist = |(rx, dy, dz)|;
    * ln w = -ln D - ln sum_j (1 / D_j), so d ln w = -d ln D + sum_j w_j d ln D_j.
    """
    if forward is None:
        x = {}
        geo = observer_geometry(g, num_blades, num_azimuths, observer_motion, keep=x)
    else:
        geo, x = forward
    cp, sp, r, omega, v, c0 = (x[n] for n in ("cp", "sp", "r", "omega", "v", "c0"))
    dy, dz, rx, dist, r_r, r_p = (x[n] for n in ("dy", "dz", "rx", "dist", "r_r", "r_p"))
    ct, st, r_xe, r_ze, cos_te = (x[n] for n in ("ct", "st", "r_xe", "r_ze", "cos_te"))
    inv_kd, m_s, hyp, M, conv, gfac = (x[n] for n in ("inv_kd", "m_s", "hyp", "M", "conv",
                                                      "gfac"))
    amp_h, amp_l, weight = geo["amp_h"], geo["amp_l"], geo["weight"]
    shape = np.broadcast_shapes(np.shape(amp_h), np.shape(weight))
    zero = np.zeros((3,) + shape, dtype=np.result_type(amp_h, weight, float))
    inv_dist = 1.0 / dist
    with np.errstate(divide="ignore", invalid="ignore"):
        # Adjoints of the three outputs (h, l, D) with respect to the top intermediates.
        bar_c = zero + np.stack(np.broadcast_arrays(
            -1.0 / (1.0 - cos_te) - M / conv - 0.4 * M / gfac,
            -2.0 * cos_te / (1.0 - cos_te * cos_te) - 4.0 * M / conv, 0.0 * cos_te))
        bar_m = zero + np.stack(np.broadcast_arrays(
            -cos_te / conv - 0.4 * cos_te / gfac, -4.0 * cos_te / conv, 0.0 * cos_te))
        on_amp = np.array([1.0, 1.0, 0.0]).reshape((3,) + (1,) * len(shape))
        bar_dist = on_amp * (-2.0 * inv_dist) + zero
        bar_ms = zero + np.stack(np.broadcast_arrays(0.0 * m_s, 0.0 * m_s, 1.0 / (1.0 - m_s)))
        if observer_motion == "with_hub":
            m_o = x["m_o"]
            bar_mo = zero + np.stack(np.broadcast_arrays(0.0 * m_o, 0.0 * m_o,
                                                         -1.0 / (1.0 - m_o)))
        # C = r_xe / dist; ln sin^2 Phi = 2 ln |r_ze| - ln(r_r^2 + r_ze^2); M = U / c0.
        bar_rxe = bar_c * inv_dist
        bar_dist = bar_dist - bar_c * (cos_te * inv_dist)
        # (where sin^2 Phi = 0 the amplitudes vanish and their gradients are masked below;
        # ln D must not see the infinite slope there)
        radiates = np.real(r_ze) != 0.0
        bar_rze = on_amp * np.where(radiates, 2.0 * r_r * r_r / (r_ze * hyp), 0.0)
        bar_rr = on_amp * np.where(radiates, -2.0 * r_r / hyp, 0.0)
    bar_U = bar_m / c0
    bar_c0 = -bar_m * (M / c0)
    # r_xe, r_ze -> r_psi, rx, theta.
    bar_rp = -ct * bar_rxe - st * bar_rze
    bar_rx = -st * bar_rxe + ct * bar_rze
    bar_theta = -r_ze * bar_rxe + r_xe * bar_rze
    # m_s (and m_o) -> v, rx, Omega, r, r_psi, kd = c0 dist.
    bar_v = bar_ms * (rx * inv_kd)
    bar_rx = bar_rx + bar_ms * (v * inv_kd)
    bar_omega = bar_ms * (r * r_p * inv_kd)
    bar_r = bar_ms * (omega * r_p * inv_kd)
    bar_rp = bar_rp + bar_ms * (omega * r * inv_kd)
    bar_kd = -bar_ms * (m_s * inv_kd)
    if observer_motion == "with_hub":
        bar_v = bar_v + bar_mo * (rx * inv_kd)
        bar_rx = bar_rx + bar_mo * (v * inv_kd)
        bar_kd = bar_kd - bar_mo * (m_o * inv_kd)
    bar_c0 = bar_c0 + bar_kd * dist
    bar_dist = bar_dist + bar_kd * c0
    # r_r, r_psi -> dy, dz.
    bar_dy = cp * bar_rr - sp * bar_rp
    bar_dz = sp * bar_rr + cp * bar_rp
    if observer_motion == "with_hub":
        sigma, inv_q = x["sigma"], 1.0 / x["root"]  # Q = A sigma - v dx = root
        bar_dx = bar_rx
        bar_v = bar_v + bar_rx * sigma
        bar_sigma = bar_rx * v + bar_dist * c0
        bar_c0 = bar_c0 + bar_dist * sigma
        q = bar_sigma * inv_q
        bar_dx = bar_dx + q * rx
        bar_dy = bar_dy + q * dy
        bar_dz = bar_dz + q * dz
        bar_v = bar_v + q * (sigma * rx)
        bar_c0 = bar_c0 - q * (c0 * sigma * sigma)
        bar_ox = bar_dx
    else:
        tau = x["tau"]
        q = bar_dist * inv_dist
        bar_rx = bar_rx + q * rx
        bar_dy = bar_dy + q * dy
        bar_dz = bar_dz + q * dz
        bar_ox = bar_rx
        bar_v = bar_v - bar_rx * tau
        bar_omega = bar_omega + bar_rx * (v * tau / omega)
    # dy = y_o - r cos psi, dz = z_o - r sin psi.
    bar_r = bar_r - cp * bar_dy - sp * bar_dz
    seeds = dict(radii=bar_r, theta=bar_theta, U=bar_U, omega=bar_omega, v=bar_v, c0=bar_c0,
                 observer_x=bar_ox, observer_y=bar_dy, observer_z=bar_dz)
    # (3, ng) + source shape: d (ln amp_h, ln amp_l, ln D) / d seeds
    full = np.stack([zero + seeds[name] for name in GEOMETRY_SEEDS], axis=1)
    lnd = full[2]
    ln_w = (weight * lnd).sum(axis=4, keepdims=True) - lnd  # station axis of the stack
    grads = []
    for i, amp in ((0, amp_h), (1, amp_l)):
        grad = full[i]
        on = np.real(amp) > 0.0
        if not on.all():
            grad = np.where(on, grad, 0.0)
        grads.append(grad + ln_w)
    grads.append(lnd / np.log(10.0))
    return geo, grads


def _seeded(values, names):
    """Duals of ``values[name]`` with one seed slot per name (gradient (len(names),) + shape)."""
    out = dict(values)
    for slot, name in enumerate(names):
        val = np.asarray(values[name])
        grad = np.zeros((len(names),) + val.shape, dtype=np.result_type(val, float))
        grad[slot] = 1.0
        out[name] = o.Dual(val, grad)
    return out


def _layout(inputs, seeded=False):
    """Component inputs in the source layout, as arrays or as duals seeded per :data:`SEEDS`."""
    nn, nr = np.shape(inputs["radii"])
    obs = np.asarray(inputs["observer_position"])
    no = obs.shape[1]
    out = {}
    for name in STATION_INPUTS:
        out[name] = np.asarray(inputs[name]).reshape(nn, 1, 1, 1, nr, 1)
    for name in NODE_INPUTS:
        out[name] = np.asarray(inputs[name]).reshape(nn, 1, 1, 1, 1, 1)
    for i, name in enumerate(OBSERVER_INPUTS):
        out[name] = obs[..., i].reshape(nn, no, 1, 1, 1, 1)
    return _seeded(out, SEEDS) if seeded else out


#: Source-bands (blades x stations x elements x bands) per block of work: a (node, observer)
#: pair of the X-57 case has 43 200, so a block holds about six of them; larger problems are
#: done block by block, which bounds the memory (a few tens of MB) whatever their size.
CHUNK_SOURCE_BANDS = 2 ** 18


def rotor_broadband(inputs, frequencies, *, num_blades, num_azimuths, state=None,
                    workspace=None, warn=True, keep_blocks=False, **kwargs):
    """Time-averaged band mean squares [Pa^2] of the rotor at each node and observer.

    Chunked front end of :func:`_rotor_broadband_block` (same arguments and results): blocks of
    nodes and observers of at most :data:`CHUNK_SOURCE_BANDS` source-bands each.

    ``psi_deg`` (trailing-edge solid angle, deg) must lie in 0 ... 14 deg (ValueError; see
    :data:`propnoise.broadband.bpm.PSI_MAX_DEG`), ``h`` >= 0. With ``warn`` (default),
    :func:`warn_rotor_range` flags low Reynolds numbers and near-field observers.

    ``state`` (a list, optional) lets a derivative call reuse the band values of the forward
    call just before it at the same inputs: a call without derivatives fills it, the next call
    with derivatives consumes it (the caller checks the inputs are unchanged). Only a problem
    that fits in one block is kept (at most a few times :data:`CHUNK_SOURCE_BANDS` values per
    mechanism, some tens of MB); larger ones are evaluated again, block by block, unless
    ``keep_blocks`` is true: then every block's forward state is kept (memory of the order of
    the derivative data itself, so a caller asks for it only once derivatives are wanted, as an
    optimizer's run_model / compute_totals pairs do; a map that asks none keeps nothing).

    ``workspace`` (a :class:`propnoise.broadband._ops.Workspace`, optional) keeps the large
    band arrays of a one-block problem between calls (same bound); larger problems allocate.

    Propeller at incidence: when ``inputs`` holds ``hub_velocity_rotor`` (num_nodes, 3) [m/s]
    (in place of ``v``) and ``alpha``, ``phi``, ``Np``, ``Tp``, ``cl``, ``cd`` of shape
    (num_nodes, num_bemt_azimuths, num_radial) (the BEMT's azimuths), the section state of
    each source station is interpolated in azimuth and the hub's in-plane velocity enters the
    kinematics (:mod:`propnoise.broadband.rotor_incidence`; ``num_azimuths`` is still the
    number of source-time stations). The derivatives then come as the keys ``"station"``
    (radii, dradii, chord), ``"azimuth"``, ``"node"`` (omega, c0, rho, mu), ``"hub"`` and
    ``"observer"`` of :func:`propnoise.broadband.rotor_incidence.rotor_broadband_incidence_block`.
    """
    psi_deg = kwargs.get("psi_deg", 14.0)
    check_trailing_edge_angle(np.deg2rad(psi_deg), "psi_deg", "rotor_broadband", ValueError,
                              hint=False)
    h = kwargs.get("h", 0.0)
    if not (np.isfinite(h) and h >= 0.0):
        raise ValueError(f"rotor_broadband: 'h' (trailing-edge thickness) must be >= 0 m; "
                         f"got {h!r}")
    if warn:
        warn_rotor_range(inputs)
    if state is not None and not kwargs.get("with_derivatives", False):
        state.clear()
    nn = np.shape(inputs["radii"])[0]
    no = np.shape(inputs["observer_position"])[1]
    per_pair = num_blades * num_azimuths * np.shape(inputs["radii"])[1] * np.size(frequencies)
    pairs = max(1, CHUNK_SOURCE_BANDS // per_pair)
    block = _rotor_broadband_block
    if "hub_velocity_rotor" in inputs:
        from .rotor_incidence import rotor_broadband_incidence_block as block
    if nn * no <= pairs:
        return block(inputs, frequencies, num_blades=num_blades,
                                      num_azimuths=num_azimuths, state=state,
                                      workspace=workspace, **kwargs)
    obs_step = min(no, pairs)
    node_step = max(1, pairs // no)
    with_derivatives = kwargs.get("with_derivatives", False)
    # per-block forward states (keep_blocks): filled by a call without derivatives, consumed
    # (once, in the same block order) by the derivative call that follows at the same inputs
    kept = state[0]["blocks"] if (state and with_derivatives and "blocks" in state[0]) else None
    kept = iter(kept) if kept is not None else None
    fresh = [] if (keep_blocks and state is not None and not with_derivatives) else None
    blocks = []
    for n0 in range(0, nn, node_step):
        nodes = slice(n0, min(nn, n0 + node_step))
        row = []
        for o0 in range(0, no, obs_step):
            sub = {k: np.asarray(v)[nodes] for k, v in inputs.items()}
            sub["observer_position"] = sub["observer_position"][:, o0:o0 + obs_step]
            sub_state = None
            if kept is not None:
                sub_state = next(kept)
            elif fresh is not None:
                sub_state = []
                fresh.append(sub_state)
            row.append(block(sub, frequencies, num_blades=num_blades,
                             num_azimuths=num_azimuths, state=sub_state, **kwargs))
        blocks.append(row)
    if fresh is not None:
        state.clear()
        state.append({"blocks": fresh})
    elif state and with_derivatives:
        state.clear()  # used once
    if not with_derivatives:
        return np.concatenate([np.concatenate(r, axis=1) for r in blocks], axis=0)
    ms = np.concatenate([np.concatenate([b[0] for b in r], axis=1) for r in blocks], axis=0)
    jac = {key: np.concatenate([np.concatenate([b[1][key] for b in r], axis=2) for r in blocks],
                               axis=1) for key in blocks[0][0][1]}
    return ms, jac


def _band_arguments(geometry, el):
    """The observer-geometry arguments of :func:`propnoise.broadband.bpm.band_mean_squares`
    (``geometry`` = plain amp_h, amp_l, log_doppler, ln(time weight)) for elements ``el``."""
    amp_h, amp_l, log_d, ln_w = geometry
    return dict(amp_h=amp_h[..., el, :], amp_l=amp_l[..., el, :],
                log_doppler=log_d[..., el, :], log_scale=ln_w[..., el, :])


def _forward_total(parts, log_f, geometry, works, state=None):
    """The forward pass: band mean squares of every mechanism of ``parts`` ((mechanisms,
    element slice) pairs) summed over blades, azimuths and stations, (nn, no, nb). With
    ``state`` (a list) each mechanism's forward state is appended for the derivative pass."""
    total = 0.0
    next_mech = 0
    for group, el in parts:
        g_args = _band_arguments(geometry, el)
        for m in group:
            st = None if state is None else {}
            total = total + band_mean_squares(m, log_f, state=st, work=works(next_mech),
                                              **g_args).sum(axis=(2, 3, 4))
            next_mech += 1
            if state is not None:
                state.append(st)
    return total


def _rotor_broadband_block(inputs, frequencies, *, num_blades, num_azimuths,
                           observer_motion="with_hub", boundary_layer="untripped", h=0.0,
                           psi_deg=14.0, tip=None, zero_lift_alpha=0.0, with_derivatives=False,
                           state=None, workspace=None):
    """Time-averaged band mean squares [Pa^2] of the rotor at each node and observer.

    Parameters
    ----------
    inputs : dict of arrays
        ``radii``, ``dradii``, ``chord`` [m], ``alpha``, ``phi`` [rad], ``Np``, ``Tp`` [N/m],
        ``cl``, ``cd`` (num_nodes, num_radial); ``omega`` [rad/s], ``v``, ``c0`` [m/s], ``rho``
        [kg/m^3], ``mu`` [Pa s] (num_nodes,); ``observer_position`` (num_nodes, num_observers, 3)
        [m].
    frequencies : array (nb,) [Hz], observer band centres.

    Returns
    -------
    ms : array (num_nodes, num_observers, nb)
        Sum over mechanisms, elements, blades; time average over a revolution.
    jac : dict (only with ``with_derivatives``)
        ``"station"``: (9, nn, no, nr, nb) d ms / d station input of element e (order
        :data:`STATION_INPUTS`); ``"node"``: (5, nn, no, nb); ``"observer"``: (3, nn, no, nb).

    The section quantities (boundary layer, levels, peak frequencies, shape parameters) depend
    on the element only; the observer geometry (directivity over r_e^2, Doppler factor, time
    weight) on the source. Both are duals; the band stage contracts its coefficients over
    blades and stations before meeting the geometry's gradients, so the cost is a few
    operations per (source, band).
    """
    log_f = np.log10(np.asarray(frequencies))
    x = _layout(inputs, seeded=with_derivatives)
    sec = section_flow(x, zero_lift_alpha)
    geo_in = {name: o.value(x[name]) for name in ("radii", "omega", "v", "c0") + OBSERVER_INPUTS}
    geo_in.update(theta=o.value(sec["theta"]), U=o.value(sec["U"]))
    # Symmetry: for an observer flying with the hub the geometry depends on the azimuth only;
    # when N is a multiple of B every blade runs through the same set of azimuths, so one blade
    # times B is exact (values and derivatives) and B times cheaper.
    factor = 1
    if observer_motion == "with_hub" and num_azimuths % num_blades == 0:
        factor, num_blades = num_blades, 1
    # A forward state (see band_mean_squares) starts with the geometry, then one entry per
    # mechanism: filled by a call without derivatives, used once by the next call with them.
    states = iter(state) if (state and with_derivatives) else None
    if with_derivatives:
        geo, geo_grads = observer_geometry_gradients(
            geo_in, num_blades, num_azimuths, observer_motion,
            forward=None if states is None else next(states)["geometry"])
    else:
        kept = None if state is None else {}
        geo = observer_geometry(geo_in, num_blades, num_azimuths, observer_motion, keep=kept)
        if state is not None:
            state.clear()
            state.append({"geometry": (geo, kept)})
    mechs = source_mechanisms(sec["U"], sec["alpha_deg"], sec["chord"], sec["span"], sec["c0"],
                              sec["nu"], 1.0, 1.0, boundary_layer=boundary_layer, h=h,
                              psi_deg=psi_deg)
    mechs = [m for name, m in mechs.items() if m is not None and name != "tip_vortex"]
    parts = [(mechs, slice(None))]
    if tip is not None:
        t = {k: _tip_slice(sec[k]) for k in ("U", "alpha_deg", "chord")}
        parts.append(([tip_mechanism(t["U"], t["alpha_deg"], t["chord"], sec["c0"], 1.0, tip)],
                      slice(-1, None)))
    w, amp_h, amp_l, log_d = (o.value(geo[k]) for k in ("weight", "amp_h", "amp_l",
                                                         "log_doppler"))
    # The time weight enters every band mean square as a factor: ln w joins the per-source
    # exponent, so the sums over blades and stations are plain sums.
    ln_w = np.log(w)
    # Scratch arrays per mechanism (the same ones in the forward and the derivative pass, so
    # that a forward state's arrays are the ones its derivative pass continues from).
    works = (lambda i: None) if workspace is None else workspace.part
    if not with_derivatives:
        return factor * _forward_total(parts, log_f, (amp_h, amp_l, log_d, ln_w), works, state)

    ns = len(SEEDS)
    nn, nr = np.shape(inputs["radii"])
    no = np.shape(inputs["observer_position"])[1]
    nb = log_f.size
    J = np.zeros((ns, nn, no, nr, nb), dtype=np.result_type(w, float))
    ng = len(GEOMETRY_SEEDS)
    G = np.zeros((ng, nn, no, nr, nb), dtype=J.dtype)  # d ms / d geometry seeds
    # Per-source gradients of what multiplies or shifts the band mean squares: ms is
    # proportional to amp w, so d ms = ms (d ln amp + d ln w) - k ms_su d log_doppler.
    geo_grads[2] = (-LEVEL_TO_LN) * geo_grads[2]
    total = 0.0
    k_ln = LEVEL_TO_LN
    next_mech = 0
    for group, el in parts:
        ne = nr if el == slice(None) else 1
        g_args = _band_arguments((amp_h, amp_l, log_d, ln_w), el)
        acc = [0.0, 0.0, 0.0]  # weighted ms with D_h, with D_l, and ms dS/du (per source-band)
        Jel = J[:, :, :, el, :]

        def element_term(source_sum, dual, scale, *, ne=ne):
            # d ms / d (per-element dual): the coefficient summed over blades and stations,
            # times the dual's gradient.
            g = np.broadcast_to(dual.g, (ns, nn, 1, 1, 1, ne, 1)).reshape(ns, nn, 1, ne, 1)
            return g * (scale * source_sum.sum(axis=(2, 3)))[None]

        for m in group:
            ms, ms_su, terms = band_mean_squares(
                m, log_f, with_derivatives=True, state=None if states is None else next(states),
                work=works(next_mech), **g_args)
            next_mech += 1
            s_ms = ms.sum(axis=(2, 3))
            total = total + s_ms.sum(axis=2)
            if isinstance(m.level, o.Dual):
                g = np.broadcast_to(m.level.g, (ns, nn, 1, 1, 1, ne, 1)).reshape(ns, nn, 1, ne, 1)
                Jel += g * (k_ln * s_ms)[None]
            if isinstance(m.log_peak, o.Dual):
                Jel += element_term(ms_su, m.log_peak, -k_ln)
            for coef, dual in terms:
                Jel += element_term(coef, dual, k_ln)
            low = m.low_directivity
            if np.any(low):
                _accumulate(acc, 1, np.where(low, ms, 0.0))
                _accumulate(acc, 0, np.where(low, 0.0, ms))
            else:
                _accumulate(acc, 0, ms)
            _accumulate(acc, 2, ms_su)
        Gel = G[:, :, :, el, :]
        for coef, grad in zip(acc, geo_grads, strict=True):
            if not np.isscalar(coef):
                Gel += _contract_sources(coef, grad[..., el, :])
    if state:
        state.clear()  # used once: the derivative pass above wrote into its arrays
    # Geometry seeds -> component inputs: theta = alpha + phi; U from the loads (its 17-seed
    # gradient per element); the rest are inputs themselves.
    slot = {name: i for i, name in enumerate(SEEDS)}
    for name in ("radii", "omega", "v", "c0") + OBSERVER_INPUTS:
        J[slot[name]] += G[GEOMETRY_SEEDS.index(name)]
    g_theta = G[GEOMETRY_SEEDS.index("theta")]
    J[slot["alpha"]] += g_theta
    J[slot["phi"]] += g_theta
    dU = np.broadcast_to(sec["U"].g, (ns, nn, 1, 1, 1, nr, 1)).reshape(ns, nn, 1, nr, 1)
    J += dU * G[GEOMETRY_SEEDS.index("U")][None]
    if factor != 1:
        total = factor * total
        J *= factor
    n_st = len(STATION_INPUTS)
    n_nd = len(NODE_INPUTS)
    jac = {"station": J[:n_st], "node": J[n_st:n_st + n_nd].sum(axis=3),
           "observer": J[n_st + n_nd:].sum(axis=3)}
    return total, jac


__all__ = ["STATION_INPUTS", "NODE_INPUTS", "SEEDS", "GEOMETRY_SEEDS", "CHUNK_SOURCE_BANDS",
           "rotor_broadband", "section_flow", "observer_geometry",
           "check_rotor_inputs", "check_subsonic", "warn_rotor_range"]
