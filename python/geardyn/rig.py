"""The paper's test rig as a co-simulation of three FMUs (docs/rig.md): the drive (Motor.fmu), the
gearbox (GearDyn) and the loading machine (Brake.fmu), wired speed-to-torque at each shaft by
examples/rig/SystemStructure.ssd and packed by fmu-build as examples/rig/rig.ssp.

Two existing engines run it:
- fmpy's SSP master (`run_ssp`): fixed communication step, all FMUs step in parallel (Jacobi);
- one container FMU made from the same SSP by fmu_manipulation_toolbox's fmucontainer
  (`container`, `run_container`): an FMI 2.0 FMU any importer can run, here fmpy's simulate_fmu.

Both return the system outputs of the SSD (drive.*, gearbox.*, load.*) at the end of each
communication step, so that their results line up sample for sample.
"""
import contextlib
import io
import math
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile

import numpy as np

from . import diagnostics as gd
from .paths import ROOT, fmu_build_binary, fmu_dir

RIG_DIR = ROOT / "examples" / "rig"
SSP = RIG_DIR / "rig.ssp"
START_VALUES = RIG_DIR / "GearDyn_rig_start_values.txt"


def _rig_start_values():
    """GearDyn_rig_start_values.txt as {name: float}: the one place the rig's gearbox start lives."""
    pairs = (line.split("#")[0].split("=") for line in START_VALUES.read_text().splitlines())
    return {p[0].strip(): float(p[1]) for p in pairs if len(p) == 2}


#: when the rig has run up and settled (drive ramp 0.5 s, then the speed loop settles): the
#: gearbox's sa.settle_time of GearDyn_rig_start_values.txt, where its online average starts
SETTLE = _rig_start_values()["sa.settle_time"]
SPEED = 2 * math.pi * 40
BRAKE_TORQUE = 10.0


def system_outputs(ssp=SSP):
    """Names of the SSD's system output connectors (what the container exposes)."""
    from fmpy.ssp.ssd import read_ssd

    return [c.name for c in read_ssd(str(ssp)).system.connectors if c.kind == "output"]


def _case_fmu(out, start_text):
    """GearDyn_rig.fmu with other start values: fmu-build packs the binary of GearDyn.fmu."""
    sv = out.with_suffix(".txt")
    sv.write_text(start_text)
    tool = fmu_build_binary()
    cmd = [str(tool)] if tool.is_file() else ["cargo", "run", "--release", "-q", "-p", "fmu-build", "--"]
    proc = subprocess.run(cmd + ["--case-fmu", str(out), "--start-values", str(sv)], cwd=ROOT, capture_output=True, text=True)
    if proc.returncode != 0:
        # fmu-build's own message names the value and what is allowed: pass it on.
        raise ValueError(proc.stderr.strip() or f"fmu-build failed ({proc.returncode})")
    return out


def variant(out_dir, name, gearbox=None):
    """A copy of rig.ssp named `name`.ssp in out_dir whose gearbox has extra start values, e.g.
    {"fault.diameter": 3e-3}; rig.ssp itself when there are none."""
    if not gearbox:
        return SSP
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    text = START_VALUES.read_text() + "".join(f"{k} = {v!r}\n" for k, v in gearbox.items())
    case = _case_fmu(out_dir / f"{name}_GearDyn_rig.fmu", text)
    path = out_dir / f"{name}.ssp"
    with zipfile.ZipFile(SSP) as zin, zipfile.ZipFile(path, "w") as zout:
        for item in zin.infolist():
            data = case.read_bytes() if item.filename == "resources/GearDyn_rig.fmu" else zin.read(item)
            zout.writestr(item, data)
    return path


#: What the container exposes beside the SSD's system outputs, making the rig a reusable block:
#: (container name, embedded FMU, its variable). fmucontainer keeps each variable's causality, so
#: the brake's set-point is an input and the rest are parameters, set before initialisation.
#: They are added to the container only: the SSD has no system inputs, because fmpy's SSP master
#: would start them at 0 and pass them on a step late.
EXPOSED = [
    ("load.torque_setpoint", "Brake.fmu", "torque_setpoint"),
    ("drive.speed_setpoint", "Motor.fmu", "speed_setpoint"),
    ("gearbox.pinion.grade", "GearDyn_rig.fmu", "pinion.grade"),
    ("gearbox.gear.grade", "GearDyn_rig.fmu", "gear.grade"),
    ("gearbox.fault.diameter", "GearDyn_rig.fmu", "fault.diameter"),
    ("gearbox.seed", "GearDyn_rig.fmu", "seed"),
    ("gearbox.mesh.contact_model", "GearDyn_rig.fmu", "mesh.contact_model"),
]


