"""Fixtures of the Python suite: the bundled grid training set, small tables, the built CLI.

Run by CTest (test `python`) with PYTHONPATH at the build tree's package, IRD_CLI at the
built `ird` and IRD_SOURCE_DIR at the source tree.
"""
import json
import os
import subprocess
import warnings

import numpy as np
import pytest

import ird

SOURCE = os.environ.get("IRD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("IRD_CLI", "")
TRUTH = {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95}
# Small sampler settings: these tests compare, they do not need a converged posterior.
SMALL = dict(chains=2, warmup=200, samples=300, thin=1)


@pytest.fixture(autouse=True)
def no_warnings():
    """A test fails on any warning (STYLE.md: a fixture that fails on any warning)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


@pytest.fixture(scope="session")
def train_path():
    return os.path.join(SOURCE, "examples", "grid", "train5.json")


@pytest.fixture(scope="session")
def world(train_path):
    return ird.load_world(train_path)


@pytest.fixture(scope="session")
def truth(world):
    return np.array([TRUTH[n] for n in world.domain.feature_names])


@pytest.fixture(scope="session")
def tables(world):
    return ird.build_tables(world, proxies=300, seed=3, threads=2)


def run_cli(*args, cwd=None):
    """Runs the built `ird` and returns its stdout; fails the test with its stderr otherwise."""
    if not CLI:
        pytest.fail("IRD_CLI is not set (run the suite through CTest)")
    r = subprocess.run([CLI, *args], capture_output=True, text=True, cwd=cwd)
    if r.returncode != 0:
        pytest.fail(f"ird {' '.join(args)}: exit {r.returncode}: {r.stderr}")
    return r.stdout


def read_json(path):
    with open(path) as f:
        return json.load(f)


def write_json(path, doc):
    with open(path, "w") as f:
        json.dump(doc, f)
    return str(path)
