"""Quasi-steady acoustic pressure of a straight-flying rotor at (image) observers, by chunks.

The physics is the compact F1A of :mod:`propnoise.acoustics.f1a_kernels` for an observer that
keeps a fixed position relative to the hub (the kernels' "with_hub" motion; see
:mod:`propnoise.flyover.frame` for why the received record of a ground observer is evaluated
so): this module only lays out the sources of each chunk, calls ``solve_emission_times``,
``monopole_kernel`` and ``dipole_kernel``, and chains their derivatives to the inputs with the
implicit-function theorem of the retarded-time equation ``G = s - tau - |w(s, tau)|/c0 = 0``
(``dtau/dtheta = (dG/dtheta) / (1 - M_r)``).

Work is done on chunks of (node, observer) pairs holding at most ``chunk_sources`` sources
(pair x path x time x blade x element), so the memory of a map of any size is the outputs plus
one chunk of temporaries.

Inputs per pair and path: F1A observer times ``t`` (nn, no, ns, nt) [s] (node time = 0) and
observer positions relative to the hub ``X`` (nn, no, ns, 3) [m] (ns = 1, or 2 with the ground
image);
per node: radii, dradii, section_area, Np, Tp (nn, nr) and omega, speed, c0, rho (nn,).
Output: ``p`` (nn, no, ns, nt) [Pa] per path.

General kinematics and azimuth-varying loads (issue 19): :func:`ground_pressure_general` is
the same chunked evaluation for a hub moving at any ``hub_velocity_rotor`` H (nn, 3) in rotor
axes and loads Np, Tp (nn, N, nr) at the blade azimuths ``psi_j = 2 pi j / N``. Its physics is
the public API of :mod:`propnoise.acoustics.unsteady_kernels` (``solve_emission_times_hub``,
``source_vectors``, ``load_coefficients``/``loads_at`` (trigonometric interpolation),
``element_force``, ``monopole_general``/``dipole_general`` and their dot-product partials
chained by ``source_partials``); this module adds only the chunk layout and the same
implicit-function chain through the emission time.
"""

import numpy as np

from propnoise.acoustics.f1a_kernels import (
    blade_phases,
    dipole_kernel,
    monopole_kernel,
    solve_emission_times,
)
from propnoise.acoustics.unsteady_kernels import (
    HubSourceSet,
    azimuth_coefficient_matrix,
    dipole_dots_partials,
    dipole_general,
    element_force,
    hub_tip_mach,
    load_coefficients,
    loads_at,
    monopole_dots_partials,
    monopole_general,
    solve_emission_times_hub,
    source_dots,
    source_partials,
    source_vectors,
)
from propnoise.errors import InputRangeError

#: Default number of sources per chunk (64 kB per temporary array; the fastest of 4096..65536
#: on the design-size benchmark, and it keeps the temporaries in cache).
CHUNK_SOURCES = 8192

ELEMENT_INPUTS = ("radii", "dradii", "section_area", "Np", "Tp")
NODE_INPUTS = ("omega", "speed", "c0", "rho")
#: ground_pressure_general: element inputs (nn, nr), azimuth loads (nn, N, nr), node inputs
GENERAL_ELEMENT_INPUTS = ("radii", "dradii", "section_area")
GENERAL_LOAD_INPUTS = ("Np", "Tp")
GENERAL_NODE_INPUTS = ("omega", "c0", "rho")


def check_sources(radii, dradii, omega, speed, c0, X, where=""):
    """Subsonic helical tip and every (image) observer outside the rotor disk radius."""
    tip = np.max(np.real(np.asarray(radii) + 0.5 * np.asarray(dradii)), axis=1)
    mach = np.sqrt(np.real(speed) ** 2 + (np.real(omega) * tip) ** 2) / np.real(c0)
    if np.any(mach >= 1.0):
        n = int(np.argmax(mach >= 1.0))
        raise InputRangeError(
            f"{where}: helical tip Mach number sqrt(|hub_velocity|**2 + (omega Rtip)**2)/c0 "
            f"must be < 1; got {mach[n]:.6g} at node {n} (omega = {np.real(omega)[n]:.6g} "
            f"rad/s, |hub_velocity| = {np.real(speed)[n]:.6g} m/s, Rtip = {tip[n]:.6g} m): "
            "supersonic tips are outside the compact F1A")
    _check_outside_disk(X, tip, where)


