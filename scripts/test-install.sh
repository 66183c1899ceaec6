#!/usr/bin/env bash
# The C library as users install it, run from the repository root:
#
#   scripts/test-install.sh
#
# Checks (each prints PASS or FAIL; the exit status is non-zero if any fails):
#   cmake-build       cmake -S . -B BUILD && cmake --build BUILD (cargo inside)
#   cmake-install     cmake --install BUILD --prefix PREFIX (a scratch prefix)
#   layout            PREFIX/include/shorefix.h, lib/libshorefix.a,
#                     lib/libshorefix.so -> libshorefix.so.0 -> libshorefix.so.X.Y.Z,
#                     lib/pkgconfig/shorefix.pc, lib/cmake/shorefix/shorefix{Config,ConfigVersion}.cmake
#   soname            readelf -d: the SONAME is libshorefix.so.<major>
#   pkg-config        pkg-config --modversion is the crate's version; Libs.private
#                     holds every library `--print native-static-libs` names
#   header-threads    every function in the installed header says "Threads:"
#   abi               the installed header and library against the committed
#                     tests/data/abi/shorefix-abi.txt: no symbol, prototype,
#                     size, offset or value changed or gone (additions printed)
#   abi-self-test     the check fails on a header with two fields swapped and
#                     on a committed fact the library lacks
#   ds-make           examples/c-downstream by its Makefile (pkg-config), shared and static
#   ds-cmake          examples/c-downstream by CMake (find_package(shorefix 0.1))
#   ds-static-alone   the static programs need no libshorefix.so at run time;
#                     the shared ones record libshorefix.so.<major>
#   ds-version-check  find_package(shorefix 1.0) is refused by the 0.x package
#   cli-reference     `shorefix locate --json` of the test pixels (the workspace CLI)
#   ds-output-*       each downstream program prints, bit for bit, the CLI's
#                     numbers and statuses for the same pixels
#
# Installs what is missing: cmake, pkg-config, make, cc. Builds into
# target/install-test; cargo's artifacts go to target/ffi (the settings of
# scripts/test-ffi.sh, panic = "abort").
set -euo pipefail

if [[ ! -f crates/shorefix-ffi/Cargo.toml ]]; then
    echo "run from the repository root" >&2
    exit 2
fi

ROOT=$PWD
WORK="$ROOT/target/install-test"
LOG="$WORK/logs"
PREFIX="$WORK/prefix"
rm -rf "$WORK"
mkdir -p "$LOG"

PASSED=0
FAILED=0
pass() { echo "PASS $1"; PASSED=$((PASSED + 1)); }
fail() { echo "FAIL $1"; FAILED=$((FAILED + 1)); }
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
need_apt cmake cmake
need_apt pkg-config pkg-config
need_apt make make
need_apt cc gcc
need_apt readelf binutils
need_apt python3 python3

VERSION=$(sed -n 's/^version = "\([0-9.]*\)"$/\1/p' Cargo.toml | head -n 1)
MAJOR=${VERSION%%.*}

# ---- build and install -------------------------------------------------------
check cmake-build sh -c "cmake -S . -B '$WORK/build' -DCMAKE_BUILD_TYPE=Release \
    -DSHOREFIX_CARGO_TARGET_DIR='$ROOT/target/ffi' && cmake --build '$WORK/build' -j 2"
check cmake-install cmake --install "$WORK/build" --prefix "$PREFIX"

layout() {
    local lib="$PREFIX/lib"
    test -f "$PREFIX/include/shorefix.h"
    cmp "$PREFIX/include/shorefix.h" include/shorefix.h
    test -f "$lib/libshorefix.a" && test ! -L "$lib/libshorefix.a"
    test -f "$lib/libshorefix.so.$VERSION" && test ! -L "$lib/libshorefix.so.$VERSION"
    test "$(readlink "$lib/libshorefix.so.$MAJOR")" = "libshorefix.so.$VERSION"
    test "$(readlink "$lib/libshorefix.so")" = "libshorefix.so.$MAJOR"
    test -f "$lib/pkgconfig/shorefix.pc"
    test -f "$lib/cmake/shorefix/shorefixConfig.cmake"
    test -f "$lib/cmake/shorefix/shorefixConfigVersion.cmake"
    find "$PREFIX" | sort
}
check layout layout

