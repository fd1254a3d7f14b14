"""The FMI cross-check kit of GearDyn: a vendor tree of test FMUs with reference results, the
results of three independent importers (and of the C harness on other platforms), and the
regression guard against committed references.

    .venv/bin/python scripts/cross_check.py [--out target/cross-check] [--update-references]

It writes, for every case of CASES:
    fmus/2.0/cs/linux64/GearDyn/<version>/<Case>/
        <Case>.fmu        the GearDyn binary with the case's start values as its defaults
        <Case>_ref.opt    StartTime, StopTime, StepSize, RelTol
        <Case>_in.csv     the input series, where the case has one
        <Case>_ref.csv    the reference outputs (fmpy run of <Case>.fmu)
        ReadMe.md, LICENSE.txt
    results/2.0/cs/linux64/<importer>/<importer version>/GearDyn/<version>/<Case>/
        <Case>_out.csv, passed   for the importers FMPy, fmi-rs and the C harness
    fmus/3.0/cs/x86_64-linux/GearDyn/<version>/<Case>/ and results/3.0/cs/x86_64-linux/FMPy/...
        the same case as an FMI 3.0 FMU (the same binary), whose fmpy result must be the bytes of
        the FMI 2.0 one
and, for each other platform whose binary GearDyn.fmu carries and this machine can run (win64
under Wine, aarch64-linux under qemu-user: scripts/c_harness.py), the same case folder under
fmus/2.0/cs/<platform>/ and the C harness's result under results/2.0/cs/<platform>/, which must
equal linux64's byte for byte. It checks the whole tree with fmpy.cross_check.validate_vendor_repo
(whose platform list stops at FMI 2.0's names: the aarch64-linux folders are checked with its
per-folder checks). --update-references copies
every _ref.csv to tests/reference/ (after an intended change of behaviour; say why in the commit).
tests/reference/<release>/ keeps the references of earlier releases, which the current build
reproduces with that release's settings (LEGACY).
"""
import argparse
import json
import pathlib
import re
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import c_harness  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
REFERENCE_DIR = ROOT / "tests" / "reference"
SET_B = ROOT / "target" / "fmu" / "GearDyn_setB.json"

# What a regression needs: accelerations, bearing forces, contact angles, mesh force and the
# online SA indicators. The short settling time lets the SA complete a revolution within 0.2 s.
OUTPUTS = [
    "vibration.acceleration_x", "vibration.acceleration_y", "pinion.acceleration_y", "gear.acceleration_y",
    "pinion.bearing_force_x", "pinion.bearing_force_y", "gear.bearing_force_x", "gear.bearing_force_y",
    "mesh.force", "mesh.contact_angle", "fault.contact_angle", "mesh.transmission_error",
    "sa.revolutions", "sa.rms", "sa.kurtosis", "sa.crest_factor", "sa.fm4",
]
OPT = {"StartTime": 0.0, "StopTime": 0.2, "StepSize": 1.25e-4, "RelTol": 1e-6}
# Earlier releases whose references (tests/reference/<release>/) the current build still
# reproduces, given that release's settings as extra start values: 0.1.0's solver,
# up to 0.2.0 the paper's profile model (profile_model = paper, value 2 of ProfileModel), and up
# to 0.3.0 the synchronous average of the point value at every solver step (sensor.sample_rate 0),
# up to 0.5.0 every event found split (solver.event_tolerance 0), and 0.6.0's are the defaults.
EVERY_EVENT = {"solver.event_tolerance": 0.0}
POINT_SA = {"sensor.sample_rate": 0.0} | EVERY_EVENT
PAPER = {"profile_model": 2} | POINT_SA
LEGACY = {
    "0.1.0": {"solver.order": 2, "solver.step": 2.5e-6} | PAPER,
    "0.2.0": PAPER,
    "0.3.0": POINT_SA,
    "0.4.0": EVERY_EVENT,
    "0.5.0": EVERY_EVENT,
    "0.6.0": {},
}
# Up to 0.4.0 the maths came from the platform's libm; 0.5.0's own (src/maths.rs) moved the last
# bits, and 0.7.0's build of the drawn gears' tables (the eccentricity by angle addition, the
# roughness spline multiplied out, the inspection's sums in lanes) moved them again, so every
# earlier release's references are reproduced to within this share of each signal's scale, not
# byte for byte.
LEGACY_TOLERANCE = 1e-8
SETTLE = {"sa.settle_time": 0.02}


