"""The paper's study through the FMU (docs/model.md §10, paper Table 4): which fault is detectable on
gears of a given quality?

Sets A (17/49, DIN 10) and B (17/38, DIN 7), healthy and F1..F5 (d = 1.5, 2.5, 3.0, 3.5, 4.0 mm),
six seeds each. Each run lasts the settling time plus z_p gear revolutions; the FMU computes the
synchronous average of vibration.acceleration_y online and reports its indicators (sa.*).

The contact laws run side by side (docs/model.md §5): the default, unilateral contact with tip
corners touching outside the path of contact; unilateral without corner contact; and linear, the
paper group's published simplification. The laws' names and values come from the FMU's own
ContactModel enumeration. --contact picks one. So do the profile models (docs/model.md §3, §3.1):
as_manufactured (the default: gears that pass their grade's inspection) and paper (every tooth
at the grade's values, the paper's model); --profile-model picks one.

Writes to the output folder (default out/paper_study):
  runs.csv                 every run's indicators, with its contact law and profile model, the
                           contact fraction of its averaging window and its gears' classes
  figure_sa.png            the SA of every case, one seed, per law (as the paper's Figure 12)
  figure_rms_kurtosis.png  RMS against kurtosis over the seeds, per set and law (as Figure 14)
  detectability.md/.csv    per set and indicator, the smallest fault whose values all lie outside
                           the healthy values, one column per law, beside the paper's findings
  pod.png                  (with --seeds >= 20) probability of detection against fault diameter,
                           with Clopper-Pearson 95 % bands

    geardyn-study [--out DIR] [--seeds N] [--grades 7,10] [--scheduler ADDRESS]
                  [--contact all|unilateral|unilateral-no-corner|linear] [--profile-model all|as_manufactured|paper]
                  [--indicator kurtosis|rms|fm4|...]

Bad options (a grade out of range, an unknown law or indicator) are refused before any cluster
starts, with the FMU's allowed range.

Runs go on Dask: a LocalCluster on this machine by default, or an existing cluster with
--scheduler ADDRESS. The FMU goes to the workers as bytes; a worker needs this package and fmpy
installed (README, "Studies on a cluster"), not the repository. Runs go several to a task
(--batch), and each worker keeps one FMU instance loaded across its runs.
"""
import argparse
import csv
import ctypes
import hashlib
import json
import logging
import math
import os
import pathlib
import sys
import time

import numpy as np

from . import diagnostics as gd
from .paths import ROOT, fmu_dir

FMU = fmu_dir() / "GearDyn.fmu"
SET_B = fmu_dir() / "GearDyn_setB.json"
FAULTS = [("H", 0.0), ("F1", 1.5e-3), ("F2", 2.5e-3), ("F3", 3.0e-3), ("F4", 3.5e-3), ("F5", 4.0e-3)]
SETS = {"A": {"teeth": (17, 49), "grade": 10, "label": "set A (low quality)"},
        "B": {"teeth": (17, 38), "grade": 7, "label": "set B (high quality)"}}
SETTLE = 0.3
SOLVER_STEP = 8e-6  # the FMU's default solver.step
MOTOR = 2 * math.pi * 40
INDICATORS = ["rms", "kurtosis", "crest_factor", "fm0", "fm4", "m6a", "m8a", "energy_ratio"]
# What the paper found (§4.2): the smallest severity at which the fault shows.
PAPER = {"A": {"simulation": "LQF1 masked", "experiment": "F3"}, "B": {"simulation": "F1", "experiment": "F1"}}


def enumeration(fmu, name):
    """The items (name, value) of one of the FMU's enumeration types."""
    from fmpy import read_model_description

    return next(t.items for t in read_model_description(str(fmu)).typeDefinitions if t.name == name)


def contact_laws(fmu=FMU):
    """The study's contact laws, {name: start values}, built from the FMU's ContactModel
    enumeration: each law of the table, and the FMU's default law (its start value), when it
    starts with corner contact on (docs/model.md §5.1), once more without it, as
    "<name>-no-corner". A new law of the table joins the study as it is."""
    from fmpy import read_model_description

    starts = {v.name: v.start for v in read_model_description(str(fmu)).modelVariables}
    default = int(starts["mesh.contact_model"])
    corner = starts["mesh.corner_contact"] in (True, "true", "1", 1)
    laws = {}
    for item in enumeration(fmu, "ContactModel"):
        value = int(item.value)
        if value == default and corner:
            laws[item.name] = {"mesh.contact_model": value, "mesh.corner_contact": True}
            laws[f"{item.name}-no-corner"] = {"mesh.contact_model": value, "mesh.corner_contact": False}
        else:
            laws[item.name] = {"mesh.contact_model": value, "mesh.corner_contact": False}
    return laws


def profile_models(fmu=FMU):
    """The study's profile models, {name: start values}, from the FMU's ProfileModel enumeration."""
    return {item.name: {"profile_model": int(item.value)} for item in enumeration(fmu, "ProfileModel")}


