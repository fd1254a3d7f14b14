"""Ensembles a researcher designs (docs/ensembles.md): any FMU parameter or input as a factor, a
labelled dataset in Parquet, resumable, own gears.

    geardyn-ensemble DESIGN.toml --out DIR [--scheduler ADDRESS] [--batch N]

A design's minimal form:

    seeds = 3                                # or a list: [0, 4, 9]
    [factors]                                # variable name -> levels, crossed with each other
    "gear.grade" = [7, 10]
    "fault.diameter" = [0.0, 1.5e-3]

Optional: `set = "B"` (start from set B's values; a list ["A", "B"] makes the set a factor), a
`[fixed]` table of constant values, `bodies = "steel-disc"` (derive the masses and inertias of
gears whose geometry the design changes), a `[[members]]` array of explicit members (crossed with
the factors and the seeds), an input's level as a time series (`{name = "ramp", time = [...],
value = [...]}`), and `[record]`: `settle_time` (s), `revolutions` (gear revolutions averaged;
default z_p, one hunting cycle), `sa` (true, or a list of seeds: record the SA waveform),
`signals` (`{variables = [...], rate = 25000.0, start = 0.5, stop = 0.6}`: raw signal windows)
and `input_step` (the longest communication step of a member with a time-series input).

Every name and level is checked against the FMU's model description before anything runs. The
dataset is written in committed chunks, so a killed run resumes where it stopped. From Python:

    from geardyn import ensemble
    ens = ensemble.open("DIR")
    ens.members                              # a pandas DataFrame, one row per member
    ens.subset(**{"gear.grade": 7}).members  # the members at one level
    ens.sa(3), ens.signals(3)                # member 3's SA waveform and signal window
"""
import argparse
import builtins
import hashlib
import itertools
import json
import math
import os
import pathlib
import sys
import time
import tomllib
import uuid

import numpy as np

from . import diagnostics as gd
from . import study as ps

FORMAT = 3
DENSITY = 7850.0  # kg/m^3, steel: the "steel-disc" bodies
#: what a member records beside its labels: the online indicators and the regime figures
RECORDED = ["sa." + k for k in ps.INDICATORS] + ["sa.revolutions"] + list(ps.REGIME.values())
#: the geometry that sets a gear's body, and the body parameters that must follow it
GEOMETRY = ["pinion.teeth", "gear.teeth", "module", "face_width", "pinion.bore_radius", "gear.bore_radius"]
BODIES = [f"{g}.{b}" for g in ("pinion", "gear") for b in ("mass", "polar_inertia", "transverse_inertia")]


class DesignError(ValueError):
    """A design that cannot run: every problem found, one per line."""

    def __init__(self, problems):
        self.problems = problems
        super().__init__("\n".join(problems))


def _variables(fmu):
    from fmpy import read_model_description

    md = read_model_description(str(fmu))
    enums = {t.name: {i.name: int(i.value) for i in t.items} for t in md.typeDefinitions}
    return md, {v.name: v for v in md.modelVariables}, enums


def _check_level(name, value, var, enums):
    """The level as the FMU takes it, or a problem naming the factor, the value and what is allowed."""
    where = f"{name} = {value!r}"
    if isinstance(value, dict) and var.causality == "input":
        return _check_series(name, value, var)
    if var.causality not in ("parameter", "input"):
        return None, f"{where}: {name} is {'an' if var.causality[0] in 'aeiou' else 'a'} {var.causality}, not a parameter or input"
    t = var.type
    if t == "Enumeration":
        items = enums[var.declaredType.name]
        if isinstance(value, str) and value in items:
            return items[value], None
        if isinstance(value, int) and not isinstance(value, bool) and value in items.values():
            return value, None
        return None, f"{where}: allowed {', '.join(f'{k} ({v})' for k, v in items.items())}"
    if t == "Boolean":
        return (value, None) if isinstance(value, bool) else (None, f"{where}: allowed true or false")
    if t == "String":
        return (value, None) if isinstance(value, str) else (None, f"{where}: allowed a string")
    if t == "Integer":
        ok = isinstance(value, int) and not isinstance(value, bool)
        kind = "an integer"
    else:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
        kind = "a finite number"
    lo, hi = (float(var.min) if var.min is not None else -math.inf), (float(var.max) if var.max is not None else math.inf)
    if not ok:
        return None, f"{where}: allowed {kind} in [{var.min}, {var.max}]"
    if not lo <= value <= hi:
        return None, f"{where} is out of range: allowed [{var.min}, {var.max}]"
    return (int(value) if t == "Integer" else float(value)), None