def _speed_ramp_torque_step():
    """Motor speed ramps 40 -> 44 rps over 0.05..0.15 s; brake torque steps 10 -> 20 N m at 0.1 s
    (two rows at one time: an input event, at a communication point)."""
    w = 2 * np.pi
    rows = [(0.0, w * 40, 10.0), (0.05, w * 40, 10.0), (0.1, w * 42, 10.0), (0.1, w * 42, 20.0), (0.15, w * 44, 20.0), (0.2, w * 44, 20.0)]
    return ["motor.speed", "brake.torque"], rows


def cases(set_b):
    """Case name -> (start values, input series or None)."""
    return {
        "SetA_Healthy": ({} | SETTLE, None),
        "SetA_F3": ({"fault.diameter": 3e-3} | SETTLE, None),
        "SetB_F1": (set_b | {"fault.diameter": 1.5e-3} | SETTLE, None),
        "SetB_SpeedRampTorqueStep": (set_b | SETTLE, _speed_ramp_torque_step()),
        "SetA_Linear_F3": ({"mesh.contact_model": 2, "fault.diameter": 3e-3} | SETTLE, None),
    }


def version():
    text = (ROOT / "Cargo.toml").read_text()
    return re.search(r'^version\s*=\s*"([^"]+)"', text, re.M).group(1)


def fmi_rs_version():
    lock = (ROOT / "Cargo.lock").read_text()
    return re.search(r'name = "fmi"\nversion = "([^"]+)"', lock).group(1)


def value_text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(v)


def write_csv(path, names, columns):
    """Cross-check CSV: a header of names, then one row per time; floats as their shortest
    round-trip text, so the file holds the exact values."""
    lines = [",".join(names)]
    for row in zip(*columns):
        lines.append(",".join(str(int(x)) if isinstance(x, (int, np.integer)) else repr(float(x)) for x in row))
    path.write_text("\n".join(lines) + "\n")


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True, deletechars="")


