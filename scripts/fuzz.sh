#!/usr/bin/env bash
# Fuzzes every input shorefix reads, one target after the other, SECONDS each:
#
#   camera    the camera file (TOML) as text          fuzz/, shorefix_fuzz::checks
#   points    the points file (CSV) as text           fuzz/
#   lut_open  a lookup map's bytes (Lut::from_bytes)  fuzz/
#   abi       the C ABI                               crates/shorefix-ffi/fuzz/
#
#   scripts/fuzz.sh [SECONDS] [TARGET…]     # default 300 s, every target
#
# Needs nightly Rust and cargo-fuzz (both installed when missing, cargo-fuzz
# pinned). Every run is bounded in memory (-rss_limit_mb / -malloc_limit_mb
# 2048: a single allocation above 2 GiB is a finding) and in time per input
# (-timeout 10 s). Seeds: examples/cameras/*.toml, examples/points/*.csv,
# fuzz/seeds/*, and three maps `shorefix lut` makes of fuzz/seeds/camera/tiny.toml
# (plain, three water levels, uncertainty channels). Corpora grow in
# fuzz/corpus/TARGET (crates/shorefix-ffi/fuzz/corpus/abi), crashes land in
# .../artifacts/TARGET (all ignored by git); replay one with
#   cargo +nightly fuzz run --fuzz-dir fuzz TARGET ARTIFACT
# and keep it as a regression under tests/data/fuzz/TARGET/ (replayed by
# `cargo test -p shorefix-lut --test fuzz_regressions`). Exits non-zero on
# the first crash, after printing its input's path.
set -euo pipefail
cd "$(dirname "$0")/.."

SECONDS_PER_TARGET=${1:-300}
shift || true
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(camera points lut_open abi)
CARGO_FUZZ_VERSION=0.13.1
LIMITS=(-rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10)
# FUZZ_SEED fixes libFuzzer's random seed: a run from the committed seeds
# then walks the same inputs every time (the test command's short run is
# reproducible; a longer local run with the same seed covers its prefix).
if [ -n "${FUZZ_SEED:-}" ]; then LIMITS+=("-seed=$FUZZ_SEED"); fi

if ! rustup toolchain list | grep -q '^nightly'; then
  rustup toolchain install nightly --profile minimal
fi
if ! cargo fuzz --version 2>/dev/null | grep -q "$CARGO_FUZZ_VERSION"; then
  cargo install cargo-fuzz --version "$CARGO_FUZZ_VERSION" --locked --force
fi

# Seed corpora (copies; the corpus folders are the fuzzer's to grow).
mkdir -p fuzz/corpus/camera fuzz/corpus/points fuzz/corpus/lut_open \
  crates/shorefix-ffi/fuzz/corpus/abi
cp tests/data/fuzz/abi/* crates/shorefix-ffi/fuzz/corpus/abi/
cp examples/cameras/*.toml fuzz/seeds/camera/* fuzz/corpus/camera/
cp examples/points/*.csv fuzz/seeds/points/* fuzz/corpus/points/
for t in camera points lut_open; do
  if [ -d "tests/data/fuzz/$t" ]; then cp "tests/data/fuzz/$t"/* "fuzz/corpus/$t/"; fi
done
if [[ " ${TARGETS[*]} " == *" lut_open "* ]]; then
  cargo build -q -p shorefix-cli
  tiny=fuzz/seeds/camera/tiny.toml
  out=fuzz/corpus/lut_open
  ./target/debug/shorefix lut "$tiny" -o "$out/seed-plain.exr" --backend cpu 2>/dev/null >/dev/null
  ./target/debug/shorefix lut "$tiny" -o "$out/seed-levels.exr" --backend cpu \
    --water-levels 31.0,31.4,31.8 2>/dev/null >/dev/null
  ./target/debug/shorefix lut "$tiny" -o "$out/seed-sigma.exr" --backend cpu \
    --uncertainty 2>/dev/null >/dev/null
fi

summary=()
for t in "${TARGETS[@]}"; do
  if [ "$t" = abi ]; then dir=crates/shorefix-ffi/fuzz; else dir=fuzz; fi
  mkdir -p "$dir/corpus/$t" "$dir/artifacts/$t"
  log="$dir/artifacts/$t/last-run.log"
  echo "==> fuzz $t for ${SECONDS_PER_TARGET} s (log: $log)"
  status=0
  cargo +nightly fuzz run --fuzz-dir "$dir" "$t" "$dir/corpus/$t" -- \
    -max_total_time="$SECONDS_PER_TARGET" -print_final_stats=1 "${LIMITS[@]}" \
    >"$log" 2>&1 || status=$?
  grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)' "$log" || true
  if [ "$status" != 0 ] || grep -q 'Test unit written' "$log"; then
    echo "fuzz $t: CRASH (exit status $status); input and stack in $log" >&2
    grep -E 'Test unit written|ERROR|panicked|out-of-memory|SUMMARY' "$log" >&2 || tail -20 "$log" >&2
    exit 1
  fi
  runs=$(grep -oE 'stat::number_of_executed_units: [0-9]+' "$log" | grep -oE '[0-9]+$' || echo '?')
  summary+=("$t: $runs executions in ${SECONDS_PER_TARGET} s, no crash")
done
printf 'fuzz: %s\n' "${summary[@]}"