def _check_series(name, series, var):
    """An input's level as a time series: {name (optional), time = [...], value = [...]},
    linearly interpolated, held at its ends, and sampled at the start of each communication step."""
    where = f"{name} = {series.get('name', series)!r}"
    if set(series) - {"name", "time", "value"} or not {"time", "value"} <= set(series):
        return None, f"{where}: a time series is a table of time and value (and an optional name)"
    t, v = series["time"], series["value"]
    num = (int, float)
    if not (isinstance(t, list) and isinstance(v, list) and len(t) == len(v) >= 1
            and all(isinstance(x, num) and not isinstance(x, bool) and math.isfinite(x) for x in t + v)):
        return None, f"{where}: time and value must be lists of finite numbers of the same length"
    if any(b <= a for a, b in zip(t, t[1:])) or t[0] < 0:
        return None, f"{where}: times must start at or after 0 and increase"
    lo, hi = (float(var.min) if var.min is not None else -math.inf), (float(var.max) if var.max is not None else math.inf)
    bad = [x for x in v if not lo <= x <= hi]
    if bad:
        return None, f"{where}: value {bad[0]} is out of range: allowed [{var.min}, {var.max}]"
    label = series.get("name")
    if label is not None and not isinstance(label, str):
        return None, f"{where}: its name must be a string"
    return {"name": label or json.dumps([t, v], separators=(",", ":")), "time": [float(x) for x in t],
            "value": [float(x) for x in v]}, None


def _series(level):
    """A time-series level as a function of time (np.interp: linear, held at the ends)."""
    t, v = np.asarray(level["time"]), np.asarray(level["value"])
    return lambda time: float(np.interp(time, t, v))


def steel_disc(values, problems=None):
    """Masses and inertias of both gears as solid steel discs of their pitch diameter with their
    bore (density 7850 kg/m^3): m = rho pi (r^2 - r_i^2) b, J = m (r^2 + r_i^2) / 2, and about a
    diameter m (3 (r^2 + r_i^2) + b^2) / 12."""
    out = {}
    m_n, b = values["module"], values["face_width"]
    for g in ("pinion", "gear"):
        r, ri = m_n * values[f"{g}.teeth"] / 2, values[f"{g}.bore_radius"]
        if ri >= r and problems is not None:
            problems.append(f"{g}.bore_radius = {ri}: a steel-disc body needs it below the pitch radius {r} m")
        mass = DENSITY * math.pi * (r * r - ri * ri) * b
        out |= {f"{g}.mass": mass, f"{g}.polar_inertia": mass * (r * r + ri * ri) / 2,
                f"{g}.transverse_inertia": mass * (3 * (r * r + ri * ri) + b * b) / 12}
    return out


