"""The Dask study runner: serial equivalence, atomic records, resume, failures, a killed worker."""

import json
import os
import signal
import threading
import time

import numpy as np
import pytest

from propnoise.studies import runner
from propnoise.studies.toy import sleep_square

pytest.importorskip("distributed")


def test_results_equal_serial_execution(client, tmp_path):
    points = [{"x": x} for x in range(6)]
    records = runner.run_study(sleep_square, points, tmp_path, client=client, progress=False)
    assert [r["inputs"] for r in records] == points
    assert [r["outputs"]["y"] for r in records] == [sleep_square(p)["y"] for p in points]
    # one record file per point, keyed by the inputs, and a study file naming the task
    files = sorted(p.stem for p in (tmp_path / "points").glob("*.json"))
    assert files == sorted(runner.point_key(p) for p in points)
    study = json.loads((tmp_path / "study.json").read_text())
    assert study["task"] == "propnoise.studies.toy:sleep_square"
    # the tasks ran on the cluster's worker processes, not in this one
    assert {r["worker"]["pid"] for r in records} <= {
        pid for pid in client.run(os.getpid).values()}
    # each record names the versions its worker ran with (the report prints them)
    import numpy
    import openmdao
    import scipy

    import propnoise

    for r in records:  # (and Dymos's, where the worker has imported it)
        assert {k: r["versions"][k] for k in ("propnoise", "numpy", "scipy", "openmdao")} == {
            "propnoise": propnoise.__version__, "numpy": numpy.__version__,
            "scipy": scipy.__version__, "openmdao": openmdao.__version__}


def test_a_failing_point_is_recorded_and_the_study_goes_on(client, tmp_path):
    points = [{"x": 1}, {"x": 2, "fail": True}, {"x": 3}]
    records = runner.run_study(sleep_square, points, tmp_path, client=client, progress=False)
    assert [r["success"] for r in records] == [True, False, True]
    assert "asked to fail" in records[1]["message"]
    assert "RuntimeError" in records[1]["traceback"]
    assert records[2]["outputs"]["y"] == 9.0


def test_restart_skips_finished_points_and_refuses_another_study(client, tmp_path):
    points = [{"x": x} for x in range(4)]
    runner.run_study(sleep_square, points[:2] + points[2:], tmp_path, client=client,
                     progress=False)
    # remove one record as if the study had been killed before it finished
    victim = tmp_path / "points" / f"{runner.point_key(points[3])}.json"
    kept = tmp_path / "points" / f"{runner.point_key(points[0])}.json"
    victim.unlink()
    mtime = kept.stat().st_mtime_ns
    with pytest.raises(runner.StudyFolderError, match="--resume"):
        runner.run_study(sleep_square, points, tmp_path, client=client, progress=False)
    records = runner.run_study(sleep_square, points, tmp_path, client=client, progress=False,
                               resume=True)
    assert len(records) == 4 and victim.exists()
    assert kept.stat().st_mtime_ns == mtime          # finished points were not rerun
    with pytest.raises(runner.StudyFolderError, match="another study"):
        runner.run_study(sleep_square, points[:3], tmp_path, client=client, progress=False,
                         resume=True)
    records = runner.run_study(sleep_square, points[:3], tmp_path, client=client,
                               progress=False, overwrite=True)
    assert len(list((tmp_path / "points").glob("*.json"))) == 3


def test_output_that_is_a_file_is_refused(tmp_path):
    f = tmp_path / "f"
    f.write_text("")
    with pytest.raises(runner.StudyFolderError, match="is a file"):
        runner.run_study(sleep_square, [{"x": 1}], f, progress=False)


def test_duplicate_points_are_rejected(tmp_path):
    with pytest.raises(ValueError, match="distinct"):
        runner.run_study(sleep_square, [{"x": 1}, {"x": 1}], tmp_path, progress=False)


