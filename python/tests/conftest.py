"""Shared fixtures: the checkout, the CLI built beside the module, small scenes."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import pathdeform as pd

SOURCE_DIR = pathlib.Path(
    os.environ.get("PATHDEFORM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
DATA_DIR = SOURCE_DIR / "tests" / "data"


@pytest.fixture(scope="session")
def cli():
    """Path of the `pathdeform` executable (ctest sets PATHDEFORM_CLI)."""
    path = os.environ.get("PATHDEFORM_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("PATHDEFORM_CLI is not set to the pathdeform executable")
    return path


def run_cli(cli_path, *args, timeout=300):
    """Runs the CLI; returns (exit code, stdout, stderr)."""
    done = subprocess.run([cli_path, *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)
    return done.returncode, done.stdout, done.stderr


def box_polygon(x0, y0, x1, y1):
    """A counter-clockwise axis-aligned rectangle as a (4, 2) array [m]."""
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


@pytest.fixture
def unicycle_scene():
    """A unicycle driving 6 m straight with a box on its way (the README's tutorial)."""
    model = pd.Unicycle()
    bodies = [pd.Body(0, box_polygon(-0.4, -0.3, 0.4, 0.3))]
    path = pd.integrateInputs(model, np.zeros(3), [([1.0, 0.0], 6.0)], 0.04)
    points = pd.sampleBoundary(box_polygon(2.8, -0.1, 3.2, 0.4), 0.05)
    return model, bodies, path, pd.ObstaclePoints(points)
