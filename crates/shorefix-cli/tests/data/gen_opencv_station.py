#!/usr/bin/env python3
"""Reference vectors for `shorefix import opencv --crs` followed by
`shorefix project`: an OpenCV pose (rvec, tvec) in NAD83 / North Carolina
(EPSG:32119, metres, GRS80), heights ellipsoidal, its file written by
cv2.FileStorage and its pixels by cv2.projectPoints.

The world frame of rvec/tvec is the CRS's x (grid east), y (grid north),
z (up) taken as Cartesian, exact at the camera: the points given to
cv2.projectPoints are in the local Cartesian frame at the camera whose axes
are grid east, grid north and the ellipsoid normal, its origin moved to the
camera's CRS coordinates. That frame is the true-north topocentric frame
(PROJ's `topocentric`, GRS80) turned by the meridian convergence gamma,
from pyproj.Geod (GeographicLib) azimuths toward the grid points 100 m
north and south. The camera's rotation is built here directly from a grid
azimuth, an elevation and a roll (camera x right, y down, z forward), and
rvec = cv2.Rodrigues(R), tvec = -R C.

Writes, next to this script:

- opencv_station.yaml: image_width, image_height, camera_matrix,
  distortion_coefficients (5), rvec, tvec (cv2.FileStorage);
- opencv_station_points.csv: lat, lon, h (GRS80 degrees, metres) of water
  points and the pixel u, v cv2.projectPoints gives (0-based, shorefix's).

    target/venv-gen/bin/pip install pyproj numpy 'opencv-python-headless<5'
    target/venv-gen/bin/python crates/shorefix-cli/tests/data/gen_opencv_station.py
"""

import math
import os

import cv2
import numpy as np
import pyproj
from pyproj import CRS, Transformer

HERE = os.path.dirname(os.path.abspath(__file__))

CRS_DEF = "EPSG:32119"
W, H = 1920, 1080
K = np.array([[1800.5, 0.0, 959.5], [0.0, 1801.25, 539.5], [0.0, 0.0, 1.0]])
DIST = np.array([[-0.12, 0.035, 0.0002, -0.0003, -0.004]])
C = np.array([901_970.5, 274_005.25, 9.8])  # EPSG:32119 x, y; z ellipsoidal
AZ_GRID, ELEV, ROLL = 68.0, -11.0, 0.75  # degrees
WATER_H = -36.9


def rotation(az, el, roll):
    """World (grid E, N, up) -> camera (x right, y down, z forward)."""
    a, e, r = map(math.radians, (az, el, roll))
    f = np.array([math.sin(a) * math.cos(e), math.cos(a) * math.cos(e), math.sin(e)])
    right = np.cross(f, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    down = np.cross(f, right)
    # Roll about the optical axis: x turns toward y (down) by r.
    x = math.cos(r) * right + math.sin(r) * down
    y = -math.sin(r) * right + math.cos(r) * down
    return np.array([x, y, f])


def main():
    crs = CRS.from_user_input(CRS_DEF)
    geo = crs.geodetic_crs
    to_geo = Transformer.from_crs(crs, geo, always_xy=True, only_best=True)
    geod = geo.get_geod()
    x, y, z = (float(v) for v in C)
    lon0, lat0 = to_geo.transform(x, y, errcheck=True)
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
    r = rotation(AZ_GRID, ELEV, ROLL)
    rvec, _ = cv2.Rodrigues(r)
    tvec = -r @ C.reshape(3, 1)
    rows = []
    for daz in np.linspace(-25.0, 25.0, 9):
        for dist in (70.0, 120.0, 200.0, 320.0, 550.0):
            lon, lat, _ = geod.fwd(lon0, lat0, AZ_GRID + gamma + daz, dist)
            e, n, u = topo.transform(lon, lat, WATER_H, errcheck=True)
            world = np.array([[x + cg * e - sg * n, y + sg * e + cg * n, z + u]])
            px, _ = cv2.projectPoints(world, rvec, tvec, K, DIST)
            pu, pv = px.reshape(2)
            if -0.5 <= pu <= W - 0.5 and -0.5 <= pv <= H - 0.5:
                rows.append((lat, lon, WATER_H, float(pu), float(pv)))
    fs = cv2.FileStorage(os.path.join(HERE, "opencv_station.yaml"), cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", W)
    fs.write("image_height", H)
    fs.write("camera_matrix", K)
    fs.write("distortion_coefficients", DIST)
    fs.write("rvec", rvec)
    fs.write("tvec", tvec)
    fs.release()
    path = os.path.join(HERE, "opencv_station_points.csv")
    with open(path, "w") as out:
        out.write(f"# OpenCV {cv2.__version__}, pyproj {pyproj.__version__}, PROJ {pyproj.proj_version_str}; gen_opencv_station.py\n")
        out.write(f"# camera lat {lat0!r} lon {lon0!r} h {z!r}; gamma {gamma!r} deg; water h {WATER_H!r}\n")
        out.write("# lat,lon,h: GRS80 degrees, ellipsoidal m; u,v: cv2.projectPoints (0-based)\n")
        out.write("lat,lon,h,u,v\n")
        for row in rows:
            out.write(",".join(repr(float(v)) for v in row) + "\n")
    print(f"{path}: {len(rows)} points, gamma {gamma} deg")


if __name__ == "__main__":
    main()
