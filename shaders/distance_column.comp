// A distance column from a store's kernel output, on the device (SequenceSearch::push_sad_column,
// push_gist_column): one invocation per entry converts a stretch of one store chunk's values
// (uint SAD, or the bits of a float squared L2 distance) into distances in the search chunk's
// raw buffer, which the contrast enhancement then reads, and keeps the value itself beside it,
// from which newest_distances() converts the few entries the host asks for exactly as the host
// path does. SAD: float(sad) * scale (the host rounds sad * scale in double once: the two agree
// within one float rounding). L2: sqrt(max(0, squared)).
#version 450
layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint LOCAL_SIZE = 64;

layout(std430, binding = 0) readonly buffer Source { uint source[]; };  // one store chunk
layout(std430, binding = 1) writeonly buffer Raw { float raw[]; };       // one search chunk
layout(std430, binding = 2) writeonly buffer Kept { uint kept[]; };      // the values, as raw

layout(push_constant) uniform Push {
  uint group_base;    // workgroups dispatched before this one (dispatch chunking)
  uint count;         // entries converted
  uint source_first;  // source index of the first
  uint raw_first;     // raw index that receives it
  uint squared_l2;    // 0: SAD times scale; 1: the root of a squared L2 distance
  float scale;
} pc;

void main() {
  const uint t = (gl_WorkGroupID.x + pc.group_base) * LOCAL_SIZE + gl_LocalInvocationID.x;
  if (t >= pc.count) return;
  const uint value = source[pc.source_first + t];
  kept[pc.raw_first + t] = value;
  raw[pc.raw_first + t] =
      pc.squared_l2 != 0u ? sqrt(max(0.0, uintBitsToFloat(value))) : float(value) * pc.scale;
}
