"""Which fault can be seen on gears as manufactured (docs/model.md §3.1, docs/results.md)?
The measurements of the profile-model issue, through the FMU on Dask:

    geardyn-detectability [PART ...] [--seeds 30] [--out out/detectability] [--scheduler ADDRESS]

PART is any of (default: all of them, about 12 minutes on 2 cores):
  pod          detectability (the first 6 seeds) and PoD with Clopper-Pearson 95 % bands (all seeds)
               at 10 N m, as_manufactured and paper, under the default law and under linear, with the
               contact fraction of each case and the paper's findings beside them
  loads        the default at 10, 20, 40 and 110 N m: detectability, PoD of F1 and F3, contact fraction
  sensitivity  the choice of distribution: the level at the top of the window, and no pitch deviations
  averaging    PoD of F3 on set A against the averaged revolutions (18, 50, 150)
  map          PoD of F1 and F3 against the pair's kinematic error over its static deflection, on both
               sets, varied through the grade (4 to 12, at 10 N m) and the load (5 to 110 N m)
  tips         PoD of F3 split by whether the gear's tips stand proud or are relieved

Each part writes PART.md (and PART.csv with every run) to the output folder, and a figure where
one says more: pod.png, loads.png, averaging.png, map.png.
"""
import argparse
import csv
import json
import math
import pathlib

import numpy as np

from . import diagnostics as gd
from . import study as ps
from .paths import ROOT

FAR = 0.05
NOMINAL = {"A": 10, "B": 7}
LOADS = [10.0, 20.0, 40.0, 110.0]
MAP_GRADES = [4, 6, 8, 10, 12]
MAP_LOADS = [5.0, 10.0, 20.0, 40.0, 110.0]
AVERAGES = [18, 50, 150]


def _task(fmu, kind, *args):
    if kind == "averaging":
        return averaged(fmu, *args)
    *case_args, labels = args
    row = ps.run_case(fmu, *case_args)
    row.update(labels)
    return row


def averaged(fmu, gear_set, grade, case, diameter, seed, set_b, extra, labels):
    """One long run: the online SA's indicators when it has averaged each of AVERAGES revolutions."""
    zp, zg = ps.SETS[gear_set]["teeth"]
    revolution = 2 * math.pi / (ps.MOTOR * zp / zg)
    stop = ps.SETTLE + (max(AVERAGES) + 1.05) * revolution
    steps = 4 * (max(AVERAGES) + 2)
    r = ps.runner(fmu).run(ps.start_values(gear_set, grade, diameter, seed, set_b, extra), stop, steps, ["sa.revolutions", "sa.kurtosis", "sa.rms"])
    rows = []
    for n in AVERAGES:
        i = int(np.argmax(r["sa.revolutions"] >= n))
        assert r["sa.revolutions"][i] == n, f"{n} revolutions were not reached exactly ({r['sa.revolutions'][i]})"
        rows.append({"set": gear_set, "grade": grade, "case": case, "seed": seed, "revolutions": n,
                     "kurtosis": float(r["sa.kurtosis"][i]), "rms": float(r["sa.rms"][i])} | labels)
    return rows


def pod_text(counts):
    k, n = counts
    lo, hi = gd.clopper_pearson(k, n)
    return f"{k / n:.2f} ({lo:.2f}–{hi:.2f})"


def _write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)


def _select(rows, **kw):
    return [r for r in rows if all(r.get(k) == v for k, v in kw.items())]


