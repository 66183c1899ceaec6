#!/usr/bin/env bash
# Fuzzes the C ABI (crates/shorefix-ffi/fuzz, target `abi`) for a bounded time:
# scripts/fuzz.sh's run of that one target (nightly Rust and a pinned
# cargo-fuzz, installed when missing; memory and per-input time limits).
#
#   scripts/fuzz-ffi.sh [SECONDS]      # default 300
#
# The corpus stays in crates/shorefix-ffi/fuzz/corpus/abi, crashes in
# .../artifacts/abi (both ignored by git); replay one with
#   cargo +nightly fuzz run --fuzz-dir crates/shorefix-ffi/fuzz abi <artifact>
set -euo pipefail
cd "$(dirname "$0")/.."
exec bash scripts/fuzz.sh "${1:-300}" abi
