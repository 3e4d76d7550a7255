"""Shared fixtures: the `wheelrail` CLI binary (built once with cargo) and a matplotlib
backend that needs no display."""

from __future__ import annotations

import os
import pathlib
import subprocess

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def close_figures():
    """Closes the figures a test drew (pyplot keeps them open otherwise)."""
    yield
    import sys

    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The release `wheelrail` binary of this checkout (``$WHEELRAIL_CLI`` overrides it)."""
    given = os.environ.get("WHEELRAIL_CLI")
    if given:
        return pathlib.Path(given)
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "wheelrail-cli"], cwd=REPO, check=True
    )
    return REPO / "target" / "release" / "wheelrail"


def read_csv(path: pathlib.Path) -> tuple:
    """A CSV file of the CLI as (header, float64 array). The CLI writes the shortest form
    that reads back to the same f64, so the values are exact."""
    lines = path.read_text().splitlines()
    header = tuple(lines[0].split(","))
    rows = [[float(v) if v != "" else np.nan for v in line.split(",")] for line in lines[1:]]
    arr = np.array(rows, dtype=np.float64).reshape(len(rows), len(header))
    return header, arr


def read_text_csv(path: pathlib.Path) -> list:
    """A CSV file with text columns, as a list of dicts."""
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    return [dict(zip(header, line.split(","))) for line in lines[1:]]
