"""What an FMI 3.0 call costs against its FMI 2.0 twin, through fmpy, on the same binary:
GearDyn.fmu and GearDyn3.fmu. Prints the median wall time per call over interleaved rounds (the
machine is shared and noisy: the two versions alternate, so both see the same load); "step, bare
ctypes" is the same step without fmpy's wrapper.

    .venv/bin/python scripts/fmi_call_cost.py [--rounds 15] [--calls 2000]
"""
import argparse
import pathlib
import statistics
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

ROOT = pathlib.Path(__file__).resolve().parents[1]
NAMES = ["vibration.acceleration_y", "mesh.force", "gear.angle", "sa.rms"]


def slave(version):
    path = str(ROOT / "target" / "fmu" / ("GearDyn.fmu" if version == 2 else "GearDyn3.fmu"))
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    cls = FMU2Slave if version == 2 else FMU3Slave
    s = cls(guid=md.guid, unzipDirectory=extract(path), modelIdentifier="GearDyn", instanceName=f"v{version}")
    s.instantiate()
    if version == 2:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
    else:
        s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    vrs = [vr[n] for n in NAMES]
    if version == 2:
        return s, (lambda: s.getReal(vrs)), (lambda: s.setReal([vr["brake.torque"]], [10.0])), vr
    return s, (lambda: s.getFloat64(vrs)), (lambda: s.setFloat64([vr["brake.torque"]], [10.0])), vr


def bare_step(s, version):
    """The library's doStep called through ctypes with its arguments made once: what the FMU
    itself costs per step, without fmpy's wrapper (which builds FMI 3.0's four output arguments
    on every call)."""
    from ctypes import byref, c_bool, c_double

    if version == 2:
        f = s.fmi2DoStep

        def step(t):
            f(s.component, t, 8e-6, 1)
            return t + 8e-6
    else:
        f = s.fmi3DoStep
        flags = [c_bool(), c_bool(), c_bool()]
        last = c_double()
        refs = [byref(x) for x in flags] + [byref(last)]

        def step(t):
            f(s.component, t, 8e-6, True, *refs)
            return t + 8e-6
    return step


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--calls", type=int, default=2000)
    a = ap.parse_args()
    slaves = {v: slave(v) for v in (2, 3)}
    t = {2: 0.0, 3: 0.0}
    keys = ("get 4 values", "set 1 value", "step of 8 us", "step, bare ctypes")
    times = {(v, k): [] for v in (2, 3) for k in keys}
    bare = {v: bare_step(slaves[v][0], v) for v in (2, 3)}
    waveform = []
    for _ in range(a.rounds):
        for v in (2, 3):
            s, get, put, vr = slaves[v]
            for key, call in (("get 4 values", get), ("set 1 value", put)):
                t0 = time.perf_counter()
                for _ in range(a.calls):
                    call()
                times[(v, key)].append((time.perf_counter() - t0) / a.calls)
            t0 = time.perf_counter()
            for _ in range(a.calls // 10):
                s.doStep(currentCommunicationPoint=t[v], communicationStepSize=8e-6)
                t[v] += 8e-6
            times[(v, "step of 8 us")].append((time.perf_counter() - t0) / (a.calls // 10))
            t0 = time.perf_counter()
            for _ in range(a.calls // 10):
                t[v] = bare[v](t[v])
            times[(v, "step, bare ctypes")].append((time.perf_counter() - t0) / (a.calls // 10))
        s3, _, _, vr3 = slaves[3]
        t0 = time.perf_counter()
        for _ in range(a.calls // 10):
            s3.getFloat64([vr3["sa.waveform"]], nValues=1024)
        waveform.append((time.perf_counter() - t0) / (a.calls // 10))
    print(f"median over {a.rounds} interleaved rounds of {a.calls} calls (steps: {a.calls // 10})")
    print(f"{'call':<16}{'FMI 2.0 (us)':>14}{'FMI 3.0 (us)':>14}{'3.0 / 2.0':>11}")
    for key in keys:
        m2, m3 = (statistics.median(times[(v, key)]) * 1e6 for v in (2, 3))
        print(f"{key:<16}{m2:>14.2f}{m3:>14.2f}{m3 / m2:>11.2f}")
    print(f"{'sa.waveform':<16}{'-':>14}{statistics.median(waveform) * 1e6:>14.2f}   (1024 values, FMI 3.0 only)")


if __name__ == "__main__":
    main()
