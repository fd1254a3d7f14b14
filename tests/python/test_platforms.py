"""GearDyn's FMUs on every platform they carry (docs/platforms.md): linux64, win64 (run under
Wine), aarch64-linux (run under qemu-user) and darwin64 (a universal dylib, built and inspected,
not run). The cross-check cases on each platform are in test_cross_check.py."""
import pathlib
import re
import shutil
import subprocess
import sys
import zipfile

import pytest
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import c_harness  # noqa: E402

FMUS = ROOT / "target" / "fmu"
MODELS = {"GearDyn.fmu": "GearDyn", "GearDyn_rig.fmu": "GearDyn", "Motor.fmu": "Motor", "Brake.fmu": "Brake"}
PLATFORMS = {"linux64": ".so", "win64": ".dll", "aarch64-linux": ".so", "darwin64": ".dylib"}
# What an FMI 2.0 Co-Simulation binary exports: the common, CS and ME functions (export_fmi2!).
FMI2_FUNCTIONS = 44
# The FMI 3.0 FMUs: the same binaries under FMI 3.0's folders (the universal macOS one in both).
MODELS3 = {"GearDyn3.fmu": "GearDyn", "GearDyn3_rig.fmu": "GearDyn", "Motor3.fmu": "Motor", "Brake3.fmu": "Brake"}
PLATFORMS3 = {"x86_64-linux": "linux64", "x86_64-windows": "win64", "aarch64-linux": "aarch64-linux", "x86_64-darwin": "darwin64",
              "aarch64-darwin": "darwin64"}
# Every function of the FMI 3.0 headers (export_fmi3!).
FMI3_FUNCTIONS = 75
# What the win64 DLL may import: Windows' own DLLs, never a mingw runtime an end user lacks.
WINDOWS_DLLS = {"kernel32.dll", "ntdll.dll", "msvcrt.dll", "userenv.dll", "ws2_32.dll", "bcryptprimitives.dll",
                "api-ms-win-core-synch-l1-2-0.dll"}


def tool(name):
    for candidate in (name, f"{name}-14", f"{name}-15", f"{name}-16"):
        if shutil.which(candidate):
            return shutil.which(candidate)
    pytest.fail(f"{name} is not installed (Debian's llvm: scripts/setup.sh --cross)")


def binary(fmu, platform, tmp_path):
    with zipfile.ZipFile(FMUS / fmu) as z:
        name = f"binaries/{platform}/{MODELS[fmu]}{PLATFORMS[platform]}"
        assert name in z.namelist(), f"{fmu} lacks {name}: build with `cargo run --release -p fmu-build -- --platforms all`"
        path = tmp_path / f"{fmu}-{platform}{PLATFORMS[platform]}"
        path.write_bytes(z.read(name))
    return path


