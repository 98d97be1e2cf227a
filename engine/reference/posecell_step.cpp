// Reference pose-cell step: dense double loops over the whole wrapped grid.
//
// Convolution convention (every backend): a kernel w of odd side k, indexed [dth][dy][dx] with
// d = index - k/2 in [-k/2, k/2], spreads each cell's activity onto its neighbours (a scatter):
//   out[c] = sum_d w[d] * in[c - d]   (all three axes wrap)
// so a single active cell at c0 becomes w centred on c0. Written here as the equivalent gather.
// The Gaussian kernels RatSLAM uses are symmetric, where scatter and gather coincide; this code
// is correct for any kernel.
#include <algorithm>
#include <vector>

#include "reference/reference_kernels.hpp"

namespace ratslam::engine::reference {
namespace {

int wrap(int i, int n) { return ((i % n) + n) % n; }

// out[c] = sum_d w[d] * in[c - d] over the wrapped dim_xy x dim_xy x dim_th grid.
std::vector<double> wrapped_spread(const std::vector<double>& in, const std::vector<double>& w,
                                   int side, int n, int nth) {
  const int half = side / 2;
  std::vector<double> out(in.size(), 0.0);
  for (int th = 0; th < nth; ++th)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        double sum = 0.0;
        for (int kz = 0; kz < side; ++kz)
          for (int ky = 0; ky < side; ++ky)
            for (int kx = 0; kx < side; ++kx) {
              const int sth = wrap(th - (kz - half), nth);
              const int sy = wrap(y - (ky - half), n);
              const int sx = wrap(x - (kx - half), n);
              sum += w[(static_cast<std::size_t>(kz) * side + ky) * side + kx] *
                     in[(static_cast<std::size_t>(sth) * n + sy) * n + sx];
            }
        out[(static_cast<std::size_t>(th) * n + y) * n + x] = sum;
      }
  return out;
}

}  // namespace

void posecell_step(double* grid, const PoseCellStepParams& params) {
  params.validate();
  const int n = params.dim_xy;
  const int nth = params.dim_th;
  const std::size_t cells = static_cast<std::size_t>(n) * n * nth;
  const std::vector<double> activity(grid, grid + cells);

  // Excite, then inhibit on the excited field.
  const std::vector<double> excited =
      wrapped_spread(activity, params.excite_weights, params.excite_dim, n, nth);
  const std::vector<double> inhibition =
      wrapped_spread(excited, params.inhibit_weights, params.inhibit_dim, n, nth);

  // Global inhibition clamped at zero, then normalise to sum 1 (an all-zero grid stays so).
  double total = 0.0;
  for (std::size_t i = 0; i < cells; ++i) {
    grid[i] = std::max(excited[i] - inhibition[i] - params.global_inhibition, 0.0);
    total += grid[i];
  }
  if (total > 0.0)
    for (std::size_t i = 0; i < cells; ++i) grid[i] /= total;
}

}  // namespace ratslam::engine::reference
