"""Run many independent study points as Dask tasks, with nothing lost when a worker dies.

A *study* is a list of points (each a JSON-able dict of inputs) and a *task*: a picklable,
module-level function ``task(inputs) -> dict`` that builds its own serial OpenMDAO ``Problem``
(or anything else), solves it and returns JSON-able outputs. Tasks share no mutable state.

:func:`run_study` takes the folder's lock, submits every point not already finished to a
``dask.distributed`` client (a ``LocalCluster`` sized to the machine by default, or an existing
scheduler), and, in the client process, as each task completes:

* writes the point's record atomically (temporary file + ``os.replace``, mode 0644 less the
  umask) to ``DIR/points/<key>.json``: the task's name, inputs, outputs, ``success``,
  ``message``/``traceback`` when the task raised, wall time, the worker (address, host, pid) it
  ran on, the versions of propnoise, numpy, scipy and OpenMDAO it ran with (``versions``), and
  ``retries`` (how many times a worker died while running it);
* updates a tqdm progress bar with the counts of done, failed and retried points.

Failure semantics:

* a task that **raises** is caught on the worker and recorded with ``success: false`` and its
  traceback; the study goes on;
* ``success`` is strict: a task's ``success`` output must be a real bool (``np.bool_`` too);
  anything else (``"false"``, 0, None) fails the point with a message saying so;
* **non-finite outputs** (NaN, +inf, -inf, also in complex numbers) are stored distinguishably
  (``{"$float": "nan" | "inf" | "-inf"}``), and the point is recorded as failed, its message
  naming the outputs; :func:`load_records` turns them back into floats. Booleans stay
  booleans, integers integers, complex numbers ``{"$complex": [re, im]}``;
* a task whose **worker dies** (killed, out of memory) is rescheduled by the Dask scheduler on
  another worker (up to ``distributed.scheduler.allowed-failures`` times, 3 by default; after
  that it is recorded as failed with the scheduler's ``KilledWorker`` message);
* a **killed study** (the client process) loses only the points in flight: ``resume=True``
  skips every point whose record is readable and belongs to this task; an unreadable
  (truncated) record is reported and recomputed;
* a folder holding another study (another task or other points, read from ``study.json`` and
  from the task name in every record, so also when ``study.json`` is gone) is refused unless
  ``overwrite=True``;
* one run per folder: the run holds ``DIR/.lock`` (created with ``O_EXCL``, holding the pid and
  host) and a second run on the same folder is refused with :class:`StudyLockedError`; a lock
  left by a dead process on this host is taken over.

The key of a point is a hash of its inputs (:func:`point_key`), so a point is recorded exactly
once whatever the order, retries or restarts. Inputs are canonicalised before hashing and before
the task sees them: numpy scalars become Python numbers and arrays lists; non-finite floats and
objects that are not JSON-able are refused with an error naming the point.
"""

import hashlib
import json
import math
import os
import shlex
import socket
import tempfile
import time
import traceback
import warnings
from pathlib import Path

import numpy as np

from propnoise._provenance import versions

STUDY_FILE = "study.json"
POINTS_DIR = "points"
LOCK_FILE = ".lock"


class StudyFolderError(ValueError):
    """The output folder holds another study, or cannot be used (a one-line message).

    A ``ValueError``, like ``propnoise.cases.engine.SweepSetupError``; the runner does not
    import the cases (nor OpenMDAO), so that a study of a plain-Python task starts quickly.
    """


class StudyLockedError(StudyFolderError):
    """Another run holds the study folder's lock."""


class UnreadableRecordWarning(UserWarning):
    """A point's record cannot be read (truncated, not JSON); the point is recomputed."""


# ---------------------------------------------------------------------------------------------
# Encoding: JSON with types kept and non-finite numbers distinguishable

_FLOAT_TAG = "$float"
_COMPLEX_TAG = "$complex"
_NONFINITE = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}


def _float_json(v):
    v = float(v)
    if math.isfinite(v):
        return v
    return {_FLOAT_TAG: "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")}


