#!/usr/bin/env python3
"""Reference vectors for `shorefix import cirn` followed by `shorefix
project` and `shorefix locate`: a CIRN station in NAD83 / North Carolina
(EPSG:32119, metres, GRS80), heights ellipsoidal (no geoid grid needed).

CIRN's equations, re-derived from the toolbox's published text
(X_CoreFunctions of the CIRN Quantitative Coastal Imaging Toolbox):

- CIRNangles2R(azimuth, tilt, swing): R, world -> camera, rows
    [-ca cs - sa ct ss,  cs sa - ss ct ca,  -ss st]
    [-ss ca + cs ct sa,  ss sa + cs ct ca,   cs st]
    [ st sa,             st ca,             -ct   ]
  (ca = cos azimuth, st = sin tilt, ...), the world x east, y north, z up;
- intrinsicsExtrinsics2P: K = [[-fx, 0, c0U], [0, -fy, c0V], [0, 0, 1]],
  P = K R [I | -C], C = (x, y, z) the camera; (U, V) = (P X)_1,2 / (P X)_3;
- distortUV: x = (U - c0U)/fx, y = (V - c0V)/fy, r2 = x^2 + y^2,
  fr = 1 + d1 r2 + d2 r2^2 + d3 r2^3, dx = 2 t1 x y + t2 (r2 + 2x^2),
  dy = t1 (r2 + 2y^2) + 2 t2 x y, Ud = (x fr + dx) fx + c0U,
  Vd = (y fr + dy) fy + c0V; pixels 1-based (MATLAB's).

CIRN applies them to the CRS's coordinates as if they were a flat
Cartesian frame. Here they are applied where that is exact: in the local
Cartesian frame at the camera whose axes are the CRS's grid east, grid
north and the ellipsoid normal there. Its grid north is the true-north
topocentric frame (PROJ's `topocentric`, GRS80) turned by the meridian
convergence gamma at the camera, gamma from pyproj.Geod (GeographicLib)
geodesic azimuths toward the grid points 100 m north and south of the
camera. The water points are on the surface of constant ellipsoidal
height h_w, placed by Geod.fwd from the camera; shorefix's pixel is
CIRN's minus 1 (0-based).

Writes, next to this script:

- cirn_station.txt: the calibration in CIRN's text form (intrinsics,
  extrinsics in EPSG:32119, radians);
- cirn_station_points.csv: lat, lon, h (GRS80 degrees, metres), the
  shorefix pixel u, v, and U, V CIRN gives for the point's own EPSG:32119
  coordinates taken as flat (what CIRN itself computes; not exact).

    target/venv-gen/bin/pip install pyproj numpy
    target/venv-gen/bin/python crates/shorefix-cli/tests/data/gen_cirn_station.py
"""

import math
import os

import numpy as np
import pyproj
from pyproj import CRS, Transformer

HERE = os.path.dirname(os.path.abspath(__file__))

CRS_DEF = "EPSG:32119"
INTRINSICS = [1392.0, 1040.0, 696.5, 520.5, 1510.2, 1511.7, -0.21, 0.11, -0.02, 0.0003, -0.0005]
# Camera x, y (EPSG:32119, m), z (ellipsoidal, m); azimuth, tilt, swing (rad).
EXTRINSICS = [901951.25, 274020.5, 6.35, 1.3089969389957472, 1.2566370614359172, -0.0125]
WATER_H = -36.9  # the water's ellipsoidal height, m (import --z)


def cirn_r(a, t, s):
    sa, ca = math.sin(a), math.cos(a)
    st, ct = math.sin(t), math.cos(t)
    ss, cs = math.sin(s), math.cos(s)
    return np.array(
        [
            [-ca * cs - sa * ct * ss, cs * sa - ss * ct * ca, -ss * st],
            [-ss * ca + cs * ct * sa, ss * sa + cs * ct * ca, cs * st],
            [st * sa, st * ca, -ct],
        ]
    )


def xyz_to_dist_uv(world, cam, intr, ext):
    """CIRN's intrinsicsExtrinsics2P, projection and distortUV: 1-based."""
    nu, nv, c0u, c0v, fx, fy, d1, d2, d3, t1, t2 = intr
    k = np.array([[-fx, 0.0, c0u], [0.0, -fy, c0v], [0.0, 0.0, 1.0]])
    r = cirn_r(ext[3], ext[4], ext[5])
    ic = np.hstack([np.eye(3), -np.asarray(cam, float).reshape(3, 1)])
    p = k @ r @ ic
    p = p / p[2, 3]
    h = p @ np.append(np.asarray(world, float), 1.0)
    u, v = h[0] / h[2], h[1] / h[2]
    x, y = (u - c0u) / fx, (v - c0v) / fy
    r2 = x * x + y * y
    fr = 1 + d1 * r2 + d2 * r2**2 + d3 * r2**3
    dx = 2 * t1 * x * y + t2 * (r2 + 2 * x * x)
    dy = t1 * (r2 + 2 * y * y) + 2 * t2 * x * y
    return (x * fr + dx) * fx + c0u, (y * fr + dy) * fy + c0v


