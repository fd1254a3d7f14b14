#!/usr/bin/env bash
# Runs every test of GearDyn: Rust (library, FMU table, fmi-rs import) and Python (fmpy).
# Installs what it needs first (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
# Style: rustfmt.toml's formatting (applied once; keep it so), and clippy with every warning an
# error (each lint is fixed, or allowed where it stands with its reason).
cargo fmt --all -- --check
cargo clippy --release --workspace --all-targets -q -- -D warnings
# --include-ignored: the tests that need the packed FMU and the Python environment, built above.
cargo test --release --workspace --all-targets -- --include-ignored
.venv/bin/python -m pytest -q tests/python
