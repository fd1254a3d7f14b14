#!/usr/bin/env bash
# Runs every test of GearDyn. Installs what it needs first (idempotent).
set -euo pipefail
cd "$(dirname "$0")"
command -v cargo >/dev/null || { echo "cargo not found: install Rust (rustup) first" >&2; exit 1; }
cargo test --release --all-targets
