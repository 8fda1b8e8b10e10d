# glint.probe: the lecture's variables at a pixel against their closed forms
# (a sphere lit by one directional light, seen along -z), the drawn pixel,
# and the render options applied to the probed scene as to the image.
import numpy as np
import pytest

import glint
from conftest import ROOT

K_E, K_A, K_D, K_S, N_S = [0.1, 0.02, 0.0], [0.6, 0.2, 0.1], [0.8, 0.3, 0.1], [0.5, 0.5, 0.5], 20
I_LA, I_LA_LIGHT, I_LD, I_LS = [0.25, 0.25, 0.25], [0.1, 0.1, 0.1], [0.8, 0.7, 0.6], [1.0, 1.0, 1.0]
TO_LIGHT = np.array([-2.0, 1.0, 1.0])
EYE, FOVY = 4.0, 40.0
BACKGROUND = [0.2, 0.25, 0.4]


def sphere(width=64, height=48, model="blinn-phong", shading="phong"):
    """A unit sphere at the origin, the eye at (0, 0, EYE): eye space is world space moved by -EYE along z."""
    return {"width": width, "height": height, "model": model, "shading": shading, "background": BACKGROUND,
            "camera": {"eye": [0, 0, EYE], "target": [0, 0, 0], "fovy": FOVY},
            "lightModel": {"ambient": I_LA},
            "lights": [{"position": [*TO_LIGHT, 0], "ambient": I_LA_LIGHT, "diffuse": I_LD, "specular": I_LS}],
            "objects": [{"sphere": {"radius": 1, "slices": 64, "stacks": 32},
                         "material": {"emission": K_E, "ambient": K_A, "diffuse": K_D, "specular": K_S,
                                      "shininess": N_S}}]}


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def close(a, b, tol=2e-5):
    return np.allclose(np.asarray(a, float), np.asarray(b, float), rtol=tol, atol=tol)


def window_of(p, width, height):
    """Where the eye-space point p projects, in pixels (x right, y down: the image's rows)."""
    f = 1 / np.tan(np.radians(FOVY) / 2)
    ndc = np.array([f * p[0] / (width / height) / -p[2], f * p[1] / -p[2]])
    return (ndc[0] * 0.5 + 0.5) * width, (0.5 - ndc[1] * 0.5) * height


def check_point(v, centre=(0.0, 0.0, -EYE)):
    """The equation at one point, from its P and N alone: the closed forms of every other value."""
    p, n = np.array(v["P"]), np.array(v["N"])
    assert abs(np.linalg.norm(p - centre) - 1) < 2e-3, "P lies on the unit sphere (up to its tessellation)"
    assert close(n, unit(p - centre), 1e-4), "N interpolates the vertex normals (P - C) / r: it is (P - C) / |P - C|"
    assert close(v["V"], [0, 0, 1]), "no local viewer: V = (0, 0, 1)"
    (light,) = v["lights"]
    l_dir = unit(TO_LIGHT)
    assert close(light["L"], l_dir), "a directional light: L is its direction, normalized (the view only translates)"
    n_dot_l = float(n @ l_dir)
    assert close(light["NdotL"], n_dot_l)
    b = 1.0 if n_dot_l > 0 else 0.0
    assert light["B"] == b and light["attenuation"] == 1 and light["spot"] == 1
    h = unit(l_dir + [0, 0, 1])
    assert close(light["H"], h) and close(light["NdotH"], n @ h)
    fs = max(float(n @ h), 0.0) ** N_S * b
    assert close(light["fs"], fs, 1e-4)
    assert close(light["ambient"], np.multiply(K_A, I_LA_LIGHT))
    assert close(light["diffuse"], np.multiply(K_D, I_LD) * max(n_dot_l, 0.0)), "k_d I_Ld (N.L)"
    assert close(light["specular"], np.multiply(K_S, I_LS) * fs, 1e-4), "k_s I_Ls f_s B"
    assert close(v["emission"], K_E) and close(v["globalAmbient"], np.multiply(K_A, I_LA))
    assert close(v["lightsAmbient"], light["ambient"]) and close(v["diffuse"], light["diffuse"])
    assert close(v["specular"], light["specular"], 1e-4)
    total = sum(np.array(v[k]) for k in ("emission", "globalAmbient", "lightsAmbient", "diffuse", "specular"))
    assert close(v["sum"], total, 1e-4), "the sum of the terms"
    assert close(v["color"], np.clip(total, 0, 1), 1e-4), "the color is the sum clamped to [0, 1]"