def _check_outside_disk(X, tip, where):
    """Every observer and ground image (X: (nn, no, ns, 3) from the hub) farther from the hub
    than the tip radius ``tip`` (nn,), else :class:`InputRangeError`."""
    dist = np.sqrt(np.sum(np.real(X) ** 2, axis=-1))
    bad = dist <= tip[:, None, None]
    if np.any(bad):
        n, k, s = np.argwhere(bad)[0]
        path = "observer" if s == 0 else "ground image of observer"
        raise InputRangeError(
            f"{where}: 'observer_position' must be farther from the hub than the tip radius "
            f"({tip[n]:.6g} m); {path} {k} is {dist[n, k, s]:.6g} m from the hub at node {n}")


def check_sources_general(radii, dradii, omega, hub_velocity, c0, X, where=""):
    """:func:`check_sources` for a hub velocity H in rotor axes: the advancing tip subsonic,
    ``sqrt(V_x**2 + (|V_yz| + omega Rtip)**2) / c0 < 1``, and every (image) observer outside
    the rotor disk radius."""
    Hr = np.real(np.asarray(hub_velocity))
    if not np.all(np.isfinite(Hr)):
        n = int(np.argwhere(~np.isfinite(Hr))[0, 0])
        raise InputRangeError(f"{where}: 'hub_velocity_rotor' must be finite; got "
                              f"{Hr[n]} at node {n}")
    mach = hub_tip_mach(radii, omega, hub_velocity, c0, dradii)
    tip = np.max(np.real(np.asarray(radii) + 0.5 * np.asarray(dradii)), axis=1)
    if np.any(mach >= 1.0):
        n = int(np.argmax(mach >= 1.0))
        H = Hr[n]
        raise InputRangeError(
            f"{where}: the advancing blade tip's Mach number sqrt(V_x**2 + (|V_yz| + omega "
            f"Rtip)**2)/c0 must be < 1; got {mach[n]:.6g} at node {n} (omega = "
            f"{np.real(omega)[n]:.6g} rad/s, hub_velocity_rotor = ({H[0]:.6g}, {H[1]:.6g}, "
            f"{H[2]:.6g}) m/s, Rtip = {tip[n]:.6g} m): supersonic tips are outside the compact "
            "F1A")
    _check_outside_disk(X, tip, where)


