#!/usr/bin/env bash
# Lookup-map checks that need OpenEXR's own tools: installs Debian's
# openexr (exrheader) and the Python openexr + numpy packages when missing,
# runs the exrheader test with exrheader required, then reads a map with the
# Python OpenEXR package and compares 1000 pixels with `shorefix locate`, and
# a layered map (`--water-levels`): exrheader must list every part
# and OpenEXR read each part's channels (tests/lut_openexr.py); then the
# f64 position rebuild of docs/map.md, run from the document itself, against
# `shorefix locate` (tests/map_positions.py).
# Idempotent; exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

if ! command -v exrheader >/dev/null 2>&1; then
    echo "test-lut: installing openexr (exrheader)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq openexr >/dev/null
fi
if ! python3 -c 'import OpenEXR, numpy, crc32c' >/dev/null 2>&1; then
    echo "test-lut: installing the Python packages openexr, numpy and crc32c"
    python3 -m pip install --quiet openexr numpy crc32c
fi

SHOREFIX_REQUIRE_EXRHEADER=1 cargo test --release -p shorefix-lut --test exrheader
cargo build --release -p shorefix-cli
python3 tests/lut_openexr.py target/release/shorefix examples/cameras/gdynia.toml
python3 tests/map_positions.py target/release/shorefix
