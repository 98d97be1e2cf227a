// The best template of one chunk (sad_match.comp's per-workgroup bests), reduced on the device
// so that a frame reads back 16 bytes a chunk, not 8 a template. One workgroup per chunk (at
// least 64 wide: lavapipe ends a loop after 65,535 iterations):
// entries (SAD, index in the chunk, offset, templates read) compare by SAD, then index, so the
// result is the host's strict in-order scan (ties: lowest index) whatever the order of the
// reduction; the templates read are summed.
#version 450
layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint LOCAL_SIZE = 64;  // a power of two

layout(std430, binding = 0) readonly buffer GroupBest { uvec4 group_best[]; };
layout(std430, binding = 1) writeonly buffer ChunkBest { uvec4 chunk_best; };

layout(push_constant) uniform Push {
  uint group_base;  // unused (one workgroup), kept for dispatch_sliced
  uint groups;      // sad_match.comp's workgroups over this chunk
} pc;

shared uvec4 s_best[LOCAL_SIZE];

// The better of a and b; read counts add.
uvec4 lower(uvec4 a, uvec4 b) {
  const bool b_first = b.x < a.x || (b.x == a.x && b.y < a.y);
  const uvec4 best = b_first ? b : a;
  return uvec4(best.xyz, a.w + b.w);
}

void main() {
  const uint lid = gl_LocalInvocationID.x;
  uvec4 best = uvec4(0xFFFFFFFFu, 0xFFFFFFFFu, 0u, 0u);
  for (uint g = lid; g < pc.groups; g += LOCAL_SIZE) best = lower(best, group_best[g]);
  s_best[lid] = best;
  // Make every invocation's shared-memory write above visible to the reduction reads below.
  barrier();
  for (uint half_size = LOCAL_SIZE / 2u; half_size > 0u; half_size /= 2u) {
    if (lid < half_size) s_best[lid] = lower(s_best[lid], s_best[lid + half_size]);
    // Make this level's shared-memory writes visible to the next level's reads.
    barrier();
  }
  if (lid == 0u) chunk_best = s_best[0];
}
