"""A fuzzer of GearDyn.fmu's C interface: random FMI 2.0 call sequences, judged against a model of
the standard's Co-Simulation state machine written here from the standard (not from the FMU's
code), and mutated serialized states. Through FMI 3.0 (`--fmi 3`, GearDyn3.fmu) the same calls
and Configuration Mode and the structural parameter's sets are judged against FMI 3.0's table,
also written here from the standard. The fuzzer catches wrong OKs, crashes and hangs; a refusal
of a legal call it does not judge (the FMU may refuse a value combination).

    .venv/bin/python tests/fuzz/fuzz_fmi.py [--seconds 20] [--seed 1] [--fmu target/fmu/GearDyn.fmu] [--fmi 2|3]

A run fails on
- a crash (the child process dies),
- a hang (a call that does not return within the per-call watchdog, 20 s),
- an OK where the standard or the README requires an error: a call outside its states, a value
  out of its declared range, a step of h <= 0 or from another time, a set of an output or of a
  fixed parameter after initialisation, bytes that are not a whole state;
- a value read with OK that is not finite.
Every failing sequence is written to tests/fuzz/regressions/ and replayed by the tests from then
on. The seeded corpus in tests/fuzz/corpus/ is run first, then mutations of it and random
sequences. Python and ctypes drive the FMU as real importers do (fmpy's bindings), and a crash
or a hang can only be judged from outside the process, so each run is a child the parent watches.
"""
import argparse
import json
import math
import multiprocessing as mp
import pathlib
import random
import struct
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
CORPUS = ROOT / "tests" / "fuzz" / "corpus"
REGRESSIONS = ROOT / "tests" / "fuzz" / "regressions"
WATCHDOG = 20.0

# The FMI 2.0 Co-Simulation state machine (FMI 2.0.x, section 4.2.4): where each call is allowed.
INST, INIT, STEP, TERM, ERR = "instantiated", "initializationMode", "stepComplete", "terminated", "error"
ALLOWED = {
    "setupExperiment": {INST},
    "enterInitializationMode": {INST},
    "exitInitializationMode": {INIT},
    "terminate": {STEP},
    "reset": {INST, INIT, STEP, TERM, ERR},
    "getReal": {INIT, STEP, TERM, ERR},
    "setReal": {INST, INIT, STEP},
    "doStep": {STEP},
    "getFMUstate": {INST, INIT, STEP, TERM, ERR},
    "setFMUstate": {INST, INIT, STEP, TERM, ERR},
    "freeFMUstate": {INST, INIT, STEP, TERM, ERR},
    "serialize": {INST, INIT, STEP, TERM, ERR},
    "deserialize": {INST, INIT, STEP, TERM, ERR},
    "getStatus": {STEP, TERM},  # masters read fmi2Terminated after a termination
}
CALLS = list(ALLOWED)
# The FMI 3.0 Co-Simulation state machine (FMI 3.0, section 2.3, without event mode), written out
# from the standard: Step Mode for stepComplete, and Configuration Mode, where only structural
# parameters may be set; variables and FMU states may be read from Instantiated on (start values).
# FMI 3.0 has no fmi2SetupExperiment (its times come with fmi3EnterInitializationMode, so the
# sequence's setupExperiment only sets the start the next enterInitializationMode passes) and no
# fmi2GetStatus (skipped). Setting the structural parameter in Instantiated is GearDyn's
# documented leniency (fmpy sets start values there), so it is allowed here too.
CONF = "configurationMode"
ANY3 = {INST, CONF, INIT, STEP, TERM, ERR}
ALLOWED3 = ALLOWED | {
    "setupExperiment": ANY3, "getStatus": ANY3, "reset": ANY3,
    "getReal": ANY3, "getFMUstate": ANY3, "setFMUstate": ANY3, "freeFMUstate": ANY3,
    "serialize": ANY3, "deserialize": ANY3,
    "enterConfigurationMode": {INST}, "exitConfigurationMode": {CONF}, "setStructural": {INST, CONF},
}
CALLS3 = list(ALLOWED3)
STRUCTURAL = "sa.points_per_revolution"


