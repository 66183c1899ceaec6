"""Camera.locate and Camera.project against `shorefix locate/project --json`
(bit for bit), on grids with sky pixels, 2-D, broadcast and strided
inputs, NaN."""

import math
import time

import numpy as np
import pytest

import shorefix
from conftest import GDYNIA, SMALL

LOCATE_KEYS = [
    "lat",
    "lon",
    "h",
    "range",
    "east",
    "north",
    "footprint_along",
    "footprint_cross",
    "d_east_d_level",
    "d_north_d_level",
]


def grid(cam, nu=13, nv=11):
    """Pixels over the whole frame and a little past it, sky rows included,
    at non-round positions; 2-D (nv, nu)."""
    u = np.linspace(-3.25, cam.width + 2.75, nu)
    v = np.linspace(-2.5, cam.height + 1.75, nv)
    return np.meshgrid(u, v)


def cli_locate(cli_json, camera_file, u, v):
    args = []
    for a, b in zip(u.ravel(), v.ravel()):
        args += [repr(float(a)), repr(float(b))]
    return cli_json("locate", camera_file, *args)


def assert_same_as_cli(res, lines, sigma):
    flat = {k: res[k].ravel() for k in res.keys()}
    assert len(lines) == flat["status"].size
    for i, line in enumerate(lines):
        assert shorefix.status_name(int(flat["status"][i])) == line["status"], i
        keys = LOCATE_KEYS + (["sigma_along", "sigma_cross"] if sigma else [])
        for k in keys:
            got = float(flat[k][i])
            if line["status"] == "ok" and k in line:
                # JSON numbers are shortest round-trip digits: float() of them
                # is the CLI's f64 exactly.
                assert got.hex() == float(line[k]).hex(), (i, k, got, line[k])
            else:
                assert math.isnan(got), (i, k, got)
        if not sigma:
            assert "sigma_along" not in line


@pytest.mark.parametrize("camera_file", [GDYNIA, SMALL])
def test_locate_equals_the_cli_bit_for_bit(cli_json, camera_file):
    cam = shorefix.Camera.from_file(camera_file)
    u, v = grid(cam)
    res = cam.locate(u, v)
    assert res.shape == [11, 13] and res.status.dtype == np.int8
    assert res.sigma_along is None and "sigma_along" not in res
    statuses = set(res.status.ravel().tolist())
    assert shorefix.STATUS_OK in statuses and shorefix.STATUS_ABOVE_HORIZON in statuses
    assert_same_as_cli(res, cli_locate(cli_json, camera_file, u, v), sigma=False)


def test_locate_with_uncertainty_equals_the_cli(cli_json, sigma_camera_file):
    cam = shorefix.Camera.from_file(sigma_camera_file)
    u, v = grid(cam, 9, 7)
    res = cam.locate(u, v)
    assert res.sigma_along is not None and res.sigma_along.shape == u.shape
    assert_same_as_cli(res, cli_locate(cli_json, sigma_camera_file, u, v), sigma=True)


def test_large_batch_equals_point_by_point():
    """The parallel path (more points than one task's chunk) gives what the
    single-point calls give."""
    cam = shorefix.Camera.from_file(GDYNIA)
    rng = np.random.default_rng(7)
    u = rng.uniform(0, cam.width, 20000)
    v = rng.uniform(0, cam.height, 20000)
    big = cam.locate(u, v)
    for i in range(0, 20000, 997):
        one = cam.locate(u[i], v[i])
        assert one.shape == []
        assert int(one.status) == int(big.status[i])
        for k in LOCATE_KEYS:
            a, b = float(one[k]), float(big[k][i])
            assert a.hex() == b.hex() or (math.isnan(a) and math.isnan(b))


def test_non_contiguous_2d_and_broadcast_inputs():
    cam = shorefix.Camera.from_file(GDYNIA)
    u2, v2 = grid(cam, 8, 6)
    ref = cam.locate(u2.copy(), v2.copy())
    # Fortran order, a transposed view, a strided view.
    uf, vf = np.asfortranarray(u2), np.asfortranarray(v2)
    assert not uf.flags["C_CONTIGUOUS"]
    same = cam.locate(uf, vf)
    t = cam.locate(u2.T, v2.T)
    big_u = np.zeros((6, 16))
    big_u[:, ::2] = u2
    strided = cam.locate(big_u[:, ::2], v2)
    # Broadcast: one row of u against a column of v.
    bc = cam.locate(u2[0], v2[:, :1])
    # Lists and ints convert.
    lists = cam.locate(u2.tolist(), v2.tolist())
    for k in ["status"] + LOCATE_KEYS:
        np.testing.assert_array_equal(same[k], ref[k])
        np.testing.assert_array_equal(t[k], ref[k].T)
        np.testing.assert_array_equal(strided[k], ref[k])
        np.testing.assert_array_equal(bc[k], ref[k])
        np.testing.assert_array_equal(lists[k], ref[k])
    ints = cam.locate(np.array([960, 100], dtype=np.int32), 700)
    assert ints.shape == [2] and int(ints.status[0]) == shorefix.STATUS_OK


def test_mismatched_shapes_are_a_value_error():
    cam = shorefix.Camera.from_file(GDYNIA)
    with pytest.raises(ValueError, match=r"u, v: shapes \[3\], \[4\] do not broadcast"):
        cam.locate(np.zeros(3), np.zeros(4))
    with pytest.raises(ValueError, match="lat, lon, h: shapes"):
        cam.project(np.zeros(2), np.zeros(2), np.zeros(5))


