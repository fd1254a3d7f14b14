"""How the study scales (issue: speed): wall time and runs per second of the indicator runs of
`geardyn-study --contact unilateral` for several seed counts on a LocalCluster, and on a
separately started scheduler with 1 and 2 workers. Prints Markdown tables.

    .venv/bin/python scripts/study_scaling.py [--seeds 6,30,100] [--worker-runs 48]
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time

from geardyn import study as ps
from geardyn.paths import fmu


def jobs(seeds, set_b, law):
    return [("indicators", s, ps.SETS[s]["grade"], c, d, seed, set_b, law, "unilateral")
            for s in ps.SETS for c, d in ps.FAULTS for seed in range(seeds)]


def timed(label, js, **kw):
    t0 = time.time()
    out = ps.dask_map(ps._task, js, fmu("GearDyn"), desc=label, **kw)
    wall = time.time() - t0
    return out, wall


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", default="6,30,100")
    ap.add_argument("--worker-runs", type=int, default=48)
    args = ap.parse_args()
    set_b = json.loads((fmu("GearDyn").parent / "GearDyn_setB.json").read_text())
    law = ps.contact_laws(fmu("GearDyn"))["unilateral"]
    print("| seeds | runs | wall time (s) | runs per second |\n|---|---|---|---|")
    for n in [int(x) for x in args.seeds.split(",")]:
        js = jobs(n, set_b, law)
        _, wall = timed(f"{n} seeds", js)
        print(f"| {n} | {len(js)} | {wall:.1f} | {len(js) / wall:.2f} |", flush=True)
    # A separate scheduler, with 1 and then 2 workers.
    bin_dir = pathlib.Path(sys.executable).parent
    base = pathlib.Path(tempfile.mkdtemp(prefix="geardyn-scaling-"))
    sched_file = base / "scheduler.json"
    sched = subprocess.Popen([str(bin_dir / "dask"), "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                              "--scheduler-file", str(sched_file)], cwd=base, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    workers = []
    js = jobs(max(1, args.worker_runs // 12), set_b, law)
    print("\n| workers | runs | wall time (s) | runs per second |\n|---|---|---|---|")
    try:
        while not sched_file.exists():
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        from dask.distributed import Client

        for k in (1, 2):
            wd = base / f"w{k}"
            wd.mkdir()
            workers.append(subprocess.Popen([str(bin_dir / "dask"), "worker", "--scheduler-file", str(sched_file), "--nworkers", "1",
                                             "--nthreads", "1", "--no-dashboard", "--local-directory", str(wd)], cwd=wd,
                                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
            with Client(address) as c:
                c.wait_for_workers(k, timeout=60)
            _, wall = timed(f"{k} worker(s)", js, scheduler=address)
            print(f"| {k} | {len(js)} | {wall:.1f} | {len(js) / wall:.2f} |", flush=True)
    finally:
        for p in workers + [sched]:
            p.terminate()


if __name__ == "__main__":
    main()
