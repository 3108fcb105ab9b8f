"""Speed of the BEMT solve on the X-57 cruise case (15 stations, 3 blades, D 1.5 m).

The headline is a RATIO measured side by side in one run (the machine is shared, so absolute
times drift; each number is the best of several interleaved repeats, in CPU time of this
process): the plain-numpy inflow kernel ``kernels.solve_inflow`` (one node, all 15 stations)
against

* WISDEM's compiled CCBlade (Fortran BEM kernel + Python wrapper) on a rotor of the same size
  (15 stations, turbine convention: a timing comparison, not a physics one), when importable;
* otherwise (and always, as the fixed reference) a per-station ``scipy.optimize.brentq`` loop
  on the same residual over Ning's first-quadrant bracket (15 scalar solves).

Also reported: the number of airfoil evaluations per solve (the dominant cost), the solve
warm-started from the solution at 1 % lower rpm (as in an optimizer's next iterate), and 32
operating points solved together vs 32 separate ``run_model`` calls.

At the level users call (``group_level``), side by side and interleaved, one node, 15
stations:

* ``BEMTGroup`` ``run_model``: Ning's residual solved for phi at every station (bracket +
  safeguarded Newton), alpha, cl, cd, Np, Tp, thrust, torque, power, efficiency; and
  ``run_model`` + ``compute_totals`` of thrust, torque, efficiency wrt chord, theta (15
  each), omega, v, Rhub, Rtip (exact: analytic partials, reverse mode), for the group
  with ``fused=True, matrix_free=True`` (one ``BEMTMatrixFreeComp``: the partials applied as
  Jacobian-vector products; the headline), ``fused=True`` (one ``BEMTComp``, sparse partials)
  and the default ``fused=False`` (the four components);
* WISDEM CCBlade ``evaluate([Uinf], [rpm], [pitch])`` with ``nSector=1``: a brentq solve of
  Ning's residual per station, the distributed loads, then rotor T, Q, P and the hub
  forces and moments Y, Z, My, Mz, Mb; with ``derivatives=True`` also its analytic
  derivatives of all eight wrt r, chord, theta (per station), Rhub, Rtip, Uinf, Omega, pitch,
  precone, tilt, yaw, shear, hub height, precurve, presweep.

The ratios printed are ``run_model`` / ``evaluate`` (values only, both sides) and
``run_model + compute_totals`` / ``evaluate`` with derivatives (values and exact
derivatives, both sides); the target is <= 0.5 for each.

Propeller at incidence (``num_azimuths`` > 1, hub velocity at 15 deg from the axis): one run of
``run_model`` + ``compute_totals`` (thrust, torque, efficiency, in-plane force and moment wrt
chord, theta, omega, hub_velocity_rotor, Rhub, Rtip) with 24 azimuths x 15 stations x 1 node,
as a RATIO to the axial one-node model (the same outputs but the in-plane ones; the target is
<= 10), and the time per azimuth at 6, 12, 24 and 48 azimuths (linear in num_azimuths: the
time per azimuth does not grow). ``--incidence-only`` runs just this part.

    python benchmarks/bench_bemt.py [--airfoil mh117|analytic] [--repeat N] [--incidence-only]
                                    [--group-only]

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
from propnoise.bemt import BEMTGroup, kernels
from propnoise.bemt.kernels import StationInputs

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
    """Best mean CPU time per call (s) over ``repeat`` batches of ``number`` calls."""
    fn()
    best = np.inf
    for _ in range(repeat):
        t0 = time.process_time()
        for _ in range(number):
            fn()
        best = min(best, (time.process_time() - t0) / number)
    return best


def best_times_interleaved(fns, number, repeat):
    """Best mean CPU time per call of each of ``fns`` (dict), batches interleaved so that
    every candidate sees the same machine load."""
    best = {k: np.inf for k in fns}
    for fn in fns.values():
        fn()
    for _ in range(repeat):
        for key, fn in fns.items():
            t0 = time.process_time()
            for _ in range(number[key] if isinstance(number, dict) else number):
                fn()
            n = number[key] if isinstance(number, dict) else number
            best[key] = min(best[key], (time.process_time() - t0) / n)
    return best


def make_problem(airfoil, num_nodes, num_azimuths=1, incidence_deg=15.0, fused=False,
                 matrix_free=False):
    p = om.Problem(reports=False)
    p.model.add_subsystem("bemt", BEMTGroup(num_nodes=num_nodes, num_radial=NR, num_blades=B,
                                            airfoil=airfoil, num_azimuths=num_azimuths,
                                            fused=fused, matrix_free=matrix_free),
                          promotes=["*"])
    p.setup()
    radii, dradii, chord, theta = geometry()
    p["radii"], p["dradii"], p["chord"], p["theta"] = radii, dradii, chord, theta
    p["Rhub"], p["Rtip"] = RHUB, RTIP
    speed = np.linspace(0.7, 1.0, num_nodes) * V
    if num_azimuths > 1:
        a = np.deg2rad(incidence_deg)
        p["hub_velocity_rotor"] = np.stack([speed * np.cos(a), 0.0 * speed,
                                            -speed * np.sin(a)], axis=1)
    else:
        p["v"] = speed
    p["omega"] = np.linspace(0.9, 1.0, num_nodes) * OMEGA
    p["rho"], p["mu"], p["c0"] = RHO, MU, C0
    return p


def kernel_solver(airfoil):
    """The one-node kernel solve and its station bundle."""
    radii, dradii, chord, theta = geometry()
    node = lambda x: np.array([x])  # noqa: E731
    stations = StationInputs.from_nodes(radii[None], chord[None], theta[None], node(RHUB),
                                        node(RTIP), node(V), node(OMEGA), node(RHO), node(MU),
                                        node(C0))

    def run(guess=None):
        return kernels.solve_inflow(stations, num_blades=B, airfoil=airfoil, guess=guess)

    return run


def warm_guess(airfoil):
    """The solution at 1 % lower rpm: the warm start an optimizer's next iterate would see."""
    radii, dradii, chord, theta = geometry()
    node = lambda x: np.array([x])  # noqa: E731
    stations = StationInputs.from_nodes(radii[None], chord[None], theta[None], node(RHUB),
                                        node(RTIP), node(V), node(0.99 * OMEGA), node(RHO),
                                        node(MU), node(C0))
    return kernels.solve_inflow(stations, num_blades=B, airfoil=airfoil)


