// Pose-cell step (engine/*/posecell_step.cpp): hand-computed single-cell results that pin the
// convolution convention (out[c] = sum_d w[d] * in[c - d], wrapped), normalisation, and every
// backend against the reference: cpu within 1e-12 (double, different summation order), vulkan
// within 1e-5 of the grid maximum (float).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "support/backend_fixture.hpp"
#include "vulkan_test_support.hpp"

namespace ratslam::engine {
namespace {

std::vector<double> random_kernel(int side, std::mt19937& rng) {  // not symmetric
  std::uniform_real_distribution<double> value(0.0, 1.0);
  std::vector<double> w(static_cast<std::size_t>(side) * side * side);
  for (double& v : w) v = value(rng) / w.size();
  return w;
}

PoseCellStepParams make_params(int n, int nth, std::vector<double> excite, int excite_dim,
                               std::vector<double> inhibit, int inhibit_dim, double g) {
  PoseCellStepParams p;
  p.dim_xy = n;
  p.dim_th = nth;
  p.excite_dim = excite_dim;
  p.inhibit_dim = inhibit_dim;
  p.excite_weights = std::move(excite);
  p.inhibit_weights = std::move(inhibit);
  p.global_inhibition = g;
  return p;
}

std::size_t cell(const PoseCellStepParams& p, int x, int y, int th) {
  return (static_cast<std::size_t>(th) * p.dim_xy + y) * p.dim_xy + x;
}

class PosecellStepTest : public test::BackendTest {
 protected:
  // Absolute tolerance against the reference for a grid whose largest value is `peak`.
  double tolerance(double peak) const { return is_vulkan() ? 1e-5 * peak : 1e-12; }

  void expect_agrees(std::vector<double> grid, const PoseCellStepParams& p, int steps) {
    std::vector<double> want = grid;
    for (int s = 0; s < steps; ++s) {
      reference_->posecell_step(want.data(), p);
      backend_->posecell_step(grid.data(), p);
      const double peak = *std::max_element(want.begin(), want.end());
      for (std::size_t i = 0; i < grid.size(); ++i)
        ASSERT_NEAR(grid[i], want[i], tolerance(peak)) << "cell " << i << ", step " << s;
      grid = want;  // each step from the same input, so float errors do not compound
    }
  }
};

// Excitation only (inhibition weight 0, no global inhibition), asymmetric kernel: one active
// cell must become the kernel centred on it, out[c0 + d] = w[d] / sum w, wrapping at the edge.
TEST_P(PosecellStepTest, SingleCellSpreadsAsTheKernelCentredOnIt) {
  std::mt19937 rng(1);
  const auto excite = random_kernel(3, rng);
  const auto p = make_params(6, 5, excite, 3, {0.0}, 1, 0.0);
  std::vector<double> grid(6 * 6 * 5, 0.0);
  grid[cell(p, 0, 3, 4)] = 1.0;  // on the x = 0 and th = 4 edges: wraps to x = 5, th = 0
  backend_->posecell_step(grid.data(), p);
  double total = 0.0;
  for (double w : excite) total += w;
  const double peak = *std::max_element(excite.begin(), excite.end()) / total;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const double w = excite[((dz + 1) * 3 + dy + 1) * 3 + dx + 1] / total;
        EXPECT_NEAR(grid[cell(p, (dx + 6) % 6, 3 + dy, (4 + dz) % 5)], w, tolerance(peak))
            << "d = (" << dx << ", " << dy << ", " << dz << ")";
      }
}

// Excite 3^3, inhibit 3^3, global inhibition: the difference of Gaussians at the centre and
// at a neighbour, summed by hand over the kernel entries that reach them.
TEST_P(PosecellStepTest, SingleCellGivesTheHandComputedDifferenceOfGaussians) {
  const auto we = gaussian_kernel_3d(3, 1.0), wi = gaussian_kernel_3d(3, 1.0);
  const double inhibit_scale = 0.5, g = 0.001;
  std::vector<double> wi_scaled = wi;
  for (double& v : wi_scaled) v *= inhibit_scale;
  const auto p = make_params(9, 9, we, 3, wi_scaled, 3, g);
  std::vector<double> grid(9 * 9 * 9, 0.0);
  grid[cell(p, 4, 4, 4)] = 1.0;
  backend_->posecell_step(grid.data(), p);

  auto w3 = [](const std::vector<double>& w, int dx, int dy, int dz) {  // 0 outside the cube
    if (std::abs(dx) > 1 || std::abs(dy) > 1 || std::abs(dz) > 1) return 0.0;
    return w[((dz + 1) * 3 + dy + 1) * 3 + dx + 1];
  };
  // excited(c0 + e) = we[e]; inhibition(c0 + e) = sum_d wi[d] * we[e - d].
  auto value = [&](int ex, int ey, int ez) {
    double inhibition = 0.0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          inhibition += w3(wi_scaled, dx, dy, dz) * w3(we, ex - dx, ey - dy, ez - dz);
    return std::max(w3(we, ex, ey, ez) - inhibition - g, 0.0);
  };
  double total = 0.0;
  for (int ez = -2; ez <= 2; ++ez)
    for (int ey = -2; ey <= 2; ++ey)
      for (int ex = -2; ex <= 2; ++ex) total += value(ex, ey, ez);
  const double centre = value(0, 0, 0) / total;
  EXPECT_NEAR(grid[cell(p, 4, 4, 4)], centre, tolerance(centre));
  EXPECT_NEAR(grid[cell(p, 5, 4, 4)], value(1, 0, 0) / total, tolerance(centre));
  EXPECT_NEAR(grid[cell(p, 3, 5, 3)], value(-1, 1, -1) / total, tolerance(centre));
}

TEST_P(PosecellStepTest, ResultSumsToOne) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  const auto p =
      make_params(10, 8, gaussian_kernel_3d(7, 1.0), 7, gaussian_kernel_3d(5, 2.0), 5, 0.00002);
  std::vector<double> grid(10 * 10 * 8);
  for (double& v : grid) v = value(rng) < 0.05 ? value(rng) : 0.0;
  backend_->posecell_step(grid.data(), p);
  double total = 0.0;
  for (double v : grid) total += v;
  EXPECT_NEAR(total, 1.0, is_vulkan() ? 1e-5 : 1e-12);
}

