"""The experimentalist's notebook runs from top to bottom in a real kernel."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")

NOTEBOOK = Path(__file__).resolve().parents[1] / "examples" / "experimentalist_path.ipynb"


def _text(outputs) -> str:
    parts = []
    for out in outputs:
        if out.get("output_type") == "stream":
            parts.append(out["text"])
        elif "data" in out and "text/plain" in out["data"]:
            parts.append(out["data"]["text/plain"])
    return "\n".join(parts)


def test_notebook_executes_and_writes_the_report(tmp_path):
    work = tmp_path / "nb.ipynb"
    shutil.copy(NOTEBOOK, work)
    nb = nbformat.read(work, as_version=4)
    assert not any(c.get("outputs") for c in nb.cells if c.cell_type == "code"), (
        "commit the notebook without outputs"
    )
    client = nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()  # raises CellExecutionError on any failing cell
    text = "\n".join(_text(c.outputs) for c in nb.cells if c.cell_type == "code")
    assert "statuses: {'ok': 35, 'invalid_input': 1}" in text
    assert "blebbistatin / control: ratio" in text and "mixed model over dish" in text
    assert "touching" in text and "border" in text  # the micrograph section's flags
    assert "5 rows: 1 invalid_input, 4 ok" in text
    out = tmp_path / "notebook_out"
    for name in (
        "results.csv",
        "results.csv.provenance.json",
        "abacus.png",
        "report.html",
        "before.tif",
        "cells.csv",
        "cells_results.csv",
        "cells_report.html",
    ):
        assert (out / name).stat().st_size > 0
    images = [
        o
        for c in nb.cells
        if c.cell_type == "code"
        for o in c.outputs
        if "image/png" in o.get("data", {})
    ]
    assert len(images) == 2