def part_pod(run, seeds, out):
    laws, models = ps.contact_laws(run.fmu), ps.profile_models(run.fmu)
    variants = [(law, m) for m in ["as_manufactured", "paper"] for law in ["unilateral", "linear"]]
    jobs = [(s, NOMINAL[s], c, d, seed, run.set_b, laws[law] | models[m], law, m, {})
            for law, m in variants for s in ps.SETS for c, d in ps.FAULTS for seed in range(seeds)]
    rows = run.map(jobs, "pod")
    lines = [f"Set A (grade 10) and B (grade 7) at 10 N m. Detectability: the smallest fault whose values all lie outside the "
             f"healthy values, over the first 6 seeds. PoD by kurtosis at {FAR:.0%} false alarms over {seeds} seeds, with its "
             "Clopper-Pearson 95 % interval. Contact fraction: the mean over the seeds of the share of the averaging window "
             "with the drive flank in contact.", ""]
    lines += ["| set | law | profile model | detectable (kurtosis, 6 seeds) | detectable (RMS) | " + " | ".join(f"PoD {c}" for c, _ in ps.FAULTS[1:])
              + " | contact fraction H / F3 | paper: simulation, experiment |", "|---|---|---|---|---|" + "---|" * (len(ps.FAULTS) - 1) + "---|---|"]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    ds = [d * 1e3 for _, d in ps.FAULTS[1:]]
    for law, m in variants:
        for j, s in enumerate(ps.SETS):
            sel = _select(rows, law=law, profile_model=m)
            six = [r for r in sel if r["seed"] < 6]
            counts = ps.pod(sel, s, NOMINAL[s], "kurtosis", FAR)
            cf = [np.mean([r["contact_fraction"] for r in _select(sel, set=s, case=c)]) for c in ("H", "F3")]
            paper = ps.PAPER[s]
            lines.append(f"| {s} | {law} | {m} | {ps.detectable(six, s, NOMINAL[s], 'kurtosis')} | {ps.detectable(six, s, NOMINAL[s], 'rms')} | "
                         + " | ".join(pod_text(counts[c]) for c, _ in ps.FAULTS[1:]) + f" | {cf[0]:.2f} / {cf[1]:.2f} | {paper['simulation']}, {paper['experiment']} |")
            p = [k / n for k, n in counts.values()]
            band = [gd.clopper_pearson(k, n) for k, n in counts.values()]
            line, = axes[j].plot(ds, p, "o-" if m == "as_manufactured" else "s--", label=f"{law}, {m}")
            axes[j].fill_between(ds, [b[0] for b in band], [b[1] for b in band], color=line.get_color(), alpha=0.12)
    for j, s in enumerate(ps.SETS):
        axes[j].set_title(f"{ps.SETS[s]['label']}, grade {NOMINAL[s]}, 10 N m, {seeds} seeds (paper: experiment from {ps.PAPER[s]['experiment']})", fontsize=9)
        axes[j].set_xlabel("fault diameter [mm]")
        axes[j].set_ylim(-0.02, 1.02)
        axes[j].legend(fontsize=8)
    axes[0].set_ylabel(f"PoD by kurtosis at {FAR:.0%} false alarms")
    fig.tight_layout()
    fig.savefig(out / "pod.png", dpi=100)
    plt.close(fig)
    return rows, lines


def _summary(sel, s):
    """What a table row reports of one set's runs at its nominal grade: kinematic error over
    static deflection (healthy mean), detectability over the first 6 seeds, PoD counts, and the
    contact fraction of H and of F3."""
    g = NOMINAL[s]
    healthy = _select(sel, set=s, case="H")
    ratio = np.mean([r["kinematic_error_um"] / r["static_deflection_um"] for r in healthy])
    cf = [np.mean([r["contact_fraction"] for r in _select(sel, set=s, case=c)]) for c in ("H", "F3")]
    detected = ps.detectable([r for r in sel if r["seed"] < 6], s, g, "kurtosis")
    return ratio, detected, ps.pod(sel, s, g, "kurtosis", FAR), cf