class Fmi3:
    """GearDyn3.fmu through fmpy's FMU3Slave, under the FMI 2.0 names the sequences use."""

    def __init__(self, md, fmu_dir):
        from fmpy.fmi3 import FMU3Slave

        self.s = FMU3Slave(guid=md.guid, unzipDirectory=fmu_dir, modelIdentifier="GearDyn", instanceName="fuzz")
        self.s.instantiate(logMessage=lambda *a: None)
        self.start = 0.0

    def setupExperiment(self, startTime):
        self.start = startTime

    def enterInitializationMode(self):
        self.s.enterInitializationMode(startTime=self.start)

    def getReal(self, vrs):
        return self.s.getFloat64(vrs)

    def setReal(self, vrs, values):
        self.s.setFloat64(vrs, values)

    def getFMUstate(self):
        return self.s.getFMUState()

    def setFMUstate(self, st):
        self.s.setFMUState(st)

    def freeFMUstate(self, st):
        self.s.freeFMUState(st)

    def serializeFMUstate(self, st):
        return self.s.serializeFMUState(st)

    def deSerializeFMUstate(self, data):
        return self.s.deserializeFMUState(data)

    def getStatus(self, kind):
        pass

    def setStructural(self, vr, value):
        self.s.setUInt64([vr], [value])

    def __getattr__(self, name):  # exitInitializationMode, terminate, reset, doStep, freeInstance
        return getattr(self.s, name)


def variables(md):
    out = {}
    for v in md.modelVariables:
        # FMI 2.0's Real, FMI 3.0's Float64 scalars (its arrays hold more than one value).
        if v.type in ("Real", "Float64") and not v.dimensions:
            lo = float(v.min) if v.min is not None else -math.inf
            hi = float(v.max) if v.max is not None else math.inf
            out[v.name] = (v.valueReference, v.causality, v.variability, lo, hi)
    return out


def random_call(rng, reals, calls=CALLS):
    name = rng.choice(calls)
    if name == "setStructural":
        return [name, rng.choice([16, 512, 1024, 65536, 15, 70000, 2**40])]
    if name == "setupExperiment":
        return [name, rng.choice([0.0, 0.0, 0.5, -1.0])]
    if name in ("getReal", "setReal"):
        var = rng.choice(sorted(reals))
        lo, hi = reals[var][3], reals[var][4]
        value = rng.choice([
            lo if math.isfinite(lo) else -1.0, hi if math.isfinite(hi) else 1.0,
            (lo + hi) / 2 if math.isfinite(lo + hi) else 0.0,
            hi * 2 + 1 if math.isfinite(hi) else 1e300, lo - 1 if math.isfinite(lo) else -1e300, float("nan"), float("inf"),
        ])
        return [name, var, value]
    if name == "doStep":
        return [name, rng.choice(["now", "now", "now", "wrong"]), rng.choice([1e-4, 2.5e-6, 1e-3, 0.0, -1e-3, 3.3e-5])]
    if name in ("setFMUstate", "freeFMUstate"):
        return [name, rng.randrange(4)]
    if name == "deserialize":
        return [name, rng.choice(["whole", "truncated", "junk", "empty", "mutated"]), rng.randrange(1 << 30)]
    if name == "getStatus":
        return [name, rng.randrange(5)]
    return [name]


