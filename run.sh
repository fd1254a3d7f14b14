#!/usr/bin/env bash
# The main job: install what is needed, build the FMU, run the first job through fmpy.
# Writes out/first_job.png (vibration and contact angle over one gear revolution, set A).
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
.venv/bin/python examples/first_job.py "$@"
