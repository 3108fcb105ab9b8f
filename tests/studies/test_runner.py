"""The Dask study runner: serial equivalence, atomic records, resume, failures, a killed worker."""

import json
import os
import signal
import threading
import time
from pathlib import Path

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


def test_records_are_json_safe():
    rec = runner.json_safe({"a": np.float64("nan"), "b": np.arange(3), "c": [np.inf, 1],
                            "d": np.int64(4), "e": True, "f": None})
    assert rec == {"a": None, "b": [0.0, 1.0, 2.0], "c": [None, 1.0], "d": 4, "e": True,
                   "f": None}
