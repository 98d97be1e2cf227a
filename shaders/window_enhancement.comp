// Contrast enhancement (sequence_search.hpp) of the raw segments of a windowed sequence search
// (engine/vulkan/window_sequence_search.cpp), every column at once: one invocation per (column
// k, raw position). Reads the SADs sad_stretches.comp wrote for query k (row k of `raw`) as
// distances SAD * scale, and writes e into row k of `enhanced`. An entry is enhanced only where
// its window (truncated to column k's [0, n_k)) lies inside its segment: the windows' lines read
// no other (the segments are the lines' entries widened by R); elsewhere it writes 0.
#version 450
layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint LOCAL_SIZE = 64;

layout(std430, binding = 0) readonly buffer Raw { uint raw[]; };  // SADs, row k per column
layout(std430, binding = 1) readonly buffer Tables { uint tables[]; };
layout(std430, binding = 2) writeonly buffer Enhanced { float enhanced[]; };

layout(push_constant) uniform Push {
  uint group_base;   // workgroups dispatched before this one (dispatch chunking)
  uint positions;    // T: raw positions a row
  uint columns;      // L
  uint segments_at;  // where the segments start in tables
  uint segments;     // their count
  uint radius;       // R
  float scale;       // distance = SAD * scale
} pc;

#include "window_common.glsl"

uint row_base = 0u;     // row k's first index in raw
uint segment_first = 0u;  // the entry at position row_base's segment start, less its position

float raw_distance(uint w) {
  precise const float d = float(raw[row_base + w - segment_first]) * pc.scale;
  return d;
}

#include "enhancement_common.glsl"

void main() {
  const uint t = (gl_WorkGroupID.x + pc.group_base) * LOCAL_SIZE + gl_LocalInvocationID.x;
  if (t >= pc.positions * pc.columns) return;
  const uint k = t / pc.positions, p = t - k * pc.positions;
  const uint s = find_triple(pc.segments_at, pc.segments, 1u, p);
  const uint first = tables[pc.segments_at + 3u * s];
  const uint base = tables[pc.segments_at + 3u * s + 1u];
  const uint last = first + tables[pc.segments_at + 3u * s + 2u] - 1u;
  const uint i = first + (p - base);
  const uint n = tables[k];
  float e = 0.0;
  if (i < n) {
    const uint lo = i > pc.radius ? i - pc.radius : 0u;
    const uint hi = min(n - 1u, i + pc.radius);
    if (lo >= first && hi <= last) {
      row_base = k * pc.positions;
      segment_first = first - base;  // entry w sits at position w - segment_first
      e = enhanced_entry(i, lo, hi);
    }
  }
  enhanced[t] = e;
}
