"""Pareto sweeps of the X-57 study: efficiency versus the sideline-OASPL constraint.

The first point is the unconstrained optimum; its OASPL becomes ``oaspl_ref_db``. Every later
point constrains ``OASPL - oaspl_ref_db`` to its target (equality) and is warm-started from the
last successful point.

A section model that is not smooth in Reynolds number makes the problem multimodal, so three
safeguards are added (with the current MH117 fit they rarely change a point):

* the unconstrained point is solved from a few starting blades (the paper's first) and the
  best is kept;
* a point whose warm start fails is retried from those cold starting blades;
* a backward pass re-solves every constrained point from its tighter neighbour's optimum and
  keeps the better result (a tighter target's optimum is feasible for a looser one, so the
  front cannot rise as the target tightens). A sweep resumed after its forward pass repeats
  the backward pass, which can only improve points.

After every point ``DIR/results.json`` is rewritten atomically (temporary file +
``os.replace``), so a killed sweep loses at most the point in progress and ``--resume``
continues after the last finished point. Each optimization's history goes to
``DIR/point_NN*.sqlite`` (OpenMDAO ``SqliteRecorder``). A point whose optimizer fails, or
raises, is recorded with ``success: false`` and its message, and the sweep goes on.

Command line (also reached through ``examples/x57_case1.py`` and ``examples/x57_case2.py``)::

    python -m propnoise.cases.sweep --case 1 [--points N] [--final-delta DB] [--output DIR]
        [--optimizer SLSQP|SNOPT|IPOPT] [--diameter-max M] [--resume] [--no-plots]
"""

import argparse
import contextlib
import io
import json
import math
import os
import sys
import tempfile
import time
import traceback
from pathlib import Path

import numpy as np

from propnoise.cases import x57
from propnoise.errors import check_positive_option

DEFAULTS = {1: {"points": 11, "final_delta": -1.0}, 2: {"points": 11, "final_delta": -5.0}}
THRUST_TOL_N = 0.5
DELTA_TOL_DB = 0.01
RESULTS_FILE = "results.json"
SETTINGS_FILE = "sweep_settings.json"


def sweep_targets(points, final_delta):
    """The ΔOASPL targets, dB: ``points`` values evenly spaced from 0 to ``final_delta``."""
    if int(points) < 1:
        raise ValueError(f"points must be >= 1; got {points}")
    if points == 1:
        return [0.0]
    return [float(round(d, 10)) for d in np.linspace(0.0, float(final_delta), int(points))]


def default_output_dir(case, diameter_max=x57.DIAMETER_MAX_M, airfoil=x57.AIRFOIL_NAME):
    """``results/x57_caseN/``; the larger-diameter variant of case 2 and runs with another
    airfoil get their own folders (``..._dmax3``, ``..._analytic``)."""
    name = f"x57_case{case}"
    if case == 2 and not math.isclose(diameter_max, x57.DIAMETER_MAX_M):
        name += f"_dmax{diameter_max:g}"
    if str(airfoil).lower() != x57.AIRFOIL_NAME:
        name += "_" + Path(str(airfoil)).stem.lower()
    return Path("results") / name


def write_json_atomic(path, data):
    """Write ``data`` as JSON to ``path`` through a temporary file and ``os.replace``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as f:
            json.dump(data, f, indent=1, allow_nan=False)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _clean(value):
    """Numpy values to JSON-safe lists/floats; non-finite floats become None."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        v = float(arr)
        return v if math.isfinite(v) else None
    return [_clean(v) for v in arr]


def _scipy_result(driver):
    return getattr(driver, "_scipy_optimize_result", None) or getattr(driver, "result", None)


def _finish_at_optimizer_solution(prob):
    """Run the model at the optimizer's returned point (SLSQP's last evaluation may differ)."""
    driver = prob.driver
    result = _scipy_result(driver)
    x = getattr(result, "x", None)
    if x is not None and hasattr(driver, "_vectors") and hasattr(driver, "_set_design_vars"):
        driver._vectors["design_var"].set_data(np.asarray(x), driver_scaling=True)
        driver._set_design_vars(driver_scaling=True)
    prob.run_model()


