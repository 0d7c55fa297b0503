"""The notebooks of examples/notebooks run top to bottom (nbclient, this interpreter's kernel)
and are committed without outputs. Their own asserts check results against the book."""
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "examples" / "notebooks").glob("*.ipynb"))


def test_the_notebooks_are_there_and_committed_without_outputs():
    import nbformat
    names = {p.stem for p in NOTEBOOKS}
    assert {"example_1_5_1_rr_planar", "example_1_5_2_rpp_cylindrical", "rrp_scara",
            "puma560"} <= names
    for path in NOTEBOOKS:
        book = nbformat.read(path, as_version=4)
        for cell in book.cells:
            if cell.cell_type == "code":
                assert cell.outputs == [] and cell.execution_count is None, path.name


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_runs(path, tmp_path, monkeypatch):
    import json
    import sys
    import nbformat
    from nbclient import NotebookClient
    # a kernel spec of exactly this interpreter (a python3 spec installed elsewhere would win
    # over ipykernel's native one), with this worktree's robodyn first on the path
    spec = tmp_path / "jupyter" / "kernels" / "robodyn-test"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "robodyn test", "language": "python"}))
    monkeypatch.setenv("JUPYTER_PATH", str(tmp_path / "jupyter"))
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env["MPLBACKEND"] = "agg"
    book = nbformat.read(path, as_version=4)
    book.cells.insert(0, nbformat.v4.new_code_cell(
        "import robodyn\n"
        f"assert robodyn.__file__.startswith({str(ROOT / 'src')!r}), robodyn.__file__"))
    client = NotebookClient(book, timeout=600, kernel_name="robodyn-test",
                            resources={"metadata": {"path": str(tmp_path)}})
    client.execute(env=env)        # a failing cell (the notebooks assert their results) fails here
    shown = set()
    for cell in book.cells:
        for out in cell.get("outputs", []):
            shown |= set(out.get("data", {}))
    # derivation steps rendered: HTML (the report, the DH table) and, for the book's
    # arms, LaTeX (each step as Math, the model)
    assert "text/html" in shown and "image/png" in shown, shown
    if path.stem != "puma560":
        assert "text/latex" in shown, shown