class Design:
    """A checked design: its members as start values, in a fixed order, each with a key."""

    def __init__(self, text, fmu=ps.FMU, source="design"):
        try:
            d = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise DesignError([f"{source}: not TOML: {e}"]) from None
        problems = []
        known = {"seeds", "factors", "fixed", "set", "bodies", "members", "record"}
        problems += [f"{source}: unknown key {k!r} (allowed: {', '.join(sorted(known))})" for k in d if k not in known]
        for table in ("fixed", "factors", "record"):
            if not isinstance(d.get(table, {}), dict):
                raise DesignError(problems + [f"{table}: a table ([{table}]), not {d[table]!r}"])
        md, variables, enums = _variables(fmu)
        self.guid, self.version = md.guid, md.generationTool
        # The FMU's bytes: a folder is resumed only by the very FMU that began it.
        self.fmu_hash = hashlib.sha256(pathlib.Path(fmu).read_bytes()).hexdigest()[:16]
        sets = d.get("set", "A")
        set_factor = isinstance(sets, list)
        sets = sets if set_factor else [sets]
        if not sets or any(x not in ("A", "B") for x in sets) or len(set(sets)) != len(sets):
            problems.append(f"set = {d['set']!r}: allowed \"A\", \"B\" or a list of them, each once")
            sets = ["A"]
        bases = {"A": {}, "B": json.loads(ps.SET_B.read_text()) if "B" in sets else {}}

        def check(name, value):
            if name not in variables:
                problems.append(f"{name}: no such variable in {md.modelName}'s model description")
                return None
            v, problem = _check_level(name, value, variables[name], enums)
            if problem:
                problems.append(problem)
            return v

        fixed = {n: check(n, v) for n, v in d.get("fixed", {}).items()}
        factors = {}
        for name, levels in d.get("factors", {}).items():
            if not isinstance(levels, list) or not levels:
                problems.append(f"factors.{name}: a non-empty list of levels, not {levels!r}")
                continue
            factors[name] = [check(name, v) for v in levels]
        seeds = d.get("seeds", 1)
        if isinstance(seeds, int) and not isinstance(seeds, bool) and seeds >= 1:
            seeds = list(range(seeds))
        elif not (isinstance(seeds, list) and seeds and all(isinstance(s, int) and not isinstance(s, bool) and 0 <= s <= 2**31 - 1 for s in seeds)):
            problems.append(f"seeds = {seeds!r}: allowed a count >= 1 or a list of integers in [0, 2147483647]")
            seeds = []
        if "seed" in factors or "seed" in fixed:
            problems.append("seed: give the seeds as `seeds`, not as a factor")
        if "sa.settle_time" in factors or "sa.settle_time" in fixed:
            problems.append("sa.settle_time: give it as record.settle_time")
        problems += [f"{n}: in both [fixed] and [factors]" for n in fixed if n in factors]
        explicit = d.get("members")
        if explicit is not None:
            if not (isinstance(explicit, list) and explicit and all(isinstance(m, dict) for m in explicit)):
                raise DesignError(problems + ["members: a non-empty array of tables ([[members]])"])
            member_rows = [{n: check(n, v) for n, v in m.items()} for m in explicit]
            member_names = sorted({n for m in explicit for n in m})
            if "seed" in member_names:
                problems.append("seed: give the seeds as `seeds`, not in [[members]]")
            if "sa.settle_time" in member_names:
                problems.append("sa.settle_time: give it as record.settle_time, not in [[members]]")
            problems += [f"{n}: in both [[members]] and [factors] or [fixed]" for n in member_names if n in factors or n in fixed]
        else:
            member_rows, member_names = [{}], []
        # The explicit members, crossed with the factors (and below with the sets and seeds).
        names = (["set"] if set_factor else []) + member_names + list(factors)
        rows = [m | dict(zip(factors, combo)) for m in member_rows for combo in itertools.product(*factors.values())]
        # A series' name labels it: two different series may not share one.
        series = {}
        for r in rows:
            for n, v in r.items():
                if isinstance(v, dict) and series.setdefault((n, v["name"]), v) != v:
                    problems.append(f"{n} = {v['name']}: two different time series share this name")
        self._record(d.get("record", {}), variables, problems)
        if isinstance(self.sa, list):
            problems += [f"record.sa: seed {x} is not among the design's seeds" for x in self.sa if x not in seeds]
        # Own gears: bodies that follow the geometry, or a refusal naming what is missing.
        changed = sorted(n for n in GEOMETRY if n in names or n in fixed)
        given = {n for n in BODIES if n in names or n in fixed}
        self.bodies = d.get("bodies")
        if self.bodies not in (None, "steel-disc"):
            problems.append(f"bodies = {self.bodies!r}: allowed \"steel-disc\"")
        if self.bodies == "steel-disc" and given:
            problems.append(f"bodies = \"steel-disc\" derives {', '.join(sorted(given))}: give them or derive them, not both")
        if changed and self.bodies is None and given != set(BODIES):
            problems.append(f"{', '.join(changed)} change the gears, but not their bodies: give {', '.join(sorted(set(BODIES) - given))}, "
                            "or bodies = \"steel-disc\" to derive them (docs/ensembles.md)")
        if problems:
            raise DesignError(list(dict.fromkeys(problems)))
        self.defaults = {n: _start(v) for n, v in variables.items() if v.causality in ("parameter", "input")}
        self.factors, self.seeds, self.text = names, seeds, text
        self.members = []
        keys = {}
        # A factor with a time-series level is labelled by text throughout (one column, one type).
        textual = {n for n in names if any(isinstance(r.get(n), dict) for r in rows)}
        for gear_set in sets:
            for row in rows:
                for seed in seeds:
                    values = bases[gear_set] | fixed | row | {"seed": seed, "sa.settle_time": float(self.settle)}
                    if self.bodies == "steel-disc":
                        values |= steel_disc(self.defaults | values, problems)
                    full = self.defaults | values
                    speed = full["motor.speed"]
                    if isinstance(speed, dict) or abs(speed) < 1.0:
                        problems.append(f"motor.speed = {speed if not isinstance(speed, dict) else speed['name']}: a constant of at least "
                                        "1 rad/s in magnitude, for the run's length to follow from its revolutions")
                        continue
                    stop, revolution = self._duration(full)
                    record_sa = self.sa is True or (isinstance(self.sa, list) and seed in self.sa)
                    step, steps = self.grid(full, stop, revolution, record_sa, problems)
                    # The key names what the member computes and records: every value (defaults
                    # too, so a default given explicitly is the same run), run length, grid.
                    key = hashlib.sha256(json.dumps([full, stop, step, record_sa, self.signals], sort_keys=True).encode()).hexdigest()[:16]
                    labels = ({"set": gear_set} if set_factor else {}) | {n: _label(row[n], n in textual) for n in row} | {"seed": seed}
                    if key in keys:
                        problems.append(f"members {keys[key]} and {labels} are the same run: give each level once")
                    keys[key] = labels
                    self.members.append({"member": len(self.members), "key": key, "labels": labels, "values": values, "stop": stop, "set": gear_set,
                                         "step": step, "steps": steps, "record_sa": record_sa,
                                         "record": self.record,
                                         # The SA as the FMU defines it: points, settling time, sensor rate.
                                         "sa_args": (int(full["sa.points_per_revolution"]), float(self.settle),
                                                     full["sensor.sample_rate"] or 1.0 / full["solver.step"])})
        if problems:
            raise DesignError(list(dict.fromkeys(problems)))

    def _record(self, record, variables, problems):
        """What every member records beside its indicators: [record] of the design."""
        self.record = {"signals": None}
        allowed = ("settle_time", "revolutions", "sa", "signals", "input_step")
        problems += [f"record.{k}: unknown (allowed: {', '.join(allowed)})" for k in record if k not in allowed]
        self.settle = record.get("settle_time", ps.SETTLE)
        self.revolutions = record.get("revolutions")
        if not (isinstance(self.settle, (int, float)) and not isinstance(self.settle, bool) and 0 <= self.settle < 1e4):
            problems.append(f"record.settle_time = {self.settle!r}: allowed a time in [0, 1e4) s")
            self.settle = ps.SETTLE
        if self.revolutions is not None and not (isinstance(self.revolutions, int) and not isinstance(self.revolutions, bool) and self.revolutions >= 1):
            problems.append(f"record.revolutions = {self.revolutions!r}: allowed a whole number >= 1")
            self.revolutions = None
        self.sa = record.get("sa", False)
        if not (isinstance(self.sa, bool) or (isinstance(self.sa, list) and all(isinstance(x, int) and not isinstance(x, bool) for x in self.sa))):
            problems.append(f"record.sa = {self.sa!r}: allowed true, false or a list of seeds")
            self.sa = False
        self.input_step = record.get("input_step", 1e-3)
        if not (isinstance(self.input_step, (int, float)) and not isinstance(self.input_step, bool) and 1e-7 <= self.input_step <= 1.0):
            problems.append(f"record.input_step = {self.input_step!r}: allowed a time in [1e-7, 1] s")
            self.input_step = 1e-3
        sig = record.get("signals")
        self.signals = None
        if sig is not None:
            if not isinstance(sig, dict):
                problems.append("record.signals: a table {variables = [...], rate = ..., start = ..., stop = ...}")
                return
            extra = set(sig) - {"variables", "rate", "start", "stop"}
            problems += [f"record.signals.{k}: unknown (allowed: variables, rate, start, stop)" for k in sorted(extra)]
            names = sig.get("variables")
            if not (isinstance(names, list) and names and all(isinstance(n, str) for n in names)):
                problems.append(f"record.signals.variables = {names!r}: a non-empty list of variable names")
                names = []
            for n in names:
                if n not in variables:
                    problems.append(f"record.signals.variables: {n}: no such variable")
                elif variables[n].type != "Real":
                    problems.append(f"record.signals.variables: {n} is {variables[n].type}: only Real signals are recorded")
            rate, start, stop = sig.get("rate", 25_000.0), sig.get("start", self.settle), sig.get("stop")
            num = (int, float)
            if not (isinstance(rate, num) and not isinstance(rate, bool) and 1.0 <= rate <= 125_000.0):
                problems.append(f"record.signals.rate = {rate!r}: allowed [1, 125000] Hz (at most one sample per solver step)")
                rate = 25_000.0
            if not (isinstance(start, num) and not isinstance(start, bool) and start >= 0):
                problems.append(f"record.signals.start = {start!r}: allowed a time >= 0 s")
                start = 0.0
            if stop is not None and not (isinstance(stop, num) and not isinstance(stop, bool) and stop > start):
                problems.append(f"record.signals.stop = {stop!r}: allowed a time after start ({start} s)")
                stop = None
            self.signals = {"variables": names, "rate": float(rate), "start": float(start), "stop": None if stop is None else float(stop)}
        self.record = {"signals": self.signals}

    def grid(self, values, stop, revolution, record_sa=False, problems=None):
        """A member's communication step and step count (study.whole_steps). Steps are whole
        multiples of the solver's step, so every member's trajectory is the same bits whatever it
        records, and at most 0.04 of a gear revolution, so every member averages exactly its
        revolutions: about 20 steps for the indicators alone; the sensor's period where the SA is
        recorded (its samples are read once each); with signals, the sensor's period wherever
        the design records an SA, else the signals' period in whole solver steps; at most
        record.input_step with a time-series input."""
        solver = values["solver.step"]
        rate = values["sensor.sample_rate"]
        sensor = 1.0 / rate if rate > 0 else solver
        periods = []
        if record_sa or (self.signals and self.sa is not False):
            if sensor < solver * (1 - 1e-9) and problems is not None:
                problems.append(f"sensor.sample_rate = {rate}: recording the SA needs a sample period of at least solver.step = {solver} s")
            periods.append(max(sensor, solver))
        elif self.signals:
            periods.append(solver * max(1, round(1.0 / self.signals["rate"] / solver)))
        if any(isinstance(v, dict) for v in values.values()):
            periods.append(max(self.input_step, solver))
        return ps.whole_steps(stop, solver, min(periods + [stop / 20, ps.STEP_SHARE * revolution]))

    def _duration(self, values):
        """The settling time and whole gear revolutions of the gears actually simulated."""
        zp, zg = values["pinion.teeth"], values["gear.teeth"]
        revolution = 2 * math.pi / (abs(values["motor.speed"]) * zp / zg)
        return self.settle + ((self.revolutions or zp) + 1.05) * revolution, revolution

    def simulated_time(self):
        return sum(m["stop"] for m in self.members)


