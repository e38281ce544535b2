#!/usr/bin/env bash
# Main job: build the FMU of the embedded default blade and run the default scenario
# (nominal speed, 1 - cos gust) through fmpy: out/fmu_default.csv and out/fmu_default.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/venv.sh main
bash packaging/build-fmu.sh
.venv/bin/python packaging/run_default.py
