"""The ensemble criterion of docs/model.md §7 between two builds of GearDyn.fmu: over 12 seeds
of sets A and B, healthy and F3, the change of the mean SA RMS and the mean kurtosis from OLD to
NEW, in per cent and in standard deviations over the seeds. A change that must move the last
bits of the outputs meets it when every change is below 2 % and below 0.1 sd.

    .venv/bin/python scripts/version_criterion.py OLD.fmu NEW.fmu [--seeds 12]
"""
import argparse
import statistics

from geardyn import study as ps

CASES = [("A", "H", 0.0), ("A", "F3", 3e-3), ("B", "H", 0.0), ("B", "F3", 3e-3)]


def ensemble(fmu, gear_set, diameter, seeds):
    grade = ps.SETS[gear_set]["grade"]
    return [ps.run_case(fmu, gear_set, grade, "", diameter, seed) for seed in range(seeds)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--seeds", type=int, default=12)
    args = ap.parse_args()
    meets = True
    print(f"{args.seeds} seeds per case; change of the ensemble mean from old to new")
    print("| case | indicator | old mean | new mean | change | in sd | members bit-identical |")
    print("|---|---|---|---|---|---|---|")
    for gear_set, case, diameter in CASES:
        old, new = (ensemble(f, gear_set, diameter, args.seeds) for f in (args.old, args.new))
        for k in ("rms", "kurtosis"):
            a, b = [r[k] for r in old], [r[k] for r in new]
            ma, mb, sd = statistics.mean(a), statistics.mean(b), statistics.stdev(a)
            change, in_sd = (mb - ma) / ma, (mb - ma) / sd
            same = sum(x == y for x, y in zip(a, b))
            meets &= abs(change) < 0.02 and abs(in_sd) < 0.1
            print(f"| {gear_set} {case} | {k} | {ma:.6g} | {mb:.6g} | {100 * change:+.2e} % | {in_sd:+.2e} | {same} of {len(a)} |")
    print("meets the criterion (every change < 2 % and < 0.1 sd):", "yes" if meets else "NO")
    raise SystemExit(0 if meets else 1)


if __name__ == "__main__":
    main()
