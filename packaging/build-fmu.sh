#!/usr/bin/env bash
# Builds the FMU of the embedded default blade: target/fmu/ffr_blade.fmu
# (extra arguments go to `ffr-blade package`, e.g. a blade file and --stations N --out F).
# The shipped binary is linked for glibc 2.17 with cargo-zigbuild when .venv has it
# (packaging/venv.sh), so the FMU runs on any x86-64 Linux from 2012 on; otherwise the
# host build is packaged.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked
binary=target/release/libffr_blade.so
if [ -x .venv/bin/cargo-zigbuild ]; then
  PATH="$PWD/.venv/bin:$PATH" cargo zigbuild --release --locked --lib --target x86_64-unknown-linux-gnu.2.17
  binary=target/x86_64-unknown-linux-gnu/release/libffr_blade.so
fi
if [ "$#" -eq 0 ]; then
  set -- --out target/fmu/ffr_blade.fmu
fi
target/release/ffr-blade package --binary "$binary" "$@"
