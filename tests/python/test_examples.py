"""The notebook-style example runs from start to end (its own asserts included)."""
import os
import runpy

from conftest import SOURCE_DIR


def test_notebook_example_runs(capsys):
    runpy.run_path(os.path.join(SOURCE_DIR, "python", "examples", "notebook.py"),
                   run_name="__main__")
    out = capsys.readouterr().out
    assert "oracle episode" in out and "RI 0.00 %" in out
