# glint.InputError: the CLI's one-line messages, with their parts; Ctrl-C.
import json
import os
import signal
import subprocess
import sys
import textwrap

import pytest

import glint
from conftest import ROOT, run_cli


def cli_error(*args):
    out = run_cli(*args)
    assert out.returncode == 2
    line = out.stderr.strip().splitlines()[-1]
    assert line.startswith("glint: error: ")
    return line[len("glint: error: "):]


def test_input_error_is_a_value_error():
    assert issubclass(glint.InputError, ValueError)


def test_scene_file_error_matches_the_cli(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"objects": [{"cube": {}}],\n "lights": [{"spotCutoff": 100}]}\n')
    expected = cli_error("render", bad, "-o", tmp_path / "x.png")
    with pytest.raises(glint.InputError) as e:
        glint.render(bad)
    assert str(e.value) == expected and e.value.message == expected
    assert e.value.file == str(bad) and e.value.path == "lights[0].spotCutoff"
    assert "[0, 90]" in e.value.reason


def test_syntax_error_has_line_and_column(tmp_path):
    bad = tmp_path / "syntax.json"
    bad.write_text('{\n  "objects": [\n    {"cube": {}},,\n  ]\n}\n')
    expected = cli_error("render", bad, "-o", tmp_path / "x.png")
    with pytest.raises(glint.InputError) as e:
        glint.render(bad)
    assert str(e.value) == expected
    assert e.value.line == 3 and e.value.column > 0


def test_model_error_matches_the_cli(tmp_path):
    bad = tmp_path / "broken.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 x\n")
    expected = cli_error("render", bad, "-o", tmp_path / "x.png")
    with pytest.raises(glint.InputError) as e:
        glint.render(bad)
    assert str(e.value) == expected and e.value.line == 3


def test_missing_file():
    with pytest.raises(glint.InputError) as e:
        glint.render("/nonexistent/scene.json")
    assert "/nonexistent/scene.json" in str(e.value)


def test_dict_errors_name_the_path():
    with pytest.raises(glint.InputError) as e:
        glint.render({"objects": [{"sphere": {"radius": -1}}]})
    assert e.value.path.startswith("objects[0].sphere") and e.value.file == "<dict>"


def test_bad_arguments():
    scene = ROOT / "examples" / "teapot.json"
    for kwargs, words in [({"width": 0}, "width"), ({"model": "toon"}, "unknown model"),
                          ({"shading": "smooth"}, "unknown shading"), ({"samples": 3}, "samples: 3 is not 1 or 4"),
                          ({"overrides": {"lights[9].diffuse": 1}}, "lights[9]")]:
        with pytest.raises(glint.InputError) as e:
            glint.render(scene, **kwargs)
        assert words in str(e.value), (kwargs, str(e.value))
    with pytest.raises(glint.InputError):
        glint.render(42)
    with pytest.raises(glint.InputError):
        glint.render(ROOT / "tests" / "conformance" / "meshes" / "materials.obj", overrides={"width": 10})


def test_unwritable_save(tmp_path):
    img = glint.render(ROOT / "examples" / "teapot.json", width=16, height=12)
    with pytest.raises(glint.InputError):
        img.save(tmp_path / "no" / "such" / "folder.png")
    with pytest.raises(glint.InputError):
        img.save(tmp_path / "x.gif")
    assert list(tmp_path.iterdir()) == []


def test_ctrl_c_cancels_a_render_promptly():
    # A render of many seconds, interrupted after half a second: the
    # KeyboardInterrupt comes within a fraction of a second of the signal.
    code = textwrap.dedent("""
        import os, signal, sys, threading, time
        import glint
        scene = glint.load({"width": 4096, "height": 4096, "lights": [{}],
                            "objects": [{"torus": {"slices": 1500, "rings": 700}}]})
        threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        start = time.monotonic()
        try:
            for _ in range(200):
                glint.render(scene, threads=1)
        except KeyboardInterrupt:
            print("interrupted after", time.monotonic() - start)
            sys.exit(0)
        print("not interrupted")
        sys.exit(1)
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                         env=dict(os.environ))
    assert out.returncode == 0, out.stdout + out.stderr
    seconds = float(out.stdout.split()[-1])
    assert seconds < 5, f"took {seconds} s to stop"
