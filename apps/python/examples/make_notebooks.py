#!/usr/bin/env python3
"""Writes each chapter script ch*.py of this folder as a Jupyter notebook ch*.ipynb.

The scripts are the source: cells are separated by '# %%' lines ('# %% [markdown]' cells are
comment lines whose '# ' is dropped), the "percent" format that editors and jupytext read. The
notebooks are stored without outputs; tests/python/test_examples.py checks they are up to date
and executes them.

    /usr/bin/python3 apps/python/examples/make_notebooks.py
"""
import sys
from pathlib import Path

import nbformat

HERE = Path(__file__).resolve().parent


def notebook(script: Path) -> nbformat.NotebookNode:
    cells, kind, lines = [], None, []

    def flush():
        text = "\n".join(lines).strip("\n")
        if kind == "markdown":
            text = "\n".join(l[2:] if l.startswith("# ") else l.lstrip("#") for l in text.splitlines())
            cells.append(nbformat.v4.new_markdown_cell(text))
        elif kind == "code" and text:
            cells.append(nbformat.v4.new_code_cell(text))

    for line in script.read_text().splitlines():
        if line.startswith("# %%"):
            flush()
            kind, lines = ("markdown" if "[markdown]" in line else "code"), []
        else:
            lines.append(line)
    flush()
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.metadata["language_info"] = {"name": "python"}
    for i, cell in enumerate(nb.cells):  # stable ids, so regenerating changes nothing
        cell["id"] = f"{script.stem}-{i}"
    return nb


def main():
    for script in sorted(HERE.glob("ch*.py")):
        out = script.with_suffix(".ipynb")
        nbformat.write(notebook(script), str(out))
        print("wrote", out.relative_to(Path.cwd()) if out.is_relative_to(Path.cwd()) else out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
