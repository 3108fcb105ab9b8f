"""Pareto sweeps of the X-57 study: efficiency versus the sideline-OASPL constraint.

The first point is the unconstrained optimum; its OASPL becomes ``oaspl_ref_db``. Every later
point constrains ``OASPL - oaspl_ref_db`` to its target (equality) and is warm-started from the
last successful point.

The sweep is the study :class:`X57Front` run by the study-agnostic engine
:func:`propnoise.cases.engine.run_front`, which provides the safeguards against the local optima
a section model that is not smooth in Reynolds number can create (with the current MH117 fit
they rarely change a point):

* the unconstrained point is solved from a few starting blades (the paper's first,
  :func:`propnoise.cases.x57.reference_starts`) and the best is kept;
* a point whose warm start fails is retried from those cold starting blades;
* a backward pass re-solves every constrained point from its tighter neighbour's optimum and
  keeps the better result (a tighter target's optimum is feasible for a looser one, so the
  front cannot rise as the target tightens);
* a front asked for fewer points than the default (targets further apart than its 0.1 dB or
  0.5 dB spacing, :func:`default_spacing`) is solved through hidden intermediate targets, not
  reported (``--max-step``; see :func:`propnoise.cases.engine.run_front`).

After every point (and backward-pass step) ``DIR/results.json`` is rewritten atomically, so a
killed sweep loses at most the solve in progress and ``--resume`` continues after the last
finished one. Each optimization's history goes to ``DIR/point_NN*.sqlite``. A point whose
optimizer fails, or raises, is recorded with ``success: false`` and its message, and the sweep
goes on. A folder that holds results is refused (exit status 2) unless ``--resume`` or
``--overwrite`` (delete the folder's own files first) is given.

Command line (also reached through ``examples/x57_case1.py`` and ``examples/x57_case2.py``)::

    python -m propnoise.cases.sweep --case 1 [--points N] [--final-delta DB] [--output DIR]
        [--resume | --overwrite] [--optimizer SLSQP|SNOPT|IPOPT] [--maxiter N]
        [--diameter-max M] [--airfoil NAME_OR_PATH] [--airfoil-model MODEL] [--max-step DB]
        [--compare DIR ...] [--no-plots]

(docs/guide/running_examples.md: the flags, reruns, Ctrl-C and outputs of every example.)
"""

import math
import sys
from pathlib import Path

import numpy as np

from propnoise.cases import cli, engine, x57
from propnoise.cases.engine import RESULTS_FILE, SETTINGS_FILE, clean, write_json_atomic
from propnoise.errors import check_positive_option

DEFAULTS = {1: {"points": 11, "final_delta": -1.0}, 2: {"points": 11, "final_delta": -5.0}}
THRUST_TOL_N = 0.5
DELTA_TOL_DB = 0.01
#: Section models ``--airfoil`` knows by name besides polar files: the paper's MH117 table and
#: the smooth closed-form cross-check (:func:`propnoise.cases.x57.analytic_mh117_fit`).
NAMED_AIRFOILS = (x57.AIRFOIL_NAME, "analytic")


def default_spacing(case):
    """The target spacing of the case's default front, dB (0.1 for case 1, 0.5 for case 2):
    the largest step the sweep takes between targets (:attr:`X57Front.max_target_step`)."""
    d = DEFAULTS[case]
    return abs(d["final_delta"]) / (d["points"] - 1)


def sweep_targets(points, final_delta):
    """The ΔOASPL targets, dB: ``points`` values evenly spaced from 0 to ``final_delta`` (< 0
    when there is more than one point: the front tightens the constraint)."""
    if int(points) < 1:
        raise ValueError(f"points must be >= 1; got {points}")
    if not math.isfinite(float(final_delta)):
        raise ValueError(f"final_delta must be a finite number of dB; got {final_delta!r}")
    if int(points) > 1 and not float(final_delta) < 0.0:
        raise ValueError(f"final_delta must be < 0 dB (the front tightens the noise constraint "
                         f"from the unconstrained optimum at 0 dB); got {final_delta:+g}")
    if points == 1:
        return [0.0]
    return [float(round(d, 10)) for d in np.linspace(0.0, float(final_delta), int(points))]


