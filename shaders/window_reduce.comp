// The best and second end of a windowed sequence search (engine/vulkan/window_sequence_search.cpp)
// from window_lines.comp's scores, in one workgroup: the best is the lowest finite score (ties:
// the lowest end), the second the lowest finite score more than `radius` ends from it (ties: the
// lowest end), as the host's best_and_second scans them in ascending order; and the newest
// query's SAD at the best end. Writes (best end, its score's bits, second end, its score's bits,
// the SAD), ends 0xFFFFFFFF when there is none: 20 bytes back a frame.
#version 450
layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint LOCAL_SIZE = 64;  // a power of two

layout(std430, binding = 0) readonly buffer Scores { float scores[]; };
layout(std430, binding = 1) readonly buffer Tables { uint tables[]; };
layout(std430, binding = 2) readonly buffer Raw { uint raw[]; };  // row 0: the newest query
layout(std430, binding = 3) writeonly buffer Result { uint result[]; };

layout(push_constant) uniform Push {
  uint group_base;   // unused (one workgroup), kept for dispatch_sliced
  uint ends;         // E
  uint windows_at;
  uint windows;
  uint segments_at;
  uint radius;       // the uniqueness radius
} pc;

#include "window_common.glsl"

const uint NO_END = 0xFFFFFFFFu;
#define INF uintBitsToFloat(0x7F800000u)

shared float s_score[LOCAL_SIZE];
shared uint s_end[LOCAL_SIZE];

uint end_at(uint e) {
  const uint w = find_triple(pc.windows_at, pc.windows, 1u, e);
  return tables[pc.windows_at + 3u * w] + (e - tables[pc.windows_at + 3u * w + 1u]);
}

// Reduces every invocation's (s_score, s_end) to slot 0: the lowest score, then the lowest end.
void reduce_lowest(uint lid) {
  barrier();
  for (uint half_size = LOCAL_SIZE / 2u; half_size > 0u; half_size /= 2u) {
    if (lid < half_size) {
      const uint other = lid + half_size;
      if (s_score[other] < s_score[lid] ||
          (s_score[other] == s_score[lid] && s_end[other] < s_end[lid])) {
        s_score[lid] = s_score[other];
        s_end[lid] = s_end[other];
      }
    }
    // Make this level's shared-memory writes visible to the next level's reads.
    barrier();
  }
}

void main() {
  const uint lid = gl_LocalInvocationID.x;
  // Ends ascend with e, so the lowest e among equal scores is the lowest end.
  float best = INF;
  uint best_e = NO_END;
  for (uint e = lid; e < pc.ends; e += LOCAL_SIZE)
    if (scores[e] < best) {  // strict, e ascending: ties keep the lowest
      best = scores[e];
      best_e = e;
    }
  s_score[lid] = best;
  s_end[lid] = best_e;
  reduce_lowest(lid);
  const float top = s_score[0];
  const uint top_e = s_end[0];
  // Every invocation has read slot 0 before it is overwritten below.
  barrier();
  const uint top_end = top_e == NO_END ? NO_END : end_at(top_e);
  float second = INF;
  uint second_e = NO_END;
  if (top_e != NO_END)
    for (uint e = lid; e < pc.ends; e += LOCAL_SIZE) {
      const uint j = end_at(e);
      const uint gap = j > top_end ? j - top_end : top_end - j;
      if (gap > pc.radius && scores[e] < second) {
        second = scores[e];
        second_e = e;
      }
    }
  s_score[lid] = second;
  s_end[lid] = second_e;
  reduce_lowest(lid);
  if (lid == 0u) {
    result[0] = top_end;
    result[1] = floatBitsToUint(top);
    result[2] = s_end[0] == NO_END ? NO_END : end_at(s_end[0]);
    result[3] = floatBitsToUint(s_score[0]);
    uint sad = 0u;
    if (top_e != NO_END) {
      const uint w = find_triple(pc.windows_at, pc.windows, 1u, top_e);
      const uint s = tables[pc.windows_at + 3u * w + 2u];
      // Row 0's position of entry top_end within its segment.
      sad = raw[tables[pc.segments_at + 3u * s + 1u] + (top_end - tables[pc.segments_at + 3u * s])];
    }
    result[4] = sad;
  }
}
