"""The docs' results tables and figures, generated from the results folders (so they cannot
drift from the code that made them).

    python -m propnoise.cases.report [--results results] [--output docs] [--no-figures]

Reads, under ``--results`` (each one optional; a missing folder gets a page saying so):

* ``x57_case1/``, ``x57_case2/``, ``x57_case2_dmax3/`` — ``results.json`` of the X-57 sweeps
  (``examples/x57_case1.py``, ``examples/x57_case2.py [--diameter-max 3.0]``);
* ``x57_case1_oaspl_a_total/`` (and ``x57_case1_oaspl_a_total_tripped/``, the same with a
  tripped boundary layer) and ``x57_case2_oaspl_a_total/`` — the fronts constrained on the
  A-weighted total (``examples/x57_caseN.py --metric oaspl_a_total``); the broadband tables
  re-run the model at the stored designs;
* ``x57_case1_analytic/``, ``x57_case2_analytic/`` — the fronts with the smooth section model
  (``--airfoil analytic``), the cross-check table;
* ``x57_trade/`` (or ``x57_trade_study/``) — the Dask trade study's point records
  (``examples/x57_trade_study.py``);
* ``x57_takeoff/`` and ``x57_takeoff_tones_rigid/`` — the take-off fronts (on the total over
  grass at incidence, and on the tones over a rigid ground with axial propellers).

Writes ``OUTPUT/results/*.md`` (Markdown tables, each headed by the command that made the
results, the versions recorded in the results file and what a rerun reproduces; the guide pages
include them with MyST's ``{include}``) and, unless ``--no-figures``, redraws the figures into
``OUTPUT/figures/`` with the studies' own plotting functions.

Versions are read from a results file's ``"versions"`` field (``{"propnoise": ..., "numpy":
..., "scipy": ..., "openmdao": ...}``); a file without it is reported as "not recorded", next to
the versions the report itself ran with.
"""

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

#: Packages whose versions decide the numbers (a rerun is bit-identical only with the same).
VERSION_PACKAGES = ("propnoise", "numpy", "scipy", "openmdao")

#: Results folders (under ``--results``) and the command that makes each.
COMMANDS = {
    "x57_case1": "python examples/x57_case1.py",
    "x57_case2": "python examples/x57_case2.py",
    "x57_case2_dmax3": "python examples/x57_case2.py --diameter-max 3.0",
    "x57_case1_oaspl_a_total": "python examples/x57_case1.py --metric oaspl_a_total "
                               "--maxiter 400",
    "x57_case1_oaspl_a_total_tripped": "python examples/x57_case1.py --metric oaspl_a_total "
                                       "--maxiter 400 --boundary-layer tripped",
    "x57_case2_oaspl_a_total": "python examples/x57_case2.py --metric oaspl_a_total "
                               "--maxiter 400",
    "x57_case1_analytic": "python examples/x57_case1.py --airfoil analytic",
    "x57_case2_analytic": "python examples/x57_case2.py --airfoil analytic",
    "x57_trade": "python examples/x57_trade_study.py",
    "x57_takeoff": "python examples/x57_takeoff.py --points 5 --final-delta -8",
    "x57_takeoff_tones_rigid": "python examples/x57_takeoff.py --metric la --ground rigid "
                               "--incidence off --output results/x57_takeoff_tones_rigid",
}
TRADE_FOLDERS = ("x57_trade", "x57_trade_study")
REPRODUCE = ("A rerun of the same command reproduces these numbers bit for bit only with the "
             "same versions of propnoise, numpy, scipy and OpenMDAO (and the same BLAS); with "
             "other versions expect differences in the last digits of the levels and "
             "efficiencies and different iteration counts; times differ with the machine and "
             "its load.")


# ----------------------------------------------------------------------------- reading
def load_json(path):
    """``results.json`` of a folder (or a file); a sweep's targets from ``sweep_settings.json``
    are added as ``"_targets"`` when that file is next to it."""
    path = Path(path)
    if path.is_dir():
        path = path / "results.json"
    data = json.loads(path.read_text())
    settings = path.parent / "sweep_settings.json"
    if isinstance(data, dict) and settings.exists():
        try:
            found = json.loads(settings.read_text())
        except ValueError:
            found = None
        if isinstance(found, dict):
            data.setdefault("settings", found)
            if isinstance(found.get("targets"), list):
                data["_targets"] = found["targets"]
    return data


def current_versions():
    """Versions of :data:`VERSION_PACKAGES` in this interpreter ("not installed" if absent)."""
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for name in VERSION_PACKAGES:
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = "not installed"
    return out


def recorded_versions(data):
    """``{package: version or None}`` from a results dict's ``versions`` field (any shape)."""
    versions = data.get("versions") if isinstance(data, dict) else None
    if not isinstance(versions, dict):
        versions = {}
    lowered = {str(k).lower(): v for k, v in versions.items()}
    return {name: (str(lowered[name]) if lowered.get(name) is not None else None)
            for name in VERSION_PACKAGES}


def versions_text(data):
    """One sentence naming the versions that made ``data`` (or saying they were not recorded)."""
    rec = recorded_versions(data)
    if all(v is None for v in rec.values()):
        now = current_versions()
        return ("Versions: not recorded in the results file (this report ran with "
                + ", ".join(f"{k} {v}" for k, v in now.items()) + ").")
    return "Versions: " + ", ".join(f"{k} {v if v is not None else 'not recorded'}"
                                    for k, v in rec.items()) + "."


def header(title, command, data, extra=""):
    commands = [command] if isinstance(command, str) else list(command)
    made = " and ".join(f"`{c}`" for c in commands)
    lines = ["<!-- generated by `python -m propnoise.cases.report`: do not edit by hand -->",
             "", f"**{title}** — made by {made}. {versions_text(data)} {REPRODUCE}"]
    if extra:
        lines[-1] += " " + extra
    return "\n".join(lines) + "\n\n"


