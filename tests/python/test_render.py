# glint.render and friends: the CLI's pixels, numpy without copies, meshes of
# arrays, the terms adding up, the BRDF against its closed form, threads.
import json
import threading

import numpy as np
import pytest

import glint
from conftest import ROOT, run_cli

GALLERY = sorted((ROOT / "examples").glob("*.json"))


@pytest.mark.parametrize("scene", GALLERY, ids=lambda p: p.stem)
def test_gallery_pixels_equal_the_cli(scene, tmp_path):
    cli = tmp_path / "cli.png"
    out = run_cli("render", scene, "-o", cli, "--width", 160, "--height", 120)
    assert out.returncode == 0, out.stderr
    img = glint.render(scene, width=160, height=120)
    py = tmp_path / "py.png"
    img.save(py)
    assert py.read_bytes() == cli.read_bytes(), f"{scene.name}: the module's PNG differs from the CLI's"


def test_image_is_numpy_without_a_copy():
    img = glint.render(ROOT / "examples" / "teapot.json", width=64, height=48)
    a = np.asarray(img)
    assert a.shape == (48, 64, 4) and a.dtype == np.uint8
    assert img.shape == (48, 64, 4) and img.width == 64 and img.height == 48
    b = np.asarray(img)
    assert np.shares_memory(a, b), "two views of one image should share its memory"
    a[0, 0, 0] = 123
    assert np.asarray(img)[0, 0, 0] == 123
    assert (a[..., 3] == 255).all(), "an opaque background gives alpha 255"


def test_rows_are_top_down():
    # A small triangle above the view's centre shows in the image's top half.
    tri = {"positions": np.array([[-0.2, 0.5, 0], [0.2, 0.5, 0], [0, 0.9, 0]], np.float32),
           "indices": np.array([[0, 1, 2]], np.uint32)}
    scene = {"width": 40, "height": 40, "camera": {"eye": [0, 0, 3]}, "model": "emissive",
             "objects": [{"mesh": tri, "material": {"emission": [1, 1, 1]}}]}
    a = np.asarray(glint.render(scene))
    rows = np.nonzero(a[..., 0].any(axis=1))[0]
    assert len(rows) > 0 and rows.max() < 20


def test_png_repr_and_bytes():
    img = glint.render(ROOT / "examples" / "teapot.json", width=32, height=24)
    png = img._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and png == img.to_png()


def test_transparent_background_gives_alpha():
    img = glint.render(ROOT / "examples" / "teapot.json", width=64, height=48,
                       overrides={"background": [0, 0, 0, 0]})
    alpha = np.asarray(img)[..., 3]
    assert (alpha == 0).any() and (alpha == 255).any()


def test_dict_json_string_and_path_agree():
    path = ROOT / "examples" / "spotlights.json"
    doc = json.loads(path.read_text())
    by_path = np.asarray(glint.render(path, width=80, height=60))
    by_text = np.asarray(glint.render(json.dumps(doc), width=80, height=60))
    by_dict = np.asarray(glint.render(doc, width=80, height=60))
    assert (by_path == by_text).all() and (by_path == by_dict).all()


def test_overrides_as_the_cli_d(tmp_path):
    scene = ROOT / "examples" / "teapot.json"
    cli = tmp_path / "cli.png"
    out = run_cli("render", scene, "-o", cli, "--width", 96, "--height", 72, "-D", "lights[0].diffuse=[0,1,0]")
    assert out.returncode == 0, out.stderr
    img = glint.render(scene, width=96, height=72, overrides={"lights[0].diffuse": [0, 1, 0]})
    img.save(tmp_path / "py.png")
    assert (tmp_path / "py.png").read_bytes() == cli.read_bytes()