soname() {
    readelf -d "$PREFIX/lib/libshorefix.so.$VERSION" | tee /dev/stderr |
        grep -q "Library soname: \[libshorefix.so.$MAJOR\]"
}
check soname soname

export PKG_CONFIG_PATH="$PREFIX/lib/pkgconfig"
pkgconfig() {
    test "$(pkg-config --modversion shorefix)" = "$VERSION"
    pkg-config --cflags --libs shorefix
    local private
    private=$(pkg-config --static --libs shorefix)
    echo "static: $private"
    # What rustc says the static library needs (cached by cargo after the
    # first run).
    local native
    native=$(CARGO_TARGET_DIR="$ROOT/target/ffi" CARGO_PROFILE_RELEASE_PANIC=abort \
        cargo rustc -p shorefix-ffi --release --lib --crate-type staticlib -- \
        --print native-static-libs 2>&1 | sed -n 's/.*native-static-libs: //p' | tail -n 1)
    echo "native-static-libs: $native"
    test -n "$native"
    for l in $native; do
        [[ " $private " == *" $l "* ]] || { echo "Libs.private lacks $l"; return 1; }
    done
}
check pkg-config pkgconfig

header_threads() {
    python3 - "$PREFIX/include/shorefix.h" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
missing = []
for m in re.finditer(r"/\*\*((?:(?!\*/).)*)\*/\s*\n((?:const )?\w+ \**(sf_\w+)\()", text, re.S):
    if "Threads:" not in m.group(1):
        missing.append(m.group(3))
n = len(re.findall(r"^(?:const )?\w+ \**sf_\w+\(", text, re.M))
print(f"{n} functions, {len(missing)} without a Threads: line")
print("\n".join(missing))
sys.exit(1 if missing or n == 0 else 0)
PY
}
check header-threads header_threads

ABI_LIST=tests/data/abi/shorefix-abi.txt
abi() {
    python3 tests/data/abi/abi.py check "$PREFIX/include/shorefix.h" \
        "$PREFIX/lib/libshorefix.so.$VERSION" "$ABI_LIST"
}
check abi abi
grep -h '^added:\|^abi:' "$LOG/abi.log" | sed 's/^/    /' || true

abi_self_test() {
    # Swap SfFix's first two fields: two offsets change.
    python3 - include/shorefix.h "$WORK/swapped.h" <<'PY'
import re, sys
t = open(sys.argv[1]).read()
t2 = re.sub(r"(typedef struct SfFix \{.*?)(double lat_deg;)(.*?)(double lon_deg;)",
            r"\1double lon_deg;\3double lat_deg;", t, count=1, flags=re.S)
assert t2 != t
open(sys.argv[2], "w").write(t2)
PY
    local out
    out=$(python3 tests/data/abi/abi.py check "$WORK/swapped.h" \
        "$PREFIX/lib/libshorefix.so.$VERSION" "$ABI_LIST" || true)
    echo "$out"
    grep -qx 'CHANGED OR GONE: offsetof SfFix.lat_deg 0' <<<"$out"
    grep -qx 'CHANGED OR GONE: offsetof SfFix.lon_deg 8' <<<"$out"
    { cat "$ABI_LIST"; echo "symbol sf_removed_in_this_library"; } >"$WORK/abi-plus.txt"
    out=$(python3 tests/data/abi/abi.py check include/shorefix.h \
        "$PREFIX/lib/libshorefix.so.$VERSION" "$WORK/abi-plus.txt" || true)
    echo "$out"
    grep -qx 'CHANGED OR GONE: symbol sf_removed_in_this_library' <<<"$out"
    grep -qx 'abi: [0-9]* committed facts, 1 changed or gone, 0 added' <<<"$out"
}
check abi-self-test abi_self_test