def _optimizer_report(prob, failed):
    """(success flag from the optimizer, iterations, message)."""
    driver = prob.driver
    result = _scipy_result(driver)
    if result is not None and hasattr(result, "nit"):
        return bool(result.success), int(result.nit), str(result.message)
    sol = getattr(driver, "pyopt_solution", None)
    message = ""
    if sol is not None and getattr(sol, "optInform", None):
        message = str(sol.optInform.get("text", ""))
    iters = int(getattr(driver, "iter_count", 0))
    return (not failed), iters, message or ("failed" if failed else "converged")


def point_record(prob, target, oaspl_ref, success, iterations, wall_s, message, evaluations):
    """One entry of ``results.json`` from a problem at its final point."""
    oaspl = float(prob.get_val("oaspl")[0, 0])
    ref = oaspl if oaspl_ref is None else oaspl_ref
    return {
        "delta_target_db": float(target),
        "delta_oaspl_db": _clean(oaspl - ref),
        "oaspl_db": _clean(oaspl),
        "efficiency": _clean(prob.get_val("efficiency")[0]),
        "thrust_n": _clean(prob.get_val("thrust", units="N")[0]),
        "power_w": _clean(prob.get_val("power", units="W")[0]),
        "omega_rad_s": _clean(prob.get_val("omega", units="rad/s")[0]),
        "diameter_m": _clean(prob.get_val("diameter", units="m")[0]),
        "radii_m": _clean(prob.get_val("radii", units="m")[0]),
        "chord_m": _clean(prob.get_val("chord", units="m")[0]),
        "theta_rad": _clean(prob.get_val("theta", units="rad")[0]),
        "np_n_per_m": _clean(prob.get_val("Np", units="N/m")[0]),
        "tp_n_per_m": _clean(prob.get_val("Tp", units="N/m")[0]),
        "success": bool(success),
        "iterations": int(iterations),
        "wall_s": float(wall_s),
        "message": str(message),
        "model_evaluations": int(evaluations),
    }


def _failed_record(target, iterations, wall_s, message, design=None):
    nan = None
    rec = {k: nan for k in ("delta_oaspl_db", "oaspl_db", "efficiency", "thrust_n", "power_w",
                            "omega_rad_s", "diameter_m", "radii_m", "chord_m", "theta_rad",
                            "np_n_per_m", "tp_n_per_m")}
    if design is not None:
        rec["chord_m"] = _clean(design["chord"])
        rec["theta_rad"] = _clean(design["theta"])
        rec["diameter_m"] = _clean(design["diameter"])
        rec["omega_rad_s"] = _clean(design["omega"])
    rec.update({"delta_target_db": float(target), "success": False, "iterations": int(iterations),
                "wall_s": float(wall_s), "message": str(message), "model_evaluations": 0})
    return rec


def run_point(case, target, oaspl_ref, design, *, optimizer, diameter_max, recorder_path,
              problem_kwargs):
    """Optimize one point; returns its results entry (never raises for a failed optimization)."""
    start = time.perf_counter()
    delta = None if oaspl_ref is None else target
    prob = None
    try:
        if recorder_path is not None and os.path.exists(recorder_path):
            os.unlink(recorder_path)
        prob = x57.make_problem(case=case, delta_oaspl_db=delta, oaspl_ref_db=oaspl_ref,
                                optimizer=optimizer, diameter_max=diameter_max,
                                recorder_path=recorder_path, design=design, **problem_kwargs)
        # OpenMDAO prints "Optimization FAILED" banners; the result is reported on the point's
        # progress line and in results.json instead, so keep the sweep's output one line/point.
        with contextlib.redirect_stdout(io.StringIO()):
            failed = prob.run_driver()
        ok, iters, message = _optimizer_report(prob, failed)
        evaluations = int(getattr(prob.driver, "iter_count", 0))  # run_model resets it
        _finish_at_optimizer_solution(prob)
        thrust = float(prob.get_val("thrust", units="N")[0])
        problems = []
        if not abs(thrust - x57.THRUST_N) <= THRUST_TOL_N:
            problems.append(f"thrust {thrust:.3f} N != {x57.THRUST_N} N")
        if oaspl_ref is not None:
            achieved = float(prob.get_val("oaspl")[0, 0]) - oaspl_ref
            if not abs(achieved - target) <= DELTA_TOL_DB:
                problems.append(f"dOASPL {achieved:.4f} dB != target {target:.4f} dB")
        if ok and problems:
            ok = False
            message = f"{message}; constraint not met: {', '.join(problems)}"
        rec = point_record(prob, target, oaspl_ref, ok, iters, time.perf_counter() - start,
                           message, evaluations)
    except Exception as exc:  # a failed point is data, not the end of the sweep
        message = f"{type(exc).__name__}: {exc}"
        iters = int(getattr(getattr(prob, "driver", None), "iter_count", 0) or 0)
        rec = _failed_record(target, iters, time.perf_counter() - start, message, design)
        rec["traceback"] = traceback.format_exc(limit=5)
    finally:
        if prob is not None:
            try:
                prob.cleanup()
            except Exception:
                pass
    return rec