def _label(level, textual=False):
    """A level as its dataset column holds it: a time series by its name, and a constant level
    of a factor that also has series as its number's text."""
    if isinstance(level, dict):
        return level["name"]
    return repr(level) if textual else level


def _start(v):
    if v.start is None:
        return None
    return {"Real": float, "Integer": int, "Enumeration": int}.get(v.type, lambda x: x)(v.start) if v.type != "Boolean" else v.start in ("true", "1", True)


def run_member(fmu, member):
    """One member through the FMU: {"row": its labels, the online indicators, the regime figures,
    the wall time; "sa": its SA waveform or None; "signals": its signal window or None}."""
    t0 = time.perf_counter()
    values = member["values"]
    record_sa, signals = member["record_sa"], member["record"]["signals"]
    inputs = {n: _series(v) for n, v in values.items() if isinstance(v, dict)}
    # A series' value at t = 0 is also its start value: the FMU initialises (its static
    # equilibrium) there.
    constant = {n: v for n, v in values.items() if not isinstance(v, dict)} | {n: f(0.0) for n, f in inputs.items()}
    # What is needed after every step, and what only at the end.
    outputs = list(gd.SENSOR_OUTPUTS) if record_sa else []
    if signals:
        outputs += [n for n in signals["variables"] if n not in outputs]
    step, steps = member["step"], member["steps"]
    try:
        r = ps.runner(fmu).run(constant, steps * step, steps, outputs, inputs=inputs, step=step, final=RECORDED)
    except ValueError as e:
        raise ValueError(f"member {member['member']} ({', '.join(f'{k} = {v}' for k, v in member['labels'].items())}): {e}") from None
    row = {"member": member["member"], "key": member["key"]} | member["labels"]
    for name in RECORDED:
        x = r[name][-1]
        row[name] = int(x) if name in ("sa.revolutions", "pinion.inspected_grade", "gear.inspected_grade") else float(x)
    sa = None
    if record_sa:
        points, settle, rate = member["sa_args"]
        sa, _ = gd.sensor_average(r["sensor.time"], r["sensor.angle"], r["sensor.acceleration"], points, settle, rate)
    window = None
    if signals:
        every = max(1, round(1.0 / signals["rate"] / step))
        t = r["time"]
        inside = (t >= signals["start"] - 1e-12) & (t <= (signals["stop"] if signals["stop"] is not None else t[-1]) + 1e-12)
        pick = np.flatnonzero(inside)
        pick = pick[(pick - pick[0]) % every == 0] if len(pick) else pick
        window = {"time": t[pick]} | {n: r[n][pick] for n in signals["variables"]}
    row["wall_time"] = time.perf_counter() - t0
    return {"row": row, "sa": sa, "signals": window}


