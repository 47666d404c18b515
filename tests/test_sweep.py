"""The result store and the task runner: nothing lost, nothing duplicated, deterministic."""

import json
from pathlib import Path

from latticeimpact.runs.sweep import Store, Task, run_tasks, sample_seed
from latticeimpact.model.scene import LITERAL_SPEED


def test_sample_seeds_are_deterministic_and_distinct():
    seeds = {sample_seed(7, a, s) for a in (0.0, 45.0, 78.69) for s in range(20)}
    assert len(seeds) == 60
    assert sample_seed(7, 45.0, 3) == sample_seed(7, 45.0, 3)
    assert sample_seed(7, 45.0, 3) != sample_seed(8, 45.0, 3)


def test_task_keys_depend_on_every_parameter():
    a = Task(preset="tiny", seed=1, angle_deg=30.0)
    assert a.key == Task(preset="tiny", seed=1, angle_deg=30.0).key
    assert len({a.key, Task(preset="tiny", seed=2, angle_deg=30.0).key,
                Task(preset="tiny", seed=1, angle_deg=31.0).key,
                Task(preset="tiny", seed=1, angle_deg=30.0, dt=2e-3).key,
                Task(preset="tiny", seed=1, angle_deg=30.0, changes=(("speed", 0.05),)).key}) == 5


def test_store_keeps_complete_lines_and_skips_a_torn_one(tmp_path):
    store = Store(tmp_path)
    store.append({"key": "a", "x": 1})
    store.append({"key": "b", "x": 2})
    with open(store.path, "a") as fh:
        fh.write('{"key": "c", "x"')             # a crash mid-write
    assert set(store.load()) == {"a", "b"}


def test_runner_is_deterministic_across_worker_counts_and_resumes(tmp_path):
    tasks = [Task(preset="tiny", seed=s, angle_deg=a, dt=4e-3, speed=LITERAL_SPEED)
             for s, a in ((0, 0.0), (1, 40.0))]
    serial = run_tasks(tasks, Store(tmp_path / "one"), workers=1)
    parallel = run_tasks(tasks, Store(tmp_path / "two"), workers=2)
    drop = {"wall_time_s"}
    for r1, r2 in zip(serial, parallel):
        assert {k: v for k, v in r1.items() if k not in drop} == \
               {k: v for k, v in r2.items() if k not in drop}
    # a rerun finds everything in the store and computes nothing
    lines = (tmp_path / "one" / "results.jsonl").read_text().splitlines()
    again = run_tasks(tasks, Store(tmp_path / "one"), workers=1)
    assert (tmp_path / "one" / "results.jsonl").read_text().splitlines() == lines
    assert [r["key"] for r in again] == [t.key for t in tasks]
    assert all(json.loads(line)["status"] == "ok" for line in lines)


def test_refused_and_diverged_runs_are_rows_too(tmp_path):
    rows = run_tasks([Task(preset="tiny", seed=0, dt=0.5, speed=LITERAL_SPEED),
                      Task(preset="tiny", seed=0, dt=0.5, allow_unstable=True,
                           speed=LITERAL_SPEED)],
                     Store(tmp_path), workers=1)
    assert [r["status"] for r in rows] == ["refused", "diverged"]
    assert "stability limit" in rows[0]["error"] and "diverged at step" in rows[1]["error"]


def _sweep_cmd(out, workers=1):
    import sys
    return [sys.executable, "-m", "latticeimpact", "sweep", "--preset", "tiny", "--angles",
            "0,25,50", "--samples", "2", "--out", str(out), "--dt", "4e-3", "--speed", "0.1",
            "--workers",
            str(workers)]


def _rows(directory):
    from latticeimpact.runs.sweep import Store
    rows = Store(directory).load()
    return {k: {f: v for f, v in r.items() if f != "wall_time_s"} for k, r in rows.items()}