def test_a_killed_worker_loses_nothing(tmp_path):
    """Kill a worker process by its pid while it runs a point: the scheduler reruns that point
    elsewhere and the study ends with every point recorded exactly once."""
    client, cluster = runner.make_client(workers=2)
    try:
        marker_dir = tmp_path / "started"
        points = [{"x": x, "sleep_s": 1.0, "marker_dir": str(marker_dir)} for x in range(6)]
        killed = {}

        def kill_first_running_worker():
            deadline = time.time() + 30
            while time.time() < deadline and not killed:
                for marker in marker_dir.glob("*.*") if marker_dir.exists() else []:
                    x, pid = marker.name.split(".")
                    os.kill(int(pid), signal.SIGKILL)
                    killed.update(x=int(x), pid=int(pid))
                    return
                time.sleep(0.05)

        killer = threading.Thread(target=kill_first_running_worker)
        killer.start()
        records = runner.run_study(sleep_square, points, tmp_path / "out", client=client,
                                   progress=False)
        killer.join()
    finally:
        client.close()
        cluster.close()
    assert killed, "no worker was killed"
    assert sorted(r["inputs"]["x"] for r in records) == list(range(6))
    assert all(r["success"] for r in records)
    assert len(list((tmp_path / "out" / "points").glob("*.json"))) == 6
    victim = next(r for r in records if r["inputs"]["x"] == killed["x"])
    assert victim["worker"]["pid"] != killed["pid"]  # it finished on another process
    assert victim["retries"] >= 1


def test_records_keep_types_and_non_finite_values():
    """NaN, +inf and -inf are stored distinguishably, bools stay bools, ints ints, complex
    numbers keep their imaginary part; from_json restores them (issue 21, item 9)."""
    value = {"a": np.float64("nan"), "b": np.arange(3), "c": [np.inf, -np.inf, 1.5],
             "d": np.int64(4), "e": np.bool_(True), "f": None, "g": 1 + 2j,
             "h": np.array([True, False]), "i": np.complex128(complex(0, np.nan))}
    rec = runner.json_safe(value)
    text = json.dumps(rec, allow_nan=False)  # strict JSON
    assert rec["a"] != rec["c"][0] != rec["c"][1] != rec["a"]
    assert rec["b"] == [0, 1, 2] and all(type(v) is int for v in rec["b"])
    assert rec["e"] is True and rec["h"] == [True, False] and rec["d"] == 4
    back = runner.from_json(json.loads(text))
    assert np.isnan(back["a"]) and back["c"] == [np.inf, -np.inf, 1.5]
    assert back["g"] == 1 + 2j and np.isnan(back["i"].imag) and back["i"].real == 0.0
    assert back["e"] is True and back["f"] is None
    with pytest.raises(TypeError, match="object"):
        runner.json_safe({"x": object()})


def _returns(inputs):
    return dict(inputs["outputs"])


def test_success_is_strict_and_non_finite_outputs_fail_the_point():
    ok = runner.execute_point(_returns, {"outputs": {"y": 1.0, "success": np.bool_(True)}})
    assert ok["success"] is True and ok["message"] == ""
    for flag in ("false", "true", 0, 1, None):
        rec = runner.execute_point(_returns, {"outputs": {"y": 1.0, "success": flag}})
        assert rec["success"] is False and "not a bool" in rec["message"], flag
    for bad in (float("nan"), float("inf"), float("-inf")):
        rec = runner.execute_point(_returns, {"outputs": {"y": [1.0, bad], "success": True}})
        assert rec["success"] is False
        assert rec["nonfinite"] == [f"outputs['y'][1] ({bad})"]
        assert "non-finite outputs: outputs['y'][1]" in rec["message"]


def test_non_finite_outputs_on_the_cluster_are_recorded_as_failed(client, tmp_path):
    from propnoise.studies.toy import special_values

    seen = []
    records = runner.run_study(special_values, [{"kind": "nan"}, {"kind": "finite"}],
                               tmp_path, client=client, progress=False, on_record=seen.append)
    nan, fine = records
    assert nan["success"] is False and np.isnan(nan["outputs"]["y"])
    assert nan["outputs"]["flag"] is True and nan["outputs"]["z"] == 1 - 2j
    assert fine["success"] is True and fine["outputs"]["y"] == 2.0
    assert fine["outputs"]["n"] == 3 and type(fine["outputs"]["n"]) is int
    assert {r["inputs"]["kind"] for r in seen} == {"nan", "finite"}
    on_disk = json.loads((tmp_path / "points" / f"{runner.point_key({'kind': 'nan'})}.json")
                         .read_text())
    assert on_disk["outputs"]["y"] == {"$float": "nan"} and on_disk["success"] is False
    assert on_disk["task"] == "propnoise.studies.toy:special_values"


