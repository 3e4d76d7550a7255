"""The example notebook runs from top to bottom (so it cannot rot)."""

import pathlib

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOK = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python_quickstart.ipynb"


def test_example_notebook_executes(tmp_path, monkeypatch):
    # The kernel must use its inline backend, not the Agg backend the other tests set.
    monkeypatch.delenv("MPLBACKEND", raising=False)
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}}).execute()
    images = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if "image/png" in o.get("data", {})]
    # The Poincaré map, the 2×2 panel, the bifurcation diagram and the oscillator's figure.
    assert len(images) == 4
    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert errors == []
    nbformat.write(nb, tmp_path / "executed.ipynb")