def part_loads(run, seeds, out):
    start = ps.contact_laws(run.fmu)["unilateral"] | ps.profile_models(run.fmu)["as_manufactured"]
    jobs = [(s, NOMINAL[s], c, d, seed, run.set_b, start | {"brake.torque": t}, "unilateral", "as_manufactured", {"load": t})
            for t in LOADS for s in ps.SETS for c, d in ps.FAULTS for seed in range(seeds)]
    rows = run.map(jobs, "loads")
    lines = [f"The default (as manufactured, unilateral with corner contact) at each brake torque. Detectability over the first 6 seeds; "
             f"PoD by kurtosis at {FAR:.0%} false alarms over {seeds} seeds.", "",
             "| set | load, N m | kinematic error / static deflection | detectable (kurtosis) | PoD F1 | PoD F3 | PoD F5 | contact fraction H / F3 |",
             "|---|---|---|---|---|---|---|---|"]
    for s in ps.SETS:
        for t in LOADS:
            ratio, detected, counts, cf = _summary(_select(rows, load=t), s)
            lines.append(f"| {s} | {t:g} | {ratio:.1f} | {detected} | {pod_text(counts['F1'])} | "
                         f"{pod_text(counts['F3'])} | {pod_text(counts['F5'])} | {cf[0]:.2f} / {cf[1]:.2f} |")
    return rows, lines


def part_sensitivity(run, seeds, out):
    base = ps.contact_laws(run.fmu)["unilateral"] | ps.profile_models(run.fmu)["as_manufactured"]
    level = {i.name: int(i.value) for i in ps.enumeration(run.fmu, "DeviationLevel")}
    choices = {"uniform in the window (default)": {}, "top of the window": {"deviation_level": level["top"]},
               "no pitch deviations": {"pitch_deviations": False}}
    jobs = [(s, NOMINAL[s], c, d, seed, run.set_b, base | extra, "unilateral", "as_manufactured", {"choice": name})
            for name, extra in choices.items() for s in ps.SETS for c, d in ps.FAULTS for seed in range(seeds)]
    rows = run.map(jobs, "sensitivity")
    lines = [f"The default law and profile model at 10 N m, with the distribution's choices changed one at a time. PoD by kurtosis at "
             f"{FAR:.0%} false alarms over {seeds} seeds.", "",
             "| set | choice | kinematic error / static deflection | detectable (kurtosis, 6 seeds) | PoD F1 | PoD F3 | PoD F5 | contact fraction H |",
             "|---|---|---|---|---|---|---|---|"]
    for s in ps.SETS:
        for name in choices:
            ratio, detected, counts, cf = _summary(_select(rows, choice=name), s)
            lines.append(f"| {s} | {name} | {ratio:.1f} | {detected} | {pod_text(counts['F1'])} | "
                         f"{pod_text(counts['F3'])} | {pod_text(counts['F5'])} | {cf[0]:.2f} |")
    return rows, lines


def part_averaging(run, seeds, out):
    start = ps.contact_laws(run.fmu)["unilateral"] | ps.profile_models(run.fmu)["as_manufactured"]
    jobs = [("A", 10, c, d, seed, run.set_b, start, {}) for c, d in [("H", 0.0), ("F3", 3e-3)] for seed in range(seeds)]
    rows = [r for rs in run.map(jobs, "averaging", kind="averaging") for r in rs]
    lines = [f"Set A, grade 10, 10 N m, the default: PoD of F3 by kurtosis at {FAR:.0%} false alarms over {seeds} seeds, against the "
             "number of gear revolutions in the synchronous average (the study averages z_p = 17, one hunting cycle).", "",
             "| revolutions | PoD F3 | AUC F3 | healthy kurtosis, median | F3 kurtosis, median |", "|---|---|---|---|---|"]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pods, bands = [], []
    for n in AVERAGES:
        these = _select(rows, revolutions=n)
        h, f = ([r["kurtosis"] for r in _select(these, case=c)] for c in ("H", "F3"))
        k, runs = ps.pod(these, "A", 10, "kurtosis", FAR)["F3"]
        pods.append(k / runs)
        bands.append(gd.clopper_pearson(k, runs))
        lines.append(f"| {n} | {pod_text((k, runs))} | {gd.auc(h, f):.2f} | {np.median(h):.3f} | {np.median(f):.3f} |")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(AVERAGES, pods, "o-")
    ax.fill_between(AVERAGES, [b[0] for b in bands], [b[1] for b in bands], alpha=0.15)
    ax.set_xscale("log")
    ax.set_xlabel("gear revolutions averaged")
    ax.set_ylabel(f"PoD of F3 (kurtosis, {FAR:.0%} false alarms)")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title(f"Set A, grade 10, 10 N m, as manufactured, {seeds} seeds", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "averaging.png", dpi=100)
    plt.close(fig)
    return rows, lines