def _uses_table(model):
    return model in ("auto", "table")


def default_output_dir(case, diameter_max=x57.DIAMETER_MAX_M, airfoil=x57.AIRFOIL_NAME,
                       airfoil_model="auto", metric="oaspl", boundary_layer="untripped"):
    """``results/x57_caseN/``; the larger-diameter variant of case 2 and runs with another
    section model get their own folders (``..._dmax3``, ``..._analytic``, ``..._neuralfoil``), and
    so do a metric other than the tonal OASPL (``..._oaspl_a_total``) and a tripped boundary
    layer in the broadband model (``..._tripped``)."""
    name = f"x57_case{case}"
    if case == 2 and not math.isclose(diameter_max, x57.DIAMETER_MAX_M):
        name += f"_dmax{diameter_max:g}"
    label = airfoil if isinstance(airfoil, (str, Path)) else airfoil_label(airfoil)
    if str(label).lower() != x57.AIRFOIL_NAME:
        name += "_" + Path(str(label)).stem.lower()
    if not _uses_table(airfoil_model):
        name += f"_{airfoil_model}"
    if metric != "oaspl":
        name += f"_{metric}"
    if boundary_layer != "untripped":
        name += f"_{boundary_layer}"
    return Path("results") / name


def airfoil_label(airfoil):
    """Name of the section model in ``sweep_settings.json`` (None: the default MH117)."""
    if airfoil is None:
        return x57.AIRFOIL_NAME
    if isinstance(airfoil, (str, Path)):
        return str(airfoil)
    return str(getattr(airfoil, "name", None) or type(airfoil).__name__)


def resolve_airfoil(airfoil=None, airfoil_model="auto"):
    """(section model object or None for the default, area coefficient or None) from what
    :func:`run_sweep` accepts: None, a name (``"mh117"``, ``"analytic"``), a polar path, or an
    airfoil object."""
    if airfoil is None or not isinstance(airfoil, (str, Path)):
        if airfoil is None and not _uses_table(airfoil_model):
            return cli.load_airfoil_arg(x57.AIRFOIL_NAME, airfoil_model), None
        return airfoil, None
    name = str(airfoil)
    if name.lower() == "analytic":
        return x57.analytic_mh117_fit()
    if name.lower() == x57.AIRFOIL_NAME and _uses_table(airfoil_model):
        return x57.default_airfoil(), None
    return cli.load_airfoil_arg(name, airfoil_model), None


def design_from_record(rec):
    """Warm-start design dict from a results entry (None if the entry has no design)."""
    if rec.get("chord_m") is None or rec.get("theta_rad") is None:
        return None
    return {"chord": np.asarray(rec["chord_m"], dtype=float),
            "theta": np.asarray(rec["theta_rad"], dtype=float),
            "diameter": float(rec["diameter_m"]), "omega": float(rec["omega_rad_s"])}


def output_patterns(case):
    """The figures a sweep of ``case`` writes into its folder (``--overwrite`` deletes them)."""
    return (f"x57_case{case}_*.png",)


