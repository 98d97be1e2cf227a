// The line scores of a windowed sequence search (engine/vulkan/window_sequence_search.cpp): one
// invocation per end of the windows, as sequence_search.comp scores an end: for each speed v the
// line through end j visits entry j - offset(v, k) of column k, k = 0 .. L-1, and is valid when
// every such entry lies in [0, n_k); score = the lowest valid line's float sum of e, summed k =
// 0 .. L-1 (`precise`: in that order, no fused operations), +infinity when none is valid.
#version 450
layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint LOCAL_SIZE = 64;
layout(constant_id = 1) const uint LENGTH = 10;  // L
layout(constant_id = 2) const uint SPEEDS = 5;

layout(std430, binding = 0) readonly buffer Enhanced { float enhanced[]; };  // row k per column
layout(std430, binding = 1) readonly buffer Tables { uint tables[]; };
layout(std430, binding = 2) readonly buffer Offsets { int offsets[]; };  // speed-major, S x L
layout(std430, binding = 3) writeonly buffer Scores { float scores[]; };  // one per end position

layout(push_constant) uniform Push {
  uint group_base;   // workgroups dispatched before this one (dispatch chunking)
  uint ends;         // E: the windows' ends
  uint positions;    // T: raw positions a row
  uint windows_at;   // where the windows start in tables
  uint windows;      // their count
  uint segments_at;  // where the segments start
} pc;

#include "window_common.glsl"

void main() {
  const uint e = (gl_WorkGroupID.x + pc.group_base) * LOCAL_SIZE + gl_LocalInvocationID.x;
  if (e >= pc.ends) return;
  const uint w = find_triple(pc.windows_at, pc.windows, 1u, e);
  const int end = int(tables[pc.windows_at + 3u * w] + (e - tables[pc.windows_at + 3u * w + 1u]));
  const uint s = tables[pc.windows_at + 3u * w + 2u];
  // Entry x of column k sits at enhanced[k * T + x + shift].
  const int shift =
      int(tables[pc.segments_at + 3u * s + 1u]) - int(tables[pc.segments_at + 3u * s]);
  float best = uintBitsToFloat(0x7F800000u);  // +infinity: no valid line
  for (uint v = 0u; v < SPEEDS; ++v) {
    bool valid = true;
    precise float sum = 0.0;
    for (uint k = 0u; k < LENGTH; ++k) {
      const int entry = end - offsets[v * LENGTH + k];
      if (entry < 0 || entry >= int(tables[k])) {
        valid = false;
        break;
      }
      sum += enhanced[k * pc.positions + uint(entry + shift)];
    }
    if (valid && sum < best) best = sum;
  }
  scores[e] = best;
}
