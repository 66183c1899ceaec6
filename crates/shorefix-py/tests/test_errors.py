"""Errors are Python exceptions with the command line's one-line messages:
ValueError for bad values (naming the key or argument), OSError for files."""

import pytest

import shorefix
from conftest import GDYNIA


def cli_error(cli, *args):
    rc, out, err = cli(*args)
    assert rc == 1 and out == ""
    (line,) = err.splitlines()
    assert line.startswith("shorefix: ")
    return line[len("shorefix: "):]


def test_bad_key_is_a_value_error_naming_it(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(GDYNIA.read_text().replace("fx = 2200.0", "fx = -5.0"))
    with pytest.raises(ValueError) as e:
        shorefix.Camera.from_file(bad)
    msg = str(e.value)
    assert "camera.fx: must be greater than 0" in msg
    assert msg == cli_error(cli, "locate", bad, "1", "2")
    with pytest.raises(ValueError, match=r"^camera.fx: must be greater than 0$"):
        shorefix.Camera.from_toml(bad.read_text())


def test_unknown_key_is_a_value_error_naming_it(cli, tmp_path):
    bad = tmp_path / "unknown.toml"
    bad.write_text(GDYNIA.read_text().replace("roll = 0.0", "rol = 0.0"))
    with pytest.raises(ValueError) as e:
        shorefix.Camera.from_file(bad)
    assert "rol" in str(e.value) and str(e.value).startswith(str(bad))
    assert str(e.value) == cli_error(cli, "locate", bad, "1", "2")


def test_bad_uncertainty_key(cli, tmp_path):
    bad = tmp_path / "sigma.toml"
    bad.write_text(GDYNIA.read_text() + "\n[uncertainty]\nsigma_px = -1.0\n")
    with pytest.raises(ValueError, match="uncertainty.sigma_px") as e:
        shorefix.Camera.from_file(bad)
    assert str(e.value) == cli_error(cli, "locate", bad, "1", "2")


def test_missing_file_is_an_os_error(cli, tmp_path):
    missing = tmp_path / "nope.toml"
    with pytest.raises(OSError) as e:
        shorefix.Camera.from_file(missing)
    assert str(missing) in str(e.value)
    assert str(e.value) == cli_error(cli, "locate", missing, "1", "2")
    with pytest.raises(OSError):
        shorefix.Camera.from_file(tmp_path)  # a folder
    with pytest.raises(OSError):
        shorefix.Lut.open(missing)


def test_not_a_map_is_a_value_error():
    with pytest.raises(ValueError):
        shorefix.Lut.open(GDYNIA)


def test_bad_arguments(tmp_path):
    cam = shorefix.Camera.from_file(GDYNIA)
    with pytest.raises(ValueError, match='^free: unknown parameter "yaw"'):
        cam.calibrate({"u": [1.0], "v": [1.0], "lat": [54.5], "lon": [18.5], "h": [31.4]}, free=["yaw"])
    with pytest.raises(ValueError, match='^points: no field "lat"'):
        cam.calibrate({"u": [1.0], "v": [1.0]})
    with pytest.raises(ValueError, match="^backend:"):
        shorefix.write_lut(cam, tmp_path / "m.exr", backend="fpga")
    with pytest.raises(ValueError, match="^compression: unknown compression"):
        shorefix.write_lut(cam, tmp_path / "m.exr", compression="lzma")
    with pytest.raises(ValueError, match="compression: .*(lossy|lossless|PXR24|pxr24)"):
        shorefix.write_lut(cam, tmp_path / "m.exr", compression="pxr24")
    with pytest.raises(ValueError, match="could not convert"):
        cam.locate("a", "b")


def test_unwritable_map_is_an_os_error(tmp_path):
    cam = shorefix.Camera.from_file(
        GDYNIA.parent.parent.parent / "tests" / "data" / "cameras" / "gdynia-64x36.toml"
    )
    with pytest.raises(OSError):
        shorefix.write_lut(cam, tmp_path / "no-such-folder" / "m.exr", backend="cpu")
    assert not (tmp_path / "no-such-folder").exists()