def brentq_solver(airfoil):
    """The reference: scipy's brentq station by station on Ning's residual, first quadrant."""
    radii, dradii, chord, theta = geometry()
    stations = [StationInputs(radii[i], chord[i], theta[i], RHUB, RTIP, V, OMEGA, RHO, MU, C0)
                for i in range(NR)]

    def run():
        phi = np.empty(NR)
        for i, st in enumerate(stations):
            def f(x, st=st):
                return float(kernels.bemt_residual(x, st, num_blades=B, airfoil=airfoil))
            phi[i] = brentq(f, 1e-6, 0.5 * np.pi, xtol=1e-12)
        return phi

    return run


def count_airfoil_calls(airfoil, run):
    """Airfoil evaluations made by one call of ``run`` (the dominant cost of the solve):
    calls of ``evaluate`` and of the sections made by the solver's fast path
    (``alpha_evaluator``, when the airfoil has one)."""
    calls = []
    original = airfoil.evaluate
    make_section = getattr(airfoil, "alpha_evaluator", None)

    def counting(alpha, Re, Mach):
        calls.append(np.size(alpha))
        return original(alpha, Re, Mach)

    def counting_section(Re, Mach):
        section = make_section(Re, Mach)
        if section is None:
            return None

        def counted(alpha):
            calls.append(np.size(alpha))
            return section(alpha)
        return counted

    airfoil.evaluate = counting
    if make_section is not None:
        airfoil.alpha_evaluator = counting_section
    try:
        run()
    finally:
        del airfoil.evaluate
        if make_section is not None:
            del airfoil.alpha_evaluator
    return calls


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


def wisdem_solvers():
    """WISDEM CCBlade calls of the same size (None if not importable)."""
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
    return {
        "ccblade_loads": lambda: plain.distributedAeroLoads(uinf, rpm, 0.0, 0.0),
        "ccblade_loads_derivs": lambda: with_derivs.distributedAeroLoads(uinf, rpm, 0.0, 0.0),
        # evaluate(): loads plus rotor thrust, torque and power (what BEMTGroup computes).
        "ccblade_evaluate": lambda: plain.evaluate([uinf], [rpm], [0.0]),
        "ccblade_evaluate_derivs": lambda: with_derivs.evaluate([uinf], [rpm], [0.0]),
    }