class X57Front(engine.FrontStudy):
    """The X-57 sweep as an engine study (see :mod:`propnoise.cases.engine`).

    Parameters
    ----------
    case : {1, 2}
    optimizer : str
    diameter_max : float
        Case-2 diameter bound, m.
    airfoil : object or None
        Section model object (None: MH117); ``airfoil_name`` is its label in the settings.
    reference_starts : list of dict or None
        Cold starts (None: :func:`propnoise.cases.x57.reference_starts`; ``[]``: one start).
    problem_kwargs : dict
        Passed to :func:`propnoise.cases.x57.make_problem`.
    """

    target_key = "delta_target_db"
    reference_key = "oaspl_ref_db"

    def __init__(self, case=1, *, optimizer="SLSQP", diameter_max=x57.DIAMETER_MAX_M,
                 airfoil=None, airfoil_name=None, airfoil_model="auto", reference_starts=None,
                 problem_kwargs=None, metric="oaspl"):
        if case not in DEFAULTS:
            raise ValueError(f"case must be 1 or 2; got {case!r}")
        self.case = case
        self.optimizer = str(optimizer).upper()
        self.diameter_max = float(diameter_max)
        self.airfoil_name = airfoil_label(airfoil) if airfoil_name is None else airfoil_name
        self.airfoil_model = airfoil_model
        if metric not in x57.METRICS:
            raise ValueError(f"metric must be one of {', '.join(x57.METRICS)}; got {metric!r}")
        self.metric = metric
        self.problem_kwargs = dict(problem_kwargs or {}, metric=metric)
        if airfoil is not None:
            self.problem_kwargs["airfoil"] = airfoil
        #: Hidden targets split any wider step of a short front (see the engine).
        self.max_target_step = default_spacing(case)
        num_radial = self.problem_kwargs.get("num_radial", x57.NUM_RADIAL)
        self._starts = (x57.reference_starts(num_radial) if reference_starts is None
                        else list(reference_starts))

    # --- identification ---
    def header(self):
        return {"case": self.case}

    def settings(self):
        settings = {"diameter_max": self.diameter_max, "optimizer": self.optimizer,
                    "airfoil": self.airfoil_name, "airfoil_model": self.airfoil_model}
        if self.metric != "oaspl":  # absent for the paper's metric: older folders still resume
            settings["metric"] = self.metric
        layer = (self.problem_kwargs.get("broadband_options") or {}).get("boundary_layer")
        if layer not in (None, "untripped"):  # absent by default, as the metric
            settings["boundary_layer"] = layer
        return settings

    def cold_starts(self):
        return self._starts

    def output_patterns(self):
        return output_patterns(self.case)

    # --- one point ---
    def make_problem(self, target, reference, design, recorder_path):
        delta = None if reference is None else target
        return x57.make_problem(case=self.case, delta_oaspl_db=delta, oaspl_ref_db=reference,
                                optimizer=self.optimizer, diameter_max=self.diameter_max,
                                recorder_path=recorder_path, design=design,
                                **self.problem_kwargs)

    def violations(self, prob, target, reference):
        problems = []
        thrust = float(prob.get_val("thrust", units="N")[0])
        if not abs(thrust - x57.THRUST_N) <= THRUST_TOL_N:
            problems.append(f"thrust {thrust:.3f} N != {x57.THRUST_N} N")
        if reference is not None:
            achieved = float(prob.get_val(self.metric)[0, 0]) - reference
            if not abs(achieved - target) <= DELTA_TOL_DB:
                problems.append(f"dOASPL {achieved:.4f} dB != target {target:.4f} dB")
        return problems

    def record(self, prob, target, reference):
        # "oaspl_db" is the constrained metric's level (the tonal OASPL unless --metric).
        oaspl = float(prob.get_val(self.metric)[0, 0])
        ref = oaspl if reference is None else reference
        levels = {} if self.metric == "oaspl" else {  # every level the model has, by name
            f"{name}_level_db": clean(prob.get_val(name)[0, 0])
            for name in x57.METRICS[:x57.METRICS.index(self.metric) + 1]}
        return {**levels,
            "delta_target_db": float(target),
            "delta_oaspl_db": clean(oaspl - ref),
            "oaspl_db": clean(oaspl),
            "efficiency": clean(prob.get_val("efficiency")[0]),
            "thrust_n": clean(prob.get_val("thrust", units="N")[0]),
            "power_w": clean(prob.get_val("power", units="W")[0]),
            "omega_rad_s": clean(prob.get_val("omega", units="rad/s")[0]),
            "diameter_m": clean(prob.get_val("diameter", units="m")[0]),
            "radii_m": clean(prob.get_val("radii", units="m")[0]),
            "chord_m": clean(prob.get_val("chord", units="m")[0]),
            "theta_rad": clean(prob.get_val("theta", units="rad")[0]),
            "np_n_per_m": clean(prob.get_val("Np", units="N/m")[0]),
            "tp_n_per_m": clean(prob.get_val("Tp", units="N/m")[0]),
        }

    def failed_record(self, target, design):
        rec = dict.fromkeys(("delta_oaspl_db", "oaspl_db", "efficiency", "thrust_n", "power_w",
                             "omega_rad_s", "diameter_m", "radii_m", "chord_m", "theta_rad",
                             "np_n_per_m", "tp_n_per_m"))
        if design is not None:
            rec["chord_m"] = clean(design["chord"])
            rec["theta_rad"] = clean(design["theta"])
            rec["diameter_m"] = clean(design["diameter"])
            rec["omega_rad_s"] = clean(design["omega"])
        rec["delta_target_db"] = float(target)
        return rec

    def design_from_record(self, record):
        return design_from_record(record)

    def reference_from_record(self, record):
        return record.get("oaspl_db")

    def merit(self, record):
        return record.get("efficiency")

    @staticmethod
    def describe(record):
        def f(v, fmt):
            return format(v, fmt) if v is not None else "   n/a"
        return (f"dB  achieved {f(record.get('delta_oaspl_db'), '+7.3f')} dB  "
                f"efficiency {f(record.get('efficiency'), '.5f')}")


