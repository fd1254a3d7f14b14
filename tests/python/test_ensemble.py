"""Ensembles a researcher designs (docs/ensembles.md): a design on own gears gives a labelled
dataset whose members equal direct fmpy runs; a killed run resumes without losing or doubling a
member; bad designs are refused before anything runs."""
import os
import re
import signal
import subprocess
import sys
import time

import pytest
from conftest import ROOT

from geardyn import ensemble


def direct(fmu, values, step, steps, names, inputs=None, series=False):
    """Through fmpy's FMU2Slave: the run of `steps` communication steps of `step` s, with inputs
    {name: (times, values)} interpolated by numpy at each step's start. Returns each output
    after every step (with `series`) or after the last, as {name: list}."""
    import numpy as np
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(fmu)
    v = {x.name: x for x in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier="GearDyn", instanceName="direct")
    s.instantiate()
    s.setupExperiment(startTime=0.0, stopTime=steps * step)
    # An input series starts at its value at t = 0.
    values = values | {name: float(np.interp(0.0, tt, vv)) for name, (tt, vv) in (inputs or {}).items()}
    for name, value in values.items():
        t = v[name].type
        if t == "Real":
            s.setReal([v[name].valueReference], [float(value)])
        elif t == "Boolean":
            s.setBoolean([v[name].valueReference], [bool(value)])
        else:
            s.setInteger([v[name].valueReference], [int(value)])
    s.enterInitializationMode()
    s.exitInitializationMode()
    out = {n: [] for n in names}
    for k in range(steps):
        for name, (tt, vv) in (inputs or {}).items():
            s.setReal([v[name].valueReference], [float(np.interp(k * step, tt, vv))])
        s.doStep(k * step, step)
        if series or k == steps - 1:
            for n in names:
                out[n].append((s.getReal if v[n].type == "Real" else s.getInteger)([v[n].valueReference])[0])
    s.terminate()
    s.freeInstance()
    return out


OWN = (ROOT / "examples" / "designs" / "own_gears.toml").read_text()
CLI = [sys.executable, "-m", "geardyn.ensemble"]


def test_a_design_on_own_gears_gives_every_member_labelled_and_equal_to_a_direct_run(fmu_path, tmp_path):
    design = ensemble.Design(OWN, fmu_path)
    assert len(design.members) == 24
    ensemble.run(design, tmp_path / "ds", fmu_path, log=lambda _: None)
    ens = ensemble.open(tmp_path / "ds")
    m = ens.members
    assert len(m) == 24 and ens.complete() and m["key"].is_unique
    for label in ["gear.grade", "fault.diameter", "brake.torque", "seed", "sa.kurtosis", "sa.contact_fraction", "gear.inspected_grade", "guid"]:
        assert label in m.columns and m[label].notna().all(), label
    # Every combination of the levels, with each seed once; every member, recording or not,
    # averages exactly one hunting cycle (z_p = 23 revolutions), whatever its step.
    assert m.groupby(["gear.grade", "fault.diameter", "brake.torque"]).size().eq(3).all()
    assert (m["sa.revolutions"] == 23).all(), m["sa.revolutions"].value_counts()
    # Own gears: 23/41 teeth with steel-disc bodies, not set A's; classes follow the grade.
    assert (m["gear.inspected_grade"] == m["gear.grade"]).all()
    body = ensemble.steel_disc({"module": 2e-3, "face_width": 15e-3, "pinion.teeth": 23, "gear.teeth": 41, "pinion.bore_radius": 10e-3, "gear.bore_radius": 10e-3})
    assert design.members[0]["values"]["gear.mass"] == body["gear.mass"] and abs(body["gear.mass"] - 7850 * 3.14159265 * (0.041**2 - 0.01**2) * 0.015) < 1e-3
    # Each member equals a direct run through fmpy's own FMU2Slave with the same values and the
    # same communication steps, bit for bit (a grid other by an ulp would move the last bits).
    for member in design.members[::5]:
        ratio = member["step"] / 8e-6  # whole solver steps (to the ulps of the division)
        end = member["steps"] * member["step"]  # on the grid, at or just before the run's length
        assert member["stop"] - member["step"] < end <= member["stop"] and abs(ratio - round(ratio)) < 1e-9, ratio
        r = direct(fmu_path, member["values"], member["step"], member["steps"], ["sa.kurtosis", "sa.rms", "sa.fm4", "sa.revolutions"])
        row = m[m["member"] == member["member"]].iloc[0]
        assert (r["sa.kurtosis"][-1], r["sa.rms"][-1], r["sa.fm4"][-1]) == (row["sa.kurtosis"], row["sa.rms"], row["sa.fm4"])
        assert r["sa.revolutions"][-1] == 23  # one hunting cycle of the gears simulated: z_p revolutions
    # Reopened, the same frame; and a subset by factor.
    assert ensemble.open(tmp_path / "ds").members.equals(m)
    sub = ens.subset(**{"gear.grade": 6, "brake.torque": 40.0})
    assert len(sub.members) == 6 and (sub.members["gear.grade"] == 6).all()


