"""Front-sweep engine: solve a sequence of optimizations (a Pareto front) safely and resumably.

The engine knows nothing about propellers. It solves a list of *targets* (e.g. ΔOASPL = 0,
-0.1, ... dB, or a list of noise limits for a trajectory) one optimization per target, and takes
care of everything around the optimizations:

* **warm starts** — point k starts from the design of the last successful point;
* **continuation** — when two asked targets are further apart than the study's
  ``max_target_step``, hidden intermediate targets are solved in between (warm starts through
  them) and not reported; their cost is charged to the next reported point;
* **multi-start** — the first point (the *anchor*) is solved from every cold start the study
  offers and the best is kept; a later point whose warm start fails is retried from them;
* **backward pass** — after the forward pass each constrained point k is re-solved from point
  k+1's optimum and the better result kept (targets are ordered from loosest to tightest, so a
  tighter point's optimum is feasible for a looser one and the front cannot get worse as the
  target loosens);
* **files** — ``DIR/results.json`` is rewritten atomically (temporary file + ``os.replace``)
  after every point and every backward-pass step, each optimization's history goes to
  ``DIR/point_NN[suffix].sqlite``, and ``DIR/sweep_settings.json`` identifies the run;
* **never destroying results** — a folder that already holds the engine's (or the study's)
  files is refused unless ``resume=True`` (continue after the last finished point, or the
  backward-pass step that was in progress) or ``overwrite=True`` (delete only those files, then
  start again) is given; ``--resume`` refuses a folder made with other targets or settings;
* **progress** — one line per point and a tqdm bar over the solves that will run: the points,
  their hidden targets and the backward-pass steps (after the forward pass, only the steps
  that will actually be solved: ``repair="needed"`` usually has none), so its ETA covers the
  remaining run and no more;
* **versions** — ``results.json`` records the versions of propnoise, numpy, scipy and
  OpenMDAO (and Dymos, when loaded) that made it (``"versions"``; a resumed run made with
  other versions keeps the earlier ones in ``"earlier_versions"``).

A killed sweep loses at most the point in progress (with its hidden targets). Failed
optimizations and exceptions raised by a model are data: the point is recorded with
``success: false`` and its message (and a traceback) and the sweep goes on.

The study protocol
------------------
A *study* is any object with the attributes and methods below (subclass :class:`FrontStudy` to
get the optional ones). A *design* is whatever the study uses to start an optimization (a dict
of arrays, say); the engine only passes it around, and ``None`` means "the study's default
start". A *record* is a JSON-safe dict describing one solved point.

Required:

``target_key`` : str
    Key of a record that holds the point's target (e.g. ``"delta_target_db"``).
``reference_key`` : str
    Top-level key of ``results.json`` holding the anchor's reference value (e.g.
    ``"oaspl_ref_db"``).
``header()`` -> dict
    Top-level fields of ``results.json`` identifying the study (e.g. ``{"case": 1}``);
    ``--resume`` refuses a results file whose header differs.
``settings()`` -> dict
    JSON-safe settings that identify a run (optimizer, section model, bounds, ...). Written to
    ``sweep_settings.json``; ``--resume`` refuses a folder whose settings differ in any key.
``make_problem(target, reference, design, recorder_path)`` -> om.Problem
    A set-up problem with its driver for one point, started from ``design``. The anchor
    (index 0) is called with ``reference=None`` and solves the study's unconstrained (or
    anchor) problem; later points get the anchor's reference value. ``recorder_path`` is a
    ``.sqlite`` path for the history (see
    :func:`propnoise.cases.driver_adapter.add_history_recorder`) or None.
``violations(prob, target, reference)`` -> list of str
    Called with the model at the optimizer's returned point; each string names a constraint
    that is not met (the point is then recorded as failed). Return ``[]`` if all hold.
``record(prob, target, reference)`` -> dict
    The study's fields of a solved point (JSON-safe; use :func:`clean`), including
    ``target_key``. The engine adds its own bookkeeping keys (:data:`BOOKKEEPING_KEYS`).
``failed_record(target, design)`` -> dict
    The same fields for a point whose problem raised: ``None`` where unknown, the target and,
    when known, the starting design.
``design_from_record(record)`` -> design or None
    The warm start a record gives (None if the record has no design).
``reference_from_record(record)`` -> float or None
    The reference value the anchor's record gives (e.g. its OASPL).
``merit(record)`` -> float or None
    Higher is better (e.g. efficiency); None for a record without one. Used to choose between
    starts and in the backward pass.

Optional (defaults in :class:`FrontStudy`):

``uses_reference`` : bool (True)
    Points after the anchor need the anchor's reference; without one they are recorded as
    failed. A study with absolute targets sets it False.
``cold_starts()`` -> list of designs ([])
    Starting designs for the anchor (best kept) and for retrying a failed warm start.
``output_patterns()`` -> tuple of glob patterns (())
    Other files the study writes into the output folder (figures): ``overwrite=True`` deletes
    them too, and their presence counts as "the folder holds results".
``describe(record)`` -> str
    The study's part of a progress line (default: the merit).
``max_target_step`` : float or None (None)
    The largest step between consecutive targets the study's continuation is trusted with
    (e.g. the spacing of its default front). A front asked for fewer, wider-spaced points is
    solved through *hidden* intermediate targets (see :func:`hidden_targets`): each is
    warm-started from the last success and its optimum warm-starts the next, but only the
    asked targets are reported. None: no hidden targets.

What the engine does with one point (:func:`run_point`): delete an old ``recorder_path``, call
``make_problem``, run it through :func:`propnoise.cases.driver_adapter.run_driver` (which leaves
the model evaluated at the optimizer's returned point), call ``violations`` and ``record``, add
the bookkeeping, and ``prob.cleanup()``. An exception from ``make_problem`` or the run becomes
``failed_record`` + bookkeeping + ``traceback``; the study never needs to catch anything. The
study is free to keep state between calls (caches, a loaded airfoil), but the engine may call it
again for the same target (multi-start, retries, backward pass, a resumed run). Designs are never
written to disk by the engine: ``record`` must contain what ``design_from_record`` needs, so a
resumed run can warm-start from the file.

Minimal example (a one-variable front; ``make_problem`` returns an ``om.Problem`` with a
``ScipyOptimizeDriver`` whose constraint is ``y <= target``)::

    class Parabola(FrontStudy):
        target_key, reference_key, uses_reference = "limit", "unused", False
        def header(self): return {"study": "parabola"}
        def settings(self): return {"optimizer": "SLSQP"}
        def make_problem(self, target, reference, design, recorder_path): ...
        def violations(self, prob, target, reference): return []
        def record(self, prob, target, reference):
            return {"limit": target, "x": clean(prob.get_val("x")[0]),
                    "f": clean(prob.get_val("f")[0])}
        def failed_record(self, target, design): return {"limit": target, "x": None, "f": None}
        def design_from_record(self, rec): return None if rec["x"] is None else rec["x"]
        def reference_from_record(self, rec): return None
        def merit(self, rec): return None if rec["f"] is None else -rec["f"]

    data = run_front(Parabola(), [2.0, 1.0, 0.5], "results/parabola", resume=True)

Building blocks for studies that schedule points themselves (e.g. in parallel): :func:`run_point`
(one optimization, never raises for a failed one), :func:`prepare_output_dir`,
:func:`write_json_atomic`, :func:`clean` and :func:`progress_bar`.
"""