def json_safe(value):
    """``value`` as plain JSON, recursively, keeping types and non-finite numbers.

    bool and ``np.bool_`` -> bool; integers -> int; finite floats -> float; NaN/+inf/-inf ->
    ``{"$float": "nan"|"inf"|"-inf"}``; complex -> ``{"$complex": [re, im]}`` (each part as a
    float); numpy arrays -> nested lists of those; dicts, lists, tuples recursively; str and
    None as they are. Anything else raises ``TypeError`` naming its type. :func:`from_json`
    inverts it.
    """
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_safe(value.tolist())
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (str, type(None))):
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return _float_json(value)
    if isinstance(value, (complex, np.complexfloating)):
        return {_COMPLEX_TAG: [_float_json(value.real), _float_json(value.imag)]}
    raise TypeError(f"a {type(value).__module__}.{type(value).__qualname__} is not JSON-able")


def _from_float(v):
    if isinstance(v, dict) and set(v) == {_FLOAT_TAG} and v[_FLOAT_TAG] in _NONFINITE:
        return _NONFINITE[v[_FLOAT_TAG]]
    return v


def from_json(value):
    """Inverse of :func:`json_safe` (tagged non-finite floats and complex numbers restored)."""
    if isinstance(value, dict):
        if set(value) == {_FLOAT_TAG}:
            return _from_float(value)
        if set(value) == {_COMPLEX_TAG}:
            re, im = value[_COMPLEX_TAG]
            return complex(_from_float(re), _from_float(im))
        return {k: from_json(v) for k, v in value.items()}
    if isinstance(value, list):
        return [from_json(v) for v in value]
    return value


def nonfinite_paths(value, path="outputs"):
    """Where ``value`` (JSON-able, as :func:`json_safe` makes it) holds NaN or an infinity."""
    found = []
    if isinstance(value, dict):
        if set(value) == {_FLOAT_TAG}:
            return [f"{path} ({value[_FLOAT_TAG]})"]
        if set(value) == {_COMPLEX_TAG}:
            return found + nonfinite_paths(value[_COMPLEX_TAG][0], path + ".real") + \
                nonfinite_paths(value[_COMPLEX_TAG][1], path + ".imag")
        for k, v in value.items():
            found += nonfinite_paths(v, f"{path}[{k!r}]")
    elif isinstance(value, list):
        for i, v in enumerate(value):
            found += nonfinite_paths(v, f"{path}[{i}]")
    return found


def _umask():
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_json_atomic(path, data):
    """Write ``data`` (already JSON-able, see :func:`json_safe`) to ``path`` atomically.

    Through a temporary file in the same folder, ``fsync`` and ``os.replace``; the file gets
    mode 0644 less the umask (like a plain ``open``), not ``mkstemp``'s 0600, so the other users
    of a shared results folder can read it. NaN/inf are refused (``ValueError``) and the
    previous file is kept intact.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o644 & ~_umask())
        with os.fdopen(fd, "w") as f:
            json.dump(data, f, indent=1, allow_nan=False)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_text_atomic(path, text):
    """Write ``text`` to ``path`` like :func:`write_json_atomic` (atomic, 0644 less umask)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o644 & ~_umask())
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def check_study_folder(path):
    """:class:`StudyFolderError` if ``path`` cannot be (or become) a writable folder.

    Creates nothing: an existing path must be a writable folder; a missing one must have a
    writable folder as its nearest existing parent.
    """
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise StudyFolderError(f"output folder {path} is a file, not a folder")
        if not os.access(path, os.W_OK | os.X_OK):
            raise StudyFolderError(f"output folder {path} is not writable")
        return
    parent = path.absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise StudyFolderError(f"output folder {path} cannot be created: {parent} is a file")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise StudyFolderError(f"output folder {path} cannot be created: {parent} is not "
                               "writable")


# ---------------------------------------------------------------------------------------------
# Points, keys, task identity

def _canonical(value, where):
    """``value`` as plain JSON types for a point's inputs; ValueError naming ``where``."""
    if isinstance(value, dict):
        return {str(k): _canonical(v, f"{where}[{k!r}]") for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_canonical(v, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, np.ndarray):
        return _canonical(value.tolist(), where)
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (str, type(None))):
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        if not math.isfinite(float(value)):
            raise ValueError(f"{where} is {float(value)}; a point's inputs must be finite "
                             "(its key is a hash of them)")
        return float(value)
    raise ValueError(f"{where} is a {type(value).__module__}.{type(value).__qualname__}; a "
                     "point's inputs must be JSON-able (numbers, str, bool, None, lists, dicts)")