def _fmucontainer(description, step, out_dir, *extra):
    tool = pathlib.Path(sys.executable).with_name("fmucontainer")
    proc = subprocess.run([str(tool), "-container", f"{description}:{step!r}", "-fmu-directory", str(out_dir), *extra],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"fmucontainer failed:\n{proc.stdout}\n{proc.stderr}")


def container(ssp, step, out_dir):
    """The rig of `ssp` as one FMI 2.0 container FMU whose embedded FMUs exchange values every
    `step` seconds (fmucontainer from fmu_manipulation_toolbox). fmucontainer reads the SSP and
    dumps it as its JSON description, to which EXPOSED is added; the container is built from that."""
    import json

    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    # The container's name is its model identifier: a C identifier.
    name = re.sub(r"\W", "_", f"{pathlib.Path(ssp).stem}_{step:g}".replace(".", "p").replace("-", "m"))
    local = out_dir / f"{name}-ssp.ssp"
    shutil.copy(ssp, local)
    _fmucontainer(local.name, step, out_dir, "-dump-json")
    description = json.loads((out_dir / f"{name}-ssp-dump.json").read_text())
    where = {pathlib.Path(f).name: f for f in description["fmu"]}
    missing = sorted({f for _, f, _ in EXPOSED} - set(where))
    if missing:
        raise RuntimeError(f"{ssp}: no {', '.join(missing)} among its components ({', '.join(sorted(where))}): the rig's block "
                           "exposes their variables")
    description["name"] = f"{name}.fmu"
    description["input"] = description.get("input", []) + [[exposed, where[f], var] for exposed, f, var in EXPOSED]
    block = out_dir / f"{name}.json"
    block.write_text(json.dumps(description, indent=1))
    _fmucontainer(block.name, step, out_dir)
    fmu = out_dir / f"{name}.fmu"
    if not fmu.is_file():
        raise RuntimeError(f"fmucontainer wrote no {fmu}")
    return fmu


#: The FMI 3.0 FMU of each SSD component's FMU, as fmu-build packs them.
FMI3_OF = {"Motor.fmu": "Motor3.fmu", "Brake.fmu": "Brake3.fmu", "GearDyn_rig.fmu": "GearDyn3_rig.fmu"}


def container_fmi3(ssp, step, out_dir):
    """The rig of `ssp` as one FMI 3.0 container FMU built by fmpy.container_fmu from the three
    FMI 3.0 FMUs (Motor3.fmu, Brake3.fmu, GearDyn3_rig.fmu), its components exchanging values
    every `step` seconds. Its variables are the SSD's system outputs and the Float64 ones of
    EXPOSED. fmpy's container runtime (0.3.32) reads a component's Int32 variable with
    fmi3GetFloat64, which GearDyn refuses, so the integer outputs (gearbox.pairs_in_contact,
    gearbox.sa_revolutions) and the integer parameters are left out; and it keeps value
    reference 0 for the independent variable, so `time` comes first."""
    import copy
    import uuid

    from fmpy import read_model_description
    from fmpy.container_fmu.cli import create_container_fmu
    from fmpy.container_fmu.config import Component, Configuration, Connection
    from fmpy.model_description import CoSimulation, ModelDescription, ModelVariable, Unknown
    from fmpy.ssp.ssd import read_ssd

    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    system = read_ssd(str(ssp)).system
    components = {}
    for e in system.elements:
        f = fmu_dir() / FMI3_OF[pathlib.Path(e.source).name]
        components[e.name] = Component(name=e.name, filename=f, modelDescription=read_model_description(str(f)))
    by_file = {pathlib.Path(e.source).name: e.name for e in system.elements}  # EXPOSED names the SSD's files

    def var(component, name):
        return next(v for v in components[component].modelDescription.modelVariables if v.name == name)

    name = re.sub(r"\W", "_", f"{pathlib.Path(ssp).stem}3_{step:g}".replace(".", "p").replace("-", "m"))
    md = ModelDescription(fmiVersion="3.0", modelName=name, description=f"{pathlib.Path(ssp).name} as an FMI 3.0 container",
                          instantiationToken="{%s}" % uuid.uuid5(uuid.NAMESPACE_URL, f"geardyn/rig/{name}"),
                          coSimulation=CoSimulation(modelIdentifier="container_fmu", fixedInternalStepSize=step))
    connections, mappings = [], {}
    for c in system.connections:
        if c.startElement and c.endElement:
            connections.append(Connection(startElement=components[c.startElement], startConnectors=[var(c.startElement, c.startConnector)],
                                          endElement=components[c.endElement], endConnectors=[var(c.endElement, c.endConnector)]))
            continue
        src = var(c.startElement, c.startConnector)
        if src.type == "Float64":
            v = copy.copy(src)
            v.name, v.causality = c.endConnector, "output"
            mappings[v] = [(components[c.startElement], src)]
    for exposed, f, variable in EXPOSED:
        src = var(by_file[f], variable)
        if src.type == "Float64":
            v = copy.copy(src)
            v.name = exposed
            mappings[v] = [(components[by_file[f]], src)]
    time = ModelVariable(name="time", type="Float64", causality="independent", variability="continuous")
    md.modelVariables = [time] + list(mappings)
    types = {v.declaredType.name: v.declaredType for v in md.modelVariables if v.declaredType is not None}
    units = {u.name: u for c in components.values() for u in c.modelDescription.unitDefinitions}
    time.declaredType = types.get("s")
    md.typeDefinitions, md.unitDefinitions = list(types.values()), list(units.values())
    outputs = [v for v in mappings if v.causality == "output"]
    md.outputs = [Unknown(variable=v) for v in outputs]
    md.initialUnknowns = [Unknown(variable=v) for v in outputs]
    config = Configuration(parallelDoStep=False, modelDescription=md, components=list(components.values()), connections=connections,
                           variableMappings=mappings)
    work = out_dir / f"{name}.unzipped"
    work.mkdir(exist_ok=True)
    fmu = out_dir / f"{name}.fmu"
    create_container_fmu(config, work, fmu)
    shutil.rmtree(work)
    return fmu