TEST_P(PosecellStepTest, MatchesReferenceOnRandomGridsAndKernels) {
  std::mt19937 rng(7767517);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  struct Case {
    int n, nth, excite, inhibit;
  };
  // Odd sizes, and grids smaller than the kernel (a kernel wraps onto itself).
  for (const Case c : {Case{7, 5, 3, 3}, Case{11, 13, 7, 5}, Case{3, 2, 7, 5}, Case{1, 1, 3, 1}}) {
    SCOPED_TRACE(testing::Message() << c.n << "x" << c.n << "x" << c.nth);
    const auto p = make_params(c.n, c.nth, random_kernel(c.excite, rng), c.excite,
                               random_kernel(c.inhibit, rng), c.inhibit, 0.0001);
    std::vector<double> grid(static_cast<std::size_t>(c.n) * c.n * c.nth);
    for (double& v : grid) v = value(rng) / grid.size();
    expect_agrees(grid, p, 2);
  }
}

TEST_P(PosecellStepTest, MatchesReferenceOnARealisticPacket) {
  const auto p =
      make_params(30, 36, gaussian_kernel_3d(7, 1.0), 7, gaussian_kernel_3d(5, 2.0), 5, 0.00002);
  std::vector<double> grid(30 * 30 * 36, 0.0);
  grid[cell(p, 29, 0, 35)] = 1.0;                // in a corner: the packet wraps on every axis
  auto cpu = create_backend(BackendKind::kCpu);  // grows the packet quickly, the same for all
  for (int s = 0; s < 6; ++s) cpu->posecell_step(grid.data(), p);
  expect_agrees(grid, p, 1);
}