def canonical_point(inputs, index=None):
    """A point's inputs as plain JSON types (what the task receives and the record stores).

    numpy scalars become Python numbers, arrays lists; ``ValueError`` naming the point (its
    ``index`` in the study) and the input for non-finite floats and non-JSON-able objects.
    """
    where = "point" if index is None else f"point {index}"
    if not isinstance(inputs, dict):
        raise ValueError(f"{where} is a {type(inputs).__name__}; a point must be a dict")
    return _canonical(inputs, f"{where} inputs")


def point_key(inputs):
    """A short stable key of a point's inputs (hash of their canonical JSON)."""
    text = json.dumps(canonical_point(inputs), sort_keys=True, separators=(",", ":"),
                      allow_nan=False)
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def task_name(task):
    """``module:qualname`` of a task function (recorded in ``study.json`` and every record)."""
    return f"{getattr(task, '__module__', '?')}:{getattr(task, '__qualname__', repr(task))}"


# ---------------------------------------------------------------------------------------------
# On the worker

def execute_point(task, inputs):
    """Run ``task(inputs)`` on a worker; never raises (a failure becomes the record).

    Returns the record without the bookkeeping that only the client knows (key, task,
    retries). The outputs are encoded by :func:`json_safe` here, so the client receives what
    will be written; ``success`` must be a real bool; non-finite outputs fail the point.
    """
    start = time.perf_counter()
    record = {"inputs": inputs, "worker": _worker_identity(), "versions": versions()}
    try:
        outputs = task(inputs)
        encoded = json_safe(outputs)
        success, message = True, ""
        if isinstance(outputs, dict):
            flag = outputs.get("success", True)
            if isinstance(flag, (bool, np.bool_)):
                success = bool(flag)
            else:
                success = False
                message = (f"the task's success output is {flag!r} (a "
                           f"{type(flag).__name__}), not a bool; the point counts as failed")
            if outputs.get("message") is not None and not message:
                message = str(outputs["message"])
        bad = nonfinite_paths(encoded)
        record["outputs"] = encoded
        record["success"] = success and not bad
        record["message"] = message
        if bad:
            record["nonfinite"] = bad
            shown = ", ".join(bad[:5]) + (f" and {len(bad) - 5} more" if len(bad) > 5 else "")
            record["message"] = (f"non-finite outputs: {shown}" +
                                 (f"; {message}" if message else ""))
    except Exception as exc:  # the record says what went wrong; the study goes on
        record["outputs"] = None
        record["success"] = False
        record["message"] = f"{type(exc).__name__}: {exc}"
        record["traceback"] = traceback.format_exc()
    record["wall_s"] = time.perf_counter() - start
    return record


def _worker_identity():
    import sys

    address = None
    if "distributed" in sys.modules:  # a Dask worker has imported it; elsewhere, not needed
        try:
            address = sys.modules["distributed"].get_worker().address
        except (AttributeError, ValueError):
            address = None
    return {"address": address, "host": socket.gethostname(), "pid": os.getpid()}


# ---------------------------------------------------------------------------------------------
# The folder: lock, identity, records

def _pid_alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    return True


class StudyLock:
    """``DIR/.lock``, created with ``O_CREAT | O_EXCL``: one run per study folder.

    The file holds ``{"pid", "host", "started"}``. A lock whose pid is dead on this host is
    stale and is taken over; any other existing lock raises :class:`StudyLockedError`.
    """

    def __init__(self, folder):
        self.path = Path(folder) / LOCK_FILE
        self.held = False

    def acquire(self):
        info = {"pid": os.getpid(), "host": socket.gethostname(), "started": time.time()}
        for _ in range(3):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY,
                             0o644 & ~_umask())
            except FileExistsError:
                holder = self._holder()
                if holder is not None and self._stale(holder):
                    try:
                        self.path.unlink()
                    except FileNotFoundError:
                        pass
                    continue
                who = ("an unknown run" if holder is None else
                       f"pid {holder.get('pid')} on {holder.get('host')}")
                raise StudyLockedError(
                    f"{self.path.parent} is in use by another run ({who}; lock {self.path}); "
                    "wait for it to finish, or delete the lock file if that run is gone"
                ) from None
            with os.fdopen(fd, "w") as f:
                json.dump(info, f)
            self.held = True
            return self
        raise StudyLockedError(f"could not take the lock {self.path}")

    def _holder(self):
        try:
            return json.loads(self.path.read_text())
        except (OSError, ValueError):
            # being written right now (or garbage): stale only if it stays unreadable
            time.sleep(0.2)
            try:
                return json.loads(self.path.read_text())
            except FileNotFoundError:
                return {"pid": None, "host": None, "gone": True}
            except (OSError, ValueError):
                return None

    @staticmethod
    def _stale(holder):
        if holder.get("gone"):
            return True
        pid = holder.get("pid")
        return (holder.get("host") == socket.gethostname() and isinstance(pid, int)
                and not _pid_alive(pid))

    def release(self):
        if self.held:
            try:
                self.path.unlink()
            except FileNotFoundError:
                pass
            self.held = False

    def __enter__(self):
        return self.acquire()

    def __exit__(self, *exc):
        self.release()