def absent(title, folder, command, what="results.json"):
    return ("<!-- generated by `python -m propnoise.cases.report`: do not edit by hand -->\n\n"
            f"**{title}**: not in this build of the docs — `{folder}/{what}` was absent "
            f"when the report ran. `{command}` makes it; rerun `python -m "
            "propnoise.cases.report` afterwards.\n")


# ----------------------------------------------------------------------------- numbers
def _num(value, fmt, missing="—"):
    if value is None:
        return missing
    try:
        value = float(value)
    except (TypeError, ValueError):
        return missing
    return format(value, fmt) if math.isfinite(value) else missing


def chord_centroid_m(point):
    """Chord-weighted mean radius of a blade, m (None if the point has no blade)."""
    if point.get("radii_m") is None or point.get("chord_m") is None:
        return None
    r, c = np.asarray(point["radii_m"], float), np.asarray(point["chord_m"], float)
    return float(np.sum(c * r) / np.sum(c))


def tip_helical_mach(point):
    """Tip helical Mach number at the X-57 flight condition."""
    from propnoise.cases import x57

    if point.get("omega_rad_s") is None or point.get("diameter_m") is None:
        return None
    c0 = x57.atmosphere_at_altitude()[1]
    tip = 0.5 * float(point["diameter_m"]) * float(point["omega_rad_s"])
    return math.hypot(x57.FLIGHT_SPEED_M_S, tip) / c0


def _cost(points, key):
    return sum(float(p.get(key) or 0.0) for p in points)


def _converged(points):
    return sum(p.get("success") is True for p in points)


def _backward_improved(points):
    return sum(p.get("backward_pass") == "improved" for p in points)


def _backward_visited(points):
    return sum(p.get("backward_pass") in ("improved", "kept") for p in points)


# ----------------------------------------------------------------------------- X-57 sweeps
def sweep_table(data):
    """The results table of an X-57 sweep (case 1 or 2) as Markdown."""
    points = data.get("points", [])
    case = data.get("case")
    eta0 = points[0].get("efficiency") if points else None
    if case == 2:
        cols = ["target ΔOASPL, dB", "achieved ΔOASPL, dB", "efficiency, %", "change, points",
                "diameter, m", "Ω, rad/s", "tip helical Mach"]
    else:
        cols = ["target ΔOASPL, dB", "achieved ΔOASPL, dB", "efficiency, %", "change, points",
                "thrust, N", "tip chord, cm", "chord centroid, cm"]
    cols += ["iterations", "evaluations", "time, s", "converged"]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for p in points:
        eta = p.get("efficiency")
        change = (100 * (eta - eta0) if eta is not None and eta0 is not None else None)
        row = [_num(p.get("delta_target_db"), "+.1f"), _num(p.get("delta_oaspl_db"), "+.3f"),
               _num(None if eta is None else 100 * eta, ".2f"), _num(change, "+.2f")]
        if case == 2:
            row += [_num(p.get("diameter_m"), ".3f"), _num(p.get("omega_rad_s"), ".1f"),
                    _num(tip_helical_mach(p), ".3f")]
        else:
            chord = p.get("chord_m")
            cen = chord_centroid_m(p)
            row += [_num(p.get("thrust_n"), ".2f"),
                    _num(None if chord is None else 100 * chord[-1], ".2f"),
                    _num(None if cen is None else 100 * cen, ".1f")]
        row += [str(p.get("iterations", "—")), str(p.get("model_evaluations", "—")),
                _num(p.get("wall_s"), ".1f"), "yes" if p.get("success") is True else "**no**"]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def sweep_page(data, folder):
    points = data.get("points", [])
    ref = data.get("oaspl_ref_db")
    metric = (data.get("settings") or {}).get("metric") or _metric_of(points)
    unit = "dB(A)" if metric and metric.startswith("oaspl_a") else "dB"
    title = {"x57_case1": "X-57 case 1", "x57_case2": "X-57 case 2, D<sub>max</sub> = 2.25 m",
             "x57_case2_dmax3": "X-57 case 2, D<sub>max</sub> = 3 m"}.get(folder, folder)
    from propnoise.cases.plotting import section_words

    section = section_words(data)
    extra = ((f"Section model: {section}. " if section else "")
             + f"Reference level (the unconstrained optimum): {_num(ref, '.2f')} {unit}; "
             f"{_converged(points)}/{len(points)} points converged, "
             f"{int(_cost(points, 'iterations'))} SLSQP iterations, "
             f"{int(_cost(points, 'model_evaluations'))} model evaluations and "
             f"{_cost(points, 'wall_s'):.1f} s of optimization in all (every start, retry and "
             f"backward-pass re-solve counted); the backward pass improved "
             f"{_backward_improved(points)} of the {_backward_visited(points)} points it "
             "re-solved.")
    extra += _incomplete(data, folder_path=None)
    if data.get("case") == 1:
        extra += " \"Chord centroid\" is the chord-weighted mean radius of the blade."
    return header(title, COMMANDS.get(folder, folder), data, extra) + sweep_table(data)


def _incomplete(data, folder_path=None):
    """A warning when the sweep's settings list more targets than it has points."""
    targets = data.get("_targets")
    n = len(data.get("points", []))
    if targets and n < len(targets):
        return (f" **Incomplete: {n} of {len(targets)} points** (the sweep was still running "
                "or was stopped; `--resume` finishes it).")
    return ""


def _metric_of(points):
    for p in points:
        if "oaspl_a_total_level_db" in p:
            return "oaspl_a_total"
        if "oaspl_a_level_db" in p:
            return "oaspl_a"
    return "oaspl"


def _ok(data):
    return [p for p in data.get("points", []) if p.get("success") is True
            and p.get("efficiency") is not None]


