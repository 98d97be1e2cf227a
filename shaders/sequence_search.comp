// Sequence search (sequence_search.hpp) over one chunk of candidate ends: one invocation per end,
// looping over the speeds and the L resident columns in the reference's order (k = 0 .. L-1,
// float sums). `precise` holds the compiler to that order: GLSL otherwise lets it reassociate
// or fuse the additions, and then a near-tie could go another way than on cpu. Which ends have a valid line for a speed is one interval, computed on the host,
// so the column loop has no tests and no early exit. Writes every score of the chunk and, per workgroup, the lowest (score, end) with
// ties to the lowest end, into device memory; sequence_reduce.comp reduces those over workgroups
// (engine/vulkan/sequence_search.cpp).
#version 450
layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint LOCAL_SIZE = 64;  // a power of two
layout(constant_id = 1) const uint LENGTH = 10;      // L
layout(constant_id = 2) const uint SPEEDS = 5;

// The chunk's ring: slot s holds entries chunk_base .. of one column at s * stride.
layout(std430, binding = 0) readonly buffer Ring { float ring[]; };
// offset(v, k) speed-major (SPEEDS * LENGTH), then the ring slot of each column k (LENGTH), then
// per speed the ends whose line is valid in every column: [begin, end) (2 * SPEEDS).
layout(std430, binding = 1) readonly buffer Lines { uint lines[]; };
layout(std430, binding = 2) writeonly buffer Scores { float scores[]; };  // end - chunk_first
layout(std430, binding = 3) writeonly buffer GroupBest { uvec2 group_best[]; };  // bits, end

layout(push_constant) uniform Push {
  uint group_base;   // workgroups dispatched before this one (dispatch chunking)
  uint end_first;    // first candidate end of this dispatch
  uint count;        // candidate ends
  uint chunk_first;  // first end of the chunk (scores[0])
  int chunk_base;    // column entry held at index 0 of each slot (chunk_first - halo)
  uint stride;       // floats per slot
} pc;

const uint NO_END = 0xFFFFFFFFu;

shared float s_score[LOCAL_SIZE];
shared uint s_end[LOCAL_SIZE];

void main() {
  const uint lid = gl_LocalInvocationID.x;
  const uint group = gl_WorkGroupID.x + pc.group_base;
  const uint t = group * LOCAL_SIZE + lid;

  float best = uintBitsToFloat(0x7F800000u);  // +infinity: no valid line
  uint end = NO_END;
  if (t < pc.count) {
    end = pc.end_first + t;
    // Where each column's slot starts, shifted so that index = base + entry.
    int base[LENGTH];
    for (uint k = 0u; k < LENGTH; ++k)
      base[k] = int(lines[SPEEDS * LENGTH + k] * pc.stride) - pc.chunk_base;
    const uint valid = SPEEDS * LENGTH + LENGTH;
    for (uint s = 0u; s < SPEEDS; ++s) {
      if (end < lines[valid + 2u * s] || end >= lines[valid + 2u * s + 1u]) continue;
      precise float sum = 0.0;
      for (uint k = 0u; k < LENGTH; ++k)
        sum += ring[uint(base[k] + int(end) - int(lines[s * LENGTH + k]))];
      if (sum < best) best = sum;
    }
    scores[end - pc.chunk_first] = best;
  }
  s_score[lid] = best;
  s_end[lid] = end;
  // Make every invocation's shared-memory writes above visible to the reduction reads below.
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
  if (lid == 0u) group_best[group] = uvec2(floatBitsToUint(s_score[0]), s_end[0]);
}
