"""The cross-check kit (scripts/cross_check.py): the vendor tree passes fmpy's validator, three
independent importers pass against the references and agree bit for bit, win64 and aarch64-linux
give linux64's bytes, the references equal the committed ones byte for byte, and the guards
bite."""
import filecmp
import pathlib
import shutil
import sys
import zipfile

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import cross_check as xc  # noqa: E402

CASES = ["SetA_Healthy", "SetA_F3", "SetB_F1", "SetB_SpeedRampTorqueStep", "SetA_Linear_F3"]


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    out = tmp_path_factory.mktemp("cross-check")
    fmus, results, problems = xc.build_tree(out, quiet=True)
    return out, fmus, results, problems


def case_dir(out, case):
    return out / "fmus" / "2.0" / "cs" / "linux64" / "GearDyn" / xc.version() / case


def result_dirs(out, case):
    return sorted(out.glob(f"results/2.0/cs/linux64/*/*/GearDyn/{xc.version()}/{case}"))


def test_the_tree_passes_validate_vendor_repo(tree):
    out, fmus, results, problems = tree
    assert problems == []
    # linux64's cases with three importers, each emulated platform's with the C harness, and the
    # FMI 3.0 cases with fmpy.
    assert (fmus, results) == (len(CASES) * (2 + len(xc.EMULATED)), len(CASES) * (4 + len(xc.EMULATED)))
    for case in CASES:
        d = case_dir(out, case)
        for name in [f"{case}.fmu", f"{case}_ref.opt", f"{case}_ref.csv", "ReadMe.md", "LICENSE.txt"]:
            assert (d / name).is_file(), name
        assert (d / f"{case}.fmu").stat().st_size < 10e6 and (d / f"{case}_ref.csv").stat().st_size < 1e6
    assert (case_dir(out, "SetB_SpeedRampTorqueStep") / "SetB_SpeedRampTorqueStep_in.csv").is_file()


@pytest.mark.parametrize("case", CASES)
def test_the_three_importers_pass_and_agree_bit_for_bit(tree, case):
    out = tree[0]
    dirs = result_dirs(out, case)
    assert [d.parts[-5] for d in dirs] == ["C-harness", "FMPy", "fmi-rs"]
    ref = case_dir(out, case) / f"{case}_ref.csv"
    for d in dirs:
        assert (d / "passed").is_file(), (d / "failed").read_text() if (d / "failed").exists() else d
        assert xc.validate(d / f"{case}_out.csv", ref) is None
    harness_out, fmpy_out, fmi_rs_out = (d / f"{case}_out.csv" for d in dirs)
    assert xc.same_values(fmpy_out, fmi_rs_out), f"{case}: fmpy and fmi-rs differ"
    # The C harness reads the case's own files (_ref.opt, _in.csv) and steps as fmpy does.
    assert xc.same_values(fmpy_out, harness_out), f"{case}: fmpy and the C harness differ"


@pytest.mark.parametrize("case", CASES)
def test_the_fmi3_case_runs_as_the_fmi2_case_byte_for_byte(tree, case):
    out = tree[0]
    d3 = out / "fmus" / "3.0" / "cs" / "x86_64-linux" / "GearDyn" / xc.version() / case
    with zipfile.ZipFile(d3 / f"{case}.fmu") as z:
        assert 'fmiVersion="3.0"' in z.read("modelDescription.xml").decode()
        assert "binaries/x86_64-linux/GearDyn.so" in z.namelist()
    [res] = sorted(out.glob(f"results/3.0/cs/x86_64-linux/FMPy/*/GearDyn/{xc.version()}/{case}"))
    assert (res / "passed").is_file(), (res / "failed").read_text() if (res / "failed").exists() else res
    fmpy2 = next(d for d in result_dirs(out, case) if d.parts[-5] == "FMPy")
    assert (res / f"{case}_out.csv").read_bytes() == (fmpy2 / f"{case}_out.csv").read_bytes()


