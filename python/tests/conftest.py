"""What the tests of the Python module share: the program they compare it with, and the cases.

ctest (python/CMakeLists.txt) sets PYTHONPATH to the built module, HYMESH_BINARY to the program
and HYMESH_SOURCE_DIR to the project; run by hand, the defaults are the project's build/.
"""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("HYMESH_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("HYMESH_BINARY", SOURCE / "build" / "app" / "hymesh"))


@pytest.fixture(scope="session")
def source():
    return SOURCE


def run_program(*args, ok=(0,)):
    """Runs the hymesh program; its exit status must be one of `ok`."""
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    p = subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True, env=env)
    assert p.returncode in ok, f"hymesh {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
    return p


def read_json(path):
    with open(path) as f:
        return json.load(f)
