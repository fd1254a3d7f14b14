"""The C harness (tests/c/harness.c) on every platform GearDyn ships for: built natively, by
mingw-w64 for win64 (run under Wine) and by the aarch64 cross gcc for aarch64-linux (run under
qemu-user). scripts/cross_check.py and the tests use it.

    .venv/bin/python scripts/c_harness.py PLATFORM FMU MODE [ARGS...]

runs `harness <the FMU's binary for PLATFORM> <GUID> MODE ARGS...` (docs/platforms.md).
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys
import zipfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
SOURCE = ROOT / "tests" / "c" / "harness.c"
WORK = ROOT / "target" / "c-harness"
# The FMI folder, the compiler, the binary's suffix, and how it runs on this x86_64 Linux machine.
PLATFORMS = {
    "linux64": ("gcc", ".so", []),
    "win64": ("x86_64-w64-mingw32-gcc", ".dll", ["wine"]),
    "aarch64-linux": ("aarch64-linux-gnu-gcc", ".so", ["qemu-aarch64", "-L", "/usr/aarch64-linux-gnu"]),
}
# The platforms that run here under an emulator; darwin64 cannot run here at all.
EMULATED = [p for p, (_, _, runner) in PLATFORMS.items() if runner]
# -ffp-contract=off: the input interpolation must round as numpy's does (gcc fuses a * b + c on
# aarch64 by default). __USE_MINGW_ANSI_STDIO: mingw's own printf and strtod, which round
# correctly, where msvcrt's need not.
FLAGS = ["-O2", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off"]


def folder(platform):
    d = WORK / platform
    d.mkdir(parents=True, exist_ok=True)
    return d


def build(platform):
    """The harness executable for a platform (rebuilt when its sources or flags change)."""
    import hashlib

    cc, _, _ = PLATFORMS[platform]
    d = folder(platform)
    exe = d / ("harness.exe" if platform == "win64" else "harness")
    stamp = d / "build.stamp"
    version = subprocess.run([cc, "--version"], capture_output=True, text=True).stdout
    key = hashlib.sha256((repr(FLAGS) + platform + version).encode() + SOURCE.read_bytes()
                         + SOURCE.with_name("bcryptprimitives.c").read_bytes() + pathlib.Path(__file__).read_bytes()).hexdigest()
    if not exe.exists() or not stamp.exists() or stamp.read_text() != key:
        if platform == "win64":
            subprocess.run([cc, *FLAGS, "-D__USE_MINGW_ANSI_STDIO=1", "-o", str(exe), str(SOURCE)], check=True)
            # Wine 8 lacks bcryptprimitives.dll, which Rust's std loads: a stand-in beside the
            # harness, where the loader looks first. Only here: an FMU never carries it.
            subprocess.run([cc, *FLAGS, "-shared", "-o", str(d / "bcryptprimitives.dll"), str(SOURCE.with_name("bcryptprimitives.c")),
                            "-ladvapi32"], check=True)
        else:
            subprocess.run([cc, *FLAGS, "-o", str(exe), str(SOURCE), "-ldl", "-lpthread", "-lm"], check=True)
        stamp.write_text(key)
    return exe


def env(platform):
    """The environment a platform's harness runs in: Wine with its own prefix under target/ (made
    on first use, about 10 s), no debug chatter, no Mono or Gecko installer."""
    e = dict(os.environ)
    if platform == "win64":
        e.update(WINEPREFIX=str(WORK / "wineprefix"), WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree,mshtml=")
    return e


def host_path(platform, path):
    """A path as the harness sees it: Wine maps / to drive Z:."""
    path = str(pathlib.Path(path).resolve())
    return "Z:" + path.replace("/", "\\") if platform == "win64" else path


def resource_uri(platform, path):
    """fmuResourceLocation as an importer on that platform passes it."""
    path = str(pathlib.Path(path).resolve())
    return "file:///Z:" + path if platform == "win64" else "file://" + path


def available(platform):
    """None when the platform's compiler and runner are installed, else what is missing."""
    cc, _, runner = PLATFORMS[platform]
    missing = [t for t in [cc] + runner[:1] if shutil.which(t) is None]
    return f"{', '.join(missing)} not installed (scripts/setup.sh --cross)" if missing else None


def extract(fmu, platform, into):
    """The FMU's binary for the platform, its GUID and its resources folder, unpacked into `into`."""
    _, suffix, _ = PLATFORMS[platform]
    into = pathlib.Path(into)
    with zipfile.ZipFile(fmu) as z:
        z.extractall(into)
    md = (into / "modelDescription.xml").read_text()
    guid = re.search(r'guid="([^"]+)"', md).group(1)
    identifier = re.search(r'<CoSimulation[^>]*modelIdentifier="([^"]+)"', md).group(1)
    lib = into / "binaries" / platform / (identifier + suffix)
    if not lib.is_file():
        raise FileNotFoundError(f"{fmu} has no binaries/{platform}/{identifier}{suffix}: build it with fmu-build --platforms")
    (into / "resources").mkdir(exist_ok=True)
    return lib, guid, into / "resources"


def run(platform, lib, guid, args, timeout=900):
    """Runs the harness: (returncode, stdout + stderr)."""
    exe = build(platform)
    _, _, runner = PLATFORMS[platform]
    cmd = runner + [str(exe), host_path(platform, lib), guid] + [str(a) for a in args]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env(platform), cwd=exe.parent)
    return out.returncode, out.stdout + out.stderr


def run_case(platform, fmu, opt, inp, outputs, inputs, out_csv, work):
    """An FMU through the harness's case mode on a platform: StartTime, StopTime, StepSize and
    RelTol from `opt`, the input series `inp` (None: none) for the variables `inputs`, and the
    variables `outputs` (Real, Integer or Enumeration) written to `out_csv`."""
    from fmpy import read_model_description

    work = pathlib.Path(work)
    lib, guid, resources = extract(fmu, platform, work / f"{pathlib.Path(fmu).stem}-{platform}")
    variables = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    lines = [f"output {n} {variables[n].valueReference} {'R' if variables[n].type == 'Real' else 'I'}" for n in outputs]
    lines += [f"input {n} {variables[n].valueReference}" for n in inputs]
    vars_file = work / f"{pathlib.Path(fmu).stem}-{platform}" / "vars.txt"
    vars_file.write_text("\n".join(lines) + "\n")
    args = ["case", resource_uri(platform, resources), host_path(platform, opt), host_path(platform, inp) if inp else "-",
            host_path(platform, vars_file), host_path(platform, out_csv)]
    rc, text = run(platform, lib, guid, args)
    if rc != 0:
        raise RuntimeError(f"{fmu} on {platform}: the C harness failed ({rc}): {text[-2000:]}")


def main():
    platform, fmu, *args = sys.argv[1:]
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        lib, guid, _ = extract(fmu, platform, d)
        rc, text = run(platform, lib, guid, args)
    print(text, end="")
    sys.exit(rc)


if __name__ == "__main__":
    main()