def part_map(run, seeds, out):
    start = ps.contact_laws(run.fmu)["unilateral"] | ps.profile_models(run.fmu)["as_manufactured"]
    conditions = [(s, g, 10.0, "grade") for s in ps.SETS for g in MAP_GRADES]
    conditions += [(s, NOMINAL[s], t, "load") for s in ps.SETS for t in MAP_LOADS if t != 10.0]
    cases = [("H", 0.0), ("F1", 1.5e-3), ("F3", 3e-3)]
    jobs = [(s, g, c, d, seed, run.set_b, start | {"brake.torque": t}, "unilateral", "as_manufactured", {"load": t, "varied": how})
            for s, g, t, how in conditions for c, d in cases for seed in range(seeds)]
    rows = run.map(jobs, "map")
    points = []
    lines = ["The default at 10 N m with the grade varied, and at the nominal grade with the load varied. The ratio is the pair's "
             "kinematic error (mesh.kinematic_error) over the static deflection (mesh.static_deflection), the mean over the "
             f"healthy seeds. PoD by kurtosis at {FAR:.0%} false alarms over {seeds} seeds.", "",
             "| set | grade | load, N m | varied | ratio | contact fraction H | PoD F1 | PoD F3 |", "|---|---|---|---|---|---|---|---|"]
    for s, g, t, how in conditions:
        sel = _select(rows, set=s, grade=g, load=t)
        counts = ps.pod(sel, s, g, "kurtosis", FAR)
        (k1, n1), (k3, n3) = counts["F1"], counts["F3"]
        ratio = float(np.mean([r["kinematic_error_um"] / r["static_deflection_um"] for r in _select(sel, case="H")]))
        cf = float(np.mean([r["contact_fraction"] for r in _select(sel, case="H")]))
        points.append({"set": s, "grade": g, "load": t, "varied": how, "ratio": ratio, "contact_fraction": cf, "pod_f1": k1 / n1, "pod_f3": k3 / n3})
        lines.append(f"| {s} | {g} | {t:g} | {how} | {ratio:.2f} | {cf:.2f} | {pod_text((k1, n1))} | {pod_text((k3, n3))} |")
    (out / "map_points.json").write_text(json.dumps(points, indent=1))
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(12, 8), sharey=True)
    marks = {("A", "grade"): "o-", ("A", "load"): "s--", ("B", "grade"): "^-", ("B", "load"): "v--"}
    for col, key in enumerate(["pod_f1", "pod_f3"]):
        for (s, how), style in marks.items():
            pts = sorted([p for p in points if p["set"] == s and p["varied"] == how], key=lambda p: p["ratio"])
            axes[0, col].plot([p["ratio"] for p in pts], [p[key] for p in pts], style, label=f"set {s}, {how} varied")
            pts = sorted(pts, key=lambda p: p["contact_fraction"])
            axes[1, col].plot([p["contact_fraction"] for p in pts], [p[key] for p in pts], style, label=f"set {s}, {how} varied")
        axes[0, col].set_xscale("log")
        axes[0, col].set_xlabel("kinematic error / static deflection")
        axes[1, col].set_xlabel("contact fraction of the averaging window (healthy)")
        for row in range(2):
            axes[row, col].set_title(f"PoD of {key[-2:].upper()} (kurtosis, {FAR:.0%} false alarms, {seeds} seeds)", fontsize=9)
            axes[row, col].set_ylim(-0.02, 1.02)
            axes[row, col].legend(fontsize=7)
    axes[0, 0].set_ylabel("PoD")
    axes[1, 0].set_ylabel("PoD")
    fig.suptitle("Detectability map: gears as manufactured, grade 4 to 12 and load 5 to 110 N m")
    fig.tight_layout()
    fig.savefig(out / "map.png", dpi=100)
    plt.close(fig)
    return rows, lines


