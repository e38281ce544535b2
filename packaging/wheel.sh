#!/usr/bin/env bash
# The Python wheel (pyproject.toml, maturin + PyO3): target/wheels/ffr_blade-*.whl with the
# extension module, the `ffr-blade` command and the FMU binary (the host build of
# build-fmu.sh) for Blade.package_fmu. `pip install .` from a checkout gives the same
# package without the FMU binary (package_fmu then needs binary=).
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/venv.sh main
cargo build --release --locked --lib
cp target/release/libffr_blade.so python/ffr_blade/libffr_blade.so
rm -f target/wheels/ffr_blade-*.whl
.venv/bin/pip wheel --disable-pip-version-check --progress-bar off --no-deps -w target/wheels .
rm -f python/ffr_blade/libffr_blade.so
ls -l target/wheels/ffr_blade-*.whl
