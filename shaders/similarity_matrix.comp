// Dense similarity matrix: best SAD over all offsets of each of a batch of queries (y) against
// each template of one chunk (x). out[q * count + t]; no prefilter.
#version 450
layout(local_size_x_id = 0) in;

layout(std430, binding = 0) readonly buffer Templates { uint templates_words[]; };
layout(std430, binding = 1) readonly buffer Queries { uint query_words[]; };
layout(std430, binding = 2) writeonly buffer Out { uint best_sad[]; };

layout(push_constant) uniform Push {
  uint group_base;  // workgroups along x dispatched before this one (dispatch chunking)
  uint count;       // templates in this chunk
} pc;

#include "sad_common.glsl"

void main() {
  const uint t = (gl_WorkGroupID.x + pc.group_base) * LOCAL_SIZE + gl_LocalInvocationID.x;
  const uint q = gl_WorkGroupID.y;
  if (t >= pc.count) return;
  best_sad[q * pc.count + t] = best_over_offsets(t * STRIDE_WORDS, q * STRIDE_WORDS).x;
}
