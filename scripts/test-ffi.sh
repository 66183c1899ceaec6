#!/usr/bin/env bash
# Tests of the C ABI, run from the repository root after
# `cargo test --workspace`:
#
#   scripts/test-ffi.sh            # every check below
#   scripts/test-ffi.sh --bench    # also the C-vs-Rust benchmark of sf_locate_batch
#
# Checks (each prints PASS or FAIL; the exit status is non-zero if any fails):
#   header          include/shorefix.h is what cbindgen (pinned) makes now;
#                   to refresh it: cbindgen --config crates/shorefix-ffi/cbindgen.toml
#                   --crate shorefix-ffi --output include/shorefix.h crates/shorefix-ffi
#   host-libs       libshorefix_ffi.{a,so} with panic = "abort", the examples
#   soname          libshorefix_ffi.so carries the installed SONAME libshorefix.so.<major>
#   c-build         examples/c with make, -Wall -Wextra -Werror, static and shared
#   c-output-*      the C example's numbers equal the Rust core's (to 1e-9),
#                   fixes with their water-level sensitivity and uncertainty
#   lut-fixtures    good, layered (3 water levels) and broken lookup maps
#                   (examples/lut_fixtures.rs)
#   lut-cli-map     a map of examples/cameras/gdynia.toml by `shorefix lut`
#                   (--backend cpu); if the CLI does not build, SKIP and the
#                   comparison uses the fixture map alone
#   lut-output-*    examples/c/lut_example.c's samples equal the Rust sampler's
#                   (to 1e-9) on the CLI map and on the fixture maps, also
#                   at, between and outside water levels (sf_lut_sample_at_level;
#                   levels.exr is layered)
#   c-status-*      examples/c/status_test.c: every status provoked from C
#                   (the lookup-map ones with the fixtures)
#   valgrind-*      the example, the status test and the lookup-map example
#                   (open/sample/close, on good.exr and the layered levels.exr)
#                   clean under valgrind, no leaks
#   cmake           examples/c with CMake, and its ctest
#   thumb-lib       the no_std static library for thumbv7em-none-eabihf (default
#                   features: the `lut` part must vanish there by itself)
#   thumb-no-lut    no sf_lut_* and no sf_camera_from_toml symbol in that library
#                   (the host-only parts)
#   firmware-*      examples/firmware built, run in QEMU mps2-an386, its numbers
#                   equal the host's, flash (.text + .rodata) <= 64 KiB, peak
#                   stack of one sf_locate and of one sf_locate_with_uncertainty
#                   <= 4 KiB each, no allocator linked
#
# Installs what is missing: the thumb target, qemu-system-arm, valgrind,
# cmake, llvm (llvm-size, llvm-nm), cbindgen $CBINDGEN_VERSION.
set -euo pipefail

CBINDGEN_VERSION=0.29.0
THUMB=thumbv7em-none-eabihf
FLASH_BUDGET=65536
STACK_BUDGET=4096

BENCH=0
for arg in "$@"; do
    case "$arg" in
    --bench) BENCH=1 ;;
    *) echo "usage: scripts/test-ffi.sh [--bench]" >&2; exit 2 ;;
    esac
done

if [[ ! -f crates/shorefix-ffi/Cargo.toml ]]; then
    echo "run from the repository root" >&2
    exit 2
fi

# Everything this script builds goes to target/ffi, so that its profile
# settings (panic = "abort", size-optimised thumb build) never invalidate
# the workspace's own target/ artifacts.
export CARGO_TARGET_DIR="$PWD/target/ffi"
export CARGO_PROFILE_RELEASE_PANIC=abort
LOG="$CARGO_TARGET_DIR/test-ffi-logs"
mkdir -p "$LOG"

PASSED=0
FAILED=0
pass() { echo "PASS $1"; PASSED=$((PASSED + 1)); }
fail() { echo "FAIL $1"; FAILED=$((FAILED + 1)); }
# check NAME CMD...: runs CMD with its output in $LOG/NAME.log.
check() {
    local name=$1
    shift
    if "$@" >"$LOG/$name.log" 2>&1; then
        pass "$name"
    else
        fail "$name (log: $LOG/$name.log)"
        tail -n 25 "$LOG/$name.log" | sed 's/^/    /'
    fi
}