def output(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    return out.stdout


@pytest.mark.parametrize("fmu", sorted(MODELS))
def test_every_fmu_carries_every_platform_and_passes_fmpys_validation_and_fmutool(fmu):
    with zipfile.ZipFile(FMUS / fmu) as z:
        binaries = sorted(n for n in z.namelist() if n.startswith("binaries/"))
    assert binaries == sorted(f"binaries/{p}/{MODELS[fmu]}{s}" for p, s in PLATFORMS.items()), binaries
    assert validate_fmu(str(FMUS / fmu)) == []
    fmutool = pathlib.Path(sys.executable).parent / "fmutool"
    text = output([str(fmutool), "-input", str(FMUS / fmu), "-check"])
    assert "No semantic error" in text and "compliant with FMI-2.0" in text, text


@pytest.mark.parametrize("fmu3", sorted(MODELS3))
def test_every_fmi3_fmu_carries_the_fmi2_binaries_under_fmi3_folders_and_passes_fmpy_and_fmutool(fmu3):
    fmu2 = fmu3.replace("3", "", 1)
    ext = {p: PLATFORMS[p2] for p, p2 in PLATFORMS3.items()}
    with zipfile.ZipFile(FMUS / fmu3) as z3, zipfile.ZipFile(FMUS / fmu2) as z2:
        names = sorted(n for n in z3.namelist() if n.startswith("binaries/"))
        assert names == sorted(f"binaries/{p}/{MODELS3[fmu3]}{ext[p]}" for p in PLATFORMS3), names
        for p, p2 in PLATFORMS3.items():
            assert z3.read(f"binaries/{p}/{MODELS3[fmu3]}{ext[p]}") == z2.read(f"binaries/{p2}/{MODELS[fmu2]}{PLATFORMS[p2]}"), p
    assert validate_fmu(str(FMUS / fmu3)) == []
    fmutool = pathlib.Path(sys.executable).parent / "fmutool"
    text = output([str(fmutool), "-input", str(FMUS / fmu3), "-check"])
    assert "No semantic error against the FMI-3" in text and "compliant with FMI-3.0" in text, text


@pytest.mark.parametrize("fmu", sorted(MODELS))
@pytest.mark.parametrize("platform", ["linux64", "aarch64-linux", "darwin64"])
def test_the_elf_and_mach_o_binaries_export_every_fmi2_and_fmi3_function(fmu, platform, tmp_path):
    lib = binary(fmu, platform, tmp_path)
    arch = ["--arch=all"] if platform == "darwin64" else []
    symbols = output([tool("llvm-nm"), "-g", "--defined-only", *arch, str(lib)])
    names = set(re.findall(r" T _?(fmi2\w+)$", symbols, re.M))
    assert len(names) == FMI2_FUNCTIONS, sorted(names)
    assert len(set(re.findall(r" T _?(fmi3\w+)$", symbols, re.M))) == FMI3_FUNCTIONS


@pytest.mark.parametrize("fmu", sorted(MODELS))
def test_the_win64_dll_exports_every_fmi2_and_fmi3_function_and_needs_only_windows_own_dlls(fmu, tmp_path):
    dump = output([tool("llvm-objdump"), "-p", str(binary(fmu, "win64", tmp_path))])
    exports = set(re.findall(r"\b(fmi2\w+)\b", dump.split("Export Table")[1]))
    assert len(exports) == FMI2_FUNCTIONS, sorted(exports)
    assert len(set(re.findall(r"\b(fmi3\w+)\b", dump.split("Export Table")[1]))) == FMI3_FUNCTIONS
    imports = {m.lower() for m in re.findall(r"DLL Name: (\S+)", dump)}
    assert imports <= WINDOWS_DLLS, imports - WINDOWS_DLLS
    # The test's stand-in for bcryptprimitives.dll (tests/c/bcryptprimitives.c) never ships.
    with zipfile.ZipFile(FMUS / fmu) as z:
        assert not [n for n in z.namelist() if "bcryptprimitives" in n.lower()]


def test_the_aarch64_library_is_arm64_and_needs_only_the_c_runtime(tmp_path):
    lib = binary("GearDyn.fmu", "aarch64-linux", tmp_path)
    head = output([tool("llvm-readobj"), "--file-headers", "--needed-libs", str(lib)])
    assert "EM_AARCH64" in head, head
    needed = set(re.findall(r"^\s+(lib\S+\.so[.\d]*)$", head, re.M))
    assert needed <= {"libc.so.6", "libm.so.6", "libgcc_s.so.1", "ld-linux-aarch64.so.1"}, needed


def test_the_darwin64_library_is_universal_with_its_deployment_targets_install_name_and_only_libsystem(tmp_path):
    lib = binary("GearDyn.fmu", "darwin64", tmp_path)
    assert sorted(output([tool("llvm-lipo"), "-archs", str(lib)]).split()) == ["arm64", "x86_64"]
    for arch, minimum in [("x86_64", "10.12"), ("arm64", "11.0")]:
        slice_ = tmp_path / f"GearDyn-{arch}.dylib"
        output([tool("llvm-lipo"), str(lib), "-thin", arch, "-output", str(slice_)])
        headers = output([tool("llvm-objdump"), "--macho", "--private-headers", str(slice_)])
        # LC_VERSION_MIN_MACOSX (x86_64) or LC_BUILD_VERSION (arm64) name the oldest macOS.
        assert re.search(rf"(version|minos) {re.escape(minimum)}\n", headers), (arch, headers)
        install = re.search(r"cmd LC_ID_DYLIB\n.*\n\s+name (\S+)", headers).group(1)
        assert install == "@rpath/GearDyn.dylib", install
        loads = re.findall(r"cmd LC_LOAD_DYLIB\n.*\n\s+name (\S+)", headers)
        assert loads == ["/usr/lib/libSystem.B.dylib"], loads
        # The unload hook (fmi-layer's unload.rs): a constructor that registers it with
        # __cxa_atexit against this image's __dso_handle.
        sections = output([tool("llvm-objdump"), "--macho", "--section-headers", str(slice_)])
        assert "__mod_init_func" in sections, sections
        symbols = output([tool("llvm-nm"), str(slice_)])
        assert re.search(r" U ___cxa_atexit$", symbols, re.M) and re.search(r" [DdSs] ___dso_handle$", symbols, re.M)


@pytest.fixture(scope="module")
def native(tmp_path_factory):
    """The linux64 life cycle's outputs, as hex floats: what every platform must give."""
    lib, guid, _ = c_harness.extract(FMUS / "GearDyn.fmu", "linux64", tmp_path_factory.mktemp("linux64"))
    rc, text = c_harness.run("linux64", lib, guid, ["lifecycle"])
    assert rc == 0, text
    return re.search(r"outputs .*", text).group(0)


@pytest.mark.parametrize("platform", c_harness.EMULATED)
def test_the_fmi3_life_cycle_gives_linux64s_fmi2_bits_on_each_emulated_platform(platform, native, tmp_path):
    assert c_harness.available(platform) is None, c_harness.available(platform)
    lib, _, _ = c_harness.extract(FMUS / "GearDyn.fmu", platform, tmp_path)
    token = re.search(r'instantiationToken="([^"]+)"', zipfile.ZipFile(FMUS / "GearDyn3.fmu").read("modelDescription.xml").decode()).group(1)
    rc, text = c_harness.run(platform, lib, token, ["lifecycle3"])
    assert rc == 0, text
    assert re.search(r"outputs .*", text).group(0) == native


@pytest.mark.parametrize("platform", c_harness.EMULATED)
def test_a_life_cycle_and_threads_give_linux64s_bits_on_each_emulated_platform(platform, native, tmp_path):
    assert c_harness.available(platform) is None, c_harness.available(platform)
    lib, guid, _ = c_harness.extract(FMUS / "GearDyn.fmu", platform, tmp_path)
    rc, text = c_harness.run(platform, lib, guid, ["lifecycle"])
    assert rc == 0, text
    # Save, serialise, restore and reset included: the same bits as linux64.
    assert re.search(r"outputs .*", text).group(0) == native
    rc, text = c_harness.run(platform, lib, guid, ["threads", "4"])
    assert rc == 0 and "bit-identical to serial" in text, text


def test_reloading_the_dll_100_times_under_wine_stays_flat(tmp_path):
    # FreeLibrary runs DllMain's DLL_PROCESS_DETACH, which frees the model's globals (fmi-layer's
    # unload.rs). Measured on the process heap (HeapWalk), over the last 79 cycles: with the hook
    # removed 24,405 KiB (309 KiB a cycle); with it 70 KiB, of which Wine's own loader keeps
    # about a third (a trivial C DLL, loaded and freed alike, keeps 0.3 KiB a cycle).
    assert c_harness.available("win64") is None, c_harness.available("win64")
    lib, guid, _ = c_harness.extract(FMUS / "GearDyn.fmu", "win64", tmp_path)
    rc, text = c_harness.run("win64", lib, guid, ["reload", "100"])
    assert rc == 0, text
    grown = int(re.search(r"grew by (-?\d+) KiB", text).group(1))
    print(text)
    assert grown < 512, text


def every_output(fmu, platform, work):
    """0.2 s of an FMU at 1.25e-4 s on its defaults through the C harness on a platform, every
    Real and Integer output and calculated parameter recorded: the bytes of its CSV."""
    from fmpy import read_model_description

    work.mkdir(parents=True, exist_ok=True)
    names = [v.name for v in read_model_description(str(fmu)).modelVariables
             if v.causality in ("output", "calculatedParameter") and v.type in ("Real", "Integer", "Enumeration")]
    (work / "opt.txt").write_text("StartTime,0.0\nStopTime,0.2\nStepSize,0.000125\nRelTol,1e-06\n")
    out = work / f"{platform}.csv"
    c_harness.run_case(platform, fmu, work / "opt.txt", None, names, [], out, work)
    return out.read_bytes(), len(names)


@pytest.fixture(scope="module")
def gear_case(tmp_path_factory):
    """GearDyn with a fault and a short settling time, so that 0.2 s completes two revolutions
    of the average and every sa.* indicator (fm0, energy ratio, m6a, m8a too) is computed."""
    import cross_check as xc

    fmu = tmp_path_factory.mktemp("gear") / "GearDyn_F3.fmu"
    # 1000 points a revolution: the indicators' transform takes its Bluestein path, not radix 2.
    xc.pack_case(fmu, {"fault.diameter": 3e-3, "sa.settle_time": 0.02, "seed": 7, "sa.points_per_revolution": 1000})
    return fmu


@pytest.mark.parametrize("model", ["GearDyn", "Motor", "Brake"])
@pytest.mark.parametrize("platform", c_harness.EMULATED)
def test_every_output_of_every_model_is_linux64s_bytes_on_each_emulated_platform(model, platform, gear_case, tmp_path):
    fmu = gear_case if model == "GearDyn" else FMUS / f"{model}.fmu"
    native, n = every_output(fmu, "linux64", tmp_path / "native")
    emulated, _ = every_output(fmu, platform, tmp_path / "emulated")
    assert n >= 5 and native.count(b"\n") == 1602  # a header and 1601 rows
    assert emulated == native, f"{model} on {platform}: the outputs differ from linux64's"
    if model == "GearDyn":
        # The indicators were computed: the last row's sa.fm0 and sa.m8a are not zero.
        header, last = native.decode().splitlines()[0].split(","), native.decode().splitlines()[-1].split(",")
        for name in ("sa.fm0", "sa.energy_ratio", "sa.m6a", "sa.m8a"):
            assert float(last[header.index(name)]) != 0.0, name


# The platform's maths library, which rounds differently on each platform (docs/model.md §0):
# no binary may call it. floor, ceil, sqrt and fabs are exact everywhere, and allowed.
TRANSCENDENTAL = {f + s for f in ["sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "asinh", "acosh", "atanh",
                                  "exp", "exp2", "exp10", "expm1", "log", "log2", "log10", "log1p", "pow", "hypot", "cbrt", "fma",
                                  "sincos"]
                  for s in ("", "f", "l")} | {"__sincos_stret", "__exp10"}


@pytest.mark.parametrize("fmu", sorted(MODELS))
@pytest.mark.parametrize("platform", sorted(PLATFORMS))
def test_no_binary_calls_the_platforms_maths_library(fmu, platform, tmp_path):
    lib = binary(fmu, platform, tmp_path)
    nm = tool("llvm-nm")
    if platform == "win64":
        # mingw links its maths into the DLL from libmingwex (sin, pow, ... as defined symbols),
        # and could import msvcrt's: neither may be there.
        imports = output([tool("llvm-objdump"), "-p", str(lib)]).split("Export Table")[0]
        called = set(re.findall(r"^\s+\d+\s+(\w+)$", imports, re.M))
        defined = set(re.findall(r" [TtDd] (\S+)$", output([nm, "--defined-only", str(lib)]), re.M))
        assert len(defined) > 1000, "the DLL's symbol table is missing: the check would pass vacuously"
        called |= defined
    elif platform == "darwin64":
        called = {s.lstrip("_") for s in output([nm, "-u", "--arch=all", str(lib)]).split() if s.startswith("_")}
        called |= {"_" + s for s in called}  # __sincos_stret and __exp10 keep one underscore
    else:
        called = {s.split("@")[0] for s in output([nm, "-D", "--undefined-only", str(lib)]).split() if s != "U"}
    assert called, "no symbols read: the check would pass vacuously"
    assert not called & TRANSCENDENTAL, called & TRANSCENDENTAL
    if platform == "linux64":
        # nalgebra hands products of large dynamic matrices to matrixmultiply, whose kernels are
        # picked by the CPU at run time (FMA, AVX, NEON): the models must never reach it.
        symbols = output([nm, "--defined-only", str(lib)])
        assert "matrixmultiply" not in symbols and len(symbols) > 1000
