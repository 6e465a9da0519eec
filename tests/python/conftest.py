# Shared fixtures of the Python module's tests: the module (PYTHONPATH from CTest), the data/
# folder, and the built `imgtool` executable the agreement tests compare against.
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import imgtool

SOURCE_DIR = Path(os.environ.get("IMGTOOL_SOURCE_DIR", Path(__file__).resolve().parents[2]))
DATA = SOURCE_DIR / "data"


@pytest.fixture(scope="session")
def data():
    return DATA


@pytest.fixture(scope="session")
def exe():
    path = os.environ.get("IMGTOOL_EXE")
    if not path or not Path(path).exists():
        pytest.skip("IMGTOOL_EXE (the built imgtool executable) is not set")
    return path


@pytest.fixture(scope="session")
def photo():
    """kodim01 (768×512 RGB uint8), read once."""
    return imgtool.read(str(DATA / "images" / "kodim01.png"))


@pytest.fixture(scope="session")
def small(photo):
    """A 96×128 crop of the photo, C-contiguous, for tests that loop."""
    return np.ascontiguousarray(photo[100:196, 200:328])


def run_cli(exe, *args, json_out=False):
    """Runs `imgtool ARGS`; returns its parsed JSON (json_out) or stdout; fails on exit != 0."""
    r = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, f"imgtool {' '.join(map(str, args))} failed:\n{r.stderr}"
    return json.loads(r.stdout) if json_out else r.stdout
