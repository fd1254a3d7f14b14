"""Shared helpers for the tests that load the packed FMU through fmpy."""
import json
import pathlib
from ctypes import byref

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import calloc, free
from fmpy.fmi2 import FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU = ROOT / "target" / "fmu" / "GearDyn.fmu"
SET_B = ROOT / "target" / "fmu" / "GearDyn_setB.json"


@pytest.fixture(scope="session")
def fmu_path():
    assert FMU.exists(), f"{FMU} is missing: build it with `cargo run --release -p fmu-build`"
    return str(FMU)


@pytest.fixture(scope="session")
def set_b():
    return json.loads(SET_B.read_text())


@pytest.fixture(scope="session")
def md(fmu_path):
    return read_model_description(fmu_path)


@pytest.fixture(scope="session")
def unzipdir(fmu_path):
    return extract(fmu_path)


@pytest.fixture(scope="session")
def fmu3():
    """GearDyn3.fmu, the FMI 3.0 FMU of the same binary."""
    path = FMU.with_name("GearDyn3.fmu")
    assert path.exists(), f"{path} is missing: build it with `cargo run --release -p fmu-build`"
    return str(path)


@pytest.fixture(scope="session")
def md3(fmu3):
    return read_model_description(fmu3)


@pytest.fixture(scope="session")
def unzip3(fmu3):
    return extract(fmu3)


class Log:
    """Collects what the FMU logs: (status, category, message)."""

    def __init__(self):
        self.lines = []

    def __call__(self, env, name, status, category, message):
        self.lines.append((status, category.decode(), message.decode()))

    def text(self):
        return "\n".join(m for _, _, m in self.lines)


# fmpy's native logger proxy (fmpy.logging.addLoggerProxy) keeps one global pointer to the last
# Python logger it was given, and fmpy's default callbacks log through that proxy too. A logger
# freed after its test would then be called by the next FMU that logs through fmpy's defaults
# (a segmentation fault when Motor.fmu refused a parameter after the hardening tests). Keep
# every logger alive for the session.
_ALIVE = []


def callbacks(log):
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(log)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    from fmpy.logging import addLoggerProxy  # formats the "%s" varargs before calling back

    addLoggerProxy(byref(cb))
    _ALIVE.append((cb, log))
    return cb


def vr(md, name):
    return next(v.valueReference for v in md.modelVariables if v.name == name)


def slave(md, unzipdir, name="g", log=None):
    """An instantiated low-level FMU2Slave with a logger that records."""
    log = log or Log()
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    cb = callbacks(log)
    s.instantiate(callbacks=cb)
    s._keep = (cb, log)  # keep the ctypes callbacks alive as long as the instance
    return s, log


def initialised(md, unzipdir, name="g", log=None):
    """A slave set up at t = 0 and out of initialisation: ready to step."""
    s, log = slave(md, unzipdir, name, log)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s, log
