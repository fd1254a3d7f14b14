"""GearDyn.fmu through fmpy: validation, simulation, physics, errors, call order, FMU state."""
import math
import pathlib

import numpy as np
import pytest
from conftest import Log, slave, vr
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

OMEGA = 2 * math.pi * 40
ZP, ZG = 17, 49


def test_validate_fmu_reports_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_default_experiment_gives_finite_outputs(fmu_path, md):
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    r = simulate_fmu(fmu_path, output=outputs)  # DefaultExperiment: 0..2 s at 25 kHz
    assert r["time"][-1] == pytest.approx(2.0)
    for name in outputs:
        assert np.all(np.isfinite(r[name].astype(float))), name
    assert np.std(r["vibration.acceleration_y"]) > 0


def test_set_b_start_values(fmu_path, set_b, md):
    r = simulate_fmu(fmu_path, stop_time=0.1, start_values=set_b, output=["contact_ratio", "gear.speed", "mesh.force"])
    assert r["contact_ratio"][-1] == pytest.approx(1.609, abs=1e-3)
    assert np.mean(r["gear.speed"][r["time"] > 0.05]) == pytest.approx(OMEGA * 17 / 38, rel=2e-3)
    a = simulate_fmu(fmu_path, stop_time=0.01, output=["contact_ratio"])
    assert a["contact_ratio"][-1] == pytest.approx(1.633, abs=1e-3)


def test_input_series_speed_ramp_and_torque_step(fmu_path):
    t = np.linspace(0, 1.2, 1201)
    speed = np.where(t < 0.3, OMEGA, np.where(t < 0.6, OMEGA * (1 + (t - 0.3) / 0.3 * 0.25), 1.25 * OMEGA))
    torque = np.where(t < 0.8, 10.0, 30.0)
    inp = np.array(list(zip(t, speed, torque)), dtype=[("time", float), ("motor.speed", float), ("brake.torque", float)])
    r = simulate_fmu(fmu_path, stop_time=1.2, output_interval=4e-5, input=inp, output=["gear.speed", "mesh.force", "motor.torque"])
    tt = r["time"]
    rbg = 2.5e-3 * ZG / 2 * math.cos(math.radians(20))
    # The gear follows the ramp on average; then the new speed.
    mid = (tt > 0.42) & (tt < 0.48)
    assert np.mean(r["gear.speed"][mid]) == pytest.approx(OMEGA * (1 + 0.15 / 0.3 * 0.25) * ZP / ZG, rel=5e-3)
    assert np.mean(r["gear.speed"][(tt > 0.65) & (tt < 0.8)]) == pytest.approx(1.25 * OMEGA * ZP / ZG, rel=2e-3)
    # The mesh carries the new torque after the step.
    assert np.mean(r["mesh.force"][(tt > 1.0)]) * rbg == pytest.approx(30.0, rel=0.03)
    assert np.mean(r["mesh.force"][(tt > 0.65) & (tt < 0.8)]) * rbg == pytest.approx(10.0, rel=0.03)


def test_physics_through_the_fmu(fmu_path):
    r = simulate_fmu(fmu_path, stop_time=1.5, output_interval=4e-5, output=["mesh.force", "gear.speed", "pinion.speed", "brake.torque", "gear.angle"])
    s = r["time"] > 0.3
    rbg = 2.5e-3 * ZG / 2 * math.cos(math.radians(20))
    assert np.mean(r["mesh.force"][s]) * rbg == pytest.approx(np.mean(r["brake.torque"][s]), rel=0.01)
    assert np.mean(r["gear.speed"][s] / r["pinion.speed"][s]) == pytest.approx(ZP / ZG, rel=1e-3)
    # Over whole time the accumulated angle gives the exact mean speed ratio.
    a, t = r["gear.angle"][s], r["time"][s]
    assert (a[-1] - a[0]) / (t[-1] - t[0]) == pytest.approx(OMEGA * ZP / ZG, rel=1e-4)


@pytest.mark.parametrize(
    "start, name",
    [
        ({"module": -1.0}, "module"),
        ({"pinion.grade": 13}, "pinion.grade"),
        ({"pinion.teeth": 3}, "pinion.teeth"),
        ({"fault.diameter": 9e-3}, "fault.diameter"),
        ({"solver.step": 0.0}, "solver.step"),
        ({"solver.step": -1e-6}, "solver.step"),
        ({"pinion.teeth": 12}, "pinion.teeth"),
    ],
)
def test_bad_start_values_raise_and_the_log_names_the_variable(fmu_path, start, name):
    log = Log()
    with pytest.raises(FMICallException):
        simulate_fmu(fmu_path, stop_time=0.01, start_values=start, logger=log)
    errors = [m for s, c, m in log.lines if s == 3]
    assert errors, log.lines
    assert any(name in m and ("allowed" in m) for m in errors), errors