def test_nan_and_infinite_inputs_give_a_status():
    cam = shorefix.Camera.from_file(GDYNIA)
    res = cam.locate([math.nan, 960.0, math.inf, 960.0], [700.0, math.nan, 700.0, -math.inf])
    assert res.status.tolist() == [shorefix.STATUS_INVALID_INPUT] * 4
    assert shorefix.status_name(shorefix.STATUS_INVALID_INPUT) == "invalid_input"
    assert np.isnan(res.lat).all() and np.isnan(res.d_north_d_level).all()
    u, v, st = cam.project([math.nan, 95.0, 54.54], [18.56, 18.56, math.inf])
    assert st.tolist() == [shorefix.STATUS_INVALID_INPUT] * 3
    assert np.isnan(u).all() and np.isnan(v).all()


def test_empty_input():
    cam = shorefix.Camera.from_file(GDYNIA)
    res = cam.locate(np.zeros((0, 3)), 1.0)
    assert res.shape == [0, 3] and res.lat.shape == (0, 3)


def test_project_round_trip_and_default_height():
    cam = shorefix.Camera.from_file(GDYNIA)
    u, v = grid(cam, 21, 17)
    fix = cam.locate(u, v)
    inside = (u >= -0.5) & (u <= cam.width - 0.5) & (v >= -0.5) & (v <= cam.height - 0.5)
    ok = (fix.status == shorefix.STATUS_OK) & inside
    assert ok.sum() > 100
    pu, pv, st = cam.project(fix.lat, fix.lon, fix.h)
    assert (st[ok] == shorefix.STATUS_OK).all()
    assert np.abs(pu[ok] - u[ok]).max() < 1e-6 and np.abs(pv[ok] - v[ok]).max() < 1e-6
    # h left out: the water's height, the same pixel.
    qu, qv, qst = cam.project(fix.lat[ok], fix.lon[ok])
    assert (qst == shorefix.STATUS_OK).all()
    assert np.abs(qu - u[ok]).max() < 1e-5 and np.abs(qv - v[ok]).max() < 1e-5
    assert cam.surface_height == 31.4


def test_project_equals_the_cli(cli_json):
    cam = shorefix.Camera.from_file(GDYNIA)
    pts = [
        (54.535, 18.569, None),  # on the water, in the image
        (54.60, 18.60, None),  # outside the image: u, v still given
        (54.50, 18.50, 10.0),  # behind the camera
        (54.5420, 18.5900, 31.4),  # the target
        (54.533, 18.563, 73.0),  # the camera's own centre
    ]
    for lat, lon, h in pts:
        args = [repr(lat), repr(lon)] + ([repr(h)] if h is not None else [])
        (line,) = cli_json("project", GDYNIA, *args)
        u, v, st = cam.project(lat, lon, h)
        assert shorefix.status_name(int(st)) == line["status"]
        if "u" in line:
            assert float(u).hex() == float(line["u"]).hex()
            assert float(v).hex() == float(line["v"]).hex()
        else:
            assert math.isnan(float(u)) and math.isnan(float(v))
    statuses = {cli_json("project", GDYNIA, repr(a), repr(b))[0]["status"] for a, b, _ in pts}
    assert {"ok", "outside_image", "behind_camera"} <= statuses


def test_status_names_and_enum():
    names = [shorefix.status_name(c) for c in range(8)]
    assert names == [
        "ok",
        "above_horizon",
        "behind_camera",
        "outside_image",
        "no_convergence",
        "invalid_input",
        "no_intersection",
        "level_out_of_range",
    ]
    assert str(shorefix.Status.ABOVE_HORIZON) == "above_horizon"
    assert shorefix.Status(3) is shorefix.Status.OUTSIDE_IMAGE
    with pytest.raises(ValueError, match="code: no status has code 9"):
        shorefix.status_name(9)


def test_camera_properties():
    cam = shorefix.Camera.from_file(GDYNIA)
    assert (cam.width, cam.height) == (1920, 1080)
    assert (cam.fx, cam.fy, cam.cx, cam.cy, cam.skew) == (2200.0, 2200.0, 959.5, 539.5, 0.0)
    assert cam.distortion[:2] == [-0.12, 0.03]
    assert cam.position == (54.5330, 18.5630, 73.0)
    assert cam.frame_origin == (54.5330, 18.5630, 31.4)
    assert cam.uncertainty is None
    assert cam.toml == GDYNIA.read_text()
    again = shorefix.Camera.from_toml(cam.toml)
    a, b = cam.locate(960.0, 700.0), again.locate(960.0, 700.0)
    assert float(a.lat).hex() == float(b.lat).hex()


def test_locate_releases_the_gil():
    """Another Python thread runs while a batch is computed. With a switch
    interval of 1000 s the interpreter never takes the GIL from a thread:
    the main thread (which gives it up at each sleep(0)) can only tick while
    locate runs if locate released it."""
    import sys
    import threading

    cam = shorefix.Camera.from_file(GDYNIA)
    u = np.linspace(0, 1919, 400_000)
    v = np.full_like(u, 700.0)
    span = {}
    ticks = []

    def work():
        span["start"] = time.perf_counter()
        cam.locate(u, v)
        span["end"] = time.perf_counter()

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        t = threading.Thread(target=work)
        t.start()
        while t.is_alive():
            ticks.append(time.perf_counter())
            time.sleep(0)
        t.join()
    finally:
        sys.setswitchinterval(old)
    during = [x for x in ticks if span["start"] < x < span["end"]]
    assert during, "no tick of the main thread while locate ran: the GIL was held"
