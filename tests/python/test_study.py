"""The study's own logic: the detectability rule and the output files, on a small grid."""

import pytest

from geardyn import study as ps


def rows_with(values):
    return [{"set": "A", "grade": 10, "case": c, "kurtosis": v} for c, vs in values.items() for v in vs]


def test_detectable_is_the_smallest_fault_with_every_value_outside_the_healthy_range():
    rows = rows_with({"H": [3, 4, 5], "F1": [4, 6, 7], "F2": [6, 7, 8], "F3": [9, 9, 9]})
    assert ps.detectable(rows, "A", 10, "kurtosis") == "F2"
    assert ps.detectable(rows_with({"H": [3, 4, 5], "F1": [1, 2, 2.5]}), "A", 10, "kurtosis") == "F1"  # all below
    assert ps.detectable(rows_with({"H": [3, 4, 5], "F1": [3, 6, 7], "F2": [5, 9, 9]}), "A", 10, "kurtosis") == "none"


def test_the_study_writes_its_figures_and_table(tmp_path, fmu_path):
    ps.main(["--seeds", "2", "--out", str(tmp_path)])
    for name in ["runs.csv", "figure_sa.png", "figure_rms_kurtosis.png", "detectability.md", "detectability.csv"]:
        assert (tmp_path / name).stat().st_size > 0, name
    lines = (tmp_path / "runs.csv").read_text().splitlines()
    assert len(lines) == 1 + 3 * 2 * 2 * 6 * 2  # header + laws x profile models x sets x cases x seeds
    md = (tmp_path / "detectability.md").read_text()
    assert "GearDyn, linear, paper" in md and "GearDyn, unilateral, as_manufactured" in md
    assert "| B | 7 | kurtosis |" in md and "Contact fraction of the averaging window" in md
    header = lines[0].split(",")
    assert {"profile_model", "contact_fraction", "pinion_class", "gear_class"} <= set(header)
    # As manufactured, both gears classify as their grade; the paper's classify worse.
    rows = [dict(zip(header, line.split(","))) for line in lines[1:]]
    assert all(r["gear_class"] == r["grade"] for r in rows if r["profile_model"] == "as_manufactured")
    assert all(int(r["gear_class"]) > int(r["grade"]) for r in rows if r["profile_model"] == "paper")
    assert all(0.0 < float(r["contact_fraction"]) <= 1.0 for r in rows)


def test_the_runner_records_what_fmpy_s_own_calls_return_bit_for_bit(fmu_path):
    # Runner.run calls fmi2DoStep / fmi2GetReal / fmi2GetInteger through ctypes arrays built once;
    # the same calls through fmpy's wrappers, in the same order, must give the same numbers.
    import numpy as np

    r = ps.runner(fmu_path)
    start = ps.start_values("A", 10, 3e-3, 1)
    names = ["gear.angle", "vibration.acceleration_y", "mesh.pairs_in_contact", "mesh.force"]
    stop, steps = 0.02, 500
    got = r.run(start, stop, steps, names)
    s = r.slave
    r.start(start, stop)
    reals = [n for n in names if r.vars[n].type == "Real"]
    ints = [n for n in names if n not in reals]
    want = {n: np.empty(steps) for n in names}
    h = stop / steps
    for k in range(steps):
        s.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        for n, x in zip(reals, s.getReal([r.vars[n].valueReference for n in reals])):
            want[n][k] = x
        for n, x in zip(ints, s.getInteger([r.vars[n].valueReference for n in ints])):
            want[n][k] = x
    s.terminate()
    assert ints == ["mesh.pairs_in_contact"] and want["mesh.pairs_in_contact"].max() >= 1
    for n in names:
        assert got[n].tobytes() == want[n].tobytes(), n
    assert np.array_equal(got["time"], h * np.arange(1, steps + 1))


def test_the_runner_raises_when_a_step_fails(fmu_path):
    import pytest
    from fmpy.fmi1 import FMICallException

    # A stop time the run's steps pass: the FMU refuses the step past it with fmi2Error.
    r = ps.runner(fmu_path)
    r.start({}, 1e-3)
    r.calls.do_step(0.0, 1e-3)
    with pytest.raises(FMICallException, match="fmi2DoStep"):
        r.calls.do_step(1e-3, 1e-3)
    r.slave.reset()


def test_clopper_pearson_bands():
    from geardyn import diagnostics as gd

    # k = 0: the upper end solves (1 - p)^n = alpha / 2 in closed form; k = n mirrors it.
    lo, hi = gd.clopper_pearson(0, 30)
    assert lo == 0.0 and abs(hi - (1 - 0.025 ** (1 / 30))) < 1e-12
    lo, hi = gd.clopper_pearson(30, 30)
    assert hi == 1.0 and abs(lo - 0.025 ** (1 / 30)) < 1e-12
    # Half detected: symmetric about 0.5, and narrower with more runs.
    a, b = gd.clopper_pearson(15, 30), gd.clopper_pearson(50, 100)
    assert abs(a[0] + a[1] - 1) < 1e-12 and b[1] - b[0] < a[1] - a[0]
    assert gd.clopper_pearson(0, 0) == (0.0, 1.0)


