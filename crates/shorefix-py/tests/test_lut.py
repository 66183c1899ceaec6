"""write_lut, Lut.open, Lut.sample and sample_at_level: the map equals the
command line's, and samples agree with locate within docs/map.md's bounds."""

import math

import numpy as np
import pytest

import shorefix
from conftest import SMALL


@pytest.fixture(scope="module")
def small_map(tmp_path_factory):
    path = tmp_path_factory.mktemp("map") / "small.exr"
    cam = shorefix.Camera.from_file(SMALL)
    summary = shorefix.write_lut(cam, path, backend="cpu")
    return cam, path, summary


def test_write_lut_equals_the_cli_map(cli, small_map, tmp_path):
    cam, path, summary = small_map
    assert summary["backend"] == "cpu" and summary["pixels"] == 64 * 36
    assert 0 < summary["valid"] < summary["pixels"]
    out = tmp_path / "cli.exr"
    rc, _, err = cli("lut", SMALL, "-o", out, "--backend", "cpu")
    assert rc == 0, err
    # The header's attributes come in no fixed order (exr keeps them in a
    # hash map), so the maps are compared as read: every sample the same.
    assert out.stat().st_size == path.stat().st_size
    a, b = shorefix.Lut.open(out), shorefix.Lut.open(path)
    assert a.levels == b.levels
    u, v = np.meshgrid(np.arange(-0.5, 63.6, 0.25), np.arange(-0.5, 35.6, 0.25))
    sa, sb = a.sample(u, v), b.sample(u, v)
    assert (sa.status == 0).sum() > 1000
    for k in sa.keys():
        np.testing.assert_array_equal(sa[k], sb[k])


def test_auto_backend_writes_a_map(tmp_path):
    cam = shorefix.Camera.from_file(SMALL)
    s = shorefix.write_lut(cam, tmp_path / "auto.exr", compression="none")
    assert s["backend"] == "cpu" or s["backend"].startswith("gpu")
    lut = shorefix.Lut.open(tmp_path / "auto.exr")
    assert (lut.width, lut.height, lut.levels) == (64, 36, [(31.4, 31.4)])


def test_sample_at_pixel_centres_agrees_with_locate(small_map):
    cam, path, _ = small_map
    lut = shorefix.Lut.open(path)
    u, v = np.meshgrid(np.arange(64.0), np.arange(36.0))
    s = lut.sample(u, v)
    f = cam.locate(u, v)
    both = (s.status == shorefix.STATUS_OK) & (f.status == shorefix.STATUS_OK)
    assert both.sum() > 500
    # docs/map.md: at a pixel centre, the position is within 1 mm of locate
    # (ranges here are below 16 km), the other channels are f32 roundings.
    d = np.hypot(s.east - f.east, s.north - f.north)[both]
    assert d.max() < 1e-3, d.max()
    rel = np.abs(s.range - f.range)[both] / f.range[both]
    assert rel.max() < 1e-6
    assert np.abs(s.lat - f.lat)[both].max() < 1e-3 / 111e3
    # Sky pixels: no intersection.
    sky = f.status == shorefix.STATUS_ABOVE_HORIZON
    assert (s.status[sky] == shorefix.STATUS_NO_INTERSECTION).all()


def test_sample_between_centres_and_outside(small_map):
    cam, path, _ = small_map
    lut = shorefix.Lut.open(path)
    u = np.array([31.25, 40.5, 70.0, math.nan])
    v = np.array([30.75, 33.5, 30.0, 30.0])
    s = lut.sample(u, v)
    assert s.status.tolist()[2:] == [shorefix.STATUS_OUTSIDE_IMAGE, shorefix.STATUS_INVALID_INPUT]
    f = cam.locate(u[:2], v[:2])
    assert (s.status[:2] == 0).all()
    err = np.hypot(s.east[:2] - f.east, s.north[:2] - f.north)
    # Bilinear between centres: a small fraction of the pixel's footprint.
    assert (err < 0.05 * f.footprint_along).all(), err


def test_sample_at_level(cli, tmp_path):
    out = tmp_path / "levels.exr"
    rc, _, err = cli("lut", SMALL, "-o", out, "--backend", "cpu", "--water-levels", "31.0,32.0")
    assert rc == 0, err
    lut = shorefix.Lut.open(out)
    assert [l for l, _ in lut.levels] == [31.0, 32.0]
    s = lut.sample_at_level([31.0, 31.0, 31.0], [30.0, 30.0, 30.0], [31.5, 33.0, math.nan])
    assert s.status.tolist() == [
        shorefix.STATUS_OK,
        shorefix.STATUS_LEVEL_OUT_OF_RANGE,
        shorefix.STATUS_INVALID_INPUT,
    ]
    # Against locate with the water at 31.5 m, within the tide sampling's
    # bound (docs: a few mm on the full-size camera; a small fraction of
    # the footprint here).
    text = SMALL.read_text() + "\n[surface]\nheight = 31.5\n"
    cam = shorefix.Camera.from_toml(text)
    f = cam.locate(31.0, 30.0)
    err = math.hypot(float(s.east[0] - f.east), float(s.north[0] - f.north))
    assert err < 0.01 * float(f.footprint_along), err


def test_gpu_backend(tmp_path):
    """backend="gpu" (Mesa's lavapipe where there is no hardware GPU):
    within docs/accuracy.md's GPU bound of locate, max(1 cm, 1 % of the
    footprint), away from the horizon."""
    import os

    cam = shorefix.Camera.from_file(SMALL)
    path = tmp_path / "gpu.exr"
    try:
        s = shorefix.write_lut(cam, path, backend="gpu")
    except RuntimeError as e:
        if os.environ.get("CI") == "true":
            raise
        pytest.skip(f"skipped: no GPU adapter ({e})")
    assert s["backend"].startswith("gpu (")
    lut = shorefix.Lut.open(path)
    u, v = np.meshgrid(np.arange(64.0), np.arange(36.0))
    got, f = lut.sample(u, v), cam.locate(u, v)
    # Two rows clear of the horizon on the water side.
    water = f.status == shorefix.STATUS_OK
    clear = water & np.roll(water, 2, axis=0) & np.roll(water, 1, axis=0)
    clear[:2] = False
    assert clear.sum() > 500 and (got.status[clear] == 0).all()
    err = np.hypot(got.east - f.east, got.north - f.north)[clear]
    assert (err <= np.maximum(0.01, 0.01 * f.footprint_along[clear])).all(), err.max()
