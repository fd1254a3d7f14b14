"""The paper's experiment in simulation (docs/rig.md): the rig runs up to 40 rps under 10 N m,
settles, and its housing signal is averaged synchronously by the angle a tachometer on the input
shaft measures, as the paper does for its experiments. Healthy and F3 (d = 3 mm), beside GearDyn
alone at a prescribed speed.

    geardyn-rig [--out DIR] [--step 4e-5] [--engine container|ssp] [--no-sweep]

Writes to DIR (default out/rig_study): rig_study.png (speeds, torques, SAs), rig_study.md (the
table below and the communication-step sweep) and prints the table.
"""
import argparse
import math
import pathlib
import time

import numpy as np

from . import diagnostics as gd
from . import rig
from .paths import ROOT

TEETH = (17, 49)  # set A, GearDyn's default
CASES = {"healthy": None, "F3": {"fault.diameter": 3.0e-3}}
SWEEP = [1e-4, 2e-4, 3e-4, 4e-4, 5e-4, 6e-4]


def duration():
    """Run-up and settling, then z_p whole gear revolutions (every tooth pair meets once)."""
    gear_rps = 40 * TEETH[0] / TEETH[1]
    # one gear revolution more: the tachometer angle exists only between its first and last pulse
    return rig.SETTLE + (TEETH[0] + 1) / gear_rps + 0.05


def run_cases(step, engine, work):
    stop = duration()
    out = {}
    for case, gearbox in CASES.items():
        t0 = time.time()
        ssp = rig.variant(work, f"rig_{case}", gearbox)
        if engine == "container":
            res = rig.run_container(rig.container(ssp, step, work), stop, step)
        else:
            res = rig.run_ssp(ssp, stop, step)
        t1 = time.time()
        ref = rig.prescribed(stop, step, gearbox)
        print(f"  {case}: rig ({engine}) {t1 - t0:.1f} s, prescribed speed {time.time() - t1:.1f} s, {stop:.2f} s simulated each", flush=True)
        out[case] = (res, ref)
    return out


def indicators(res):
    sa, revs = rig.order_tracked_sa(res, TEETH)
    return sa, revs, gd.rms(sa), gd.kurtosis(sa)


def plot(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    res, _ = results["healthy"]
    t = res["time"]
    ax[0, 0].plot(t, res["drive.speed"] / (2 * math.pi), lw=0.8, label="drive (Motor.speed)")
    ax[0, 0].plot(t, res["gearbox.brake_speed"] / (2 * math.pi) * TEETH[1] / TEETH[0], lw=0.8, label="brake x z_g/z_p")
    ax[0, 0].axhline(40, color="k", lw=0.5, ls=":")
    ax[0, 0].set(xlabel="time (s)", ylabel="speed (rps)", title="run-up and settling (healthy)")
    ax[0, 0].legend()
    # Torques: the mesh-frequency ripple is large; a moving mean over one mesh period shows the trend.
    n = max(1, int(round(1 / (40 * TEETH[0]) / (t[1] - t[0]))))
    smooth = lambda x: np.convolve(x, np.ones(n) / n, mode="same")  # noqa: E731
    ax[0, 1].plot(t, smooth(res["gearbox.motor_torque"]), lw=0.8, label="motor flange (GearDyn motor.torque)")
    ax[0, 1].plot(t, res["load.torque"] * TEETH[0] / TEETH[1], lw=0.8, label="brake (torque meter) x z_p/z_g")
    ax[0, 1].plot(t, res["drive.electromagnetic_torque"], lw=0.8, label="drive air gap")
    ax[0, 1].set(xlabel="time (s)", ylabel="torque (N m)", title="torques (mean over a mesh period)")
    ax[0, 1].legend()
    for k, case in enumerate(CASES):
        res, ref = results[case]
        a = ax[1, k]
        for r, label in [(ref, "prescribed speed"), (res, "rig (tachometer resampling)")]:
            sa, _, v, kurt = indicators(r)
            a.plot(np.arange(len(sa)) / len(sa) * 360, sa, lw=0.7, label=f"{label}: RMS {v:.1f}, kurtosis {kurt:.2f}")
        a.set(xlabel="gear angle (deg)", ylabel="SA of acceleration y (m/s2)", title=f"synchronous average, {case}")
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "out" / "rig_study")
    ap.add_argument("--step", type=float, default=4e-5, help="communication step, s (default 4e-5: the paper's 25 kHz)")
    ap.add_argument("--engine", choices=["container", "ssp"], default="container")
    ap.add_argument("--no-sweep", action="store_true", help="skip the communication-step sweep")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    work = args.out / "work"
    print(f"rig study: healthy and F3, rig through the {args.engine} and GearDyn alone, step {args.step:g} s", flush=True)
    results = run_cases(args.step, args.engine, work)
    lines = ["| case | run | settled speed (rps) | mean motor torque (N m) | brake torque (N m) | SA RMS (m/s2) | SA kurtosis | revolutions |",
             "|---|---|---|---|---|---|---|---|"]
    for case, (res, ref) in results.items():
        for r, label in [(res, "rig"), (ref, "prescribed speed")]:
            _, revs, v, kurt = indicators(r)
            w = rig.settled(r)
            speed = np.mean(r["drive.speed"][w]) / (2 * math.pi) if "drive.speed" in r else 40.0
            brake = np.mean(r["load.torque"][w]) if "load.torque" in r else rig.BRAKE_TORQUE
            lines.append(f"| {case} | {label} | {speed:.3f} | {np.mean(r['gearbox.motor_torque'][w]):.3f} | {brake:.3f} | {v:.2f} | {kurt:.3f} | {revs} |")
    table = "\n".join(lines)
    print(table)
    modes = rig.torsional_modes()
    md = ["# Rig study", "", f"Communication step {args.step:g} s, engine: {args.engine}. SA by tachometer resampling over "
          f"{TEETH[0]} gear revolutions after {rig.SETTLE} s.", "", table, "",
          "Torsional modes of the rig (rigid mesh): " + ", ".join(f"{f:.0f} Hz" for f in modes) + "."]
    if not args.no_sweep:
        print("communication-step sweep (fmpy's SSP master):", flush=True)
        md += ["", "## Communication step and stability", "", "| step (s) | step x 2 pi f_top | settled speed (rps) | speed SD (rad/s) | |", "|---|---|---|---|---|"]
        for h, mean, sd, err in rig.step_sweep(SWEEP):
            row = f"| {h:g} | {h * 2 * math.pi * modes[-1]:.2f} | {mean / (2 * math.pi):.3f} | {sd:.3f} | {err} |"
            print("  " + row, flush=True)
            md.append(row)
    (args.out / "rig_study.md").write_text("\n".join(md) + "\n")
    plot(results, args.out / "rig_study.png")
    print(f"wrote {args.out / 'rig_study.png'} and {args.out / 'rig_study.md'}")


if __name__ == "__main__":
    main()
