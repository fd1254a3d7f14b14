"""Two builds of GearDyn.fmu paired in one process: alternating runs through the study's Runner
(set A, d = 3 mm, one hunting cycle, 9 seeds), their median wall times and ratio, and whether
their final outputs (FINAL: every indicator of the online average and what a build publishes)
agree bit for bit (as float.hex strings, so -0.0 and 0.0 differ and NaN equals NaN). Both FMUs
must have every name of FINAL (any GearDyn.fmu from 0.3.0 on). Alternating in one process keeps
the shared machine's noise out of the ratio.

    .venv/bin/python scripts/fmu_paired.py OLD.fmu NEW.fmu
"""
import argparse
import pathlib
import statistics
import time

from geardyn import study as ps

FINAL = [f"sa.{i}" for i in ps.INDICATORS] + ["pinion.inspected_grade", "gear.inspected_grade", "mesh.kinematic_error",
                                              "mesh.static_deflection"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--seeds", type=int, default=9)
    args = ap.parse_args()
    runners = {name: ps.Runner(pathlib.Path(path).read_bytes()) for name, path in (("old", args.old), ("new", args.new))}
    stop = ps.duration("A")
    step, steps = ps.whole_steps(stop, ps.SOLVER_STEP, min(stop / 20, ps.STEP_SHARE * ps.revolution_period("A")))
    start = {"fault.diameter": 3e-3, "sa.settle_time": ps.SETTLE}
    times = {name: [] for name in runners}
    values = {name: [] for name in runners}
    for seed in range(args.seeds):
        for name, runner in runners.items():
            t0 = time.perf_counter()
            out = runner.run(start | {"seed": seed}, steps * step, steps, [], step=step, final=FINAL)
            times[name].append(time.perf_counter() - t0)
            values[name].append([float(out[v][0]).hex() for v in FINAL])
    old, new = statistics.median(times["old"]), statistics.median(times["new"])
    print(f"set A, d = 3 mm, {steps * step:.3f} s simulated, {args.seeds} seeds alternating: median old {old:.4f} s, "
          f"new {new:.4f} s, ratio old/new {old / new:.3f}; the {len(FINAL)} final outputs bit-identical: {values['old'] == values['new']}")


if __name__ == "__main__":
    main()
