#!/usr/bin/env bash
# Bounded fuzzing of the TOML reader, the BModes reader and the FMU state deserialiser
# (FUZZ_SECONDS each, default 60). libFuzzer through cargo-fuzz on the stable toolchain
# (RUSTC_BOOTSTRAP lets cargo-fuzz pass its -Z flags; no sanitizer: the code has no unsafe
# outside src/fmi/ffi.rs, which the C host under valgrind covers). New corpus entries stay in
# fuzz/corpus/ (tests/fuzz_corpus.rs replays them); a crash fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${FUZZ_SECONDS:-60}"
command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked --version 0.13.2
cd fuzz
log="$(mktemp)"
for t in toml_blade bmodes fmu_state; do
  if RUSTC_BOOTSTRAP=1 cargo fuzz run --sanitizer none "$t" -- -max_total_time="$secs" >"$log" 2>&1; then
    echo "$t: $(grep -E '^Done' "$log" | tail -1)"
  else
    tail -40 "$log"
    echo "$t: fuzzing found a failure (artifact in fuzz/artifacts/$t)"
    exit 1
  fi
done