def test_another_task_on_a_folder_without_study_json_is_refused(client, tmp_path):
    """Item 7: the task's name is in every record and checked on resume."""
    from propnoise.studies.toy import special_values

    points = [{"x": 1}, {"x": 2}]
    runner.run_study(sleep_square, points, tmp_path, client=client, progress=False)
    (tmp_path / "study.json").unlink()
    for p in (tmp_path / "points").glob("*.json"):
        assert json.loads(p.read_text())["task"] == "propnoise.studies.toy:sleep_square"
    with pytest.raises(runner.StudyFolderError, match="--resume"):
        runner.run_study(special_values, points, tmp_path, client=client, progress=False)
    with pytest.raises(runner.StudyFolderError, match="another task.*sleep_square"):
        runner.run_study(special_values, points, tmp_path, client=client, progress=False,
                         resume=True)
    assert not (tmp_path / "study.json").exists()  # nothing rewritten
    # the same task resumes without recomputing
    records = runner.run_study(sleep_square, points, tmp_path, progress=False, resume=True)
    assert [r["outputs"]["y"] for r in records] == [1.0, 4.0]


def test_a_second_run_on_the_same_folder_is_refused(client, tmp_path):
    """Item 8: one run per folder (an O_EXCL lock with the pid)."""
    points = [{"x": x, "sleep_s": 1.0} for x in range(2)]
    errors = []
    first = threading.Thread(target=lambda: errors.append(runner.run_study(
        sleep_square, points, tmp_path, client=client, progress=False, resume=True)))
    first.start()
    deadline = time.time() + 20
    while not (tmp_path / ".lock").exists() and time.time() < deadline:
        time.sleep(0.01)
    try:
        with pytest.raises(runner.StudyLockedError, match=f"in use by another run \\(pid "
                           f"{os.getpid()}") as info:
            runner.run_study(sleep_square, points, tmp_path, client=client, progress=False,
                             resume=True)
        assert "\n" not in str(info.value)
    finally:
        first.join()
    assert len(errors[0]) == 2 and not (tmp_path / ".lock").exists()


def test_a_stale_lock_of_a_dead_process_is_taken_over(client, tmp_path):
    import socket
    import subprocess
    import sys

    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    (tmp_path / ".lock").write_text(json.dumps({"pid": dead.pid, "host": socket.gethostname()}))
    runner.run_study(sleep_square, [{"x": 1}], tmp_path, progress=False, client=client)
    assert not (tmp_path / ".lock").exists()


def test_an_unreadable_record_is_recomputed_and_named(client, tmp_path):
    """Item 10: a truncated record is not a finished point."""
    points = [{"x": 1}, {"x": 2}]
    runner.run_study(sleep_square, points, tmp_path, client=client, progress=False)
    victim = tmp_path / "points" / f"{runner.point_key(points[1])}.json"
    victim.write_text(victim.read_text()[:25])
    with pytest.raises(runner.StudyFolderError, match=f"{victim.name} is unreadable"):
        runner.load_records(tmp_path)
    with pytest.warns(runner.UnreadableRecordWarning, match=victim.name):
        records = runner.run_study(sleep_square, points, tmp_path, client=client,
                                   progress=False, resume=True)
    assert [r["outputs"]["y"] for r in records] == [1.0, 4.0]
    assert json.loads(victim.read_text())["outputs"]["y"] == 4.0


def test_numpy_inputs_are_canonical_and_bad_inputs_name_the_point(client, tmp_path):
    """Item 10: numpy ints and arrays are plain numbers/lists; NaN names the point."""
    assert runner.point_key({"a": np.int64(3), "b": np.array([1.0, 2.0])}) == \
        runner.point_key({"a": 3, "b": [1.0, 2.0]})
    with pytest.raises(ValueError, match=r"point 1 inputs\['x'\] is nan"):
        runner.run_study(sleep_square, [{"x": 1}, {"x": np.nan}], tmp_path, progress=False)
    with pytest.raises(ValueError, match=r"point 0 inputs\['x'\] is a builtins.object"):
        runner.run_study(sleep_square, [{"x": object()}], tmp_path, progress=False)
    records = runner.run_study(sleep_square, [{"x": np.int64(3)}], tmp_path, progress=False,
                               client=client)
    assert records[0]["inputs"] == {"x": 3} and records[0]["outputs"]["y"] == 9.0


def test_results_files_are_readable_by_others(client, tmp_path):
    """Item 22: records and study.json get 0644 (less the umask), not mkstemp's 0600."""
    old = os.umask(0o022)
    try:
        runner.run_study(sleep_square, [{"x": 1}], tmp_path, progress=False,
                         client=client)
        os.umask(0o027)
        runner.write_json_atomic(tmp_path / "other.json", {"a": 1})
    finally:
        os.umask(old)
    files = [tmp_path / "study.json", *(tmp_path / "points").glob("*.json")]
    assert len(files) == 2
    assert all(f.stat().st_mode & 0o777 == 0o644 for f in files)
    assert (tmp_path / "other.json").stat().st_mode & 0o777 == 0o640