def _chunks(num_pairs, per_pair, chunk_sources):
    step = max(1, int(chunk_sources) // per_pair)
    return [np.arange(i, min(i + step, num_pairs)) for i in range(0, num_pairs, step)]


def _by_chunks(nn, no, ns, nt, dtype, trailing, per_pair, chunk_sources, evaluate, partials,
               emission_times, keep_emission_times):
    """Run ``evaluate(idx, nodes, tau)`` (one chunk of (node, observer) pairs ``idx``, their
    nodes, the chunk's kept emission times or None; returns ``(p, partials dict, tau)``) over
    chunks of at most ``chunk_sources`` sources and assemble what :func:`ground_pressure`
    returns; ``trailing`` gives each partial's shape after (pairs, ns, nt)."""
    pairs = nn * no
    p = np.empty((pairs, ns, nt), dtype=dtype)
    out = ({name: np.empty((pairs, ns, nt) + shape, dtype=dtype)
            for name, shape in trailing.items()} if partials else {})
    kept = []
    for c, idx in enumerate(_chunks(pairs, per_pair, chunk_sources)):
        res = evaluate(idx, idx // no, None if emission_times is None else emission_times[c])
        p[idx] = res[0]
        if keep_emission_times:
            kept.append(res[-1])
        if partials:
            for name, val in res[1].items():
                out[name][idx] = val
    result = [p.reshape(nn, no, ns, nt)]
    if partials:
        result.append({name: val.reshape((nn, no, ns, nt) + val.shape[3:])
                       for name, val in out.items()})
    if keep_emission_times:
        result.append(kept)
    return result[0] if len(result) == 1 else tuple(result)


def ground_pressure(t, X, elem, node, num_blades, chunk_sources=CHUNK_SOURCES,
                    partials=False, emission_times=None, keep_emission_times=False):
    """F1A pressure per path at the record times, and optionally its compact partials.

    Parameters
    ----------
    t : (nn, no, ns, nt); X : (nn, no, ns, 3)
    elem : dict of (nn, nr) arrays, keys ELEMENT_INPUTS
    node : dict of (nn,) arrays, keys NODE_INPUTS

    Returns
    -------
    p : (nn, no, ns, nt) [Pa]
    with ``partials`` also a dict: 't' (nn, no, ns, nt), 'X' (nn, no, ns, nt, 3),
    each of ELEMENT_INPUTS (nn, no, ns, nt, nr) and of NODE_INPUTS (nn, no, ns, nt):
    d p[n, k, s, j] / d (input at the same node, observer, path);
    with ``keep_emission_times`` also the list of the chunks' emission times, which a later
    call at the same t, X, radii, omega, speed and c0 may pass as ``emission_times`` to skip
    the retarded-time solve.
    """
    t = np.asarray(t)
    X = np.asarray(X)
    nn, no, ns, _ = X.shape
    nt = t.shape[3]
    nr = np.shape(elem["radii"])[1]
    B = int(num_blades)
    dtype = np.result_type(t, X, *elem.values(), *node.values())
    t_pairs = t.reshape(nn * no, ns, nt)
    X_pairs = X.reshape(nn * no, ns, 3)
    trailing = dict(t=(), X=(3,), **{name: (nr,) for name in ELEMENT_INPUTS},
                    **{name: () for name in NODE_INPUTS})
    phase = blade_phases(B)[None, :, None]

    def evaluate(idx, nodes, tau):
        return _chunk(t_pairs[idx], X_pairs[idx],
                      {k: np.asarray(v)[nodes] for k, v in elem.items()},
                      {k: np.asarray(v)[nodes] for k, v in node.items()}, B, phase, partials,
                      tau)

    return _by_chunks(nn, no, ns, nt, dtype, trailing, ns * nt * B * nr, chunk_sources,
                      evaluate, partials, emission_times, keep_emission_times)


def _chunk(t, X, elem, node, B, phase, partials, tau=None):
    """One chunk of q pairs: t (q, ns, nt), X (q, ns, 3); elem (q, nr); node (q,).

    Returns (p,) or (p, partials), then the chunk's emission times."""
    q, ns, _ = X.shape
    nt = t.shape[2]
    nr = elem["radii"].shape[1]
    if tau is None:
        tau = solve_emission_times(t, elem["radii"], node["omega"], node["speed"], node["c0"],
                                   X, B, observer_motion="with_hub")
    P = q * ns * nt
    tau = tau.reshape(P, B, nr)
    pair = np.repeat(np.arange(q), ns * nt)

    def per_point(a):           # (q,) -> (P, 1, 1)
        return np.asarray(a)[pair][:, None, None]

    def per_element(a):         # (q, nr) -> (P, 1, nr)
        return np.asarray(a)[pair][:, None, :]

    R = per_element(elem["radii"])
    W, V, C = per_point(node["omega"]), per_point(node["speed"]), per_point(node["c0"])
    rho = per_point(node["rho"])
    Xp = np.broadcast_to(X[:, :, None, :], (q, ns, nt, 3)).reshape(P, 3)
    X0, X1, X2 = (Xp[:, k][:, None, None] for k in range(3))
    T = t.reshape(P, 1, 1)
    psi = W * tau + phase
    cp, sp = np.cos(psi), np.sin(psi)
    lag = T - tau
    wx = X0 + V * lag
    wr = X1 * cp + X2 * sp - R
    wp = -X1 * sp + X2 * cp
    dl = per_element(elem["dradii"])
    area = per_element(elem["section_area"])
    Np, Tp = per_element(elem["Np"]), per_element(elem["Tp"])
    kt = rho * area * dl / (4.0 * np.pi)
    fx, ft = -Np * dl, Tp * dl
    if not partials:
        kern = monopole_kernel(wx, wr, wp, R, W, V, C)
        pl = dipole_kernel(wx, wr, wp, R, W, V, C, fx, ft)
        p = np.sum(kt * kern + pl, axis=(1, 2))
        return p.reshape(q, ns, nt), tau
    kern, gm = monopole_kernel(wx, wr, wp, R, W, V, C, partials=True)
    pl, gd = dipole_kernel(wx, wr, wp, R, W, V, C, fx, ft, partials=True)
    p = np.sum(kt * kern + pl, axis=(1, 2))
    # Kernel derivatives of the summed contribution kt*kern + pl wrt (wx, wr, wp, R, W, V, C).
    gx, gr, gp, gR, gW, gV, gC = (kt * a + b for a, b in zip(gm[:7], gd[:7], strict=True))
    gfx, gft = gd[7], gd[8]
    g_rot = gr * wp - gp * (wr + R)          # d/dpsi at fixed tau
    a_tau = -V * gx + W * g_rot              # d/dtau through w (dwx/dtau = -V)
    dist = np.sqrt(wx * wx + wr * wr + wp * wp)
    nx, nr_, npsi = wx / dist, wr / dist, wp / dist
    one_minus_mr = 1.0 - (V * nx + R * W * npsi) / C
    k = a_tau / (C * one_minus_mr)           # a_tau * dtau/d(theta) = k * (-n . dw/dtheta)
    d = {}
    # dwx/dt = V; dG/dt = 1 - V nx / c0
    d["t"] = np.sum(V * gx + a_tau * (1.0 - V * nx / C) / one_minus_mr, axis=(1, 2))
    d["c0"] = np.sum(gC + k * dist / C, axis=(1, 2))
    d["omega"] = np.sum(gW + tau * g_rot + k * tau * R * npsi, axis=(1, 2))
    d["speed"] = np.sum(gV + lag * gx - k * lag * nx, axis=(1, 2))
    d["rho"] = np.sum(kern * (area * dl / (4.0 * np.pi)), axis=(1, 2))
    d["X"] = np.stack([np.sum(gx - k * nx, axis=(1, 2)),
                       np.sum(gr * cp - gp * sp - k * (nr_ * cp - npsi * sp), axis=(1, 2)),
                       np.sum(gr * sp + gp * cp - k * (nr_ * sp + npsi * cp), axis=(1, 2))],
                      axis=-1)
    d["radii"] = np.sum(gR - gr + k * nr_, axis=1)
    kern_b = np.sum(kern, axis=1)            # (P, nr)
    d["section_area"] = kern_b * (rho * dl / (4.0 * np.pi))[:, 0, :]
    d["dradii"] = (kern_b * (rho * area / (4.0 * np.pi))[:, 0, :]
                   + np.sum(-gfx * Np + gft * Tp, axis=1))
    d["Np"] = np.sum(-gfx * dl, axis=1)
    d["Tp"] = np.sum(gft * dl, axis=1)
    shaped = {}
    for name, val in d.items():
        shaped[name] = np.asarray(val).reshape((q, ns, nt) + np.shape(val)[1:])
    return p.reshape(q, ns, nt), shaped, tau


def ground_pressure_general(t, X, elem, loads, node, hub_velocity, num_blades,
                            chunk_sources=CHUNK_SOURCES, partials=False, emission_times=None,
                            keep_emission_times=False):
    """:func:`ground_pressure` for a hub velocity in rotor axes and azimuth-varying loads.

    Parameters
    ----------
    t : (nn, no, ns, nt); X : (nn, no, ns, 3), observers moving with the hub ("with_hub")
    elem : dict of (nn, nr) arrays, keys GENERAL_ELEMENT_INPUTS
    loads : dict of (nn, N, nr) arrays, keys "Np", "Tp" (loads at psi_j = 2 pi j / N)
    node : dict of (nn,) arrays, keys GENERAL_NODE_INPUTS
    hub_velocity : (nn, 3) [m/s], H in rotor axes

    Returns
    -------
    p : (nn, no, ns, nt) [Pa]
    with ``partials`` also a dict: 't' (nn, no, ns, nt), 'X' and 'H' (nn, no, ns, nt, 3),
    each of GENERAL_ELEMENT_INPUTS (nn, no, ns, nt, nr), 'Np' and 'Tp' (nn, no, ns, nt, N, nr)
    and each of GENERAL_NODE_INPUTS (nn, no, ns, nt); emission times as :func:`ground_pressure`.
    """
    t = np.asarray(t)
    X = np.asarray(X)
    H = np.asarray(hub_velocity)
    nn, no, ns, _ = X.shape
    nt = t.shape[3]
    nr = np.shape(elem["radii"])[1]
    na = np.shape(loads["Np"])[1]
    B = int(num_blades)
    dtype = np.result_type(t, X, H, *elem.values(), *loads.values(), *node.values())
    t_pairs = t.reshape(nn * no, ns, nt)
    X_pairs = X.reshape(nn * no, ns, 3)
    trailing = dict(t=(), X=(3,), H=(3,), **{name: (nr,) for name in GENERAL_ELEMENT_INPUTS},
                    **{name: (na, nr) for name in GENERAL_LOAD_INPUTS},
                    **{name: () for name in GENERAL_NODE_INPUTS})
    coef_matrix = azimuth_coefficient_matrix(na)

    def evaluate(idx, nodes, tau):
        return _chunk_general(t_pairs[idx], X_pairs[idx],
                              {k: np.asarray(v)[nodes] for k, v in elem.items()},
                              {k: np.asarray(v)[nodes] for k, v in loads.items()},
                              {k: np.asarray(v)[nodes] for k, v in node.items()},
                              H[nodes], B, coef_matrix, partials, tau)

    return _by_chunks(nn, no, ns, nt, dtype, trailing, ns * nt * B * nr, chunk_sources,
                      evaluate, partials, emission_times, keep_emission_times)


def _chunk_general(t, X, elem, loads, node, H, B, coef_matrix, partials, tau=None):
    """One chunk of q pairs (each a "node" of the hub kernels, its paths the "observers")."""
    q, ns, _ = X.shape
    nt = t.shape[2]
    nr = elem["radii"].shape[1]
    if tau is None:
        tau = solve_emission_times_hub(t, elem["radii"], node["omega"], H, node["c0"], X, B,
                                       observer_motion="with_hub")
    src = HubSourceSet(t, elem["radii"], node["omega"], H, node["c0"], X, B)
    P = src.num_p
    tau = tau.reshape(P, B, nr)
    vec = source_vectors(tau, src.T, src.R, src.W, src.H, src.X, src.phase, "with_hub")
    w, u, a, j, cp, sp = vec
    psi = src.W * tau + src.phase
    order = 2 if partials else 1
    basis, fxr = loads_at(load_coefficients(-np.asarray(loads["Np"])), psi, src.node, order)
    _, ftr = loads_at(load_coefficients(loads["Tp"]), psi, src.node, order, basis)
    dl = src.per_element(elem["dradii"])
    fx = [dl * f for f in fxr]
    ft = [dl * f for f in ftr]
    F, Fd = element_force(fx[0], ft[0], fx[1], ft[1], src.W, cp, sp)
    rho = src.W * 0.0 + np.asarray(node["rho"])[src.node][:, None, None]
    area = src.per_element(elem["section_area"])
    kt = rho * area * dl / (4.0 * np.pi)
    C = src.C
    if not partials:
        p = np.sum(kt * monopole_general(w, u, a, j, C) + dipole_general(w, u, a, F, Fd, C),
                   axis=(1, 2))
        return p.reshape(q, ns, nt), tau
    kern, gm = monopole_dots_partials(source_dots(w, u, a, j=j), C)
    pl, gd = dipole_dots_partials(source_dots(w, u, a, F=F, Fd=Fd), C)
    p = np.sum(kt * kern + pl, axis=(1, 2))
    gmono = source_partials({n: kt * v for n, v in gm.items()}, vec, tau, src.T, src.R, src.W,
                            src.H, "with_hub")
    gdip = source_partials(gd, vec, tau, src.T, src.R, src.W, src.H, "with_hub",
                           loads=(F, Fd, fx[0], ft[0], fx[1], ft[1], fx[2], ft[2]))
    shape = tau.shape

    def full(v):
        return np.broadcast_to(v, shape)

    g = {k: full(gdip[k]) + (full(gmono[k]) if k in gmono else 0.0) for k in gdip}
    # the emission time's dependence: G = t - tau - |w|/c0 = 0, dG/dtau = -(1 - M_r)
    r = np.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
    rhat = [wk / r for wk in w]
    one_minus_mr = 1.0 - (rhat[0] * u[0] + rhat[1] * u[1] + rhat[2] * u[2]) / C
    k = g["tau"] / (C * one_minus_mr)            # g_tau * dtau/dtheta = k * (c0 dG/dtheta)
    lag = src.T - tau
    Hx, Hy, Hz = src.H
    d = {}
    d["t"] = np.sum(g["t"] + k * (C - (rhat[0] * Hx + rhat[1] * Hy + rhat[2] * Hz)),
                    axis=(1, 2))
    d["X"] = np.stack([np.sum(g[key] - k * rhat[i], axis=(1, 2))
                       for i, key in enumerate(("x0", "y0", "z0"))], axis=-1)
    d["H"] = np.stack([np.sum(g[key] - k * rhat[i] * lag, axis=(1, 2))
                       for i, key in enumerate(("Hx", "Hy", "Hz"))], axis=-1)
    R = src.R
    d["radii"] = np.sum(g["R"] + k * (rhat[1] * cp + rhat[2] * sp), axis=1)
    d["omega"] = np.sum(g["W"] + k * R * tau * (rhat[2] * cp - rhat[1] * sp), axis=(1, 2))
    d["c0"] = np.sum(g["C"] + k * r / C, axis=(1, 2))
    kern_full = full(kern)
    d["rho"] = np.sum(kern_full * (area * dl / (4.0 * np.pi)), axis=(1, 2))
    d["section_area"] = np.sum(kern_full * (rho * dl / (4.0 * np.pi)), axis=1)
    d["dradii"] = np.sum(kern_full * (rho * area / (4.0 * np.pi))
                         + g["fx"] * fxr[0] + g["fxp"] * fxr[1]
                         + g["ft"] * ftr[0] + g["ftp"] * ftr[1], axis=1)
    # station loads: d p / d c_m = g_f phi_m + g_f' phi_m' (summed over blades), c = A f
    for name, key, sign in (("Np", "fx", -1.0), ("Tp", "ft", 1.0)):
        dc = (np.einsum("pbr,pbrm->prm", g[key] * dl, basis[0])
              + np.einsum("pbr,pbrm->prm", g[key + "p"] * dl, basis[1]))
        d[name] = sign * np.einsum("prm,mj->pjr", dc, coef_matrix)
    shaped = {name: np.asarray(val).reshape((q, ns, nt) + np.shape(val)[1:])
              for name, val in d.items()}
    return p.reshape(q, ns, nt), shaped, tau