# ---- tools ----------------------------------------------------------------
apt_updated=0
need_apt() { # need_apt COMMAND PACKAGE
    if ! command -v "$1" >/dev/null 2>&1; then
        if [[ $apt_updated -eq 0 ]]; then
            apt-get update -qq
            apt_updated=1
        fi
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$2" >/dev/null
    fi
}
need_apt qemu-system-arm qemu-system-arm
need_apt valgrind valgrind
need_apt cmake cmake
need_apt make make
need_apt cc gcc
need_apt readelf binutils
need_apt llvm-size llvm
need_apt llvm-nm llvm
if ! rustup target list --installed | grep -qx "$THUMB"; then
    rustup target add "$THUMB"
fi
if ! cbindgen --version 2>/dev/null | grep -qx "cbindgen $CBINDGEN_VERSION"; then
    cargo install cbindgen --version "$CBINDGEN_VERSION" --locked --force
fi

# ---- header ---------------------------------------------------------------
# Regenerate into the log folder and diff (cbindgen's own --verify rewrites the
# file while failing, which would hide the staleness on the next run).
header_fresh() {
    cbindgen --quiet --config crates/shorefix-ffi/cbindgen.toml --crate shorefix-ffi \
        --output "$LOG/shorefix.h" crates/shorefix-ffi
    diff -u include/shorefix.h "$LOG/shorefix.h"
}
check header header_fresh

# ---- host library and C programs ------------------------------------------
HOST_LIB="$CARGO_TARGET_DIR/release"
check host-libs cargo build -p shorefix-ffi --release --lib --examples
EX="$CARGO_TARGET_DIR/release/examples"
MAJOR=$(sed -n 's/^version = "\([0-9]*\)\..*"$/\1/p' Cargo.toml | head -n 1)
check soname sh -c "readelf -d '$HOST_LIB/libshorefix_ffi.so' |
    grep 'Library soname: \[libshorefix.so.$MAJOR\]'"

check c-build make -C examples/c LIBDIR="$HOST_LIB" BUILD=build
"$EX/reference" >"$LOG/reference.txt"
"$EX/reference" --firmware >"$LOG/reference-firmware.txt"
# Lookup maps: the fixtures (a 192 x 108 map and one broken file per
# sf_lut_open fault) and a full-size map made by the CLI.
LUT_DIR="$LOG/lut"
rm -rf "$LUT_DIR"
check lut-fixtures "$EX/lut_fixtures" "$LUT_DIR"
LUT_MAPS=("$LUT_DIR/good.exr" "$LUT_DIR/levels.exr")
cli_map() {
    # The workspace's own target folder and profile (the CLI is not part of
    # what this script ships).
    CARGO_TARGET_DIR="$PWD/target" CARGO_PROFILE_RELEASE_PANIC=unwind \
        cargo run -q -p shorefix-cli -- lut examples/cameras/gdynia.toml \
        -o "$LUT_DIR/gdynia.exr" --backend cpu
}
if cli_map >"$LOG/lut-cli-map.log" 2>&1; then
    pass lut-cli-map
    LUT_MAPS+=("$LUT_DIR/gdynia.exr")
else
    echo "SKIP lut-cli-map (the CLI did not make a map; log: $LOG/lut-cli-map.log)"
fi
for map in "${LUT_MAPS[@]}"; do
    name=$(basename "$map" .exr)
    "$EX/lut_reference" "$map" >"$LOG/lut-reference-$name.txt"
done

for kind in static shared; do
    check "c-run-$kind" sh -c "examples/c/build/example-$kind > '$LOG/c-$kind.txt'"
    check "c-output-$kind" "$EX/compare" "$LOG/reference.txt" "$LOG/c-$kind.txt" 1e-9
    for map in "${LUT_MAPS[@]}"; do
        name=$(basename "$map" .exr)
        check "lut-run-$name-$kind" sh -c \
            "examples/c/build/lut_example-$kind '$map' > '$LOG/lut-$name-$kind.txt'"
        check "lut-output-$name-$kind" "$EX/compare" "$LOG/lut-reference-$name.txt" \
            "$LOG/lut-$name-$kind.txt" 1e-9
    done
    check "c-status-$kind" "examples/c/build/status_test-$kind" "$LUT_DIR"
    for prog in example "status_test $LUT_DIR" "lut_example $LUT_DIR/good.exr" \
        "lut_example $LUT_DIR/levels.exr"; do
        read -r exe args <<<"$prog"
        # shellcheck disable=SC2086 # args is one word or none
        vname=$exe
        [[ $args == */levels.exr ]] && vname=$exe-levels
        check "valgrind-$vname-$kind" valgrind -q --error-exitcode=1 --leak-check=full \
            --errors-for-leak-kinds=definite,indirect "examples/c/build/$exe-$kind" $args
    done
done
grep -h '^compare:' "$LOG"/c-output-*.log "$LOG"/lut-output-*.log | sed 's/^/    /' || true

