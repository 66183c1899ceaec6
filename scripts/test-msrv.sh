#!/usr/bin/env bash
# Each crate's `rust-version` is true: the crate (library and binaries, its
# normal dependencies from Cargo.lock) builds with exactly that toolchain.
# Crates are grouped by the version they declare; each group is checked with
# `cargo +VERSION check --locked` in target/msrv (the toolchain, minimal
# profile, is installed with rustup when missing). The core is also built for
# thumbv7em-none-eabihf with its version, as firmware users build it.
set -euo pipefail
cd "$(dirname "$0")/.."

groups=$(cargo metadata --no-deps --format-version 1 | python3 -c '
import json, sys
m = json.load(sys.stdin)
by = {}
for p in m["packages"]:
    if not p["name"].startswith("shorefix"):
        continue
    rv = p.get("rust_version")
    if not rv:
        sys.exit(p["name"] + ": no rust-version in its Cargo.toml")
    by.setdefault(rv, []).append(p["name"])
for rv in sorted(by, key=lambda v: tuple(int(x) for x in v.split("."))):
    print(rv, " ".join(sorted(by[rv])))
')

export CARGO_TARGET_DIR=target/msrv
while read -r version crates; do
  rustup toolchain list | grep -q "^${version}[.-]" || rustup toolchain install "$version" --profile minimal
  flags=()
  for c in $crates; do flags+=(-p "$c"); done
  echo "rust $version: $crates"
  cargo "+$version" check --locked --quiet "${flags[@]}"
  if [[ " $crates " == *" shorefix-core "* ]]; then
    rustup target list --toolchain "$version" --installed | grep -q '^thumbv7em-none-eabihf$' ||
      rustup target add --toolchain "$version" thumbv7em-none-eabihf
    echo "rust $version: shorefix-core for thumbv7em-none-eabihf"
    cargo "+$version" build --locked --quiet -p shorefix-core --target thumbv7em-none-eabihf
  fi
done <<<"$groups"
echo "every crate builds with the toolchain its rust-version names"
