// The fixed-point and depth formats the pipeline and its kernels share, as
// Mesa's llvmpipe has them: one place for each number, used everywhere.
#pragma once

#include <cstdint>

namespace glint::formats {

// Window coordinates snap to 1/256 pixel, pixel centers on integers.
inline constexpr int subpixel_bits = 8;
inline constexpr std::int64_t subpixel_one = std::int64_t{1} << subpixel_bits;
inline constexpr int subpixel_units = 1 << subpixel_bits;  // the same, for 32-bit lanes

// Depth is 24-bit fixed point: window z in [0, 1] times depth_scale, rounded.
inline constexpr int depth_bits = 24;
inline constexpr std::uint32_t depth_max = (std::uint32_t{1} << depth_bits) - 1;
inline constexpr float depth_scale = static_cast<float>(depth_max);  // 16777215
// The depth buffer's clear value, 1.0. GL_LESS never writes it, so a pixel
// still at it has no triangle.
inline constexpr std::uint32_t cleared_depth = depth_max;

// Screen tiles of 64 x 64 pixels: a tile's depth and ids take 32 KiB.
inline constexpr int tile_shift = 6;
inline constexpr int tile_size = 1 << tile_shift;

// Guard band: x and y are clipped only where they pass this many pixels
// (over the larger image side) outside the viewport, so that fixed-point edge
// functions stay well inside 64 bits.
inline constexpr float guard_band_pixels = static_cast<float>(1 << 21);

}  // namespace glint::formats
