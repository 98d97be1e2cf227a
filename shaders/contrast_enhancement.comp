// Contrast enhancement (sequence_search.hpp) of one chunk of a distance column: one invocation
// per entry (enhancement_common.glsl: its window summed directly, `precise`). Writes into the
// chunk's slot of the resident ring (engine/vulkan/sequence_search.cpp describes the layout).
// Cost O(R) per entry, O(n * R) per column; R is bounded
// (SequenceSearchParams::kMaxEnhancementRadius).
#version 450
layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint LOCAL_SIZE = 64;

layout(std430, binding = 0) readonly buffer Raw { float raw[]; };     // entries raw_first ..
layout(std430, binding = 1) writeonly buffer Ring { float ring[]; };  // the chunk's L slots

layout(push_constant) uniform Push {
  uint group_base;  // workgroups dispatched before this one (dispatch chunking)
  uint n;           // entries in the column
  uint radius;      // R, at most n - 1 (a wider window is truncated to the same one)
  uint raw_first;   // column entry held in raw[0]
  uint out_first;   // first entry this dispatch enhances
  uint count;       // entries it enhances
  uint out_base;    // ring index that receives entry out_first
} pc;

float raw_distance(uint w) { return raw[w - pc.raw_first]; }

#include "enhancement_common.glsl"

void main() {
  const uint t = (gl_WorkGroupID.x + pc.group_base) * LOCAL_SIZE + gl_LocalInvocationID.x;
  if (t >= pc.count) return;
  const uint i = pc.out_first + t;
  const uint lo = i > pc.radius ? i - pc.radius : 0u;
  const uint hi = min(pc.n - 1u, i + pc.radius);
  ring[pc.out_base + t] = enhanced_entry(i, lo, hi);
}