def read_record(path):
    """The record in ``path``, decoded (:func:`from_json`); ``ValueError`` naming the file if
    it is not a readable record."""
    path = Path(path)
    try:
        record = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"record {path} is unreadable: {exc}") from None
    if not isinstance(record, dict) or "inputs" not in record or "success" not in record:
        raise ValueError(f"record {path} is not a point record (no inputs/success)")
    return from_json(record)


def _scan_records(points_dir, name, keys):
    """Finished keys of task ``name``; raise if a record belongs to another task."""
    done = set()
    wanted = set(keys)
    for path in sorted(points_dir.glob("*.json")):
        try:
            record = read_record(path)
        except ValueError as exc:
            warnings.warn(f"{exc}; its point will be recomputed", UnreadableRecordWarning,
                          stacklevel=3)
            continue
        if record.get("task") != name:
            raise StudyFolderError(
                f"{points_dir.parent} holds records of another task ({record.get('task')!r} "
                f"in {path.name}, not {name!r}); use another --output or --overwrite")
        key = record.get("key")
        if key != path.stem or key not in wanted:
            continue  # a stray file: not one of this study's points
        try:
            fresh = point_key(record["inputs"]) == key
        except ValueError:
            fresh = False
        if fresh:
            done.add(key)
    return done


def _prepare_folder(out_dir, settings, resume, overwrite):
    """Check or write ``study.json``; return the keys already finished. Call with the lock."""
    out_dir = Path(out_dir)
    study_file = out_dir / STUDY_FILE
    points_dir = out_dir / POINTS_DIR
    if overwrite:
        for p in points_dir.glob("*.json"):
            p.unlink()
        if study_file.exists():
            study_file.unlink()
    records = list(points_dir.glob("*.json"))
    if study_file.exists() and not records and not resume:
        # a study that stopped before its first point (e.g. its cluster did not start) blocks
        # nothing: the same study starts again without --resume
        try:
            same = json.loads(study_file.read_text()) == json_safe(settings)
        except (OSError, ValueError):
            same = False
        if same:
            resume = True
    if study_file.exists() or records:
        if not resume:
            raise StudyFolderError(
                f"{out_dir} already holds a study ({len(records)} points finished); pass "
                "--resume to continue it or --overwrite to start again")
        if study_file.exists():
            try:
                old = json.loads(study_file.read_text())
            except (OSError, ValueError) as exc:
                raise StudyFolderError(f"{study_file} is unreadable ({exc}); use --overwrite "
                                       "to start again") from None
            if old.get("task") != settings["task"] or old.get("keys") != settings["keys"]:
                raise StudyFolderError(
                    f"{out_dir} holds another study (task {old.get('task')}, "
                    f"{len(old.get('keys', []))} points); use another --output or --overwrite")
    done = _scan_records(points_dir, settings["task"], settings["keys"])
    try:
        points_dir.mkdir(parents=True, exist_ok=True)
        write_json_atomic(study_file, json_safe(settings))
    except OSError as exc:
        raise StudyFolderError(f"--output {out_dir} cannot be written: {exc}") from exc
    return done


