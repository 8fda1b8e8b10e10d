# Shared by the Python tests: where the repository and the CLI are, and a
# helper that runs the CLI.
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
GLINT = os.environ.get("GLINT_BINARY", str(ROOT / "build" / "glint"))


@pytest.fixture
def root():
    return ROOT


def run_cli(*args, **kwargs):
    return subprocess.run([GLINT, *map(str, args)], capture_output=True, text=True, **kwargs)
