#!/usr/bin/env python3
"""Runs the f64 position rebuild of docs/map.md ("Positions in f64 outside
Rust": the python block after the `map_positions` marker, taken from the
document itself so the two cannot drift) on a map made by `shorefix lut`,
and compares it with `shorefix locate --json` (the f64 core, independent of
the map) at 600 random water pixels and the farthest one.

usage: tests/map_positions.py [SHOREFIX_BINARY] [CAMERA.toml ...]
Defaults: target/release/shorefix, examples/cameras/gdynia.toml and
examples/cameras/cliff200.toml. Exit 1 on any mismatch.

Tolerance, per pixel: the map stores locate's east/north rounded to f32
(within 0.6 of an f32 step, as tests/lut_openexr.py checks), so the rebuilt
point may be off by 0.6 · hypot(step(east), step(north)), plus 0.01 mm for
the f64 rebuild itself. The distance is measured on the ellipsoid (the
meridian and prime-vertical radii at the point).
"""
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MARKER = "<!-- map_positions:"


def snippet():
    """The python block of docs/map.md after the marker."""
    text = open(os.path.join(ROOT, "docs", "map.md"), encoding="utf-8").read()
    at = text.index(MARKER)
    m = re.compile(r"```python\n(.*?)```", re.S).search(text, at)
    if m is None:
        sys.exit("map_positions: no python block after the marker in docs/map.md")
    return m.group(1)


def distance_m(lat1, lon1, lat2, lon2, a=6378137.0, inv_f=298.257223563):
    """Horizontal distance (m) between nearby points, from the ellipsoid's
    radii of curvature."""
    f = 1.0 / inv_f
    e2 = f * (2.0 - f)
    phi = np.radians(lat1)
    w = np.sqrt(1.0 - e2 * np.sin(phi) ** 2)
    m_radius = a * (1.0 - e2) / w ** 3
    n_radius = a / w
    dn = np.radians(lat2 - lat1) * m_radius
    de = np.radians(lon2 - lon1) * n_radius * np.cos(phi)
    return np.hypot(dn, de)


def main():
    exe = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target/release/shorefix")
    cams = sys.argv[2:] or [os.path.join(ROOT, "examples/cameras", c)
                            for c in ("gdynia.toml", "cliff200.toml")]
    ns = {}
    exec(compile(snippet(), "docs/map.md (map_positions)", "exec"), ns)
    positions = ns["map_positions"]
    import OpenEXR

    failures = []
    rng = np.random.default_rng(20261217)
    with tempfile.TemporaryDirectory() as d:
        for cam in cams:
            path = os.path.join(d, "map.exr")
            subprocess.run([exe, "lut", cam, "-o", path, "--backend", "cpu"], check=True,
                           capture_output=True)
            lat, lon = positions(path)
            part = OpenEXR.File(path).parts[0]
            e = part.channels["east"].pixels
            n = part.channels["north"].pixels
            water = np.argwhere(np.isfinite(e))
            if len(water) == 0:
                failures.append(f"{cam}: no water pixel")
                continue
            far = np.argmax(np.hypot(e, n)[np.isfinite(e)])
            pick = np.concatenate([water[rng.choice(len(water), 600, replace=False)],
                                   water[far:far + 1]])
            args = [exe, "locate", cam, "--json"]
            for j, i in pick:
                args += [str(int(i)), str(int(j))]
            out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
            worst = (0.0, 0.0, None)
            for line, (j, i) in zip(map(json.loads, out.splitlines()), pick):
                if line["status"] != "ok":
                    failures.append(f"{cam} ({i}, {j}): locate says {line['status']}")
                    continue
                d_m = float(distance_m(line["lat"], line["lon"], lat[j, i], lon[j, i]))
                tol = 0.6 * float(np.hypot(np.spacing(np.float32(abs(e[j, i]))),
                                           np.spacing(np.float32(abs(n[j, i]))))) + 1e-5
                if not d_m <= tol:
                    failures.append(f"{cam} ({i}, {j}): rebuilt {lat[j, i]!r}, {lon[j, i]!r}; "
                                    f"locate {line['lat']!r}, {line['lon']!r}: {d_m * 1e3:.3f} mm, "
                                    f"tolerance {tol * 1e3:.3f} mm")
                if d_m > worst[0]:
                    worst = (d_m, tol, (int(i), int(j), float(np.hypot(e[j, i], n[j, i]))))
            print(f"map_positions: {os.path.basename(cam)}: {len(pick)} pixels, largest difference "
                  f"{worst[0] * 1e3:.3f} mm (tolerance there {worst[1] * 1e3:.3f} mm, "
                  f"pixel {worst[2][:2]}, {worst[2][2] / 1e3:.1f} km out)")
    if failures:
        print("\n".join(failures[:20]), file=sys.stderr)
        sys.exit(1)
    print("map_positions: ok")


if __name__ == "__main__":
    main()
