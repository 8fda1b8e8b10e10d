"""glint: Phong and Blinn-Phong local illumination, rendered as OpenGL 2.1 does.

    >>> import glint, numpy
    >>> img = glint.render("examples/teapot.json", width=320, height=240)
    >>> numpy.asarray(img).shape      # H x W x 4 uint8, rows top-down, no copy
    (240, 320, 4)
    >>> img.save("teapot.png")

A scene is a path (a scene file, or a model such as an .obj), a JSON string,
a dict in the scene format (docs/scene-format.md), or a glint.Scene from
glint.load. In a dict, an object's "mesh" may be a dict of numpy arrays:
{"positions": N x 3, "normals": N x 3 (optional), "indices": M x 3}.

glint.probe gives the lecture's variables at a pixel, as the explorer's
probe does; glint.brdf_plot draws the lecture's BRDF plot; glint.gallery
finds the lecture's example scenes.

Renders release the GIL and stop at Ctrl-C (KeyboardInterrupt). Bad input
raises glint.InputError with the command line's one-line message.
"""

from __future__ import annotations

import itertools as _itertools
import json as _json
import os as _os
import pathlib as _pathlib
import tempfile as _tempfile
import typing as _typing
from collections import abc as _abc

import numpy as _np

from . import _glint
from ._glint import Image, Scene

if _typing.TYPE_CHECKING:  # the names the annotations use, for type checkers alone
    import os
    import pathlib
    from typing import Any, Mapping, Sequence

# The module holds glint's names and underscored helpers only (the __future__
# import binds one too).
del annotations

__version__ = _glint.__version__

__all__ = [
    "Image",
    "InputError",
    "Renderer",
    "Scene",
    "batch",
    "brdf",
    "brdf_plot",
    "gallery",
    "image",
    "load",
    "probe",
    "render",
    "render_terms",
    "render_unclamped",
    "TERMS",
]

# The terms of the lighting equation, in the order glint.render_terms gives them.
TERMS = ("emission", "ambient_global", "ambient_lights", "diffuse", "specular")


class InputError(ValueError):
    """Bad input: a scene, model, manifest or argument glint cannot use.

    str(error) is the message the command line prints after "glint: error: ",
    `FILE:LINE:COL: what at PATH` with the parts that are known.
    """

    def __init__(self, message: str, file: str = "", line: int = 0, column: int = 0, path: str = "",
                 reason: str | None = None):
        super().__init__(message)
        self.message = message  # the whole line, as str(error)
        self.file = file  # the file named, or ""
        self.line = line  # 1-based, 0 when unknown
        self.column = column  # 1-based, 0 when unknown
        self.path = path  # the JSON path, such as "lights[1].spotCutoff", or ""
        self.reason = message if reason is None else reason  # what is wrong, without the place


def _json_default(value: Any) -> Any:
    if isinstance(value, _np.generic):
        return value.item()
    if isinstance(value, _np.ndarray):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not a scene value")


def _json_value(value: Any) -> str:
    return _json.dumps(value, default=_json_default)


def _overrides(overrides: Mapping[str, Any] | None) -> list[tuple[str, str]]:
    if overrides is None:
        return []
    if not isinstance(overrides, _abc.Mapping):
        raise InputError("overrides: expected a dict of JSON paths to values, such as "
                         "{'objects[0].material.shininess': 40}")
    return [(str(path), _json_value(value)) for path, value in overrides.items()]


