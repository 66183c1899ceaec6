"""Geoid undulation test vectors from PROJ itself.

N (metres, geoid above the WGS84 ellipsoid) from EGM96 15' (`egm96_15.gtx`,
Debian's `proj-data`) at sites worldwide, computed by PROJ's `vgridshift`
twice: with pyproj's bundled PROJ (`+proj=vgridshift +multiplier=1`, z_in = 0,
so z_out = N) and with Debian's `cct` command; the script asserts they agree
to 1e-6 m and writes pyproj's value.

Regenerate from the repository root:

    python3 tests/data/gen_geoid_vectors.py

Writes tests/data/geoid_egm96.csv with columns lat,lon,n (degrees, metres).

Also a GeoTIFF grid: tests/data/egm96_baltic.tif is a cut of the same grid made
with GDAL (`gdal_translate -of GTiff -co COMPRESS=DEFLATE -projwin 10 60 30 45
egm96_15.gtx egm96_baltic.tif`, PixelIsArea, 17 KB; remade when gdal_translate
is installed), and tests/data/geoid_egm96_baltic.csv holds N from PROJ reading
that GeoTIFF at sites inside it.
"""
import math
import os
import random
import shutil
import subprocess

import pyproj
from pyproj import Transformer

GRID = "/usr/share/proj/egm96_15.gtx"
HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "geoid_egm96.csv")
TIF = os.path.join(HERE, "egm96_baltic.tif")
OUT_TIF = os.path.join(HERE, "geoid_egm96_baltic.csv")


def sites():
    rng = random.Random(20261214)
    pts = [
        (54.533, 18.563),  # Gdynia
        (50.7361, -1.9792),  # Poole, the cliff camera
        (-33.9, 18.4), (35.6, 139.7), (-54.8, -68.3), (64.1, -21.9),
        (70.0, 23.7), (1.29, 103.85), (21.3, -157.86), (-8.5, 115.2),
        (0.0, 0.0), (0.0, 180.0), (0.0, -180.0), (10.0, 179.9), (-10.0, -179.9),
        (45.0, 179.875), (45.0, 179.99), (-45.0, -179.99),
        (89.9, 10.0), (-89.9, -10.0), (90.0, 0.0), (-90.0, 0.0),
        (12.25, 45.5), (12.3, 45.55), (-0.125, -0.125),  # on nodes and between
    ]
    for _ in range(80):
        pts.append((rng.uniform(-89.99, 89.99), rng.uniform(-180.0, 180.0)))
    return pts


def main():
    t = Transformer.from_pipeline(f"+proj=vgridshift +grids={GRID} +multiplier=1")
    pts = sites()
    n_py = [t.transform(lon, lat, 0.0)[2] for lat, lon in pts]
    inp = "".join(f"{lon!r} {lat!r} 0 0\n" for lat, lon in pts)
    out = subprocess.run(
        ["cct", "-d", "9", "+proj=vgridshift", f"+grids={GRID}", "+multiplier=1"],
        input=inp, capture_output=True, text=True, check=True,
    ).stdout.split("\n")
    n_cct = [float(line.split()[2]) for line in out if line.strip()]
    assert len(n_cct) == len(pts)
    for (lat, lon), a, b in zip(pts, n_py, n_cct):
        assert abs(a - b) < 1e-6, (lat, lon, a, b)
    with open(OUT, "w") as f:
        f.write("lat,lon,n\n")
        for (lat, lon), n in zip(pts, n_py):
            f.write(f"{lat!r},{lon!r},{n!r}\n")
    print(f"{OUT}: {len(pts)} sites; pyproj {pyproj.__version__} (PROJ {pyproj.proj_version_str}) and cct agree to 1e-6 m")

    if shutil.which("gdal_translate"):
        subprocess.run(["gdal_translate", "-q", "-of", "GTiff", "-co", "COMPRESS=DEFLATE",
                        "-projwin", "10", "60", "30", "45", GRID, TIF], check=True)
    rng = random.Random(7)
    # Node centres span 10.125..29.875 E, 45.125..59.875 N, but PROJ 9.5 gives
    # inf in the last (eastern, southern) cell of this PixelIsArea GeoTIFF
    # (east of 29.75, south of 45.25) while it interpolates the same cell of
    # the GTX; the sites stay where PROJ answers.
    tif_pts = [(54.533, 18.563), (59.87, 10.13), (45.25, 29.75), (50.0, 20.0), (52.2, 21.0)]
    tif_pts += [(rng.uniform(45.25, 59.87), rng.uniform(10.13, 29.75)) for _ in range(60)]
    t = Transformer.from_pipeline(f"+proj=vgridshift +grids={TIF} +multiplier=1")
    with open(OUT_TIF, "w") as f:
        f.write("lat,lon,n\n")
        for lat, lon in tif_pts:
            n = t.transform(lon, lat, 0.0)[2]
            assert math.isfinite(n), (lat, lon)
            f.write(f"{lat!r},{lon!r},{n!r}\n")
    print(f"{OUT_TIF}: {len(tif_pts)} sites from PROJ reading {os.path.basename(TIF)}")


if __name__ == "__main__":
    main()
