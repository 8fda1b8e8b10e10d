# The lecture's tools in Python: the gallery found from any working directory
# (in the source tree, or installed beside the package), the labelled BRDF
# plot as `glint brdf` draws it, and the notebook executed by plain
# nbconvert with no path to find its files from.
import base64
import json
import os
import re
import shutil
import struct
import subprocess
import sys

import numpy as np
import pytest

import glint
from conftest import ROOT, run_cli

NOTEBOOK = ROOT / "examples" / "notebooks" / "lecture.ipynb"


def test_gallery_from_another_working_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert glint.gallery() == (ROOT / "examples").resolve()
    scene = glint.gallery("iteration-4-lights")
    assert scene == (ROOT / "examples" / "iteration-4-lights.json").resolve() and scene.is_file()
    assert glint.gallery("teapot.json") == glint.gallery("teapot")
    assert glint.render(glint.gallery("presets"), width=32, height=24).shape == (24, 32, 4)
    with pytest.raises(glint.InputError, match="no example 'nope'.*iteration-4-lights"):
        glint.gallery("nope")
    with pytest.raises(glint.InputError, match="is a path"):
        glint.gallery("../CMakeLists.txt")


def installed_copy(tmp_path, with_examples):
    """The package copied to where `cmake --install` puts it under a prefix in tmp_path; the prefix's
    examples folder (DATADIR/glint/examples), made when `with_examples`."""
    relative = glint._glint._examples_from_package
    depth = relative.split("/").count("..")
    package = tmp_path.joinpath("prefix", *["lib"] * (depth - 1), "glint")
    shutil.copytree(os.path.dirname(glint.__file__), package, ignore=shutil.ignore_patterns("__pycache__"))
    examples = (package / relative).resolve()
    assert tmp_path in examples.parents
    if with_examples:
        examples.mkdir(parents=True)
        (examples / "only.json").write_text('{"objects": [{"cube": {}}]}')
    return package, examples


@pytest.mark.parametrize("with_examples", [True, False], ids=["installed", "source-tree"])
def test_gallery_of_an_installed_package(tmp_path, with_examples):
    package, examples = installed_copy(tmp_path, with_examples)
    code = "import glint; print(glint.gallery()); print(glint.__file__)"
    env = dict(os.environ, PYTHONPATH=str(package.parent))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, env=env)
    assert out.returncode == 0, out.stderr
    found, module = out.stdout.split("\n")[:2]
    assert module == str(package / "__init__.py")
    want = examples if with_examples else (ROOT / "examples").resolve()
    assert found == str(want), "installed: the prefix's examples; where there are none, the source tree's"


def png_size(data):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def test_brdf_plot_is_the_clis(tmp_path):
    flags = ["--kd", "0.3", "--ks", "0.5,1", "--ns", "10", "--theta-in", "0,60"]
    for ext in ("png", "svg"):
        out = run_cli("brdf", *flags, "-o", tmp_path / f"cli.{ext}")
        assert out.returncode == 0, out.stderr
    img = glint.brdf_plot(kd=0.3, ks=[0.5, 1], ns=10, theta_in=[0, 60], path=tmp_path / "py.png")
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    assert img.shape == (460, 900, 4) and png_size(img.to_png()) == (900, 460)
    img.save(tmp_path / "again.png")
    assert (tmp_path / "again.png").read_bytes() == (tmp_path / "cli.png").read_bytes(), "the image is the plot"
    glint.brdf_plot(kd=0.3, ks=[0.5, 1], ns=10, theta_in=[0, 60], path=tmp_path / "py.svg")
    # The same SVG, but for cairo's count of the surfaces drawn in this process.
    svg = [re.sub(r"surface\d+", "surface", (tmp_path / f"{who}.svg").read_text()) for who in ("py", "cli")]
    assert svg[0].startswith("<?xml") and svg[0] == svg[1]


def test_brdf_plot_options():
    small = glint.brdf_plot(model=["blinn-phong", "phong", "lambert"], ns=np.array([5.0, 50.0]), width=400,
                            height=240)
    assert small.shape == (240, 400, 4)
    a = np.asarray(small)[..., :3]
    assert (a == 255).all(-1).mean() > 0.5 and (a != 255).any(), "ink on white"
    assert not (np.asarray(glint.brdf_plot(ns=1)) == np.asarray(glint.brdf_plot(ns=100))).all()


@pytest.mark.parametrize("kwargs, words", [
    ({"ns": list(range(17))}, "17 lobes; at most 16"),
    ({"theta_in": 90}, "theta_in: 90 is out of range [0, 90)"),
    ({"kd": -1}, "kd: -1 is out of range [0, 1e6)"),
    ({"ns": float("nan")}, "ns: nan is out of range"),
    ({"model": "ambient"}, "'ambient' has no lobe to plot"),
    ({"model": 3}, "model: expected names"),
    ({"ks": "a"}, "ks: expected numbers"),
    ({"ns": []}, "ns: expected one or more numbers"),
    ({"width": 0}, "width must be in [1, 16384]"),
    ({"path": "plot.jpg"}, "unknown plot format (use .svg or .png)"),
])
def test_brdf_plot_errors(kwargs, words, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(glint.InputError) as e:
        glint.brdf_plot(**kwargs)
    assert words in str(e.value)
    assert not list(tmp_path.iterdir()), "a refused plot writes nothing"


def test_notebook_runs_with_plain_nbconvert_from_anywhere(tmp_path):
    pytest.importorskip("nbconvert")
    pytest.importorskip("ipykernel")
    # From stdin: the kernel starts in tmp_path and knows no notebook's path.
    env = dict(os.environ, PYDEVD_DISABLE_FILE_VALIDATION="1")
    out = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute", "--stdin", "--stdout",
                          "--ExecutePreprocessor.timeout=300"], input=NOTEBOOK.read_text(), capture_output=True,
                         text=True, cwd=tmp_path, env=env, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    cells = [c for c in json.loads(out.stdout)["cells"] if c["cell_type"] == "code"]
    for cell in cells:
        source = "".join(cell["source"])
        skipped = "skip-execution" in cell["metadata"].get("tags", [])
        # Debian 12's ipywidgets 6 opens comms its nbclient cannot read: no widget outside those cells.
        assert skipped == ("widgets." in source), f"widgets only in the skip-execution cells: {source[:80]}"
        assert skipped == (cell["execution_count"] is None)
        assert not any(o["output_type"] == "error" for o in cell["outputs"])
    (plot,) = [c for c in cells if "glint.brdf_plot(kd" in "".join(c["source"])]
    (result,) = [o for o in plot["outputs"] if o["output_type"] == "execute_result"]
    assert png_size(base64.b64decode(result["data"]["image/png"])) == (900, 460), "the labelled lobe plot"