def _disk_limit(diameter):
    from propnoise.cases import x57

    rho = x57.atmosphere_at_altitude()[0]
    return 100 * x57.actuator_disk_efficiency(x57.THRUST_N, x57.FLIGHT_SPEED_M_S, rho, diameter)


def _halves(point, key):
    y = np.asarray(point[key], float)
    n = len(y) // 2
    return float(np.mean(y[:n])), float(np.mean(y[-n:]))


def paper_claims_table(case1=None, case2=None, dmax3=None):
    """The paper's Section III claims next to this run's numbers (Markdown), computed from the
    results; a sweep that is absent, or has fewer than two converged points, gives no rows."""
    rows = []
    if case1 is not None and len(_ok(case1)) >= 2:
        pts = _ok(case1)
        a, z = pts[0], pts[-1]
        ca, cz = 100 * chord_centroid_m(a), 100 * chord_centroid_m(z)
        ia, oa = np.rad2deg(_halves(a, "theta_rad"))
        iz, oz = np.rad2deg(_halves(z, "theta_rad"))
        rows.append(("Case 1: as ΔOASPL tightens, chord and twist move inboard",
                     f"chord centroid {ca:.1f} cm → {cz:.1f} cm; mean twist of the inner half "
                     f"{ia:.1f}° → {iz:.1f}°, of the outer half {oa:.1f}° → {oz:.1f}°",
                     "yes" if cz < ca else "no"))
        ra = 100 * a["radii_m"][int(np.argmax(a["np_n_per_m"]))]
        rz = 100 * z["radii_m"][int(np.argmax(z["np_n_per_m"]))]
        rows.append(("Case 1: the axial load moves from the tip to mid-span",
                     f"peak of Np at r = {ra:.0f} cm unconstrained, {rz:.0f} cm at "
                     f"{z['delta_target_db']:+.1f} dB", "yes" if rz < ra else "no"))
        lo = 100 * 0.01 + 1e-3
        on = [p for p in pts[1:] if 100 * p["chord_m"][-1] <= lo]
        tips = ", ".join(f"{100 * p['chord_m'][-1]:.2f} cm" for p in pts[-2:])
        rows.append(("Case 1: at −0.9 and −1.0 dB the tip chord bottoms out at 1 cm",
                     f"tip chord {tips}" + (f"; on the bound from {on[0]['delta_target_db']:+.1f}"
                                            " dB on" if on else ""),
                     "yes" if all(100 * p["chord_m"][-1] <= lo for p in pts[-2:]) else "no"))
        drop = 100 * (a["efficiency"] - z["efficiency"])
        rows.append(("Case 1: ~4% efficiency for 1 dB",
                     f"{drop:.1f} points for {abs(z['delta_target_db']):g} dB",
                     "yes" if 3.0 <= drop <= 5.0 else "no"))
        lim = _disk_limit(a["diameter_m"])
        eta = 100 * a["efficiency"]
        rows.append(("Case 1: 95.2% unconstrained",
                     f"{eta:.2f}% (actuator-disk limit at D = {a['diameter_m']:.2f} m: "
                     f"{lim:.1f}%)", "yes" if abs(eta - 95.2) <= 0.5 else
                     ("no, lower" if eta < 95.2 else "no, higher")))
    if case2 is not None and len(_ok(case2)) >= 2:
        pts = _ok(case2)
        a, z = pts[0], pts[-1]
        d = np.array([p["diameter_m"] for p in pts])
        dmax = max(d)
        rows.append(("Case 2: the diameter sits at its upper bound",
                     f"D = {d.min():.3f}–{d.max():.3f} m over the front",
                     "yes" if np.ptp(d) < 1e-3 and dmax >= 2.25 - 1e-3 else "no"))
        x = np.array([p["delta_oaspl_db"] for p in pts])
        w = np.array([p["omega_rad_s"] for p in pts])
        fit = np.polyval(np.polyfit(x, w, 1), x)
        r2 = 1 - np.sum((w - fit) ** 2) / np.sum((w - w.mean()) ** 2)
        rows.append(("Case 2: rotation rate falls almost linearly with ΔOASPL",
                     f"{w[0]:.1f} → {w[-1]:.1f} rad/s; a straight line fits with R² = {r2:.4f}",
                     "yes" if w[-1] < w[0] and r2 > 0.99 else "no"))
        mc = [100 * np.mean(p["chord_m"]) for p in (a, z)]
        mt = [np.rad2deg(np.mean(p["theta_rad"])) for p in (a, z)]
        pn = [max(p["np_n_per_m"]) for p in (a, z)]
        pt = [max(p["tp_n_per_m"]) for p in (a, z)]
        rows.append(("Case 2: chord and twist grow as Ω falls, axial load stays, circumferential "
                     "load grows",
                     f"mean chord {mc[0]:.1f} → {mc[1]:.1f} cm, mean twist {mt[0]:.1f}° → "
                     f"{mt[1]:.1f}°; peak Np {pn[0]:.0f} → {pn[1]:.0f} N/m, peak Tp {pt[0]:.0f}"
                     f" → {pt[1]:.0f} N/m",
                     "yes" if mc[1] > mc[0] and mt[1] > mt[0] and pt[1] > pt[0]
                     and abs(pn[1] - pn[0]) < 0.1 * pn[0] else "partly"))
        drop = 100 * (a["efficiency"] - z["efficiency"])
        rows.append(("Case 2: −5 dB for about 1% efficiency", f"{drop:.2f} points",
                     "yes (less)" if drop <= 1.2 else "no"))
        lim = _disk_limit(a["diameter_m"])
        rows.append(("Case 2: 99.0% unconstrained",
                     f"{100 * a['efficiency']:.2f}% (actuator-disk limit at D = "
                     f"{a['diameter_m']:.2f} m: {lim:.1f}%)",
                     "no — 99.0% is above the limit" if lim < 99.0 else "no"))
        if dmax3 is not None and len(_ok(dmax3)) >= 2:
            q = _ok(dmax3)
            rows.append(("D<sub>max</sub> 3 m shifts the front to higher efficiency",
                         f"{100 * (q[0]['efficiency'] - a['efficiency']):+.2f} points at 0 dB, "
                         f"{100 * (q[-1]['efficiency'] - z['efficiency']):+.2f} at "
                         f"{z['delta_target_db']:+.0f} dB; D = {q[0]['diameter_m']:.2f} m, "
                         f"Ω {q[0]['omega_rad_s']:.1f} → {q[-1]['omega_rad_s']:.1f} rad/s",
                         "yes" if q[0]["efficiency"] > a["efficiency"] else "no"))
    lines = ["<!-- generated by `python -m propnoise.cases.report`: do not edit by hand -->", "",
             "| paper (Section III) | this run | agrees? |", "|---|---|---|"]
    lines += [f"| {c} | {n} | {v} |" for c, n, v in rows]
    if not rows:
        lines = lines[:2] + ["No converged sweep was present when the report ran."]
    return "\n".join(lines) + "\n"


