#!/usr/bin/env bash
# Builds the FMU of the embedded default blade with the host build of the binary:
# target/fmu/ffr_blade.fmu (extra arguments go to `ffr-blade package`, e.g. a blade file and
# --stations N --out F). It runs on this machine and on Linux of the same or a newer glibc;
# packaging/release.sh builds the portable one (glibc 2.17) for shipping.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked
if [ "$#" -eq 0 ]; then
  set -- --out target/fmu/ffr_blade.fmu
fi
target/release/ffr-blade package --binary target/release/libffr_blade.so "$@"