def test_illegal_call_orders_return_errors_and_do_not_crash(md, unzipdir):
    s, log = slave(md, unzipdir)
    with pytest.raises(FMICallException):
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-4)  # before initialisation
    with pytest.raises(FMICallException):
        s.exitInitializationMode()  # before entering it
    assert "illegal call sequence" in log.text()
    s.setupExperiment(startTime=0.0, stopTime=0.01)
    s.enterInitializationMode()
    with pytest.raises(FMICallException):
        s.setReal([vr(md, "mesh.force")], [1.0])  # an output
    with pytest.raises(FMICallException):
        s.setupExperiment(startTime=0.0)  # only before initialisation
    s.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.setReal([vr(md, "module")], [3e-3])  # fixed parameter after initialisation
    assert "fixed parameter" in log.text()
    with pytest.raises(FMICallException):
        s.doStep(currentCommunicationPoint=0.5, communicationStepSize=1e-4)  # wrong time
    with pytest.raises(FMICallException):
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.0)  # h <= 0
    with pytest.raises(FMICallException):
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.02)  # past stopTime
    with pytest.raises(FMICallException):
        s.getReal([99999])  # unknown value reference
    with pytest.raises(FMICallException):
        s.getInteger([vr(md, "module")])  # a Real through the Integer getter
    # Still usable after every refusal.
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    assert s.getReal([vr(md, "gear.speed")])[0] == pytest.approx(OMEGA * ZP / ZG, rel=0.05)
    s.terminate()
    with pytest.raises(FMICallException):
        s.doStep(currentCommunicationPoint=1e-3, communicationStepSize=1e-3)  # after terminate
    s.reset()
    assert s.getReal  # reset leaves it instantiated: initialise again
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    s.terminate()
    s.freeInstance()


def test_out_of_range_set_is_refused_and_the_instance_stays_usable(md, unzipdir):
    s, log = slave(md, unzipdir)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    with pytest.raises(FMICallException):
        s.setInteger([vr(md, "gear.grade")], [0])
    msg = log.text()
    assert "gear.grade = 0 is out of range: allowed [1, 12]" in msg, msg
    with pytest.raises(FMICallException):
        s.setInteger([vr(md, "mesh.contact_model")], [7])
    s.setInteger([vr(md, "gear.grade")], [7])
    s.exitInitializationMode()
    assert s.getReal([vr(md, "gear.f_Ha")])[0] == pytest.approx(9e-6)
    s.terminate()
    s.freeInstance()


def run_steps(s, md, t0, n, h=4e-5):
    out = []
    vrs = [vr(md, "vibration.acceleration_y"), vr(md, "mesh.force"), vr(md, "gear.angle")]
    t = t0
    for _ in range(n):
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
        out.append(s.getReal(vrs))
    return np.array(out), t


def initialised(md, unzipdir, name, seed=0, fault=3e-3):
    s, log = slave(md, unzipdir, name)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setInteger([vr(md, "seed")], [seed])
    s.setReal([vr(md, "fault.diameter")], [fault])
    s.exitInitializationMode()
    return s


def test_fmu_state_round_trip_resumes_bit_exactly(md, unzipdir):
    s = initialised(md, unzipdir, "a")
    _, t = run_steps(s, md, 0.0, 500)
    state = s.getFMUstate()
    reference, _ = run_steps(s, md, t, 500)
    s.setFMUstate(state)
    again, _ = run_steps(s, md, t, 500)
    assert np.array_equal(reference, again)
    # By value: serialise, free, deserialise into another instance.
    data = s.serializeFMUstate(state)
    assert data[:8] == b"GDFMUST\x00"
    s.freeFMUstate(state)
    other = initialised(md, unzipdir, "b", seed=9, fault=0.0)  # other parameters: replaced by the state's
    restored = other.deSerializeFMUstate(data)
    other.setFMUstate(restored)
    third, _ = run_steps(other, md, t, 500)
    assert np.array_equal(reference, third)
    other.freeFMUstate(restored)
    for x in (s, other):
        x.terminate()
        x.freeInstance()