def make_client(scheduler=None, workers=None, memory_limit="auto"):
    """A ``dask.distributed`` client: to ``scheduler`` (an address) or a new ``LocalCluster``.

    The local cluster has ``workers`` single-threaded worker processes (default: one per core)
    so that each OpenMDAO problem runs serially in its own process. Returns ``(client,
    cluster)``; ``cluster`` is None for an existing scheduler. Close both when done.
    """
    from distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    n = (os.cpu_count() or 1) if workers is None else int(workers)
    if n < 1 or (workers is not None and n != workers):
        raise ValueError(f"workers must be a whole number >= 1 (None: one per core); got "
                         f"{workers!r}")
    # Ctrl-C at a terminal reaches the whole process group. The worker processes are started
    # with SIGINT ignored (through a tiny shell wrapper of the interpreter, as an ignored
    # disposition survives exec), so only this process handles a Ctrl-C: one message and a
    # quick shutdown, not a traceback per worker. A Ctrl-C while the cluster starts is noted
    # and raised once it is up, so that it can be closed cleanly.
    cluster = None
    try:
        with _SigintDeferred() as deferred:
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                   dashboard_address=":0", memory_limit=memory_limit)
        if deferred.noted:
            raise KeyboardInterrupt
        return Client(cluster), cluster
    except BaseException:
        if cluster is not None:
            quiet_dask()
            cluster.close(timeout=5)
        raise


class _SigintDeferred:
    """Context (main thread, POSIX): processes spawned inside it ignore SIGINT; a SIGINT to
    this process is only noted (``noted``)."""

    def __enter__(self):
        import signal
        import threading

        self.noted = False
        self.active = (threading.current_thread() is threading.main_thread()
                       and os.name == "posix" and os.path.exists("/bin/sh"))
        if not self.active:
            return self
        import multiprocessing.spawn as spawn

        self.executable = spawn.get_executable()
        fd, self.wrapper = tempfile.mkstemp(prefix="propnoise-worker-", suffix=".sh")
        with os.fdopen(fd, "w") as f:
            f.write(f"#!/bin/sh\ntrap '' INT\nexec {shlex.quote(os.fsdecode(self.executable))}"
                    ' "$@"\n')
        os.chmod(self.wrapper, 0o700)
        spawn.set_executable(self.wrapper)

        def note(signum, frame):
            self.noted = True

        self.handler = signal.signal(signal.SIGINT, note)
        return self

    def __exit__(self, *exc):
        import multiprocessing.spawn as spawn
        import signal

        if self.active:
            signal.signal(signal.SIGINT, self.handler)
            spawn.set_executable(self.executable)
            os.unlink(self.wrapper)
        return False


def quiet_dask():
    """Silence the shutdown chatter of the scheduler, nannies and workers (after Ctrl-C)."""
    import logging

    for name in ("distributed", "tornado", "asyncio"):
        logging.getLogger(name).setLevel(logging.CRITICAL)


def _suspicious_count(client, key):
    """How many times a worker died while running the task ``key`` (the scheduler's count)."""

    def count(dask_scheduler, key=key):
        ts = dask_scheduler.tasks.get(key)
        return int(getattr(ts, "suspicious", 0)) if ts is not None else 0

    try:
        return int(client.run_on_scheduler(count))
    except Exception:  # a scheduler that forbids run_on_scheduler: the count is unknown
        return None


def run_study(task, points, output_dir, *, client=None, scheduler=None, workers=None,
              resume=False, overwrite=False, progress=True, on_record=None):
    """Run ``task`` on every point as Dask tasks; write one record per point. See the module.

    Parameters
    ----------
    task : callable
        Module-level function ``task(inputs: dict) -> dict`` (JSON-able outputs; a
        ``success`` key, when present, must be a bool and is copied into the record).
    points : list of dict
        JSON-able inputs of each point (duplicates are rejected; numpy scalars and arrays are
        turned into Python numbers and lists, non-finite floats refused).
    output_dir : path
        Study folder: ``study.json``, ``points/<key>.json`` and, while running, ``.lock``.
    client : distributed.Client or None
        Use this client; otherwise one is made by :func:`make_client` from ``scheduler`` and
        ``workers`` (only if some point is left to run) and closed at the end.
    resume, overwrite : bool
        Continue a study in ``output_dir`` (skip finished points) / clear it first.
    progress : bool
        Show a tqdm bar with done / failed / non-finite / retried counts.
    on_record : callable or None
        Called with each new record in the client process (e.g. to print a line).

    Returns
    -------
    list of dict
        The records of every point, in the order of ``points`` (finished earlier or now),
        decoded by :func:`from_json`.

    Raises
    ------
    StudyFolderError
        The folder cannot be used or holds another study; :class:`StudyLockedError` when
        another run holds it.
    """
    points = [canonical_point(p, i) for i, p in enumerate(points)]
    keys = [point_key(p) for p in points]
    if len(set(keys)) != len(keys):
        raise ValueError("points must be distinct; two points have the same inputs")
    name = task_name(task)
    settings = {"task": name, "keys": keys, "points": points}
    out_dir = Path(output_dir)
    check_study_folder(out_dir)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise StudyFolderError(f"--output {out_dir} cannot be created: {exc}") from None
    with StudyLock(out_dir):
        done_keys = _prepare_folder(out_dir, settings, resume, overwrite)
        todo = [(k, p) for k, p in zip(keys, points, strict=True) if k not in done_keys]
        if todo:
            _run_points(task, name, todo, len(keys), out_dir / POINTS_DIR, client, scheduler,
                        workers, progress, on_record)
        return load_records(out_dir, keys)