def costs_page(sweeps):
    """Iterations, evaluations and optimization time of every sweep present."""
    lines = ["<!-- generated by `python -m propnoise.cases.report`: do not edit by hand -->", "",
             "| sweep | optimization time, s | SLSQP iterations | model evaluations | "
             "points converged | backward pass improved | versions |",
             "|---|---|---|---|---|---|---|"]
    for folder, data in sweeps:
        pts = data.get("points", [])
        rec = recorded_versions(data)
        ver = ("not recorded" if all(v is None for v in rec.values())
               else ", ".join(f"{k} {v or '?'}" for k, v in rec.items()))
        lines.append(f"| `{COMMANDS.get(folder, folder)}` | {_cost(pts, 'wall_s'):.1f} | "
                     f"{int(_cost(pts, 'iterations'))} | "
                     f"{int(_cost(pts, 'model_evaluations'))} | "
                     f"{_converged(pts)}/{len(pts)} | {_backward_improved(pts)} of "
                     f"{_backward_visited(pts)} | {ver} |")
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- broadband
def broadband_rows(tonal, total, evaluate=None, broadband_options=None, total_word=""):
    """Rows (label, point, levels) of the broadband design table; ``evaluate(point)`` returns
    the levels of a stored design (default: re-run the tonal + broadband model, with
    ``broadband_options``); ``tonal`` None leaves out the tonal front's design."""
    if evaluate is None:
        from propnoise.cases.broadband_figures import evaluate_design

        def evaluate(point):
            return evaluate_design(point, broadband_options)
    designs = [("unconstrained optimum", total["points"][0]),
               (f"quietest on the A-weighted total{total_word} "
                f"({_num(total['points'][-1].get('delta_target_db'), '+.1f')} dB(A))",
                total["points"][-1])]
    if tonal is not None:
        designs.append((f"quietest on the tonal OASPL, the paper's constraint "
                        f"({_num(tonal['points'][-1].get('delta_target_db'), '+.1f')} dB)",
                        tonal["points"][-1]))
    return [(label, p, evaluate(p)) for label, p in designs]


def broadband_table(rows, case=1):
    """Efficiency and levels of the designs of :func:`broadband_rows`; case 1 adds the chord
    distribution, case 2 the diameter and the rotation rate."""
    cols = ["design", "efficiency, %", "tonal OASPL, dB", "tonal, dB(A)", "broadband, dB(A)",
            "total, dB(A)"]
    cols += (["diameter, m", "Ω, rad/s"] if case == 2 else
             ["chord centroid, cm", "peak chord, cm (at r, m)", "tip chord, cm"])
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for label, p, ev in rows:
        row = [label, f"{100 * float(ev['efficiency']):.2f}", f"{float(ev['oaspl']):.2f}",
               f"{float(ev['oaspl_a']):.2f}", f"{float(ev['oaspl_a_broadband']):.2f}",
               f"{float(ev['oaspl_a_total']):.2f}"]
        if case == 2:
            row += [_num(p.get("diameter_m"), ".3f"), _num(p.get("omega_rad_s"), ".1f")]
        else:
            c, r = np.asarray(p["chord_m"], float), np.asarray(p["radii_m"], float)
            k = int(np.argmax(c))
            row += [f"{100 * chord_centroid_m(p):.1f}", f"{100 * c[k]:.1f} ({r[k]:.2f})",
                    f"{100 * c[-1]:.2f}"]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def _front_costs(name, data):
    pts = data.get("points", [])
    return (f"the {name}: {_converged(pts)}/{len(pts)} converged, "
            f"{int(_cost(pts, 'iterations'))} iterations, {_cost(pts, 'wall_s'):.1f} s of "
            "optimization")


def broadband_page(tonal, total, evaluate=None, case=1):
    """Case ``case``'s fronts on the tonal OASPL and on the A-weighted total, compared by the
    tonal + broadband model (MH117, untripped) at their stored designs."""
    tonal_dir, total_dir = f"x57_case{case}", f"x57_case{case}_oaspl_a_total"
    extra = (f"The levels are re-evaluated by the tonal + broadband model (MH117, untripped) at "
             f"the designs stored in `{tonal_dir}/` and `{total_dir}/`; "
             f"{_front_costs('front on the total', total)}; "
             f"{_front_costs('tonal front', tonal)}. Versions of the tonal front: "
             f"{versions_text(tonal)[len('Versions: '):]}")
    return (header(f"X-57 case {case}, tonal against A-weighted total",
                   (COMMANDS[total_dir], COMMANDS[tonal_dir]), total, extra)
            + broadband_table(broadband_rows(tonal, total, evaluate), case))