LAW_LABELS = {"unilateral": "unilateral + corner contact (default)", "unilateral-no-corner": "unilateral, no corner contact",
              "linear": "linear (paper group's code)"}


def start_values(gear_set, grade, diameter, seed, set_b=None, extra=None):
    values = {}
    if gear_set == "B":
        values.update(set_b if set_b is not None else json.loads(SET_B.read_text()))
    values.update({"pinion.grade": grade, "gear.grade": grade, "fault.diameter": diameter, "seed": seed,
                   "sa.settle_time": SETTLE})
    values.update(extra or {})
    return values


def revolution_period(gear_set):
    zp, zg = SETS[gear_set]["teeth"]
    return 2 * math.pi / (MOTOR * zp / zg)


def duration(gear_set):
    zp, _ = SETS[gear_set]["teeth"]
    return SETTLE + (zp + 1.05) * revolution_period(gear_set)  # z_p whole revolutions after the first boundary


class Runner:
    """One GearDyn FMU kept loaded in this process: extracted once, instantiated once, and reset
    between runs, so that a worker pays the extraction, the library load and the model's
    seed-independent tables (cached inside the FMU, docs/results.md "Speed") once, not per run."""

    def __init__(self, fmu_bytes):
        import atexit
        import io
        import shutil
        import tempfile
        import zipfile

        from fmpy import read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.dir = tempfile.mkdtemp(prefix="geardyn-fmu-")
        atexit.register(shutil.rmtree, self.dir, True)
        with zipfile.ZipFile(io.BytesIO(fmu_bytes)) as z:
            z.extractall(self.dir)
        self.md = read_model_description(self.dir)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir, modelIdentifier=self.md.coSimulation.modelIdentifier,
                               instanceName="geardyn-study")
        self.slave.instantiate(callbacks=self._callbacks())
        # The component survives fmi2Reset: the raw calls are bound once per instance.
        self.calls = _RawCalls(self.slave)

    def _callbacks(self):
        """Callbacks whose logger keeps the FMU's error messages, so a refused run can say why.

        fmpy's logger proxy (which formats the message's varargs) calls one process-wide Python
        logger: the last one given to addLoggerProxy. So `_own_the_logger` hands it this Runner's
        again before each run, in case another FMU in the process took it, and every struct stays
        alive with the Runner."""
        from fmpy.fmi1 import calloc, free
        from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

        self.errors = []

        def log(env, name, status, category, message):
            if status >= 3:  # fmi2Error and worse
                self.errors.append(message.decode(errors="replace"))

        self._log = fmi2CallbackLoggerTYPE(log)
        self._structs = []
        cb = fmi2CallbackFunctions()
        cb.logger = self._log
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._structs.append(cb)
        self._own_the_logger(cb)
        return cb

    def _own_the_logger(self, cb=None):
        from ctypes import byref

        from fmpy.fmi2 import fmi2CallbackFunctions
        from fmpy.logging import addLoggerProxy

        if cb is None:
            cb = fmi2CallbackFunctions()
            cb.logger = self._log
            self._structs = self._structs[:1] + [cb]  # the one the FMU was given, and this one
        addLoggerProxy(byref(cb))

    def _refused(self, what, error):
        """The FMU's own message for a refused call, as a ValueError (the call's status otherwise)."""
        message = self.errors[-1] if self.errors else str(error)
        self.errors.clear()
        return ValueError(f"{what}: {message}")

    def _set(self, name, value):
        v = self.vars[name]
        if v.type == "Real":
            self.slave.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.slave.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.slave.setBoolean([v.valueReference], [bool(value)])
        else:
            self.slave.setString([v.valueReference], [str(value)])

    def start(self, start_values, stop):
        """Reset the instance and initialise it for a run from t = 0 to stop."""
        from fmpy.fmi1 import FMICallException

        s = self.slave
        self.errors.clear()
        self._own_the_logger()
        s.reset()
        s.setupExperiment(startTime=0.0, stopTime=stop)
        try:
            for name, value in start_values.items():
                self._set(name, value)
            s.enterInitializationMode()
            s.exitInitializationMode()
        except FMICallException as e:
            raise self._refused("GearDyn refused the run's values", e) from None

    def run(self, start_values, stop, steps, outputs, inputs=None, step=None, final=()):
        """One run from t = 0 to stop in `steps` equal communication steps (of length `step`, if
        given, else stop / steps); each output sampled after every step, as {name: array}, and
        each of `final` after the last step only (an array of one). `inputs` maps an input's
        name to a function of time: its value at the start of each communication step, held
        over the step."""
        self.start(start_values, stop)
        setters = [(self.vars[n].valueReference, f) for n, f in (inputs or {}).items()]
        reals = [n for n in outputs if self.vars[n].type == "Real"]
        ints = [n for n in outputs if n not in reals]
        rv, iv = [self.vars[n].valueReference for n in reals], [self.vars[n].valueReference for n in ints]
        h = stop / steps if step is None else step
        # The same FMI calls as fmpy's doStep / getReal / getInteger, in the same order, but through
        # arrays built once: fmpy's wrappers build new ctypes arrays and lists per call, about 3 us
        # of each 25 kHz sample (a waveform run of set A 0.57 s -> 0.43 s).
        call = self.calls
        r_vr, r_val = (ctypes.c_uint * len(rv))(*rv), (ctypes.c_double * len(rv))()
        i_vr, i_val = (ctypes.c_uint * len(iv))(*iv), (ctypes.c_int * len(iv))()
        r_rec, i_rec = np.empty((steps, len(rv))), np.empty((steps, len(iv)))
        r_view, i_view = np.ctypeslib.as_array(r_val), np.ctypeslib.as_array(i_val)
        from fmpy.fmi1 import FMICallException

        for k in range(steps):
            for vr, f in setters:
                self.slave.setReal([vr], [float(f(k * h))])
            try:
                call.do_step(k * h, h)
            except FMICallException as e:
                raise self._refused(f"GearDyn stopped at t = {k * h} s", e) from None
            if rv:
                call.get_real(r_vr, r_val)
                r_rec[k] = r_view
            if iv:
                call.get_integer(i_vr, i_val)
                i_rec[k] = i_view
        last = {}
        for n in final:
            v = self.vars[n]
            get = self.slave.getReal if v.type == "Real" else self.slave.getInteger
            last[n] = np.array([get([v.valueReference])[0]], dtype=float)
        self.slave.terminate()
        rec = {n: r_rec[:, j].copy() for j, n in enumerate(reals)}
        rec.update(last)
        rec.update({n: i_rec[:, j].copy() for j, n in enumerate(ints)})
        rec["time"] = h * np.arange(1, steps + 1)
        return rec


