// CPU pose-cell step. Same convention as the reference (out[c] = sum_d w[d] * in[c - d], every
// axis wrapping), computed as a scatter from the non-zero cells only (the activity packet is
// small), into a grid padded by side/2 cells on each side of every axis so the innermost loop
// is a contiguous, branch-free run of `side` doubles; a fold then adds the padding back onto
// the cells it wraps to. Only the order of additions differs from the reference (agreement
// within 1e-12 on grids normalised to sum 1).
#include <algorithm>

#include "cpu/cpu_kernels.hpp"

namespace ratslam::engine::cpu {
namespace {

int wrap(int i, int n) { return ((i % n) + n) % n; }

}  // namespace

void PoseCellStepper::spread(const double* in, const std::vector<double>& weights, int side,
                             double* out) {
  const int half = side / 2;
  const int px = n_ + side - 1;  // padded sides
  // padded_ is all zero between calls; only the box the scatter touched is folded and cleared.
  int lo[3] = {px, px, nth_ + side}, hi[3] = {-1, -1, -1};  // touched box: padded x, y, th
  // Cell (x, y, th) with kernel entry (kx, ky, kz) lands on padded (x+kx, y+ky, th+kz), which
  // is grid cell (x+kx-half, ...) = c + d: out[c + d] += w[d] * in[c].
  for (int th = 0; th < nth_; ++th)
    for (int y = 0; y < n_; ++y)
      for (int x = 0; x < n_; ++x) {
        const double v = in[(static_cast<std::size_t>(th) * n_ + y) * n_ + x];
        if (v == 0.0) continue;
        lo[0] = std::min(lo[0], x), hi[0] = std::max(hi[0], x);
        lo[1] = std::min(lo[1], y), hi[1] = std::max(hi[1], y);
        lo[2] = std::min(lo[2], th), hi[2] = std::max(hi[2], th);
        for (int kz = 0; kz < side; ++kz)
          for (int ky = 0; ky < side; ++ky) {
            double* row =
                padded_.data() + (static_cast<std::size_t>(th + kz) * px + y + ky) * px + x;
            const double* w = weights.data() + (static_cast<std::size_t>(kz) * side + ky) * side;
            for (int kx = 0; kx < side; ++kx) row[kx] += v * w[kx];
          }
      }
  std::fill(out, out + static_cast<std::size_t>(n_) * n_ * nth_, 0.0);
  if (hi[0] < 0) return;  // nothing active
  // Wrap tables for the padded coordinates p -> (p - half) mod n.
  wrap_xy_.resize(px);
  wrap_th_.resize(nth_ + side - 1);
  for (int p = 0; p < px; ++p) wrap_xy_[p] = wrap(p - half, n_);
  for (int p = 0; p < nth_ + side - 1; ++p) wrap_th_[p] = wrap(p - half, nth_);
  const int x_end = hi[0] + side;
  for (int p = lo[2]; p < hi[2] + side; ++p)
    for (int q = lo[1]; q < hi[1] + side; ++q) {
      double* dst = out + (static_cast<std::size_t>(wrap_th_[p]) * n_ + wrap_xy_[q]) * n_;
      double* src = padded_.data() + (static_cast<std::size_t>(p) * px + q) * px;
      for (int r = lo[0]; r < x_end; ++r) dst[wrap_xy_[r]] += src[r];
      std::fill(src + lo[0], src + x_end, 0.0);
    }
}

void PoseCellStepper::step(double* grid, const PoseCellStepParams& params) {
  params.validate();
  n_ = params.dim_xy;
  nth_ = params.dim_th;
  const int side = std::max(params.excite_dim, params.inhibit_dim);
  const std::size_t cells = static_cast<std::size_t>(n_) * n_ * nth_;
  const std::size_t padded =
      static_cast<std::size_t>(n_ + side - 1) * (n_ + side - 1) * (nth_ + side - 1);
  if (padded_.size() != padded) padded_.assign(padded, 0.0);
  excited_.resize(cells);
  inhibition_.resize(cells);

  spread(grid, params.excite_weights, params.excite_dim, excited_.data());
  spread(excited_.data(), params.inhibit_weights, params.inhibit_dim, inhibition_.data());
  double total = 0.0;
  for (std::size_t i = 0; i < cells; ++i) {
    grid[i] = std::max(excited_[i] - inhibition_[i] - params.global_inhibition, 0.0);
    total += grid[i];
  }
  if (total > 0.0)
    for (std::size_t i = 0; i < cells; ++i) grid[i] /= total;
}

}  // namespace ratslam::engine::cpu
