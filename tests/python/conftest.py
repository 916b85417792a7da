# Shared by the Python tests: the `remora` executable under test (REMORA_EXE, set by ctest; else
# the build tree's) and a helper to run it. The module itself is found through PYTHONPATH.
import os
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))


@pytest.fixture(scope="session")
def remora_exe():
    exe = os.environ.get("REMORA_EXE", os.path.join(SOURCE, "build", "runtime", "remora"))
    assert os.access(exe, os.X_OK), f"no remora executable at {exe} (set REMORA_EXE)"
    return exe


@pytest.fixture(scope="session")
def scenarios_dir():
    return os.path.join(SOURCE, "runtime", "app", "scenarios")


def run_cli(exe, *args, stdin=None, timeout=300):
    """Runs `remora ARGS...` and returns the completed process (text, captured)."""
    return subprocess.run([exe, *args], input=stdin, capture_output=True, text=True,
                          timeout=timeout, check=False)
