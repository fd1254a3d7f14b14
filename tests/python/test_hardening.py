"""The FMU as a hostile importer probes it (issue: hardening): each test reproduces one finding
and fails on the code before the fix."""
import multiprocessing as mp
import os
import pathlib
import random
import struct
import subprocess
import sys

import pytest
from conftest import Log, callbacks, initialised, slave, vr
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[2]


def run_steps(s, md, n, h=1e-3):
    t = 0.0
    for _ in range(n):
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
    return t


def test_a_state_saved_before_initialisation_restores_that_run(md, unzipdir):
    s, _ = slave(md, unzipdir)
    state = s.getFMUstate()  # in Instantiated mode: no model yet
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    run_steps(s, md, 50)
    s.setFMUstate(state)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    run_steps(s, md, 50)
    angle = s.getReal([vr(md, "pinion.angle")])[0]
    fresh, _ = initialised(md, unzipdir, "fresh")
    run_steps(fresh, md, 50)
    assert angle == fresh.getReal([vr(md, "pinion.angle")])[0], angle  # 0.502 rad, not 1.004
    s.freeFMUstate(state)
    for x in (s, fresh):
        x.terminate()
        x.freeInstance()


@pytest.mark.parametrize("name, value, output, expected", [
    ("brake.torque", 40.0, "mesh.force", 4 * 173.7),
    ("motor.speed", 2 * 3.141592653589793 * 20, "pinion.speed", 2 * 3.141592653589793 * 20),
])
def test_an_input_set_after_an_output_read_in_initialisation_makes_the_start(md, unzipdir, name, value, output, expected):
    s, _ = slave(md, unzipdir)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.getReal([vr(md, output)])  # masters read outputs during initialisation
    s.setReal([vr(md, name)], [value])
    s.exitInitializationMode()
    got = s.getReal([vr(md, output)])[0]
    assert abs(got - expected) < 0.01 * abs(expected), f"{output} = {got} at t = 0 after {name} = {value}"
    s.terminate()
    s.freeInstance()


def _serialized(md, unzipdir):
    s, log = initialised(md, unzipdir)
    run_steps(s, md, 5)
    state = s.getFMUstate()
    data = bytes(s.serializeFMUstate(state))
    s.freeFMUstate(state)
    return s, log, data


def test_crafted_states_are_refused_before_anything_is_stepped(md, unzipdir):
    s, log, data = _serialized(md, unzipdir)
    # The restored solver.step: the 8 bytes of the default step in the state (the parameter, and
    # the last step's length beside it), replaced by 1e-30.
    default = float(next(v.start for v in md.modelVariables if v.name == "solver.step"))
    step = struct.pack("<d", default)
    assert data.count(step) >= 1
    tiny = data.replace(step, struct.pack("<d", 1e-30))
    with pytest.raises(FMICallException):
        s.deSerializeFMUstate(tiny)
    assert "solver.step = 1e-30" in log.text() and "out of range" in log.text(), log.text()[-400:]
    # Junk after a valid state.
    with pytest.raises(FMICallException):
        s.deSerializeFMUstate(data + b"\x00junk")
    assert "bytes after its end" in log.text()
    # The valid state still restores, and the instance stays usable.
    ok = s.deSerializeFMUstate(data)
    s.setFMUstate(ok)
    s.doStep(currentCommunicationPoint=0.005, communicationStepSize=1e-3)
    s.freeFMUstate(ok)
    s.terminate()
    s.freeInstance()


