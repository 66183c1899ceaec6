#!/usr/bin/env python3
"""Reference vectors and files for the CIRN (Coastal Imaging Research Network)
formats of shorefix-interop.

The lens equations are those of the CIRN toolbox's distortUV.m
(X_CoreFunctions/photogrammetryFunctions), re-derived here from its
published text, with its intrinsics vector

    [NU NV c0U c0V fx fy d1 d2 d3 t1 t2]

and its pixel origin: MATLAB's, U = 1 at the centre of the first column
(imageRectifier.m reads I(round(Vd), round(Ud))):

    x = (U - c0U) / fx,  y = (V - c0V) / fy      (undistorted, normalised)
    r2 = x^2 + y^2
    fr = 1 + d1 r2 + d2 r2^2 + d3 r2^3
    dx = 2 t1 x y + t2 (r2 + 2 x^2)
    dy = t1 (r2 + 2 y^2) + 2 t2 x y
    Ud = (x fr + dx) fx + c0U,  Vd = (y fr + dy) fy + c0V

Writes, next to this script:

- cirn_distort.csv: for each intrinsics vector and normalised point (x, y),
  the distorted 1-based pixel (Ud, Vd);
- cirn_calibration.mat (scipy.io.savemat, MATLAB level 5): `intrinsics`
  1 x 11, `extrinsics` 1 x 6 and variables a reader must skip (a string, a
  struct, another matrix); cirn_calibration_compressed.mat: the same,
  compressed as MATLAB's default `save` writes; cirn_intrinsics_column.mat: `intrinsics` as
  11 x 1 and no extrinsics;
- bad_cirn_nointrinsics.mat (extrinsics only), bad_cirn_intrinsics10.mat
  (10 numbers);
- cirn_calibration.txt: the same calibration in shorefix's text form (one
  line of 11 numbers, one of 6, `#` comments).

Run with numpy and scipy (see gen_opencv.py for the venv):

    target/venv-gen/bin/python crates/shorefix-interop/tests/data/gen_cirn.py
"""

import csv
import os

import numpy as np
import scipy.io
import scipy.io.matlab._mio5 as mio5

# savemat stamps the header with time.asctime(): a fixed stamp keeps the
# files the same from run to run.
mio5.time.asctime = lambda *a: "Thu Dec 17 09:00:00 2026"

HERE = os.path.dirname(os.path.abspath(__file__))

INTRINSICS = {
    # An Argus station camera: 1-based centre of a 1392 x 1040 chip.
    "argus": [1392, 1040, 696.5, 520.5, 1510.2, 1511.7, -0.21, 0.11, -0.02, 3e-4, -5e-4],
    # A drone frame, off-centre principal point.
    "uav": [4000, 2250, 1991.8765, 1130.2345, 2850.125, 2851.5, 0.043, -0.11, 0.09, -1.2e-3, 8e-4],
    # Radial only.
    "radial": [1920, 1080, 960.5, 540.5, 2200.0, 2200.0, -0.12, 0.03, 0.0, 0.0, 0.0],
    # Tangential only.
    "tangential": [1280, 720, 641.25, 359.75, 1000.0, 1003.0, 0.0, 0.0, 0.0, 2e-3, -1.5e-3],
}

POINTS = [(0.0, 0.0), (0.1, -0.05), (-0.3, 0.2), (0.25, 0.15), (-0.2, -0.25), (0.41, -0.22)]

EXTRINSICS = [412.5, 1180.25, 15.75, 4.7123889803846897, 1.2217304763960306, -0.0174532925199433]


def distort_uv(x, y, i):
    nu, nv, c0u, c0v, fx, fy, d1, d2, d3, t1, t2 = i
    r2 = x * x + y * y
    fr = 1 + d1 * r2 + d2 * r2 * r2 + d3 * r2 * r2 * r2
    dx = 2 * t1 * x * y + t2 * (r2 + 2 * x * x)
    dy = t1 * (r2 + 2 * y * y) + 2 * t2 * x * y
    xd = x * fr + dx
    yd = y * fr + dy
    return xd * fx + c0u, yd * fy + c0v


def main():
    with open(os.path.join(HERE, "cirn_distort.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["case", "NU", "NV", "c0U", "c0V", "fx", "fy", "d1", "d2", "d3", "t1", "t2", "x", "y", "Ud", "Vd"])
        for name, i in INTRINSICS.items():
            for x, y in POINTS:
                ud, vd = distort_uv(x, y, i)
                w.writerow([name, *[repr(float(c)) for c in i], repr(x), repr(y), repr(ud), repr(vd)])

    argus = np.array([INTRINSICS["argus"]], dtype=np.float64)
    ext = np.array([EXTRINSICS], dtype=np.float64)
    scipy.io.savemat(
        os.path.join(HERE, "cirn_calibration.mat"),
        {
            "intrinsics": argus,
            "extrinsics": ext,
            "note": "argus02b c1, shorefix-interop test fixture",
            "initialCamSolutionMeta": {"solutionType": "GCP", "worldCoordSys": "local"},
            "other": np.eye(3),
        },
    )
    # Compressed, as MATLAB's default save (v7) writes.
    scipy.io.savemat(
        os.path.join(HERE, "cirn_calibration_compressed.mat"),
        {"intrinsics": argus, "extrinsics": ext, "note": "compressed"},
        do_compression=True,
    )
    scipy.io.savemat(os.path.join(HERE, "cirn_intrinsics_column.mat"), {"intrinsics": argus.T})
    scipy.io.savemat(os.path.join(HERE, "bad_cirn_nointrinsics.mat"), {"extrinsics": ext})
    scipy.io.savemat(os.path.join(HERE, "bad_cirn_intrinsics10.mat"), {"intrinsics": argus[:, :10]})

    with open(os.path.join(HERE, "cirn_calibration.txt"), "w") as f:
        f.write("# CIRN calibration of argus02b c1\n")
        f.write("# intrinsics: NU NV c0U c0V fx fy d1 d2 d3 t1 t2\n")
        f.write(" ".join(repr(float(c)) for c in INTRINSICS["argus"]) + "\n")
        f.write("# extrinsics: x y z azimuth tilt swing (radians)\n")
        f.write(", ".join(repr(float(c)) for c in EXTRINSICS) + "\n")


if __name__ == "__main__":
    main()