import json
import math
import os
import sys
import time
import traceback
import warnings
from pathlib import Path

import numpy as np

from propnoise import _provenance
from propnoise.cases import driver_adapter
from propnoise.studies.runner import StudyFolderError, check_study_folder, write_text_atomic


def ignore_dymos_import_warning():
    """Silence the one deprecation notice Dymos' import raises (OpenMDAO 3.45: "The INF_BOUND
    sentinel in OpenMDAO is deprecated", an ``OMDeprecationWarning`` from ``dymos.utils.misc``).

    Dymos is imported by the first ``om.Problem()`` of every process (OpenMDAO loads the report
    plugins Dymos registers), so without this the notice is printed once per process — once
    per Dask worker, over the progress bar. The filter matches that message and category only;
    every other warning is shown as before. Called when this module (and
    :mod:`propnoise.cases.x57`) is imported.
    """
    from openmdao.utils.om_warnings import OMDeprecationWarning

    warnings.filterwarnings("ignore", message="The INF_BOUND sentinel in OpenMDAO is deprecated",
                            category=OMDeprecationWarning)


ignore_dymos_import_warning()

RESULTS_FILE = "results.json"
SETTINGS_FILE = "sweep_settings.json"
#: Files of the engine's own in an output folder (``overwrite`` deletes them, nothing else).
ENGINE_PATTERNS = (RESULTS_FILE, SETTINGS_FILE, "point_*.sqlite", "point_*.sqlite-journal",
                   RESULTS_FILE + ".*.tmp", SETTINGS_FILE + ".*.tmp")
