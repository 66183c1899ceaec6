#!/usr/bin/env bash
# The Python package (crates/shorefix-py, docs/python.md): builds the wheel
# with maturin (release, stripped; cargo's build in the workspace's target/
# is reused), installs it into a fresh virtual environment
# (target/py-test-venv, made anew each run) and runs pytest on
# crates/shorefix-py/tests against the command line (SHOREFIX_BIN): results
# equal `shorefix … --json` bit for bit, calibration, maps, errors.
#
# The tools live in target/py-venv (maturin, pytest, numpy), made when
# missing; the fresh environment installs numpy and pytest offline from the
# wheels kept in target/py-wheelhouse (downloaded once). When something
# cannot be installed the script says "skipped" and exits 0, or fails under
# CI=true.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

tools=target/py-venv
wheelhouse=target/py-wheelhouse
fresh=target/py-test-venv

unavailable() {
    if [ "${CI:-}" = "true" ]; then
        echo "test-python: $1" >&2
        exit 1
    fi
    echo "test-python: skipped ($1)"
    exit 0
}

if ! "$tools/bin/python" -c 'import maturin, pytest, numpy' >/dev/null 2>&1; then
    echo "test-python: installing maturin, pytest and numpy into $tools"
    python3 -m venv "$tools" || unavailable "python3 -m venv failed (Debian: apt-get install python3-venv)"
    "$tools/bin/pip" install --quiet maturin pytest numpy ||
        unavailable "pip could not install maturin, pytest, numpy"
fi
if ! ls "$wheelhouse"/numpy-*.whl "$wheelhouse"/pytest-*.whl >/dev/null 2>&1; then
    echo "test-python: downloading the numpy and pytest wheels into $wheelhouse"
    "$tools/bin/pip" download --quiet --dest "$wheelhouse" numpy pytest ||
        unavailable "pip could not download numpy, pytest"
fi

cargo build --release -p shorefix-cli
rm -rf target/py-wheels
"$tools/bin/maturin" build --release --strip --quiet \
    --manifest-path crates/shorefix-py/Cargo.toml --interpreter python3 --out target/py-wheels

rm -rf "$fresh"
python3 -m venv "$fresh"
"$fresh/bin/pip" install --quiet --no-index --find-links "$wheelhouse" --find-links target/py-wheels \
    shorefix pytest
# Run from the tests folder: the installed package is what is imported,
# never the source tree.
cd crates/shorefix-py/tests
SHOREFIX_BIN="$PWD/../../../target/release/shorefix" "../../../$fresh/bin/python" -m pytest -q -p no:cacheprovider