def test_mesh_of_arrays_equals_the_same_obj(tmp_path):
    # A grid of two triangles per cell, written as OBJ for the CLI's path.
    n = 12
    u, v = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n))
    z = 0.3 * np.sin(2 * u) * np.cos(2 * v)
    positions = np.stack([u, v, z], -1).reshape(-1, 3).astype(np.float32)
    quads = [(i * n + j, i * n + j + 1, (i + 1) * n + j + 1, (i + 1) * n + j) for i in range(n - 1) for j in range(n - 1)]
    indices = np.array([t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))], np.uint32)
    obj = tmp_path / "grid.obj"
    obj.write_text("".join(f"v {x!r} {y!r} {w!r}\n" for x, y, w in positions.tolist()) +
                   "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in indices.tolist()))
    base = {"width": 96, "height": 72, "camera": {"eye": [0.5, -2, 2.5]},
            "lights": [{"position": [1, 1, 2, 0]}], "objects": [{"material": "preset:gold"}]}
    from_file = json.loads(json.dumps(base))
    from_file["objects"][0]["mesh"] = str(obj)
    from_arrays = json.loads(json.dumps(base))
    from_arrays["objects"][0]["mesh"] = {"positions": positions, "indices": indices}
    a = np.asarray(glint.render(from_file))
    b = np.asarray(glint.render(from_arrays))
    assert (a[..., :3] > 0).sum() > 500
    assert (a == b).all(), "a mesh of arrays should render as the same OBJ does (smooth normals)"
    # Vertex colors, as the OBJ's `v x y z r g b`, standing for a material the object does not name.
    colors = (0.5 + 0.5 * np.stack([np.sin(3 * u), np.cos(2 * v), u * v], -1)).reshape(-1, 3).astype(np.float32)
    colored = tmp_path / "colored.obj"
    colored.write_text("".join(f"v {x!r} {y!r} {w!r} {r!r} {g!r} {bl!r}\n"
                               for (x, y, w), (r, g, bl) in zip(positions.tolist(), colors.tolist())) +
                       "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in indices.tolist()))
    for doc in (from_file, from_arrays):
        del doc["objects"][0]["material"]
    from_file["objects"][0]["mesh"] = str(colored)
    from_arrays["objects"][0]["mesh"]["colors"] = colors
    a = np.asarray(glint.render(from_file))
    assert (a == np.asarray(glint.render(from_arrays))).all()
    assert len(np.unique(a[..., 0])) > 50  # the colors do show
    from_arrays["objects"][0]["material"] = "preset:gold"
    assert (np.asarray(glint.render(from_arrays)) == b).all()  # a named material: the colors stand for nothing
    # Texture coordinates, as the OBJ's `vt`, with a material's texture (relative to the working directory).
    texcoords = np.stack([u, v], -1).reshape(-1, 2).astype(np.float32)
    textured = tmp_path / "textured.obj"
    textured.write_text("".join(f"v {x!r} {y!r} {w!r}\n" for x, y, w in positions.tolist()) +
                        "".join(f"vt {s!r} {t!r}\n" for s, t in texcoords.tolist()) +
                        "".join(f"f {a + 1}/{a + 1} {b + 1}/{b + 1} {c + 1}/{c + 1}\n" for a, b, c in indices.tolist()))
    checker = str(ROOT / "tests/conformance/textures/checker.png")
    material = {"diffuse": [1, 1, 1], "texture": checker}
    from_file["objects"][0].update(mesh=str(textured), material=material)
    from_arrays["objects"][0].update(mesh={"positions": positions, "indices": indices, "texcoords": texcoords},
                                     material=material)
    a = np.asarray(glint.render(from_file))
    assert (a == np.asarray(glint.render(from_arrays))).all()
    assert len(np.unique(a[..., 2])) > 20  # the checker does show


@pytest.mark.parametrize("mesh,path,words", [
    ({"positions": np.zeros((3, 2), np.float32), "indices": [[0, 1, 2]]}, "objects[0].mesh.positions", "shape (N, 3)"),
    ({"positions": np.zeros((3, 3), np.float32), "indices": [[0, 1, 3]]}, "objects[0].mesh.indices", "not a vertex"),
    ({"positions": np.zeros((3, 3), np.float32), "indices": [[0.5, 1, 2]]}, "objects[0].mesh.indices", "dtype"),
    ({"positions": np.full((3, 3), np.nan, np.float32), "indices": [[0, 1, 2]]}, "objects[0].mesh.positions",
     "not finite"),
    ({"positions": np.zeros((3, 3), np.float32), "indices": [[0, 1, 2]], "texcoords": np.zeros((3, 3))},
     "objects[0].mesh.texcoords", "shape (N, 2)"),
    ({"positions": np.zeros((3, 3), np.float32), "indices": [[0, 1, 2]], "texcoords": np.full((3, 2), np.inf)},
     "objects[0].mesh.texcoords", "not finite"),
    ({"positions": np.zeros((3, 3), np.float32), "indices": [[0, 1, 2]], "normals": np.zeros((2, 3))},
     "objects[0].mesh.normals", "one normal per position"),
    ({"positions": np.zeros((3, 3), np.float32), "indices": [[0, 1, 2]], "colors": np.zeros((3, 2))},
     "objects[0].mesh.colors", "shape (N, 3)"),
    ({"positions": np.zeros((3, 3), np.float32)}, "objects[0].mesh", "missing key 'indices'"),
    ({"positions": np.zeros((3, 3), np.float32), "indices": [[0, 1, 2]], "uv": 1}, "objects[0].mesh.uv",
     "unknown key"),
])
def test_bad_mesh_arrays(mesh, path, words):
    with pytest.raises(glint.InputError) as e:
        glint.render({"objects": [{"mesh": mesh}]})
    assert e.value.path == path and words in str(e.value), str(e.value)


def test_terms_add_up_with_a_background():
    scene = ROOT / "examples" / "teapot.json"  # a background that is not black
    terms = glint.render_terms(scene, width=96, height=72)
    unclamped = glint.render_unclamped(scene, width=96, height=72)
    assert np.abs(sum(terms.values()) - unclamped).max() < 1e-5
    background = np.array(json.loads(scene.read_text())["background"][:3], np.float32)
    empty = (unclamped == background).all(-1)
    assert empty.any() and (terms["emission"][empty] == background).all()
    assert all((terms[n][empty] == 0).all() for n in glint.TERMS[1:])


def test_terms_add_up_to_the_unclamped_render():
    scene = ROOT / "examples" / "iteration-4-lights.json"
    over = {"background": [0, 0, 0, 1]}
    terms = glint.render_terms(scene, width=96, height=72, overrides=over)
    assert tuple(terms) == glint.TERMS
    for t in terms.values():
        assert t.shape == (72, 96, 3) and t.dtype == np.float32
    total = sum(terms.values())
    unclamped = glint.render_unclamped(scene, width=96, height=72, overrides=over)
    assert np.abs(total - unclamped).max() < 1e-5
    assert terms["diffuse"].max() > 0.1 and terms["specular"].max() > 0.1
    # Where nothing clamps, the unclamped render rounds to the ordinary one.
    img = np.asarray(glint.render(scene, width=96, height=72, overrides=over))[..., :3]
    fine = (unclamped >= 0).all(-1) & (unclamped <= 1).all(-1)
    rounded = np.floor(np.clip(unclamped, 0, 1) * 255 + 0.5).astype(np.uint8)
    assert (np.abs(rounded[fine].astype(int) - img[fine]) <= 1).all()


def test_brdf_closed_forms():
    n_s, k_d, k_s = 20.0, 0.4, 0.6
    theta = np.radians(np.linspace(0, 80, 9))
    w_in = np.stack([np.sin(theta), np.zeros_like(theta), np.cos(theta)], -1)
    w_out = np.array([0.0, 0.0, 1.0])
    f = glint.brdf(w_in, w_out, model="blinn-phong", kd=k_d, ks=k_s, ns=n_s)
    assert f.shape == (9, 3) and f.dtype == np.float32
    h = w_in + w_out
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    expected = k_d * np.cos(theta) + k_s * h[:, 2] ** n_s  # B = 1 in front
    assert np.allclose(f[:, 0], expected, rtol=1e-5, atol=1e-6)
    r = 2 * np.cos(theta)[:, None] * np.array([0, 0, 1.0]) - w_in  # the mirror direction
    phong = glint.brdf(w_in, w_out, model="phong", kd=k_d, ks=k_s, ns=n_s)
    assert np.allclose(phong[:, 1], k_d * np.cos(theta) + k_s * np.maximum(r[:, 2], 0) ** n_s, rtol=1e-5, atol=1e-6)
    behind = glint.brdf([0, 0, -1], w_out, kd=k_d, ks=k_s, ns=n_s)
    assert (behind == 0).all(), "light from behind gives nothing (B = 0)"
    rgb = glint.brdf([0, 0, 1], [0, 0, 1], kd=[1, 0, 0], ks=0, ns=1)
    assert np.allclose(rgb, [1, 0, 0])


def test_threads_give_the_same_pixels():
    scene = ROOT / "examples" / "metal-plastic-planet.json"
    one = np.asarray(glint.render(scene, width=200, height=150, threads=1))
    many = np.asarray(glint.render(scene, width=200, height=150, threads=4))
    assert (one == many).all()


def test_renders_in_parallel_python_threads():
    scene = glint.load(ROOT / "examples" / "teapot.json")
    want = np.asarray(glint.render(scene, width=120, height=90, threads=1))
    got = [None] * 4

    def work(i):
        got[i] = np.asarray(glint.render(scene, width=120, height=90, threads=1))

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all((g == want).all() for g in got)


def test_renderer_keeps_frames_equal():
    scene = glint.load(ROOT / "examples" / "teapot.json")
    assert scene.objects >= 1 and scene.triangles > 0
    r = glint.Renderer()
    first = np.asarray(r.render(scene, width=100, height=80))
    r.render(ROOT / "examples" / "spotlights.json", width=300, height=200)  # other buffers in between
    again = np.asarray(r.render(scene, width=100, height=80))
    assert (first == again).all()
    assert (first == np.asarray(glint.render(scene, width=100, height=80))).all()


def test_model_files_render_framed(tmp_path):
    obj = ROOT / "tests" / "conformance" / "meshes" / "materials.obj"
    cli = tmp_path / "cli.png"
    out = run_cli("render", obj, "-o", cli, "--width", 90, "--height", 90)
    assert out.returncode == 0, out.stderr
    glint.render(obj, width=90, height=90).save(tmp_path / "py.png")
    assert (tmp_path / "py.png").read_bytes() == cli.read_bytes()


def test_multisampling_as_the_cli(tmp_path):
    scene = ROOT / "examples" / "teapot.json"
    cli = tmp_path / "cli.png"
    out = run_cli("render", scene, "-o", cli, "--width", 160, "--height", 120, "--samples", 4)
    assert out.returncode == 0, out.stderr
    four = glint.render(scene, width=160, height=120, samples=4)
    four.save(tmp_path / "py.png")
    assert (tmp_path / "py.png").read_bytes() == cli.read_bytes()
    one = np.asarray(glint.render(scene, width=160, height=120, samples=1)).astype(int)
    smoothed = np.abs(np.asarray(four).astype(int) - one).max(axis=2) > 2
    assert 50 < smoothed.sum() < one.shape[0] * one.shape[1] // 5  # the silhouettes, not the whole picture


def test_srgb_as_the_cli(tmp_path):
    scene = ROOT / "examples" / "teapot.json"
    cli = tmp_path / "cli.png"
    out = run_cli("render", scene, "-o", cli, "--width", 120, "--height", 90, "--srgb")
    assert out.returncode == 0, out.stderr
    img = glint.render(scene, width=120, height=90, srgb=True)
    img.save(tmp_path / "py.png")
    assert (tmp_path / "py.png").read_bytes() == cli.read_bytes()
    linear = np.asarray(glint.render(scene, width=120, height=90))
    assert (np.asarray(img)[..., :3] >= linear[..., :3]).all()  # sRGB brightens every channel
    assert (np.asarray(img)[..., :3] > linear[..., :3]).mean() > 0.5


def test_public_names_have_docstrings_and_stubs():
    import ast
    import glint._glint as core
    for name in glint.__all__:
        value = getattr(glint, name)
        if callable(value):
            assert (value.__doc__ or "").strip(), f"glint.{name} has no docstring"
    stubs = ast.parse((ROOT / "python" / "glint" / "_glint.pyi").read_text())
    stubbed = {n.name for n in stubs.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    compiled = {n for n in dir(core) if not n.startswith("_")}
    if not hasattr(core, "write_lobe_plot"):
        stubbed.discard("write_lobe_plot")  # built without glint::teach
    assert stubbed == compiled, f"stubs without a binding: {stubbed - compiled}; bindings without a stub: " \
                                f"{compiled - stubbed}"


def test_namespace_holds_only_glint_names():
    public = {n for n in dir(glint) if not n.startswith("_")}
    assert public == set(glint.__all__), f"not in glint.__all__: {sorted(public - set(glint.__all__))}; " \
                                         f"in __all__ but missing: {sorted(set(glint.__all__) - public)}"
    for helper in ("Any", "Mapping", "json", "os", "annotations", "np"):
        assert not hasattr(glint, helper), f"glint.{helper} is an imported helper, not glint's"
