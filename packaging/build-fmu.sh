#!/usr/bin/env bash
# Builds the FMU of the embedded default blade: target/fmu/ffr_blade.fmu
# (extra arguments go to `ffr-blade package`, e.g. a blade file and --stations N --out F).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked
if [ "$#" -eq 0 ]; then
  target/release/ffr-blade package --out target/fmu/ffr_blade.fmu
else
  target/release/ffr-blade package "$@"
fi
