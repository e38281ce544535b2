#!/usr/bin/env bash
# Every test: the Rust suite, then the packaged FMU driven through fmpy.
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/venv.sh
cargo test --release --locked
bash packaging/build-fmu.sh
FFR_BLADE_ROOT="$PWD" .venv/bin/python -m pytest -q tests/python