def _done_keys(out):
    import pyarrow.parquet as pq

    done = set()
    for f in sorted((out / "chunks").glob("chunk-*.parquet")):
        done |= set(pq.read_table(f, columns=["key"]).column("key").to_pylist())
    return done


def _commit(frame, path):
    """A Parquet file written aside, synced, then renamed: either whole or absent."""
    tmp = path.with_name(path.name + ".part")
    frame.to_parquet(tmp, index=False)
    with builtins.open(tmp, "rb") as f:
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _write_chunk(out, results, meta):
    """One committed chunk of members. Its waveforms and signal windows go first, under the same
    name; the members' file is the commit, so a chunk counts only once it is there, whole."""
    import pandas as pd

    rows = [r["row"] for r in results]
    # Named by its first member and a random part: two chunks never share a name.
    name = f"chunk-{min(r['member'] for r in rows):07d}-{uuid.uuid4().hex[:12]}.parquet"
    waves = [r for r in results if r["sa"] is not None]
    if waves:
        (out / "sa").mkdir(exist_ok=True)
        _commit(pd.DataFrame({"member": [r["row"]["member"] for r in waves], "key": [r["row"]["key"] for r in waves],
                              "sa": [np.asarray(r["sa"], dtype=float) for r in waves]}), out / "sa" / name)
    windows = [r for r in results if r["signals"] is not None]
    if windows:
        (out / "signals").mkdir(exist_ok=True)
        cols = {"member": [r["row"]["member"] for r in windows], "key": [r["row"]["key"] for r in windows]}
        for n in windows[0]["signals"]:
            cols[n] = [np.asarray(r["signals"][n], dtype=float) for r in windows]
        _commit(pd.DataFrame(cols), out / "signals" / name)
    frame = pd.DataFrame(rows)
    for k, v in meta.items():
        frame[k] = v
    _commit(frame, out / "chunks" / name)