def test_sweep_killed_midway_resumes_to_the_uninterrupted_result(tmp_path):
    import os
    import signal
    import subprocess
    import time

    whole = tmp_path / "whole"
    subprocess.run(_sweep_cmd(whole), check=True, capture_output=True, timeout=600)
    cut = tmp_path / "cut"
    proc = subprocess.Popen(_sweep_cmd(cut), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    jsonl = cut / "results.jsonl"
    deadline = time.time() + 300
    while time.time() < deadline:
        if jsonl.exists() and jsonl.read_text().count("\n") >= 2:
            break
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)          # no chance to clean up
    proc.wait()
    done_before = jsonl.read_text().count("\n")
    assert 2 <= done_before < 6
    subprocess.run(_sweep_cmd(cut), check=True, capture_output=True, timeout=600)
    lines = jsonl.read_text().splitlines()
    keys = [json.loads(line)["key"] for line in lines]
    assert len(keys) == len(set(keys)) == 6                 # nothing duplicated or lost
    assert _rows(cut) == _rows(whole)                        # same numbers, bit for bit
    csv_lines = (cut / "results.csv").read_text().splitlines()
    assert len(csv_lines) == 7 and (cut / "summary.csv").exists()


def test_dask_cluster_gives_the_local_pool_results(tmp_path):
    distributed = __import__("pytest").importorskip("distributed")
    tasks = [Task(preset="tiny", seed=s, angle_deg=a, dt=4e-3, speed=LITERAL_SPEED)
             for s, a in ((3, 10.0), (4, 70.0))]
    local = run_tasks(tasks, Store(tmp_path / "local"), workers=2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = run_tasks(tasks, Store(tmp_path / "dask"), scheduler=client)
    strip = lambda rows: [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]  # noqa: E731
    assert strip(local) == strip(remote)


def test_parse_angles_and_bad_sweep_input():
    import pytest
    from latticeimpact.runs.sweep import parse_angles
    assert parse_angles("0:60:4") == [0.0, 20.0, 40.0, 60.0]
    assert parse_angles("0,45.5") == [0.0, 45.5]
    for bad in ("", "a,b", "0:90:3", "0:10:0", "nan"):
        with pytest.raises(ValueError, match="angles"):
            parse_angles(bad)


def test_an_interrupted_pool_ends_its_running_workers_at_once():
    """The workers ignore Ctrl-C: on an interrupt the pool is stopped and the impacts still
    running are ended (their rows would be lost anyway), instead of the exit waiting for them,
    where a second Ctrl-C hung it."""
    import time
    from concurrent.futures import ProcessPoolExecutor

    from latticeimpact.runs.sweep import initialise_worker, stop_pool

    pool = ProcessPoolExecutor(max_workers=2, initializer=initialise_worker)
    futures = [pool.submit(time.sleep, 120) for _ in range(3)]
    deadline = time.time() + 60
    while not all(f.running() for f in futures[:2]) and time.time() < deadline:
        time.sleep(0.05)
    processes = list(pool._processes.values())
    assert len(processes) == 2 and all(p.is_alive() for p in processes)
    t = time.perf_counter()
    stop_pool(pool)
    assert time.perf_counter() - t < 10
    assert all(_ended(p.pid) for p in processes)
    assert all(f.done() for f in futures)        # cancelled, or broken with its worker


def _ended(pid):
    """Whether the process ``pid`` has exited (gone, or a zombie not yet reaped).  Asked of
    the OS, not of ``Process.is_alive``: a child that another thread or handler reaped with
    its own ``waitpid`` (the executor's manager thread, a SIGCHLD handler left by an earlier
    test's event loop) stays "alive" to its ``Process`` object forever (seen once in CI)."""
    import os
    stat = Path(f"/proc/{pid}/stat")
    if Path("/proc/self/stat").exists():
        try:
            return stat.read_text().rsplit(")", 1)[1].split()[0] in ("Z", "X")
        except FileNotFoundError:
            return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    return False


def test_no_workers_is_refused_not_read_as_all_cores():
    import pytest

    for workers in (0, -2):
        with pytest.raises(ValueError, match=f"workers must be >= 1, got {workers}"):
            run_tasks([], workers=workers)


def test_a_worker_killed_mid_run_loses_no_impact_and_duplicates_none(tmp_path):
    """One of two Dask workers is killed once the first row is stored: the scheduler runs its
    impacts again elsewhere, and the store holds every impact once, with the local numbers."""
    import os
    import signal
    import threading
    import time
    distributed = __import__("pytest").importorskip("distributed")
    tasks = [Task(preset="tiny", seed=s, angle_deg=30.0, dt=2e-3, speed=LITERAL_SPEED)
             for s in range(10)]
    local = run_tasks(tasks, Store(tmp_path / "local"), workers=2)
    store = Store(tmp_path / "dask")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        out = {}
        run = threading.Thread(target=lambda: out.update(rows=run_tasks(tasks, store,
                                                                        scheduler=client)))
        run.start()
        path = tmp_path / "dask" / "results.jsonl"
        while run.is_alive() and not (path.exists() and path.read_text().strip()):
            time.sleep(0.02)
        victim = sorted(client.run(os.getpid).values())[0]
        os.kill(victim, signal.SIGKILL)
        run.join(timeout=300)
        assert not run.is_alive()
    keys = [json.loads(line)["key"] for line in path.read_text().splitlines()]
    assert sorted(keys) == sorted(t.key for t in tasks)          # each once: none lost
    strip = lambda rows: [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]  # noqa: E731
    assert strip(out["rows"]) == strip(local)


def test_a_row_stored_after_a_torn_last_line_starts_a_line_of_its_own(tmp_path):
    """A crash mid-write leaves the JSON lines without their last newline: the next row
    appended is still read back, and the torn one is the only one lost."""
    from latticeimpact.runs.sweep import Store
    store = Store(tmp_path)
    store.append({"key": "a", "status": "ok"})
    with open(store.path, "a", encoding="utf-8") as fh:
        fh.write('{"key": "b", "sta')                    # torn
    store.append({"key": "c", "status": "ok"})
    assert set(Store(tmp_path).load()) == {"a", "c"}
    store.append({"key": "d", "status": "ok"})
    assert set(Store(tmp_path).load()) == {"a", "c", "d"}


def test_a_store_read_again_sees_every_writer_and_a_rewritten_file(tmp_path):
    """load() keeps what it parsed and reads only what was appended since: rows from another
    store on the same folder appear, a torn line read while it was torn is skipped once it
    is completed by the next append, a returned dict changed by its caller changes nothing,
    and a file replaced by a shorter one is read from its start."""
    reader, writer = Store(tmp_path), Store(tmp_path)
    writer.append({"key": "a", "x": 1})
    first = reader.load()
    assert first == {"a": {"key": "a", "x": 1}}
    first["z"] = {}                                        # the caller's copy
    with open(writer.path, "a", encoding="utf-8") as fh:
        fh.write('{"key": "b", "x"')                        # torn
    assert set(reader.load()) == {"a"}
    writer.append({"key": "c", "x": 3})
    assert set(reader.load()) == {"a", "c"} == set(Store(tmp_path).load())
    replaced = Path(str(writer.path) + ".new")
    replaced.write_text(json.dumps({"key": "d"}) + "\n")
    replaced.replace(writer.path)
    assert set(reader.load()) == {"d"}


def _pid(_):
    import os
    import time
    time.sleep(0.05)                  # long enough that both workers take jobs
    return os.getpid()


def _workers_seen(_):
    from latticeimpact.runs.sweep import shared_workers
    return shared_workers()


def test_a_shared_pool_is_started_once_and_dropped_after_a_failure():
    """Inside shared_pool, batches run on the same worker processes (started once), whose own
    band tests run serially (a worker cannot submit to the pool it inherited); a failing job
    stops that pool and the next batch gets a new one; outside, none is kept."""
    import os

    import pytest

    from latticeimpact.runs.sweep import map_jobs, shared_pool, shared_workers

    with shared_pool(2):
        first = set(map_jobs(_pid, range(6), 2))
        assert set(map_jobs(_pid, range(6), 2)) == first and os.getpid() not in first
        assert shared_workers() == 2 and map_jobs(_workers_seen, range(4), 2) == [1] * 4
        with pytest.raises(ZeroDivisionError):
            map_jobs((1).__truediv__, [1, 0, 2], 2)
        assert shared_workers() == 1                     # the pool is dropped
        assert not set(map_jobs(_pid, range(6), 2)) & first     # a pool of its own
    assert shared_workers() == 1
    assert map_jobs(_pid, [0], 2) == [os.getpid()]          # one job runs in this process