def run_ssp(ssp, stop, step):
    """The rig with fmpy's SSP master; the system outputs at the end of each step."""
    from fmpy.ssp.simulation import simulate_ssp

    r = simulate_ssp(str(ssp), stop_time=stop, step_size=step)
    out = {n: np.asarray(r[n]) for n in system_outputs(ssp)}
    # fmpy labels each row with the step's start time; its values are those at the step's end.
    out["time"] = np.asarray(r["time"]) + step
    return out


class _WithoutSolverConfigure(io.TextIOBase):
    """stdout without the container runtime's `[ERROR] Solver configure....`: the runtime
    (fmu_manipulation_toolbox 2.0, container/solver.c) logs it at error level on every
    instantiation, a leftover trace that no option switches off; instantiation and the run
    succeed. fmpy's logger prints it with Python's print, so it is filtered here, line by line,
    and everything else (the runtime's two start-up notes among it) passes. A logger of our own
    would not do: fmpy points its process-wide logger proxy at a run's callbacks, which die with
    the run, and a later FMU's message would then call freed memory."""

    def __init__(self, out):
        self.out, self.pending = out, ""

    def write(self, text):
        lines = (self.pending + text).split("\n")
        self.pending = lines.pop()
        for line in lines:
            if not line.startswith("[ERROR] Solver configure"):
                self.out.write(line + "\n")
        return len(text)

    def flush(self):
        if self.pending and not self.pending.startswith("[ERROR] Solver configure"):
            self.out.write(self.pending)
        self.pending = ""
        self.out.flush()


def run_container(fmu, stop, step, input=None, start_values=None):  # noqa: A002 - fmpy's name
    """The container FMU through fmpy's simulate_fmu; the outputs at the end of each step.
    `input`: a structured array (time and container inputs, e.g. `load.torque_setpoint`), as
    fmpy takes it; `start_values`: the container's parameters (`drive.speed_setpoint`,
    `gearbox.gear.grade`, ...)."""
    from fmpy import simulate_fmu

    quiet = _WithoutSolverConfigure(sys.stdout)
    try:
        with contextlib.redirect_stdout(quiet):  # process-wide: one run at a time per process
            r = simulate_fmu(str(fmu), stop_time=stop, step_size=step, output_interval=step, input=input,
                             start_values=start_values or {})
    finally:
        quiet.flush()
    keep = r["time"] > 0.5 * step  # the row at t = 0 (before any step) has no SSP counterpart
    return {n: np.asarray(r[n][keep]) for n in r.dtype.names}


def settled(res, settle=SETTLE):
    return res["time"] >= settle


def summary(res, settle=SETTLE):
    """Means over the settled window: speed, torques and the power balance."""
    w = settled(res, settle)
    m = {k: float(np.mean(res[k][w])) for k in
         ["drive.speed", "gearbox.motor_torque", "load.torque", "drive.shaft_power", "load.power", "gearbox.damping_power"]}
    m["speed_sd"] = float(np.std(res["drive.speed"][w]))
    m["sa_rms"] = float(res["gearbox.sa_rms"][-1])
    m["sa_kurtosis"] = float(res["gearbox.sa_kurtosis"][-1])
    if "gearbox.sa_revolutions" in res:  # not in the FMI 3.0 container (container_fmi3)
        m["sa_revolutions"] = int(res["gearbox.sa_revolutions"][-1])
    return m