def _sweep(out):
    """Leftovers of a killed run: parts never renamed, and waveforms whose chunk never committed."""
    for f in out.glob("*/*.part"):
        f.unlink()
    committed = {f.name for f in (out / "chunks").glob("chunk-*.parquet")}
    for sub in ("sa", "signals"):
        for f in (out / sub).glob("chunk-*.parquet"):
            if f.name not in committed:
                f.unlink()


def run(design, out, fmu=ps.FMU, scheduler=None, batch=None, log=print):
    """Run every member not yet in `out`; returns the number run now."""
    out = pathlib.Path(out)
    meta_file = out / "design.json"
    done = _done_keys(out) if (out / "chunks").is_dir() else set()
    if meta_file.exists():
        held = json.loads(meta_file.read_text())
        if (held["guid"], held["version"], held.get("fmu")) != (design.guid, design.version, design.fmu_hash):
            raise DesignError([f"{out} was made by another FMU ({held['version']}, GUID {held['guid']}, file {held.get('fmu')}); "
                               "choose another --out"])
    # A design may grow (more seeds, more levels) over a folder; one that drops done members may not.
    foreign = done - {m["key"] for m in design.members}
    if foreign:
        raise DesignError([f"{out} holds {len(foreign)} members this design does not have; choose another --out"])
    (out / "chunks").mkdir(parents=True, exist_ok=True)
    _sweep(out)
    for name, text in [("design.toml", design.text),
                       ("design.json", json.dumps({"format": FORMAT, "guid": design.guid, "version": design.version, "fmu": design.fmu_hash,
                                                   "factors": design.factors, "members": len(design.members),
                                                   # The design's order: members are numbered by it when the folder is read.
                                                   "keys": [m["key"] for m in design.members]}, indent=1))]:
        tmp = out / (name + ".part")
        tmp.write_text(text)
        os.replace(tmp, out / name)
    todo = [m for m in design.members if m["key"] not in done]
    sim = sum(m["stop"] for m in todo)
    log(f"{len(design.members)} members ({len(done)} already done, {len(todo)} to run): {sim:.0f} s of simulated time")
    if not todo:
        return 0
    # The estimate from a measured rate: one member run here first (its result is kept), after
    # the FMU is loaded, so that the rate is a run's.
    ps.runner(fmu)
    # The probe is of the most common kind: a member that records a waveform steps at the
    # sensor's rate and costs about twice one that does not.
    recording = sum(m["record_sa"] for m in todo) * 2 > len(todo)
    first = next(m for m in todo if m["record_sa"] == recording)
    probe = run_member(fmu, first)
    _write_chunk(out, [probe], {"guid": design.guid, "version": design.version})
    rate = first["stop"] / probe["row"]["wall_time"]
    workers = os.cpu_count() or 1
    rest = [m for m in todo if m is not first]
    log(f"measured {rate:.1f} simulated s per wall s; estimate {sum(m['stop'] for m in rest) / rate / workers:.0f} s on {workers} local workers")
    if rest:
        meta = {"guid": design.guid, "version": design.version}
        ps.dask_map(run_member, [(m,) for m in rest], fmu, scheduler, desc="members", batch=batch,
                    on_batch=lambda rows: _write_chunk(out, rows, meta), unit="member")
    return len(todo)