class _RawCalls:
    """fmi2DoStep, fmi2GetReal and fmi2GetInteger of a loaded fmpy FMU2Slave, called straight
    through ctypes with the standard's signatures. A status above fmi2Warning raises, as fmpy's
    wrappers do."""

    def __init__(self, slave):
        from fmpy.fmi2 import fmi2Component

        self.c = slave.component
        u, d, i = ctypes.POINTER(ctypes.c_uint), ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int)

        def bind(name, *args):
            # A function object of our own, so fmpy's (with its argument types) stays untouched.
            return ctypes.CFUNCTYPE(ctypes.c_int, *args)(ctypes.cast(getattr(slave.dll, name), ctypes.c_void_p).value)

        self._do_step = bind("fmi2DoStep", fmi2Component, ctypes.c_double, ctypes.c_double, ctypes.c_int)
        self._get_real = bind("fmi2GetReal", fmi2Component, u, ctypes.c_size_t, d)
        self._get_integer = bind("fmi2GetInteger", fmi2Component, u, ctypes.c_size_t, i)

    @staticmethod
    def _failed(name, status):
        from fmpy.fmi1 import FMICallException

        raise FMICallException(function=name, status=status)

    def do_step(self, t, h):
        status = self._do_step(self.c, t, h, 1)
        if status > 1:
            self._failed(f"fmi2DoStep(t = {t} s, h = {h} s)", status)

    def get_real(self, vr, values):
        status = self._get_real(self.c, vr, len(vr), values)
        if status > 1:
            self._failed("fmi2GetReal", status)

    def get_integer(self, vr, values):
        status = self._get_integer(self.c, vr, len(vr), values)
        if status > 1:
            self._failed("fmi2GetInteger", status)


_RUNNERS = {}


def runner(fmu):
    """This process's Runner for an FMU given as its bytes (what Dask workers receive) or a path."""
    data = fmu if isinstance(fmu, (bytes, bytearray)) else pathlib.Path(fmu).read_bytes()
    key = hashlib.sha256(data).hexdigest()
    if key not in _RUNNERS:
        _RUNNERS[key] = Runner(bytes(data))
    return _RUNNERS[key]


#: what a run records beside the indicators: {column: variable}
REGIME = {"contact_fraction": "sa.contact_fraction", "kinematic_error_um": "mesh.kinematic_error",
          "static_deflection_um": "mesh.static_deflection", "pinion_class": "pinion.inspected_grade", "gear_class": "gear.inspected_grade"}


#: The longest communication step, as a share of a gear revolution. A run ends on a whole
#: number of steps at or just before its length, which leaves 0.05 to 1.05 revolutions beyond
#: the averaged ones: a step of at most 0.04 of a revolution keeps the end inside that margin,
#: so every run averages exactly the revolutions asked, whatever its step.
STEP_SHARE = 0.04