def tach_angle(time, shaft_angle):
    """The shaft angle as a once-per-revolution tachometer sees it: pulse times where the measured
    angle passes whole revolutions, and the angle interpolated linearly between pulses (constant
    speed within each revolution), as order tracking of the paper's experiments does."""
    time, shaft_angle = np.asarray(time), np.asarray(shaft_angle)
    k0, k1 = math.ceil(shaft_angle[0] / (2 * math.pi)), math.floor(shaft_angle[-1] / (2 * math.pi))
    revs = np.arange(k0, k1 + 1) * 2 * math.pi
    pulses = np.interp(revs, shaft_angle, time)  # the measured angle rises monotonically once running
    inside = (time >= pulses[0]) & (time <= pulses[-1])
    return time[inside], np.interp(time[inside], pulses, revs), inside


def order_tracked_sa(res, teeth=(17, 49), settle=SETTLE, points=1024, signal="gearbox.acceleration_y"):
    """Synchronous average over the gear revolution of the housing signal, resampled by the gear
    angle that the tachometer on the input shaft gives (pinion angle x z_p / z_g), over the
    first z_p whole gear revolutions after settling (every tooth pair meets once)."""
    w = settled(res, settle)
    t, angle, inside = tach_angle(res["time"][w], res["gearbox.pinion_angle"][w])
    gear = angle * teeth[0] / teeth[1]
    end = 2 * math.pi * (math.ceil(gear[0] / (2 * math.pi)) + teeth[0])
    keep = gear <= end + 1e-9
    return gd.synchronous_average(gear[keep], res[signal][w][inside][keep], points)


def prescribed(stop, step, gearbox=None, settle=SETTLE):
    """GearDyn alone at the rig's operating point: the motor an ideal 40 rps, the brake an ideal
    10 N m (the FMU's defaults). Outputs under the rig's names where they have one."""
    from fmpy import simulate_fmu

    names = {"vibration.acceleration_y": "gearbox.acceleration_y", "pinion.angle": "gearbox.pinion_angle",
             "gear.angle": "gearbox.gear_angle", "motor.torque": "gearbox.motor_torque", "sa.rms": "gearbox.sa_rms",
             "sa.kurtosis": "gearbox.sa_kurtosis", "sa.revolutions": "gearbox.sa_revolutions",
             "damping.power": "gearbox.damping_power"}
    start = {"sa.settle_time": settle, **(gearbox or {})}
    r = simulate_fmu(str(fmu_dir() / "GearDyn.fmu"), stop_time=stop, step_size=step, output_interval=step,
                     start_values=start, output=list(names))
    keep = r["time"] > 0.5 * step
    out = {names[n]: np.asarray(r[n][keep]) for n in names}
    out["time"] = np.asarray(r["time"][keep])
    return out


def _starts(fmu_name):
    """{name: start value} of an FMU's model description."""
    from fmpy import read_model_description

    return {v.name: float(v.start) for v in read_model_description(str(fmu_dir() / f"{fmu_name}.fmu")).modelVariables
            if v.start is not None and v.type in ("Real", "Integer")}


def torsional_modes():
    """Undamped torsional modes of the rig (Hz), reduced to the input shaft with a rigid mesh:
    drive rotor - input shaft - pinion and gear - output shaft - flange - coupling - brake rotor,
    with the inertias and stiffnesses the three FMUs declare as their start values."""
    g, m, b = _starts("GearDyn"), _starts("Motor"), _starts("Brake")
    r2 = (g["pinion.teeth"] / g["gear.teeth"]) ** 2
    j = np.diag([m["inertia"], g["pinion.polar_inertia"] + g["gear.polar_inertia"] * r2, g["brake.inertia"] * r2, b["inertia"] * r2])
    k = np.zeros((4, 4))
    for a, c, s in [(0, 1, g["pinion.shaft_stiffness"]), (1, 2, g["gear.shaft_stiffness"] * r2), (2, 3, b["coupling_stiffness"] * r2)]:
        k[a, a] += s
        k[c, c] += s
        k[a, c] -= s
        k[c, a] -= s
    w2 = np.linalg.eigvals(np.linalg.solve(j, k)).real
    return sorted(math.sqrt(max(x, 0.0)) / (2 * math.pi) for x in w2 if x > 1e-6)


def step_sweep(steps, stop=2.0, settle=SETTLE, ssp=SSP):
    """Settled speed statistics of the rig against the communication step: (step, mean, sd, error)."""
    rows = []
    for h in steps:
        try:
            s = summary(run_ssp(ssp, stop, h), settle)
            rows.append((h, s["drive.speed"], s["speed_sd"], ""))
        except Exception as e:  # an unstable loop drives a value out of its range: the FMU refuses it
            rows.append((h, float("nan"), float("nan"), str(e).splitlines()[0][:80]))
    return rows


def tmpdir(prefix="geardyn-rig-"):
    return pathlib.Path(tempfile.mkdtemp(prefix=prefix))
