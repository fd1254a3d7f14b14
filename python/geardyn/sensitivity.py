"""Where GearDyn and the paper differ: which modelling choice decides whether F1 shows on the
high-quality set B (DIN 7)? F1 against healthy over six seeds, one choice changed at a time from
GearDyn's default (unilateral contact with corner contact, spline roughness, 10 N m): corner
contact, the roughness interpolation, load (up to the ~110 N m the paper group's model
effectively ran at, docs/model.md §10), half backlash, contact law, roughness points, and the
signal averaged. Ideal involutes (no profile errors) are the reference.

Writes out/sensitivity/sensitivity.csv, sensitivity.md (printed) and sensitivity.png.

    .venv/bin/python examples/sensitivity_study.py [--out DIR] [--seeds N] [--scheduler ADDRESS]
"""
import argparse
import csv
import json
import pathlib
import time

import numpy as np

from . import diagnostics as gd
from . import study as ps
from .paths import ROOT

# (label, start values changed, signal): the baseline is set B at DIN 7, 10 N m, b = 50 um,
# unilateral contact with corner contact, 50 roughness points joined by a spline,
# vibration.acceleration_y (the FMU's online SA).
VARIANTS = [
    ("baseline (default)", {}, None),
    ("no corner contact", {"mesh.corner_contact": False}, None),
    ("straight-line roughness", {"roughness_spline": False}, None),
    ("no corner contact, straight-line roughness (the earlier model)", {"mesh.corner_contact": False, "roughness_spline": False}, None),
    ("load 40 N m", {"brake.torque": 40.0}, None),
    ("load 110 N m (the paper group's effective load)", {"brake.torque": 110.0}, None),
    ("half backlash 10 um", {"mesh.half_backlash": 10e-6}, None),
    ("half backlash 200 um", {"mesh.half_backlash": 200e-6}, None),
    ("linear contact", {"mesh.contact_model": 2}, None),
    ("linear contact, 110 N m", {"mesh.contact_model": 2, "brake.torque": 110.0}, None),
    ("roughness points 10", {"roughness_points": 10}, None),
    ("roughness points 200", {"roughness_points": 200}, None),
    ("signal: gear.acceleration_y", {}, "gear.acceleration_y"),
    ("no profile errors", {"profile_errors": False}, None),
]


def run(fmu, label, extra, signal, case, diameter, seed, set_b):
    if signal is None:
        row = ps.run_case(fmu, "B", 7, case, diameter, seed, set_b, extra)
    else:
        sa = ps.sa_waveform(fmu, "B", 7, diameter, seed, set_b, extra, signal)
        row = {"set": "B", "grade": 7, "case": case, "diameter_mm": diameter * 1e3, "seed": seed} | gd.indicators(sa, 38)
    return {"variant": label} | row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=str(ROOT / "out" / "sensitivity"))
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--scheduler", default=None)
    ap.add_argument("--fmu", default=str(ps.FMU))
    args = ap.parse_args(argv)
    set_b = json.loads(ps.SET_B.read_text())
    t0 = time.time()
    jobs = [(label, extra, signal, case, d, seed, set_b)
            for label, extra, signal in VARIANTS for case, d in ps.FAULTS[:2] for seed in range(args.seeds)]
    rows = ps.dask_map(run, jobs, args.fmu, args.scheduler, desc="sensitivity runs")
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "sensitivity.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    summary = []
    for label, _, _ in VARIANTS:
        h = [r for r in rows if r["variant"] == label and r["case"] == "H"]
        f1 = [r for r in rows if r["variant"] == label and r["case"] == "F1"]
        hk, fk = [r["kurtosis"] for r in h], [r["kurtosis"] for r in f1]
        hr, fr = [r["rms"] for r in h], [r["rms"] for r in f1]
        summary.append({
            "variant": label,
            "median kurtosis H": np.median(hk), "median kurtosis F1": np.median(fk),
            "AUC kurtosis": gd.auc(hk, fk), "AUC RMS": gd.auc(hr, fr),
            "F1 detectable": "yes" if min(fk) > max(hk) else "no",
        })
    lines = [f"Set B (DIN 7), F1 (1.5 mm) against healthy, {args.seeds} seeds; 'detectable': all F1 kurtosis values above all healthy ones.", "",
             "| variant | median kurtosis H | median kurtosis F1 | AUC kurtosis | AUC RMS | F1 detectable |", "|---|---|---|---|---|---|"]
    for s in summary:
        lines.append(f"| {s['variant']} | {s['median kurtosis H']:.2f} | {s['median kurtosis F1']:.2f} | {s['AUC kurtosis']:.2f} | {s['AUC RMS']:.2f} | {s['F1 detectable']} |")
    md = "\n".join(lines) + "\n"
    (out / "sensitivity.md").write_text(md)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4))
    y = np.arange(len(summary))
    ax.barh(y - 0.2, [s["AUC kurtosis"] for s in summary], 0.4, label="kurtosis")
    ax.barh(y + 0.2, [s["AUC RMS"] for s in summary], 0.4, label="RMS")
    ax.set_yticks(y, [s["variant"] for s in summary])
    ax.axvline(0.5, color="grey", lw=0.8)
    ax.set_xlabel("AUC, F1 against healthy (1: fully separated, 0.5: chance)")
    ax.set_title("Set B (DIN 7): what makes F1 visible")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "sensitivity.png", dpi=110)
    print(md)
    print(f"{len(rows)} runs in {time.time() - t0:.0f} s; wrote {out}")


if __name__ == "__main__":
    main()