def group_level(airfoil, wisdem, repeat):
    """BEMTGroup (one node, 15 stations) at the level users call, side by side with WISDEM's
    CCBlade ``evaluate`` when importable (see the module docstring for what each computes).

    Candidates, interleaved: ``run_model`` and ``run_model`` + ``compute_totals`` (thrust,
    torque, efficiency wrt chord, theta, omega, v, Rhub, Rtip) of ``BEMTGroup(fused=True)``
    (one :class:`propnoise.bemt.BEMTComp`) and of the default ``fused=False`` (the four
    components InflowComp -> LoadsComp -> ThrustTorqueComp -> PowerEfficiencyComp); CCBlade
    ``evaluate`` with ``derivatives`` off and on.
    """
    design = ["chord", "theta", "omega", "v", "Rhub", "Rtip"]
    outs = ["thrust", "torque", "efficiency"]
    fused, parts = make_problem(airfoil, 1, fused=True), make_problem(airfoil, 1)
    free = make_problem(airfoil, 1, fused=True, matrix_free=True)

    def with_totals(p):
        def fn():
            p.run_model()
            p.compute_totals(of=outs, wrt=design)
        return fn

    fns = {"run": fused.run_model, "run_totals": with_totals(fused),
           "free_run": free.run_model, "free_run_totals": with_totals(free),
           "parts_run": parts.run_model, "parts_run_totals": with_totals(parts)}
    if wisdem is not None:
        fns["cc"] = wisdem["ccblade_evaluate"]
        fns["cc_derivs"] = wisdem["ccblade_evaluate_derivs"]
    t = best_times_interleaved(fns, 20, repeat)
    totals = {}
    for p in (fused, free, parts):
        p.run_model()
        totals[id(p)] = p.compute_totals(of=outs, wrt=design)
    assert np.array_equal(fused["thrust"], parts["thrust"])
    assert np.array_equal(free["thrust"], parts["thrust"])
    for key, ref in totals[id(fused)].items():
        assert np.allclose(totals[id(free)][key], ref, rtol=1e-12, atol=0.0), key
    print(f"  BEMTGroup(fused=True) run_model (1 node)   {t['run'] * 1e3:8.3f} ms "
          f"(matrix_free=True {t['free_run'] * 1e3:.3f} ms; "
          f"four components: {t['parts_run'] * 1e3:.3f} ms)")
    print(f"  run_model + compute_totals (3 x 6 inputs)  {t['run_totals'] * 1e3:8.3f} ms "
          f"(matrix_free=True {t['free_run_totals'] * 1e3:.3f} ms; "
          f"four components: {t['parts_run_totals'] * 1e3:.3f} ms)")
    print(f"  compute_totals alone (difference)          "
          f"{(t['run_totals'] - t['run']) * 1e3:8.3f} ms "
          f"(matrix_free=True {(t['free_run_totals'] - t['free_run']) * 1e3:.3f} ms)")
    if wisdem is None:
        print("  WISDEM CCBlade: not installed, no group-level ratio")
        return t
    print(f"  WISDEM CCBlade evaluate, same run          {t['cc'] * 1e3:8.3f} ms "
          f"(with derivatives {t['cc_derivs'] * 1e3:.3f} ms)")
    print(f"  RATIO run_model / CCBlade evaluate          {t['free_run'] / t['cc']:8.3f} "
          f"matrix_free=True ({t['run'] / t['cc']:.3f} sparse partials, "
          f"four components {t['parts_run'] / t['cc']:.3f}; target <= 0.5)")
    print(f"  RATIO run_model + compute_totals / CCBlade evaluate with derivatives "
          f"{t['free_run_totals'] / t['cc_derivs']:.3f} matrix_free=True "
          f"({t['run_totals'] / t['cc_derivs']:.3f} sparse partials, four components "
          f"{t['parts_run_totals'] / t['cc_derivs']:.3f}; target <= 0.5)")
    return t


