// The pixel probe: the lecture's variables at one pixel (the shading
// explorer's probe, and glint.probe in Python).
#pragma once

#include "glint/image.hpp"
#include "glint/scene.hpp"

#include <nlohmann/json.hpp>

namespace glint {

// A float as the shortest decimal that reads back as the same float; null
// for NaN and infinities.
nlohmann::json json_number(float v);

// The lecture's variables at pixel (x, y) of `image`, the render of `scene`:
// the triangle drawn there, N, V, and for each light L, H (or R), N.L, N.H
// (or R.V), B, attenuation and spot factor, then each term, their sum and
// the clamped color. Phong: at the pixel ("point"); gouraud: at the three
// vertices ("vertices"), and the color interpolated; flat: at the face's
// centroid ("face"). Phong's and flat's variables are also at the top level.
// "hit" is false where no triangle covers the pixel's center.
nlohmann::json probe(const Scene& scene, const Image& image, int x, int y);

}  // namespace glint
