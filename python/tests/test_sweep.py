"""Sweeps: the command line, Python's local run and a Dask cluster give identical results;
a killed worker loses nothing; an interrupted run resumes; a changed file is recomputed."""

import json
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import wingc
import wingc.sweep
from conftest import default_ctrl_c, run_cli, wingc_bin

# 4 x 3 x 2 = 24 points of a coarse single wing: span, root chord and the stiffness
SWEEP = """
model = "{model}"
record = ["gait.gamma", "gait.omega", "gait.branch", "check.n_masses"]

[vary]
l_w = [0.12, 0.14, 0.16, 0.18]
l_b = {{ from = 0.12, to = 0.16, n = 3 }}
k = [5e-3, 6e-3]

[compute]
kind = "search"
range = [1.0, 50.0]
grid = 12
"""


@pytest.fixture
def sweep_file(tmp_path, models):
    path = tmp_path / "span_chord.toml"
    path.write_text(SWEEP.format(model=models["single"].name))
    (tmp_path / models["single"].name).write_text(models["single"].read_text())
    return path


def point_files(out):
    return {p.name: p.read_bytes() for p in sorted((pathlib.Path(out) / "points").glob("*.json"))}


def same_results(a_dir, b_dir):
    """The point files of two runs agree: hashes, parameters, statuses, strings and whole
    numbers exactly, floating-point values to 4 ulp (the linear algebra's SIMD kernels may
    sum in another order in another process). Returns how many points are bit-identical."""
    a, b = point_files(a_dir), point_files(b_dir)
    assert sorted(a) == sorted(b) and len(a) == 24
    identical = 0
    for name in a:
        pa, pb = json.loads(a[name]), json.loads(b[name])
        for key in ("index", "point_hash", "params", "status", "error"):
            assert pa[key] == pb[key], (name, key)
        for (ka, va), (kb, vb) in zip(pa["record"], pb["record"]):
            assert ka == kb and type(va) is type(vb), (name, ka)
            if isinstance(va, float):
                assert abs(va - vb) <= 4 * np.spacing(max(abs(va), abs(vb))), (name, ka, va, vb)
            else:
                assert va == vb, (name, ka)
        identical += a[name] == b[name]
    return identical


def test_cli_and_python_local_runs_are_identical(tmp_path, sweep_file, models):
    run_cli("sweep", sweep_file, "--out", tmp_path / "cli", "--jobs", "2")
    table = wingc.sweep.run(sweep_file, out=tmp_path / "py", jobs=2)
    assert table.values.shape == (24, 9) and table.computed == 24 and table.reused == 0
    assert point_files(tmp_path / "cli") == point_files(tmp_path / "py")
    for f in ("table.csv", "table.npy"):
        assert (tmp_path / "cli" / f).read_bytes() == (tmp_path / "py" / f).read_bytes()
    assert np.array_equal(table.values, np.load(tmp_path / "cli" / "table.npy"), equal_nan=True)
    # every point is its own model: the span and the root chord change the lattice
    assert len(set(table.column("check.n_masses"))) > 3 and not table.failed
    # each row equals a direct solve of that point's model
    p = table.points[13]
    params = dict(p["params"])
    m = wingc.load(models["single"], params={"l_w": params["l_w"], "l_b": params["l_b"]}, k=params["k"])
    g = m.gait_optimal(search=(1.0, 50.0), grid=12)
    assert dict(p["record"])["gait.gamma"] == g.gamma
    # the heat maps of a three-parameter sweep are not drawn; the table is
    assert not list((tmp_path / "cli").glob("heatmap-*"))