def test_pod_counts_faulty_runs_above_the_healthy_quantile():
    rows = [{"set": "A", "grade": 10, "case": "H", "kurtosis": float(x)} for x in range(1, 21)]
    rows += [{"set": "A", "grade": 10, "case": "F1", "kurtosis": x} for x in [19.5, 21.0, 30.0, 2.0]]
    counts = ps.pod(rows, "A", 10, "kurtosis", far=0.05)
    # The 95 % quantile of 1..20 is 19.05: three of the four F1 runs lie above it.
    assert counts["F1"] == (3, 4) and counts["F2"] == (0, 0)


def test_the_shipped_paper_design_is_the_study_s_own():
    from conftest import ROOT

    assert ps.paper_design() == (ROOT / "examples" / "designs" / "paper.toml").read_text()


def test_the_study_analyses_any_design_file(tmp_path, fmu_path):
    # A design of one's own: set B at two loads, healthy and two fault sizes, SA of seed 1. The
    # load joins the variant's label; the cases are the design's diameters; the dataset is kept.
    design = tmp_path / "mine.toml"
    design.write_text('seeds = 3\nset = "B"\n[factors]\n"fault.diameter" = [0.0, 2.0e-3, 3.0e-3]\n"brake.torque" = [10.0, 30.0]\n'
                      '[record]\nsettle_time = 0.1\nrevolutions = 4\nsa = [1]\n')
    ps.main(["--design", str(design), "--out", str(tmp_path / "out"), "--indicator", "fm4"])
    out = tmp_path / "out"
    lines = (out / "runs.csv").read_text().splitlines()
    assert len(lines) == 1 + 3 * 2 * 3
    md = (out / "detectability.md").read_text()
    assert "GearDyn, unilateral, brake.torque = 10.0, as_manufactured" in md and "GearDyn, unilateral, brake.torque = 30.0, as_manufactured" in md
    assert "| B | 7 | fm4 |" in md and "| set | grade | variant | H | 2 mm | F3 |" in md
    assert (out / "figure_sa.png").stat().st_size > 0
    from geardyn import ensemble

    (dataset,) = out.glob("dataset-*")
    assert len(ensemble.open(dataset).members) == 18
    # Rerun with the design grown: its own dataset beside the first, no refusal.
    design.write_text(design.read_text().replace("seeds = 3", "seeds = 4"))
    ps.main(["--design", str(design), "--out", str(out)])
    assert len(list(out.glob("dataset-*"))) == 2 and len((out / "runs.csv").read_text().splitlines()) == 1 + 4 * 2 * 3


def test_bad_options_are_refused_before_any_cluster_starts(tmp_path, capsys):
    import time

    import pytest
    from conftest import ROOT

    own = ROOT / "examples" / "designs" / "own_gears.toml"
    faulty = tmp_path / "faulty.toml"
    faulty.write_text('[factors]\n"fault.diameter" = [3e-3]\n')

    for argv, message in [(["--grades", "13"], "gear.grade = 13 is out of range: allowed [1, 12]"),
                          (["--indicator", "kurt"], "--indicator kurt: one of rms, kurtosis"),
                          (["--grades", "7,x"], "--grades 7,x: comma-separated whole numbers"),
                          (["--design", str(own), "--seeds", "3"], "--seeds: a design file names its own levels"),
                          (["--design", str(faulty)], "needs fault.diameter = 0 and a fault"),
                          (["--design", str(tmp_path / "nope.toml")], "--design: [Errno 2]")]:
        t0 = time.perf_counter()
        with pytest.raises(SystemExit) as e:
            ps.main(argv + ["--out", str(tmp_path / "never")])
        assert e.value.code == 2 and time.perf_counter() - t0 < 2.0
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, err
        assert not (tmp_path / "never").exists()


def test_a_rig_variant_with_a_bad_value_passes_on_fmu_builds_message(tmp_path):
    import pytest

    from geardyn import rig

    with pytest.raises(ValueError, match=r"gear.grade = 13 is out of range: allowed \[1, 12\]"):
        rig.variant(tmp_path, "bad", {"gear.grade": 13})


def test_a_study_run_and_its_waveform_are_the_same_run(fmu_path):
    # run_case (about 20 communication steps) and sa_waveform (25 kHz) step on whole solver
    # steps, so the waveform behind figure_sa.png is the run whose indicators runs.csv holds.
    from geardyn import diagnostics as gd

    row = ps.run_case(fmu_path, "B", 7, "F3", 3e-3, 2)
    sa = ps.sa_waveform(fmu_path, "B", 7, 3e-3, 2)
    assert row["revolutions"] == 17  # z_p: one hunting cycle, not one more
    for k, v in gd.indicators(sa, 38).items():
        assert row[k] == pytest.approx(v, rel=1e-9), k