TEST_P(PosecellStepTest, AllInhibitedGridStaysZero) {
  const auto p =
      make_params(5, 4, gaussian_kernel_3d(3, 1.0), 3, gaussian_kernel_3d(3, 1.0), 3, 10.0);
  std::vector<double> grid(5 * 5 * 4, 0.01);
  backend_->posecell_step(grid.data(), p);
  EXPECT_EQ(grid, std::vector<double>(grid.size(), 0.0));
  backend_->posecell_step(grid.data(), p);  // and an all-zero input
  EXPECT_EQ(grid, std::vector<double>(grid.size(), 0.0));
}

TEST_P(PosecellStepTest, RejectsBadParameters) {
  auto p = make_params(5, 4, gaussian_kernel_3d(3, 1.0), 3, gaussian_kernel_3d(3, 1.0), 3, 0.0);
  p.excite_dim = 4;
  std::vector<double> grid(5 * 5 * 4, 0.0);
  EXPECT_THROW(backend_->posecell_step(grid.data(), p), std::invalid_argument);
}

RATSLAM_INSTANTIATE_BACKEND_SUITE(PosecellStepTest);

// Vulkan moves only the grid's nonzero cells, as 8-byte (cell, value) pairs: up, the input's;
// down, a 4-byte count and the result's; the weights go up once, and again only when they change.
// Small workgroups and a 3-workgroup dispatch limit split the scatter and both passes.
TEST(PosecellStepVulkanTest, OnlyTheNonzeroCellsCrossTheBus) {
  test::ScopedEnv groups("RATSLAM_VULKAN_MAX_GROUPS", "3");
  test::ScopedEnv local("RATSLAM_VULKAN_LOCAL_SIZE", "4");
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  auto reference = create_backend(BackendKind::kReference);
  const PoseCellStepParams p =
      make_params(12, 9, gaussian_kernel_3d(5, 1.0), 5, gaussian_kernel_3d(3, 1.0), 3, 0.0002);
  std::vector<double> grid(static_cast<std::size_t>(12) * 12 * 9, 0.0);
  grid[cell(p, 11, 0, 4)] = 0.5;  // a packet across the x and y wrap
  grid[cell(p, 0, 0, 4)] = 0.3;
  grid[cell(p, 0, 1, 5)] = 0.2;
  const auto nonzero = [](const std::vector<double>& g) {
    return static_cast<std::uint64_t>(
        std::count_if(g.begin(), g.end(), [](double v) { return v != 0.0; }));
  };
  const std::uint64_t weights = (125 + 27) * sizeof(float);
  for (int step = 0; step < 3; ++step) {
    SCOPED_TRACE(step);
    std::vector<double> want = grid;
    reference->posecell_step(want.data(), p);
    const TransferCounters before = backend->transfers();
    const std::uint64_t in = nonzero(grid);
    backend->posecell_step(grid.data(), p);
    const TransferCounters after = backend->transfers();
    EXPECT_EQ(after.host_to_device_bytes - before.host_to_device_bytes,
              (step == 0 ? weights : 0) + 8 * in);
    EXPECT_EQ(after.device_to_host_bytes - before.device_to_host_bytes, 4 + 8 * nonzero(grid));
    const double peak = *std::max_element(want.begin(), want.end());
    for (std::size_t i = 0; i < grid.size(); ++i) ASSERT_NEAR(grid[i], want[i], 1e-5 * peak) << i;
    EXPECT_GT(nonzero(grid), in);               // the packet spreads ...
    EXPECT_LT(nonzero(grid), grid.size() / 4);  // ... and global inhibition bounds it
  }
  PoseCellStepParams wider = p;
  wider.excite_weights = gaussian_kernel_3d(5, 1.5);
  const TransferCounters before = backend->transfers();
  const std::uint64_t in = nonzero(grid);
  backend->posecell_step(grid.data(), wider);
  EXPECT_EQ(backend->transfers().host_to_device_bytes - before.host_to_device_bytes,
            weights + 8 * in);
  test::expect_validation_clean(*backend);
}

}  // namespace
}  // namespace ratslam::engine