def _mutation_worker(fmu, seed, n, queue, mid_average=False):
    """Mutated serialized states: each is refused, or restores and steps promptly to finite outputs.
    With `mid_average`, the state is taken 5 ms before the average's second whole revolution
    completes, and 1e300 is written at every byte offset of it in turn, the next step being 10 ms
    (the state's doubles are not 8-byte aligned; a crafted average whose moments overflow passed
    every check up to 0.3.0 and gave NaN sa.kurtosis with fmi2OK)."""
    import math

    from fmpy import extract as ex
    from fmpy import read_model_description as rmd

    md = rmd(fmu)
    s = FMU2Slave(guid=md.guid, unzipDirectory=ex(fmu), modelIdentifier="GearDyn", instanceName="mut")
    s.instantiate(callbacks=callbacks(Log()))
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    t0, h = 0.0, 1e-3
    if mid_average:
        s.setReal([next(v.valueReference for v in md.modelVariables if v.name == "sa.settle_time")], [0.01])
    s.exitInitializationMode()
    if mid_average:
        rev = next(v.valueReference for v in md.modelVariables if v.name == "sa.revolutions")
        ring = []
        while s.getInteger([rev])[0] < 2:
            ring = (ring + [s.getFMUstate()])[-6:]
            s.doStep(currentCommunicationPoint=t0, communicationStepSize=h)
            t0 += h
        st = ring[0]  # 5 or 6 ms before the second revolution completes
        for other in ring[1:]:
            s.freeFMUstate(other)
        s.setFMUstate(st)
        t0 -= h * len(ring)
        h = 0.01
    else:
        s.doStep(currentCommunicationPoint=t0, communicationStepSize=h)
        t0 += h
        st = s.getFMUstate()
    data = bytearray(s.serializeFMUstate(st))
    s.freeFMUstate(st)
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    rng = random.Random(seed)
    counts = {"refused": 0, "refused_on_set": 0, "stepped": 0, "step_error": 0, "nonfinite_ok": 0}
    # A sweep first: -1e270 at every offset of the state's head (the values and the modal state;
    # a modal displacement of -1e270 once sent the online average into an endless loop), then
    # random mutations over the whole state.
    sweep = ([("word", at) for at in range(len(data) - 8)] if mid_average
             else [("sweep", at) for at in range(min(len(data) - 8, 3000))])
    for kind, at in sweep + [("random", None)] * n:
        m = bytearray(data)
        if kind == "sweep":
            m[at:at + 8] = struct.pack("<d", -1e270)
        elif kind == "word":
            m[at:at + 8] = struct.pack("<d", 1e300)
        else:
            at = rng.randrange(len(m) - 8)
            k = rng.randrange(3)
            if k == 0:
                m[at:at + 8] = struct.pack("<d", rng.choice([-1e270, 1e300, float("nan"), float("inf"), 1e-30, -7.0]))
            elif k == 1:
                m[at] ^= 1 << rng.randrange(8)
            else:
                m[at] = rng.randrange(256)
        try:
            restored = s.deSerializeFMUstate(bytes(m))
        except Exception:
            counts["refused"] += 1
            continue
        try:
            s.setFMUstate(restored)
        except Exception:
            counts["refused_on_set"] += 1
            s.freeFMUstate(restored)
            continue
        try:
            # Mid-average, the step completes a revolution: the indicators are computed anew.
            s.doStep(currentCommunicationPoint=t0, communicationStepSize=h)
            counts["stepped"] += 1
            if not all(math.isfinite(v) for v in s.getReal(outs)):
                counts["nonfinite_ok"] += 1
        except Exception:
            counts["step_error"] += 1
        finally:
            s.freeFMUstate(restored)
    s.freeInstance()
    counts["total"] = len(sweep) + n
    queue.put(counts)


@pytest.mark.parametrize("mid_average", [False, True], ids=["start", "mid-average"])
def test_mutated_states_never_hang_and_never_give_non_finite_outputs_with_ok(fmu_path, mid_average):
    ctx = mp.get_context("spawn")
    q = ctx.Queue()
    p = ctx.Process(target=_mutation_worker, args=(fmu_path, 1, 400, q, mid_average))
    p.start()
    watchdog = float(os.environ.get("GEARDYN_WATCHDOG", "240"))  # s; the run takes about 1 s
    p.join(timeout=watchdog)
    hung = p.is_alive()
    if hung:
        p.kill()
    assert not hung, f"a mutated state made the FMU hang (watchdog {watchdog} s for the sweep and 400 random states)"
    counts = q.get(timeout=5)
    print(counts)
    counts_total = counts["total"]
    assert counts_total > (15000 if mid_average else 3000)
    assert counts["nonfinite_ok"] == 0, counts
    assert counts["refused"] > 0 and sum(v for k, v in counts.items() if k not in ("nonfinite_ok", "total")) == counts_total, counts


def test_states_the_importer_never_freed_go_with_the_instance(md, unzipdir):
    def rss_kib():
        return int(next(line for line in open("/proc/self/status") if line.startswith("VmRSS")).split()[1])

    def cycle():
        s, _ = initialised(md, unzipdir, "leaky")
        for _ in range(20):
            s.getFMUstate()  # never freed by the importer
        s.terminate()
        s.freeInstance()

    for _ in range(20):
        cycle()
    before = rss_kib()
    for _ in range(200):
        cycle()
    grown = rss_kib() - before
    # Each state holds the averaging buffers (~20 KB): 4000 unfreed states would be ~80 MB.
    assert grown < 8 * 1024, f"resident set grew by {grown} KiB over 200 cycles"


def test_do_step_status_is_discard_when_no_step_is_pending(md, unzipdir):
    from fmpy.fmi2 import fmi2DoStepStatus

    s, log = slave(md, unzipdir)
    s.setDebugLogging(True, [])  # discard messages go to the logger with debug logging on
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    with pytest.raises(Exception, match="status 2"):
        s.getStatus(fmi2DoStepStatus)
    assert "no fmi2DoStep is pending" in log.text()
    s.terminate()
    s.freeInstance()


def test_inputs_carry_no_initial_attribute_and_fmutool_finds_no_error(fmu_path):
    import re
    import zipfile

    # The raw XML: fmpy's parser fills in a default initial of its own.
    xml = zipfile.ZipFile(fmu_path).read("modelDescription.xml").decode()
    inputs = re.findall(r'<ScalarVariable [^>]*causality="input"[^>]*>', xml)
    assert len(inputs) == 2 and not any("initial=" in t for t in inputs), inputs
    tool = pathlib.Path(sys.executable).parent / "fmutool"
    out = subprocess.run([str(tool), "-input", fmu_path, "-check"], capture_output=True, text=True, timeout=300)
    text = out.stdout + out.stderr
    assert "No semantic error" in text and "compliant with FMI-2.0" in text, text