def _run_points(task, name, todo, total, points_dir, client, scheduler, workers, progress,
                on_record):
    from distributed import as_completed

    own_client = client is None
    cluster = None
    if own_client:
        client, cluster = make_client(scheduler, workers)
    bar = None
    counts = {"failed": 0, "nonfinite": 0, "retried": 0}
    inputs_of = dict(todo)
    futures = {}
    try:
        if progress:
            from tqdm.auto import tqdm

            bar = tqdm(total=total, initial=total - len(todo), unit="point", desc="study",
                       dynamic_ncols=True)
        for key, inputs in todo:
            # key= names the task on the scheduler (for the retry count); pure=False so a
            # re-submitted study reruns rather than reusing a cached result.
            fut = client.submit(execute_point, task, inputs, key=f"point-{key}", pure=False)
            futures[fut] = key
        for fut in as_completed(futures):
            key = futures[fut]
            try:
                record = fut.result()
            except Exception as exc:  # KilledWorker after too many worker deaths, ...
                record = {"inputs": inputs_of[key], "outputs": None, "success": False,
                          "message": f"{type(exc).__name__}: {exc}",
                          "traceback": traceback.format_exc(), "worker": None, "wall_s": None}
            record["key"] = key
            record["task"] = name
            record["retries"] = _suspicious_count(client, fut.key)
            write_json_atomic(points_dir / f"{key}.json", json_safe(record))
            counts["failed"] += 0 if record["success"] else 1
            counts["nonfinite"] += 1 if record.get("nonfinite") else 0
            counts["retried"] += 1 if record["retries"] else 0
            fut.release()
            if bar is not None:
                bar.set_postfix(counts)
                bar.update(1)
            if on_record is not None:
                on_record(from_json(record))
    except KeyboardInterrupt:
        quiet_dask()
        raise
    finally:
        if bar is not None:
            bar.close()
        if futures:
            try:
                client.cancel(list(futures), force=True)
            except Exception:  # closing anyway
                pass
        if own_client:
            client.close(timeout=5)
            if cluster is not None:
                cluster.close(timeout=5)


def load_records(output_dir, keys=None):
    """Records of a study folder, in the order of ``keys`` (default: the study's own order).

    Decoded by :func:`from_json` (NaN/inf and complex numbers restored). A missing record is
    skipped; an unreadable one raises :class:`StudyFolderError` naming its file.
    """
    output_dir = Path(output_dir)
    if keys is None:
        keys = json.loads((output_dir / STUDY_FILE).read_text())["keys"]
    records = []
    for key in keys:
        path = output_dir / POINTS_DIR / f"{key}.json"
        if path.exists():
            try:
                records.append(read_record(path))
            except ValueError as exc:
                raise StudyFolderError(f"{exc}; rerun with --resume to recompute it") from None
    return records


__all__ = ["run_study", "load_records", "read_record", "make_client", "execute_point",
           "check_study_folder", "write_text_atomic", "quiet_dask",
           "point_key", "canonical_point", "task_name", "json_safe", "from_json",
           "nonfinite_paths", "write_json_atomic", "StudyLock", "StudyFolderError",
           "StudyLockedError", "UnreadableRecordWarning"]