def test_a_killed_run_resumes_without_losing_or_doubling_a_member(fmu_path, tmp_path):
    design = tmp_path / "d.toml"
    n = 96
    design.write_text('seeds = 24\n[factors]\n"fault.diameter" = [0.0, 3e-3]\n"gear.grade" = [7, 10]\n')
    out = tmp_path / "ds"
    p = subprocess.Popen(CLI + [str(design), "--out", str(out), "--batch", "1"], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         start_new_session=True)
    deadline = time.time() + 300
    while len(list((out / "chunks").glob("chunk-*.parquet"))) < 6 and time.time() < deadline:
        time.sleep(0.02)
    os.killpg(p.pid, signal.SIGKILL)  # the command and its Dask workers, mid-run
    p.wait()
    committed = len(ensemble.open(out).members)
    assert 6 <= committed < n, committed
    again = subprocess.run(CLI + [str(design), "--out", str(out)], cwd=ROOT, capture_output=True, text=True, check=True)
    assert f"{n} members ({committed} already done, {n - committed} to run)" in again.stdout, again.stdout
    resumed = ensemble.open(out).members
    assert len(resumed) == n and resumed["key"].is_unique
    # And it equals an uninterrupted run's, member for member.
    whole = tmp_path / "whole"
    ensemble.run(ensemble.Design(design.read_text(), fmu_path), whole, fmu_path, log=lambda _: None)
    cols = [c for c in resumed.columns if c != "wall_time"]
    assert resumed[cols].equals(ensemble.open(whole).members[cols])