class Ensemble:
    """A dataset's members, as written by `run`: `.members` (pandas), `.sa(member)`,
    `.signals(member)`, `.subset(**levels)`."""

    def __init__(self, members, meta, path):
        self.members, self.meta, self.path = members, meta, path
        self.factors = meta["factors"]

    def subset(self, **levels):
        """The members at the given levels, e.g. `subset(**{"gear.grade": 7, "seed": 2})`."""
        m = self.members
        for name, value in levels.items():
            if name not in m.columns:
                raise KeyError(f"{name}: not a label of this ensemble ({', '.join(self.factors + ['seed'])})")
            m = m[m[name] == value]
        return Ensemble(m, self.meta, self.path)

    def complete(self):
        return bool(len(self.members)) and self.members["key"].nunique() == self.meta["members"]

    def _recorded(self, sub, member):
        import pyarrow.parquet as pq

        rows = self.members[self.members["member"] == member]
        if not len(rows):
            raise KeyError(f"member {member}: not in this ensemble")
        key = rows["key"].iloc[0]
        # The chunk that holds the member holds its recordings, under the same name.
        for f in sorted((self.path / "chunks").glob("chunk-*.parquet")):
            rec = self.path / sub / f.name
            if rec.exists():
                t = pq.read_table(rec, filters=[("key", "=", key)])
                if t.num_rows:
                    return t.to_pylist()[0]
        raise KeyError(f"member {member}: no {'SA waveform' if sub == 'sa' else 'signal window'} recorded (record.{sub} in the design)")

    def sa(self, member):
        """Member's synchronous average (numpy, sa.points_per_revolution values over one gear
        revolution from angle 0): the FMU's average of its sensor's samples (docs/model.md §9)."""
        return np.asarray(self._recorded("sa", member)["sa"])

    def signals(self, member):
        """Member's recorded signal window, a pandas DataFrame: time and each variable."""
        import pandas as pd

        rec = self._recorded("signals", member)
        return pd.DataFrame({k: np.asarray(v) for k, v in rec.items() if k not in ("member", "key")})