def broadband_tripped_page(tripped, evaluate=None):
    """Case 1's front on the A-weighted total with a tripped boundary layer in BPM."""
    extra = ("The levels are re-evaluated with the tripped BPM model at the designs stored in "
             f"`x57_case1_oaspl_a_total_tripped/`; {_front_costs('front', tripped)}.")
    rows = broadband_rows(None, tripped, evaluate, {"boundary_layer": "tripped"},
                          ", tripped")
    return (header("X-57 case 1, A-weighted total with a tripped boundary layer",
                   COMMANDS["x57_case1_oaspl_a_total_tripped"], tripped, extra)
            + broadband_table(rows))


# ----------------------------------------------------------------------------- analytic
def _change_points(data):
    """Efficiency lost from the first to the last converged point, in points (or None)."""
    ok = _ok(data)
    if len(ok) < 2:
        return None
    return 100 * (ok[0]["efficiency"] - ok[-1]["efficiency"])


def _first_on_bound(data, bound_m=0.01, tol_m=1e-4):
    """Target of the first point whose tip chord is on ``bound_m`` (within ``tol_m``)."""
    for p in data.get("points", []):
        chord = p.get("chord_m")
        if chord is not None and abs(float(chord[-1]) - bound_m) <= tol_m:
            return p.get("delta_target_db")
    return None


def analytic_page(case1, case2, mh117_case1=None, mh117_case2=None):
    """The fronts with the smooth section model (``--airfoil analytic``) side by side, and the
    numbers that compare them with the MH117 fronts."""
    def col(data, fmt_row):
        return [fmt_row(p) for p in (data or {}).get("points", [])]

    left = col(case1, lambda p: [_num(p.get("delta_target_db"), "+.1f"),
                                 _num(100 * p["efficiency"] if p.get("efficiency") is not None
                                      else None, ".2f"),
                                 _num(100 * p["chord_m"][-1] if p.get("chord_m") else None,
                                      ".2f")])
    right = col(case2, lambda p: [_num(p.get("delta_target_db"), "+.1f"),
                                  _num(100 * p["efficiency"] if p.get("efficiency") is not None
                                       else None, ".2f"),
                                  _num(p.get("diameter_m"), ".2f"),
                                  _num(p.get("omega_rad_s"), ".1f")])
    cols = ["case 1 target, dB", "efficiency, %", "tip chord, cm", "", "case 2 target, dB",
            "efficiency, %", "D, m", "Ω, rad/s"]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for i in range(max(len(left), len(right))):
        a = left[i] if i < len(left) else ["", "", ""]
        b = right[i] if i < len(right) else ["", "", "", ""]
        lines.append("| " + " | ".join(a + [""] + b) + " |")

    def pair(fn, data, ref, fmt):
        mine = None if data is None else fn(data)
        theirs = None if ref is None else fn(ref)
        return f"{_num(mine, fmt)} (MH117: {_num(theirs, fmt)})"

    sentences = []
    if case1 is not None:
        last = _num(case1["points"][-1].get("delta_target_db"), "+.1f")
        sentences.append(f"case 1 pays {pair(_change_points, case1, mh117_case1, '.2f')} "
                         f"points of efficiency for {last} dB; its tip chord is on the 1 cm "
                         f"bound from {pair(_first_on_bound, case1, mh117_case1, '+.1f')} dB "
                         "on")
    if case2 is not None:
        last = _num(case2["points"][-1].get("delta_target_db"), "+.1f")
        d = [p.get("diameter_m") for p in case2.get("points", []) if p.get("diameter_m")]
        om_ = [p.get("omega_rad_s") for p in case2.get("points", []) if p.get("omega_rad_s")]
        sentences.append(f"case 2 pays {pair(_change_points, case2, mh117_case2, '.2f')} points "
                         f"for {last} dB, with D {_num(min(d) if d else None, '.3f')}–"
                         f"{_num(max(d) if d else None, '.3f')} m and Ω from "
                         f"{_num(om_[0] if om_ else None, '.1f')} to "
                         f"{_num(om_[-1] if om_ else None, '.1f')} rad/s")
    improved = sum(_backward_improved(d.get("points", [])) for d in (case1, case2) if d)
    extra = ("Compared with the MH117 fronts: " + "; ".join(sentences) + ". The backward pass "
             f"improved {improved} point(s) of the two analytic fronts.") if sentences else ""
    data = case1 if case1 is not None else case2
    commands = [COMMANDS[f] for f, d in (("x57_case1_analytic", case1),
                                         ("x57_case2_analytic", case2)) if d is not None]
    return (header("X-57 fronts with the smooth section model (analytic MH117 fit)", commands,
                   data, extra) + "\n".join(lines) + "\n")


# ----------------------------------------------------------------------------- trade study
def trade_records(folder):
    from propnoise.studies.runner import load_records

    return load_records(folder)


def trade_page(records, folder_name, study_info=None):
    from propnoise.studies.x57_trade import format_table, summary_table

    ok = [r for r in records if r.get("success") is True]
    wall = sum(float(r.get("wall_s") or 0.0) for r in records)
    found = [r.get("versions") for r in records]
    found += [(r.get("outputs") or {}).get("versions") for r in records]
    found.append((study_info or {}).get("versions"))
    versions = next((v for v in found if isinstance(v, dict)), None)
    extra = (f"{len(records)} points, {len(ok)} converged; {wall:.1f} s of task time in all "
             "(each point: the cold starts, then the constrained re-solves if the limit is "
             "active). A failed point is listed as failed, without numbers.")
    return (header("X-57 trade study", COMMANDS["x57_trade"], {"versions": versions}, extra)
            + format_table(summary_table(records)) + "\n")


