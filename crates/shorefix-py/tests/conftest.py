"""Shared fixtures: the repository's paths and the `shorefix` command line
(SHOREFIX_BIN, set by scripts/test-python.sh) that the package is checked
against."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
GDYNIA = ROOT / "examples" / "cameras" / "gdynia.toml"
SMALL = ROOT / "tests" / "data" / "cameras" / "gdynia-64x36.toml"
POINTS = ROOT / "examples" / "points" / "gdynia.csv"

# An [uncertainty] table appended to a camera file, for the sigma columns.
SIGMA_TABLE = """
[uncertainty]
sigma_px = 0.5
sigma_yaw = 0.02
sigma_pitch = 0.013
sigma_roll = 0.021
sigma_camera_h = 0.3
sigma_water = 0.1
"""


def _cli_path():
    path = os.environ.get("SHOREFIX_BIN")
    if path and Path(path).is_file():
        return path
    why = "SHOREFIX_BIN does not name the shorefix binary (scripts/test-python.sh sets it)"
    if os.environ.get("CI") == "true":
        pytest.fail(why)
    pytest.skip("skipped: " + why)


@pytest.fixture(scope="session")
def cli():
    """Runs `shorefix ARGS…`; returns (exit status, stdout, stderr)."""
    path = _cli_path()

    def run(*args):
        p = subprocess.run(
            [path, *map(str, args)], capture_output=True, text=True, cwd=ROOT
        )
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """`shorefix ARGS… --json`, each output line parsed."""

    def run(*args):
        rc, out, err = cli(*args, "--json")
        assert rc == 0, err
        return [json.loads(line) for line in out.splitlines()]

    return run


@pytest.fixture()
def sigma_camera_file(tmp_path):
    """gdynia.toml with an [uncertainty] table, as a file."""
    path = tmp_path / "gdynia-sigma.toml"
    path.write_text(GDYNIA.read_text() + SIGMA_TABLE)
    return path
