#!/usr/bin/env python3
"""Reference files for shorefix-interop, written by OpenCV itself.

Writes, next to this script:

- opencv_<case>.yaml and opencv_<case>.xml: calibrations written by
  cv2.FileStorage (camera_matrix, distortion_coefficients, image_width,
  image_height, and for some cases rvec/tvec and keys shorefix ignores),
  for 4, 5, 8, 12 and 14 distortion terms, as 1 x N and N x 1 matrices;
- bad_<case>.yaml and bad_<case>.xml: files OpenCV writes that shorefix must
  refuse (a 3 x 4 camera_matrix, 6 and 9 distortion terms, non-zero thin
  prism and tilt terms, no camera_matrix, no image_width);
- opencv_cases.csv: each good file's image size, K (row-major) and
  distortion as numpy holds them, for the reader's bit-for-bit check;
- opencv_projection.csv: cv2.projectPoints of a few camera-frame points
  (rvec = tvec = 0) with each good file's camera_matrix and distortion.

Run with a Python that has opencv-python-headless 4.x (OpenCV 4 writes the
`%YAML:1.0` header of the files in use) and numpy:

    python3 -m venv target/venv-gen
    target/venv-gen/bin/pip install 'opencv-python-headless<5' numpy scipy
    target/venv-gen/bin/python crates/shorefix-interop/tests/data/gen_opencv.py
"""

import csv
import os

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

K_A = np.array([[2200.0, 0.0, 959.5], [0.0, 2201.25, 539.5], [0.0, 0.0, 1.0]])
K_B = np.array([[1450.123456789, 0.0, 1023.75], [0.0, 1449.987654321, 767.3], [0.0, 0.0, 1.0]])

# name: (K, distortion, as a column (N x 1)?, width, height, rvec/tvec?)
GOOD = {
    "k4": (K_A, [-0.12, 0.03, 1.5e-4, -2.5e-4], False, 1920, 1080, False),
    "k5": (K_A, [-0.12, 0.03, 1.5e-4, -2.5e-4, -0.004], False, 1920, 1080, True),
    "k5col": (K_B, [0.081, -0.21, -3e-4, 7e-4, 0.052], True, 2048, 1536, False),
    "k8": (K_B, [0.35, -0.12, 2e-4, -1e-4, 0.011, 0.42, -0.08, 0.015], False, 2048, 1536, True),
    "k12": (K_A, [-0.2, 0.05, 1e-4, 2e-4, -0.01, 0.1, 0.02, -0.003, 0.0, 0.0, 0.0, 0.0], True, 1920, 1080, False),
    "k14": (K_B, [0.1, -0.05, -2e-4, 1e-4, 0.003, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], False, 2048, 1536, False),
}

RVEC = np.array([[0.1], [-0.25], [1.5]])
TVEC = np.array([[12.5], [-3.25], [100.0]])

# Points in the camera frame (x right, y down, z forward), metres.
POINTS = np.array(
    [
        [0.0, 0.0, 1.0],
        [0.1, -0.05, 1.0],
        [-0.3, 0.2, 1.5],
        [0.5, 0.3, 2.0],
        [-0.2, -0.25, 1.0],
        [12.0, -4.0, 60.0],
    ]
)


def write(path, entries):
    """entries: list of (key, value); value a numpy array or an int or a str."""
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    for key, value in entries:
        fs.write(key, value)
    fs.release()


def entries(k, dist, column, width, height, pose):
    d = np.array(dist, dtype=np.float64).reshape((-1, 1) if column else (1, -1))
    out = [
        ("calibration_time", "Thu Dec 17 09:00:00 2026"),
        ("image_width", width),
        ("image_height", height),
        ("camera_matrix", k),
        ("distortion_coefficients", d),
        ("avg_reprojection_error", 0.2874),
    ]
    if pose:
        out += [("rvec", RVEC), ("tvec", TVEC)]
    return out


def main():
    rows = []
    cases = []
    for name, (k, dist, column, width, height, pose) in GOOD.items():
        cases.append([name, width, height, " ".join(repr(float(c)) for c in k.flatten()), " ".join(repr(float(c)) for c in dist)])
        for ext in ("yaml", "xml"):
            write(os.path.join(HERE, f"opencv_{name}.{ext}"), entries(k, dist, column, width, height, pose))
        uv, _ = cv2.projectPoints(POINTS, np.zeros(3), np.zeros(3), k, np.array(dist, dtype=np.float64))
        for p, q in zip(POINTS, uv.reshape(-1, 2)):
            rows.append([name, *[repr(float(c)) for c in p], repr(float(q[0])), repr(float(q[1]))])
    with open(os.path.join(HERE, "opencv_projection.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["case", "x", "y", "z", "u", "v"])
        w.writerows(rows)
    with open(os.path.join(HERE, "opencv_cases.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["case", "width", "height", "K", "distortion"])
        w.writerows(cases)

    k5 = [-0.12, 0.03, 1.5e-4, -2.5e-4, -0.004]
    prism = [-0.2, 0.05, 1e-4, 2e-4, -0.01, 0.1, 0.02, -0.003, 0.0, 1e-3, 0.0, 0.0]
    tilt = [0.1, -0.05, -2e-4, 1e-4, 0.003, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.002]
    bad = {
        "k3x4": entries(np.hstack([K_A, np.zeros((3, 1))]), k5, False, 1920, 1080, False),
        "dist6": entries(K_A, k5 + [0.01], False, 1920, 1080, False),
        "dist9": entries(K_A, k5 + [0.01, 0.0, 0.0, 0.0], False, 1920, 1080, False),
        "prism": entries(K_A, prism, False, 1920, 1080, False),
        "tilt": entries(K_B, tilt, True, 2048, 1536, False),
        "nocamera": [e for e in entries(K_A, k5, False, 1920, 1080, False) if e[0] != "camera_matrix"],
        "nowidth": [e for e in entries(K_A, k5, False, 1920, 1080, False) if e[0] != "image_width"],
    }
    for name, e in bad.items():
        for ext in ("yaml", "xml"):
            write(os.path.join(HERE, f"bad_{name}.{ext}"), e)


if __name__ == "__main__":
    main()
