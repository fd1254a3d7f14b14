#!/usr/bin/env bash
# Runs every test of GearDyn: Rust (library, FMU table, fmi-rs import) and Python (fmpy).
# Installs what it needs first (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
# Style: rustfmt.toml's formatting (applied once; keep it so).
cargo fmt --all -- --check
# --include-ignored: the tests that need the packed FMU and the Python environment, built above.
cargo test --release --workspace --all-targets -- --include-ignored
.venv/bin/python -m pytest -q tests/python