def load(scene: Any, *, overrides: Mapping[str, Any] | None = None, max_memory: int = 4 << 30,
         threads: int | None = None) -> Scene:
    """Loads and checks a scene once, to render it many times.

    `scene`: a path (scene file or model), a JSON string, a dict, or a Scene
    (returned as it is). `overrides` sets keys by JSON path before the scene
    is checked, as the command line's -D does. Meshes may take `max_memory`
    bytes each.
    """
    if isinstance(scene, Scene):
        if overrides:
            raise InputError("overrides apply while loading; pass them with the scene's source, not a loaded Scene")
        return scene
    pairs = _overrides(overrides)
    meshes: dict[int, dict] = {}
    if isinstance(scene, _abc.Mapping):
        doc = dict(scene)
        objects = doc.get("objects")
        if isinstance(objects, list):
            objects = [dict(o) if isinstance(o, _abc.Mapping) else o for o in objects]
            for i, o in enumerate(objects):
                if isinstance(o, dict) and isinstance(o.get("mesh"), _abc.Mapping):
                    # The arrays, and whether the object names its own materials
                    # (then vertex colors stand for none of their colors).
                    meshes[i] = {"arrays": dict(o.pop("mesh")), "material": "material" in o,
                                 "backMaterial": "backMaterial" in o}
                    o["cube"] = {}  # a placeholder; the arrays replace its mesh
            doc["objects"] = objects
        try:
            text = _json.dumps(doc, default=_json_default)
        except (TypeError, ValueError) as e:
            raise InputError(f"<dict>: not a scene: {e}", "<dict>", reason=str(e)) from None
        return _glint.load("text", text, "<dict>", pairs, meshes, max_memory, threads or 0)
    if isinstance(scene, (str, _os.PathLike)):
        text = _os.fspath(scene)
        if isinstance(text, bytes):
            text = _os.fsdecode(text)
        if text.lstrip().startswith("{"):
            return _glint.load("text", text, "<string>", pairs, meshes, max_memory, threads or 0)
        return _glint.load("path", text, text, pairs, meshes, max_memory, threads or 0)
    raise InputError(f"scene: expected a path, a JSON string, a dict or a glint.Scene, not {type(scene).__name__}")


def _options(width=None, height=None, samples=None, threads=None, model=None, shading=None, color=None,
             max_memory=4 << 30, srgb=False) -> _glint.Options:
    o = _glint.Options()
    o.width, o.height, o.samples, o.threads, o.srgb = width, height, samples, threads, bool(srgb)
    o.model, o.shading, o.color = model, shading, color
    o.max_memory = max_memory
    return o


def render(scene: Any, *, width: int | None = None, height: int | None = None, samples: int | None = None,
           threads: int | None = None, overrides: Mapping[str, Any] | None = None, model: str | None = None,
           shading: str | None = None, color: str | None = None, max_memory: int = 4 << 30,
           srgb: bool = False) -> Image:
    """Renders a scene to an 8-bit RGBA glint.Image, exactly as `glint render` does.

    width, height, model ("blinn-phong", ...), shading ("flat", "gouraud",
    "phong", "normals") and color ("rgb", "spectral") override the scene's;
    threads: worker threads (None: one per core); samples: 1, or 4 for
    OpenGL's 4x multisampling (None: the scene's; bare models 4); srgb: the
    bytes encoded as an sRGB framebuffer does (`--srgb`). The image's alpha is
    255 unless the scene's background has alpha below 1.
    """
    s = load(scene, overrides=overrides, max_memory=max_memory, threads=threads)
    return _glint.render(s, _options(width, height, samples, threads, model, shading, color, max_memory, srgb))


def render_unclamped(scene: Any, *, width: int | None = None, height: int | None = None,
                     threads: int | None = None, overrides: Mapping[str, Any] | None = None,
                     model: str | None = None, shading: str | None = None, color: str | None = None,
                     max_memory: int = 4 << 30) -> _np.ndarray:
    """The render before clamping: an H x W x 3 float32 array of linear colors."""
    s = load(scene, overrides=overrides, max_memory=max_memory, threads=threads)
    return _glint.render_unclamped(s, _options(width, height, None, threads, model, shading, color, max_memory))


def render_terms(scene: Any, *, width: int | None = None, height: int | None = None, threads: int | None = None,
                 overrides: Mapping[str, Any] | None = None, model: str | None = None, shading: str | None = None,
                 color: str | None = None, max_memory: int = 4 << 30) -> dict[str, _np.ndarray]:
    """The render split by the terms of the equation, each unclamped.

    A dict of H x W x 3 float32 arrays, keys glint.TERMS: emission,
    ambient_global, ambient_lights, diffuse, specular; they add up to
    render_unclamped(scene) (up to float rounding). Where nothing is drawn,
    emission holds the background (the picture with no light at all) and
    the other terms are zero.
    """
    s = load(scene, overrides=overrides, max_memory=max_memory, threads=threads)
    return _glint.render_terms(s, _options(width, height, None, threads, model, shading, color, max_memory))


