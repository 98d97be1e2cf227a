// One pass of the pose-cell step: a dense wrapped 3-D convolution, one invocation per cell.
// Grid layout [th][y][x] (index x + DIM_XY * (y + DIM_XY * th)), every axis wraps; weights
// [dth][dy][dx] with side KERNEL_DIM, centred (r = KERNEL_DIM / 2).
//
// The reference scatters: every cell c adds W[d] * A[c] into cell c + (d - r). As a gather that
// is  conv[c] = sum_d W[d] * A[c - (d - r)], which is what this shader computes.
//   PASS 0 (excite):  out_words[c] = bits of conv[c]   (the dense excited grid, device memory)
//   PASS 1 (inhibit): v = max(A[c] - conv[c] - global_inhibition, 0); a cell with v > 0 takes a
//                     slot from `nonzero` and writes (c, bits of v) there: the packet is a few
//                     hundred of the grid's cells, so the host reads back only those (in any
//                     order: it scatters them into a zeroed grid before it sums them).
// The sum and the normalisation run on the host after readback.
#version 450
layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint LOCAL_SIZE = 64;
layout(constant_id = 1) const int DIM_XY = 1;
layout(constant_id = 2) const int DIM_TH = 1;
layout(constant_id = 3) const int KERNEL_DIM = 1;  // odd
layout(constant_id = 4) const uint PASS = 0;

layout(std430, binding = 0) readonly buffer In { float activity[]; };
layout(std430, binding = 1) readonly buffer Weights { float weights[]; };
layout(std430, binding = 2) writeonly buffer Out { uint out_words[]; };
layout(std430, binding = 3) buffer Counter { uint nonzero; };

layout(push_constant) uniform Push {
  uint group_base;  // workgroups dispatched before this one (dispatch chunking)
  float global_inhibition;
} pc;

int wrap(int i, int n) { return ((i % n) + n) % n; }

void main() {
  const uint cell = (gl_WorkGroupID.x + pc.group_base) * LOCAL_SIZE + gl_LocalInvocationID.x;
  if (cell >= uint(DIM_XY * DIM_XY * DIM_TH)) return;
  const int x = int(cell) % DIM_XY;
  const int y = (int(cell) / DIM_XY) % DIM_XY;
  const int th = int(cell) / (DIM_XY * DIM_XY);
  const int r = KERNEL_DIM / 2;

  float conv = 0.0;
  for (int dth = 0; dth < KERNEL_DIM; ++dth) {
    const int sth = wrap(th - (dth - r), DIM_TH);
    for (int dy = 0; dy < KERNEL_DIM; ++dy) {
      const int sy = wrap(y - (dy - r), DIM_XY);
      for (int dx = 0; dx < KERNEL_DIM; ++dx) {
        const int sx = wrap(x - (dx - r), DIM_XY);
        conv += weights[dx + KERNEL_DIM * (dy + KERNEL_DIM * dth)] *
                activity[sx + DIM_XY * (sy + DIM_XY * sth)];
      }
    }
  }
  if (PASS == 0u) {
    out_words[cell] = floatBitsToUint(conv);
    return;
  }
  const float v = max(activity[cell] - conv - pc.global_inhibition, 0.0);
  if (v > 0.0) {
    const uint slot = atomicAdd(nonzero, 1u);
    out_words[2u * slot] = cell;
    out_words[2u * slot + 1u] = floatBitsToUint(v);
  }
}