def format_point(index, total, rec):
    """One progress line: target, achieved ΔOASPL, efficiency, iterations, seconds."""
    return engine.format_point(index, total, rec, X57Front.target_key,
                               X57Front.describe(rec))


def run_sweep(case=1, *, points=None, final_delta=None, output_dir=None, optimizer="SLSQP",
              diameter_max=x57.DIAMETER_MAX_M, resume=False, overwrite=False, stream=None,
              reference_starts=None, repair=True, airfoil=None, airfoil_model="auto",
              metric="oaspl", max_step=None, **problem_kwargs):
    """Run (or resume) a Pareto sweep and return the results dictionary.

    Parameters
    ----------
    case : {1, 2}
        Which X-57 case.
    points : int or None
        Number of points including the unconstrained one (default 11).
    final_delta : float or None
        Last ΔOASPL target, dB (default -1 for case 1, -5 for case 2); must be finite.
    output_dir : path or None
        Where results.json, the recorder files and figures go (default ``results/x57_caseN``).
    optimizer : str
        "SLSQP" (default), "SNOPT" or "IPOPT".
    diameter_max : float
        Upper bound on the diameter in case 2, m.
    resume : bool
        Continue after the last finished point (or backward-pass step) of an existing run.
    overwrite : bool
        Delete the folder's own files (results, settings, histories, figures) first. Without
        ``resume`` or ``overwrite`` a folder holding results is refused
        (:class:`propnoise.cases.engine.ResultsExistError`).
    stream : file-like, None or False
        Where progress goes (default sys.stdout); no output with ``stream=False``.
    reference_starts : list of dict or None
        Starting designs for the unconstrained point (best successful one kept); None uses
        :func:`propnoise.cases.x57.reference_starts`; ``[]`` or one design: a single start.
    repair : bool or "needed"
        Backward pass: True re-solves every constrained point from its tighter neighbour's
        design (keeping the better), "needed" only where the front rises or a point failed,
        False skips it.
    airfoil : None, str, Path or airfoil object
        Section model: None or "mh117" (the paper's), "analytic" (with its area coefficient),
        a polar file, or an object such as :class:`propnoise.airfoils.AnalyticAirfoil`.
    airfoil_model : {"auto", "table", "xfoil", "neuralfoil"}
        Passed to ``load_airfoil(..., model=...)`` for a name or path (auto/table: the polar
        table).
    metric : {"oaspl", "oaspl_a", "oaspl_a_total"}
        The constrained level (see :func:`propnoise.cases.x57.make_problem`).
    max_step : float or None
        Largest ΔOASPL step solved in a row, dB (None: the default front's spacing,
        :func:`default_spacing`; 0: none): a wider step between the asked points is solved
        through hidden intermediate targets (see :func:`propnoise.cases.engine.run_front`).
    **problem_kwargs
        Passed to :func:`propnoise.cases.x57.make_problem` (area_coefficient, maxiter,
        num_times, ...).
    """
    if case not in DEFAULTS:
        raise ValueError(f"case must be 1 or 2; got {case!r}")
    if airfoil_model not in cli.AIRFOIL_MODELS:
        raise ValueError(f"airfoil_model must be one of {', '.join(cli.AIRFOIL_MODELS)}; "
                         f"got {airfoil_model!r}")
    # Fail on a bad optimizer name or limit before any work (and before touching the folder).
    x57.make_driver(optimizer, 1, 1e-6)
    for name in ("maxiter", "tol"):
        if name in problem_kwargs:
            check_positive_option(name, problem_kwargs[name])
    if not (math.isfinite(float(diameter_max)) and float(diameter_max) > x57.DIAMETER_MIN_M):
        raise ValueError(f"diameter_max must be a finite number > {x57.DIAMETER_MIN_M} m (the "
                         f"lower diameter bound); got {diameter_max!r}")
    points = DEFAULTS[case]["points"] if points is None else int(points)
    final_delta = DEFAULTS[case]["final_delta"] if final_delta is None else float(final_delta)
    targets = sweep_targets(points, final_delta)
    if output_dir is None:
        layer = (problem_kwargs.get("broadband_options") or {}).get("boundary_layer",
                                                                     "untripped")
        output_dir = default_output_dir(case, diameter_max, airfoil_label(airfoil), airfoil_model,
                                        metric, layer)
    # The folder is checked before the section model is loaded (XFOIL can take minutes).
    engine.check_fresh_output(output_dir, resume=resume, overwrite=overwrite,
                              patterns=output_patterns(case), study={"case": case})
    airfoil_obj, area = resolve_airfoil(airfoil, airfoil_model)
    if area is not None:
        problem_kwargs.setdefault("area_coefficient", area)
    if airfoil is None:
        label = x57.AIRFOIL_NAME
    elif isinstance(airfoil, (str, Path)) and str(airfoil).lower() in NAMED_AIRFOILS:
        label = str(airfoil).lower()
    else:
        label = airfoil_label(airfoil_obj)
    study = X57Front(case, optimizer=optimizer, diameter_max=diameter_max, airfoil=airfoil_obj,
                     airfoil_name=label, airfoil_model=airfoil_model,
                     reference_starts=reference_starts, problem_kwargs=problem_kwargs,
                     metric=metric)
    return engine.run_front(study, targets, output_dir, resume=resume, overwrite=overwrite,
                            stream=stream, repair=repair, max_step=max_step)


