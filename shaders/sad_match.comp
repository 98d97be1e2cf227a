// Batch SAD of one query against one chunk of stored templates: one invocation per template.
// Writes each template's (best SAD, offset) and, per workgroup, the best (SAD, index, offset)
// with ties to the lowest index, plus how many templates passed the sum prefilter. The host
// reduces the per-workgroup results over all workgroups and chunks.
#version 450
layout(local_size_x_id = 0) in;

layout(std430, binding = 0) readonly buffer Templates { uint templates_words[]; };
layout(std430, binding = 1) readonly buffer Sums { uint template_sums[]; };
layout(std430, binding = 2) readonly buffer Query { uint query_words[]; };
layout(std430, binding = 3) writeonly buffer PerTemplate { uvec2 per_template[]; };
layout(std430, binding = 4) writeonly buffer GroupBest { uvec4 group_best[]; };

layout(push_constant) uniform Push {
  uint group_base;          // workgroups dispatched before this one (dispatch chunking)
  uint count;               // templates in this chunk
  uint query_sum;           // sum of the query's pixels
  uint max_sum_difference;  // prefilter: skip when |query_sum - sum| > this (clamped to 32 bits)
} pc;

#include "sad_common.glsl"

shared uint s_sad[LOCAL_SIZE];
shared uint s_index[LOCAL_SIZE];
shared uint s_offset[LOCAL_SIZE];
shared uint s_read[LOCAL_SIZE];

void main() {
  const uint lid = gl_LocalInvocationID.x;
  const uint group = gl_WorkGroupID.x + pc.group_base;
  const uint t = group * LOCAL_SIZE + lid;

  uvec2 best = uvec2(NO_MATCH, 0u);
  uint read = 0u;
  if (t < pc.count) {
    const uint sum = template_sums[t];
    if (absdiff(sum, pc.query_sum) <= pc.max_sum_difference) {
      best = best_over_offsets(t * STRIDE_WORDS, 0u);
      read = 1u;
    }
    per_template[t] = best;
  }
  s_sad[lid] = best.x;
  s_index[lid] = best.x == NO_MATCH ? NO_MATCH : t;
  s_offset[lid] = best.y;
  s_read[lid] = read;
  // Make every invocation's shared-memory writes above visible to the reduction reads below.
  barrier();
  for (uint half_size = LOCAL_SIZE / 2u; half_size > 0u; half_size /= 2u) {
    if (lid < half_size) {
      const uint other = lid + half_size;
      const bool better = s_sad[other] < s_sad[lid] ||
                          (s_sad[other] == s_sad[lid] && s_index[other] < s_index[lid]);
      if (better) {
        s_sad[lid] = s_sad[other];
        s_index[lid] = s_index[other];
        s_offset[lid] = s_offset[other];
      }
      s_read[lid] += s_read[other];
    }
    // Make this level's shared-memory writes visible to the next level's reads.
    barrier();
  }
  if (lid == 0u) group_best[group] = uvec4(s_sad[0], s_index[0], s_offset[0], s_read[0]);
}