# ----------------------------------------------------------------------------- take-off
def words(key):
    """A microphone or folder key in words: ``centreline_2500m`` -> ``centreline 2500 m``."""
    import re

    text = str(key).replace("_", " ")
    return re.sub(r"(\d)(m|km|s)\b", r"\1 \2", text)


TAKEOFF_TITLES = {
    "x57_takeoff": "X-57 take-off study",
    "x57_takeoff_tones_rigid": "X-57 take-off study on the tones, rigid ground, axial "
                               "propellers",
}


def _at_centreline(point, val):
    """``val`` (a series along the recorded trajectory of ``point``) at the x of the
    centreline microphone, by linear interpolation in x (None when not recorded)."""
    pos = point.get("position_m")
    mics = dict(zip(point.get("microphone_names") or [],
                    point.get("microphone_position_m") or [], strict=False))
    mic = mics.get("centreline_2500m")
    if pos is None or val is None or mic is None:
        return None
    x = np.asarray(pos, float)[:, 0]
    order = np.argsort(x)
    return float(np.interp(float(mic[0]), x[order], np.asarray(val, float)[order]))


def heard_levels(point, settings=None):
    """LAmax of the tones + broadband total per microphone (a dict by name) of a recorded
    take-off design re-evaluated with the default heard model: grass (impedance ground),
    propellers at incidence, broadband on, the reported noise grid and 32 samples."""
    from propnoise.cases.takeoff import noise_group as ng
    from propnoise.cases.takeoff import plotting as takeoff_plotting

    settings = settings or {}
    out = takeoff_plotting.noise_from_record(
        point, np.asarray(point["microphone_position_m"]),
        num_segments=settings.get("num_segments", 5), ground="impedance", incidence=True,
        broadband=True, num_times=ng.NUM_TIMES)
    return dict(zip(point["microphone_names"], (float(v) for v in out["lamax_total"]),
                    strict=True))


def _axial_table(points, mics):
    """Axial against pitched rotor (a record's ``axial`` block): levels axial -> pitched and
    the pitched rotor's mean thrust against the axial one over the noise nodes."""
    rows = [p for p in points if isinstance(p.get("axial"), dict)]
    if not rows:
        return ""
    keys = [("lamax_total_db", "LAmax total", mics[:1] + mics[1:]),
            ("lamax_db", "LAmax tones", mics[:1]), ("epnl_db", "EPNL", mics[:1])]
    cols = ["target ΔLAmax, dB"] + [f"{label} {words(m)}, axial → pitched"
                                   for key, label, ms in keys for m in ms]
    cols.append("thrust, pitched vs axial, %")
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for p in rows:
        ax = p["axial"]
        row = [_num(p.get("delta_target_db"), "+.1f")]
        for key, _, ms in keys:
            for m in ms:
                a, b = (ax.get(key) or {}).get(m), (p.get(key) or {}).get(m)
                if a is None or b is None:
                    row.append("—")
                else:
                    row.append(f"{_num(a, '.2f')} → {_num(b, '.2f')} ({_num(b - a, '+.2f')})")
        pitched = (p.get("noise_history") or {}).get("thrust_n")
        axial = ax.get("thrust_n")
        if pitched is not None and axial is not None:
            ratio = 100.0 * (np.asarray(pitched, float) / np.asarray(axial, float) - 1.0)
            row.append(f"{ratio.min():+.2f} … {ratio.max():+.2f}")
        else:
            row.append("—")
        lines.append("| " + " | ".join(row) + " |")
    model = rows[0]["axial"].get("model", "the axial rotor")
    return ("\n**Axial against pitched rotor**, the same designs re-evaluated with the axial "
            f"model ({model}) against the pitched rotor of the table above:\n\n"
            + "\n".join(lines) + "\n")