def probe(scene: Any, x: int, y: int, *, width: int | None = None, height: int | None = None,
          samples: int | None = None, threads: int | None = None, overrides: Mapping[str, Any] | None = None,
          model: str | None = None, shading: str | None = None, color: str | None = None,
          max_memory: int = 4 << 30, srgb: bool = False) -> dict[str, Any]:
    """The lecture's variables at pixel (x, y) of the render, as the explorer's probe gives them.

    The scene and keyword arguments are glint.render's; its image is probed
    at column x, row y (rows top-down: numpy.asarray(img)[y, x]). A dict:
    "pixel", the drawn bytes; "hit", whether a triangle covers the pixel's
    center; where one does, "object", "triangle", "front", "weights" and the
    variables in eye space: "P", "N", "V", per light in "lights" (L, N.L as
    "NdotL", H and "NdotH" or R and "RdotV", "fs", "B", "attenuation",
    "spot", "distance", and its "ambient", "diffuse" and "specular" terms),
    the terms "emission", "globalAmbient", "lightsAmbient", "diffuse",
    "specular", their "sum" and the clamped "color". Phong shading gives
    them at the pixel (also under "point"), flat at the face's centroid
    (also under "face"), gouraud at each corner (under "vertices") with the
    "color" interpolated.
    """
    if not all(isinstance(v, (int, _np.integer)) for v in (x, y)):
        raise InputError(f"probe: x and y are a pixel's column and row (integers), found {x!r}, {y!r}")
    s = load(scene, overrides=overrides, max_memory=max_memory, threads=threads)
    text = _glint.probe(s, int(x), int(y),
                        _options(width, height, samples, threads, model, shading, color, max_memory, srgb))
    return _json.loads(text)


class Renderer:
    """Renders frame after frame with its working buffers kept.

    One frame at a time (a second thread waits); separate Renderers may run
    at once. Pass a glint.Scene from glint.load to skip loading each frame.
    """

    def __init__(self) -> None:
        self._renderer = _glint.Renderer()

    def render(self, scene: Any, *, width: int | None = None, height: int | None = None,
               samples: int | None = None, threads: int | None = None,
               overrides: Mapping[str, Any] | None = None, model: str | None = None,
               shading: str | None = None, color: str | None = None, max_memory: int = 4 << 30,
               srgb: bool = False) -> Image:
        """As glint.render, reusing this renderer's buffers."""
        s = load(scene, overrides=overrides, max_memory=max_memory, threads=threads)
        return self._renderer.render(s, _options(width, height, samples, threads, model, shading, color,
                                                 max_memory, srgb))


def image(array: Any) -> Image:
    """A glint.Image of an H x W x 3 (opaque) or H x W x 4 uint8 array, copied:
    to save it, or to show it in a notebook (side-by-side renders, say)."""
    a = _np.asarray(array)
    if a.dtype != _np.uint8:
        raise InputError(f"image: expected uint8 pixels, found {a.dtype}")
    return _glint.image_from_array(a)


def _rgb(name: str, value: Any) -> list[float]:
    a = _np.asarray(value, dtype=_np.float32).reshape(-1)
    if a.size == 1:
        return [float(a[0])] * 3
    if a.size != 3:
        raise InputError(f"{name}: expected a number or 3 numbers (RGB), found {a.size}")
    return [float(x) for x in a]


def _directions(name: str, value: Any) -> _np.ndarray:
    a = _np.asarray(value, dtype=_np.float32)
    if a.ndim == 0 or a.shape[-1] != 3:
        raise InputError(f"{name}: expected directions of shape (..., 3), found shape {a.shape}")
    length = _np.linalg.norm(a, axis=-1, keepdims=True)
    if not _np.all(_np.isfinite(length)) or _np.any(length == 0):
        raise InputError(f"{name}: directions must be finite and nonzero")
    return a / length


