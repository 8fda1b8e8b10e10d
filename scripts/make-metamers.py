#!/usr/bin/env python3
"""Writes examples/metamerism.json: two reflectances that match under D65 and
differ under CIE illuminant A (a metameric pair), lit one row each.

The pair is rho_1 = a CIE test color sample and rho_2 = rho_1 + beta, where
beta is a "metameric black": a smooth function with every component along the
three D65-weighted colour matching functions removed, so that
    sum_i beta(l_i) D65(l_i) xbar(l_i) w_i = 0   (and for ybar, zbar),
summed on glint's own grid (5 nm, 360-830 nm, trapezoid weights w_i). Under
D65 the two give the same XYZ, hence the same pixels; under A they do not.
beta is scaled as far as rho_2 stays within [0.02, 0.98]; of the candidates
(each test color sample, sines of a few periods and phases) the one whose
colours under A differ most is kept.

Reads Debian's colord-data; Python's standard library only.
Usage: python3 scripts/make-metamers.py [examples/metamerism.json]
"""
import json
import math
import re
import sys

COLORD = "/usr/share/colord/"
GRID = [360 + 5 * i for i in range(95)]
W = [2.5 if i in (0, 94) else 5.0 for i in range(95)]


def read(path, sample=None):
    text = open(COLORD + path).read()
    start = float(re.search(r"SPECTRAL_START_NM\s+([\d.]+)", text).group(1))
    end = float(re.search(r"SPECTRAL_END_NM\s+([\d.]+)", text).group(1))
    sets = []
    for block in re.findall(r"\nBEGIN_DATA\n(.*?)END_DATA", text, re.S):
        for line in block.strip().split("\n"):
            tokens = line.split()
            name = None if re.match(r"^[-\d.eE]+$", tokens[0]) else tokens.pop(0)
            sets.append((name, [float(t) for t in tokens]))
    name, values = next((s for s in sets if s[0] == sample), sets[0]) if sample else sets[0]
    step = (end - start) / (len(values) - 1)

    def at(nm):
        x = min(max((nm - start) / step, 0), len(values) - 1)
        i = min(int(x), len(values) - 2)
        return values[i] + (x - i) * (values[i + 1] - values[i])

    return at


text = open(COLORD + "cmf/CIE1931-2deg-XYZ.cmf").read()
rows = [[float(t) for t in line.split()] for line in re.findall(r"\nBEGIN_DATA\n(.*?)END_DATA", text, re.S)[0].strip().split("\n")]
XBAR, YBAR, ZBAR = rows  # on GRID already (360..830 by 5)
D65 = [read("illuminant/CIE-D65.sp")(nm) for nm in GRID]
A = [read("illuminant/CIE-A.sp")(nm) for nm in GRID]


def dot(f, g):
    return sum(a * b * w for a, b, w in zip(f, g, W))


def xyz(reflectance, light):
    k = dot(light, YBAR)
    return [dot([r * l for r, l in zip(reflectance, light)], cmf) / k for cmf in (XBAR, YBAR, ZBAR)]


def lab(c, white):
    f = lambda t: t ** (1 / 3) if t > 216 / 24389 else (24389 / 27 * t + 16) / 116
    fx, fy, fz = (f(c[i] / white[i]) for i in range(3))
    return [116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)]


def metameric_black(f):
    # f less its projection on the span of D65 x̄, D65 ȳ, D65 z̄ (Gram-Schmidt).
    basis = []
    for cmf in (XBAR, YBAR, ZBAR):
        v = [d * c for d, c in zip(D65, cmf)]
        for b in basis:
            p = dot(v, b)
            v = [x - p * y for x, y in zip(v, b)]
        n = math.sqrt(dot(v, v))
        basis.append([x / n for x in v])
    for b in basis:
        p = dot(f, b)
        f = [x - p * y for x, y in zip(f, b)]
    return f


best = None
white_a = xyz([1.0] * 95, A)
for n in range(1, 15):
    rho1 = [read("ref/CIE-TCS.sp", "TCS%02d" % n)(nm) for nm in GRID]
    for period in (120, 160, 200, 260):
        for phase in range(0, 360, 30):
            f = [math.sin(2 * math.pi * (nm - 380) / period + math.radians(phase)) for nm in GRID]
            beta = metameric_black(f)
            # as far as rho_2 stays within [0.02, 0.98]
            scale = min((0.98 - r) / b if b > 0 else (0.02 - r) / b for r, b in zip(rho1, beta) if b != 0)
            if scale <= 0:
                continue
            rho2 = [r + scale * b for r, b in zip(rho1, beta)]
            l1, l2 = lab(xyz(rho1, A), white_a), lab(xyz(rho2, A), white_a)
            delta = math.dist(l1, l2)
            if best is None or delta > best[0]:
                best = (delta, n, period, phase, rho1, rho2)

delta, n, period, phase, rho1, rho2 = best
pairs = lambda rho: [[nm, round(v, 5)] for nm, v in zip(GRID, rho)]
scene = {
    "width": 640,
    "height": 480,
    "color": "spectral",
    "background": [0.08, 0.08, 0.08],
    "camera": {"eye": [0, 0, 7], "fovy": 40},
    "lightModel": {"ambient": [0, 0, 0]},
    "lights": [
        {"position": [0, 1.05, 6], "spotDirection": [0, 0, -1], "spotCutoff": 13,
         "diffuse": "spectrum:D65", "specular": "spectrum:D65"},
        {"position": [0, -1.05, 6], "spotDirection": [0, 0, -1], "spotCutoff": 13,
         "diffuse": "spectrum:A", "specular": "spectrum:A"},
    ],
    "materials": {
        "first": {"ambient": [0, 0, 0], "diffuse": "spectrum:TCS%02d" % n, "specular": [0.25, 0.25, 0.25],
                  "shininess": 40},
        "second": {"ambient": [0, 0, 0], "diffuse": pairs(rho2), "specular": [0.25, 0.25, 0.25], "shininess": 40},
    },
    "objects": [
        {"sphere": {}, "material": m, "transform": [{"translate": [x, y, 0]}, {"scale": [0.62, 0.62, 0.62]}]}
        for y in (1.05, -1.05) for x, m in ((-0.72, "first"), (0.72, "second"))
    ],
}
out = sys.argv[1] if len(sys.argv) > 1 else "examples/metamerism.json"
text = json.dumps(scene, indent=2)
# short arrays (numbers, [nm, value] pairs) on one line each
text = re.sub(r"\[\s+([^\[\]{}]*?)\s+\]", lambda m: "[" + re.sub(r",\s+", ", ", m.group(1)) + "]", text)
with open(out, "w") as f:
    f.write(text + "\n")
print("TCS%02d and its metamer (sine of %d nm, phase %d deg): Delta E*ab %.1f under A, 0 under D65; wrote %s"
      % (n, period, phase, delta, out))
