#!/usr/bin/env bash
# Runs every test of GearDyn: Rust (library, FMU table, fmi-rs import) and Python (fmpy).
# Installs what it needs first (scripts/setup.sh): the test environment, and with --cross every
# platform's toolchain and runner, so that the FMUs carry linux64, win64, aarch64-linux and
# darwin64 binaries and the tests run win64 under Wine and aarch64-linux under qemu-user
# (docs/platforms.md). A clean clone builds the cross artefacts once (about 11 minutes on 2
# cores); they stay in target/cross, the Wine prefix in target/c-harness.
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh --test --cross
# Style: rustfmt.toml's formatting (applied once; keep it so), and clippy with every warning an
# error (each lint is fixed, or allowed where it stands with its reason).
cargo fmt --all -- --check
cargo clippy --release --workspace --all-targets -q -- -D warnings
# The Python linter (pyproject.toml's [tool.ruff]).
.venv/bin/ruff check .
# --include-ignored: the tests that need the packed FMU and the Python environment, built above.
cargo test --release --workspace --all-targets -- --include-ignored
# The README's library example as a doctest (--all-targets leaves doctests out).
cargo test --release --doc -p geardyn
.venv/bin/python -m pytest -q tests/python
