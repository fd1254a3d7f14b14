"""Speed through the FMU (issue: speed): simulated seconds per wall second with few communication
steps, and what a run costs before its first step, fresh (fmpy extracts, loads and instantiates
the FMU, as simulate_fmu does for every run) and through geardyn.study.Runner (one instance kept
loaded and reset, as the study's workers do). Medians of repeated runs; set A, d = 3 mm.

    .venv/bin/python scripts/fmu_speed.py [--repeats 5] [--fmu PATH]

--fmu times another build of GearDyn.fmu (an earlier commit's, to pair with today's).
"""
import argparse
import statistics
import time

from fmpy import simulate_fmu

from geardyn import study as ps
from geardyn.paths import fmu

START = {"fault.diameter": 3e-3}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--fmu", help="the FMU to time (default: the one fmu-build wrote)")
    args = ap.parse_args()
    path = args.fmu or str(fmu("GearDyn"))
    fresh, reused, speed = [], [], []
    for seed in range(args.repeats):
        t0 = time.perf_counter()
        simulate_fmu(path, stop_time=1e-4, output_interval=1e-4, start_values=START | {"seed": seed}, output=["sa.rms"])
        fresh.append(time.perf_counter() - t0)
    r = ps.runner(path)
    r.run(START, 1e-4, 1, ["sa.rms"])  # the first build of these gears fills the cache
    for seed in range(args.repeats):
        t0 = time.perf_counter()
        r.run(START | {"seed": seed + 1}, 1e-4, 1, ["sa.rms"])
        reused.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        r.run(START | {"seed": seed + 1}, 1.0, 20, ["sa.rms"])
        speed.append(1.0 / (time.perf_counter() - t0))
    med = statistics.median
    print(f"fresh run of 0.1 ms (extract, load, instantiate, build, one step): median {med(fresh) * 1e3:.1f} ms")
    print(f"same through a kept instance (reset, build from the cache, one step): median {med(reused) * 1e3:.1f} ms")
    print(f"1 s in 20 communication steps through the kept instance: median {med(speed):.1f} simulated s per wall s")


if __name__ == "__main__":
    main()