def _better(a, b, margin=0.0):
    """Is results entry ``a`` preferable to ``b`` (success first, then efficiency + margin)?"""
    if a["success"] != b["success"]:
        return a["success"]
    ea = a["efficiency"] if a["efficiency"] is not None else -np.inf
    eb = b["efficiency"] if b["efficiency"] is not None else -np.inf
    return ea > eb + margin


def design_from_record(rec):
    """Warm-start design dict from a results entry (None if the entry has no design)."""
    if rec.get("chord_m") is None or rec.get("theta_rad") is None:
        return None
    return {"chord": np.asarray(rec["chord_m"], dtype=float),
            "theta": np.asarray(rec["theta_rad"], dtype=float),
            "diameter": float(rec["diameter_m"]), "omega": float(rec["omega_rad_s"])}


def progress_bar(done, total, elapsed_s, width=30, done_before=0):
    """Plain-text progress bar with elapsed time and a naive ETA.

    ``done_before`` points were finished by an earlier (resumed) run and cost nothing of
    ``elapsed_s``, so the ETA is the mean time of the points done in this run.
    """
    frac = done / total if total else 1.0
    filled = int(round(width * frac))
    done_now = done - done_before
    eta = elapsed_s / done_now * (total - done) if done_now > 0 else float("nan")
    eta_txt = f"{eta:6.1f} s" if math.isfinite(eta) else "   ?"
    return (f"[{'#' * filled}{'.' * (width - filled)}] {done}/{total} "
            f"elapsed {elapsed_s:6.1f} s  eta {eta_txt}")


def format_point(index, total, rec):
    """One progress line: target, achieved ΔOASPL, efficiency, iterations, seconds."""
    def f(v, fmt):
        return format(v, fmt) if v is not None else "   n/a"
    status = "ok" if rec["success"] else f"FAILED ({rec['message']})"
    return (f"point {index + 1:2d}/{total}  target {rec['delta_target_db']:+7.3f} dB  "
            f"achieved {f(rec['delta_oaspl_db'], '+7.3f')} dB  "
            f"efficiency {f(rec['efficiency'], '.5f')}  iterations {rec['iterations']:3d}  "
            f"{rec['wall_s']:6.1f} s  {status}")


def airfoil_label(airfoil):
    """Name of the section model in ``sweep_settings.json`` (None: the default MH117)."""
    if airfoil is None:
        return x57.AIRFOIL_NAME
    return str(getattr(airfoil, "name", None) or type(airfoil).__name__)