cmake_build() {
    rm -rf examples/c/build-cmake
    cmake -S examples/c -B examples/c/build-cmake -DCMAKE_BUILD_TYPE=Release \
        -DSHOREFIX_LIB_DIR="$HOST_LIB"
    cmake --build examples/c/build-cmake -j 2
    ctest --test-dir examples/c/build-cmake --output-on-failure
}
check cmake cmake_build

# ---- Cortex-M4F -----------------------------------------------------------
THUMB_LIB="$CARGO_TARGET_DIR/$THUMB/release"
thumb_lib() {
    # opt-level "z": the firmware's flash 50 596 bytes instead of 63 300 with
    # "s", 4.8 % more instructions run in QEMU, stack 2 412 / 3 412 bytes
    # instead of 2 652 / 3 452, the same bits out (2026-12-17).
    CARGO_PROFILE_RELEASE_OPT_LEVEL=z CARGO_PROFILE_RELEASE_LTO=fat \
        CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 CARGO_PROFILE_RELEASE_DEBUG=0 \
        cargo rustc -p shorefix-ffi --release --target "$THUMB" --lib \
        --crate-type staticlib --features panic-handler
}
check thumb-lib thumb_lib
thumb_no_lut() {
    llvm-nm "$THUMB_LIB/libshorefix_ffi.a" | grep ' T sf_version$'
    ! llvm-nm "$THUMB_LIB/libshorefix_ffi.a" 2>/dev/null | grep -Eq ' T (sf_lut_|sf_camera_from_toml)'
}
check thumb-no-lut thumb_no_lut

FW_ELF="$PWD/examples/firmware/target/$THUMB/release/shorefix-firmware-example"
firmware_build() {
    # The firmware has its own workspace, target folder and .cargo/config.toml
    # (read from the current directory, hence the cd). build.rs relinks when
    # the library is newer than the last link; cargo may put back an older
    # artifact (built before with other settings) as the library, so the
    # touch makes the firmware link against the library just built.
    touch "$THUMB_LIB/libshorefix_ffi.a"
    (cd examples/firmware && CARGO_TARGET_DIR="$PWD/target" SHOREFIX_FFI_LIB_DIR="$THUMB_LIB" \
        cargo build --release)
}
check firmware-build firmware_build
check firmware-run sh -c "timeout 120 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 \
    -nographic -semihosting-config enable=on,target=native -kernel '$FW_ELF' \
    > '$LOG/firmware.txt'"
check firmware-output "$EX/compare" "$LOG/reference-firmware.txt" "$LOG/firmware.txt" 1e-9
grep -h '^compare:' "$LOG/firmware-output.log" | sed 's/^/    /' || true

if [[ -f "$FW_ELF" ]]; then
    read -r text rodata < <(llvm-size -A "$FW_ELF" |
        awk '$1==".text"{t=$2} $1==".rodata"{r=$2} END{print t+0, r+0}')
    flash=$((text + rodata))
    echo "    firmware flash: .text $text + .rodata $rodata = $flash bytes (budget $FLASH_BUDGET)"
    if [[ $flash -gt 0 && $flash -le $FLASH_BUDGET ]]; then pass firmware-flash; else fail firmware-flash; fi
    if llvm-nm "$FW_ELF" | grep -Eq ' (__rust_alloc|__rust_alloc_zeroed|malloc|calloc|realloc)$'; then
        fail firmware-no-heap
    else
        pass firmware-no-heap
    fi
else
    fail firmware-flash
    fail firmware-no-heap
fi
for call in sf_locate sf_locate_with_uncertainty; do
    stack=$(sed -n "s/^# stack $call \([0-9]*\)\$/\1/p" "$LOG/firmware.txt" 2>/dev/null || true)
    if [[ -n "$stack" ]]; then
        echo "    firmware peak stack of one $call: $stack bytes (budget $STACK_BUDGET)"
        if [[ $stack -le $STACK_BUDGET ]]; then pass "firmware-stack-$call"; else fail "firmware-stack-$call"; fi
    else
        fail "firmware-stack-$call"
    fi
done

# ---- benchmark (optional) -------------------------------------------------
if [[ $BENCH -eq 1 ]]; then
    echo "benchmark: sf_locate_batch from C vs Camera::locate from Rust (3 interleaved rounds)"
    for round in 1 2 3; do
        examples/c/build/bench-static 25
        examples/c/build/bench-shared 25
        "$EX/bench_rust" 25
    done
fi

echo "test-ffi: $PASSED passed, $FAILED failed"
[[ $FAILED -eq 0 ]]
