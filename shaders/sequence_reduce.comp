// The best and second score of one chunk's search (sequence_search.comp's outputs), reduced on
// the device so that a frame reads back a few pairs, not a value per stored entry. One workgroup
// per chunk. Pass 0: the lowest (score, end) over the chunk's workgroup minima, into
// partials[chunk]. Pass 1: the best over every chunk's pass-0 pair (partials[0 .. chunks)), then
// the lowest (score, end) among this chunk's ends outside ±radius of that best, into
// partials[chunks + chunk]: workgroup minima where a workgroup's ends all lie outside the
// window, its scores one by one where they overlap it. (score, end) pairs compare by score,
// then end, so the result is the host's strict in-order scan (ties: lowest end) whatever the
// order of the reduction; a score of +infinity means none (the host maps its end to -1).
#version 450
layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint LOCAL_SIZE = 64;  // a power of two

layout(std430, binding = 0) readonly buffer Scores { float scores[]; };  // end - chunk_first
layout(std430, binding = 1) readonly buffer GroupBest { uvec2 group_best[]; };  // bits, end
layout(std430, binding = 2) buffer Partials { uvec2 partials[]; };  // 2 * chunks pairs

layout(push_constant) uniform Push {
  uint group_base;   // unused (one workgroup), kept for dispatch_sliced
  uint pass_index;   // 0: best; 1: second
  uint chunk;        // this chunk's index among the searched ones
  uint chunks;       // chunks searched
  uint groups;       // workgroup minima of this chunk (sequence_search.comp's groups)
  uint end_first;    // first candidate end of this chunk's dispatch
  uint count;        // its candidate ends
  uint chunk_first;  // first end of the chunk (scores[0])
  uint radius;       // uniqueness_radius
  uint local_size;   // sequence_search.comp's LOCAL_SIZE: ends per workgroup minimum
} pc;

const uint NO_END = 0xFFFFFFFFu;
const uint INFINITE = 0x7F800000u;

shared uvec2 s_best[LOCAL_SIZE];

// a before b: lower score, then lower end.
bool before(uvec2 a, uvec2 b) {
  const float sa = uintBitsToFloat(a.x), sb = uintBitsToFloat(b.x);
  return sa < sb || (sa == sb && a.y < b.y);
}

uvec2 lower(uvec2 a, uvec2 b) { return before(b, a) ? b : a; }

void main() {
  const uint lid = gl_LocalInvocationID.x;
  uvec2 best = uvec2(INFINITE, NO_END);
  if (pc.pass_index == 0u) {
    for (uint g = lid; g < pc.groups; g += LOCAL_SIZE) best = lower(best, group_best[g]);
  } else {
    uvec2 top = uvec2(INFINITE, NO_END);
    for (uint c = 0u; c < pc.chunks; ++c) top = lower(top, partials[c]);
    if (uintBitsToFloat(top.x) < uintBitsToFloat(INFINITE)) {
      // The window [top - radius, top + radius], clamped to uint.
      const uint lo_w = top.y > pc.radius ? top.y - pc.radius : 0u;
      const uint hi_w = top.y + min(pc.radius, NO_END - top.y);
      for (uint g = lid; g < pc.groups; g += LOCAL_SIZE) {
        const uint lo = pc.end_first + g * pc.local_size;
        const uint hi = min(pc.end_first + pc.count, lo + pc.local_size);  // ends [lo, hi)
        if (hi - 1u < lo_w || lo > hi_w) {
          best = lower(best, group_best[g]);
          continue;
        }
        for (uint j = lo; j < hi; ++j)
          if (j < lo_w || j > hi_w)
            best = lower(best, uvec2(floatBitsToUint(scores[j - pc.chunk_first]), j));
      }
    }
  }
  s_best[lid] = best;
  // Make every invocation's shared-memory write above visible to the reduction reads below.
  barrier();
  for (uint half_size = LOCAL_SIZE / 2u; half_size > 0u; half_size /= 2u) {
    if (lid < half_size) s_best[lid] = lower(s_best[lid], s_best[lid + half_size]);
    // Make this level's shared-memory writes visible to the next level's reads.
    barrier();
  }
  if (lid == 0u) partials[pc.pass_index * pc.chunks + pc.chunk] = s_best[0];
}
