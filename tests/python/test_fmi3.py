"""The FMI 3.0 FMUs (GearDyn3.fmu, Motor3.fmu, Brake3.fmu: the same binaries as the 2.0 ones):
two checkers accept them, a run equals the 2.0 run bit for bit, sa.waveform is the Python average
of the sensor's samples, and the 3.0 state machine, FMU states and crafted bytes behave as the
standard says. The cross-check tree's 3.0 cases are in test_cross_check.py, fmi-rs's 3.0 import
in tests/fmu_import.rs."""
import pathlib
import threading

import fmpy
import numpy as np
import pytest
import xmlschema
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave, fmi3LogMessageCallback
from fmpy.validation import validate_fmu

import geardyn.diagnostics as gd

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMUS = ROOT / "target" / "fmu"
MODELS = ["GearDyn", "Motor", "Brake"]
SCHEMA = pathlib.Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3ModelDescription.xsd"

# The fixtures fmu3, md3 and unzip3 (GearDyn3.fmu) and vr are conftest.py's, beside the 2.0 ones.
from conftest import vr  # noqa: E402


@pytest.mark.parametrize("model", MODELS)
def test_fmpy_validation_accepts_every_fmi3_fmu(model):
    assert validate_fmu(str(FMUS / f"{model}3.fmu")) == []


@pytest.mark.parametrize("model", MODELS)
def test_the_fmi3_schema_through_xmlschema_accepts_every_description_and_refuses_a_broken_one(model):
    # A second, independent checker: the standard's XSD through xmlschema (fmpy's validation
    # uses lxml).
    import zipfile

    schema = xmlschema.XMLSchema(str(SCHEMA))
    xml = zipfile.ZipFile(FMUS / f"{model}3.fmu").read("modelDescription.xml").decode()
    schema.validate(xml)
    with pytest.raises(xmlschema.XMLSchemaValidationError):
        schema.validate(xml.replace('causality="output"', 'causality="outgoing"', 1))


def test_the_checked_in_fmi3_description_is_the_packed_one(fmu3):
    import zipfile

    packed = zipfile.ZipFile(fmu3).read("modelDescription.xml").decode()
    assert packed == (ROOT / "modelDescription" / "fmi3" / "modelDescription.xml").read_text()


def test_the_interface_declares_arrays_a_structural_size_and_time(md3):
    v = {x.name: x for x in md3.modelVariables}
    assert v["time"].causality == "independent"
    assert v["sa.points_per_revolution"].causality == "structuralParameter" and v["sa.points_per_revolution"].type == "UInt64"
    assert [d.variable.name for d in v["sa.waveform"].dimensions] == ["sa.points_per_revolution"]
    for name in ["pinion.bearing_force", "gear.bearing_force", "pinion.acceleration", "gear.acceleration", "vibration.acceleration"]:
        assert [int(d.start) for d in v[name].dimensions] == [3], name
        assert f"{name}_x" in v, "the scalars stay beside the vector"
    unit = lambda x: x.unit or x.declaredType.unit  # noqa: E731 (units come with the declared type)
    assert unit(v["vibration.acceleration"]) == "m/s2" and unit(v["pinion.bearing_force"]) == "N"


RUN = {"fault.diameter": 2.5e-3, "sa.settle_time": 0.05}
OUT = ["vibration.acceleration_y", "mesh.force", "sa.rms", "sa.kurtosis", "sa.revolutions", "gear.angle"]


def test_a_run_through_fmpy_equals_the_fmi2_run_bit_for_bit_and_the_vectors_are_their_scalars(fmu3):
    speed = np.array([(0.0, 2 * np.pi * 40, 10.0), (0.1, 2 * np.pi * 40, 10.0), (0.1, 2 * np.pi * 42, 20.0), (0.2, 2 * np.pi * 42, 20.0)],
                     dtype=[("time", np.float64), ("motor.speed", np.float64), ("brake.torque", np.float64)])
    kw = dict(stop_time=0.2, output_interval=1e-4, start_values=RUN, input=speed)
    r2 = simulate_fmu(str(FMUS / "GearDyn.fmu"), output=OUT + ["pinion.bearing_force_x", "pinion.bearing_force_y", "pinion.bearing_force_z"], **kw)
    r3 = simulate_fmu(fmu3, output=OUT + ["pinion.bearing_force"], **kw)
    for name in OUT:
        assert r2[name].tobytes() == r3[name].tobytes(), name
    assert np.array_equal(r3["pinion.bearing_force"], np.stack([r2[f"pinion.bearing_force_{c}"] for c in "xyz"], axis=1))
    assert r2["sa.revolutions"][-1] >= 1 and np.abs(r2["mesh.force"]).max() > 100


