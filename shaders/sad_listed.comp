// Best SAD of one query against listed templates of one chunk (SadTemplateStore::match_among on
// vulkan): one invocation per listed template. The list holds indices within the
// chunk; entries [first, first + count) of it are this dispatch's. Writes, for sad_reduce.comp,
// (best SAD, the entry's position in the list, lowest offset reaching it, 1 template read), or
// (NO_MATCH, position, 0, 0) where the sum prefilter skips the template (a SAD never reaches
// NO_MATCH: SadShape::validate bounds width * height).
#version 450
layout(local_size_x_id = 0) in;

layout(std430, binding = 0) readonly buffer Templates { uint templates_words[]; };
layout(std430, binding = 1) readonly buffer Sums { uint template_sums[]; };
layout(std430, binding = 2) readonly buffer Query { uint query_words[]; };
layout(std430, binding = 3) readonly buffer Listed { uint listed[]; };
layout(std430, binding = 4) writeonly buffer Best { uvec4 listed_best[]; };

layout(push_constant) uniform Push {
  uint group_base;          // workgroups dispatched before this one (dispatch chunking)
  uint first;               // this chunk's first entry in the list
  uint count;               // its entries
  uint query_sum;           // sum of the query's pixels
  uint max_sum_difference;  // prefilter: skip when |query_sum - sum| > this (clamped to 32 bits)
} pc;

#include "sad_common.glsl"

void main() {
  const uint i = (gl_WorkGroupID.x + pc.group_base) * LOCAL_SIZE + gl_LocalInvocationID.x;
  if (i >= pc.count) return;
  const uint t = listed[pc.first + i];
  uvec4 best = uvec4(NO_MATCH, pc.first + i, 0u, 0u);
  if (absdiff(template_sums[t], pc.query_sum) <= pc.max_sum_difference) {
    const uvec2 found = best_over_offsets(t * STRIDE_WORDS, 0u);
    best = uvec4(found.x, pc.first + i, found.y, 1u);
  }
  listed_best[pc.first + i] = best;
}
