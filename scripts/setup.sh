#!/usr/bin/env bash
# Installs what GearDyn needs and builds the FMU. Idempotent: a second run only rebuilds.
#   - libclang-dev (fmi-sys generates the FMI 2.0 bindings with bindgen), valgrind (C harness)
#   - .venv: Python with the pinned packages of requirements.txt (and requirements-test.txt with --test)
#   - the geardyn Python package, editable (pyproject.toml)
#   - target/fmu/GearDyn.fmu, Motor.fmu, Brake.fmu and examples/rig/rig.ssp (cargo run --release -p fmu-build)
# Options (either or both): --test, the test environment (requirements-test.txt); --cross, every
# platform: the cross toolchains and their test runners (Debian's Rust, mingw-w64, the aarch64
# cross gcc, llvm, Wine, qemu-user; zig and cargo-zigbuild in .venv-cross, requirements-cross.txt),
# and FMUs with linux64, win64, aarch64-linux and darwin64 binaries (docs/platforms.md).
set -euo pipefail
cd "$(dirname "$0")/.."
TEST=""; CROSS=""
for arg in "$@"; do
    case "$arg" in
        --test) TEST=1 ;;
        --cross) CROSS=1 ;;
        *) echo "setup: unknown option $arg (known: --test, --cross)" >&2; exit 2 ;;
    esac
done

command -v cargo >/dev/null || { echo "setup: cargo not found: install Rust (rustup) first" >&2; exit 1; }

# libclang-dev: fmi-sys generates the FMI 2.0 bindings with bindgen; valgrind: the C harness's
# memcheck (tests/python/test_c_harness.py).
PACKAGES="libclang-dev valgrind"
# Debian bookworm's (its stable release fixes their versions; docs/platforms.md lists the tested
# ones): rustc-web, cargo-web and rust-web-src are a Rust that rebuilds std for any target.
[ -n "$CROSS" ] && PACKAGES="$PACKAGES rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64 gcc-aarch64-linux-gnu libc6-dev-arm64-cross llvm wine wine64 qemu-user"
missing=""
for pkg in $PACKAGES; do
    dpkg -s "$pkg" >/dev/null 2>&1 || missing="$missing $pkg"
done
if [ -n "$missing" ]; then
    echo "setup: installing$missing"
    SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing >/dev/null
fi

PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
    echo "setup: creating .venv"
    "$PY" -m venv .venv
fi
# requirements.txt: what the jobs need; with --test also requirements-test.txt (pytest, ruff, and
# requirements-classifier.txt's scikit-learn, which the README's classifier example needs).
REQ=requirements.txt
if [ -n "$TEST" ]; then
    REQ=requirements-test.txt
fi
if ! cat requirements*.txt | cmp -s - .venv/.installed-$REQ 2>/dev/null; then
    echo "setup: installing the pinned Python packages ($REQ)"
    .venv/bin/pip install -q --disable-pip-version-check -r "$REQ"
    cat requirements*.txt > .venv/.installed-$REQ
fi
# The project's own package (python/geardyn), editable: the examples and tests import it.
if ! cmp -s pyproject.toml .venv/.installed-pyproject 2>/dev/null; then
    echo "setup: installing the geardyn package (editable)"
    .venv/bin/pip install -q --disable-pip-version-check --no-deps -e .
    cp pyproject.toml .venv/.installed-pyproject
fi

PLATFORMS=linux64
if [ -n "$CROSS" ]; then
    if [ ! -x .venv-cross/bin/cargo-zigbuild ] || ! cmp -s requirements-cross.txt .venv-cross/.installed; then
        echo "setup: installing zig and cargo-zigbuild (requirements-cross.txt) into .venv-cross"
        "$PY" -m venv .venv-cross
        .venv-cross/bin/pip install -q --disable-pip-version-check -r requirements-cross.txt
        cp requirements-cross.txt .venv-cross/.installed
    fi
    PLATFORMS=all
fi
cargo run --release -q -p fmu-build -- --platforms "$PLATFORMS"
# geardyn-gear: the inspection tool behind geardyn.inspect and geardyn-inspect.
cargo build --release -q --bin geardyn-gear