def test_the_c_harness_steps_as_fmpy_does_around_an_input_event_between_output_points(tree, tmp_path):
    # The torque step half an output interval after 0.1 s: fmpy makes the event a communication
    # point of its own and keeps the next regular point, and so must the harness.
    case = "SetB_SpeedRampTorqueStep"
    d = tmp_path / case
    shutil.copytree(case_dir(tree[0], case), d)
    names, rows = xc._speed_ramp_torque_step()
    event = 0.1 + 0.5 * xc.OPT["StepSize"]
    rows = [(event if r[0] == 0.1 else r[0],) + tuple(r[1:]) for r in rows]
    xc.write_csv(d / f"{case}_in.csv", ["time"] + names, list(zip(*rows)))
    fmpy_names, cols = xc.run_fmpy(d / f"{case}.fmu", (names, rows))
    xc.write_csv(tmp_path / "fmpy.csv", fmpy_names, cols)
    xc.run_harness("linux64", d, case, (names, rows), tmp_path / "harness.csv", tmp_path)
    assert len(cols[0]) == 1602 and event in list(cols[0])
    assert xc.same_values(tmp_path / "fmpy.csv", tmp_path / "harness.csv")


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("platform", xc.EMULATED)
def test_every_platform_gives_linux64s_bytes(tree, case, platform):
    # win64 under Wine, aarch64-linux under qemu-user: the C harness's _out.csv of the same case
    # is linux64's, byte for byte (17 significant digits name every double).
    out = tree[0]
    assert (out / "fmus" / "2.0" / "cs" / platform / "GearDyn" / xc.version() / case / f"{case}.fmu").is_file(), (
        f"no {platform} case: target/fmu/GearDyn.fmu must carry binaries/{platform} (fmu-build --platforms all; scripts/setup.sh --cross)")
    res = out / "results" / "2.0" / "cs" / platform / xc.HARNESS[0] / xc.HARNESS[1] / "GearDyn" / xc.version() / case
    linux = out / "results" / "2.0" / "cs" / "linux64" / xc.HARNESS[0] / xc.HARNESS[1] / "GearDyn" / xc.version() / case
    assert (res / "passed").is_file(), (res / "failed").read_text() if (res / "failed").exists() else res
    assert (res / f"{case}_out.csv").read_bytes() == (linux / f"{case}_out.csv").read_bytes()


@pytest.mark.parametrize("case", CASES)
def test_references_equal_the_committed_ones_byte_for_byte(tree, case):
    fresh = case_dir(tree[0], case) / f"{case}_ref.csv"
    committed = xc.REFERENCE_DIR / f"{case}_ref.csv"
    assert filecmp.cmp(fresh, committed, shallow=False), (
        f"{case}: the current build no longer reproduces tests/reference/{case}_ref.csv. After an intended change "
        "of behaviour, run `.venv/bin/python scripts/cross_check.py --update-references` and say why in the commit.")
    # And the cross-check tolerance check, the guard a user on another machine or compiler runs.
    assert xc.validate(fresh, committed) is None


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("release", sorted(xc.LEGACY))
def test_earlier_releases_references_are_reproduced_with_their_solver_settings(tree, case, release, tmp_path):
    # 0.1.0 stepped at second order with 2.5 us: its settings (xc.LEGACY: that step and order,
    # the paper's profile model, the point-value average, every event split) give its references
    # back, so a regression suite pinned to it keeps passing. Up to 0.4.0 byte for byte; 0.5.0's
    # own maths (src/maths.rs) and 0.7.0's build of the drawn gears' tables each moved the last
    # bits, so now every release's to LEGACY_TOLERANCE.
    fresh = xc.legacy_reference(case, release, tmp_path)
    committed = xc.REFERENCE_DIR / release / f"{case}_ref.csv"
    share, name = xc.largest_deviation(committed, fresh)
    assert share < xc.LEGACY_TOLERANCE, f"{case}: {release}'s reference is no longer reproduced with {xc.LEGACY[release]}: {name} off by {share:.2e} of its scale"
    assert xc.validate(fresh, committed) is None
    # And where a release's settings are not the defaults, the current default is another
    # trajectory: the settings are what reproduces them. The linear law has no contact events,
    # so where a release's one setting is to split every event found (0.4.0, 0.5.0), its linear
    # case is the default's, as that release's maths left it; 0.6.0's settings are the defaults.
    default = xc.largest_deviation(committed, case_dir(tree[0], case) / f"{case}_ref.csv")[0]
    if xc.LEGACY[release] == {} or (xc.LEGACY[release] == xc.EVERY_EVENT and "Linear" in case):
        assert default < xc.LEGACY_TOLERANCE, f"{case}: the default no longer gives {release}'s case ({default:.2e})"
    else:
        assert default > 1e3 * xc.LEGACY_TOLERANCE


