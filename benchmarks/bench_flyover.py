"""Benchmark of the flyover noise: design-size totals and map-size memory.

Run:  python benchmarks/bench_flyover.py [--quick] [--map-observers N ...] [--only PART ...]

(design) Design size -- 50 trajectory nodes x 3 microphones x 32 times x 3 blades x 15
    stations, rigid ground, ISO 9613-1 absorption (the X-57 cruise propeller in level flight at
    300 m): wall time of run_model and of compute_totals of ``lamax`` and ``sel`` (3 + 3
    responses, reverse mode) with respect to the blade and path inputs (chord, radii, dradii,
    Np, Tp, omega, hub_position, hub_velocity, time), best of several repeats, and their ratio
    (goal: totals <= 3x run_model).
(takeoff) Take-off size -- the noise problem of the take-off study's reported levels
    (cases/takeoff study.evaluate_noise: the 59 nodes of noise_grid_ptau over the climb-out, the
    3 microphones seen by both wingtip propellers, i.e. 6 observers of one propeller's group,
    32 times, 3 blades, 15 stations) built directly with GroundNoiseGroup, broadband on
    (defaults: 30 bands, 32 source azimuths), impedance ground, ISO 9613-1, LAmax and SEL of
    ``la_total``: run_model and compute_totals (12 responses, rev, with respect to the inputs
    above plus alpha, phi, cl, cd and flow_resistivity), both after a change of the inputs, in
    back-to-back pairs (run, then run + totals); the headline is the median of the pairs'
    ratios (the ratio of the best times is printed too); goal run_model + compute_totals <= 3x
    run_model.
(map) Map size -- 50 nodes x N ground observers (default N = 1,000, 2,500 and 10,000) x 16
    times x 3 blades x 15 stations, free field (ground="none"; a rigid ground doubles the
    work), ISO 9613-1 absorption, run_model only with ``setup(derivatives=False)`` (a map needs
    no derivative vectors): wall and CPU time and the peak resident memory of a fresh process
    running that one map (resource.getrusage; the same process with a 1-observer map gives
    the baseline of Python + numpy + OpenMDAO, subtracted), per (node x observer x time)
    point, and at N = 1,000 the same for a few ``chunk_sources`` settings. Flat per-point
    numbers mean memory linear in nodes x observers x times; the chunk setting bounds the
    temporaries of the F1A evaluation (the outputs -- p, t and the levels -- and their
    OpenMDAO vectors are the linear part).
(bbmap) Total-level map -- the map above with broadband on (30 bands, MAP_SOURCE_AZIMUTHS
    source azimuths), LAmax/SEL of ``la_total``: the same fresh-process peaks, per
    (node x observer x band), and at N = 1,000 for a few ``chunk_observers`` settings.

Nothing here asserts: the numbers are measured side by side in one run and printed.
"""

import argparse
import json
import resource
import subprocess
import sys
import time

import numpy as np
import openmdao.api as om

from propnoise.flyover import GroundNoiseGroup, NoiseMetricsComp

#: The BEMT outputs the broadband model reads (promoted with their BEMT names).
BROADBAND_WRT = ["alpha", "phi", "cl", "cd"]
WRT = ["chord", "radii", "dradii", "Np", "Tp", "omega", "hub_position", "hub_velocity", "time"]


def x57_problem(num_nodes, observers, num_times=32, num_radial=15, metrics=True,
                chunk_sources=None, mode="rev", ground="rigid", derivatives=True):
    """X-57 cruise propeller (R = 0.75 m, 3 blades, 236 rad/s, 77.2 m/s) level at 300 m."""
    no = len(observers)
    prob = om.Problem(reports=False)
    opts = {} if chunk_sources is None else {"chunk_sources": chunk_sources}
    prob.model.add_subsystem(
        "ground_noise", GroundNoiseGroup(num_nodes=num_nodes, num_observers=no,
                                         num_radial=num_radial, num_blades=3,
                                         num_times=num_times, area_coefficient=0.08,
                                         ground=ground, **opts),
        promotes=["*"])
    if metrics:
        prob.model.add_subsystem("metrics", NoiseMetricsComp(num_nodes=num_nodes,
                                                             num_observers=no),
                                 promotes=["*"])
    prob.setup(mode=mode, derivatives=derivatives)
    speed, height = 77.2, 300.0
    time_s = np.linspace(-20.0, 20.0, num_nodes)
    prob.set_val("time", time_s)
    prob.set_val("hub_position", np.column_stack([speed * time_s, np.zeros(num_nodes),
                                                  np.full(num_nodes, height)]))
    prob.set_val("hub_velocity", np.tile([speed, 0.0, 0.0], (num_nodes, 1)))
    prob.set_val("observer_position", observers)
    edges = np.linspace(0.15, 0.75, num_radial + 1)
    x = np.linspace(0.0, 1.0, num_radial)
    prob.set_val("radii", np.tile(0.5 * (edges[1:] + edges[:-1]), (num_nodes, 1)))
    prob.set_val("dradii", np.tile(np.diff(edges), (num_nodes, 1)))
    prob.set_val("chord", np.tile(0.12 - 0.05 * x, (num_nodes, 1)))
    prob.set_val("Np", np.tile(50.0 + 600.0 * x**2 * np.sqrt(1.0 - 0.9 * x), (num_nodes, 1)))
    prob.set_val("Tp", np.tile(20.0 + 150.0 * x * np.sqrt(1.0 - 0.9 * x), (num_nodes, 1)))
    prob.set_val("omega", 236.0 * np.ones(num_nodes))
    prob.set_val("c0", 340.3 * np.ones(num_nodes))
    prob.set_val("rho", 1.19 * np.ones(num_nodes))
    return prob


