#!/usr/bin/env bash
# Bounded fuzzing of the TOML reader, the BModes reader and the FMU state deserialiser
# (FUZZ_SECONDS each, default 60). libFuzzer through cargo-fuzz on the stable toolchain
# (RUSTC_BOOTSTRAP lets cargo-fuzz pass its -Z flags; no sanitizer: the code has no unsafe
# outside src/fmi/ffi.rs, which the C host under valgrind covers). The committed corpus
# fuzz/corpus/<target> seeds each run and is not written; new entries go to the ignored
# fuzz/new_corpus/<target>. To keep some on purpose, minimise them into the committed corpus:
#   cd fuzz && RUSTC_BOOTSTRAP=1 cargo fuzz cmin --sanitizer none <target> corpus/<target> new_corpus/<target>
# (tests/fuzz_corpus.rs replays fuzz/corpus/). A crash fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${FUZZ_SECONDS:-60}"
command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked --version 0.13.2
cd fuzz
log="$(mktemp)"
for t in toml_blade bmodes fmu_state; do
  mkdir -p "new_corpus/$t"
  # libFuzzer writes new entries into the first corpus directory only
  if RUSTC_BOOTSTRAP=1 cargo fuzz run --sanitizer none "$t" "new_corpus/$t" "corpus/$t" -- -max_total_time="$secs" >"$log" 2>&1; then
    echo "$t: $(grep -E '^Done' "$log" | tail -1)"
  else
    tail -40 "$log"
    echo "$t: fuzzing found a failure (artifact in fuzz/artifacts/$t)"
    exit 1
  fi
done
