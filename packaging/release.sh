#!/usr/bin/env bash
# Release packaging: the binary linked against glibc 2.17 with cargo-zigbuild (zig from the
# 'release' Python tools, about 400 MB), so the FMU runs on any x86-64 Linux from 2012 on:
# target/fmu/release/ffr_blade.fmu (extra arguments go to `ffr-blade package`, as for
# build-fmu.sh). tests/python/test_portability.py checks it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/venv.sh release
cargo build --release --locked --bin ffr-blade
PATH="$PWD/.venv/bin:$PATH" cargo zigbuild --release --locked --lib --target x86_64-unknown-linux-gnu.2.17
if [ "$#" -eq 0 ]; then
  set -- --out target/fmu/release/ffr_blade.fmu
fi
target/release/ffr-blade package --binary target/x86_64-unknown-linux-gnu/release/libffr_blade.so "$@"