DESCRIPTIONS = {
    None: "X-57 cruise propeller: maximize efficiency at 700 N thrust for a sweep of "
          "sideline-OASPL constraints (Pareto front); --case 1 or 2.",
    1: "X-57 cruise propeller, case 1 of the paper: chord and twist only (D = 1.5 m and "
       "236 rad/s fixed); maximize efficiency at 700 N thrust with the sideline OASPL 0 to -1 dB "
       "from the unconstrained optimum (11 points). Results in results/x57_case1/.",
    2: "X-57 cruise propeller, case 2 of the paper: chord, twist, diameter (0.75 m to "
       "--diameter-max) and rotation rate; maximize efficiency at 700 N thrust with the sideline "
       "OASPL 0 to -5 dB from the unconstrained optimum (11 points). Results in "
       "results/x57_case2/ (results/x57_case2_dmax3/ with --diameter-max 3).",
}


def build_parser(case=None):
    """Argument parser of the sweep command (``case`` fixes --case for the examples)."""
    import argparse

    p = cli.ArgumentParser(
        prog="python -m propnoise.cases.sweep" if case is None else f"x57_case{case}.py",
        description=DESCRIPTIONS[case])
    if case is None:
        p.add_argument("--case", type=int, choices=(1, 2), default=1,
                       help="1: chord and twist; 2: also diameter and rotation rate (default 1)")
    spacing = "0.1 dB for case 1, 0.5 dB for case 2" if case is None else \
        f"{default_spacing(case):g} dB"
    final = {None: "-1 for case 1, -5 for case 2", 1: "-1", 2: "-5"}[case]
    cli.add_sweep_arguments(
        p, points_help="number of points including the unconstrained one (default 11)",
        output_help="output folder (default results/x57_caseN/, with a suffix for another "
                    "--diameter-max, --airfoil, --airfoil-model, --metric or "
                    "--boundary-layer)",
        airfoil_help="section model: 'mh117' (default, the paper's), 'analytic' (a smooth "
                     "closed-form fit to MH117, see x57.analytic_mh117_fit) or a polar file",
        max_step=0.1,
        max_step_help="largest ΔOASPL step solved in a row, dB: a wider step between the asked "
                      "points is solved through hidden intermediate targets (warm starts, not "
                      f"reported); default the default front's spacing ({spacing}), 0 for none")
    p.add_argument("--final-delta", type=cli.negative_float, default=None, metavar="DB",
                   help=f"last OASPL change, dB, < 0 (default {final})")
    p.add_argument("--diameter-max", type=cli.finite_float, default=None, metavar="M",
                   help=argparse.SUPPRESS if case == 1 else
                   f"case 2 diameter upper bound, m (default {x57.DIAMETER_MAX_M:g}; the paper "
                   "also uses 3.0); refused in case 1 (fixed diameter)")
    p.add_argument("--metric", default="oaspl", choices=x57.METRICS,
                   help="constrained level: oaspl (tonal, default), oaspl_a (tonal dB(A)) or "
                        "oaspl_a_total (tonal + broadband dB(A))")
    p.add_argument("--boundary-layer", default="untripped", choices=("untripped", "tripped"),
                   help="boundary layer of the broadband (BPM) model with --metric "
                        "oaspl_a_total: untripped (natural transition, default) or tripped")
    p.add_argument("--compare", type=cli.results_folder, nargs="*", default=(), metavar="DIR",
                   help="other results folders whose fronts go on the efficiency figure "
                        "(default none)")
    return p


