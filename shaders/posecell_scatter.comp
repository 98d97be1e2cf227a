// The pose-cell grid's upload: the host sends its nonzero cells as (cell, bits of value) pairs
// (a packet is a few hundred of the grid's cells) into a grid the command zeroed before; one
// invocation per pair. The cells are distinct, so the order of the writes does not matter.
#version 450
layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint LOCAL_SIZE = 64;

layout(std430, binding = 0) readonly buffer Entries { uvec2 entries[]; };
layout(std430, binding = 1) writeonly buffer Grid { float grid[]; };

layout(push_constant) uniform Push {
  uint group_base;  // workgroups dispatched before this one (dispatch chunking)
  uint count;       // pairs
} pc;

void main() {
  const uint i = (gl_WorkGroupID.x + pc.group_base) * LOCAL_SIZE + gl_LocalInvocationID.x;
  if (i >= pc.count) return;
  grid[entries[i].x] = uintBitsToFloat(entries[i].y);
}