def run_sequence(fmu_dir, md, reals, seq, progress):
    """Run one sequence on a fresh instance; returns the list of violations."""
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave

    sys.path.insert(0, str(ROOT / "tests" / "python"))
    from conftest import Log, callbacks

    fmi3 = md.fmiVersion == "3.0"
    allowed = ALLOWED3 if fmi3 else ALLOWED
    structural_vr = next((v.valueReference for v in md.modelVariables if v.name == STRUCTURAL), None)
    if fmi3:
        s = Fmi3(md, fmu_dir)
    else:
        s = FMU2Slave(guid=md.guid, unzipDirectory=fmu_dir, modelIdentifier="GearDyn", instanceName="fuzz")
        s.instantiate(callbacks=callbacks(Log()))
    state, t = INST, 0.0
    states, saved_meta = [], []
    violations = []
    for k, call in enumerate(seq):
        progress(k)
        name = call[0]
        if name not in allowed:
            continue  # a 3.0 call in a 2.0 run (a shared regression)
        ok_required_error = name not in ("reset",) and state not in allowed[name]
        why = f"{name} in state {state}"
        try:
            if name == "setupExperiment":
                s.setupExperiment(startTime=call[1])
                if not math.isfinite(call[1]) and not fmi3:
                    ok_required_error, why = True, "setupExperiment with a non-finite start"
                if fmi3:
                    continue  # only the start of the next enterInitializationMode
            elif name == "enterInitializationMode":
                if fmi3 and not math.isfinite(s.start):
                    ok_required_error, why = True, "enterInitializationMode with a non-finite start"
                s.enterInitializationMode()
            elif name == "exitInitializationMode":
                s.exitInitializationMode()
            elif name == "terminate":
                s.terminate()
            elif name == "reset":
                s.reset()
            elif name == "getReal":
                value = s.getReal([reals[call[1]][0]])[0]
                if not math.isfinite(value):
                    # A value read with fmi2OK is a number, never NaN or infinity.
                    violations.append(f"call {k}: getReal {call[1]} = {value} with fmi2OK")
            elif name == "setReal":
                vr, caus, variab, lo, hi = reals[call[1]]
                v = call[2]
                if not (math.isfinite(v) and lo <= v <= hi):
                    ok_required_error, why = True, f"setReal {call[1]} = {v} outside [{lo}, {hi}]"
                if caus in ("output", "calculatedParameter", "local", "independent"):
                    ok_required_error, why = True, f"setReal of {caus} {call[1]}"
                if caus == "parameter" and variab == "fixed" and state == STEP:
                    ok_required_error, why = True, f"setReal of fixed parameter {call[1]} after initialisation"
                s.setReal([vr], [v])
            elif name == "doStep":
                h = call[2]
                at = t if call[1] == "now" else t + 0.123
                if h <= 0 or call[1] == "wrong":
                    ok_required_error, why = True, f"doStep(t = {at}, h = {h}) at time {t}"
                s.doStep(currentCommunicationPoint=at, communicationStepSize=h)
                t = at + h
            elif name == "getFMUstate":
                states.append(s.getFMUstate())
                saved_meta.append((state, t))
            elif name == "setFMUstate":
                if not states:
                    continue
                i = call[1] % len(states)
                s.setFMUstate(states[i])
                if call[2:] == ["refused"]:
                    # A regression's crafted state must stay refused, or its check has moved.
                    violations.append(f"call {k}: setFMUstate accepted a state the sequence expects refused")
                state, t = saved_meta[i]
                continue
            elif name == "freeFMUstate":
                if not states:
                    continue
                i = call[1] % len(states)
                s.freeFMUstate(states.pop(i))
                saved_meta.pop(i)
                continue
            elif name == "serialize":
                if states:
                    s.serializeFMUstate(states[-1])
                continue
            elif name == "deserialize":
                if not states:
                    continue
                data = bytes(s.serializeFMUstate(states[-1]))
                kind = call[1]
                if kind == "mutated":
                    # A double (-1e270 unless the call names another) at an offset: a crafted
                    # state, refused or harmless, never a hang or a non-finite output. A
                    # negative offset counts back from the end, before the last 8 bytes (Python's
                    # %): the model's snapshot is the state's tail, so a new parameter, one more
                    # value ahead of it, does not move it.
                    at = (call[2] if len(call) > 2 else 0) % max(1, len(data) - 8)
                    value = call[3] if len(call) > 3 else -1e270
                    blob = data[:at] + struct.pack("<d", value) + data[at + 8:]
                else:
                    blob = {"whole": data, "truncated": data[: len(data) // 2], "junk": data + b"x", "empty": b""}[kind]
                if kind in ("truncated", "junk", "empty"):
                    ok_required_error, why = True, f"deserialize of {kind} bytes"
                restored = s.deSerializeFMUstate(blob)
                states.append(restored)
                saved_meta.append(saved_meta[-1])
                if ok_required_error:
                    violations.append(f"call {k}: OK where an error is required: {why}")
                continue
            elif name in ("enterConfigurationMode", "exitConfigurationMode"):
                getattr(s.s, name)()
            elif name == "setStructural":
                if not 16 <= call[1] <= 65536:
                    ok_required_error, why = True, f"setStructural = {call[1]} outside [16, 65536]"
                s.setStructural(structural_vr, call[1])
            elif name == "getStatus":
                if fmi3:
                    continue
                if call[1] == 0:
                    ok_required_error, why = True, "fmi2DoStepStatus with no fmi2DoStep pending (fmi2Discard)"
                s.getStatus(call[1])
            # The call returned OK (or a warning).
            if ok_required_error:
                violations.append(f"call {k}: OK where an error is required: {why}")
            state = {"enterInitializationMode": INIT, "exitInitializationMode": STEP, "terminate": TERM, "reset": INST,
                     "enterConfigurationMode": CONF, "exitConfigurationMode": INST}.get(name, state)
            if name == "reset":
                t = 0.0
            if name == "setupExperiment" or (fmi3 and name == "enterInitializationMode"):
                t = s.start if fmi3 else call[1]
        except FMICallException:
            # An error: the FMU refused. It keeps its state (GearDyn documents this), so the model
            # does too, and a refused step does not advance the time.
            pass
    for st in states:
        s.freeFMUstate(st)
    s.freeInstance()
    return violations


def _child(fmu, jobs, progress_file, results):
    from fmpy import extract, read_model_description

    md = read_model_description(fmu)
    reals = variables(md)
    fmu_dir = extract(fmu)
    for j, seq in enumerate(jobs):
        def progress(k, j=j):
            progress_file.write_text(f"{j} {k} {time.time()}")
        results.put((j, run_sequence(fmu_dir, md, reals, seq, progress)))
    results.put(("done", None))


def run_jobs(fmu, jobs):
    """Run sequences in a watched child; returns (results per sequence, crash or hang or None)."""
    import tempfile

    ctx = mp.get_context("spawn")
    q = ctx.Queue()
    progress = pathlib.Path(tempfile.mktemp(prefix="geardyn-fuzz-"))
    progress.write_text(f"0 0 {time.time()}")
    p = ctx.Process(target=_child, args=(fmu, jobs, progress, q))
    p.start()
    results = {}
    failure = None
    while True:
        try:
            j, v = q.get(timeout=1.0)
            if j == "done":
                break
            results[j] = v
        except Exception:
            if not p.is_alive():
                failure = ("crash", int(progress.read_text().split()[0]), p.exitcode)
                break
            last = float(progress.read_text().split()[2])
            if time.time() - last > WATCHDOG:
                p.kill()
                failure = ("hang", int(progress.read_text().split()[0]), None)
                break
    p.join(timeout=10)
    progress.unlink(missing_ok=True)
    return results, failure


def mutate(rng, seq, reals, calls=CALLS):
    seq = [list(c) for c in seq]
    for _ in range(rng.randrange(1, 4)):
        op = rng.randrange(3)
        if op == 0 or not seq:
            seq.insert(rng.randrange(len(seq) + 1), random_call(rng, reals, calls))
        elif op == 1:
            seq.pop(rng.randrange(len(seq)))
        else:
            seq[rng.randrange(len(seq))] = random_call(rng, reals, calls)
    return seq


def load_dir(d):
    return [(p.name, json.loads(p.read_text())) for p in sorted(d.glob("*.json"))]


def fuzz(fmu, seconds, seed, replay_only=False):
    """Returns (sequences run, calls run, failures)."""
    from fmpy import read_model_description

    md = read_model_description(fmu)
    reals = variables(md)
    calls = CALLS3 if md.fmiVersion == "3.0" else CALLS
    rng = random.Random(seed)
    corpus = load_dir(CORPUS)
    fixed = load_dir(REGRESSIONS) + corpus
    n_seq, n_calls, failures = 0, 0, []
    deadline = time.time() + seconds
    batch = [seq for _, seq in fixed]
    first = True
    while first or (not replay_only and time.time() < deadline):
        first = False
        results, failure = run_jobs(fmu, batch)
        for j, v in results.items():
            n_seq += 1
            n_calls += len(batch[j])
            for msg in v:
                failures.append((batch[j], msg))
        if failure:
            kind, j, code = failure
            failures.append((batch[j], f"{kind} (exit code {code})"))
            n_seq += 1
        # Next batch: mutations of the corpus and fresh random sequences.
        batch = []
        for _ in range(200):
            if corpus and rng.random() < 0.6:
                batch.append(mutate(rng, rng.choice(corpus)[1], reals, calls))
            else:
                batch.append([random_call(rng, reals, calls) for _ in range(rng.randrange(1, 40))])
    for seq, _msg in failures:
        REGRESSIONS.mkdir(parents=True, exist_ok=True)
        path = REGRESSIONS / f"failure-{abs(hash(json.dumps(seq))) % 10**10}.json"
        path.write_text(json.dumps(seq))
    return n_seq, n_calls, failures


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--fmu", default=None, help="default target/fmu/GearDyn.fmu, with --fmi 3 GearDyn3.fmu")
    ap.add_argument("--fmi", choices=["2", "3"], default="2", help="the FMI version (of --fmu's default)")
    args = ap.parse_args(argv)
    fmu = args.fmu or str(ROOT / "target" / "fmu" / ("GearDyn3.fmu" if args.fmi == "3" else "GearDyn.fmu"))
    n_seq, n_calls, failures = fuzz(fmu, args.seconds, args.seed)
    print(f"fuzz: {n_seq} sequences, {n_calls} calls, {len(failures)} failures")
    for seq, msg in failures[:20]:
        print(f"  {msg}: {json.dumps(seq)[:300]}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