def incidence(airfoil, repeat):
    """The azimuth-resolved model against the axial one (one node), side by side."""
    axial_outs = ["thrust", "torque", "efficiency"]
    axial_design = ["chord", "theta", "omega", "v", "Rhub", "Rtip"]
    az_outs = axial_outs + ["inplane_force", "inplane_moment"]
    az_design = ["chord", "theta", "omega", "hub_velocity_rotor", "Rhub", "Rtip"]

    def run_and_totals(p, outs, design):
        def fn():
            p.run_model()
            p.compute_totals(of=outs, wrt=design)
        return fn

    counts = (6, 12, 24, 48)
    problems = {"axial": make_problem(airfoil, 1)}
    problems.update({na: make_problem(airfoil, 1, num_azimuths=na) for na in counts})
    fns = {"axial": run_and_totals(problems["axial"], axial_outs, axial_design)}
    fns.update({na: run_and_totals(problems[na], az_outs, az_design) for na in counts})
    # The axial outputs only, at 24 azimuths (the like-for-like ratio).
    fns["24_axial_outputs"] = run_and_totals(problems[24], axial_outs, az_design)
    t = best_times_interleaved(fns, 10, repeat)
    print("  propeller at incidence (15 deg), 1 node, run_model + compute_totals:")
    print(f"    axial model (num_azimuths=1)             {t['axial'] * 1e3:8.3f} ms")
    for na in counts:
        print(f"    num_azimuths = {na:2d}                       {t[na] * 1e3:8.3f} ms "
              f"({t[na] / na * 1e3:.3f} ms per azimuth)")
    print(f"    24 azimuths, thrust/torque/efficiency     {t['24_axial_outputs'] * 1e3:8.3f} ms")
    print(f"  RATIO 24 azimuths / axial (all outputs)     {t[24] / t['axial']:8.3f} (target <= 10)")
    print(f"  RATIO 24 azimuths / axial (same outputs)    "
          f"{t['24_axial_outputs'] / t['axial']:8.3f}")
    print(f"  RATIO per-azimuth time 48 / 6               "
          f"{(t[48] / 48) / (t[6] / 6):8.3f} (linear: <= 1)")
    print(f"  RATIO time 48 / 24 azimuths                 {t[48] / t[24]:8.3f} (linear: <= 2)")
    slope, intercept = np.polyfit(counts, [t[na] for na in counts], 1)
    print(f"  least-squares line: {intercept * 1e3:.3f} ms + {slope * 1e3:.3f} ms per azimuth")
    return t


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--airfoil", default="mh117", help="'mh117' (default) or 'analytic'")
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--incidence-only", action="store_true",
                        help="only the propeller-at-incidence (num_azimuths) timings")
    parser.add_argument("--group-only", action="store_true",
                        help="only the BEMTGroup vs WISDEM CCBlade timings (group_level)")
    args = parser.parse_args(argv)
    try:
        airfoil, name = get_airfoil(args.airfoil)
    except (ImportError, FileNotFoundError, ValueError) as err:
        print(f"could not load airfoil {args.airfoil!r} ({err}); using the analytic one")
        airfoil, name = get_airfoil("analytic")
    print(f"BEMT benchmark: X-57 case, {NR} stations, B = {B}, airfoil = {name}, "
          f"best of {args.repeat} repeats, CPU time (load average {os.getloadavg()[0]:.2f})")
    if args.incidence_only:
        incidence(airfoil, args.repeat)
        return
    if args.group_only:
        group_level(airfoil, wisdem_solvers(), args.repeat)
        return

    kernel, reference = kernel_solver(airfoil), brentq_solver(airfoil)
    phi_kernel, phi_ref = kernel()[0], reference()
    calls = count_airfoil_calls(airfoil, kernel)
    guess = warm_guess(airfoil)
    warm_calls = count_airfoil_calls(airfoil, lambda: kernel(guess))
    candidates = {"kernel": kernel, "kernel_warm": lambda: kernel(guess), "brentq": reference}
    numbers = {"kernel": 50, "kernel_warm": 50, "brentq": 3}
    wisdem = wisdem_solvers()
    if wisdem is not None:
        candidates.update(wisdem)
        numbers.update({k: 20 for k in wisdem})
    t = best_times_interleaved(candidates, numbers, args.repeat)
    t_af = best_time(lambda: airfoil.evaluate(np.full(NR, 0.05), np.full(NR, 1e6),
                                              np.full(NR, 0.3)), 200, args.repeat)
    print(f"  airfoil.evaluate (15 points)               {t_af * 1e6:8.1f} us")
    print(f"  kernel solve_inflow (1 node)               {t['kernel'] * 1e3:8.3f} ms "
          f"({len(calls)} airfoil calls, {sum(calls)} points)")
    print(f"  same, warm start from the 1 %-rpm solution {t['kernel_warm'] * 1e3:8.3f} ms "
          f"({len(warm_calls)} airfoil calls)")
    print(f"  per-station scipy brentq loop (1 node)     {t['brentq'] * 1e3:8.3f} ms "
          f"(max |phi difference| {np.max(np.abs(phi_ref - phi_kernel)):.1e} rad)")
    if wisdem is None:
        print("  WISDEM CCBlade: not installed (pip install wisdem), skipped")
        print(f"  RATIO kernel / per-station brentq          {t['kernel'] / t['brentq']:8.3f}")
    else:
        print(f"  WISDEM CCBlade distributedAeroLoads        {t['ccblade_loads'] * 1e3:8.3f} ms "
              f"(with derivatives {t['ccblade_loads_derivs'] * 1e3:.3f} ms)")
        print(f"  WISDEM CCBlade evaluate (T, Q, P)          "
              f"{t['ccblade_evaluate'] * 1e3:8.3f} ms "
              f"(with derivatives {t['ccblade_evaluate_derivs'] * 1e3:.3f} ms)")
        print(f"  RATIO kernel / CCBlade distributedAeroLoads "
              f"{t['kernel'] / t['ccblade_loads']:7.3f}")
        print(f"  RATIO kernel / per-station brentq          {t['kernel'] / t['brentq']:8.3f}")

    group_level(airfoil, wisdem, args.repeat)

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

    incidence(airfoil, args.repeat)


if __name__ == "__main__":
    main()