def best_of(fn, repeats):
    """Best wall and best CPU (process) time of ``repeats`` calls; the machine is shared, so
    the CPU time of this single-threaded process is the steadier number."""
    wall, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return min(wall), min(cpu)


def design_size(repeats):
    mics = np.array([[0.0, 0.0, 1.2], [0.0, -150.0, 1.2], [500.0, 150.0, 1.2]])
    prob = x57_problem(50, mics)
    prob.run_model()
    run = best_of(prob.run_model, repeats)

    def totals():
        # a new point each time, so the derivative data is rebuilt as in an optimization
        prob.set_val("omega", prob.get_val("omega") * (1.0 + 1e-9))
        prob.run_model()
        prob.compute_totals(of=["lamax", "sel"], wrt=WRT)

    both = best_of(totals, repeats)
    tot = (both[0] - run[0], both[1] - run[1])
    print("(a) design size: 50 nodes x 3 mics x 32 times x 3 blades x 15 stations, rigid "
          "ground, ISO 9613-1")
    print("                          wall ms    CPU ms")
    print(f"    run_model           {run[0] * 1e3:8.1f}  {run[1] * 1e3:8.1f}")
    print(f"    compute_totals      {tot[0] * 1e3:8.1f}  {tot[1] * 1e3:8.1f}   (lamax, sel: "
          f"6 responses, {sum(prob.get_val(w).size for w in WRT)} inputs, rev)")
    print(f"    ratio totals / run  {tot[0] / run[0]:8.2f}  {tot[1] / run[1]:8.2f}   "
          "(goal <= 3)")
    return run, tot


def set_broadband_inputs(prob, num_nodes, num_radial):
    """BEMT-like section state of a loaded propeller (alpha, phi, cl, cd per station)."""
    x = np.linspace(0.0, 1.0, num_radial)
    prob.set_val("alpha", np.tile(0.06 + 0.03 * x, (num_nodes, 1)))
    prob.set_val("phi", np.tile(0.65 - 0.4 * x, (num_nodes, 1)))
    prob.set_val("cl", np.tile(0.55 + 0.25 * x, (num_nodes, 1)))
    prob.set_val("cd", np.tile(0.012 + 0.004 * x, (num_nodes, 1)))


def takeoff_size():
    """The take-off study's full noise grid (cases/takeoff: study.evaluate_noise): nodes of
    noise_grid_ptau over the climb-out (600 m to 4000 m of range), the three microphones seen
    by both wingtip propellers (6 observers of one propeller's group), 32 times, 3 blades,
    15 stations."""
    from propnoise.cases import x57
    from propnoise.cases.takeoff import aircraft, trajectory
    from propnoise.cases.takeoff import noise_group as ng

    ptau = ng.noise_grid_ptau(trajectory.RUNWAY_LENGTH_M, trajectory.X_FINAL_M)
    x_range = trajectory.RUNWAY_LENGTH_M + 0.5 * (ptau + 1.0) * (
        trajectory.X_FINAL_M - trajectory.RUNWAY_LENGTH_M)
    mics = np.array(list(ng.MICROPHONES.values()))
    observers = np.concatenate([mics, mics + np.array([0.0, 2.0 * aircraft.PROPELLER_Y_M, 0.0])])
    return x_range, observers, ng.NUM_TIMES, x57.NUM_RADIAL, x57.NUM_BLADES