def main(argv=None, case=None):
    """Command-line entry point; returns a process exit code (0 all points converged, 1 some
    did not, 2 bad arguments or a refused output folder, 130 interrupted)."""
    try:
        args = build_parser(case).parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a one-line error (2)
        return exc.code
    case = args.case if case is None else case
    prog = f"x57_case{case}.py"
    if case == 1 and args.diameter_max is not None:
        return cli.error("--diameter-max applies to case 2 only: case 1 keeps the diameter at "
                         f"{x57.DIAMETER_M:g} m")
    diameter_max = x57.DIAMETER_MAX_M if args.diameter_max is None else args.diameter_max
    if args.optimizer != "SLSQP":
        try:
            x57.make_driver(args.optimizer, 1, 1e-6)
        except ImportError as exc:
            return cli.error(exc)
    if not diameter_max > x57.DIAMETER_MIN_M:
        return cli.error(f"--diameter-max must be > {x57.DIAMETER_MIN_M} m (the lower diameter "
                         f"bound); got {diameter_max:g}")
    if args.airfoil.lower() == "analytic" and not _uses_table(args.airfoil_model):
        return cli.error("--airfoil analytic is a closed-form model; it takes no --airfoil-model")
    if args.boundary_layer != "untripped" and args.metric != "oaspl_a_total":
        return cli.error("--boundary-layer applies to the broadband model: use it with --metric "
                         "oaspl_a_total")
    out_dir = args.output or default_output_dir(case, diameter_max, args.airfoil,
                                                args.airfoil_model, args.metric,
                                                args.boundary_layer)
    extra = ({} if args.boundary_layer == "untripped" else
             {"broadband_options": {"boundary_layer": args.boundary_layer}})
    try:
        data = run_sweep(case, points=args.points, final_delta=args.final_delta,
                         output_dir=out_dir, optimizer=args.optimizer,
                         diameter_max=diameter_max, resume=args.resume,
                         overwrite=args.overwrite, maxiter=args.maxiter, airfoil=args.airfoil,
                         airfoil_model=args.airfoil_model, metric=args.metric,
                         max_step=args.max_step, **extra)
    except ValueError as exc:  # bad settings, a refused folder, a --resume that does not match
        return cli.error(exc)
    except KeyboardInterrupt:
        return cli.interrupted(prog, out_dir)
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
        except KeyboardInterrupt:
            return cli.interrupted(prog, out_dir)
        else:
            print("figures: " + ", ".join(str(f) for f in files))
    return 0 if n_ok == len(data["points"]) else 1


__all__ = ["DEFAULTS", "THRUST_TOL_N", "DELTA_TOL_DB", "RESULTS_FILE", "SETTINGS_FILE",
           "X57Front", "DESCRIPTIONS", "sweep_targets", "default_spacing", "output_patterns",
           "default_output_dir", "airfoil_label", "resolve_airfoil",
           "design_from_record", "format_point", "run_sweep", "build_parser", "main",
           "write_json_atomic"]

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
