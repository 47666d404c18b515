"""The result store and the task runner: nothing lost, nothing duplicated, deterministic."""

import json

from latticeimpact.sweep import Store, Task, run_tasks, sample_seed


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
    tasks = [Task(preset="tiny", seed=s, angle_deg=a, dt=4e-3) for s, a in ((0, 0.0), (1, 40.0))]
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
    rows = run_tasks([Task(preset="tiny", seed=0, dt=0.5),
                      Task(preset="tiny", seed=0, dt=0.5, allow_unstable=True)],
                     Store(tmp_path), workers=1)
    assert [r["status"] for r in rows] == ["refused", "diverged"]
    assert "stability limit" in rows[0]["error"] and "diverged at step" in rows[1]["error"]
