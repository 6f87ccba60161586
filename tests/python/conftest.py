"""Fixtures of the Python module's tests: the patchseg command line (to
compare with, and to make a preprocess cache), a generated mannequin and one
Segmenter on the bundled model shared by every test."""

import os
import subprocess
from pathlib import Path

import pytest

import patchseg

ROOT = Path(__file__).resolve().parents[2]
MESHES = ROOT / "tests" / "data" / "mesh"


@pytest.fixture(scope="session")
def cli() -> Path:
    """The patchseg executable: $PATCHSEG_EXECUTABLE, else build/tools/patchseg."""
    path = Path(os.environ.get("PATCHSEG_EXECUTABLE") or ROOT / "build" / "tools" / "patchseg")
    if not path.is_file():
        pytest.skip(f"no patchseg executable at {path} (scripts/build.sh builds it)")
    return path


def run_cli(cli: Path, *args) -> str:
    done = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, f"patchseg {' '.join(map(str, args))}: {done.stderr}"
    return done.stdout


@pytest.fixture(scope="session")
def mannequin(cli, tmp_path_factory) -> Path:
    """A coarse generated figure (836 vertices) with its labels beside it."""
    folder = tmp_path_factory.mktemp("mannequin")
    mesh = folder / "figure.obj"
    run_cli(cli, "mannequin", "-o", mesh, "--labels", folder / "figure.txt", "--cell-size", "0.1")
    return mesh


@pytest.fixture(scope="session")
def segmenter() -> patchseg.Segmenter:
    return patchseg.Segmenter()