def brdf(w_in: Any, w_out: Any, *, model: str = "blinn-phong", kd: Any = 0.5, ks: Any = 0.5, ns: float = 10.0,
         normal: Any = (0.0, 0.0, 1.0)) -> _np.ndarray:
    """The lecture's BRDF f_r(w_in, w_out) = B [k_d (N.L) + k_s f_s(L, V)], per RGB channel.

    w_in (towards the light), w_out (towards the viewer) and normal are
    directions of shape (..., 3), broadcast against each other and made unit
    length; kd and ks are a number or RGB. Returns float32 of shape (..., 3).
    """
    a, b, n = _np.broadcast_arrays(_directions("w_in", w_in), _directions("w_out", w_out),
                                   _directions("normal", normal))
    shape = a.shape
    flat = [_np.ascontiguousarray(x.reshape(-1, 3)) for x in (n, a, b)]
    out = _glint.brdf(model, _rgb("kd", kd), _rgb("ks", ks), float(ns), *flat)
    return out.reshape(shape)


def _values(name: str, value: Any, kind: type) -> list:
    """A value, or a list of values (a lobe each), as a list of `kind` (str or float)."""
    values = [value] if isinstance(value, str) or _np.ndim(value) == 0 else list(value)
    what = "names" if kind is str else "numbers"
    if not values:
        raise InputError(f"{name}: expected one or more {what}, found none")
    if kind is str:
        if not all(isinstance(v, str) for v in values):
            raise InputError(f"{name}: expected {what}, found {value!r}")
        return values
    try:
        return [float(v) for v in values]
    except (TypeError, ValueError):
        raise InputError(f"{name}: expected {what}, found {value!r}") from None


def brdf_plot(*, model: str | Sequence[str] = "blinn-phong", kd: float | Sequence[float] = 0.5,
              ks: float | Sequence[float] = 0.5, ns: float | Sequence[float] = 10.0,
              theta_in: float | Sequence[float] = 45.0, width: int = 900, height: int = 460,
              path: str | os.PathLike[str] | None = None) -> Image:
    """The lecture's BRDF plot, as `glint brdf` draws it: f_r(w_in, w_out) in the plane of incidence.

    One lobe per combination of model ("blinn-phong", "phong", "lambert"),
    kd, ks, ns and theta_in (degrees between N and w_in, [0, 90)), each a
    value or a list (at most 16 lobes); their curves share one scale, on a
    polar grid with its f_r axis, N, w_in and the mirror direction marked
    and a legend. Returns the plot as a glint.Image (a notebook shows it);
    `path` (.svg or .png) writes it there too, as `glint brdf -o` does.
    """
    if not hasattr(_glint, "write_lobe_plot"):
        raise InputError("brdf_plot: this glint was built without glint::teach (GLINT_TEACH=OFF)")
    lobes = list(_itertools.product(_values("model", model, str), _values("kd", kd, float),
                                    _values("ks", ks, float), _values("ns", ns, float),
                                    _values("theta_in", theta_in, float)))
    if path is not None:
        _glint.write_lobe_plot(lobes, _os.fspath(path), int(width), int(height))
    with _tempfile.TemporaryDirectory(prefix="glint-") as folder:
        png = _os.path.join(folder, "plot.png")
        _glint.write_lobe_plot(lobes, png, int(width), int(height))
        return _glint.read_png(png)


def gallery(name: str | None = None) -> pathlib.Path:
    """The lecture's gallery: the folder of example scenes, or the scene `name` in it.

    `name` is an example's name, with or without ".json"
    (glint.gallery("iteration-4-lights")). The gallery is the one installed
    with glint (PREFIX/share/glint/examples), else the examples/ folder of
    the source tree glint was built from, wherever the caller's working
    directory is.
    """
    here = _pathlib.Path(__file__).resolve().parent
    installed = (here / _glint._examples_from_package).resolve()
    source = _pathlib.Path(_glint._source_examples)
    folders = [source] if here == _pathlib.Path(_glint._build_package).resolve() else [installed, source]
    folder = next((f for f in folders if f.is_dir()), None)
    if folder is None:
        raise InputError(f"gallery: no examples found (looked in {', '.join(map(str, folders))})")
    if name is None:
        return folder
    if _pathlib.Path(name).name != name:
        raise InputError(f"gallery: '{name}' is a path; name an example, such as 'teapot'")
    scene = folder / (name if name.endswith(".json") else name + ".json")
    if not scene.is_file():
        names = ", ".join(sorted(p.stem for p in folder.glob("*.json")))
        raise InputError(f"gallery: no example '{name}' (the gallery has {names})")
    return scene


from ._batch import batch  # noqa: E402  (glint.InputError first: the module raises it)