def takeoff_page(data, folder="x57_takeoff", heard=None):
    """A take-off front: limit, constrained level, energies, cruise efficiency (and the
    actuator-disk limit), the rotation rate and height over the centreline microphone, and at
    every microphone (names in words) the LAmax of the tones and, where recorded, of the tones
    + broadband total and the EPNL; the SEL of the tones and of the total at the centreline;
    with ``heard`` (a function of a record) the LAmax of each design heard with the default
    model; an axial-against-pitched table where the records hold one; the settings the front
    was made with."""
    points = data.get("points", [])
    mics = []
    for p in points:
        for name in (p.get("lamax_db") or {}):
            if name not in mics:
                mics.append(name)
    per_mic = [("lamax_db", "LAmax tones", "dB(A)")]
    if any(p.get("lamax_total_db") for p in points):
        per_mic.append(("lamax_total_db", "LAmax total", "dB(A)"))
    if any(p.get("epnl_db") for p in points):
        per_mic.append(("epnl_db", "EPNL", "EPNdB"))
    metric = data.get("metric") or (points[0].get("metric") if points else None)
    sel_keys = [(key, label) for key, label in (("sel_db", "tones"), ("sel_total_db", "total"))
                if any((p.get(key) or {}).get("centreline_2500m") is not None for p in points)]
    has_path = any(_at_centreline(p, p.get("omega_rad_s")) is not None for p in points)
    has_ideal = any(p.get("actuator_disk_efficiency") is not None for p in points)
    has_axial = any(isinstance(p.get("axial"), dict) for p in points)
    # the default heard model (grass, incidence, broadband) at designs made without it
    heard_mics = mics[:2]
    heard_values = ({id(p): heard(p) for p in points if p.get("chord_m") is not None}
                    if heard is not None else {})
    cols = (["target ΔLAmax, dB", "LAmax limit, dB(A)", "constrained LAmax, dB(A)",
             "mission energy, MJ", "climb energy, MJ", "cruise efficiency, %"]
            + (["η ideal, %"] if has_ideal else [])
            + [f"{label} {words(m)}, {unit}" for key, label, unit in per_mic for m in mics]
            + [f"SEL {label} centreline 2500 m, dB(A)" for _, label in sel_keys]
            + (["LAmax total centreline 2500 m, axial rotor, dB(A)"] if has_axial else [])
            + ([f"LAmax total {words(m)}, grass + incidence, dB(A)" for m in heard_mics]
               if heard_values else [])
            + (["Ω over the centreline microphone, rad/s", "h there, m"] if has_path else [])
            + ["iterations", "time, s", "converged"])
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for p in points:
        mj = [None if p.get(k) is None else p[k] / 1e6 for k in ("mission_energy_j",
                                                                 "climb_energy_j")]
        eta = p.get("efficiency")
        row = [_num(p.get("delta_target_db"), "+.1f"), _num(p.get("lamax_limit_db"), ".2f"),
               _num(p.get("lamax_constrained_db"), ".2f"), _num(mj[0], ".3f"),
               _num(mj[1], ".3f"), _num(None if eta is None else 100 * eta, ".2f")]
        if has_ideal:
            ideal = p.get("actuator_disk_efficiency")
            row.append(_num(None if ideal is None else 100 * ideal, ".1f"))
        row += [_num((p.get(key) or {}).get(m), ".2f") for key, _, _ in per_mic for m in mics]
        row += [_num((p.get(key) or {}).get("centreline_2500m"), ".2f") for key, _ in sel_keys]
        if has_axial:
            row.append(_num(((p.get("axial") or {}).get("lamax_total_db") or {})
                            .get("centreline_2500m"), ".2f"))
        if heard_values:
            row += [_num(heard_values.get(id(p), {}).get(m), ".2f") for m in heard_mics]
        if has_path:
            pos = p.get("position_m")
            heights = None if pos is None else [q[2] for q in pos]
            row += [_num(_at_centreline(p, p.get("omega_rad_s")), ".1f"),
                    _num(_at_centreline(p, heights), ".1f")]
        row += [str(p.get("iterations", "—")), _num(p.get("wall_s"), ".1f"),
                "yes" if p.get("success") is True else "**no**"]
        lines.append("| " + " | ".join(row) + " |")
    first = points[0] if points else {}
    settings = [f"{name} {first[key]}" for key, name in (
        ("metric", "metric"), ("ground", "ground"),
        ("flow_resistivity_pa_s_m2", "flow resistivity [Pa s/m^2]"),
        ("incidence", "incidence")) if first.get(key) is not None]
    extra = ((f"Settings: {', '.join(settings)}. " if settings else "")
             + f"The constraint is on the {metric or 'LAmax'} at the centreline "
             f"microphone. Reference level: {_num(data.get('lamax_ref_db'), '.2f')} dB(A); "
             f"{_converged(points)}/{len(points)} points converged, "
             f"{int(_cost(points, 'iterations'))} SLSQP iterations and "
             f"{_cost(points, 'wall_s'):.0f} s of optimization in all.")
    if heard_values:
        extra += (" The \"grass + incidence\" columns re-evaluate each stored design with the "
                  "default heard model (impedance ground, propellers at incidence, tones + "
                  "broadband; `propnoise.cases.report.heard_levels`).")
    return (header(TAKEOFF_TITLES.get(folder, folder), COMMANDS.get(folder, folder), data, extra)
            + "\n".join(lines) + "\n" + _axial_table(points, mics))


# ----------------------------------------------------------------------------- driver
def _write(path, text, written):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    written.append(path)


def _has(folder):
    return (folder / "results.json").exists()


def generate(results="results", output="docs", figures=True, evaluate=None, heard=None):
    """Write the tables (and figures) of every results folder present; returns the paths.

    ``evaluate(point)`` replaces the broadband model re-run and ``heard(point)`` the take-off
    re-evaluation with the heard model (:func:`heard_levels`) (tests).
    """
    results, output = Path(results), Path(output)
    tables, figs = output / "results", output / "figures"
    written = []
    sweeps = []
    for folder in ("x57_case1", "x57_case2", "x57_case2_dmax3"):
        path = results / folder
        if _has(path):
            data = load_json(path)
            sweeps.append((folder, data))
            _write(tables / f"{folder}.md", sweep_page(data, folder), written)
        else:
            _write(tables / f"{folder}.md", absent(folder, path, COMMANDS[folder]), written)
    if _has(results / "x57_case1_oaspl_a_total"):
        sweeps.append(("x57_case1_oaspl_a_total", load_json(results / "x57_case1_oaspl_a_total")))
    found = dict(sweeps)
    _write(tables / "x57_paper_claims.md",
           paper_claims_table(found.get("x57_case1"), found.get("x57_case2"),
                              found.get("x57_case2_dmax3")), written)
    _write(tables / "x57_costs.md", costs_page(sweeps) if sweeps else
           absent("X-57 sweep costs", results / "x57_case1", COMMANDS["x57_case1"]), written)

    for case, page in ((1, "broadband_x57.md"), (2, "broadband_x57_case2.md")):
        tonal_dir = results / f"x57_case{case}"
        total_dir = results / f"x57_case{case}_oaspl_a_total"
        if _has(tonal_dir) and _has(total_dir):
            _write(tables / page, broadband_page(load_json(tonal_dir), load_json(total_dir),
                                                 evaluate, case), written)
        else:
            _write(tables / page,
                   absent(f"broadband X-57 case {case} table", total_dir,
                          COMMANDS[f"x57_case{case}_oaspl_a_total"]), written)
    tripped_dir = results / "x57_case1_oaspl_a_total_tripped"
    _write(tables / "broadband_x57_tripped.md",
           broadband_tripped_page(load_json(tripped_dir), evaluate) if _has(tripped_dir) else
           absent("broadband X-57 tripped table", tripped_dir,
                  COMMANDS["x57_case1_oaspl_a_total_tripped"]), written)

    analytic = {case: load_json(results / f"x57_case{case}_analytic")
                for case in (1, 2) if _has(results / f"x57_case{case}_analytic")}
    _write(tables / "x57_analytic.md",
           analytic_page(analytic.get(1), analytic.get(2), found.get("x57_case1"),
                         found.get("x57_case2")) if analytic else
           absent("X-57 analytic-section fronts", results / "x57_case1_analytic",
                  COMMANDS["x57_case1_analytic"]), written)

    trade_dir = next((results / f for f in TRADE_FOLDERS if (results / f / "points").is_dir()),
                     None)
    records = None
    if trade_dir is not None:
        records = trade_records(trade_dir)
        try:
            info = json.loads((trade_dir / "study.json").read_text())
        except (OSError, ValueError):
            info = None
        _write(tables / "x57_trade_study.md",
               trade_page(records, trade_dir.name, info if isinstance(info, dict) else None),
               written)
    else:
        _write(tables / "x57_trade_study.md",
               absent("X-57 trade study", results / TRADE_FOLDERS[0], COMMANDS["x57_trade"],
                      "points/"),
               written)

    for folder in TAKEOFF_TITLES:
        takeoff = results / folder
        if _has(takeoff):
            data = load_json(takeoff)
            reevaluate = None
            if folder == "x57_takeoff_tones_rigid":
                settings = data.get("settings")
                reevaluate = heard or (lambda p, s=settings: heard_levels(p, s))
            _write(tables / f"{folder}.md", takeoff_page(data, folder, reevaluate), written)
        else:
            print(f"note: {takeoff}/results.json absent: the take-off table is not generated "
                  f"({COMMANDS[folder]} makes it)")
            _write(tables / f"{folder}.md",
                   absent(TAKEOFF_TITLES[folder], takeoff, COMMANDS[folder]), written)

    if figures:
        written += draw_figures(results, figs, dict(sweeps), trade_dir, records)
    return written


