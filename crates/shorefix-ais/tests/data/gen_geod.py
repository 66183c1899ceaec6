"""Reference moves for shorefix-ais's track tests: points moved a distance
along an azimuth on WGS84 by GeographicLib's direct geodesic (pyproj.Geod).

Run from the repository root with target/venv-gen (pip install pyproj):
    target/venv-gen/bin/python crates/shorefix-ais/tests/data/gen_geod.py
writes crates/shorefix-ais/tests/data/geod_moves.csv.
"""
import csv
import os

import pyproj

geod = pyproj.Geod(ellps="WGS84")
rows = []
for lat in (-62.0, 0.0, 35.5, 54.5330, 78.2):
    for lon in (-179.9995, 18.563, 179.9999):
        for az in (0.0, 37.0, 90.0, 181.5, 270.0, 333.3):
            for dist in (0.5, 12.0, 150.0, 400.0):
                lon2, lat2, _ = geod.fwd(lon, lat, az, dist)
                rows.append((lat, lon, az, dist, repr(lat2), repr(lon2)))
out = os.path.join(os.path.dirname(__file__), "geod_moves.csv")
with open(out, "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n")
    w.writerow(["lat", "lon", "azimuth", "distance", "lat2", "lon2"])
    w.writerows(rows)
print(f"{len(rows)} moves, pyproj {pyproj.__version__}, PROJ {pyproj.proj_version_str}")
