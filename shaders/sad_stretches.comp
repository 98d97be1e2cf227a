// Best SAD of queries against stretches of consecutive templates of one chunk: one invocation
// per template of the stretches. A stretch is (its first template within the chunk, its first
// output entry); the stretches of a dispatch are [first_stretch, first_stretch +
// stretch_count) and cover output entries [first_out, first_out + count) in order, so an
// invocation finds its stretch by a binary search on the output entries. The queries are a
// ring of packed images (query q, q = 0 the newest, in slot (ring_newest + ring_slots - q) mod
// ring_slots); query q's SADs go to row q of the output, out_stride entries a row. Writes the
// best SAD alone (4 bytes an entry; no offset), and only 8 bytes a stretch go up instead of 4 an
// entry. SadTemplateStore::min_sads on vulkan is one query in a ring of one; the windowed
// sequence search (window_sequence_search.cpp) the L query frames of a sequence, whose SADs stay
// on the device.
#version 450
layout(local_size_x_id = 0) in;

layout(std430, binding = 0) readonly buffer Templates { uint templates_words[]; };
layout(std430, binding = 1) readonly buffer Query { uint query_words[]; };
layout(std430, binding = 2) readonly buffer Stretches { uvec2 stretches[]; };
layout(std430, binding = 3) writeonly buffer Best { uint entry_best[]; };

layout(push_constant) uniform Push {
  uint group_base;     // workgroups dispatched before this one (dispatch chunking)
  uint first_stretch;  // this chunk's first stretch
  uint stretch_count;  // its stretches (>= 1)
  uint first_out;      // the output entry of its first stretch's first template
  uint count;          // its entries
  uint queries;        // queries compared (>= 1), each its own output row
  uint ring_slots;     // slots of the query ring (>= queries)
  uint ring_newest;    // slot of query 0
  uint out_stride;     // output entries per row
} pc;

#include "sad_common.glsl"

void main() {
  const uint i = (gl_WorkGroupID.x + pc.group_base) * LOCAL_SIZE + gl_LocalInvocationID.x;
  if (i >= pc.count) return;
  const uint out_entry = pc.first_out + i;
  // The last stretch starting at or before out_entry.
  uint lo = pc.first_stretch, hi = pc.first_stretch + pc.stretch_count - 1u;
  while (lo < hi) {
    const uint mid = (lo + hi + 1u) >> 1;
    if (stretches[mid].y <= out_entry)
      lo = mid;
    else
      hi = mid - 1u;
  }
  const uint t = stretches[lo].x + (out_entry - stretches[lo].y);
  for (uint q = 0u; q < pc.queries; ++q) {
    const uint slot = (pc.ring_newest + pc.ring_slots - q) % pc.ring_slots;
    entry_best[q * pc.out_stride + out_entry] =
        best_over_offsets(t * STRIDE_WORDS, slot * STRIDE_WORDS).x;
  }
}