def test_a_state_taken_while_averaging_restores_the_sensor_and_the_average_bit_exactly(md, unzipdir):
    # As a master rolls back: get the state mid-average, step, set it, step again; and by value
    # into another instance. The sensor's latest sample, the average and its indicators resume
    # to the bit, and a revolution completes in the replayed interval.
    names = ["sensor.time", "sensor.angle", "sensor.acceleration", "sa.rms", "sa.kurtosis", "sa.fm4", "sa.contact_fraction"]
    vrs = [vr(md, n) for n in names]
    rev = vr(md, "sa.revolutions")

    def start(name):
        s, _ = slave(md, unzipdir, name)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([vr(md, "sa.settle_time"), vr(md, "fault.diameter")], [0.02, 3e-3])
        s.exitInitializationMode()
        return s

    def steps(s, t, n, h=3e-5):  # 30 us: the sensor's instants fall inside the solver's steps
        out, revs = [], []
        for _ in range(n):
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
            out.append(s.getReal(vrs))
            revs.append(s.getInteger([rev])[0])
        return np.array(out), revs, t

    s = start("a")
    _, revs, t = steps(s, 0.0, 6000)
    assert revs[-1] >= 1
    state = s.getFMUstate()
    reference, revs, _ = steps(s, t, 3000)
    assert revs[-1] > revs[0], "a revolution completes in the replayed interval"
    s.setFMUstate(state)
    again, _, _ = steps(s, t, 3000)
    assert np.array_equal(reference, again)
    data = s.serializeFMUstate(state)
    other = start("b")
    restored = other.deSerializeFMUstate(data)
    other.setFMUstate(restored)
    third, _, _ = steps(other, t, 3000)
    assert np.array_equal(reference, third)
    for x, st in ((s, state), (other, restored)):
        x.freeFMUstate(st)
        x.terminate()
        x.freeInstance()


def test_two_instances_in_one_process_do_not_interfere(md, unzipdir):
    alone_a, _ = run_steps(initialised(md, unzipdir, "alone_a", seed=1), md, 0.0, 400)
    alone_b, _ = run_steps(initialised(md, unzipdir, "alone_b", seed=2, fault=0.0), md, 0.0, 400)
    a = initialised(md, unzipdir, "a", seed=1)
    b = initialised(md, unzipdir, "b", seed=2, fault=0.0)
    ra, rb, t = [], [], 0.0
    for _ in range(400):
        x, _ = run_steps(a, md, t, 1)
        y, _ = run_steps(b, md, t, 1)
        ra.append(x[0])
        rb.append(y[0])
        t += 4e-5
    assert np.array_equal(np.array(ra), alone_a)
    assert np.array_equal(np.array(rb), alone_b)
    assert not np.array_equal(alone_a, alone_b)


def test_fmu_matches_itself_bit_for_bit_across_runs(fmu_path):
    runs = [simulate_fmu(fmu_path, stop_time=0.05, output=["vibration.acceleration_y", "mesh.contact_angle"]) for _ in range(2)]
    assert np.array_equal(runs[0]["vibration.acceleration_y"], runs[1]["vibration.acceleration_y"])
    assert np.array_equal(runs[0]["mesh.contact_angle"], runs[1]["mesh.contact_angle"])


def test_reset_restores_every_start_value(md, unzipdir):
    fresh = initialised(md, unzipdir, "fresh", seed=0, fault=0.0)
    expected, _ = run_steps(fresh, md, 0.0, 200)
    s = initialised(md, unzipdir, "changed", seed=5, fault=3e-3)
    s.setReal([vr(md, "brake.torque")], [25.0])
    run_steps(s, md, 0.0, 100)
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    assert s.getReal([vr(md, "fault.diameter"), vr(md, "brake.torque")]) == [0.0, 10.0]
    assert s.getInteger([vr(md, "seed")]) == [0]
    again, _ = run_steps(s, md, 0.0, 200)
    assert np.array_equal(expected, again)


def test_an_average_too_coarse_for_the_mesh_harmonic_is_refused_with_its_bound(fmu_path):
    # FM0 and the difference signal are built on the mesh harmonic: the SA needs at least two
    # points per mesh period (2 x 49 for set A's gear). Below, a clear refusal at initialisation
    # instead of a -inf sa.fm0 with fmi2OK.
    from geardyn import study as ps

    runner = ps.Runner(pathlib.Path(fmu_path).read_bytes())
    with pytest.raises(ValueError, match=r"sa.points_per_revolution = 64 is out of range: allowed >= 98 \(2 x gear.teeth\)"):
        runner.start({"sa.points_per_revolution": 64}, 0.01)
    runner.start({"sa.points_per_revolution": 98}, 0.01)  # the bound itself runs