def whole_steps(stop, solver, longest):
    """(step, steps): the longest whole multiple of `solver` not above `longest` (at least one),
    and as many of them as fit in `stop`. The FMU keeps its solver step on such a grid, so runs
    on any of them share their trajectory bit for bit."""
    step = solver * max(1, math.floor(longest / solver + 1e-9))
    return step, max(1, math.floor(stop / step + 1e-9))


def run_case(fmu, gear_set, grade, case, diameter, seed, set_b=None, extra=None, law="", model=""):
    """One run: the FMU's online SA indicators at the end, the contact fraction of the averaging
    window, the pair's kinematic error and static deflection (µm) and the gears' inspected
    classes. Cheap: few communication steps."""
    names = ["sa." + k for k in INDICATORS] + ["sa.revolutions"] + list(REGIME.values())
    start = start_values(gear_set, grade, diameter, seed, set_b, extra)
    # About 20 communication steps of whole solver steps: the same trajectory, bit for bit, as
    # sa_waveform's 25 kHz steps and an ensemble member's.
    stop, revolution = duration(gear_set), revolution_period(gear_set)
    step, steps = whole_steps(stop, start.get("solver.step", SOLVER_STEP), min(stop / 20, STEP_SHARE * revolution))
    r = runner(fmu).run(start, steps * step, steps, [], step=step, final=names)
    row = {"law": law, "profile_model": model, "set": gear_set, "grade": grade, "case": case, "diameter_mm": diameter * 1e3, "seed": seed,
           "revolutions": int(r["sa.revolutions"][-1])}
    row.update({k: float(r["sa." + k][-1]) for k in INDICATORS})
    for column, name in REGIME.items():
        x = r[name][-1]
        row[column] = int(x) if column.endswith("class") else float(x) * (1e6 if column.endswith("_um") else 1.0)
    return row


def sa_waveform(fmu, gear_set, grade, diameter, seed, set_b=None, extra=None, signal="vibration.acceleration_y"):
    """The SA itself (for the figure, or of another signal). Of vibration.acceleration_y it is the
    FMU's own average of its sensor's samples (docs/model.md §9), whose indicators runs.csv holds;
    another signal is sampled at 25 kHz and averaged the same way."""
    start = start_values(gear_set, grade, diameter, seed, set_b, extra)
    period, steps = whole_steps(duration(gear_set), start.get("solver.step", SOLVER_STEP), 1.0 / 25_000.0)  # the sensor's period
    if signal == "vibration.acceleration_y":
        r = runner(fmu).run(start, steps * period, steps, gd.SENSOR_OUTPUTS, step=period)
        sa, _ = gd.sensor_average(r["sensor.time"], r["sensor.angle"], r["sensor.acceleration"], 1024, SETTLE, 25_000.0)
        return sa
    r = runner(fmu).run(start, steps * period, steps, ["gear.angle", signal], step=period)
    i0 = gd.settle_index(r["time"], SETTLE)
    sa, _ = gd.synchronous_average(r["gear.angle"], r[signal], 1024, r["gear.angle"][i0])
    return sa


#: wall time of the last dask_map's phases, s (the study prints them)
TIMES = {}


def _batch(fn, fmu, jobs):
    """A task: several runs on one worker, so that scheduling costs little against model time."""
    return [fn(fmu, *job) for job in jobs]


def dask_map(fn, jobs, fmu, scheduler=None, desc="GearDyn runs", batch=None, after_send=None, on_batch=None, unit="run"):
    """fn(fmu_bytes, *job) for every job on Dask, a LocalCluster unless a scheduler address is
    given, with a progress bar; results in the order of the jobs. `on_batch(results)` sees each
    task's results as it completes (to commit them as they come).

    The FMU goes to the workers as bytes (scattered once, kept by each worker), so a worker needs
    this package and fmpy but neither the repository nor a shared file system; `after_send` runs
    once they hold it. Jobs go `batch` to a task (default: about four tasks per worker)."""
    from dask.distributed import Client, LocalCluster

    data = fmu if isinstance(fmu, (bytes, bytearray)) else pathlib.Path(fmu).read_bytes()
    t0 = time.time()
    cluster = client = None
    try:
        if scheduler:
            client = Client(scheduler)
        else:
            # Its workers' own reports of a failed task stay quiet: the failure is raised here, once.
            cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True, dashboard_address=None,
                                   silence_logs=logging.CRITICAL)
            client = Client(cluster)
        TIMES["dask start"] = time.time() - t0
        t0 = time.time()
        return _map_on(client, fn, jobs, data, desc, batch, after_send, on_batch, unit)
    finally:
        try:
            if client is not None:
                client.close()
        finally:
            # Our own cluster goes with its map: one left to the end of the process would log
            # its shutdown there, after the results.
            if cluster is not None:
                cluster.close()