def main():
    crs = CRS.from_user_input(CRS_DEF)
    geo = crs.geodetic_crs
    to_geo = Transformer.from_crs(crs, geo, always_xy=True, only_best=True)
    geod = geo.get_geod()
    x, y, z = EXTRINSICS[:3]
    lon0, lat0 = to_geo.transform(x, y, errcheck=True)
    # gamma: the true azimuth of grid north at the camera.
    lon_n, lat_n = to_geo.transform(x, y + 100.0, errcheck=True)
    lon_s, lat_s = to_geo.transform(x, y - 100.0, errcheck=True)
    az_n, _, _ = geod.inv(lon0, lat0, lon_n, lat_n)
    az_s, _, _ = geod.inv(lon0, lat0, lon_s, lat_s)
    gamma = az_n + ((az_s + 180.0 - az_n + 180.0) % 360.0 - 180.0) / 2.0
    topo = Transformer.from_pipeline(
        "+proj=pipeline +step +proj=unitconvert +xy_in=deg +xy_out=rad "
        "+step +proj=cart +ellps=GRS80 "
        f"+step +proj=topocentric +ellps=GRS80 +lon_0={lon0!r} +lat_0={lat0!r} +h_0={z!r}"
    )
    g = math.radians(gamma)
    cg, sg = math.cos(g), math.sin(g)
    rows = []
    az_c = math.degrees(EXTRINSICS[3]) + gamma
    for daz in np.linspace(-22.0, 22.0, 9):
        for dist in (90.0, 140.0, 220.0, 350.0, 600.0):
            lon, lat, _ = geod.fwd(lon0, lat0, az_c + daz, dist)
            e, n, u = topo.transform(lon, lat, WATER_H, errcheck=True)
            # True-north ENU to the grid-aligned frame at the camera, its
            # origin moved to the camera's CRS coordinates (a translation:
            # CIRN's P needs a camera away from the origin).
            local = (x + cg * e - sg * n, y + sg * e + cg * n, z + u)
            ud, vd = xyz_to_dist_uv(local, (x, y, z), INTRINSICS, EXTRINSICS)
            if not (1.0 <= ud <= INTRINSICS[0] and 1.0 <= vd <= INTRINSICS[1]):
                continue
            gx, gy = to_geo.transform(lon, lat, direction="INVERSE", errcheck=True)
            fu, fv = xyz_to_dist_uv((gx, gy, WATER_H), (x, y, z), INTRINSICS, EXTRINSICS)
            rows.append((lat, lon, WATER_H, ud - 1.0, vd - 1.0, fu, fv))
    with open(os.path.join(HERE, "cirn_station.txt"), "w") as out:
        out.write(f"# CIRN station in {CRS_DEF} ({crs.name}), heights ellipsoidal (GRS80)\n")
        out.write("# intrinsics: NU NV c0U c0V fx fy d1 d2 d3 t1 t2\n")
        out.write(" ".join(repr(v) for v in INTRINSICS) + "\n")
        out.write("# extrinsics: x y z azimuth tilt swing (radians)\n")
        out.write(", ".join(repr(v) for v in EXTRINSICS) + "\n")
    path = os.path.join(HERE, "cirn_station_points.csv")
    with open(path, "w") as out:
        out.write(f"# pyproj {pyproj.__version__}, PROJ {pyproj.proj_version_str}; gen_cirn_station.py\n")
        out.write(f"# camera lat {lat0!r} lon {lon0!r} h {z!r}; gamma {gamma!r} deg; water h {WATER_H!r}\n")
        out.write("# lat,lon,h: GRS80 degrees, ellipsoidal m; u,v: shorefix pixel (CIRN's - 1);\n")
        out.write("# flat_U,flat_V: CIRN's 1-based pixel from the point's EPSG:32119 x, y taken as flat\n")
        out.write("lat,lon,h,u,v,flat_U,flat_V\n")
        for r in rows:
            out.write(",".join(repr(float(v)) for v in r) + "\n")
    print(f"{path}: {len(rows)} points, gamma {gamma} deg")


if __name__ == "__main__":
    main()
