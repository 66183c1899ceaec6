"""The Python package's benchmark (BENCHMARKS.md, "Python package"):
Camera.locate of N points from Python against the Rust batch
(examples/locate_batch.rs: Camera::locate over the same points on the same
rayon pool), alternated ROUNDS times in one run, best of each.

    python bench/locate.py RUST_EXAMPLE_BINARY CAMERA.toml [N] [ROUNDS]
"""

import subprocess
import sys
import time

import numpy as np

import shorefix


def points(cam, n, cols=1000):
    """The points of examples/locate_batch.rs, computed the same way."""
    rows = -(-n // cols)
    k = np.arange(n)
    u = (k % cols).astype(np.float64) * (cam.width / cols) + 0.25
    v = (k // cols).astype(np.float64) * (cam.height / rows) + 0.125
    return u, v


def main():
    exe, camera = sys.argv[1], sys.argv[2]
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 1_000_000
    rounds = int(sys.argv[4]) if len(sys.argv) > 4 else 5
    cam = shorefix.Camera.from_file(camera)
    u, v = points(cam, n)
    best_py, best_rs = float("inf"), float("inf")
    for _ in range(rounds):
        line = subprocess.run(
            [exe, camera, str(n), "3"], check=True, capture_output=True, text=True
        ).stdout
        best_rs = min(best_rs, float(line.split()[3]))
        print(line.strip())
        for _ in range(3):
            t = time.perf_counter()
            res = cam.locate(u, v)
            best_py = min(best_py, time.perf_counter() - t)
        print(f"python {n} points {best_py:.6f} s ({int((res.status == 0).sum())} on the water)")
    print(f"best: rust {best_rs:.4f} s, python {best_py:.4f} s, ratio {best_py / best_rs:.3f}")


if __name__ == "__main__":
    main()
