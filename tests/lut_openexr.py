#!/usr/bin/env python3
"""Reads a shorefix lookup map with the Python OpenEXR package and compares
1000 random pixels with `shorefix locate --json` (docs/map.md; README.md, "Command line"); then a
layered map (`shorefix lut --water-levels`): `exrheader` must list
every part with its `shorefix.level`/`shorefix.level_h`, and the Python
OpenEXR package (which reads multi-part files: `File.parts`) must give each
part's channels equal to `shorefix locate` of the camera with the surface at
that part's height, at 300 random pixels per part.

usage: tests/lut_openexr.py [SHOREFIX_BINARY] [CAMERA.toml]
Defaults: target/release/shorefix, examples/cameras/gdynia.toml. Exit 1 on
any mismatch.

Every part's `shorefix.checksum` must be the CRC-32C of its samples as
docs/map.md defines it, computed here with the `crc32c` package.

Tolerances: the map stores each f64 result of the core rounded to the
nearest f32, and `locate --json` prints the same f64 results (shortest
round-trip decimal), so every channel must equal the JSON value to within
half an f32 ulp of that value (|f32(x) - x| <= ulp(x)/2 by round-to-nearest);
a tenth of an ulp is added for the decimal printing. Nothing looser is
needed: the map and locate run the same code on the same pixel centre.
"""
import json
import os
import subprocess
import sys
import tempfile
import tomllib

import crc32c
import numpy as np
import OpenEXR

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CHANNELS = ["lat", "lon", "east", "north", "range", "footprint_along", "footprint_cross"]
JSON_KEYS = ["lat", "lon", "east", "north", "range", "footprint_along", "footprint_cross"]


def scalar(x):
    return float(np.asarray(x, dtype=np.float64).ravel()[0])


def compare(exe, cam, chans, us, vs, failures, what):
    """Channels at (us, vs) against `locate --json` of camera file `cam`."""
    args = [exe, "locate", cam, "--json"]
    for u, v in zip(us, vs):
        args += [str(int(u)), str(int(v))]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    lines = [json.loads(l) for l in out.splitlines()]
    if len(lines) != len(us):
        failures.append(f"{what}: locate printed {len(lines)} lines")
    ok = nan = 0
    for line, u, v in zip(lines, us, vs):
        px = [chans[c].pixels[v, u] for c in CHANNELS]
        if line["status"] != "ok":
            nan += 1
            if not all(np.isnan(x) for x in px):
                failures.append(f"{what} ({u}, {v}) {line['status']} but map holds {px}")
            continue
        ok += 1
        for name, key, m in zip(CHANNELS, JSON_KEYS, px):
            x = line[key]
            tol = 0.6 * float(np.spacing(np.float32(abs(x))))
            if not abs(float(m) - x) <= tol:
                failures.append(f"{what} ({u}, {v}) {name}: map {float(m)!r} vs locate {x!r}")
    return ok, nan


def check_checksum(header, chans, failures, what):
    """`shorefix.checksum` is the CRC-32C (the `crc32c` package, a C
    implementation independent of shorefix's) of the samples as docs/map.md
    defines them: row by row, the channels in name order, little-endian
    binary32."""
    names = sorted(chans)
    planes = np.stack([chans[n].pixels.astype("<f4") for n in names], axis=1)
    want = "crc32c:%08x" % crc32c.crc32c(planes.tobytes())
    if header.get("shorefix.checksum") != want:
        failures.append(f"{what}: shorefix.checksum {header.get('shorefix.checksum')!r}, "
                        f"the samples give {want!r}")


