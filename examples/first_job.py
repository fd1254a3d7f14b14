"""First job through the FMU: set A (DIN 10), healthy and with a 3 mm fault.

Settles 0.3 s, then records one gear revolution at 25 kHz and plots vibration.acceleration_y,
mesh.contact_angle and fault.displacement_error against the gear angle. Writes
out/first_job.png (or the folder given).

    .venv/bin/python examples/first_job.py [OUT_DIR]
"""
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from fmpy import simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU = ROOT / "target" / "fmu" / "GearDyn.fmu"
SETTLE = 0.3
REVOLUTION = 2 * math.pi / (2 * math.pi * 40 * 17 / 49)  # one gear revolution at 40 rev/s input


def one_revolution(fault_diameter):
    r = simulate_fmu(
        str(FMU),
        stop_time=SETTLE + 1.05 * REVOLUTION,
        output_interval=4e-5,
        start_values={"fault.diameter": fault_diameter},
        output=["gear.angle", "vibration.acceleration_y", "mesh.contact_angle", "fault.displacement_error"],
    )
    angle = r["gear.angle"]
    start = angle[np.searchsorted(r["time"], SETTLE)]
    sel = (angle >= start) & (angle < start + 2 * math.pi)
    return {k: r[k][sel] for k in r.dtype.names} | {"deg": np.degrees(angle[sel] - start)}


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "out")
    out.mkdir(parents=True, exist_ok=True)
    cases = [("healthy", 0.0), ("fault d = 3 mm", 3e-3)]
    fig, axes = plt.subplots(3, 2, figsize=(12, 8), sharex=True)
    for col, (label, d) in enumerate(cases):
        r = one_revolution(d)
        acc, ang = r["vibration.acceleration_y"], np.degrees(r["mesh.contact_angle"])
        axes[0, col].plot(r["deg"], acc, lw=0.6)
        axes[0, col].set_title(f"set A (DIN 10), {label}")
        axes[0, col].set_ylabel("vibration.acceleration_y [m/s²]")
        axes[1, col].plot(r["deg"], ang, lw=0.6, color="tab:red")
        axes[1, col].set_ylabel("mesh.contact_angle [deg]")
        axes[2, col].plot(r["deg"], 1e6 * r["fault.displacement_error"], lw=0.8, color="tab:green")
        axes[2, col].set_ylabel("fault.displacement_error [µm]")
        axes[2, col].set_xlabel("gear angle over one revolution [deg]")
        rms = np.sqrt(np.mean(acc**2))
        k = np.mean((acc - acc.mean()) ** 4) / np.var(acc) ** 2
        print(f"{label:16s} RMS {rms:8.1f} m/s², kurtosis {k:6.2f}, contact angle {ang.min():.1f}..{ang.max():.1f} deg")
    fig.tight_layout()
    path = out / "first_job.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
