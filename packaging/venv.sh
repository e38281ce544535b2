#!/usr/bin/env bash
# Creates .venv with the pinned Python tools (fmpy and pytest for the tests, matplotlib for the
# main job's plot, ziglang and cargo-zigbuild for the portable binary) if missing.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x .venv/bin/python ] || ! .venv/bin/python -c "import fmpy, pytest, matplotlib, ziglang, libcosimpy, ecospy, fmu_manipulation_toolbox" 2>/dev/null || [ ! -x .venv/bin/cargo-zigbuild ]; then
  python3 -m venv .venv
  .venv/bin/pip install --quiet --disable-pip-version-check -r packaging/requirements.txt
fi