def takeoff_problem(ground="impedance", broadband=True, mode="rev", options=None):
    """GroundNoiseGroup at the take-off study's size: a straight climb (8 % gradient from 15 m
    at the runway end, 42 m/s, 270 rad/s), broadband on, LAmax/SEL of la_total."""
    x_range, observers, nt, nr, nb = takeoff_size()
    nn, no = x_range.size, len(observers)
    prob = om.Problem(reports=False)
    prob.model.add_subsystem(
        "ground_noise", GroundNoiseGroup(num_nodes=nn, num_observers=no, num_radial=nr,
                                         num_blades=nb, num_times=nt, area_coefficient=0.08,
                                         ground=ground, broadband=broadband,
                                         **(options or {})),
        promotes=["*"])
    prob.model.add_subsystem("metrics", NoiseMetricsComp(
        num_nodes=nn, num_observers=no, level="la_total" if broadband else "la"),
        promotes=["*"])
    prob.setup(mode=mode)
    speed, gradient = 42.0, 0.08
    height = 15.0 + gradient * (x_range - x_range[0])
    cos_g = 1.0 / np.sqrt(1.0 + gradient**2)
    prob.set_val("time", (x_range - x_range[0]) / (speed * cos_g))
    prob.set_val("hub_position", np.column_stack([x_range, np.zeros(nn), height]))
    prob.set_val("hub_velocity", np.tile([speed * cos_g, 0.0, speed * cos_g * gradient],
                                         (nn, 1)))
    prob.set_val("observer_position", observers)
    edges = np.linspace(0.15, 0.76, nr + 1)
    x = np.linspace(0.0, 1.0, nr)
    prob.set_val("radii", np.tile(0.5 * (edges[1:] + edges[:-1]), (nn, 1)))
    prob.set_val("dradii", np.tile(np.diff(edges), (nn, 1)))
    prob.set_val("chord", np.tile(0.12 - 0.05 * x, (nn, 1)))
    prob.set_val("Np", np.tile(80.0 + 900.0 * x**2 * np.sqrt(1.0 - 0.9 * x), (nn, 1)))
    prob.set_val("Tp", np.tile(30.0 + 200.0 * x * np.sqrt(1.0 - 0.9 * x), (nn, 1)))
    prob.set_val("omega", 270.0 * np.ones(nn))
    prob.set_val("c0", 340.3 * np.ones(nn))
    prob.set_val("rho", 1.225 * np.ones(nn))
    if broadband:
        set_broadband_inputs(prob, nn, nr)
    return prob


def takeoff_totals(repeats, ground="impedance", options=None):
    prob = takeoff_problem(ground=ground, options=options)
    nn, no = prob.get_val("la_total").shape
    wrt = WRT + BROADBAND_WRT + (["flow_resistivity"] if ground == "impedance" else [])
    prob.run_model()

    # Both candidates move the inputs first (nothing computed at the last point is reused).
    # Each repeat times one run_model, then one run_model + compute_totals right after it: the
    # pair sees the same machine speed (this shared machine's speed drifts by tens of % over
    # a minute), so the median of the pairs' ratios is the headline; the ratio of the best
    # times of each is printed too.
    def moved():
        prob.set_val("omega", prob.get_val("omega") * (1.0 + 1e-9))

    prob.compute_totals(of=["lamax", "sel"], wrt=wrt)  # warm: the first call sets things up
    pairs = []
    for _ in range(repeats):
        moved()
        t0, c0 = time.perf_counter(), time.process_time()
        prob.run_model()
        t1, c1 = time.perf_counter(), time.process_time()
        moved()
        prob.run_model()
        prob.compute_totals(of=["lamax", "sel"], wrt=wrt)
        t2, c2 = time.perf_counter(), time.process_time()
        pairs.append(((t1 - t0, c1 - c0), (t2 - t1, c2 - c1)))
    run = tuple(min(p[0][k] for p in pairs) for k in range(2))
    both = tuple(min(p[1][k] for p in pairs) for k in range(2))
    tot = (both[0] - run[0], both[1] - run[1])
    ratios = [np.median([p[1][k] / p[0][k] for p in pairs]) for k in range(2)]
    spread = [(min(p[1][k] / p[0][k] for p in pairs), max(p[1][k] / p[0][k] for p in pairs))
              for k in range(2)]
    _, _, nt, nr, nb = takeoff_size()
    print(f"(a) take-off size: {nn} nodes x {no} observers (3 microphones x 2 propellers) x "
          f"{nt} times x {nb} blades x {nr} stations, broadband on, ground={ground!r}, "
          "ISO 9613-1, LAmax/SEL of la_total")
    print("                          wall ms    CPU ms   (best of the repeats)")
    print(f"    run_model           {run[0] * 1e3:8.1f}  {run[1] * 1e3:8.1f}")
    print(f"    compute_totals      {tot[0] * 1e3:8.1f}  {tot[1] * 1e3:8.1f}   (lamax, sel: "
          f"{2 * no} responses, {sum(prob.get_val(w).size for w in wrt)} inputs, rev)")
    print(f"    ratio of the bests  {both[0] / run[0]:8.2f}  {both[1] / run[1]:8.2f}")
    print(f"    (run + totals)/run  {ratios[0]:8.2f}  {ratios[1]:8.2f}   median of {repeats} "
          f"back-to-back pairs (CPU {spread[1][0]:.2f}-{spread[1][1]:.2f}; issue 18 goal: "
          "run_model + compute_totals <= 3x run_model)", flush=True)
    return run, tot