@pytest.mark.parametrize("text,problem", [
    ('seeds = 2\n[factors]\n"gear.grd" = [7]\n', "gear.grd: no such variable"),
    ('seeds = 2\n[factors]\n"gear.grade" = [7, 13]\n', "gear.grade = 13 is out of range: allowed [1, 12]"),
    ('seeds = 2\n[factors]\n"fault.diameter" = ["big"]\n', "fault.diameter = 'big': allowed a finite number in [0.0, 0.1]"),
    ('seeds = 2\n[factors]\n"sa.rms" = [1.0]\n', "sa.rms = 1.0: sa.rms is an output, not a parameter or input"),
    ('seeds = 2\n[fixed]\n"gear.teeth" = 41\n', "gear.teeth change the gears, but not their bodies: give gear.mass"),
    ('seeds = [0, 0]\n', "are the same run: give each level once"),
    ('seeds = 2\n[factors]\n"profile_model" = ["paper", 2]\n', "are the same run"),
    ('seeds = 2\n[factors]\n"sa.settle_time" = [0.1, 0.5]\n', "sa.settle_time: give it as record.settle_time"),
    ('bodies = "steel-disc"\n[fixed]\n"module" = 1e-3\n', "pinion.bore_radius = 0.01: a steel-disc body needs it below the pitch radius"),
    ('bodies = "steel-disc"\n[fixed]\n"module" = 3e-3\n"pinion.mass" = 5.0\n', "derives pinion.mass: give them or derive them, not both"),
    ('[factors]\n"motor.speed" = [0.0]\n', "motor.speed = 0.0: a constant of at least 1 rad/s"),
    ('seeds = [true]\n', "seeds = [True]: allowed a count"),
    ('[factors]\n"fault.diameter" = [{time = [0.0, 1.0], value = [0.0, 1e-3]}]\n', "fault.diameter = {'time'"),
    ('[factors]\n"brake.torque" = [{time = [0.0, 1.0], value = [10.0, 1e9]}]\n', "value 1000000000.0 is out of range"),
    ('[factors]\n"brake.torque" = [{time = [1.0, 0.5], value = [10.0, 20.0]}]\n', "times must start at or after 0 and increase"),
    ('[factors]\n"motor.speed" = [{name = "run-up", time = [0.0, 1.0], value = [200.0, 250.0]}]\n', "motor.speed = run-up: a constant"),
    ('[record]\nsignals = {variables = ["nope"], rate = 1000.0}\n', "record.signals.variables: nope: no such variable"),
    ('[record]\nsignals = {variables = ["mesh.in_contact"]}\n', "mesh.in_contact is Boolean: only Real signals"),
    ('[record]\nsa = "yes"\n', "record.sa = 'yes': allowed true, false or a list of seeds"),
    ('set = ["A", "C"]\n', "set = ['A', 'C']: allowed"),
    ('[[members]]\n"seed" = 3\n', "seed: give the seeds as `seeds`, not in [[members]]"),
    ('[[members]]\n"gear.grade" = 10\n[[members]]\n"pinion.grade" = 10\n', "are the same run"),
    ('fixed = 3\n', "fixed: a table ([fixed]), not 3"),
    ('seeds = 2\n[record]\nsa = [7]\n', "record.sa: seed 7 is not among the design's seeds"),
    ('[record]\nsignals = {variables = ["mesh.force"], rate = 1e6}\n', "record.signals.rate = 1000000.0: allowed [1, 125000] Hz"),
    ('[fixed]\n"sensor.sample_rate" = 1e6\n[record]\nsa = true\n', "recording the SA needs a sample period of at least solver.step"),
    ('[factors]\n"brake.torque" = [{name = "s", time = [0.0], value = [10.0]}, {name = "s", time = [0.0], value = [20.0]}]\n',
     "brake.torque = s: two different time series share this name"),
])
def test_a_bad_design_is_refused_at_once_with_no_output(fmu_path, tmp_path, text, problem):
    t0 = time.perf_counter()
    with pytest.raises(ensemble.DesignError) as e:
        ensemble.Design(text, fmu_path)
    assert time.perf_counter() - t0 < 1.0
    assert problem in str(e.value), str(e.value)
    design = tmp_path / "bad.toml"
    design.write_text(text)
    r = subprocess.run(CLI + [str(design), "--out", str(tmp_path / "never")], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 2 and problem in r.stderr and not (tmp_path / "never").exists(), r.stderr
    assert "Traceback" not in r.stderr


def test_every_problem_is_named_once(fmu_path):
    with pytest.raises(ensemble.DesignError) as e:
        ensemble.Design('seeds = 0\n[factors]\n"gear.grade" = [0, 13]\n"nope" = [1]\n', fmu_path)
    assert len(e.value.problems) == 4, e.value.problems  # seeds, two levels, one name


def test_explicit_members_on_set_b_with_enumerations_by_name(fmu_path, tmp_path):
    text = ('set = "B"\nseeds = [3, 8]\n[record]\nsettle_time = 0.1\nrevolutions = 4\n'
            '[[members]]\n"profile_model" = "paper"\n"fault.diameter" = 3e-3\n'
            '[[members]]\n"profile_model" = "as_manufactured"\n"mesh.corner_contact" = false\n')
    design = ensemble.Design(text, fmu_path)
    assert [m["labels"]["seed"] for m in design.members] == [3, 8, 3, 8]
    assert design.members[0]["values"]["profile_model"] == 2 and design.members[0]["values"]["gear.teeth"] == 38
    ensemble.run(design, tmp_path / "ds", fmu_path, log=lambda _: None)
    m = ensemble.open(tmp_path / "ds").members
    assert list(m["seed"]) == [3, 8, 3, 8] and (m["sa.revolutions"] == 4).all()
    # The paper's DIN 7 gears inspect one class worse; as manufactured, as their grade.
    assert list(m["gear.inspected_grade"])[2:] == [7, 7] and all(g in (8, 9) for g in list(m["gear.inspected_grade"])[:2])
    # A second design into the same folder is refused: it holds another design's members.
    with pytest.raises(ensemble.DesignError, match="holds 4 members this design does not have"):
        ensemble.run(ensemble.Design(OWN, fmu_path), tmp_path / "ds", fmu_path, log=lambda _: None)


@pytest.mark.parametrize("path", sorted((ROOT / "examples" / "designs").glob("*.toml")), ids=lambda p: p.name)
def test_every_shipped_design_is_valid(fmu_path, path):
    d = ensemble.Design(path.read_text(), fmu_path, path.name)
    assert d.members and d.simulated_time() > 0


def test_a_member_the_fmu_refuses_reports_the_fmus_message_once(tmp_path):
    # Interference (12 pinion teeth) passes the ranges of the model description but not the
    # model's own check: the run says so with the FMU's words, once, and keeps what was done.
    design = tmp_path / "d.toml"
    design.write_text('seeds = 2\nbodies = "steel-disc"\n[factors]\n"pinion.teeth" = [17, 12]\n')
    r = subprocess.run(CLI + [str(design), "--out", str(tmp_path / "ds")], cwd=ROOT, capture_output=True, text=True)
    message = "pinion.teeth = 12 is out of range: allowed >= 16"
    assert r.returncode == 2 and r.stderr.count(message) == 1 and "Traceback" not in r.stderr, r.stderr
    assert re.search(r"member [23] \(pinion\.teeth = 12, seed = [01]\)", r.stderr), r.stderr
    assert len(ensemble.open(tmp_path / "ds").members) >= 1  # the probe member, committed


def test_a_design_may_grow_over_its_folder_but_not_change(fmu_path, tmp_path):
    small = 'seeds = 2\n[factors]\n"fault.diameter" = [0.0, 3e-3]\n'
    out = tmp_path / "ds"
    ensemble.run(ensemble.Design(small, fmu_path), out, fmu_path, log=lambda _: None)
    lines = []
    ensemble.run(ensemble.Design(small.replace("seeds = 2", "seeds = 3"), fmu_path), out, fmu_path, log=lines.append)
    assert "6 members (4 already done, 2 to run)" in lines[0] and ensemble.open(out).complete()
    with pytest.raises(ensemble.DesignError, match="holds 4 members this design does not have"):
        ensemble.run(ensemble.Design(small.replace("3e-3", "2e-3"), fmu_path), out, fmu_path, log=lambda _: None)


def test_two_runners_in_one_process_each_report_their_own_refusal(fmu_path, tmp_path):
    # fmpy's logger proxy calls one process-wide logger: each Runner takes it back before its run.
    from geardyn import study as ps

    a = ps.Runner((ROOT / "target" / "fmu" / "GearDyn.fmu").read_bytes())
    case = tmp_path / "Case.fmu"
    (tmp_path / "s.txt").write_text("seed = 3\n")
    subprocess.run([str(ROOT / "target" / "release" / "fmu-build"), "--case-fmu", str(case), "--start-values", str(tmp_path / "s.txt")],
                   check=True, capture_output=True)
    b = ps.Runner(case.read_bytes())
    for runner, teeth in [(a, 12), (b, 11), (a, 10)]:
        with pytest.raises(ValueError, match=f"pinion.teeth = {teeth} is out of range"):
            runner.start({"pinion.teeth": teeth}, 0.01)
    assert not a.errors and not b.errors


def test_recorded_waveforms_and_signals_come_back_and_agree_with_the_online_indicators(fmu_path, tmp_path):
    # One SA definition (docs/model.md §9): the waveform a member records is the FMU's own
    # average, so its indicators equal the online ones within 1e-9; the member's indicators do
    # not depend on what it records (its steps are whole solver steps); its signal window equals
    # a direct run's outputs at those times.
    import numpy as np

    import geardyn.diagnostics as gd

    text = ('seeds = 2\nset = ["A", "B"]\n[factors]\n"fault.diameter" = [0.0, 3e-3]\n'
            '[record]\nsettle_time = 0.1\nrevolutions = 3\nsa = [1]\n'
            'signals = {variables = ["vibration.acceleration_y", "mesh.force"], rate = 5000.0, start = 0.2, stop = 0.25}\n')
    design = ensemble.Design(text, fmu_path)
    ensemble.run(design, tmp_path / "ds", fmu_path, log=lambda _: None)
    ens = ensemble.open(tmp_path / "ds")
    m = ens.members
    assert len(m) == 8 and list(m["set"]) == ["A"] * 4 + ["B"] * 4
    for member in design.members:
        row = m[m["member"] == member["member"]].iloc[0]
        if member["labels"]["seed"] == 1:
            sa = ens.sa(member["member"])
            assert len(sa) == 1024
            z = member["values"].get("gear.teeth", 49)
            for k, v in gd.indicators(sa, z).items():
                assert row[f"sa.{k}"] == pytest.approx(v, rel=1e-9), k
        else:
            with pytest.raises(KeyError, match="no SA waveform recorded"):
                ens.sa(member["member"])
        w = ens.signals(member["member"])
        assert list(w.columns) == ["time", "vibration.acceleration_y", "mesh.force"]
        assert np.allclose(np.diff(w["time"]), 2e-4) and w["time"].iloc[0] >= 0.2 - 1e-12 and w["time"].iloc[-1] <= 0.25 + 1e-12
    # The recording member against the same values run for its indicators alone (20-odd steps).
    alone = ensemble.Design(text.replace("sa = [1]\n", "").split("signals")[0], fmu_path)
    ensemble.run(alone, tmp_path / "alone", fmu_path, log=lambda _: None)
    a = ensemble.open(tmp_path / "alone").members
    assert (m["sa.revolutions"] == 3).all() and (a["sa.revolutions"] == 3).all()
    for name in ["sa.rms", "sa.kurtosis", "sa.fm4", "sa.contact_fraction"]:
        assert np.array_equal(a[name], m[name]), name
    # The signal window against a direct fmpy run on the member's grid.
    member = design.members[5]
    r = direct(fmu_path, member["values"], member["step"], member["steps"], ["mesh.force"], series=True)
    t = (np.arange(member["steps"]) + 1) * member["step"]
    w = ens.signals(5)
    assert np.array_equal(np.interp(w["time"], t, r["mesh.force"]), w["mesh.force"])


def test_an_input_as_a_time_series_is_applied_and_labelled_by_name(fmu_path, tmp_path):
    import numpy as np

    ramp = {"time": [0.0, 0.15, 0.3], "value": [10.0, 10.0, 40.0]}
    text = ('seeds = 1\n[factors]\n"brake.torque" = [10.0, {name = "ramp", time = [0.0, 0.15, 0.3], value = [10.0, 10.0, 40.0]}]\n'
            '[record]\nsettle_time = 0.1\nrevolutions = 2\ninput_step = 1e-3\n')
    design = ensemble.Design(text, fmu_path)
    ensemble.run(design, tmp_path / "ds", fmu_path, log=lambda _: None)
    m = ensemble.open(tmp_path / "ds").members
    assert list(m["brake.torque"]) == ["10.0", "ramp"]
    member = design.members[1]
    assert member["step"] <= 1e-3
    # An input step below the solver's is the solver's: the design stands.
    fine = ensemble.Design(text.replace("input_step = 1e-3", "input_step = 1e-6"), fmu_path)
    assert fine.members[1]["step"] == 8e-6
    r = direct(fmu_path, {k: v for k, v in member["values"].items() if k != "brake.torque"}, member["step"], member["steps"],
               ["sa.rms"], inputs={"brake.torque": (ramp["time"], ramp["value"])})
    assert r["sa.rms"][-1] == m["sa.rms"][1]
    assert m["sa.rms"][1] != m["sa.rms"][0]  # the load rose within the averaging window
    assert np.isfinite(m["sa.rms"]).all()


def test_the_readme_s_classifier_example_runs_and_scores(fmu_path, tmp_path):
    # As the README shows it: the design, geardyn-ensemble, then examples/classifier.py.
    out = tmp_path / "classifier"
    subprocess.run(CLI + [str(ROOT / "examples" / "designs" / "classifier.toml"), "--out", str(out)], cwd=ROOT, check=True,
                   capture_output=True)
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "classifier.py"), str(out)], cwd=ROOT, capture_output=True, text=True,
                       check=True)
    assert "120 members; trained on 20 gear pairs, tested on 10" in r.stdout, r.stdout
    auc = float(re.search(r"ROC AUC (\S+)", r.stdout).group(1))
    # Better than chance on pairs it never saw.
    assert auc > 0.6, r.stdout


def test_a_grown_design_renumbers_its_members_and_finds_each_one_s_waveform(fmu_path, tmp_path):
    # Seeds are crossed innermost, so growing 2 -> 3 seeds shifts the numbers of the members
    # already run; the dataset is numbered by the design last run, and .sa(member) finds the
    # waveform of that member, not of the one that had its number before.
    import geardyn.diagnostics as gd

    small = 'seeds = 2\n[factors]\n"fault.diameter" = [0.0, 3e-3]\n[record]\nsettle_time = 0.1\nrevolutions = 2\nsa = true\n'
    out = tmp_path / "ds"
    ensemble.run(ensemble.Design(small, fmu_path), out, fmu_path, log=lambda _: None)
    grown = ensemble.Design(small.replace("seeds = 2", "seeds = 3"), fmu_path)
    ensemble.run(grown, out, fmu_path, log=lambda _: None)
    ens = ensemble.open(out)
    m = ens.members
    assert list(m["member"]) == list(range(6)) and list(m["key"]) == [x["key"] for x in grown.members]
    for _, row in m.iterrows():
        k = gd.indicators(ens.sa(row["member"]), 49)["kurtosis"]
        assert abs(k / row["sa.kurtosis"] - 1) < 1e-9, row["member"]