def test_an_interrupted_run_resumes_with_identical_results_and_a_changed_file_is_redone(tmp_path, sweep_file):
    full = tmp_path / "full"
    run_cli("sweep", sweep_file, "--out", full, "--jobs", "1")
    part = tmp_path / "part"
    proc = subprocess.Popen(
        [wingc_bin(), "sweep", str(sweep_file), "--out", str(part), "--jobs", "1", "-q"], preexec_fn=default_ctrl_c
    )
    while len(list((part / "points").glob("*.json"))) < 4 and proc.poll() is None:
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    proc.wait()
    done = len(list((part / "points").glob("*.json")))
    # 130: wingc's own Ctrl-C handler ran (it removes the temporaries of the writes in
    # progress), not the default action
    assert proc.returncode == 130 and 4 <= done < 24, (proc.returncode, done)
    # nothing half-written: every point file present is complete, and no temporary stays
    for text in point_files(part).values():
        json.loads(text)
    assert not [p.name for p in part.rglob("*") if p.name.endswith(".tmp")]
    out = run_cli("sweep", sweep_file, "--out", part, "--jobs", "2").stdout
    assert f"{24 - done} computed, {done} already finished" in out
    assert point_files(part) == point_files(full)
    assert (part / "table.npy").read_bytes() == (full / "table.npy").read_bytes()
    # a changed computation changes every point's hash: nothing old is kept
    sweep_file.write_text(sweep_file.read_text().replace("grid = 12", "grid = 10"))
    out = run_cli("sweep", sweep_file, "--out", part, "--jobs", "2").stdout
    assert "24 computed, 0 already finished" in out


@pytest.fixture
def cluster():
    # imported, not skipped when missing: CI installs it, and a skip would pass silently
    import distributed

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as c, distributed.Client(c) as client:
        yield client


def test_a_dask_cluster_gives_the_local_results(tmp_path, sweep_file, cluster):
    run_cli("sweep", sweep_file, "--out", tmp_path / "local", "--jobs", "2")
    table = wingc.sweep.run(sweep_file, out=tmp_path / "dask", client=cluster)
    assert table.computed == 24
    identical = same_results(tmp_path / "dask", tmp_path / "local")
    print(f"{identical} of 24 points bit-identical to the local run")
    # a second run finds everything finished
    again = wingc.sweep.run(sweep_file, out=tmp_path / "dask", client=cluster)
    assert (again.computed, again.reused) == (0, 24)


def test_a_killed_worker_loses_no_point_and_duplicates_none(tmp_path, sweep_file, cluster):
    run_cli("sweep", sweep_file, "--out", tmp_path / "local", "--jobs", "2")
    out = tmp_path / "dask"
    pids = list(cluster.run(os.getpid).values())
    assert len(pids) == 2
    killed = {}

    def kill_one():
        while len(list((out / "points").glob("*.json"))) < 3:
            time.sleep(0.01)
        killed["at"] = len(list((out / "points").glob("*.json")))
        os.kill(pids[0], signal.SIGKILL)

    t = threading.Thread(target=kill_one, daemon=True)
    t.start()
    table = wingc.sweep.run(sweep_file, out=out, client=cluster)
    t.join(timeout=60)
    assert "at" in killed and killed["at"] < 24, killed
    assert table.computed == 24 and len(table.points) == 24
    assert sorted(p["index"] for p in table.points) == list(range(24))
    same_results(out, tmp_path / "local")


def test_a_surrogate_sweep_gives_the_surrogate_and_the_grid_optimum(tmp_path, models):
    text = (
        SWEEP.format(model=models["single"].name)
        .replace("l_w = [0.12, 0.14, 0.16, 0.18]", "l_w = [0.14]")
        .replace("l_b = { from = 0.12, to = 0.16, n = 3 }", "l_b = [0.14]")
        .replace("grid = 12", "surrogate = true")
    )
    assert "surrogate = true" in text and "l_b = [0.14]" in text
    path = tmp_path / "surrogate.toml"
    path.write_text(text)
    (tmp_path / models["single"].name).write_text(models["single"].read_text())
    table = wingc.sweep.run(path, out=tmp_path / "s", jobs=1)
    assert table.computed == 2 and not table.failed
    for p in table.points:
        params = dict(p["params"])
        m = wingc.load(models["single"], params={"l_w": params["l_w"], "l_b": params["l_b"]}, k=params["k"])
        gamma = dict(p["record"])["gait.gamma"]
        assert gamma == m.gait_optimal(search=(1.0, 50.0), surrogate=True).gamma
        assert abs(gamma / m.gait_optimal(search=(1.0, 50.0)).gamma - 1) <= 1e-9