def ground_grid(num_observers, half_width=1500.0):
    side = int(round(np.sqrt(num_observers)))
    rows = int(np.ceil(num_observers / side))
    x, y = np.meshgrid(np.linspace(-half_width, half_width, side),
                       np.linspace(-half_width, half_width, rows))
    grid = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 1.2)])
    return grid[:num_observers]


MAP_TIMES = 16


#: Source-time stations per revolution of the map's broadband model (its default is 32; with
#: 3 blades, 8 staggered stations sample 24 distinct azimuths). Set through the option of the
#: broadband model whose name holds "azimuth" (the name is being changed in parallel).
MAP_SOURCE_AZIMUTHS = 8


def map_broadband_options():
    from propnoise.flyover.ground_noise_group import BROADBAND_OPTIONS
    return {k: MAP_SOURCE_AZIMUTHS for k in BROADBAND_OPTIONS if "azimuth" in k}


def x57_broadband_map(num_observers, options=None):
    """The map of (b) with broadband on: total (tones + broadband) levels, free field."""
    nn, nr = 50, 15
    observers = ground_grid(num_observers)
    prob = om.Problem(reports=False)
    prob.model.add_subsystem(
        "ground_noise", GroundNoiseGroup(num_nodes=nn, num_observers=num_observers,
                                         num_radial=nr, num_blades=3, num_times=MAP_TIMES,
                                         area_coefficient=0.08, ground="none", broadband=True,
                                         broadband_options=map_broadband_options(),
                                         **(options or {})),
        promotes=["*"])
    prob.model.add_subsystem("metrics", NoiseMetricsComp(num_nodes=nn,
                                                         num_observers=num_observers,
                                                         level="la_total"), promotes=["*"])
    prob.setup(derivatives=False)
    speed, height = 77.2, 300.0
    time_s = np.linspace(-20.0, 20.0, nn)
    prob.set_val("time", time_s)
    prob.set_val("hub_position", np.column_stack([speed * time_s, np.zeros(nn),
                                                  np.full(nn, height)]))
    prob.set_val("hub_velocity", np.tile([speed, 0.0, 0.0], (nn, 1)))
    prob.set_val("observer_position", observers)
    edges = np.linspace(0.15, 0.75, nr + 1)
    x = np.linspace(0.0, 1.0, nr)
    prob.set_val("radii", np.tile(0.5 * (edges[1:] + edges[:-1]), (nn, 1)))
    prob.set_val("dradii", np.tile(np.diff(edges), (nn, 1)))
    prob.set_val("chord", np.tile(0.12 - 0.05 * x, (nn, 1)))
    prob.set_val("Np", np.tile(50.0 + 600.0 * x**2 * np.sqrt(1.0 - 0.9 * x), (nn, 1)))
    prob.set_val("Tp", np.tile(20.0 + 150.0 * x * np.sqrt(1.0 - 0.9 * x), (nn, 1)))
    prob.set_val("omega", 236.0 * np.ones(nn))
    prob.set_val("c0", 340.3 * np.ones(nn))
    prob.set_val("rho", 1.19 * np.ones(nn))
    set_broadband_inputs(prob, nn, nr)
    return prob