@pytest.mark.parametrize("points", [1024, 512])
def test_sa_waveform_equals_the_python_average_of_the_sensor_samples(fmu3, points, tmp_path):
    # sa.waveform is the average the indicators are computed from (docs/model.md §9): the Python
    # average of the samples read at 25 kHz (geardyn.sensor_average) is it, at either size of the
    # structural parameter. fmpy's simulate_fmu sizes an array's output by the description's
    # start of its structural parameter, so another size is a case FMU with that start
    # (fmu-build --case-fmu --fmi3), as a user would make it.
    settle, revs = 0.05, 3
    stop = settle + (revs + 1.2) * 2 * np.pi / (2 * np.pi * 40 * 17 / 49)
    if points != 1024:
        import sys

        sys.path.insert(0, str(ROOT / "scripts"))
        import cross_check as xc

        fmu3 = tmp_path / "GearDyn3_512.fmu"
        xc.pack_case(fmu3, {"sa.points_per_revolution": points}, fmi3=True)
    r = simulate_fmu(str(fmu3), stop_time=stop, output_interval=4e-5, start_values=RUN,
                     output=gd.SENSOR_OUTPUTS + ["sa.waveform", "sa.revolutions", "sa.rms"])
    sa, n = gd.sensor_average(r["sensor.time"], r["sensor.angle"], r["sensor.acceleration"], points, settle)
    assert n == r["sa.revolutions"][-1] >= revs
    w = r["sa.waveform"][-1]
    assert w.shape == (points,)
    scale = np.abs(sa).max()
    assert np.abs(w - sa).max() < 1e-9 * scale
    assert r["sa.rms"][-1] == pytest.approx(gd.rms(w), rel=1e-12)
    # Before the first whole revolution the waveform is zeros, as sa.rms is 0.
    first = np.argmax(r["sa.revolutions"] >= 1)
    assert not r["sa.waveform"][first - 1].any() and r["sa.waveform"][first].any()


class Log:
    def __init__(self):
        self.lines = []
        self.callback = fmi3LogMessageCallback(self)

    def __call__(self, env, status, category, message):
        self.lines.append((status, category.decode(), message.decode()))

    def text(self):
        return "\n".join(m for _, _, m in self.lines)


_ALIVE = []


def slave(md, unzipdir, name="t", **kw):
    # FMI 3.0: with loggingOn = false the FMU logs nothing at all, errors included.
    log = Log()
    _ALIVE.append(log)
    s = FMU3Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="GearDyn", instanceName=name)
    s.instantiate(logMessage=log, **({"loggingOn": True} | kw))
    return s, log


def initialised(md, unzipdir, name="t", seed=None):
    s, log = slave(md, unzipdir, name)
    s.enterInitializationMode(startTime=0.0)
    s.setFloat64([vr(md, "fault.diameter"), vr(md, "sa.settle_time")], [3e-3, 0.02])
    if seed is not None:
        s.setInt32([vr(md, "seed")], [seed])
    s.exitInitializationMode()
    return s, log


def steps(s, md, t, n, h=3e-5):
    names = ["vibration.acceleration_y", "sa.rms", "sensor.acceleration"]
    out = []
    for _ in range(n):
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
        out.append(s.getFloat64([vr(md, x) for x in names]))
    return np.array(out), t