def part_tips(run, seeds, out):
    """PoD of F3 split by where the gear's flanks carry material at their tips: the approaching
    pair touches first with the gear's tip, and a tip that stands proud lets it take the load
    early, across the faulty tooth's cut."""
    from . import inspect as gi

    start = ps.contact_laws(run.fmu)["unilateral"] | ps.profile_models(run.fmu)["as_manufactured"]
    jobs = [(s, NOMINAL[s], c, d, seed, run.set_b, start, "unilateral", "as_manufactured", {}) for s in ps.SETS
            for c, d in [("H", 0.0), ("F3", 3e-3)] for seed in range(seeds)]
    rows = run.map(jobs, "tips")
    lines = [f"The default at 10 N m: PoD of F3 by kurtosis at {FAR:.0%} false alarms over {seeds} seeds, split by the sign of the gear's "
             "mean profile deviation at its tip (the mean over its teeth of each trace's last point, relative to the reference circle; "
             "geardyn.inspect). The split is by sign, with no threshold; it came from a look at set B's seeds, and set A was not looked at before it was counted.", "",
             "| set | gear tip | pairs | F3 detected | PoD F3 |", "|---|---|---|---|---|"]
    for s in ps.SETS:
        healthy = [r["kurtosis"] for r in _select(rows, set=s, case="H")]
        thr = float(np.quantile(healthy, 1 - FAR))
        groups = {"material removed (< 0)": [], "material standing proud (>= 0)": []}
        for r in _select(rows, set=s, case="F3"):
            traces = np.array(gi.inspect({"seed": r["seed"]}, s)["gear"]["traces"])
            r["gear_tip_um"] = float(traces[:, -1].mean() * 1e6)
            groups["material removed (< 0)" if r["gear_tip_um"] < 0 else "material standing proud (>= 0)"].append(r["kurtosis"] > thr)
        for name, hits in groups.items():
            if hits:
                lines.append(f"| {s} | {name} | {len(hits)} | {sum(hits)} | {pod_text((sum(hits), len(hits)))} |")
    for r in rows:
        r.setdefault("gear_tip_um", "")
    return rows, lines


PARTS = {"pod": part_pod, "loads": part_loads, "sensitivity": part_sensitivity, "averaging": part_averaging, "map": part_map, "tips": part_tips}


class _Run:
    def __init__(self, fmu, scheduler, batch):
        self.fmu, self.scheduler, self.batch = fmu, scheduler, batch
        self.set_b = json.loads(ps.SET_B.read_text())

    def map(self, jobs, desc, kind="case"):
        print(f"{desc}: {len(jobs)} runs")
        return ps.dask_map(_task, [(kind, *j) for j in jobs], self.fmu, self.scheduler, desc=desc, batch=self.batch)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("parts", nargs="*", default=list(PARTS), help=f"any of {', '.join(PARTS)} (default: all)")
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--out", default=str(ROOT / "out" / "detectability"))
    ap.add_argument("--scheduler", default=None)
    ap.add_argument("--batch", type=int, default=None)
    ap.add_argument("--fmu", default=str(ps.FMU))
    args = ap.parse_args(argv)
    unknown = [p for p in args.parts if p not in PARTS]
    if unknown:
        ap.error(f"unknown part(s) {', '.join(unknown)}: choose from {', '.join(PARTS)}")
    if args.seeds < 6:
        ap.error("--seeds: at least 6 (detectability uses the first six)")
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    run = _Run(args.fmu, args.scheduler, args.batch)
    for part in args.parts:
        rows, lines = PARTS[part](run, args.seeds, out)
        _write_csv(out / f"{part}.csv", rows)
        text = f"## {part}\n\n" + "\n".join(lines) + "\n"
        (out / f"{part}.md").write_text(text)
        print(text)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