def _load_for_resume(out_dir, case, targets, settings):
    path = out_dir / RESULTS_FILE
    if not path.exists():
        return None
    with open(path) as f:
        data = json.load(f)
    if data.get("case") != case:
        raise ValueError(f"{path} holds case {data.get('case')}, not case {case}; "
                         "use another --output or drop --resume")
    settings_path = out_dir / SETTINGS_FILE
    if settings_path.exists():
        with open(settings_path) as f:
            old = json.load(f)
        for key in ("diameter_max", "optimizer", "airfoil"):
            if key in old and old[key] != settings[key]:
                raise ValueError(f"cannot resume {path}: it was run with {key}={old[key]!r}, "
                                 f"now {key}={settings[key]!r}")
    done = data.get("points", [])
    if len(done) > len(targets):
        raise ValueError(f"{path} already has {len(done)} points, more than the {len(targets)} "
                         "requested")
    for rec, target in zip(done, targets):
        if not math.isclose(rec["delta_target_db"], target, abs_tol=1e-9):
            raise ValueError(f"cannot resume {path}: its targets "
                             f"{[r['delta_target_db'] for r in done]} are not the first ones of "
                             f"{targets} (same --points and --final-delta needed)")
    return data


def run_sweep(case=1, *, points=None, final_delta=None, output_dir=None, optimizer="SLSQP",
              diameter_max=x57.DIAMETER_MAX_M, resume=False, stream=None, reference_starts=None,
              repair=True, **problem_kwargs):
    """Run (or resume) a Pareto sweep and return the results dictionary.

    Parameters
    ----------
    case : {1, 2}
        Which X-57 case.
    points : int or None
        Number of points including the unconstrained one (default 11).
    final_delta : float or None
        Last ΔOASPL target, dB (default -1 for case 1, -5 for case 2).
    output_dir : path or None
        Where results.json, the recorder files and figures go (default ``results/x57_caseN``).
    optimizer : str
        "SLSQP" (default), "SNOPT" or "IPOPT".
    diameter_max : float
        Upper bound on the diameter in case 2, m.
    resume : bool
        Continue after the last finished point of an existing results.json.
    stream : file-like or None
        Where progress goes (default sys.stdout); no output with ``stream=False``.
    reference_starts : list of dict or None
        Starting designs for the unconstrained point (best successful one kept); None uses
        :func:`propnoise.cases.x57.reference_starts`; ``[]`` or one design: a single start.
    repair : bool or "needed"
        Backward pass: True re-solves every constrained point from its tighter neighbour's
        design (keeping the better), "needed" only where the front rises or a point failed,
        False skips it.
    **problem_kwargs
        Passed to :func:`propnoise.cases.x57.make_problem` (airfoil, maxiter, num_times, ...).
    """
    if case not in DEFAULTS:
        raise ValueError(f"case must be 1 or 2; got {case!r}")
    # Fail on a bad optimizer name before any work (and before touching the output folder).
    x57._make_driver(optimizer, 1, 1e-6)
    for name in ("maxiter", "tol"):
        if name in problem_kwargs:
            check_positive_option(name, problem_kwargs[name])
    points = DEFAULTS[case]["points"] if points is None else int(points)
    final_delta = DEFAULTS[case]["final_delta"] if final_delta is None else float(final_delta)
    targets = sweep_targets(points, final_delta)
    out_dir = Path(default_output_dir(case, diameter_max) if output_dir is None else output_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    stream = sys.stdout if stream is None else stream
    if reference_starts is None:
        reference_starts = x57.reference_starts(problem_kwargs.get("num_radial", x57.NUM_RADIAL))
    reference_starts = list(reference_starts) or None

    def say(text):
        if stream:
            print(text, file=stream, flush=True)

    settings = {"case": case, "points": points, "final_delta": final_delta,
                "diameter_max": float(diameter_max), "optimizer": str(optimizer).upper(),
                "airfoil": airfoil_label(problem_kwargs.get("airfoil"))}
    data = _load_for_resume(out_dir, case, targets, settings) if resume else None
    if data is None:
        if resume:
            say(f"--resume: no {out_dir / RESULTS_FILE} yet, starting from the first point")
        data = {"case": case, "oaspl_ref_db": None, "points": []}
    else:
        say(f"resuming {out_dir / RESULTS_FILE}: {len(data['points'])} of {points} points done")
    write_json_atomic(out_dir / SETTINGS_FILE, settings)

    design = None
    for rec in reversed(data["points"]):
        design = design_from_record(rec) if rec["success"] else None
        if design is not None:
            break
    start = time.perf_counter()
    first_new = len(data["points"])
    total = len(targets)

    def solve(k, start_design, starts=None, tag=""):
        """Point k from ``start_design`` (or the best of ``starts``), costs summed."""
        oaspl_ref = data["oaspl_ref_db"] if k > 0 else None
        if k > 0 and oaspl_ref is None:
            return _failed_record(targets[k], 0, 0.0, "no reference OASPL: the unconstrained "
                                  "point did not produce one", start_design)
        designs = [start_design] if starts is None else starts
        best, spent_iters, spent_s, spent_evals = None, 0, 0.0, 0
        for j, d in enumerate(designs):
            suffix = tag + ("" if j == 0 else f"_start{j}")
            rec = run_point(case, targets[k], oaspl_ref, d, optimizer=optimizer,
                            diameter_max=diameter_max,
                            recorder_path=str(out_dir / f"point_{k:02d}{suffix}.sqlite"),
                            problem_kwargs=problem_kwargs)
            spent_iters += rec["iterations"]
            spent_s += rec["wall_s"]
            spent_evals += rec["model_evaluations"]
            if best is None or _better(rec, best):
                best = rec
        if len(designs) > 1:
            best = dict(best)
            best["message"] += (f" (best of {len(designs)} starting designs; iterations and "
                                "time are the total over all of them)")
        best["iterations"], best["wall_s"] = spent_iters, spent_s
        best["model_evaluations"] = spent_evals
        return best

    # Forward pass: the unconstrained optimum, then each target warm-started from the last
    # successful point.
    for k in range(first_new, total):
        rec = solve(k, design, reference_starts if k == 0 else None)
        if k > 0 and not rec["success"] and reference_starts and data["oaspl_ref_db"] is not None:
            # the continuation failed: try the cold starting blades and keep the best
            cold = solve(k, None, reference_starts, tag="_cold")
            for key in ("iterations", "wall_s", "model_evaluations"):
                cold[key] += rec[key]
            if _better(cold, rec):
                cold["message"] += " (warm start failed; solved from the cold starting blades)"
                rec = cold
            else:
                for key in ("iterations", "wall_s", "model_evaluations"):
                    rec[key] = cold[key]
        if k == 0 and rec["oaspl_db"] is not None:
            data["oaspl_ref_db"] = rec["oaspl_db"]
            if not rec["success"]:
                say("warning: the unconstrained optimization did not converge; its OASPL is "
                    "still used as the reference")
        data["points"].append(rec)
        write_json_atomic(out_dir / RESULTS_FILE, data)
        if rec["success"]:
            design = design_from_record(rec)
        say(format_point(k, total, rec))
        say(progress_bar(k + 1, total, time.perf_counter() - start, done_before=first_new))

    # Backward pass: a tighter target's optimum is feasible for a looser one (the OASPL
    # constraint is active), so the front must not rise as the target tightens. Each point (or,
    # with repair="needed", only one that its tighter neighbour beats or that failed) is
    # re-solved from its tighter neighbour's design and the better result kept. With a
    # multimodal section model this moves points from poor local optima onto a better branch.
    if repair:
        points = data["points"]
        for k in range(len(points) - 2, 0, -1):
            nxt, cur = points[k + 1], points[k]
            if not nxt["success"]:
                continue
            if repair == "needed" and cur["success"] and cur["efficiency"] >= nxt["efficiency"]:
                continue
            rec = solve(k, design_from_record(nxt), tag="_repair")
            spent = {key: rec[key] + cur[key]
                     for key in ("iterations", "wall_s", "model_evaluations")}
            if _better(rec, cur, margin=1e-6):
                rec["message"] += f" (re-solved from point {k + 2}'s design)"
                points[k] = rec
                verdict = "improved"
            else:
                verdict = "kept"
            # the cost of the attempt is charged to the point either way
            points[k].update(spent)
            write_json_atomic(out_dir / RESULTS_FILE, data)
            say(f"backward pass, {verdict}: " + format_point(k, total, points[k]))
        ref_eff = points[0]["efficiency"] if points and points[0]["success"] else None
        best_other = max((p["efficiency"] for p in points[1:] if p["success"]), default=None)
        if ref_eff is not None and best_other is not None and best_other > ref_eff + 1e-7:
            say(f"warning: a constrained point ({best_other:.5f}) beats the unconstrained "
                f"optimum ({ref_eff:.5f}); the reference is a local optimum")
    return data


def build_parser(case=None):
    """Argument parser of the sweep command (``case`` fixes --case for the examples)."""
    p = argparse.ArgumentParser(
        description="X-57 cruise propeller: maximize efficiency at 700 N thrust for a sweep of "
                    "sideline-OASPL constraints (Pareto front).")
    if case is None:
        p.add_argument("--case", type=int, choices=(1, 2), default=1)
    p.add_argument("--points", type=int, default=None,
                   help="number of points including the unconstrained one (default 11)")
    p.add_argument("--final-delta", type=float, default=None,
                   help="last OASPL change, dB (default -1 for case 1, -5 for case 2)")
    p.add_argument("--output", type=Path, default=None,
                   help="output folder (default results/x57_caseN/)")
    p.add_argument("--optimizer", default="SLSQP", type=str.upper, choices=x57.OPTIMIZERS,
                   help="SLSQP (scipy, default) or SNOPT/IPOPT (needs pyoptsparse)")
    p.add_argument("--diameter-max", type=float, default=x57.DIAMETER_MAX_M,
                   help="case 2 diameter upper bound, m (default 2.25; the paper also uses 3.0)")
    p.add_argument("--resume", action="store_true",
                   help="continue after the last finished point of DIR/results.json")
    p.add_argument("--maxiter", type=int, default=150, help="optimizer iteration limit per point")
    p.add_argument("--airfoil", default=x57.AIRFOIL_NAME,
                   help="section model: 'mh117' (default, the paper's), 'analytic' (a smooth "
                        "closed-form fit to MH117, see x57.analytic_mh117_fit) or a polar file")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    p.add_argument("--compare", type=Path, nargs="*", default=(),
                   help="other results folders whose fronts go on the efficiency figure")
    return p


def main(argv=None, case=None):
    """Command-line entry point; returns a process exit code."""
    args = build_parser(case).parse_args(argv)
    case = args.case if case is None else case
    if args.optimizer != "SLSQP":
        try:
            x57._make_driver(args.optimizer, 1, 1e-6)
        except ImportError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
    out_dir = args.output or default_output_dir(case, args.diameter_max, args.airfoil)
    airfoil_kwargs = {}
    try:
        if args.airfoil.lower() == "analytic":
            airfoil, area = x57.analytic_mh117_fit()
            airfoil_kwargs = {"airfoil": airfoil, "area_coefficient": area}
        elif args.airfoil.lower() != x57.AIRFOIL_NAME:
            from propnoise.airfoils import load_airfoil

            airfoil_kwargs = {"airfoil": load_airfoil(args.airfoil)}
        data = run_sweep(case, points=args.points, final_delta=args.final_delta,
                         output_dir=out_dir, optimizer=args.optimizer,
                         diameter_max=args.diameter_max, resume=args.resume,
                         maxiter=args.maxiter, **airfoil_kwargs)
    except ValueError as exc:  # bad settings (e.g. a --resume that does not match)
        print(f"error: {exc}", file=sys.stderr)
        return 2
    total = sum(p["wall_s"] for p in data["points"])
    iters = sum(p["iterations"] for p in data["points"])
    n_ok = sum(p["success"] for p in data["points"])
    print(f"{n_ok}/{len(data['points'])} points converged; {iters} iterations, "
          f"{total:.1f} s of optimization; results in {Path(out_dir) / RESULTS_FILE}")
    if not args.no_plots:
        from propnoise.cases import plotting

        try:
            files = plotting.plot_sweep(data, out_dir, compare=list(args.compare))
        except ImportError as exc:  # matplotlib is optional (pip install "propnoise[plot]")
            print(f"figures skipped: {exc}")
        else:
            print("figures: " + ", ".join(str(f) for f in files))
    return 0 if n_ok == len(data["points"]) else 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