def map_child(num_observers, chunk, kind="tonal"):
    """Run one map in this (fresh) process; print wall, CPU and peak RSS as JSON."""
    if kind == "tonal":
        prob = x57_problem(50, ground_grid(num_observers), num_times=MAP_TIMES,
                           chunk_sources=chunk, ground="none", derivatives=False)
        out = "sel"
    else:
        opts = {} if chunk is None else {"chunk_observers": chunk}
        prob = x57_broadband_map(num_observers, opts)
        out = "sel"
    t0, c0 = time.perf_counter(), time.process_time()
    prob.run_model()
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    peak_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss   # kB on Linux
    sel = prob.get_val(out)
    res = {"wall": wall, "cpu": cpu, "peak_mb": peak_kb / 1024.0, "sel_max": float(sel.max())}
    if kind != "tonal":
        res["num_bands"] = int(prob.get_val("spl_third_octave_total").shape[-1])
        res["la_total_max"] = float(prob.get_val("la_total").max())
    print(json.dumps(res))


def _run_child(num_observers, chunk, kind="tonal"):
    cmd = [sys.executable, __file__, "--map-child", str(num_observers), str(chunk or 0),
           "--map-kind", kind]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def map_size(observer_counts, chunks):
    print(f"(b) map size: 50 nodes x N observers x {MAP_TIMES} times x 3 blades x 15 stations, "
          "free field, run_model only, one fresh process per row")
    base = _run_child(1, None)["peak_mb"]
    print(f"    baseline (1 observer): peak RSS {base:.0f} MB")
    print("    observers  chunk_sources  wall s   CPU s   peak MB  above base MB   "
          "CPU us/point  bytes/point")
    rows = []
    for no in observer_counts:
        for chunk in ([None] + list(chunks) if no == observer_counts[0] else [None]):
            res = _run_child(no, chunk)
            points = 50 * no * MAP_TIMES
            extra = res["peak_mb"] - base
            label = "default" if chunk is None else str(chunk)
            print(f"    {no:9d}  {label:>13s}  {res['wall']:6.1f}  {res['cpu']:6.1f}  "
                  f"{res['peak_mb']:7.0f}  {extra:13.0f}  {res['cpu'] / points * 1e6:13.2f}"
                  f"  {extra * 1024**2 / points:11.1f}", flush=True)
            rows.append((no, chunk, res))
    return rows


def broadband_map_size(observer_counts, chunks):
    print(f"(c) total-level map: 50 nodes x N observers x {MAP_TIMES} times x 3 blades x 15 "
          f"stations, broadband on (30 bands, {MAP_SOURCE_AZIMUTHS} source azimuths), free field, "
          "LAmax/SEL of la_total, run_model only, one fresh process per row")
    base = _run_child(1, None, "broadband")
    print(f"    baseline (1 observer): peak RSS {base['peak_mb']:.0f} MB")
    print("    observers  chunk_observers  wall s   CPU s   peak MB  above base MB  "
          "CPU us/node-obs  bytes/node-obs-band")
    rows = []
    for no in observer_counts:
        for chunk in ([None] + list(chunks) if no == observer_counts[0] else [None]):
            res = _run_child(no, chunk, "broadband")
            pairs = 50 * no
            extra = res["peak_mb"] - base["peak_mb"]
            label = "default" if chunk is None else str(chunk)
            print(f"    {no:9d}  {label:>15s}  {res['wall']:6.1f}  {res['cpu']:6.1f}  "
                  f"{res['peak_mb']:7.0f}  {extra:13.0f}  {res['cpu'] / pairs * 1e6:15.1f}"
                  f"  {extra * 1024**2 / (pairs * res['num_bands']):19.1f}", flush=True)
            rows.append((no, chunk, res))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help="fewer repeats and a 1,000-observer map only")
    parser.add_argument("--map-observers", type=int, nargs="*", default=None)
    parser.add_argument("--skip-map", action="store_true", help="design size (a) only")
    parser.add_argument("--only", nargs="*", default=None,
                        choices=("design", "takeoff", "map", "bbmap"),
                        help="parts to run (default: all)")
    parser.add_argument("--map-child", type=int, nargs=2, default=None,
                        help=argparse.SUPPRESS)
    parser.add_argument("--map-kind", default="tonal", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.map_child:
        map_child(args.map_child[0], args.map_child[1] or None, args.map_kind)
        return
    parts = set(args.only or ("design", "takeoff", "map", "bbmap"))
    if args.skip_map:
        parts -= {"map", "bbmap"}
    repeats = 2 if args.quick else 4
    if "design" in parts:
        design_size(repeats=repeats)
    if "takeoff" in parts:
        takeoff_totals(repeats=2 * repeats)  # pairs: the median needs a few
    counts = args.map_observers or ([250, 1000] if args.quick else [1000, 2500, 10000])
    if "map" in parts:
        map_size(counts, chunks=(65536, 524288))
    if "bbmap" in parts:
        broadband_map_size(counts, chunks=(16, 64))


if __name__ == "__main__":
    main()