#: Keys the engine adds to every record.
BOOKKEEPING_KEYS = ("success", "iterations", "wall_s", "message", "model_evaluations",
                    "backward_pass")
#: Costs summed over all attempts at a point (starts, retries, backward-pass re-solves).
COST_KEYS = ("iterations", "wall_s", "model_evaluations")
#: Backward-pass repair modes.
REPAIR_MODES = (True, False, "needed")


class SweepSetupError(ValueError):
    """Settings or an output folder the engine refuses (a one-line message; nothing written)."""


class ResultsExistError(SweepSetupError):
    """The output folder already holds results and neither resume nor overwrite was asked."""


class FrontStudy:
    """Base class of a study: the optional parts of the protocol (see the module docstring)."""

    uses_reference = True
    max_target_step = None

    def cold_starts(self):
        return []

    def output_patterns(self):
        return ()

    def describe(self, record):
        value = self.merit(record)
        return f"merit {value:.6g}" if value is not None else "merit n/a"


# --- files ------------------------------------------------------------------------------------

def write_json_atomic(path, data):
    """Write ``data`` as JSON to ``path`` through a temporary file and ``os.replace``
    (:func:`propnoise.studies.runner.write_text_atomic`: mode 0644 less the umask, like the
    study runner's records).

    NaN and infinities are refused (``ValueError``) and the previous file is kept intact.
    """
    write_text_atomic(path, json.dumps(data, indent=1, allow_nan=False))


