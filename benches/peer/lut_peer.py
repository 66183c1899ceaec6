#!/usr/bin/env python3
"""The lookup map as a user would write it without shorefix: numpy + OpenCV
`cv2.undistortPoints` (tight criteria) + pymap3d (`los.lookAtSpheroid`,
`geodetic2enu`) + OpenEXR. The peer of `shorefix lut` in BENCHMARKS.md.

usage: benches/peer/lut_peer.py CAMERA.toml OUT.exr   (explicit yaw/pitch/roll pose)

What it does, per stage (timed separately):
1. every pixel centre -> cv2.undistortPoints with criteria (COUNT+EPS, 100, 1e-12)
2. ray in the camera frame -> ENU by the README's yaw/pitch/roll convention
   -> azimuth and tilt from nadir
3. pymap3d.los.lookAtSpheroid on an ellipsoid inflated by the surface height
   (a + h, b + h: a shortcut, not the surface h above the ellipsoid) -- no refraction: pymap3d
   has none, so the result is not the same map; it is the same work
4. pymap3d.geodetic2enu -> east/north; range from lookAtSpheroid;
   footprints from np.gradient of east/north over u and v
5. OpenEXR write, 7 FLOAT channels, ZIP
"""
import sys
import time
import tomllib

import cv2
import numpy as np
import OpenEXR
import pymap3d
import pymap3d.los


def main():
    cam_path, out = sys.argv[1], sys.argv[2]
    conf = tomllib.load(open(cam_path, "rb"))
    c, p = conf["camera"], conf["pose"]
    w, h = c["width"], c["height"]
    hs = conf.get("surface", {}).get("height", 0.0)
    t = {}

    t0 = time.perf_counter()
    K = np.array([[c["fx"], c.get("skew", 0.0), c["cx"]], [0, c["fy"], c["cy"]], [0, 0, 1]])
    dist = np.array(c.get("distortion", []) + [0.0] * (5 - len(c.get("distortion", []))))
    uu, vv = np.meshgrid(np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64))
    pts = np.stack([uu.ravel(), vv.ravel()], axis=-1).reshape(-1, 1, 2)
    crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 100, 1e-12)
    und = cv2.undistortPoints(pts, K, dist, criteria=crit).reshape(-1, 2)
    t["undistort"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    y, pt, r = np.radians([p["yaw"], p["pitch"], p.get("roll", 0.0)])
    f = np.array([np.sin(y) * np.cos(pt), np.cos(y) * np.cos(pt), np.sin(pt)])
    r0 = np.array([np.cos(y), -np.sin(y), 0.0])
    d0 = np.cross(f, r0)
    xa = np.cos(r) * r0 + np.sin(r) * d0
    ya = -np.sin(r) * r0 + np.cos(r) * d0
    d = und[:, :1] * xa + und[:, 1:2] * ya + f
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    az = np.degrees(np.arctan2(d[:, 0], d[:, 1]))
    tilt = np.degrees(np.arccos(np.clip(-d[:, 2], -1, 1)))
    t["rays"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    wgs = pymap3d.Ellipsoid.from_name("wgs84")
    ell = pymap3d.Ellipsoid(wgs.semimajor_axis + hs, wgs.semiminor_axis + hs)
    lat0, lon0, h0 = p["camera"]["lat"], p["camera"]["lon"], p["camera"]["h"]
    lat, lon, rng = pymap3d.los.lookAtSpheroid(lat0, lon0, h0 - hs, az, tilt, ell=ell)
    t["lookAtSpheroid"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    e, n, _ = pymap3d.geodetic2enu(lat, lon, np.full_like(lat, hs), lat0, lon0, hs)
    e, n = e.reshape(h, w), n.reshape(h, w)
    eu, ev = np.gradient(e, axis=1), np.gradient(e, axis=0)
    nu, nv = np.gradient(n, axis=1), np.gradient(n, axis=0)
    dd = np.hypot(e, n)
    ae, an = e / dd, n / dd
    along = np.abs(eu * ae + nu * an) + np.abs(ev * ae + nv * an)
    cross = np.abs(-eu * an + nu * ae) + np.abs(-ev * an + nv * ae)
    t["enu+footprint"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    chans = {
        "lat": lat.reshape(h, w), "lon": lon.reshape(h, w), "east": e, "north": n,
        "range": rng.reshape(h, w), "footprint_along": along, "footprint_cross": cross,
    }
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    OpenEXR.File(header, {k: np.ascontiguousarray(v, dtype=np.float32) for k, v in chans.items()}).write(out)
    t["exr_write"] = time.perf_counter() - t0

    total = sum(t.values())
    valid = np.isfinite(lat).mean()
    print(" ".join(f"{k} {v:.2f} s," for k, v in t.items()) + f" total {total:.2f} s, valid {100 * valid:.2f} %")


if __name__ == "__main__":
    main()