def _map_on(client, fn, jobs, data, desc, batch, after_send, on_batch, unit):
    """dask_map's work on a client it was given."""
    from dask.distributed import as_completed
    from tqdm import tqdm

    t0 = time.time()
    workers = max(1, len(client.scheduler_info()["workers"]))
    size = batch or max(1, math.ceil(len(jobs) / (4 * workers)))
    shared = client.scatter(bytes(data), broadcast=True)
    if after_send:
        after_send()
    chunks = [jobs[i:i + size] for i in range(0, len(jobs), size)]
    futures = [client.submit(_batch, fn, shared, chunk, pure=False) for chunk in chunks]
    index = {f.key: i for i, f in enumerate(futures)}
    results = [None] * len(chunks)
    # On a terminal the bar redraws; in a log a line every few seconds, not a flood.
    with tqdm(total=len(jobs), desc=desc, unit=unit, mininterval=0.1 if sys.stderr.isatty() else 5.0) as bar:
        for fut in as_completed(futures):
            i = index[fut.key]
            try:
                results[i] = fut.result()
            except Exception as e:
                # The first failure, once, with the model's own message. What finished
                # beside it is still handed on; the rest is not waited for.
                client.cancel([f for f in futures if f.status != "finished"])
                if on_batch:
                    for other in futures:
                        j = index[other.key]
                        if other.status == "finished" and results[j] is None:
                            on_batch(other.result())
                raise RuntimeError(f"{desc}: {e}") from None
            if on_batch:
                on_batch(results[i])
            bar.update(len(chunks[i]))
    TIMES["runs"] = time.time() - t0
    return [r for chunk in results for r in chunk]


def _task(fmu, kind, *args):
    return run_case(fmu, *args) if kind == "indicators" else sa_waveform(fmu, *args)


def detectable(rows, gear_set, grade, indicator, law=None, model=None, cases=FAULTS):
    """Smallest fault whose values all lie outside the range of the healthy values."""
    def values(case):
        return [r[indicator] for r in rows if r["set"] == gear_set and r["grade"] == grade and r["case"] == case
                and (law is None or r.get("law") == law) and (model is None or r.get("profile_model") == model)]

    healthy = values("H")
    for case, _ in cases[1:]:
        v = values(case)
        if v and (min(v) > max(healthy) or max(v) < min(healthy)):
            return case
    return "none"


def pod(rows, gear_set, grade, indicator="kurtosis", far=0.05, law=None, model=None, cases=FAULTS):
    """Probability of detection per fault at a false-alarm rate fixed on the healthy runs:
    {case: (detected, runs)}. The threshold is the (1 - far) quantile of the healthy values."""
    def values(case):
        return np.array([r[indicator] for r in rows if r["set"] == gear_set and r["grade"] == grade and r["case"] == case
                         and (law is None or r.get("law") == law) and (model is None or r.get("profile_model") == model)])

    thr = float(np.quantile(values("H"), 1 - far))
    return {c: (int(np.sum(values(c) > thr)), len(values(c))) for c, _ in cases[1:]}