def test_the_state_machine_refuses_out_of_order_calls_and_the_instance_stays_usable(md3, unzip3):
    s, log = slave(md3, unzip3)
    with pytest.raises(FMICallException):
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-4)
    assert "fmi3DoStep: illegal call sequence" in log.text()
    points = vr(md3, "sa.points_per_revolution")
    # Configuration Mode: structural parameters only.
    s.enterConfigurationMode()
    with pytest.raises(FMICallException):
        s.setFloat64([vr(md3, "module")], [3e-3])
    assert "module is not a structural parameter" in log.text()
    s.setUInt64([points], [512])
    s.exitConfigurationMode()
    # In Initialization Mode a structural parameter is fixed, and so out of range is refused by name.
    s.enterInitializationMode(startTime=0.0)
    with pytest.raises(FMICallException):
        s.setUInt64([points], [256])
    assert "sa.points_per_revolution is a structural parameter" in log.text()
    with pytest.raises(FMICallException):
        s.setFloat64([vr(md3, "module")], [1.0])
    assert "module = 1 m is out of range" in log.text()
    s.exitInitializationMode()
    assert s.getUInt64([points]) == [512]
    with pytest.raises(FMICallException):
        s.setFloat64([vr(md3, "module")], [3e-3])
    assert "fixed parameter" in log.text() and "fmi3ExitInitializationMode" in log.text()
    with pytest.raises(FMICallException):
        s.setUInt64([points], [2**64 - 1])
    assert f"sa.points_per_revolution = {2**64 - 1} is out of range: allowed [16, 65536]" in log.text()
    with pytest.raises(FMICallException):
        s.setUInt64([points], [512])
    assert "sa.points_per_revolution is a structural parameter: it can be set only in Configuration Mode" in log.lines[-1][2]
    # Asking for the wrong number of values is refused; the right number works.
    with pytest.raises(FMICallException):
        s.getFloat64([vr(md3, "sa.waveform")], nValues=1024)
    assert len(s.getFloat64([vr(md3, "sa.waveform")], nValues=512)) == 512
    with pytest.raises(FMICallException):
        s.enterEventMode()
    assert "fmi3EnterEventMode: not supported" in log.text()
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-4)
    assert s.getFloat64([vr(md3, "time")]) == [1e-4]
    s.terminate()
    s.reset()
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    assert s.getUInt64([points]) == [1024], "reset restores the start values"
    s.terminate()
    s.freeInstance()


def test_event_mode_is_refused_at_instantiation_and_early_return_is_allowed_but_never_taken(md3, unzip3):
    with pytest.raises(Exception, match="Failed to instantiate"):
        slave(md3, unzip3, eventModeUsed=True)
    assert "eventModeUsed = true" in _ALIVE[-1].text()
    r = simulate_fmu(str(FMUS / "GearDyn3.fmu"), stop_time=0.01, output_interval=1e-3, early_return_allowed=True, output=["mesh.force"])
    assert len(r) == 11 and np.allclose(r["time"], np.arange(11) * 1e-3)


def test_with_logging_off_nothing_is_logged_and_set_debug_logging_switches_the_named_categories(md3, unzip3):
    s, log = slave(md3, unzip3, loggingOn=False)
    with pytest.raises(FMICallException):
        s.exitInitializationMode()
    assert log.lines == [], "FMI 3.0: with loggingOn = false the logMessage callback is never called"
    s.setDebugLogging(True, ["logStatusError"])
    with pytest.raises(FMICallException):
        s.exitInitializationMode()
    assert [c for _, c, _ in log.lines] == ["logStatusError"]
    s.setDebugLogging(False, ["logStatusError"])
    with pytest.raises(FMICallException):
        s.exitInitializationMode()
    assert len(log.lines) == 1
    s.freeInstance()


def test_a_wrong_instantiation_token_is_refused(md3, unzip3):
    log = Log()
    _ALIVE.append(log)
    s = FMU3Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzip3, modelIdentifier="GearDyn", instanceName="t")
    with pytest.raises(Exception, match="Failed to instantiate"):
        s.instantiate(logMessage=log, loggingOn=True)
    assert "instantiationToken" in log.text() and md3.guid in log.text()


