"""Speed of the BEMT solve on the X-57 cruise case (15 stations, 3 blades, D 1.5 m).

Measures, each as the best of several repeats (the machine is shared, so minima are the
meaningful numbers):

1. one ``BEMTGroup`` ``run_model`` (1 node), and the plain-kernel solve alone;
2. ``compute_totals`` of thrust, torque, efficiency wrt chord, theta, omega, v, Rhub, Rtip;
3. 32 operating points solved together (one ``BEMTGroup(num_nodes=32)``) vs 32 separate
   ``run_model`` calls;
4. a per-station ``scipy.optimize.brentq`` loop on the same residual (15 scalar solves);
5. WISDEM's compiled CCBlade (Fortran BEM kernel + Python wrapper), if importable, on a rotor of
   the same size (15 stations, turbine convention: a timing comparison, not a physics one).

    python benchmarks/bench_bemt.py [--airfoil mh117|analytic] [--repeat N]

WISDEM is optional. It can be made importable without touching the environment by
``pip install --no-deps --target DIR wisdem`` and ``PYTHONPATH=DIR``; its package
``__init__`` needs pandas etc., so this script imports only ``wisdem.ccblade`` (see
``_import_wisdem_ccblade``).
"""

import argparse
import importlib.util
import os
import sys
import time
import types

import numpy as np
import openmdao.api as om
from scipy.optimize import brentq

from propnoise.airfoils import AnalyticAirfoil
from propnoise.bemt import BEMTGroup
from propnoise.bemt import kernels

NR = 15
B = 3
RHUB, RTIP = 0.15, 0.75
V, OMEGA = 77.2, 236.0
RHO, MU, C0 = 1.2238, 1.7893e-5, 340.25


def get_airfoil(name):
    if name == "analytic":
        return AnalyticAirfoil(cl_alpha=5.8, alpha0=np.deg2rad(-2.0), cd0=0.009, cd1=-0.002,
                               cd2=0.012, re_ref=5e5, prandtl_glauert=True), "analytic"
    from propnoise.airfoils import load_airfoil
    return load_airfoil(name), name


def geometry():
    frac = (np.arange(NR) + 0.5) / NR
    radii = RHUB + (RTIP - RHUB) * frac
    theta = np.deg2rad(65.0 + (25.0 - 65.0) * frac)
    return radii, np.full(NR, (RTIP - RHUB) / NR), np.full(NR, 0.10), theta


def best_time(fn, number, repeat):
    """Best mean time per call (s) over ``repeat`` batches of ``number`` calls."""
    fn()
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t0) / number)
    return best


def make_problem(airfoil, num_nodes):
    p = om.Problem(reports=False)
    p.model.add_subsystem("bemt", BEMTGroup(num_nodes=num_nodes, num_radial=NR, num_blades=B,
                                            airfoil=airfoil), promotes=["*"])
    p.setup()
    radii, dradii, chord, theta = geometry()
    p["radii"], p["dradii"], p["chord"], p["theta"] = radii, dradii, chord, theta
    p["Rhub"], p["Rtip"] = RHUB, RTIP
    p["v"] = np.linspace(0.7, 1.0, num_nodes) * V
    p["omega"] = np.linspace(0.9, 1.0, num_nodes) * OMEGA
    p["rho"], p["mu"], p["c0"] = RHO, MU, C0
    return p


def bench_kernel(airfoil, repeat):
    radii, dradii, chord, theta = geometry()
    node = lambda x: np.array([x])  # noqa: E731
    args = (radii[None], chord[None], theta[None], node(RHUB), node(RTIP), node(V), node(OMEGA),
            node(RHO), node(MU), node(C0))

    def run():
        return kernels.solve_inflow(*args, num_blades=B, airfoil=airfoil)

    return best_time(run, 50, repeat), run()[0]


def bench_brentq(airfoil, repeat):
    radii, dradii, chord, theta = geometry()

    def run():
        phi = np.empty(NR)
        for i in range(NR):
            def f(x, i=i):
                return float(kernels.bemt_residual(
                    x, radii[i], chord[i], theta[i], RHUB, RTIP, V, OMEGA, RHO, MU, C0,
                    num_blades=B, airfoil=airfoil))
            phi[i] = brentq(f, 1e-6, 0.5 * np.pi, xtol=1e-12)
        return phi

    return best_time(run, 5, repeat), run()


def _import_wisdem_ccblade():
    """Import ``wisdem.ccblade.ccblade`` without running ``wisdem/__init__`` (heavy deps)."""
    spec = importlib.util.find_spec("wisdem")
    if spec is None or not spec.submodule_search_locations:
        return None
    if "wisdem" not in sys.modules:
        stub = types.ModuleType("wisdem")
        stub.__path__ = list(spec.submodule_search_locations)
        sys.modules["wisdem"] = stub
    try:
        from wisdem.ccblade.ccblade import CCAirfoil, CCBlade
    except Exception as err:  # noqa: BLE001 - report and skip
        print(f"  (WISDEM CCBlade not importable: {err})")
        return None
    return CCAirfoil, CCBlade


