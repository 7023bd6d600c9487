"""Shared fixtures of the Python module's tests: where the apps and the data are.

ctest sets SAGMILL_BIN_DIR (the apps of this build), SAGMILL_DATA_DIR (data/),
SAGMILL_SOURCE_DIR and PYTHONPATH (build/python); tests/python/CMakeLists.txt.
"""
import json
import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("SAGMILL_SOURCE_DIR", Path(__file__).resolve().parents[2]))
DATA_DIR = Path(os.environ.get("SAGMILL_DATA_DIR", SOURCE_DIR / "data"))
BIN_DIR = Path(os.environ["SAGMILL_BIN_DIR"]) if "SAGMILL_BIN_DIR" in os.environ else None


def app(name):
    if BIN_DIR is None:
        pytest.skip("SAGMILL_BIN_DIR is not set (run through ctest)")
    path = BIN_DIR / name
    if not path.exists():
        pytest.skip(f"{path} is not built")
    return str(path)


def run_app(name, *args, check=True):
    r = subprocess.run([app(name), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"{name} {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
    return r


def read_json(path):
    return json.loads(Path(path).read_text())


# The small drum of the C++ integration tests (tests/integration/test_sag_dem.cpp): 200 ore
# particles in a Φ1 m × 0.2 m drum; a run of ~1 s of rotation takes seconds.
SMALL_DRUM = """materials_file = "{materials}"
[drum]
diameter_m = 1.0
length_m = 0.2
shell_segments = 96
axial_segments = 2
[drum.lifters]
count = 12
height_m = 0.03
top_width_m = 0.03
[charge]
ore_count = 200
ore_size_mm = 40.0
seed = 3
[speed]
omega_rad_s = 3.0
[run]
max_time_s = 2.5
average_s = 1.0
[steady_state]
window_s = 0.4
windows = 3
relative_tolerance = 0.2
[output]
vtk = false
png = false
"""


@pytest.fixture(scope="session")
def small_drum(tmp_path_factory):
    """A small-drum config file (its materials file by absolute path)."""
    d = tmp_path_factory.mktemp("cfg")
    cfg = d / "small.toml"
    cfg.write_text(SMALL_DRUM.format(materials=DATA_DIR / "materials" / "paper-table1.toml"))
    return cfg