def pack_case(fmu_out, start_values, fmi3=False):
    start_file = fmu_out.with_suffix(".start_values.txt")
    start_file.write_text("".join(f"{k} = {value_text(v)}\n" for k, v in start_values.items()))
    subprocess.run([str(ROOT / "target" / "release" / "fmu-build"), "--case-fmu", str(fmu_out), "--start-values", str(start_file)]
                   + (["--fmi3"] if fmi3 else []), cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    start_file.unlink()


def run_fmpy(fmu, inputs):
    """The case through fmpy's simulate_fmu with the FMU's own defaults, as an importer runs a
    cross-check FMU: (names, columns)."""
    from fmpy import simulate_fmu

    signals = None
    if inputs is not None:
        names, rows = inputs
        signals = np.array(rows, dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    r = simulate_fmu(str(fmu), start_time=OPT["StartTime"], stop_time=OPT["StopTime"], output_interval=OPT["StepSize"],
                     relative_tolerance=OPT["RelTol"], input=signals, output=OUTPUTS)
    return ["time"] + OUTPUTS, [r["time"]] + [r[n] for n in OUTPUTS]


def legacy_reference(case, release, out_dir):
    """The case's reference CSV as `release` wrote it, from the current build run with that
    release's solver settings (LEGACY). Returns its path under out_dir."""
    start, inputs = cases(json.loads(SET_B.read_text()))[case]
    fmu = out_dir / f"{case}_{release}.fmu"
    pack_case(fmu, start | LEGACY[release])
    ref = out_dir / f"{case}_{release}_ref.csv"
    write_csv(ref, *run_fmpy(fmu, inputs))
    return ref


HARNESS = ("C-harness", "1.0")
# The platforms whose cases the C harness runs here, beside linux64 (darwin64 cannot run here).
EMULATED = c_harness.EMULATED


def run_harness(platform, case_dir, case, inputs, out_csv, work):
    """The case through the C harness on a platform (under Wine or qemu-user beyond linux64)."""
    inp = case_dir / f"{case}_in.csv"
    c_harness.run_case(platform, case_dir / f"{case}.fmu", case_dir / f"{case}_ref.opt", inp if inp.exists() else None,
                       OUTPUTS, inputs[0] if inputs else [], out_csv, work)


def platforms_in(fmu):
    """The binaries/ folders of an FMU."""
    import zipfile

    with zipfile.ZipFile(fmu) as z:
        return sorted({n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") >= 2})


def run_fmi_rs(case_dir, out_csv):
    subprocess.run([str(ROOT / "target" / "release" / "examples" / "cross_check_fmi_rs"), str(case_dir), str(out_csv)],
                   cwd=ROOT, check=True, stdout=subprocess.DEVNULL)


def validate(result_csv, ref_csv):
    """fmpy's cross-check tolerance check of one result against its reference (None: passes)."""
    from fmpy.cross_check import validate_result

    return validate_result(result=read_csv(result_csv), reference=read_csv(ref_csv), t_start=OPT["StartTime"], t_stop=OPT["StopTime"])


def largest_deviation(a_csv, b_csv):
    """The largest difference between two CSVs of the same names and times, as a share of each
    signal's range or magnitude in a, whichever is larger (a contact angle that stays within
    1e-12 of 20 degrees has no range to speak of): (share, name)."""
    a, b = read_csv(a_csv), read_csv(b_csv)
    assert a.dtype.names == b.dtype.names and a.shape == b.shape, "different names or rows"
    worst = (0.0, "")
    for n in a.dtype.names:
        finite = np.isfinite(a[n])
        if not np.array_equal(finite, np.isfinite(b[n])) or not np.array_equal(a[n][~finite], b[n][~finite], equal_nan=True):
            return (float("inf"), n)  # a NaN or infinity where the other has something else
        x, y = a[n][finite], b[n][finite]
        if x.size:
            scale = max(np.ptp(x), np.abs(x).max()) or 1.0
            worst = max(worst, (float(np.abs(x - y).max() / scale), n))
    return worst


def same_values(a_csv, b_csv):
    """True when two CSVs hold the same names and the same values bit for bit (text may differ)."""
    a, b = read_csv(a_csv), read_csv(b_csv)
    if a.dtype.names != b.dtype.names or a.shape != b.shape:
        return False
    return all(np.array_equal(a[n].view(np.uint64), b[n].view(np.uint64)) for n in a.dtype.names)


README = """# GearDyn {version}: cross-check case {case}

GearDyn is a dynamic model of a spur gear transmission with per-tooth profile deviations and a
tooth-face fault (13 DOF, FMI 2.0 Co-Simulation). This case runs with the FMU's default start
values, which are the case's; `resources/start_values.txt` in the FMU lists them.

Case start values:
{start}
Inputs: {inputs}
Outputs compared: {outputs}

Run it from StartTime to StopTime at StepSize ({opt}), apply `{case}_in.csv` where present (linear
interpolation, the value after the event where two rows share a time), and compare with
`{case}_ref.csv` by the cross-check tolerance rules.
"""

LICENSE = """GearDyn is licensed under either of the MIT license or the Apache License, Version 2.0, at your
option (SPDX: MIT OR Apache-2.0; the texts are LICENSE-MIT and LICENSE-APACHE of the GearDyn
repository). The test FMUs and reference results of this tree may be redistributed under the
same terms.
"""


def build_tree(out, update_references=False, quiet=False):
    """Build the whole tree; returns (fmu_count, result_count, problems) of validate_vendor_repo."""
    import fmpy
    from fmpy.cross_check.validate_vendor_repo import validate_repo

    say = (lambda *a: None) if quiet else print
    # Build once, then call the binaries: cargo would rebuild between differently featured targets.
    subprocess.run(["cargo", "build", "--release", "-q", "--example", "cross_check_fmi_rs"], cwd=ROOT, check=True)
    # The platforms GearDyn.fmu carries now (fmu-build --platforms), built again if out of date.
    main_fmu = ROOT / "target" / "fmu" / "GearDyn.fmu"
    built = ",".join(platforms_in(main_fmu)) if main_fmu.exists() else "linux64"
    subprocess.run(["cargo", "run", "--release", "-q", "-p", "fmu-build", "--", "--platforms", built], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL)
    set_b = json.loads(SET_B.read_text())
    if out.exists():
        shutil.rmtree(out)
    v = version()
    importers = {("FMPy", fmpy.__version__), ("fmi-rs", fmi_rs_version()), HARNESS}
    carried = platforms_in(main_fmu)
    others = [p for p in EMULATED if p in carried and c_harness.available(p) is None]
    work = out / ".work"
    work.mkdir(parents=True, exist_ok=True)
    for case, (start, inputs) in cases(set_b).items():
        case_dir = out / "fmus" / "2.0" / "cs" / "linux64" / "GearDyn" / v / case
        case_dir.mkdir(parents=True)
        fmu = case_dir / f"{case}.fmu"
        pack_case(fmu, start)
        (case_dir / f"{case}_ref.opt").write_text("".join(f"{k},{val!r}\n" for k, val in OPT.items()))
        if inputs is not None:
            names, rows = inputs
            write_csv(case_dir / f"{case}_in.csv", ["time"] + names, list(zip(*rows)))
        names, cols = run_fmpy(fmu, inputs)
        ref = case_dir / f"{case}_ref.csv"
        write_csv(ref, names, cols)
        (case_dir / "ReadMe.md").write_text(README.format(
            version=v, case=case, start="".join(f"- `{k}` = {value_text(x)}\n" for k, x in start.items()),
            inputs=", ".join(inputs[0]) if inputs else "none", outputs=", ".join(f"`{n}`" for n in OUTPUTS),
            opt=", ".join(f"{k} {val}" for k, val in OPT.items())))
        (case_dir / "LICENSE.txt").write_text(LICENSE)
        for importer, iv in sorted(importers):
            res_dir = out / "results" / "2.0" / "cs" / "linux64" / importer / iv / "GearDyn" / v / case
            res_dir.mkdir(parents=True)
            res = res_dir / f"{case}_out.csv"
            if importer == "FMPy":
                write_csv(res, *run_fmpy(fmu, inputs))
            elif importer == "fmi-rs":
                run_fmi_rs(case_dir, res)
            else:
                run_harness("linux64", case_dir, case, inputs, res, work)
            problem = validate(res, ref)
            (res_dir / ("passed" if problem is None else "failed")).write_text(problem or "")
            say(f"{case}: {importer} {iv}: {'passed' if problem is None else 'FAILED: ' + problem}")
        # FMI 3.0: the same case as an FMI 3.0 FMU (the same binary); fmpy's run of it must be the
        # bytes of its run of the 2.0 FMU.
        c3_dir = out / "fmus" / "3.0" / "cs" / "x86_64-linux" / "GearDyn" / v / case
        c3_dir.mkdir(parents=True)
        fmu3 = c3_dir / f"{case}.fmu"
        pack_case(fmu3, start, fmi3=True)
        for f in case_dir.iterdir():
            if f.suffix != ".fmu":
                shutil.copyfile(f, c3_dir / f.name)
        res_dir = out / "results" / "3.0" / "cs" / "x86_64-linux" / "FMPy" / fmpy.__version__ / "GearDyn" / v / case
        res_dir.mkdir(parents=True)
        res = res_dir / f"{case}_out.csv"
        write_csv(res, *run_fmpy(fmu3, inputs))
        problem = validate(res, c3_dir / f"{case}_ref.csv")
        fmpy2 = out / "results" / "2.0" / "cs" / "linux64" / "FMPy" / fmpy.__version__ / "GearDyn" / v / case / f"{case}_out.csv"
        if problem is None and res.read_bytes() != fmpy2.read_bytes():
            problem = f"the FMI 3.0 run differs from the FMI 2.0 run (largest deviation {largest_deviation(fmpy2, res)})"
        (res_dir / ("passed" if problem is None else "failed")).write_text(problem or "")
        say(f"{case}: FMPy {fmpy.__version__}, FMI 3.0: {'passed, byte-identical to FMI 2.0' if problem is None else 'FAILED: ' + problem}")
        for platform in others:
            # The same case FMU (every platform's binary in it) and reference, and the harness's
            # result on that platform, which must be linux64's bytes.
            p_dir = out / "fmus" / "2.0" / "cs" / platform / "GearDyn" / v / case
            shutil.copytree(case_dir, p_dir)
            res_dir = out / "results" / "2.0" / "cs" / platform / HARNESS[0] / HARNESS[1] / "GearDyn" / v / case
            res_dir.mkdir(parents=True)
            res = res_dir / f"{case}_out.csv"
            run_harness(platform, p_dir, case, inputs, res, work)
            linux = out / "results" / "2.0" / "cs" / "linux64" / HARNESS[0] / HARNESS[1] / "GearDyn" / v / case / f"{case}_out.csv"
            problem = validate(res, ref)
            if problem is None and res.read_bytes() != linux.read_bytes():
                problem = f"{platform}'s result differs from linux64's (largest deviation {largest_deviation(linux, res)})"
            (res_dir / ("passed" if problem is None else "failed")).write_text(problem or "")
            say(f"{case}: {HARNESS[0]} on {platform}: {'passed, byte-identical to linux64' if problem is None else 'FAILED: ' + problem}")
        if update_references:
            REFERENCE_DIR.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(ref, REFERENCE_DIR / ref.name)
    shutil.rmtree(work)
    fmu_count, result_count, problems = validate_repo(str(out))
    # validate_repo counts but skips platforms beyond FMI 2.0's names: its per-folder checks.
    from fmpy.cross_check.validate_vendor_repo import validate_cross_check_result, validate_test_fmu

    for d in sorted(out.glob("fmus/2.0/cs/aarch64-linux/*/*/*")):
        problems += validate_test_fmu(str(d))
    for d in sorted(out.glob("results/2.0/cs/aarch64-linux/*/*/*/*/*")):
        problems += validate_cross_check_result(str(d))
    sizes = {p.name: p.stat().st_size for p in out.rglob("*") if p.is_file() and p.suffix in (".fmu", ".csv")}
    say(f"validate_vendor_repo: {len(problems)} problems in {fmu_count} FMUs and {result_count} results; "
        f"largest .fmu {max(s for n, s in sizes.items() if n.endswith('.fmu')) / 1e6:.2f} MB, "
        f"largest CSV {max(s for n, s in sizes.items() if n.endswith('.csv')) / 1e6:.2f} MB")
    for p in problems:
        say("  " + p)
    return fmu_count, result_count, problems


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=str(ROOT / "target" / "cross-check"))
    ap.add_argument("--update-references", action="store_true", help="copy the new _ref.csv files to tests/reference/")
    args = ap.parse_args(argv)
    _, _, problems = build_tree(pathlib.Path(args.out), args.update_references)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