def test_phong_pixels_against_the_closed_form():
    scene = glint.load(sphere())
    image = np.asarray(glint.render(scene))
    hits = clamped = unlit = 0
    for y in range(2, 48, 4):
        for x in range(2, 64, 4):
            p = glint.probe(scene, x, y)
            assert (p["x"], p["y"], p["model"], p["shading"]) == (x, y, "blinn-phong", "phong")
            assert p["pixel"] == image[y, x, :3].tolist(), "the probe reads the drawn pixel"
            if not p["hit"]:
                assert p["pixel"] == [51, 64, 102], "the background, 255 c rounded"
                continue
            hits += 1
            assert close(p["point"]["P"], p["P"]) and p["object"] == 0 and p["front"]
            assert close(window_of(p["P"], 64, 48), (x + 0.5, y + 0.5), 1e-3), "P is seen through the pixel's center"
            check_point(p)
            clamped += max(p["sum"]) > 1
            unlit += p["lights"][0]["NdotL"] < 0
            assert np.abs(np.array(p["color"]) * 255 - p["pixel"]).max() <= 1, "the pixel is the color in bytes"
    assert hits > 30 and clamped > 0 and unlit > 0, (hits, clamped, unlit)


def test_outside_the_image_and_the_background():
    scene = glint.load(sphere())
    assert glint.probe(scene, 64, 0)["hit"] is False and "pixel" not in glint.probe(scene, -1, 0)
    corner = glint.probe(scene, 0, 0)
    assert corner["hit"] is False and corner["pixel"] == [51, 64, 102]


@pytest.mark.parametrize("size", [{"width": 128, "height": 96}, {"width": 96}, {"height": 30}],
                         ids=["both", "width", "height"])
def test_options_size_the_probed_scene_as_the_image(size):
    scene = glint.load(sphere())
    image = np.asarray(glint.render(scene, **size))
    height, width = image.shape[:2]
    assert (width, height) != (64, 48)
    for x, y in [(width // 2, height // 2), (width // 3, height // 3), (2 * width // 3, height // 2)]:
        p = glint.probe(scene, x, y, **size)
        assert p["hit"] and p["pixel"] == image[y, x, :3].tolist()
        assert close(window_of(p["P"], width, height), (x + 0.5, y + 0.5), 1e-3), "P is seen through (x, y)"
        check_point(p)


def test_options_model_and_shading():
    scene = glint.load(sphere())
    lambert = glint.probe(scene, 25, 20, model="lambert")
    assert lambert["model"] == "lambert" and lambert["specular"] == [0, 0, 0]
    assert lambert["pixel"] == np.asarray(glint.render(scene, model="lambert"))[20, 25, :3].tolist()

    gouraud = glint.probe(scene, 25, 20, shading="gouraud")
    assert gouraud["shading"] == "gouraud" and len(gouraud["vertices"]) == 3
    for corner in gouraud["vertices"]:
        check_point(corner)
    # Each corner's clamped color, interpolated with the pixel's weights.
    weights = np.array(gouraud["weights"])
    assert close(weights.sum(), 1) and (weights >= 0).all()
    expected = sum(w * np.clip(corner["sum"], 0, 1) for w, corner in zip(weights, gouraud["vertices"]))
    assert close(gouraud["color"], expected, 1e-4)
    drawn = np.asarray(glint.render(scene, shading="gouraud"))[20, 25, :3]
    assert gouraud["pixel"] == drawn.tolist() and np.abs(expected * 255 - drawn).max() <= 1

    flat = glint.probe(scene, 25, 20, shading="flat")
    assert flat["shading"] == "flat" and close(flat["face"]["N"], flat["N"])
    assert flat["pixel"] == np.asarray(glint.render(scene, shading="flat"))[20, 25, :3].tolist()


def test_scene_as_a_path_and_overrides():
    path = ROOT / "examples" / "iteration-2-diffuse.json"
    p = glint.probe(path, 60, 100, overrides={"objects[0].material.diffuse": [0, 0, 0]})
    assert p["hit"] and p["object"] == 0 and p["diffuse"] == [0, 0, 0]
    assert p["pixel"] == np.asarray(glint.render(path, overrides={"objects[0].material.diffuse": [0, 0, 0]}))[
        100, 60, :3].tolist()
    with pytest.raises(glint.InputError, match="width"):
        glint.probe(path, 0, 0, width=0)
    with pytest.raises(glint.InputError, match="integers"):
        glint.probe(path, 1.5, 0)
    assert glint.probe(path, np.int64(60), np.int32(100))["hit"]