INTERRUPTED_CHILD = """
import os, pathlib, signal, sys, threading, time
import wingc.sweep
path, out = sys.argv[1], pathlib.Path(sys.argv[2])
points = lambda: len(list((out / "points").glob("*.json")))
threads = []
def interrupt():
    while points() < 4:
        time.sleep(0.01)
    threads.append(len(os.listdir("/proc/self/task")))
    os.kill(os.getpid(), signal.SIGINT)
threading.Thread(target=interrupt, daemon=True).start()
try:
    wingc.sweep.run(path, out=out, jobs=1)
    print("finished", flush=True)
    sys.exit(3)
except KeyboardInterrupt:
    # the point in flight may still land; after it, nothing more
    time.sleep(1.0)
    at = points()
    time.sleep(2.0)
    print(at, points(), (out / "sweep.json").exists(), threads[0], flush=True)
"""


def test_sweeps_and_models_pickle(tmp_path, sweep_file, models):
    import pickle
    s = wingc.sweep.load(sweep_file)
    t = pickle.loads(pickle.dumps(s))
    assert (t.hash, t.parts, t.n_points) == (s.hash, s.parts, s.n_points)
    m = wingc.load(models["single"], params={"l_w": 0.14}, k=6e-3)
    c = pickle.loads(pickle.dumps(m))
    assert (c.model_hash, c.tunables, c.params) == (m.model_hash, m.tunables, m.params)
    assert c.gait_optimal(omega=4.0).gamma == m.gait_optimal(omega=4.0).gamma


def test_the_sweep_hash_covers_every_point(tmp_path, sweep_file):
    other = tmp_path / "other.toml"
    other.write_text(sweep_file.read_text().replace("k = [5e-3, 6e-3]", "k = [5e-3, 7e-3]"))
    assert wingc.sweep.load(other).hash != wingc.sweep.load(sweep_file).hash
    with pytest.raises(FileNotFoundError):
        wingc.sweep.load(tmp_path / "missing.toml")


def test_ctrl_c_stops_a_local_sweep_and_it_resumes(tmp_path, models):
    # 200 quick points: without the stop the pool would write dozens more in two seconds
    path = tmp_path / "many.toml"
    path.write_text(SWEEP.format(model=models["single"].name)
                    .replace("l_b = { from = 0.12, to = 0.16, n = 3 }", "l_b = { from = 0.12, to = 0.16, n = 10 }")
                    .replace("k = [5e-3, 6e-3]", "k = [4e-3, 5e-3, 6e-3, 7e-3, 8e-3]"))
    (tmp_path / models["single"].name).write_text(models["single"].read_text())
    assert wingc.sweep.load(path).n_points == 200
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-c", INTERRUPTED_CHILD, str(path), str(out)], capture_output=True,
                       text=True, timeout=600, preexec_fn=default_ctrl_c)
    assert r.returncode == 0, (r.stdout, r.stderr)
    at, later, table, threads = r.stdout.split()
    assert int(at) == int(later) < 200 and table == "False", r.stdout
    # one point at a time (jobs=1): a handful of threads, not one per started point (a
    # rayon pool waiting on a point's own pool used to start others meanwhile: 83 threads)
    assert int(threads) <= 12, r.stdout
    # and the run resumes from the points that stayed
    t = wingc.sweep.run(path, out=out, jobs=1)
    assert (t.computed, t.reused) == (200 - int(at), int(at))
