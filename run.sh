#!/usr/bin/env bash
# The main job: install what is needed, build the FMU and run the paper's study through it
# (sets A and B, healthy and F1-F5, six seeds; on Dask). Writes out/paper_study/: runs.csv,
# figure_sa.png, figure_rms_kurtosis.png, detectability.md/.csv. Extra arguments go to the study
# (e.g. --seeds 100 --grades 5,7,10, --scheduler ADDRESS, --contact linear).
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
.venv/bin/geardyn-study "$@"