def write_outputs(rows, waves, grades_by_set, out, seeds, laws, models=("",), indicator="kurtosis", cases=FAULTS):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    with open(out / "runs.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

    # Variants: each contact law with each profile model.
    variants = [(law, m) for m in models for law in laws]

    def label(v):
        return v[0] + (f", {v[1]}" if v[1] else "")

    def sel(v, s, g, c):
        return [r for r in rows if r["law"] == v[0] and r.get("profile_model", "") == v[1] and r["set"] == s and r["grade"] == g and r["case"] == c]

    # Figure 12: SA of every case, one seed, a row per set, grade and variant.
    combos = [(s, g) for s in SETS for g in grades_by_set.get(s, [])]
    panels = [(s, g, v) for s, g in combos for v in variants]
    if not all((v, s, g, c) in waves for s, g, v in panels for c, _ in cases):
        panels = []  # a design that records no SA for some case: no SA figure
    fig, axes = plt.subplots(max(1, len(panels)), len(cases), figsize=(3 * len(cases), 2.4 * max(1, len(panels))), sharex=True, squeeze=False)
    for i, (s, g, v) in enumerate(panels):
        lim = max(np.max(np.abs(waves[(v, s, g, c)])) for c, _ in cases)
        for j, (c, d) in enumerate(cases):
            sa = waves[(v, s, g, c)]
            ax = axes[i, j]
            ax.plot(np.arange(len(sa)) * 360 / len(sa), sa, lw=0.6)
            ax.set_ylim(-1.05 * lim, 1.05 * lim)
            ax.set_title(f"{s} grade {g} {c}" + (f" ({d * 1e3:g} mm)" if d else "") + f"\n{label(v)}", fontsize=8)
            if j == 0:
                ax.set_ylabel("SA of acc_y [m/s²]")
            if i == len(panels) - 1:
                ax.set_xlabel("gear angle [deg]")
    fig.suptitle("Synchronous average over the gear revolution, first recorded seed, per contact law and profile model (cf. paper Figure 12)")
    fig.tight_layout()
    if panels:
        fig.savefig(out / "figure_sa.png", dpi=90)
    else:
        (out / "figure_sa.png").unlink(missing_ok=True)  # not one left from another design
    plt.close(fig)

    # Figure 14: RMS against kurtosis over the seeds; a panel per set and variant.
    fig, axes = plt.subplots(len(variants), len(combos), figsize=(6 * len(combos), 4.2 * len(variants)), squeeze=False)
    colors = plt.cm.viridis(np.linspace(0, 0.95, len(cases)))
    for i, v in enumerate(variants):
        for j, (s, g) in enumerate(combos):
            ax = axes[i, j]
            for (c, d), col in zip(cases, colors):
                these = sel(v, s, g, c)
                ax.scatter([r["kurtosis"] for r in these], [r["rms"] for r in these], color=col, s=18, label=c + (f" {d * 1e3:g} mm" if d else " healthy"))
            ax.set_xscale("log")
            ax.set_xlabel("kurtosis of SA")
            ax.set_ylabel("RMS of SA [m/s²]")
            ax.set_title(f"{SETS[s]['label']}, grade {g}, {seeds} seeds\n{LAW_LABELS.get(v[0], v[0])}" + (f", {v[1]}" if v[1] else ""), fontsize=10)
            ax.legend(fontsize=7)
    fig.suptitle("RMS against kurtosis of the SA (cf. paper Figure 14)")
    fig.tight_layout()
    fig.savefig(out / "figure_rms_kurtosis.png", dpi=90)
    plt.close(fig)

    # Detectability table: a column per variant.
    table = []
    for s, g in combos:
        for ind in INDICATORS:
            row = {"set": s, "grade": g, "indicator": ind}
            row.update({label(v): detectable(rows, s, g, ind, v[0], v[1] or None, cases) for v in variants})
            paper = PAPER[s] if g == SETS[s]["grade"] else {"simulation": "", "experiment": ""}
            row.update({"paper_simulation": paper["simulation"], "paper_experiment": paper["experiment"]})
            table.append(row)
    with open(out / "detectability.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0].keys()))
        w.writeheader()
        w.writerows(table)
    lines = [f"Smallest fault whose {seeds} values all lie outside the {seeds} healthy values (GearDyn, per contact law and profile model), "
             "beside the paper's findings (§4.2: simulation masked LQF1; experiments showed HQ from F1, LQ from F3).", "",
             "| set | grade | indicator | " + " | ".join(f"GearDyn, {label(v)}" for v in variants) + " | paper, simulation | paper, experiment |",
             "|---|---|---|" + "---|" * len(variants) + "---|---|"]
    for t in table:
        lines.append(f"| {t['set']} | {t['grade']} | {t['indicator']} | " + " | ".join(t[label(v)] for v in variants)
                     + f" | {t['paper_simulation']} | {t['paper_experiment']} |")
    # The regime of each case: how much of the averaging window the drive flank is in contact.
    lines += ["", "Contact fraction of the averaging window (mean over the seeds; 1: the drive flank never separates):", "",
              "| set | grade | variant | " + " | ".join(c for c, _ in cases) + " | kinematic error / static deflection |",
              "|---|---|---|" + "---|" * len(cases) + "---|"]
    for s, g in combos:
        for v in variants:
            fr = [np.mean([r["contact_fraction"] for r in sel(v, s, g, c)]) for c, _ in cases]
            ratio = np.mean([r["kinematic_error_um"] / r["static_deflection_um"] for r in sel(v, s, g, "H")])
            lines.append(f"| {s} | {g} | {label(v)} | " + " | ".join(f"{x:.2f}" for x in fr) + f" | {ratio:.1f} |")
    md = "\n".join(lines) + "\n"

    # Probability of detection at a false-alarm rate fixed on the healthy runs (kurtosis).
    if seeds >= 20:
        far = 0.05
        fig, ax = plt.subplots(figsize=(8, 5))
        styles = ["o-", "s--", "^:", "v-.", "D-", "x--"]
        pod_lines = ["", f"Probability of detection by {indicator} at {far:.0%} false alarms ({seeds} seeds), with its Clopper-Pearson 95 % interval:", "",
                     "| variant | set | grade | " + " | ".join(c for c, _ in cases[1:]) + " |", "|---|---|---|" + "---|" * (len(cases) - 1)]
        ds = [d * 1e3 for _, d in cases[1:]]
        for i, v in enumerate(variants):
            for s, g in combos:
                counts = pod(rows, s, g, indicator, far, v[0], v[1] or None, cases)
                p = [k / n for k, n in counts.values()]
                band = [gd.clopper_pearson(k, n) for k, n in counts.values()]
                line, = ax.plot(ds, p, styles[(i * len(combos) + combos.index((s, g))) % len(styles)], label=f"set {s}, grade {g}, {label(v)}")
                ax.fill_between(ds, [b[0] for b in band], [b[1] for b in band], color=line.get_color(), alpha=0.12)
                pod_lines.append(f"| {label(v)} | {s} | {g} | " + " | ".join(f"{x:.2f} ({b[0]:.2f}–{b[1]:.2f})" for x, b in zip(p, band)) + " |")
        ax.set_xlabel("fault diameter [mm]")
        ax.set_ylabel(f"probability of detection ({indicator}, {far:.0%} false alarms)")
        ax.set_title("PoD with Clopper-Pearson 95 % bands", fontsize=10)
        ax.set_ylim(-0.02, 1.02)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / "pod.png", dpi=110)
        plt.close(fig)
        md += "\n".join(pod_lines) + "\n"
    (out / "detectability.md").write_text(md)
    return md


def _toml(value):
    """A TOML value of the simple kinds a design holds."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return repr(value)


def paper_design(seeds=6, grades=None, laws=None, models=None, fmu=FMU):
    """The paper study as a design (TOML text): sets A and B, healthy and F1..F5, `seeds` gear
    pairs, each contact law and profile model, the SA recorded for the first seed. `grades` (one
    list for both sets) replaces each set's own grade (A 10, B 7). With the defaults it is
    examples/designs/paper.toml."""
    table, model_table = contact_laws(fmu), profile_models(fmu)
    laws = list(table) if laws is None else laws
    models = list(model_table) if models is None else models
    law_items = {int(i.value): i.name for i in enumeration(fmu, "ContactModel")}
    lines = ["# The paper's study (docs/results.md, paper Table 4): sets A and B, healthy and F1..F5,",
             "# each contact law and profile model; geardyn-study turns it into its figures and tables.",
             f"seeds = {seeds}", 'set = ["A", "B"]', "", "[factors]",
             f'"fault.diameter" = {_toml([d for _, d in FAULTS])}', f'"profile_model" = {_toml(models)}', ""]
    for law in laws:
        for g in grades or [None]:
            lines += [f"[[members]]  # {LAW_LABELS.get(law, law)}", f'"mesh.contact_model" = {_toml(law_items[table[law]["mesh.contact_model"]])}',
                      f'"mesh.corner_contact" = {_toml(table[law]["mesh.corner_contact"])}']
            if g is not None:
                lines += [f'"pinion.grade" = {g}', f'"gear.grade" = {g}']
            lines.append("")
    lines += ["[record]", f"settle_time = {SETTLE!r}", "sa = [0]  # the SA waveform of the first seed, for figure_sa.png"]
    return "\n".join(lines) + "\n"


def study_cases(design):
    """The fault diameters of a design, or ValueError if the study cannot compare them."""
    diameters = sorted({(design.defaults | m["values"])["fault.diameter"] for m in design.members})
    if 0.0 not in diameters or len(diameters) < 2:
        raise ValueError("the study compares faults with healthy gears: the design needs fault.diameter = 0 and a fault among its levels")
    return diameters


def study_rows(design, ens, fmu=FMU):
    """The dataset of a design as the study's rows (set, grade, case, law, profile model, seed,
    indicators, regime) and the recorded SA waveforms {(variant, set, grade, case): SA}, with the
    cases (fault diameters) it holds. A factor outside the study's axes joins the law's label."""
    table = contact_laws(fmu)
    model_names = {int(i.value): i.name for i in enumeration(fmu, "ProfileModel")}
    law_names = {(int(v["mesh.contact_model"]), bool(v["mesh.corner_contact"])): k for k, v in table.items()}
    axes = {"set", "seed", "fault.diameter", "profile_model", "mesh.contact_model", "mesh.corner_contact", "pinion.grade", "gear.grade"}
    by_key = {r["key"]: r for r in ens.members.to_dict("records")}
    diameters = study_cases(design)
    named = {d: c for c, d in FAULTS}
    cases = [(named.get(d, f"{d * 1e3:g} mm") if d else "H", d) for d in diameters]
    case_of = dict((d, c) for c, d in cases)
    rows, waves = [], {}
    for m in design.members:
        full = design.defaults | m["values"]
        got = by_key[m["key"]]
        law = law_names.get((int(full["mesh.contact_model"]), bool(full["mesh.corner_contact"])), f"contact model {full['mesh.contact_model']}")
        extra = [f"{k} = {v}" for k, v in m["labels"].items() if k not in axes]
        if full["pinion.grade"] != full["gear.grade"]:
            extra.append(f"pinion.grade = {full['pinion.grade']}")
        law = ", ".join([law] + extra)
        gear_set = m["set"]
        row = {"law": law, "profile_model": model_names.get(int(full["profile_model"]), str(full["profile_model"])), "set": gear_set,
               "grade": int(full["gear.grade"]), "case": case_of[full["fault.diameter"]], "diameter_mm": full["fault.diameter"] * 1e3,
               "seed": m["labels"]["seed"], "revolutions": int(got["sa.revolutions"])}
        row.update({k: float(got["sa." + k]) for k in INDICATORS})
        for column, name in REGIME.items():
            x = got[name]
            row[column] = int(x) if column.endswith("class") else float(x) * (1e6 if column.endswith("_um") else 1.0)
        rows.append(row)
        variant = ((row["law"], row["profile_model"]), row["set"], row["grade"], row["case"])
        if m["record_sa"] and variant not in waves:
            waves[variant] = ens.sa(m["member"])
    return rows, waves, cases


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=str(ROOT / "out" / "paper_study"))
    ap.add_argument("--design", default=None, help="a design file to run and analyse instead of the paper's (docs/ensembles.md); "
                    "its dataset goes to OUT/dataset-HASH")
    ap.add_argument("--seeds", type=int, default=None, help="gear pairs per case (paper: 6)")
    ap.add_argument("--grades", default=None, help="comma-separated DIN grades for both sets (default: A at 10, B at 7)")
    ap.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--batch", type=int, default=None, help="runs per Dask task (default: about four tasks per worker)")
    ap.add_argument("--contact", default=None,
                    help="contact law: all (side by side), unilateral (the default, with corner contact), "
                         "unilateral-no-corner, or linear (the paper group's published simplification)")
    ap.add_argument("--profile-model", default=None,
                    help="profile model: all (side by side), as_manufactured (the default) or paper (the paper's model)")
    ap.add_argument("--indicator", default="kurtosis", help=f"the indicator of the PoD curves: one of {', '.join(INDICATORS)} (default kurtosis)")
    ap.add_argument("--fmu", default=str(FMU))
    args = ap.parse_args(argv)
    from . import ensemble

    if args.indicator not in INDICATORS:
        ap.error(f"--indicator {args.indicator}: one of {', '.join(INDICATORS)}")
    if args.design:
        given = [o for o, v in [("--seeds", args.seeds), ("--grades", args.grades), ("--contact", args.contact),
                                ("--profile-model", args.profile_model)] if v is not None]
        if given:
            ap.error(f"{', '.join(given)}: a design file names its own levels; give one or the other")
        try:
            text, source = pathlib.Path(args.design).read_text(), args.design
        except OSError as e:
            ap.error(f"--design: {e}")
    else:
        table = contact_laws(args.fmu)
        contact = args.contact or "all"
        if contact != "all" and contact not in table:
            ap.error(f"--contact {contact}: the FMU knows {', '.join(['all', *table])}")
        model_table = profile_models(args.fmu)
        pm = args.profile_model or "all"
        if pm != "all" and pm not in model_table:
            ap.error(f"--profile-model {pm}: the FMU knows {', '.join(['all', *model_table])}")
        try:
            grades = [int(g) for g in args.grades.split(",")] if args.grades else None
        except ValueError:
            ap.error(f"--grades {args.grades}: comma-separated whole numbers")
        seeds = 6 if args.seeds is None else args.seeds
        text = paper_design(seeds, grades, None if contact == "all" else [contact], None if pm == "all" else [pm], args.fmu)
        source = "the paper's design"
    # Checked against the FMU's own ranges before any cluster starts.
    try:
        design = ensemble.Design(text, args.fmu, source)
    except ensemble.DesignError as e:
        ap.error(f"{source}: " + "; ".join(e.problems))
    try:
        study_cases(design)
    except ValueError as e:
        ap.error(f"{source}: {e}")
    out = pathlib.Path(args.out)
    # A dataset per design and FMU: a rerun resumes its own, and other options or a rebuilt FMU
    # get a fresh one beside it.
    dataset = out / f"dataset-{hashlib.sha256((text + design.fmu_hash).encode()).hexdigest()[:12]}"
    t0 = time.time()
    try:
        ensemble.run(design, dataset, args.fmu, args.scheduler, args.batch)
    except (ensemble.DesignError, RuntimeError, ValueError, OSError) as e:
        print(f"geardyn-study: {e}", file=sys.stderr)
        print(f"geardyn-study: the members done so far are kept in {dataset}: the same command resumes", file=sys.stderr)
        sys.exit(2)
    print(f"dataset: {dataset}")
    rows, waves, cases = study_rows(design, ensemble.open(dataset), args.fmu)
    t1 = time.time()
    grades_by_set = {s: sorted({r["grade"] for r in rows if r["set"] == s}) for s in SETS}
    laws = list(dict.fromkeys(r["law"] for r in rows))
    models = list(dict.fromkeys(r["profile_model"] for r in rows))
    md = write_outputs(rows, waves, grades_by_set, out, len(design.seeds), laws, models, args.indicator, cases)
    TIMES["figures and tables"] = time.time() - t1
    print(md)
    phases = ", ".join(f"{k} {v:.1f} s" for k, v in TIMES.items())
    print(f"{len(rows)} members ({len(waves)} with their SA) in {time.time() - t0:.0f} s ({phases}); wrote {args.out}")


if __name__ == "__main__":
    main()