def test_the_guards_bite(tmp_path):
    committed = xc.REFERENCE_DIR / "SetA_F3_ref.csv"
    ref = xc.read_csv(committed)
    names = list(ref.dtype.names)
    cols = [ref[n].copy() for n in names]
    # One value changed by 1e-9 relative: the byte-for-byte guard fails, the tolerance check does not.
    nudged = [c.copy() for c in cols]
    k = names.index("mesh.force")
    nudged[k][800] *= 1 + 1e-9
    a = tmp_path / "nudged.csv"
    xc.write_csv(a, names, nudged)
    assert not filecmp.cmp(a, committed, shallow=False)
    assert xc.validate(a, committed) is None
    # One whole signal scaled by 1.1: the tolerance check fails. (One changed sample alone would
    # not: fmpy's check counts outliers.) Its band is 10 % of a signal's range widened over 21
    # samples, so an oscillating acceleration scaled by 1.1 still passes it (README): there only
    # the byte-for-byte guard bites.
    # sa.rms steps from 0 to its value at the first whole revolution, so the band is 10 % of that
    # value: a quarter more fails, as does a contact angle 10 % off (its range is small).
    for name, factor in [("sa.rms", 1.25), ("mesh.contact_angle", 1.1)]:
        scaled = [c.copy() for c in cols]
        k = names.index(name)
        scaled[k] = scaled[k] * factor
        b = tmp_path / "scaled.csv"
        xc.write_csv(b, names, scaled)
        problem = xc.validate(b, committed)
        assert problem is not None and name in problem, problem
    loose = [c.copy() for c in cols]
    k = names.index("vibration.acceleration_y")
    loose[k] = loose[k] * 1.1
    d = tmp_path / "loose.csv"
    xc.write_csv(d, names, loose)
    assert xc.validate(d, committed) is None and not filecmp.cmp(d, committed, shallow=False)
    spiked = [c.copy() for c in cols]
    spiked[k][800] *= 1.1
    c = tmp_path / "spiked.csv"
    xc.write_csv(c, names, spiked)
    assert xc.validate(c, committed) is None


def test_a_case_fmu_runs_with_its_own_defaults_and_reset_restores_them(tree, tmp_path):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    fmu = case_dir(tree[0], "SetA_F3") / "SetA_F3.fmu"
    md = read_model_description(str(fmu))
    start = {v.name: v.start for v in md.modelVariables}
    assert float(start["fault.diameter"]) == 3e-3 and float(start["sa.settle_time"]) == 0.02
    # The same binary as GearDyn.fmu, and the same GUID: start values are not part of it.
    main = ROOT / "target" / "fmu" / "GearDyn.fmu"
    with zipfile.ZipFile(fmu) as a, zipfile.ZipFile(main) as b:
        assert a.read("binaries/linux64/GearDyn.so") == b.read("binaries/linux64/GearDyn.so")
    assert md.guid == read_model_description(str(main)).guid
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)), modelIdentifier="GearDyn", instanceName="case")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    assert s.getReal([vr["fault.diameter"]]) == [3e-3]
    s.setReal([vr["fault.diameter"]], [0.0])
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    assert s.getReal([vr["fault.diameter"]]) == [3e-3]
    s.freeInstance()
    # The faulty case's reference shows the fault; the healthy one keeps alpha.
    f3 = xc.read_csv(xc.REFERENCE_DIR / "SetA_F3_ref.csv")["fault.contact_angle"]
    healthy = xc.read_csv(xc.REFERENCE_DIR / "SetA_Healthy_ref.csv")["fault.contact_angle"]
    assert np.ptp(f3) > 0.1 and np.ptp(healthy) == 0.0


def test_a_bad_start_value_file_is_refused_at_instantiation(tree, tmp_path):
    from conftest import Log, callbacks
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    fmu = case_dir(tree[0], "SetA_F3") / "SetA_F3.fmu"
    md = read_model_description(str(fmu))
    unzipped = pathlib.Path(extract(str(fmu)))
    (unzipped / "resources" / "start_values.txt").write_text("gear.grade = 0\n")
    log = Log()
    s = FMU2Slave(guid=md.guid, unzipDirectory=str(unzipped), modelIdentifier="GearDyn", instanceName="bad")
    with pytest.raises(Exception, match="Failed to instantiate"):
        s.instantiate(callbacks=callbacks(log))
    assert "gear.grade = 0 is out of range" in log.text() and "start_values.txt line 1" in log.text(), log.text()
    shutil.rmtree(unzipped, ignore_errors=True)


@pytest.mark.parametrize("case", CASES)
def test_fmutool_finds_no_error_in_a_case_fmu(tree, case):
    import subprocess

    tool = pathlib.Path(sys.executable).parent / "fmutool"
    fmu = case_dir(tree[0], case) / f"{case}.fmu"
    out = subprocess.run([str(tool), "-input", str(fmu), "-check"], capture_output=True, text=True, timeout=300)
    text = out.stdout + out.stderr
    assert "No semantic error" in text and "compliant with FMI-2.0" in text, text
