// Generated 8-bit view templates for the engine tests: uniform noise, a slowly drifting
// sequence of scenes (consecutive templates alike, as along a route), and queries planted as a
// chosen template seen at a chosen offset. Deterministic for a given generator state.
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "ratslam/engine/sad_match.hpp"

namespace ratslam::test {

//! A SadShape in one expression.
inline engine::SadShape sad_shape(int width, int height, int shift, int step, bool panoramic) {
  engine::SadShape shape;
  shape.width = width;
  shape.height = height;
  shape.shift = shift;
  shape.step = step;
  shape.panoramic = panoramic;
  return shape;
}

inline std::size_t template_bytes(const engine::SadShape& shape) {
  return static_cast<std::size_t>(shape.width) * shape.height;
}

//! count * bytes uniform values in [lo, hi].
inline std::vector<std::uint8_t> noise_pixels(std::size_t bytes, std::mt19937& rng, int lo = 0,
                                              int hi = 255) {
  std::uniform_int_distribution<int> value(lo, hi);
  std::vector<std::uint8_t> out(bytes);
  for (std::uint8_t& p : out) p = static_cast<std::uint8_t>(value(rng));
  return out;
}

//! count templates, each the previous one plus +-4 per pixel and a small brightness drift.
inline std::vector<std::uint8_t> drifting_templates(const engine::SadShape& shape,
                                                    std::size_t count, std::mt19937& rng) {
  const std::size_t bytes = template_bytes(shape);
  std::vector<std::uint8_t> out = noise_pixels(bytes, rng, 40, 215);
  out.resize(bytes * count);
  std::uniform_int_distribution<int> step(-4, 4), drift(-2, 2);
  for (std::size_t t = 1; t < count; ++t) {
    const int d = drift(rng);
    for (std::size_t i = 0; i < bytes; ++i)
      out[t * bytes + i] =
          static_cast<std::uint8_t>(std::clamp(out[(t - 1) * bytes + i] + step(rng) + d, 0, 255));
  }
  return out;
}

//! A query that shows `templ` at offset o (row-major, like a template), each pixel moved by up
//! to +-noise. Normal mode: query columns [S, X-S) are template columns [o, o+X-2S), the other
//! columns are random. Panoramic: query column c is template column (c + o) mod X.
inline std::vector<std::uint8_t> planted_query(const engine::SadShape& shape,
                                               const std::uint8_t* templ, int o, int noise,
                                               std::mt19937& rng) {
  const int X = shape.width, S = shape.panoramic ? 0 : shape.shift;
  std::vector<std::uint8_t> query = noise_pixels(template_bytes(shape), rng);
  std::uniform_int_distribution<int> jitter(-noise, noise);
  for (int y = 0; y < shape.height; ++y)
    for (int c = S; c < X - S; ++c) {
      const int src = shape.panoramic ? (c + o) % X : c - S + o;
      const int v = templ[static_cast<std::size_t>(y) * X + src] + (noise ? jitter(rng) : 0);
      query[static_cast<std::size_t>(y) * X + c] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
  return query;
}

}  // namespace ratslam::test
