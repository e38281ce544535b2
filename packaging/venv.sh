#!/usr/bin/env bash
# Creates .venv with the pinned Python test harness (fmpy, pytest, matplotlib) if missing.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x .venv/bin/python ] || ! .venv/bin/python -c "import fmpy, pytest, matplotlib" 2>/dev/null; then
  python3 -m venv .venv
  .venv/bin/pip install --quiet --disable-pip-version-check -r packaging/requirements.txt
fi