def check_layered(exe, cam, failures):
    text = open(cam, encoding="utf-8").read()
    conf = tomllib.loads(text)
    surface = conf.get("surface", {})
    if "level" in surface:
        failures.append("layered check: use a camera file with an ellipsoidal surface height")
        return
    h = surface.get("height", conf["pose"].get("target", {}).get("h", 0.0))
    levels = [round(h - 0.5, 6), h, round(h + 0.75, 6)]
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "tide.exr")
        subprocess.run([exe, "lut", cam, "-o", path, "--backend", "cpu", "--water-levels",
                        ",".join(repr(x) for x in levels)], check=True, stdout=subprocess.DEVNULL)
        # exrheader: one "part k:" block per level, each with its level.
        hdr = subprocess.run(["exrheader", path], check=True, capture_output=True,
                             text=True).stdout
        blocks = hdr.split(" part ")[1:]
        if len(blocks) != len(levels):
            failures.append(f"exrheader lists {len(blocks)} parts, expected {len(levels)}")
        for k, (b, lv) in enumerate(zip(blocks, levels)):
            if not b.startswith(f"{k}:"):
                failures.append(f"exrheader part {k}: {b[:20]!r}")
            for attr in ["shorefix.level", "shorefix.level_h"]:
                want = f"{attr} (type double): {lv:g}"
                if want not in b:
                    failures.append(f"exrheader part {k} lacks {want!r}")
        f = OpenEXR.File(path)
        if len(f.parts) != len(levels):
            failures.append(f"OpenEXR reads {len(f.parts)} parts")
            return
        rng = np.random.default_rng(20261214)
        total_ok = 0
        for k, (part, lv) in enumerate(zip(f.parts, levels)):
            hd = part.header
            if scalar(hd["shorefix.level"]) != lv or scalar(hd["shorefix.level_h"]) != lv:
                failures.append(f"part {k}: level {hd['shorefix.level']} {hd['shorefix.level_h']}")
            if hd.get("shorefix.camera") != text:
                failures.append(f"part {k}: shorefix.camera is not the camera file's text")
            origin = np.asarray(hd.get("shorefix.origin"), dtype=np.float64)
            want = np.array([conf["pose"]["camera"]["lat"], conf["pose"]["camera"]["lon"], lv])
            if not np.array_equal(origin, want):
                failures.append(f"part {k}: shorefix.origin {origin} != {want}")
            chans = part.channels
            if sorted(chans) != sorted(CHANNELS):
                failures.append(f"part {k}: channels {sorted(chans)}")
                continue
            check_checksum(hd, chans, failures, f"part {k}")
            # The same camera with its surface at this part's height.
            at = os.path.join(tmp, f"at{k}.toml")
            if "[surface]" in text:
                t2 = text.replace("[surface]", f"[surface]\nheight = {lv!r}", 1)
            else:
                t2 = text + f"\n[surface]\nheight = {lv!r}\n"
            with open(at, "w", encoding="utf-8") as o:
                o.write(t2)
            height, width = chans["lat"].pixels.shape
            us = rng.integers(0, width, 300)
            vs = rng.integers(0, height, 300)
            vs[:100] = rng.integers(0, max(1, height // 3), 100)
            ok, nan = compare(exe, at, chans, us, vs, failures, f"part {k}")
            total_ok += ok
            if ok < 100 or nan < 10:
                failures.append(f"part {k}: sample not representative: {ok} ok, {nan} no intersection")
        print(f"lut_openexr: layered map, {len(f.parts)} parts read by exrheader and OpenEXR, "
              f"{total_ok} ok pixels compared")


def main():
    exe = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target/release/shorefix")
    cam = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "examples/cameras/gdynia.toml")
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "map.exr")
        subprocess.run([exe, "lut", cam, "-o", path, "--backend", "cpu"], check=True,
                       stdout=subprocess.DEVNULL)
        f = OpenEXR.File(path)
        header = f.header()
        chans = f.channels()

    # Header: channel set, FLOAT, attributes, the pixel checksum.
    if sorted(chans) != sorted(CHANNELS):
        failures.append(f"channels {sorted(chans)}")
    check_checksum(header, chans, failures, "map")
    for name in CHANNELS:
        if chans[name].pixels.dtype != np.float32:
            failures.append(f"{name} is {chans[name].pixels.dtype}, not FLOAT")
    text = open(cam, encoding="utf-8").read()
    if header.get("shorefix.camera") != text:
        failures.append("shorefix.camera is not the camera file's text")
    if not isinstance(header.get("shorefix.version"), str):
        failures.append("shorefix.version missing")
    conf = tomllib.loads(text)
    pose = conf["pose"]
    h = conf.get("surface", {}).get("height", pose.get("target", {}).get("h", 0.0))
    origin = np.asarray(header.get("shorefix.origin"), dtype=np.float64)
    want = np.array([pose["camera"]["lat"], pose["camera"]["lon"], h])
    if origin.shape != (3,) or not np.array_equal(origin, want):
        failures.append(f"shorefix.origin {origin} != {want}")
    height, width = chans["lat"].pixels.shape
    if (width, height) != (conf["camera"]["width"], conf["camera"]["height"]):
        failures.append(f"map is {width}x{height}")

    # 1000 random pixel centres: a third forced into the top rows so that
    # sky (NaN) pixels are compared too.
    rng = np.random.default_rng(20240401)
    us = rng.integers(0, width, 1000)
    vs = rng.integers(0, height, 1000)
    vs[:333] = rng.integers(0, max(1, height // 3), 333)
    args = [exe, "locate", cam, "--json"]
    for u, v in zip(us, vs):
        args += [str(int(u)), str(int(v))]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    lines = [json.loads(l) for l in out.splitlines()]
    if len(lines) != 1000:
        failures.append(f"locate printed {len(lines)} lines")
    ok = nan = 0
    for line, u, v in zip(lines, us, vs):
        px = [chans[c].pixels[v, u] for c in CHANNELS]
        if line["u"] != u or line["v"] != v:
            failures.append(f"order: {line} for ({u}, {v})")
            continue
        if line["status"] != "ok":
            nan += 1
            if not all(np.isnan(x) for x in px):
                failures.append(f"({u}, {v}) {line['status']} but map holds {px}")
            continue
        ok += 1
        for name, key, m in zip(CHANNELS, JSON_KEYS, px):
            x = line[key]
            tol = 0.6 * float(np.spacing(np.float32(abs(x))))
            if not abs(float(m) - x) <= tol:
                failures.append(f"({u}, {v}) {name}: map {float(m)!r} vs locate {x!r} (tol {tol:.3g})")
    if ok < 300 or nan < 50:
        failures.append(f"sample not representative: {ok} ok, {nan} no intersection")
    check_layered(exe, cam, failures)
    for msg in failures[:20]:
        print("FAIL:", msg)
    print(f"lut_openexr: {ok} ok pixels and {nan} no-intersection pixels compared")
    print(f"{1 if not failures else 0} passed, {1 if failures else 0} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
