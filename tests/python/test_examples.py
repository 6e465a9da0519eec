# The course examples (apps/python/examples): every chapter script runs and writes its figure,
# the notebooks are the scripts (make_notebooks.py), and each notebook executes headless with
# nbclient when it is installed (Debian's python3-nbclient + python3-ipykernel; skipped else).
# IMGTOOL_EXAMPLES_QUICK=1 makes the examples use small crops and few samples.
import os
import subprocess
import sys
from pathlib import Path

import pytest

import imgtool
from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "apps" / "python" / "examples"
SCRIPTS = sorted(EXAMPLES.glob("ch*.py"))


def example_env(out):
    env = dict(os.environ, IMGTOOL_EXAMPLES_QUICK="1", IMGTOOL_EXAMPLES_OUT=str(out),
               IMGTOOL_DATA=str(SOURCE_DIR / "data"), MPLBACKEND="Agg")
    return env


def test_there_is_one_script_per_chapter():
    assert [s.stem.split("_")[0] for s in SCRIPTS] == [f"ch{i}" for i in range(1, 7)]


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.stem)
def test_script_writes_its_figure(script, tmp_path):
    r = subprocess.run([sys.executable, str(script)], env=example_env(tmp_path), cwd=tmp_path,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    figure = tmp_path / (script.stem + ".png")
    assert figure.exists()
    img = imgtool.read(str(figure))
    assert img.shape[0] > 200 and img.shape[1] > 400 and img.std() > 10  # not blank


def test_notebooks_are_the_scripts():
    nbformat = pytest.importorskip("nbformat", reason="python3-nbformat is not installed")
    sys.path.insert(0, str(EXAMPLES))
    try:
        import make_notebooks
    finally:
        sys.path.pop(0)
    for script in SCRIPTS:
        stored = nbformat.read(str(script.with_suffix(".ipynb")), as_version=4)
        made = make_notebooks.notebook(script)
        assert [c.source for c in stored.cells] == [c.source for c in made.cells], (
            f"{script.name} changed: run /usr/bin/python3 {EXAMPLES / 'make_notebooks.py'}")


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.stem)
def test_notebook_executes_headless(script, tmp_path, monkeypatch):
    try:
        import nbclient
        import nbformat
    except ImportError:
        pytest.skip("python3-nbclient is not installed: notebooks not executed")
    for k, v in example_env(tmp_path).items():
        monkeypatch.setenv(k, v)
    nb = nbformat.read(str(script.with_suffix(".ipynb")), as_version=4)
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    try:
        client.execute()
    except nbclient.exceptions.DeadKernelError as e:  # pragma: no cover
        pytest.fail(f"kernel died: {e}")
    assert (tmp_path / (script.stem + ".png")).exists()


def test_the_readme_lines_make_the_readme_figure(tmp_path, monkeypatch):
    # README.md, section "Python": the three lines under "The figure above is these three lines".
    text = (SOURCE_DIR / "README.md").read_text()
    start = text.index("The figure above is these three lines")
    code = text[text.index("```python\n", start) + 10: text.index("```", text.index("```python\n", start) + 10)]
    assert len(code.strip().splitlines()) == 3
    monkeypatch.chdir(tmp_path)
    (tmp_path / "data").symlink_to(SOURCE_DIR / "data")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    exec(code, {"imgtool": imgtool, "plt": plt})
    plt.close("all")
    assert imgtool.read(str(tmp_path / "rd.png")).shape[0] > 100
