#!/usr/bin/env bash
# Fuzzes the C ABI (crates/shorefix-ffi/fuzz, target `abi`) for a bounded time.
# Not run by CI: it needs nightly Rust and minutes of CPU.
#
#   scripts/fuzz-ffi.sh [SECONDS]      # default 300
#
# Installs cargo-fuzz (pinned) when missing. The corpus stays in
# crates/shorefix-ffi/fuzz/corpus/abi, crashes in .../artifacts/abi (both ignored
# by git); replay one with
#   cargo +nightly fuzz run --fuzz-dir crates/shorefix-ffi/fuzz abi <artifact>
set -euo pipefail

SECONDS_TO_RUN=${1:-300}
CARGO_FUZZ_VERSION=0.13.1

if [[ ! -f crates/shorefix-ffi/fuzz/Cargo.toml ]]; then
    echo "run from the repository root" >&2
    exit 2
fi
if ! rustup toolchain list | grep -q '^nightly'; then
    rustup toolchain install nightly --profile minimal
fi
if ! cargo fuzz --version 2>/dev/null | grep -q "$CARGO_FUZZ_VERSION"; then
    cargo install cargo-fuzz --version "$CARGO_FUZZ_VERSION" --locked --force
fi

mkdir -p crates/shorefix-ffi/fuzz/corpus/abi
cargo +nightly fuzz run --fuzz-dir crates/shorefix-ffi/fuzz abi -- \
    -max_total_time="$SECONDS_TO_RUN" -print_final_stats=1
echo "fuzz-ffi: no crash in ${SECONDS_TO_RUN} s"