def open(path):  # noqa: A001 - the datastore's verb
    """The ensemble in a dataset folder."""
    import pandas as pd

    path = pathlib.Path(path)
    meta = json.loads((path / "design.json").read_text())
    files = sorted((path / "chunks").glob("chunk-*.parquet"))
    members = pd.concat([pd.read_parquet(f) for f in files], ignore_index=True) if files else pd.DataFrame()
    if len(members):
        # Numbered by the design last run over the folder: one that grew renumbers its members.
        # (A folder of format 2, before the keys were kept, keeps the numbers it was written with.)
        if "keys" in meta:
            order = {k: i for i, k in enumerate(meta["keys"])}
            members["member"] = members["key"].map(order).astype("int64")
        members = members.sort_values("member").reset_index(drop=True)
    return Ensemble(members, meta, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("design", help="the design, a TOML file (docs/ensembles.md)")
    ap.add_argument("--out", required=True, help="the dataset folder (a rerun resumes it)")
    ap.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--batch", type=int, default=None, help="members per Dask task")
    ap.add_argument("--fmu", default=str(ps.FMU))
    args = ap.parse_args(argv)
    try:
        design = Design(pathlib.Path(args.design).read_text(), args.fmu, args.design)
    except (OSError, DesignError) as e:
        print(f"geardyn-ensemble: {args.design}:", file=sys.stderr)
        for line in str(e).splitlines():
            print(f"  {line}", file=sys.stderr)
        return 2
    try:
        n = run(design, args.out, args.fmu, args.scheduler, args.batch)
    except (DesignError, ValueError, RuntimeError, OSError) as e:
        print(f"geardyn-ensemble: {e}", file=sys.stderr)
        print(f"geardyn-ensemble: the members done so far are kept in {args.out}: after a fix, the same command resumes", file=sys.stderr)
        return 2
    ens = open(args.out)
    print(f"{n} members run; {len(ens.members)} of {ens.meta['members']} in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
