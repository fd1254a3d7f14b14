"""The study on a real Dask cluster, as a user starts one: `dask scheduler` and two `dask worker`
processes, separate from this one, with working directories outside the repository. The client's
FMU file is removed once the workers hold its bytes; the results equal a LocalCluster run's bit
for bit."""
import json
import os
import pathlib
import shutil
import subprocess
import sys
import time

import pytest

from geardyn import study as ps
from geardyn.paths import ROOT, fmu

BIN = pathlib.Path(sys.executable).parent


def _jobs(set_b, law):
    return [("indicators", s, ps.SETS[s]["grade"], c, d, seed, set_b, law, "unilateral")
            for s in ps.SETS for c, d in ps.FAULTS[:3] for seed in range(2)]


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    base = tmp_path_factory.mktemp("cluster")
    sched_file = base / "scheduler.json"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    procs = [subprocess.Popen([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(sched_file)], cwd=base, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    for i in range(2):
        wd = base / f"worker{i}"
        wd.mkdir()
        procs.append(subprocess.Popen([str(BIN / "dask"), "worker", "--scheduler-file", str(sched_file), "--nworkers", "1",
                                       "--nthreads", "1", "--no-dashboard", "--local-directory", str(wd)], cwd=wd, env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    try:
        from dask.distributed import Client

        deadline = time.time() + 60
        while not sched_file.exists() and time.time() < deadline:
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        with Client(address) as c:
            c.wait_for_workers(2, timeout=60)
        yield address
    finally:
        for p in procs[::-1]:
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_a_study_on_a_separate_scheduler_and_workers_equals_the_local_cluster(cluster, tmp_path):
    set_b = json.loads((fmu("GearDyn").parent / "GearDyn_setB.json").read_text())
    law = ps.contact_laws(fmu("GearDyn"))["unilateral"]
    jobs = _jobs(set_b, law)
    copy = tmp_path / "GearDyn.fmu"
    shutil.copy(fmu("GearDyn"), copy)
    remote = ps.dask_map(ps._task, jobs, copy, scheduler=cluster, batch=3, after_send=copy.unlink)
    assert not copy.exists(), "the client's FMU file was removed once sent"
    local = ps.dask_map(ps._task, jobs, fmu("GearDyn"), batch=5)
    assert len(remote) == len(jobs) and remote == local  # dicts of floats: equal means bit for bit
    assert all(r["revolutions"] >= 17 for r in remote)


def test_the_study_command_runs_on_that_cluster(cluster, tmp_path):
    # As the README shows it: geardyn-study --scheduler ADDRESS.
    ps.main(["--scheduler", cluster, "--seeds", "1", "--contact", "unilateral", "--out", str(tmp_path)])
    lines = (tmp_path / "runs.csv").read_text().splitlines()
    assert len(lines) == 1 + 2 * 2 * 6  # header + profile models x sets x cases, one seed
    assert (tmp_path / "figure_sa.png").stat().st_size > 0


def test_an_ensemble_on_that_cluster_equals_a_local_run(cluster, tmp_path):
    from geardyn import ensemble

    text = (ROOT / "examples" / "designs" / "own_gears.toml").read_text()
    far, near = tmp_path / "far", tmp_path / "near"
    ensemble.run(ensemble.Design(text), far, scheduler=cluster, log=lambda _: None)
    ensemble.run(ensemble.Design(text), near, log=lambda _: None)
    cols = [c for c in ensemble.open(far).members.columns if c != "wall_time"]
    a, b = ensemble.open(far).members[cols], ensemble.open(near).members[cols]
    assert len(a) == 24 and a.equals(b)
    # And the waveforms recorded on the cluster's workers, bit for bit.
    recorded = a[a["seed"] == 0]["member"]
    assert len(recorded) == 8
    for m in recorded:
        assert (ensemble.open(far).sa(m) == ensemble.open(near).sa(m)).all()