# ---- a downstream project ------------------------------------------------------
check ds-make make -C examples/c-downstream BUILD="$WORK/ds-make"
check ds-cmake sh -c "cmake -S examples/c-downstream -B '$WORK/ds-cmake' \
    -DCMAKE_PREFIX_PATH='$PREFIX' && cmake --build '$WORK/ds-cmake'"
PROGRAMS=("$WORK/ds-make/locate-shared" "$WORK/ds-make/locate-static"
    "$WORK/ds-cmake/locate-shared" "$WORK/ds-cmake/locate-static")

static_alone() {
    for p in "${PROGRAMS[@]}"; do
        readelf -d "$p" | grep NEEDED | sed "s|^|$p: |"
        case $p in
        *-static) ! readelf -d "$p" | grep -q 'NEEDED.*libshorefix' ;;
        *-shared) readelf -d "$p" | grep -q "NEEDED.*\[libshorefix.so.$MAJOR\]" ;;
        esac
    done
}
check ds-static-alone static_alone

version_check() {
    local d="$WORK/ds-version"
    mkdir -p "$d"
    printf 'cmake_minimum_required(VERSION 3.16)\nproject(v LANGUAGES C)\nfind_package(shorefix %s REQUIRED)\n' \
        "$((MAJOR + 1)).0" >"$d/CMakeLists.txt"
    if cmake -S "$d" -B "$d/build" -DCMAKE_PREFIX_PATH="$PREFIX"; then
        echo "find_package(shorefix $((MAJOR + 1)).0) accepted version $VERSION"
        return 1
    fi
}
check ds-version-check version_check

# Pixels: the image corners and centre, fractions, the water far out, the
# sky (above_horizon) and outside the image.
CAMERA=examples/cameras/gdynia.toml
PIXELS=(0 0 1919 1079 959.5 539.5 960 700 0.25 1079.75 1234.5678 611.125 960 10
    -40.5 900 2000.25 1200 3 541.75 1500 560)
cli_reference() {
    # The workspace's own target folder and profile (the CLI is not part of
    # what this script installs).
    CARGO_TARGET_DIR="$ROOT/target" CARGO_PROFILE_RELEASE_PANIC=unwind \
        cargo run -q -p shorefix-cli -- locate "$CAMERA" "${PIXELS[@]}" --json \
        >"$WORK/cli.jsonl"
    wc -l "$WORK/cli.jsonl"
}
if cli_reference >"$LOG/cli-reference.log" 2>&1; then
    pass cli-reference
    for p in "${PROGRAMS[@]}"; do
        name="ds-output-$(basename "$(dirname "$p")")-$(basename "$p")"
        check "$name" sh -c "'$p' '$CAMERA' ${PIXELS[*]} > '$WORK/$name.jsonl' &&
            python3 - '$WORK/cli.jsonl' '$WORK/$name.jsonl' <<'PY'
import json, sys
want = [json.loads(l) for l in open(sys.argv[1])]
got = [json.loads(l) for l in open(sys.argv[2])]
assert len(want) == len(got) > 0, (len(want), len(got))
ok = 0
for w, g in zip(want, got):
    # Python reads both texts to the exact double: equal floats are equal bits.
    assert w.keys() == g.keys(), (w, g)
    for k in w:
        assert w[k] == g[k], (k, w[k], g[k], w)
    ok += w['status'] == 'ok'
print(f'{len(want)} pixels ({ok} ok) bit for bit equal to the CLI')
PY"
    done
elif [[ "${CI:-}" == "true" ]]; then
    fail "cli-reference (log: $LOG/cli-reference.log)"
    tail -n 25 "$LOG/cli-reference.log" | sed 's/^/    /'
else
    echo "SKIP cli-reference: skipped (the CLI did not build; log: $LOG/cli-reference.log)"
fi
grep -h 'bit for bit' "$LOG"/ds-output-*.log 2>/dev/null | sed 's/^/    /' || true

echo "test-install: $PASSED passed, $FAILED failed"
[[ $FAILED -eq 0 ]]
