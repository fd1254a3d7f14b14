"""The FMI 2.0 contract at the C boundary, seen by a raw ctypes importer: the logger's
arguments, refused instantiations, and the functions this FMU does not provide."""
import ctypes
from ctypes import CFUNCTYPE, byref, c_char_p, c_double, c_int, c_uint, c_void_p

import pytest
from fmpy.fmi1 import calloc, free
from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

# The logger is variadic; on x86-64 the first vararg arrives like a sixth argument, so a plain
# six-argument callback sees the format string and the text it formats.
RawLogger = CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p, c_char_p)


@pytest.fixture(scope="module")
def lib(unzipdir):
    dll = ctypes.CDLL(f"{unzipdir}/binaries/linux64/GearDyn.so")
    dll.fmi2Instantiate.restype = c_void_p
    dll.fmi2Instantiate.argtypes = [c_char_p, c_int, c_char_p, c_char_p, c_void_p, c_int, c_int]
    for name in ["fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2SetReal", "fmi2SetDebugLogging",
                 "fmi2EnterEventMode", "fmi2GetDirectionalDerivative", "fmi2SetTime", "fmi2FreeInstance"]:
        getattr(dll, name).restype = c_int
    return dll


class Recorder:
    def __init__(self):
        self.calls = []
        self.cb = RawLogger(self)

    def __call__(self, env, name, status, category, fmt, text):
        self.calls.append(dict(env=env, name=name, status=status, category=category, fmt=fmt, text=text))


def make_callbacks(rec, env):
    cb = fmi2CallbackFunctions()
    cb.logger = ctypes.cast(rec.cb, fmi2CallbackLoggerTYPE) if rec is not None else fmi2CallbackLoggerTYPE()  # NULL
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    cb.componentEnvironment = env
    return cb


def instantiate(lib, md, cb, guid=None, kind=1, name=b"contract"):
    return lib.fmi2Instantiate(name, kind, (guid or md.guid).encode(), b"file:///tmp", ctypes.cast(byref(cb), c_void_p), 0, 0)


def provoke_error(lib, c, md):
    vr = (c_uint * 1)(next(v.valueReference for v in md.modelVariables if v.name == "module"))
    val = (c_double * 1)(-1.0)
    return lib.fmi2SetReal(c_void_p(c), vr, 1, val)


@pytest.mark.parametrize("env", [0xDEADBEEF, None])
def test_logger_gets_the_environment_back_a_category_and_text_through_percent_s(lib, md, env):
    rec = Recorder()
    cb = make_callbacks(rec, env)
    c = instantiate(lib, md, cb)
    assert c
    assert provoke_error(lib, c, md) == 3
    assert rec.calls, "an error must be logged"
    for call in rec.calls:
        assert call["env"] == env  # handed back exactly, NULL included
        assert call["category"]  # never NULL
        assert call["fmt"] == b"%s"  # user text is an argument, never the format
        assert call["name"] == b"contract"
    assert b"module = -1 " in rec.calls[-1]["text"] and b"allowed" in rec.calls[-1]["text"]
    lib.fmi2FreeInstance(c_void_p(c))


def test_user_text_with_format_directives_arrives_verbatim(lib, md):
    rec = Recorder()
    cb = make_callbacks(rec, None)
    c = instantiate(lib, md, cb)
    cats = (c_char_p * 1)(b"bogus%n%s%d")
    assert lib.fmi2SetDebugLogging(c_void_p(c), 1, 1, cats) == 3
    assert b"bogus%n%s%d" in rec.calls[-1]["text"]
    assert rec.calls[-1]["fmt"] == b"%s"
    lib.fmi2FreeInstance(c_void_p(c))


def test_null_logger_wrong_guid_and_model_exchange_are_refused_at_instantiation(lib, md):
    assert not instantiate(lib, md, make_callbacks(None, None))
    rec = Recorder()
    cb = make_callbacks(rec, None)
    assert not instantiate(lib, md, cb, guid="{00000000-0000-0000-0000-000000000000}")
    assert b"GUID" in rec.calls[-1]["text"]
    assert not instantiate(lib, md, cb, kind=0)
    assert b"Co-Simulation only" in rec.calls[-1]["text"]
    assert not instantiate(lib, md, cb, name=b"")


def test_model_exchange_and_derivative_functions_return_error_with_a_log_line(lib, md):
    rec = Recorder()
    cb = make_callbacks(rec, None)
    c = instantiate(lib, md, cb)
    lib.fmi2SetupExperiment(c_void_p(c), 0, c_double(0), c_double(0), 0, c_double(0))
    lib.fmi2EnterInitializationMode(c_void_p(c))
    n = len(rec.calls)
    assert lib.fmi2EnterEventMode(c_void_p(c)) == 3
    assert lib.fmi2SetTime(c_void_p(c), c_double(0.0)) == 3
    assert lib.fmi2GetDirectionalDerivative(c_void_p(c), None, 0, None, 0, None, None) == 3
    texts = [x["text"] for x in rec.calls[n:]]
    assert len(texts) == 3 and all(b"not supported" in t for t in texts), texts
    lib.fmi2FreeInstance(c_void_p(c))


def test_null_component_is_an_error_not_a_crash(lib):
    assert lib.fmi2EnterInitializationMode(None) == 3
    assert lib.fmi2SetReal(None, None, 0, None) == 3
    lib.fmi2FreeInstance(None)