def bench_wisdem(repeat):
    mod = _import_wisdem_ccblade()
    if mod is None:
        return None
    CCAirfoil, CCBlade = mod
    alpha = np.linspace(-180.0, 180.0, 361)
    a = np.deg2rad(alpha)
    # A smooth +-180 deg polar (thin-airfoil lift near zero, flat-plate drag beyond stall).
    cl = np.pi * np.sin(2 * a)
    cd = 0.009 + 1.8 * np.sin(a) ** 2
    af = CCAirfoil(alpha, [5e5], cl[:, None], cd[:, None], cm=np.zeros((alpha.size, 1)))
    radii, dradii, chord, theta = geometry()
    # A turbine-convention rotor of the same size (15 stations, B = 3, same radii and chord)
    # at a windmill state (tip speed ratio 7, twist 2/3 of the geometric inflow angle): the
    # same kind of per-station solve (CCBlade brackets Ning's residual and calls brentq).
    uinf = 10.0
    omega_t = 7.0 * uinf / RTIP
    twist_deg = np.rad2deg(2.0 / 3.0 * np.arctan(uinf / (omega_t * radii))) - 2.0
    rpm = omega_t * 30.0 / np.pi

    def rotor(derivatives):
        return CCBlade(radii, chord, twist_deg, [af] * NR, RHUB, RTIP, B, RHO, MU, 0.0, 0.0,
                       0.0, 0.0, 0.0, nSector=1, derivatives=derivatives)

    plain, with_derivs = rotor(False), rotor(True)
    loads = plain.distributedAeroLoads(uinf, rpm, 0.0, 0.0)
    assert np.all(np.isfinite(loads[0]["Np"]))
    t = best_time(lambda: plain.distributedAeroLoads(uinf, rpm, 0.0, 0.0), 20, repeat)
    t_d = best_time(lambda: with_derivs.distributedAeroLoads(uinf, rpm, 0.0, 0.0), 20, repeat)
    # evaluate(): loads plus rotor thrust, torque and power (what BEMTGroup also computes).
    t_e = best_time(lambda: plain.evaluate([uinf], [rpm], [0.0]), 20, repeat)
    t_ed = best_time(lambda: with_derivs.evaluate([uinf], [rpm], [0.0]), 20, repeat)
    return t, t_d, t_e, t_ed


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--airfoil", default="mh117", help="'mh117' (default) or 'analytic'")
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args(argv)
    try:
        airfoil, name = get_airfoil(args.airfoil)
    except (ImportError, FileNotFoundError, ValueError) as err:
        print(f"could not load airfoil {args.airfoil!r} ({err}); using the analytic one")
        airfoil, name = get_airfoil("analytic")
    print(f"BEMT benchmark: X-57 case, {NR} stations, B = {B}, airfoil = {name}, "
          f"best of {args.repeat} repeats (load average {os.getloadavg()[0]:.2f})")

    t_af = best_time(lambda: airfoil.evaluate(np.full(NR, 0.05), np.full(NR, 1e6),
                                              np.full(NR, 0.3)), 200, args.repeat)
    print(f"  airfoil.evaluate (15 points)               {t_af * 1e6:8.1f} us")

    t_kernel, phi_kernel = bench_kernel(airfoil, args.repeat)
    print(f"  kernel solve_inflow (1 node)               {t_kernel * 1e3:8.3f} ms")

    p1 = make_problem(airfoil, 1)
    t_run = best_time(p1.run_model, 50, args.repeat)
    print(f"  BEMTGroup run_model (1 node)               {t_run * 1e3:8.3f} ms")
    design = ["chord", "theta", "omega", "v", "Rhub", "Rtip"]
    outs = ["thrust", "torque", "efficiency"]
    t_tot = best_time(lambda: p1.compute_totals(of=outs, wrt=design), 50, args.repeat)
    print(f"  compute_totals (3 outputs x 6 inputs)      {t_tot * 1e3:8.3f} ms")

    p32 = make_problem(airfoil, 32)
    t_32 = best_time(p32.run_model, 10, args.repeat)
    singles = []
    for i in range(32):
        p = make_problem(airfoil, 1)
        p["v"], p["omega"] = p32["v"][i], p32["omega"][i]
        singles.append(p)
    t_sep = best_time(lambda: [p.run_model() for p in singles], 2, args.repeat)
    print(f"  32 nodes together (one run_model)          {t_32 * 1e3:8.3f} ms")
    print(f"  32 separate run_model calls                {t_sep * 1e3:8.3f} ms "
          f"(together / separate = {t_32 / t_sep:.3f})")
    thrust_sep = np.array([p["thrust"][0] for p in singles])
    assert np.allclose(thrust_sep, p32["thrust"], rtol=1e-10)

    t_brent, phi_brent = bench_brentq(airfoil, args.repeat)
    print(f"  per-station scipy brentq loop (1 node)     {t_brent * 1e3:8.3f} ms "
          f"(max |phi difference| {np.max(np.abs(phi_brent - phi_kernel)):.1e} rad)")

    wis = bench_wisdem(args.repeat)
    if wis is None:
        print("  WISDEM CCBlade: not installed (pip install wisdem), skipped")
    else:
        print(f"  WISDEM CCBlade distributedAeroLoads        {wis[0] * 1e3:8.3f} ms "
              f"(with derivatives {wis[1] * 1e3:.3f} ms)")
        print(f"  WISDEM CCBlade evaluate (T, Q, P)          {wis[2] * 1e3:8.3f} ms "
              f"(with derivatives {wis[3] * 1e3:.3f} ms)")
    print(f"  BEMTGroup run_model + compute_totals       {(t_run + t_tot) * 1e3:8.3f} ms")


if __name__ == "__main__":
    main()
