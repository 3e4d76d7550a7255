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
    # The Poincaré map, the 2×2 panel, the bifurcation diagram, the oscillator's figure, the
    # multipliers, the branch panels and the branch over the sweep.
    assert len(images) == 7
    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert errors == []
    text = "".join(
        "".join(o.get("text", "")) + "".join(o.get("data", {}).get("text/plain", ""))
        for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))
    # The two Neimark-Sacker points of the 1/1 branch (wheel_rail_bifurcations.rs).
    assert "neimark-sacker at 1.12233, neimark-sacker at 1.08917" in text
    assert "q = 1/1 at ω = 1.15, stable" in text
    nbformat.write(nb, tmp_path / "executed.ipynb")
