"""Camera.calibrate against `shorefix calibrate --json` (bit for bit) on
examples/points/gdynia.csv, from the file and from arrays."""

import json
import math

import numpy as np
import pytest

import shorefix
from conftest import GDYNIA, POINTS

SUMMARY_NUMBERS = [
    "yaw",
    "sigma_yaw",
    "pitch",
    "sigma_pitch",
    "roll",
    "sigma_roll",
    "lat",
    "sigma_east",
    "lon",
    "sigma_north",
    "camera_h",
    "sigma_camera_h",
    "fx",
    "sigma_fx",
    "k1",
    "sigma_k1",
    "rms_px",
    "sigma0",
    "iterations",
]


def cli_calibrate(cli, tmp_path, free):
    out = tmp_path / "calibrated.toml"
    args = ["calibrate", GDYNIA, POINTS, "-o", out, "--json"]
    if free:
        args += ["--free", ",".join(free)]
    rc, stdout, err = cli(*args)
    assert rc == 0, err
    lines = [json.loads(l) for l in stdout.splitlines()]
    return lines[:-1], lines[-1], out


def same(a, b):
    if isinstance(b, int):
        return a == b
    return float(a).hex() == float(b).hex()


@pytest.mark.parametrize("free", [[], ["height"], ["position", "focal"]])
def test_calibrate_from_the_points_file_equals_the_cli(cli, tmp_path, free):
    points, summary, written = cli_calibrate(cli, tmp_path, free)
    cam = shorefix.Camera.from_file(GDYNIA)
    calibrated, report = cam.calibrate(str(POINTS), free=free)
    keys = [k for k in SUMMARY_NUMBERS if k in summary]
    assert keys == [k for k in SUMMARY_NUMBERS if k in report]
    for k in keys:
        assert same(report[k], summary[k]), (k, report[k], summary[k])
    res = report["residuals"]
    assert len(points) == len(res["row"])
    for i, p in enumerate(points):
        assert int(res["row"][i]) == p["row"] and res["kind"][i] == p["kind"]
        for k in ["u", "v", "du", "dv", "px"]:
            assert same(res[k][i], p[k]), (i, k)
        if p["metres"] is None:
            assert math.isnan(res["metres"][i])
        else:
            assert same(res["metres"][i], p["metres"])
    # The calibrated camera is the file the CLI wrote, but for its comment.
    from_cli = shorefix.Camera.from_file(written)
    strip = lambda t: [l for l in t.splitlines() if not l.startswith("#")]
    assert strip(calibrated.toml) == strip(written.read_text())
    u, v = np.meshgrid(np.linspace(0, 1919, 7), np.linspace(300, 1079, 5))
    a, b = calibrated.locate(u, v), from_cli.locate(u, v)
    for k in a.keys():
        np.testing.assert_array_equal(a[k], b[k])
    np.testing.assert_array_equal(a.sigma_along, b.sigma_along)


def read_points_csv():
    control, horizon = [], []
    for line in POINTS.read_text().splitlines():
        line = line.strip()
        if not line or line.startswith("#") or line.lower().startswith("u,"):
            continue
        f = [x.strip() for x in line.split(",")]
        if f[2].lower() == "horizon":
            horizon.append((float(f[0]), float(f[1]), float(f[3]) if len(f) > 3 else math.nan))
        else:
            control.append(tuple(float(x) for x in f[:5]) + ((float(f[5]),) if len(f) > 5 else (math.nan,)))
    return control, horizon


def test_calibrate_from_arrays_equals_the_file():
    cam = shorefix.Camera.from_file(GDYNIA)
    _, from_file = cam.calibrate(POINTS, free=["height"])
    control, horizon = read_points_csv()
    dtype = [(n, "f8") for n in ["u", "v", "lat", "lon", "h", "sigma_px"]]
    structured = np.array(control, dtype=dtype)
    hz = {"u": [h[0] for h in horizon], "v": [h[1] for h in horizon], "sigma_px": [h[2] for h in horizon]}
    _, from_struct = cam.calibrate(structured, free=["height"], horizon=hz if horizon else None)
    as_dict = {n: structured[n] for n in structured.dtype.names}
    _, from_dict = cam.calibrate(as_dict, free=("height",), horizon=hz if horizon else None)
    for rep in (from_struct, from_dict):
        for k in SUMMARY_NUMBERS:
            if k in from_file:
                assert same(rep[k], from_file[k]), k
        np.testing.assert_array_equal(rep["residuals"]["du"], from_file["residuals"]["du"])


def test_calibrate_errors_name_the_point(tmp_path):
    cam = shorefix.Camera.from_file(GDYNIA)
    control, _ = read_points_csv()
    pts = {n: np.array([c[i] for c in control]) for i, n in enumerate(["u", "v", "lat", "lon", "h"])}
    pts["lat"][2] = math.nan
    with pytest.raises(ValueError, match=r"^points\[2\]: "):
        cam.calibrate(pts)
    bad = tmp_path / "bad.csv"
    bad.write_text("u,v,lat,lon,h\n1,2,3\n")
    with pytest.raises(ValueError, match=r"bad.csv: row 2: "):
        cam.calibrate(bad)
    with pytest.raises(OSError):
        cam.calibrate(tmp_path / "missing.csv")