def test_fmu_states_restore_bit_exactly_and_crafted_bytes_are_refused(md3, unzip3):
    # As a master rolls back: get, step, set, step again; by value into another instance; then
    # bytes that are not a state, refused with the instance still usable.
    s, log = initialised(md3, unzip3, "a")
    _, t = steps(s, md3, 0.0, 3000)
    state = s.getFMUState()
    reference, _ = steps(s, md3, t, 2000)
    s.setFMUState(state)
    again, _ = steps(s, md3, t, 2000)
    assert np.array_equal(reference, again)
    data = s.serializeFMUState(state)
    other, other_log = initialised(md3, unzip3, "b")
    restored = other.deserializeFMUState(data)
    other.setFMUState(restored)
    third, _ = steps(other, md3, t, 2000)
    assert np.array_equal(reference, third)
    # The FMI state byte follows the magic, the format version and the GUID: FMI 2.0's StepFailed
    # (3) is no FMI 3.0 state; restored, it would leave the instance where nothing is allowed.
    guid = read_model_description(str(FMUS / "GearDyn.fmu")).guid
    at = 16 + len(guid)
    assert data[at] == 2, "Step Mode"
    step_failed = data[:at] + bytes([3]) + data[at + 1:]
    for crafted, why in [(data[:-3], "corrupt FMU state"), (b"XXXXXXXX" + data[8:], "bad magic"), (data[:20], "truncated"),
                         (step_failed, "StepFailed is not one of this FMU's fmi3 states")]:
        with pytest.raises(FMICallException):
            other.deserializeFMUState(crafted)
        assert why in other_log.text()
    other.setFMUState(restored)
    fourth, _ = steps(other, md3, t, 2000)
    assert np.array_equal(reference, fourth)
    for x, st in ((s, state), (other, restored)):
        x.freeFMUState(st)
        x.terminate()
        x.freeInstance()


def test_a_state_serialised_by_either_version_is_read_back_by_the_other(md3, unzip3):
    # One Saved layout and the 2.0 GUID in both (docs/model-choices.md): a master can move a run.
    from conftest import slave as slave2
    from conftest import vr as vr2

    md2 = read_model_description(str(FMUS / "GearDyn.fmu"))
    s2, _ = slave2(md2, extract(str(FMUS / "GearDyn.fmu")), "two")
    s2.setupExperiment(startTime=0.0)
    s2.enterInitializationMode()
    s2.setReal([vr2(md2, "fault.diameter"), vr2(md2, "sa.settle_time")], [3e-3, 0.02])
    s2.exitInitializationMode()
    t = 0.0
    for _ in range(500):
        s2.doStep(currentCommunicationPoint=t, communicationStepSize=3e-5)
        t += 3e-5
    bytes2 = s2.serializeFMUstate(s2.getFMUstate())
    s3, _ = initialised(md3, unzip3, "three")
    s3.setFMUState(s3.deserializeFMUState(bytes2))
    after3, _ = steps(s3, md3, t, 300)
    names = ["vibration.acceleration_y", "sa.rms", "sensor.acceleration"]
    after2 = []
    for _ in range(300):
        s2.doStep(currentCommunicationPoint=t, communicationStepSize=3e-5)
        t += 3e-5
        after2.append(s2.getReal([vr2(md2, n) for n in names]))
    assert np.array_equal(after3, np.array(after2))
    back = s2.deSerializeFMUstate(s3.serializeFMUState(s3.getFMUState()))
    s2.setFMUstate(back)
    s2.terminate()
    s3.terminate()


def test_instances_in_threads_give_their_runs_alone(md3, unzip3):
    # Two different gear pairs (seeds), so a value leaking between instances would show.
    alone = []
    for k in range(2):
        s, _ = initialised(md3, unzip3, f"alone{k}", seed=k + 1)
        alone.append(steps(s, md3, 0.0, 1500)[0])
        s.terminate()
        s.freeInstance()
    assert not np.array_equal(alone[0], alone[1])
    results = [None, None]

    def run(k):
        s, _ = initialised(md3, unzip3, f"thread{k}", seed=k + 1)
        results[k] = steps(s, md3, 0.0, 1500)[0]
        s.terminate()
        s.freeInstance()

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert all(np.array_equal(a, b) for a, b in zip(alone, results))