def clean(value):
    """Numpy values to JSON-safe lists/floats; non-finite floats become None."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        v = float(arr)
        return v if math.isfinite(v) else None
    return [clean(v) for v in arr]


def versions():
    """Versions of the packages that make a result: propnoise, numpy, scipy, OpenMDAO (and
    Dymos when it is loaded); see :func:`propnoise._provenance.versions`."""
    return _provenance.versions()


def hidden_targets(targets, max_step):
    """The hidden intermediate targets of a front: a list, for every target k, of the targets
    solved (not reported) between target k-1 and target k.

    Consecutive targets further apart than ``max_step`` get evenly spaced intermediate targets
    so that no step exceeds it; ``max_step`` None, 0 or infinite: none.
    """
    targets = [float(t) for t in targets]
    out = [[] for _ in targets]
    if not max_step or not math.isfinite(max_step):
        return out
    for k in range(1, len(targets)):
        a, b = targets[k - 1], targets[k]
        n = math.ceil(abs(b - a) / max_step - 1e-9)
        out[k] = [float(round(a + j * (b - a) / n, 10)) for j in range(1, n)]
    return out


def check_output_dir(path):
    """Raise :class:`SweepSetupError` if ``path`` cannot be (or become) a writable folder.

    Creates nothing (the rule of :func:`propnoise.studies.runner.check_study_folder`, which the
    study runner applies to its folders too).
    """
    try:
        check_study_folder(path)
    except StudyFolderError as exc:
        raise SweepSetupError(str(exc)) from None


def own_files(out_dir, patterns=()):
    """The engine's files (and the study's ``patterns``) present in ``out_dir``, sorted."""
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        return []
    found = set()
    for pattern in tuple(ENGINE_PATTERNS) + tuple(patterns):
        found.update(p for p in out_dir.glob(pattern) if p.is_file())
    return sorted(found)


def _summary(files):
    names = [f.name for f in files]
    points = sum(n.startswith("point_") for n in names)
    shown = [n for n in names if not n.startswith("point_")][:3]
    if points:
        shown.append(f"{points} point_*.sqlite")
    return ", ".join(shown)


def check_fresh_output(output_dir, *, resume=False, overwrite=False, patterns=(), study=None):
    """The checks of :func:`prepare_output_dir`, creating and deleting nothing (a script calls
    it before any work); returns the folder's own files.

    Raises :class:`SweepSetupError` for a path that cannot be a writable folder or for
    ``resume`` with ``overwrite``, and :class:`ResultsExistError` for a folder that holds
    results (of ``study``'s ``output_patterns()`` too, when given) without ``resume`` or
    ``overwrite``, or — when ``study`` (a study or its ``header()`` dict) is given and
    ``overwrite`` is not — the results of another study (:func:`foreign_results`).
    """
    out_dir = Path(output_dir)
    if resume and overwrite:
        raise SweepSetupError("give --resume (resume=True) or --overwrite (overwrite=True), "
                              "not both")
    check_output_dir(out_dir)
    if study is not None:
        if not isinstance(study, dict):
            patterns = tuple(patterns) + tuple(study.output_patterns())
        foreign = None if overwrite else foreign_results(out_dir, study)
        if foreign:
            raise (SweepSetupError(f"cannot resume: {foreign}") if resume
                   else ResultsExistError(foreign))
    existing = own_files(out_dir, patterns)
    if existing and not (resume or overwrite):
        raise ResultsExistError(
            f"{out_dir} already holds results of a sweep ({_summary(existing)}); use --resume "
            "(resume=True) to continue it or --overwrite (overwrite=True) to delete those files "
            "and start again")
    return existing


def prepare_output_dir(output_dir, *, resume=False, overwrite=False, patterns=()):
    """Check, create and (with ``overwrite``) clear a sweep's output folder; returns its Path.

    Raises :class:`ResultsExistError` when the folder holds the engine's or the study's files
    and neither ``resume`` nor ``overwrite`` is set, and :class:`SweepSetupError` for a path
    that is a file or not writable, or for ``resume`` with ``overwrite``. ``overwrite`` deletes
    only the files matched by :data:`ENGINE_PATTERNS` and ``patterns``.
    """
    out_dir = Path(output_dir)
    existing = check_fresh_output(out_dir, resume=resume, overwrite=overwrite,
                                  patterns=patterns)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SweepSetupError(f"output folder {out_dir} cannot be created: {exc.strerror}") \
            from exc
    if overwrite:
        for f in existing:
            f.unlink()
    return out_dir


def _study_name(data):
    """How a results file names its study ("study x57_takeoff", "case 1")."""
    for key in ("study", "case"):
        if key in data:
            return f"{key} {data[key]}"
    return "an unknown study"


def foreign_results(out_dir, study):
    """A one-line description of the *other* study whose results.json ``out_dir`` holds, or
    None (no file, an unreadable one, or one of ``study``'s own header). ``study`` is a study
    or its ``header()`` dict."""
    header = study if isinstance(study, dict) else study.header()
    path = Path(out_dir) / RESULTS_FILE
    if not path.is_file():
        return None
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict):
        return None
    if all(data.get(k) == v for k, v in header.items()):
        return None
    return (f"{path} holds the results of another study ({_study_name(data)}), not "
            f"{_study_name(header)}; give another --output, or --overwrite to replace "
            "them")


def load_for_resume(out_dir, study, targets):
    """The results to continue from ``out_dir`` (None if it has no results file yet).

    Raises :class:`SweepSetupError` if the file belongs to another study header, targets that
    are not a prefix of ``targets``, or different :meth:`settings`.
    """
    out_dir = Path(out_dir)
    path = out_dir / RESULTS_FILE
    if not path.exists():
        return None
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError) as exc:
        raise SweepSetupError(f"cannot resume {path}: it is not readable JSON ({exc})") from exc
    foreign = foreign_results(out_dir, study)
    if foreign:
        raise SweepSetupError(f"cannot resume: {foreign}")
    settings_path = out_dir / SETTINGS_FILE
    if settings_path.exists():
        with open(settings_path) as f:
            old = json.load(f)
        for key, value in study.settings().items():
            if key in old and old[key] != value:
                raise SweepSetupError(f"cannot resume {path}: it was run with {key}={old[key]!r}, "
                                      f"now {key}={value!r}")
    done = data.get("points", [])
    if len(done) > len(targets):
        raise SweepSetupError(f"{path} already has {len(done)} points, more than the "
                              f"{len(targets)} requested")
    for rec, target in zip(done, targets, strict=False):  # done may be shorter
        if not math.isclose(rec[study.target_key], target, abs_tol=1e-9):
            raise SweepSetupError(
                f"cannot resume {path}: its targets {[r[study.target_key] for r in done]} are "
                f"not the first ones of {list(targets)} (same --points and --final-delta needed)")
    return data


# --- one point --------------------------------------------------------------------------------

def _bookkeeping(success, iterations, wall_s, message, evaluations):
    return {"success": bool(success), "iterations": int(iterations), "wall_s": float(wall_s),
            "message": str(message), "model_evaluations": int(evaluations),
            "backward_pass": None}


def run_point(study, target, reference, design, recorder_path=None):
    """Optimize one point of ``study``; returns its record (never raises for a failed point).

    The record is ``study.record(...)`` (or ``study.failed_record(...)`` when building or
    running the problem raised, with a ``traceback``) plus :data:`BOOKKEEPING_KEYS`.
    ``KeyboardInterrupt`` and ``SystemExit`` propagate.
    """
    start = time.perf_counter()
    prob = None
    try:
        if recorder_path is not None and os.path.exists(recorder_path):
            os.unlink(recorder_path)
        prob = study.make_problem(target, reference, design, recorder_path)
        run = driver_adapter.run_driver(prob)
        ok, message = run.success, run.message
        problems = list(study.violations(prob, target, reference))
        if ok and problems:
            ok = False
            message = f"{message}; constraint not met: {', '.join(problems)}"
        rec = dict(study.record(prob, target, reference))
        rec.update(_bookkeeping(ok, run.iterations, time.perf_counter() - start, message,
                                run.evaluations))
    except Exception as exc:  # a failed point is data, not the end of the sweep
        rec = dict(study.failed_record(target, design))
        rec.update(_bookkeeping(False, driver_adapter.iterations_so_far(prob),
                                time.perf_counter() - start, f"{type(exc).__name__}: {exc}", 0))
        rec["traceback"] = traceback.format_exc(limit=5)
    finally:
        if prob is not None:
            try:
                prob.cleanup()
            except Exception:
                pass
    return rec


def better(study, a, b, margin=0.0):
    """Is record ``a`` preferable to ``b``: success first, then merit (by more than margin)?"""
    if a["success"] != b["success"]:
        return a["success"]
    ma, mb = study.merit(a), study.merit(b)
    ma = -np.inf if ma is None else ma
    mb = -np.inf if mb is None else mb
    return ma > mb + margin


# --- progress ---------------------------------------------------------------------------------

def format_point(index, total, rec, target_key, detail=""):
    """One progress line: point number, target, the study's detail, iterations, time, status."""
    status = "ok" if rec["success"] else f"FAILED ({rec['message']})"
    return (f"point {index + 1:2d}/{total}  target {rec[target_key]:+7.3f} {detail}  "
            f"iterations {rec['iterations']:3d}  {rec['wall_s']:6.1f} s  {status}")


def progress_bar(total, initial=0, stream=None, desc="sweep"):
    """A tqdm bar over ``total`` solves of which ``initial`` were done by an earlier run.

    ``smoothing=0`` makes the ETA the mean time per solve of *this* run times the solves left
    (the points differ in cost; a resumed run's earlier solves cost it nothing). ``stream=False``
    disables it.
    """
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, file=sys.stdout if stream is None else stream,
                disable=stream is False, smoothing=0, mininterval=0, unit="solve", desc=desc,
                dynamic_ncols=False, ncols=80, leave=True)


# --- the sweep --------------------------------------------------------------------------------

def _backward_candidates(points, total, repair):
    """Indices the backward pass still has to visit (tightest-but-one to the second point)."""
    if not repair:
        return []
    ks = range(total - 2, 0, -1)
    if repair == "needed":
        return list(ks)
    return [k for k in ks if k >= len(points) or points[k].get("backward_pass") is None]


def _backward_step_runs(study, points, k, repair):
    """Will the backward-pass step at point k solve anything (with the points as they are)?"""
    nxt, cur = points[k + 1], points[k]
    if not nxt["success"]:
        return False
    if repair == "needed":
        return not cur["success"] or better(study, nxt, cur, margin=0.0)
    return True


def _check_max_step(max_step):
    if max_step is None or max_step is False:
        return None
    try:
        value = float(max_step)
    except (TypeError, ValueError):
        raise SweepSetupError(f"max_step must be a number of target units; got {max_step!r}") \
            from None
    if math.isnan(value) or value < 0:
        raise SweepSetupError(f"max_step must be >= 0 (0 or inf: no hidden targets); got "
                              f"{max_step!r}")
    return value


def run_front(study, targets, output_dir, *, resume=False, overwrite=False, stream=None,
              repair=True, max_step=None):
    """Run (or resume) a front of ``study`` over ``targets`` and return the results dict.

    Parameters
    ----------
    study : object
        Implements the study protocol (module docstring).
    targets : sequence of float
        Finite targets, loosest first; the first is the anchor (solved with
        ``reference=None``).
    output_dir : path
        Folder of ``results.json``, ``sweep_settings.json`` and the ``point_*.sqlite`` files.
    resume : bool
        Continue an earlier run in ``output_dir``: after its last finished point, then the
        backward pass from the step that was in progress (steps already done are not repeated,
        so every cost is counted once).
    overwrite : bool
        Delete the folder's own files first (see :func:`prepare_output_dir`).
    stream : file-like, None or False
        Progress output (default ``sys.stdout``); ``False`` for none.
    repair : True, False or "needed"
        Backward pass: True re-solves every constrained point (once per run, resumable),
        "needed" only a point that failed or that its tighter neighbour beats (checked every
        time the sweep is run or resumed), False skips it.
    max_step : float or None
        Largest step between targets solved in a row (None: ``study.max_target_step``; 0 or
        ``math.inf``: no hidden targets). Wider steps between the asked targets are split by
        hidden targets (:func:`hidden_targets`), solved and not reported: point k's record
        lists them under ``"hidden_targets"`` (target, success, iterations) and its costs
        include theirs.

    Returns
    -------
    dict
        ``{**study.header(), study.reference_key: value, "versions": {...}, "points":
        [record, ...]}``, as in ``results.json``.
    """
    targets = [float(t) for t in targets]
    if not targets:
        raise SweepSetupError("a sweep needs at least one target")
    bad = [t for t in targets if not math.isfinite(t)]
    if bad:
        raise SweepSetupError(f"sweep targets must be finite; got {bad[0]!r}")
    if repair not in REPAIR_MODES:
        raise SweepSetupError(f"repair must be True, False or 'needed'; got {repair!r}")
    if max_step is None:
        max_step = getattr(study, "max_target_step", None)
    max_step = _check_max_step(max_step)
    hidden = hidden_targets(targets, max_step)
    out_dir = Path(output_dir)
    check_output_dir(out_dir)
    if not resume and not overwrite:
        foreign = foreign_results(out_dir, study)
        if foreign:
            raise ResultsExistError(foreign)
    data = load_for_resume(out_dir, study, targets) if resume else None
    out_dir = prepare_output_dir(out_dir, resume=resume, overwrite=overwrite,
                                 patterns=study.output_patterns())
    total = len(targets)
    key = study.target_key

    def say(text):
        if stream is not False:
            bar.write(text, file=sys.stdout if stream is None else stream)

    settings = {**study.header(), **study.settings(), "targets": targets}
    if max_step and math.isfinite(max_step):
        settings["max_target_step"] = max_step
    write_json_atomic(out_dir / SETTINGS_FILE, settings)
    resumed_note = None
    now = versions()
    if data is None:
        if resume:
            resumed_note = (f"--resume: no {out_dir / RESULTS_FILE} yet, starting from the first "
                            "point")
        data = {**study.header(), study.reference_key: None, "versions": now, "points": []}
    else:
        data.setdefault(study.reference_key, None)
        old = data.get("versions")
        if old is not None and old != now:
            earlier = data.setdefault("earlier_versions", [])
            if old not in earlier:
                earlier.append(old)
        data["versions"] = now
        resumed_note = (f"resuming {out_dir / RESULTS_FILE}: {len(data['points'])} of {total} "
                        "points done")
    points = data["points"]
    first_new = len(points)
    backward = _backward_candidates(points, total, repair)
    done_backward = (total - 2 - len(backward)) if repair is True and total > 2 else 0
    done_before = first_new + sum(len(h) for h in hidden[:first_new]) + done_backward
    forward_solves = sum(1 + len(h) for h in hidden[first_new:])
    # Before the forward pass the backward pass's cost is unknown: every step for repair=True
    # (each usually runs), none for "needed" (usually none runs); the total is set to the steps
    # that will run once the forward pass is done.
    expected_backward = len(backward) if repair is True else 0
    bar = progress_bar(done_before + forward_solves + expected_backward, initial=done_before,
                       stream=stream)
    try:
        if resumed_note:
            say(resumed_note)
        starts = list(study.cold_starts())

        def reference():
            return data[study.reference_key]

        def solve(k, start_design, designs=None, tag="", target=None):
            """Point k (or a hidden ``target`` before it) from ``start_design`` (or the best of
            ``designs``), costs summed."""
            target = targets[k] if target is None else target
            ref = reference() if k > 0 else None
            if k > 0 and ref is None and study.uses_reference:
                rec = dict(study.failed_record(target, start_design))
                rec.update(_bookkeeping(False, 0, 0.0, "no reference: the anchor point did not "
                                        "produce one", 0))
                return rec
            designs = [start_design] if designs is None else designs
            best, spent = None, dict.fromkeys(COST_KEYS, 0)
            for j, d in enumerate(designs):
                suffix = tag + ("" if j == 0 else f"_start{j}")
                rec = run_point(study, target, ref, d,
                                str(out_dir / f"point_{k:02d}{suffix}.sqlite"))
                for c in COST_KEYS:
                    spent[c] += rec[c]
                if best is None or better(study, rec, best):
                    best = rec
            best = dict(best)
            if len(designs) > 1:
                best["message"] += (f" (best of {len(designs)} starting designs; iterations "
                                    "and time are the total over all of them)")
            best.update(spent)
            return best

        def line(k, rec):
            detail = study.describe(rec) if rec.get(key) is not None else ""
            return format_point(k, total, rec, key, detail)

        # Forward pass: the anchor, then each target warm-started from the last success
        # (through the hidden targets before it, if any).
        design = None
        for rec in reversed(points):
            design = study.design_from_record(rec) if rec["success"] else None
            if design is not None:
                break
        for k in range(first_new, total):
            steps, step_costs = [], dict.fromkeys(COST_KEYS, 0)
            for j, t in enumerate(hidden[k], start=1):
                step = solve(k, design, tag=f"_step{j}", target=t)
                for c in COST_KEYS:
                    step_costs[c] += step[c]
                steps.append({"target": t, "success": step["success"],
                              "iterations": step["iterations"]})
                if step["success"] and study.design_from_record(step) is not None:
                    design = study.design_from_record(step)
                detail = study.describe(step) if step.get(key) is not None else ""
                say(f"  hidden target {j}/{len(hidden[k])} before point {k + 1}: "
                    f"{t:+7.3f} {detail}  iterations {step['iterations']:3d}  "
                    f"{'ok' if step['success'] else 'FAILED (' + step['message'] + ')'}")
                bar.update(1)
            rec = solve(k, design, (starts or [None]) if k == 0 else None)
            if k > 0 and not rec["success"] and starts and (reference() is not None
                                                            or not study.uses_reference):
                # the continuation failed: try the cold starts and keep the best
                cold = solve(k, None, starts, tag="_cold")
                for c in COST_KEYS:
                    cold[c] += rec[c]
                if better(study, cold, rec):
                    cold["message"] += " (warm start failed; solved from the cold starts)"
                    rec = cold
                else:
                    for c in COST_KEYS:
                        rec[c] = cold[c]
            if steps:
                for c in COST_KEYS:
                    rec[c] += step_costs[c]
                rec["hidden_targets"] = steps
                rec["message"] += (f" (continued through {len(steps)} hidden targets; their "
                                   "iterations and time are included)")
            if k == 0:
                ref = study.reference_from_record(rec)
                if ref is not None:
                    data[study.reference_key] = ref
                    if not rec["success"]:
                        say("warning: the anchor optimization did not converge; its reference "
                            "value is still used")
            points.append(rec)
            write_json_atomic(out_dir / RESULTS_FILE, data)
            if rec["success"]:
                design = study.design_from_record(rec)
            say(line(k, rec))
            bar.update(1)

        # Backward pass: re-solve point k from point k+1's optimum and keep the better. The
        # step's mark ("improved", "kept", "skipped") is saved with the point, so a resumed
        # sweep continues after the last step done instead of repeating (and re-charging) it.
        # The bar counts the steps that will solve something, re-counted before every step
        # (an improved point can make its looser neighbour's step needed).
        for i, k in enumerate(backward):
            will_run = [_backward_step_runs(study, points, j, repair) for j in backward[i:]]
            bar.total = bar.n + sum(will_run)
            bar.refresh()
            if not will_run[0]:
                if repair is True:
                    points[k]["backward_pass"] = "skipped"
                    write_json_atomic(out_dir / RESULTS_FILE, data)
                continue
            nxt, cur = points[k + 1], points[k]
            rec = solve(k, study.design_from_record(nxt), tag="_repair")
            spent = {c: rec[c] + cur[c] for c in COST_KEYS}
            if better(study, rec, cur, margin=1e-6):
                rec["message"] += f" (re-solved from point {k + 2}'s design)"
                if cur.get("hidden_targets"):
                    rec["hidden_targets"] = cur["hidden_targets"]
                points[k] = rec
                verdict = "improved"
            else:
                verdict = "kept"
            points[k].update(spent)  # the attempt's cost is charged to the point either way
            points[k]["backward_pass"] = verdict
            write_json_atomic(out_dir / RESULTS_FILE, data)
            say(f"backward pass, {verdict}: " + line(k, points[k]))
            bar.update(1)
        if bar.n != bar.total:
            bar.total = bar.n
            bar.refresh()

        anchor = study.merit(points[0]) if points and points[0]["success"] else None
        others = [study.merit(p) for p in points[1:] if p["success"]]
        others = [m for m in others if m is not None]
        if anchor is not None and others and max(others) > anchor + 1e-7:
            say(f"warning: a constrained point ({max(others):.6g}) beats the anchor "
                f"({anchor:.6g}); the anchor is a local optimum")
    finally:
        bar.close()
    return data


__all__ = ["RESULTS_FILE", "SETTINGS_FILE", "ENGINE_PATTERNS", "BOOKKEEPING_KEYS", "COST_KEYS",
           "SweepSetupError", "ResultsExistError", "FrontStudy", "write_json_atomic", "clean",
           "check_output_dir", "own_files", "prepare_output_dir", "load_for_resume", "run_point",
           "better", "format_point", "progress_bar", "run_front", "versions", "hidden_targets",
           "foreign_results", "check_fresh_output"]