def draw_figures(results, figs, sweeps, trade_dir, records):
    from propnoise.cases import plotting

    figs.mkdir(parents=True, exist_ok=True)
    out = []
    if "x57_case1" in sweeps:
        out += plotting.plot_sweep(sweeps["x57_case1"], figs)
    if "x57_case2" in sweeps:
        compare = [sweeps["x57_case2_dmax3"]] if "x57_case2_dmax3" in sweeps else []
        out += plotting.plot_sweep(sweeps["x57_case2"], figs, compare=compare)
    if "x57_case1" in sweeps and "x57_case1_oaspl_a_total" in sweeps:
        from propnoise.cases import broadband_figures

        spectra, front, _, _ = broadband_figures.plot_x57(
            results / "x57_case1", results / "x57_case1_oaspl_a_total", figs,
            results / "x57_case1_oaspl_a_total_tripped")
        out += [spectra, front]
    for folder, prefix in (("x57_takeoff", "takeoff_"),
                           ("x57_takeoff_tones_rigid", "takeoff_tones_rigid_")):
        if _has(results / folder):
            out += _takeoff_figures(results / folder, figs, prefix)
    if records:
        from propnoise.studies.x57_trade import plot_efficiency_maps

        out.append(plot_efficiency_maps(records, figs / "x57_trade_efficiency.png"))
        npz = trade_dir / "flyover_map.npz"
        ok = [r for r in records if r.get("success") is True]
        if npz.exists() and ok:
            from propnoise.studies.noise_map import plot_noise_map

            m = np.load(npz)
            quiet = min(ok, key=lambda r: r["outputs"]["oaspl_db"])
            d = dict(quiet["outputs"], **quiet["inputs"])
            title = (f"Level pass at 300 m, 77.2 m/s: {d['num_blades']} blades, "
                     f"D = {d['diameter_m']:g} m (sideline OASPL {d['oaspl_db']:.1f} dB)")
            out.append(plot_noise_map(m["x"], m["y"], m["sel"], figs / "x57_trade_sel_map.png",
                                      title=title, track=([m["x"][0], m["x"][-1]], [0.0, 0.0])))
    return [Path(p) for p in out]


def _takeoff_figures(folder, figs, prefix):
    """The take-off front's figures (:func:`propnoise.cases.takeoff.plotting.plot_front`),
    with the section model and segments the front was made with."""
    from propnoise.cases import x57
    from propnoise.cases.takeoff import plotting as takeoff_plotting

    data = load_json(folder)
    settings = data.get("settings") or {}
    airfoil = x57.analytic_mh117_fit()[0] if settings.get("airfoil") == "analytic" else None
    return takeoff_plotting.plot_front(data, figs, airfoil=airfoil, prefix=prefix,
                                       settings_dir=folder)


def main(argv=None):
    p = argparse.ArgumentParser(description="Write the docs' results tables (docs/results/*.md) "
                                            "and figures from the results folders.")
    p.add_argument("--results", type=Path, default=Path("results"),
                   help="folder holding the results folders (default: results)")
    p.add_argument("--output", type=Path, default=Path("docs"),
                   help="docs folder: tables go to OUTPUT/results, figures to OUTPUT/figures "
                        "(default: docs)")
    p.add_argument("--no-figures", action="store_true", help="write the tables only")
    args = p.parse_args(argv)
    if not args.results.is_dir():
        print(f"error: --results {args.results} is not a folder", file=sys.stderr)
        return 2
    for path in generate(args.results, args.output, figures=not args.no_figures):
        print(path)
    return 0


__all__ = ["VERSION_PACKAGES", "COMMANDS", "generate", "sweep_table", "sweep_page",
           "costs_page", "paper_claims_table", "broadband_table", "broadband_page",
           "broadband_tripped_page", "analytic_page", "trade_page", "takeoff_page", "heard_levels",
           "recorded_versions", "words",
           "versions_text", "current_versions", "chord_centroid_m", "tip_helical_mach", "main"]

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
