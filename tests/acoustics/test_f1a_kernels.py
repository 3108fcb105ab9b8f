"""Plain-function tests of the compact F1A kernels: emission times, closed-form limits, symmetry."""

import numpy as np
import pytest

from propnoise.acoustics import f1a_pressure, observer_times, solve_emission_times
from propnoise.acoustics.f1a_kernels import dipole_kernel, monopole_kernel


def _rotor(nr=4, seed=0):
    rng = np.random.default_rng(seed)
    radii = np.sort(rng.uniform(0.2, 0.9, (1, nr)), axis=1)
    return dict(radii=radii, dradii=np.full((1, nr), 0.1),
                section_area=rng.uniform(1e-4, 1e-3, (1, nr)),
                Np=rng.uniform(-50, 300, (1, nr)), Tp=rng.uniform(-20, 80, (1, nr)))


def test_emission_times_solve_the_retarded_time_equation_to_round_off():
    rng = np.random.default_rng(1)
    r = _rotor(seed=1)
    omega, v, c0 = np.array([280.0]), np.array([70.0]), np.array([340.0])
    xo = rng.uniform(-5, 5, (1, 3, 3)) + np.array([0.0, 4.0, 0.0])
    nb = 3
    for motion in ("with_hub", "stationary"):
        t = np.broadcast_to(observer_times(omega, nb, 16)[:, None, :], (1, 3, 16))
        tau = solve_emission_times(t, r["radii"], omega, v, c0, xo, nb, motion)
        psi = omega[0] * tau + (2 * np.pi * np.arange(nb) / nb)[None, None, None, :, None]
        R = r["radii"][0]
        y = np.stack([v[0] * tau, R * np.cos(psi), R * np.sin(psi)], axis=-1)
        x = np.broadcast_to(xo[:, :, None, None, None, :], y.shape).copy()
        if motion == "with_hub":
            x[..., 0] += v[0] * t[..., None, None]
        resid = t[..., None, None] - tau - np.linalg.norm(x - y, axis=-1) / c0[0]
        assert np.max(np.abs(resid)) < 8 * np.finfo(float).eps * np.max(np.abs(tau))


def test_static_dipole_limit():
    """Omega -> 0, v = 0: the loading is the static near-field dipole F . rhat / (4 pi r^2)
    and the thickness noise vanishes."""
    r = _rotor(nr=3, seed=2)
    omega = np.array([1e-9])
    xo = np.array([[[2.0, 3.0, -4.0]]])
    t = np.array([[[0.3]]])
    pt, pl = f1a_pressure(t, r["radii"], r["dradii"], r["section_area"], r["Np"], r["Tp"],
                          omega, np.array([0.0]), np.array([340.0]), np.array([1.2]), xo, 2)
    ref = 0.0
    for k in range(2):
        psi = np.pi * k
        for i in range(3):
            y = np.array([0.0, r["radii"][0, i] * np.cos(psi), r["radii"][0, i] * np.sin(psi)])
            force = np.array([-r["Np"][0, i], -r["Tp"][0, i] * np.sin(psi),
                              r["Tp"][0, i] * np.cos(psi)]) * r["dradii"][0, i]
            rv = xo[0, 0] - y
            dist = np.linalg.norm(rv)
            ref += force @ rv / dist / (4 * np.pi * dist**2)
    assert pl[0, 0, 0] == pytest.approx(ref, rel=1e-9)
    assert abs(pt[0, 0, 0]) < 1e-12


def test_with_hub_record_is_periodic_over_a_blade_passage():
    r = _rotor(seed=3)
    omega, nb = np.array([250.0]), 4
    period = 2 * np.pi / (nb * omega[0])
    t = np.linspace(0.0, period, 9)[None, None, :]
    args = (r["radii"], r["dradii"], r["section_area"], r["Np"], r["Tp"], omega,
            np.array([60.0]), np.array([340.0]), np.array([1.2]), np.array([[[1.0, 5.0, 2.0]]]),
            nb)
    pt0, pl0 = f1a_pressure(t, *args)
    pt1, pl1 = f1a_pressure(t + period, *args)
    assert np.allclose(pt1, pt0, rtol=0, atol=1e-10 * np.ptp(pt0))
    assert np.allclose(pl1, pl0, rtol=0, atol=1e-10 * np.ptp(pl0))
    # ... but not periodic over a fraction of it (the test has teeth)
    pt2, _ = f1a_pressure(t + 0.5 * period, *args)
    assert np.max(np.abs(pt2 - pt0)) > 1e-2 * np.ptp(pt0)


def test_motions_agree_in_hover():
    r = _rotor(seed=4)
    omega = np.array([200.0])
    t = np.broadcast_to(observer_times(omega, 3, 12)[:, None, :], (1, 1, 12))
    args = (r["radii"], r["dradii"], r["section_area"], r["Np"], r["Tp"], omega,
            np.array([0.0]), np.array([340.0]), np.array([1.2]), np.array([[[3.0, 2.0, 5.0]]]),
            3)
    a = f1a_pressure(t, *args, observer_motion="with_hub")
    b = f1a_pressure(t, *args, observer_motion="stationary")
    assert np.allclose(a, b, rtol=1e-13, atol=0)


@pytest.mark.parametrize("kernel", [monopole_kernel, dipole_kernel])
def test_kernel_adjoints_match_complex_step(kernel):
    rng = np.random.default_rng(5)
    n = 7
    args = [rng.uniform(-20, 20, n), rng.uniform(-20, 20, n), rng.uniform(-20, 20, n),
            rng.uniform(0.2, 1.0, n), rng.uniform(50, 200, n), rng.uniform(0, 60, n),
            rng.uniform(300, 340, n)]
    if kernel is dipole_kernel:
        args += [rng.normal(size=n), rng.normal(size=n)]
    _, grads = kernel(*args, partials=True)
    assert len(grads) == len(args)
    for i, g in enumerate(grads):
        h = 1e-30
        pert = [a.astype(complex) for a in args]
        pert[i] = pert[i] + 1j * h
        cs = kernel(*pert).imag / h
        assert np.allclose(g, cs, rtol=1e-11, atol=1e-14 * np.max(np.abs(cs)))
