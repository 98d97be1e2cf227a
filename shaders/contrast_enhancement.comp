// Contrast enhancement (sequence_search.hpp) of one chunk of a distance column: one invocation
// per entry, summing its window directly (2R + 1 reads, twice). Values are taken relative to the
// entry's own distance, so a common level costs no digits and a flat window sums to exactly 0
// (and gives e = 0); e = (d - m) / s is then -(shifted mean) / s. Writes into the chunk's slot
// of the resident ring (engine/vulkan/sequence_search.cpp describes the layout). Every value on
// the way is `precise`: the sums run w = lo .. hi in that order with no fused multiply-add, as
// written (GLSL otherwise may reorder them). Cost O(R) per entry, O(n * R) per column; R is
// bounded (SequenceSearchParams::kMaxEnhancementRadius).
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

void main() {
  const uint t = (gl_WorkGroupID.x + pc.group_base) * LOCAL_SIZE + gl_LocalInvocationID.x;
  if (t >= pc.count) return;
  const uint i = pc.out_first + t;
  const uint lo = i > pc.radius ? i - pc.radius : 0u;
  const uint hi = min(pc.n - 1u, i + pc.radius);
  const float center = raw[i - pc.raw_first];
  precise float sum = 0.0;
  for (uint w = lo; w <= hi; ++w) sum += raw[w - pc.raw_first] - center;
  const float count = float(hi - lo + 1u);
  precise const float shifted_mean = sum / count;
  precise float squares = 0.0;
  for (uint w = lo; w <= hi; ++w) {
    precise const float x = (raw[w - pc.raw_first] - center) - shifted_mean;
    squares += x * x;
  }
  precise const float spread = sqrt(squares / count);
  precise const float mean = center + shifted_mean;
  ring[pc.out_base + t] = spread <= 1e-12 * max(1.0, abs(mean)) ? 0.0 : -shifted_mean / spread;
}
