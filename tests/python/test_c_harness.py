"""GearDyn's shared library as a C importer loads it (tests/c/harness.c): a full life cycle
under valgrind's memcheck, reload cycles, and threads against a serial run, through FMI 2.0 and
through FMI 3.0 (the same library's fmi3* functions)."""
import pathlib
import re
import shutil
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import c_harness  # noqa: E402

LIB = ROOT / "target" / "release" / "libgeardyn.so"


@pytest.fixture(scope="module")
def harness():
    # The same build as every platform's (scripts/c_harness.py: its flags, its folder).
    exe = c_harness.build("linux64")
    guid = re.search(r'guid="([^"]+)"', (ROOT / "modelDescription" / "modelDescription.xml").read_text()).group(1)
    return [str(exe), str(LIB), guid]


@pytest.fixture(scope="module")
def harness3(harness):
    token = re.search(r'instantiationToken="([^"]+)"', (ROOT / "modelDescription" / "fmi3" / "modelDescription.xml").read_text()).group(1)
    return harness[:2] + [token]


def run(cmd, timeout=600):
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    assert out.returncode == 0, out.stdout + out.stderr
    return out.stdout + out.stderr


def test_threads_give_what_a_serial_run_gives_bit_for_bit(harness):
    assert "bit-identical to serial" in run(harness + ["threads", "8"])


def test_reload_cycles_do_not_grow_the_resident_set(harness):
    # 200 cycles, measured over the last 159: malloc's high-water mark climbs for the first few
    # dozen loads (56-108 KiB over cycles 1-100) and then stays (0 KiB over cycles 100-500); a
    # leak keeps growing (29 KB of tables per cycle once, 4.6 MB here).
    text = run(harness + ["reload", "200"])
    grown = int(re.search(r"grew by (-?\d+) KiB", text).group(1))
    print(text)
    assert grown < 100, text


def test_the_fmi3_life_cycle_gives_the_fmi2_outputs_bit_for_bit_and_threads_agree(harness, harness3):
    two, three = run(harness + ["lifecycle"]), run(harness3 + ["lifecycle3"])
    assert re.search(r"outputs \S+ \S+ \S+", two).group(0) == re.search(r"outputs \S+ \S+ \S+", three).group(0)
    assert "bit-identical to serial" in run(harness3 + ["threads3", "8"])
    # And each version refuses the other's token.
    for cmd in (harness[:2] + [harness3[2], "lifecycle"], harness3[:2] + [harness[2], "lifecycle3"]):
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
        assert out.returncode != 0 and "does not match" in out.stderr, cmd


def test_fmi3_reload_cycles_do_not_grow_the_resident_set(harness3):
    text = run(harness3 + ["reload3", "200"])
    grown = int(re.search(r"grew by (-?\d+) KiB", text).group(1))
    print(text)
    assert grown < 100, text


@pytest.mark.parametrize("mode", [["lifecycle"], ["reload", "3"], ["threads", "2"], ["lifecycle3"], ["reload3", "3"], ["threads3", "2"]])
def test_valgrind_memcheck_finds_no_leak_and_no_error(harness, harness3, mode):
    valgrind = shutil.which("valgrind")
    if valgrind is None:
        pytest.skip("valgrind is not installed (scripts/setup.sh installs it)")
    which = harness3 if mode[0].endswith("3") else harness
    text = run([valgrind, "--leak-check=full", "--error-exitcode=9"] + which + mode, timeout=900)
    summary = {k: int(v.replace(",", "")) for k, v in re.findall(r"(definitely lost|indirectly lost): ([\d,]+) bytes", text)}
    errors = int(re.search(r"ERROR SUMMARY: (\d+) errors", text).group(1))
    assert errors == 0 and summary.get("definitely lost", 0) == 0 and summary.get("indirectly lost", 0) == 0, text[-3000:]


@pytest.mark.parametrize("rows, message", [("0.0,251.3,10.0\n0.1,251.3\n", "columns expected"),
                                           ("0.0,251.3,10.0\n0.1,251.3,10.0,7\n", "more than 3 columns"),
                                           ("0.0,251.3,10.0\n0.1,x,10.0\n", "not a number")])
def test_the_case_mode_refuses_a_malformed_input_series(tmp_path, rows, message):
    # A short row must not read the previous line's leftovers as its values.
    lib, guid, resources = c_harness.extract(ROOT / "target" / "fmu" / "GearDyn.fmu", "linux64", tmp_path / "fmu")
    (tmp_path / "in.csv").write_text("time,motor.speed,brake.torque\n" + rows)
    (tmp_path / "opt.txt").write_text("StartTime,0.0\nStopTime,0.01\nStepSize,0.001\nRelTol,1e-06\n")
    (tmp_path / "vars.txt").write_text("input motor.speed 1\ninput brake.torque 2\noutput mesh.force 216 R\n")
    rc, text = c_harness.run("linux64", lib, guid, ["case", c_harness.resource_uri("linux64", resources), tmp_path / "opt.txt",
                                                    tmp_path / "in.csv", tmp_path / "vars.txt", tmp_path / "out.csv"])
    assert rc == 2 and message in text, text
