// Batch squared L2 distance of one float query against one chunk of stored vectors: one
// invocation per vector. Writes every distance and, per workgroup, the nearest (distance, index)
// with ties to the lowest index; the host reduces over workgroups and chunks.
#version 450
layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint LOCAL_SIZE = 64;  // a power of two
layout(constant_id = 1) const uint DIMENSION = 1;    // floats per vector

layout(std430, binding = 0) readonly buffer Vectors { float vectors[]; };
layout(std430, binding = 1) readonly buffer Query { float query[]; };
layout(std430, binding = 2) writeonly buffer Distances { float distances[]; };
layout(std430, binding = 3) writeonly buffer GroupBest { uvec2 group_best[]; };  // bits, index

layout(push_constant) uniform Push {
  uint group_base;  // workgroups dispatched before this one (dispatch chunking)
  uint count;       // vectors in this chunk
} pc;

const uint NO_INDEX = 0xFFFFFFFFu;

shared float s_distance[LOCAL_SIZE];
shared uint s_index[LOCAL_SIZE];

void main() {
  const uint lid = gl_LocalInvocationID.x;
  const uint group = gl_WorkGroupID.x + pc.group_base;
  const uint v = group * LOCAL_SIZE + lid;

  float distance = uintBitsToFloat(0x7F800000u);  // +infinity
  uint index = NO_INDEX;
  if (v < pc.count) {
    const uint base = v * DIMENSION;
    // Compensated (Kahan) sum: within a few ulp of the reference's double sum for any
    // dimension. `precise` keeps the compiler from reassociating it away.
    precise float sum = 0.0;
    precise float carry = 0.0;
    for (uint d = 0u; d < DIMENSION; ++d) {
      const float diff = vectors[base + d] - query[d];
      precise float term = diff * diff - carry;
      precise float next = sum + term;
      carry = (next - sum) - term;
      sum = next;
    }
    distances[v] = sum;
    distance = sum;
    index = v;
  }
  s_distance[lid] = distance;
  s_index[lid] = index;
  // Make every invocation's shared-memory writes above visible to the reduction reads below.
  barrier();
  for (uint half_size = LOCAL_SIZE / 2u; half_size > 0u; half_size /= 2u) {
    if (lid < half_size) {
      const uint other = lid + half_size;
      if (s_distance[other] < s_distance[lid] ||
          (s_distance[other] == s_distance[lid] && s_index[other] < s_index[lid])) {
        s_distance[lid] = s_distance[other];
        s_index[lid] = s_index[other];
      }
    }
    // Make this level's shared-memory writes visible to the next level's reads.
    barrier();
  }
  if (lid == 0u) group_best[group] = uvec2(floatBitsToUint(s_distance[0]), s_index[0]);
}
