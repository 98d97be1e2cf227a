#include "slam/pose_cell_network.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/parameter_check.hpp"
#include "support/expect_error.hpp"

namespace ratslam {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kCellRad = kTwoPi / 36.0;  // one heading cell with the default 36 layers

PoseCellParams defaults() { return PoseCellParams{}; }

int idx(const PoseCellParams& p, int x, int y, int th) {
  return x + p.pc_dim_xy * (y + p.pc_dim_xy * th);
}

void set_single(PoseCellNetwork& net, int x, int y, int th, double v = 1.0) {
  auto& a = net.mutable_activity();
  std::fill(a.begin(), a.end(), 0.0);
  a[idx(net.params(), x, y, th)] = v;
}

double ring_diff(double a, double b, double n) {
  const double d = std::fmod(std::abs(a - b), n);
  return std::min(d, n - d);
}

// Hand-computed circular mean of two adjacent cells (OpenRatSLAM's 1-based angles).
double two_cell_mean(int i, double wi, double wj, int n) {
  const double a = kTwoPi / n;
  double m = std::atan2(wi * std::sin((i + 1) * a) + wj * std::sin((i + 2) * a),
                        wi * std::cos((i + 1) * a) + wj * std::cos((i + 2) * a)) *
                 n / kTwoPi -
             1.0;
  while (m < 0) m += n;
  return m;
}

// ---- parameters -------------------------------------------------------------------------

TEST(PoseCellParams, DefaultsAreValid) { EXPECT_NO_THROW(defaults().validate()); }

TEST(PoseCellParams, RejectsOutOfRangeValuesNamingTheKey) {
  PoseCellParams p;
  p.pc_dim_xy = 0;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "pc_dim_xy");
  p = defaults();
  p.pc_dim_th = -1;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "pc_dim_th");
  p = defaults();
  p.pc_w_e_dim = 6;  // even
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "pc_w_e_dim");
  p = defaults();
  p.pc_dim_xy = 5;  // excitation cube (7) larger than the grid
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "pc_w_e_dim");
  p = defaults();
  p.pc_w_i_dim = 0;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "pc_w_i_dim");
  p = defaults();
  p.pc_w_e_var = 0.0;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "pc_w_e_var");
  p = defaults();
  p.pc_w_i_var = NAN;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "pc_w_i_var");
  p = defaults();
  p.pc_global_inhib = -1e-9;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "pc_global_inhib");
  p = defaults();
  p.pc_cell_x_size = 0.0;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "pc_cell_x_size");
  p = defaults();
  p.pc_vt_inject_energy = INFINITY;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "pc_vt_inject_energy");
  p = defaults();
  p.pc_vt_restore = -0.1;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "pc_vt_restore");
  p = defaults();
  p.vt_active_decay = NAN;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "vt_active_decay");
  p = defaults();
  p.exp_delta_pc_threshold = 0.0;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "exp_delta_pc_threshold");
  p = defaults();
  p.pc_dim_th = 0;
  EXPECT_THROW(PoseCellNetwork{p}, ParameterError);  // the constructor validates
}

// ---- construction and kernels -----------------------------------------------------------

TEST(PoseCellNetwork, StartsWithOneCellAtTheCentre) {
  PoseCellNetwork net(defaults());
  const auto& a = net.activity();
  ASSERT_EQ(a.size(), 21u * 21u * 36u);
  EXPECT_DOUBLE_EQ(std::accumulate(a.begin(), a.end(), 0.0), 1.0);
  EXPECT_EQ(a[idx(net.params(), 10, 10, 18)], 1.0);
  EXPECT_EQ(net.best().x, 10.0);
  EXPECT_EQ(net.best().y, 10.0);
  EXPECT_EQ(net.best().th, 18.0);

  PoseCellParams even;
  even.pc_dim_xy = 30;
  even.pc_dim_th = 35;
  PoseCellNetwork net2(even);
  EXPECT_EQ(net2.activity()[idx(even, 15, 15, 17)], 1.0);
  EXPECT_EQ(net2.best().th, 17.0);
}

TEST(PoseCellNetwork, KernelsAreNormalisedGaussians) {
  PoseCellNetwork net(defaults());
  const auto& we = net.excite_weights();
  const auto& wi = net.inhibit_weights();
  ASSERT_EQ(we.size(), 343u);
  ASSERT_EQ(wi.size(), 125u);
  EXPECT_NEAR(std::accumulate(we.begin(), we.end(), 0.0), 1.0, 1e-12);
  EXPECT_NEAR(std::accumulate(wi.begin(), wi.end(), 0.0), 1.0, 1e-12);
  // Separable: the 3-D normaliser is the cube of the 1-D one.
  double ze = 0, zi = 0;
  for (int d = -3; d <= 3; ++d) ze += std::exp(-d * d / 2.0);
  for (int d = -2; d <= 2; ++d) zi += std::exp(-d * d / 8.0);
  const double ze3 = ze * ze * ze, zi3 = zi * zi * zi;
  EXPECT_NEAR(we[3 + 7 * (3 + 7 * 3)], 1.0 / ze3, 1e-15);                    // centre
  EXPECT_NEAR(we[4 + 7 * (3 + 7 * 3)], std::exp(-0.5) / ze3, 1e-15);         // one cell in x
  EXPECT_NEAR(we[0 + 7 * (0 + 7 * 0)], std::exp(-13.5) / ze3, 1e-18);        // corner, |d|^2 = 27
  EXPECT_NEAR(wi[2 + 5 * (2 + 5 * 2)], 1.0 / zi3, 1e-15);                    // centre
  EXPECT_NEAR(wi[4 + 5 * (4 + 5 * 4)], std::exp(-12.0 / 8.0) / zi3, 1e-15);  // corner
}

// ---- attractor dynamics -----------------------------------------------------------------

// One step from a single cell, by hand: both kernels are separable, so the excited field is
// e(dx)e(dy)e(dz) and its inhibition c(dx)c(dy)c(dz) with c = e * i (1-D convolution).
TEST(PoseCellNetwork, AttractorStepFromOneCellIsTheHandComputedDoG) {
  const PoseCellParams p = defaults();
  PoseCellNetwork net(p);
  net.attractor_step();

  double ze = 0, zi = 0;
  for (int d = -3; d <= 3; ++d) ze += std::exp(-d * d / 2.0);
  for (int d = -2; d <= 2; ++d) zi += std::exp(-d * d / 8.0);
  auto e = [&](int d) { return std::abs(d) <= 3 ? std::exp(-d * d / 2.0) / ze : 0.0; };
  auto i1 = [&](int d) { return std::abs(d) <= 2 ? std::exp(-d * d / 8.0) / zi : 0.0; };
  auto c = [&](int d) {
    double s = 0;
    for (int u = -3; u <= 3; ++u) s += e(u) * i1(d - u);
    return s;
  };
  std::vector<double> expected(net.activity().size(), 0.0);
  double total = 0;
  for (int dz = -5; dz <= 5; ++dz)
    for (int dy = -5; dy <= 5; ++dy)
      for (int dx = -5; dx <= 5; ++dx) {
        double v = e(dx) * e(dy) * e(dz) - c(dx) * c(dy) * c(dz);
        v = v >= p.pc_global_inhib ? v - p.pc_global_inhib : 0.0;
        expected[idx(p, 10 + dx, 10 + dy, 18 + dz)] = v;
        total += v;
      }
  ASSERT_GT(total, 0.0);
  for (std::size_t k = 0; k < expected.size(); ++k)
    ASSERT_NEAR(net.activity()[k], expected[k] / total, 1e-14) << "cell " << k;

  // The centre/neighbour ratio of the difference of Gaussians.
  const auto& a = net.activity();
  const double ratio = (e(0) * e(0) * e(0) - c(0) * c(0) * c(0) - p.pc_global_inhib) /
                       (e(1) * e(0) * e(0) - c(1) * c(0) * c(0) - p.pc_global_inhib);
  EXPECT_NEAR(a[idx(p, 10, 10, 18)] / a[idx(p, 11, 10, 18)], ratio, 1e-10);
  EXPECT_EQ(a[idx(p, 11, 10, 18)], a[idx(p, 9, 10, 18)]);
  EXPECT_EQ(a[idx(p, 10, 11, 18)], a[idx(p, 10, 9, 18)]);
  EXPECT_DOUBLE_EQ(a[idx(p, 11, 10, 18)], a[idx(p, 10, 10, 19)]);
  EXPECT_NEAR(std::accumulate(a.begin(), a.end(), 0.0), 1.0, 1e-12);

  net.find_best();
  EXPECT_NEAR(net.best().x, 10.0, 1e-9);
  EXPECT_NEAR(net.best().y, 10.0, 1e-9);
  EXPECT_NEAR(net.best().th, 18.0, 1e-9);
}

TEST(PoseCellNetwork, StationaryPacketStaysCentredOverManySteps) {
  PoseCellNetwork net(defaults());
  for (int s = 0; s < 50; ++s) net.on_odometry(0.0, 0.0, 0.1);
  EXPECT_NEAR(net.best().x, 10.0, 1e-9);
  EXPECT_NEAR(net.best().y, 10.0, 1e-9);
  EXPECT_NEAR(net.best().th, 18.0, 1e-9);
  const auto& a = net.activity();
  EXPECT_NEAR(std::accumulate(a.begin(), a.end(), 0.0), 1.0, 1e-12);
  for (double v : a) ASSERT_GE(v, 0.0);
}

TEST(PoseCellNetwork, AttractorStepWrapsAroundEveryAxis) {
  const PoseCellParams p = defaults();
  PoseCellNetwork centre(p), corner(p);
  set_single(corner, 0, 0, 0);
  centre.attractor_step();
  corner.attractor_step();
  for (int th = 0; th < 36; ++th)
    for (int y = 0; y < 21; ++y)
      for (int x = 0; x < 21; ++x)
        ASSERT_NEAR(corner.activity()[idx(p, x, y, th)],
                    centre.activity()[idx(p, (x + 10) % 21, (y + 10) % 21, (th + 18) % 36)], 1e-15);
  corner.find_best();
  EXPECT_LT(ring_diff(corner.best().x, 0.0, 21), 1e-9);
  EXPECT_LT(ring_diff(corner.best().y, 0.0, 21), 1e-9);
  EXPECT_LT(ring_diff(corner.best().th, 0.0, 36), 1e-9);
}

TEST(PoseCellNetwork, AllInhibitedResetsToTheBestCell) {
  PoseCellParams p;
  p.pc_global_inhib = 1.0;  // more than any cell holds: nothing survives
  PoseCellNetwork net(p);
  set_single(net, 3, 4, 5);
  net.find_best();
  net.attractor_step();
  const auto& a = net.activity();
  EXPECT_EQ(std::accumulate(a.begin(), a.end(), 0.0), 1.0);
  EXPECT_EQ(a[idx(p, 3, 4, 5)], 1.0);
}

// ---- path integration -------------------------------------------------------------------

TEST(PoseCellNetwork, QuarterCellAtHeadingZeroMovesPlusY) {
  const PoseCellParams p = defaults();
  PoseCellNetwork net(p);
  set_single(net, 10, 10, 0);
  net.path_integrate(0.25, 0.0, 1.0);
  const auto& a = net.activity();
  EXPECT_NEAR(a[idx(p, 10, 10, 0)], 0.75, 1e-15);
  EXPECT_NEAR(a[idx(p, 10, 11, 0)], 0.25, 1e-15);
  EXPECT_NEAR(std::accumulate(a.begin(), a.end(), 0.0), 1.0, 1e-15);
  net.find_best();
  EXPECT_NEAR(net.best().y, two_cell_mean(10, 0.75, 0.25, 21), 1e-12);
  EXPECT_NEAR(net.best().y, 10.25, 0.01);  // the circular mean is only close to linear
  EXPECT_NEAR(net.best().x, 10.0, 1e-12);
  EXPECT_LT(ring_diff(net.best().th, 0.0, 36), 1e-12);
}

TEST(PoseCellNetwork, HeadingLayersMoveAlongTheirDirection) {
  const PoseCellParams p = defaults();
  struct Case {
    int layer;
    int to_x, to_y;  // where the quarter cell lands
  };
  // Layer 9 is 90 deg (+x), 18 is 180 deg (-y), 27 is 270 deg (-x).
  for (const Case& c : {Case{9, 11, 10}, Case{18, 10, 9}, Case{27, 9, 10}}) {
    PoseCellNetwork net(p);
    set_single(net, 10, 10, c.layer);
    net.path_integrate(0.5, 0.0, 0.5);  // 0.25 m, 1 m cells
    EXPECT_NEAR(net.activity()[idx(p, 10, 10, c.layer)], 0.75, 1e-15) << c.layer;
    EXPECT_NEAR(net.activity()[idx(p, c.to_x, c.to_y, c.layer)], 0.25, 1e-15) << c.layer;
  }
  // Backwards at heading zero moves -y.
  PoseCellNetwork back(p);
  set_single(back, 10, 10, 0);
  back.path_integrate(-0.25, 0.0, 1.0);
  EXPECT_NEAR(back.activity()[idx(p, 10, 9, 0)], 0.25, 1e-15);
  // 30 deg, 2 m cells: 0.5 m = 0.25 cell, split (0.25 sin 30, 0.25 cos 30) over four cells.
  PoseCellParams p2 = p;
  p2.pc_cell_x_size = 2.0;
  PoseCellNetwork oblique(p2);
  set_single(oblique, 10, 10, 3);
  oblique.path_integrate(0.5, 0.0, 1.0);
  const double ax = 0.125, ay = 0.25 * std::cos(M_PI / 6);
  const auto& a = oblique.activity();
  EXPECT_NEAR(a[idx(p2, 10, 10, 3)], (1 - ax) * (1 - ay), 1e-15);
  EXPECT_NEAR(a[idx(p2, 11, 10, 3)], ax * (1 - ay), 1e-15);
  EXPECT_NEAR(a[idx(p2, 10, 11, 3)], (1 - ax) * ay, 1e-15);
  EXPECT_NEAR(a[idx(p2, 11, 11, 3)], ax * ay, 1e-15);
}

TEST(PoseCellNetwork, TranslationWrapsAtTheEdges) {
  const PoseCellParams p = defaults();
  PoseCellNetwork net(p);
  auto& a = net.mutable_activity();
  std::fill(a.begin(), a.end(), 0.0);
  a[idx(p, 20, 10, 9)] = 0.5;  // +x, at the last column
  a[idx(p, 10, 0, 18)] = 0.5;  // -y, at the first row
  net.path_integrate(0.5, 0.0, 1.0);
  EXPECT_NEAR(net.activity()[idx(p, 0, 10, 9)], 0.25, 1e-15);
  EXPECT_NEAR(net.activity()[idx(p, 20, 10, 9)], 0.25, 1e-15);
  EXPECT_NEAR(net.activity()[idx(p, 10, 20, 18)], 0.25, 1e-15);
  EXPECT_NEAR(net.activity()[idx(p, 10, 0, 18)], 0.25, 1e-15);
}

// OpenRatSLAM's procedure, written out independently: rotate the plane q quarter turns
// counter-clockwise, shift it by a = v cos(th') along y and b = v sin(th') along x with wrapped
// bilinear weights, rotate back. The network's direct shift must reproduce it on every layer.
std::vector<double> reference_translate(const std::vector<double>& cells, int n, int nth,
                                        double v) {
  std::vector<double> out(cells.size());
  const double add = v < 0 ? M_PI : 0.0;
  v = std::abs(v);
  auto rot = [n](const std::vector<double>& in, int q) {  // (x, y) -> (n-1-y, x), q times
    std::vector<double> cur = in, next(in.size());
    for (int r = 0; r < ((q % 4) + 4) % 4; ++r) {
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) next[(n - 1 - y) + n * x] = cur[x + n * y];
      cur.swap(next);
    }
    return cur;
  };
  for (int k = 0; k < nth; ++k) {
    std::vector<double> plane(cells.begin() + k * n * n, cells.begin() + (k + 1) * n * n);
    const double dir = k * kTwoPi / nth + add;
    const int q = static_cast<int>(std::floor(dir * 2 / M_PI));
    const double t = dir - q * M_PI / 2;
    const double a = v * std::cos(t), b = v * std::sin(t);
    plane = rot(plane, q);
    std::vector<double> shifted(n * n);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const int xm = (x + n - 1) % n, ym = (y + n - 1) % n;
        shifted[x + n * y] = (1 - a) * (1 - b) * plane[x + n * y] +
                             (1 - a) * b * plane[xm + n * y] + a * (1 - b) * plane[x + n * ym] +
                             a * b * plane[xm + n * ym];
      }
    shifted = rot(shifted, 4 - q);
    std::copy(shifted.begin(), shifted.end(), out.begin() + k * n * n);
  }
  return out;
}

TEST(PoseCellNetwork, DirectShiftMatchesTheReferenceRotateShiftUnrotate) {
  for (int n : {21, 30}) {
    for (double v : {0.37, -0.61, 0.999}) {
      PoseCellParams p;
      p.pc_dim_xy = n;
      PoseCellNetwork net(p);
      std::mt19937 rng(n);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (double& c : net.mutable_activity()) c = u(rng);
      const auto expected = reference_translate(net.activity(), n, 36, v);
      net.path_integrate(v, 0.0, 1.0);
      for (std::size_t k = 0; k < expected.size(); ++k)
        ASSERT_NEAR(net.activity()[k], expected[k], 1e-12) << "n=" << n << " v=" << v;
    }
  }
}

TEST(PoseCellNetwork, OneCellOrMoreIsSplitIntoSubSteps) {
  const PoseCellParams p = defaults();
  PoseCellNetwork once(p), repeated(p);
  for (int s = 0; s < 3; ++s) {
    once.attractor_step();
    repeated.attractor_step();
  }
  once.path_integrate(2.5, 0.0, 1.0);  // 2.5 cells -> 3 steps of 5/6 cell
  for (int s = 0; s < 3; ++s) repeated.path_integrate(2.5 / 3.0, 0.0, 1.0);
  double total = 0;
  for (std::size_t k = 0; k < once.activity().size(); ++k) {
    ASSERT_NEAR(once.activity()[k], repeated.activity()[k], 1e-15);
    ASSERT_GE(once.activity()[k], 0.0);
    total += once.activity()[k];
  }
  EXPECT_NEAR(total, 1.0, 1e-12);

  // Exactly one cell is two half steps, not one full-weight shift.
  PoseCellNetwork one(p);
  set_single(one, 10, 10, 0);
  one.path_integrate(1.0, 0.0, 1.0);
  EXPECT_NEAR(one.activity()[idx(p, 10, 10, 0)], 0.25, 1e-15);
  EXPECT_NEAR(one.activity()[idx(p, 10, 11, 0)], 0.5, 1e-15);
  EXPECT_NEAR(one.activity()[idx(p, 10, 12, 0)], 0.25, 1e-15);
}

TEST(PoseCellNetwork, RotationShiftsHeadingByFractionalCells) {
  const PoseCellParams p = defaults();
  struct Case {
    double cells;
    int lo_layer, hi_layer;
    double lo_w, hi_w;
  };
  for (const Case& c :
       {Case{0.5, 18, 19, 0.5, 0.5}, Case{-0.5, 18, 17, 0.5, 0.5}, Case{1.5, 19, 20, 0.5, 0.5},
        Case{0.25, 18, 19, 0.75, 0.25}, Case{-1.25, 17, 16, 0.75, 0.25}}) {
    PoseCellNetwork net(p);
    net.path_integrate(0.0, c.cells * kCellRad / 0.5, 0.5);
    EXPECT_NEAR(net.activity()[idx(p, 10, 10, c.lo_layer)], c.lo_w, 1e-12) << c.cells;
    EXPECT_NEAR(net.activity()[idx(p, 10, 10, c.hi_layer)], c.hi_w, 1e-12) << c.cells;
  }
  // A whole number of cells moves everything; and the heading axis wraps.
  PoseCellNetwork whole(p);
  whole.path_integrate(0.0, 2 * kCellRad, 1.0);
  EXPECT_NEAR(whole.activity()[idx(p, 10, 10, 20)], 1.0, 1e-12);
  PoseCellNetwork wrap(p);
  set_single(wrap, 10, 10, 35);
  wrap.path_integrate(0.0, 0.5 * kCellRad, 1.0);
  EXPECT_NEAR(wrap.activity()[idx(p, 10, 10, 35)], 0.5, 1e-12);
  EXPECT_NEAR(wrap.activity()[idx(p, 10, 10, 0)], 0.5, 1e-12);
  PoseCellNetwork wrap_back(p);
  set_single(wrap_back, 10, 10, 0);
  wrap_back.path_integrate(0.0, -(36 + 1) * kCellRad, 1.0);  // more than a full turn
  EXPECT_NEAR(wrap_back.activity()[idx(p, 10, 10, 35)], 1.0, 1e-9);
}

TEST(PoseCellNetwork, MovingPacketTracksTheHeadingOfItsLayers) {
  // Centred on layer 18 (180 deg) the packet moves -y; its layers 17 and 19 move +-x equally.
  PoseCellNetwork net(defaults());
  for (int s = 0; s < 5; ++s) net.on_odometry(0.0, 0.0, 0.1);
  for (int s = 0; s < 20; ++s) net.on_odometry(2.5, 0.0, 0.1);  // 0.25 cell per step
  EXPECT_NEAR(net.best().x, 10.0, 1e-6);
  // Commanded 5 cells; the packet spreads over neighbouring headings (cos < 1 there) and the
  // attractor drags, so it covers a little less.
  EXPECT_GT(net.best().y, 5.0);
  EXPECT_LT(net.best().y, 5.6);
  EXPECT_NEAR(net.best().th, 18.0, 1e-6);
}

TEST(PoseCellNetwork, OdometryInputsAreValidated) {
  PoseCellNetwork net(defaults());
  const auto before = net.activity();
  EXPECT_THROW(net.on_odometry(NAN, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(net.on_odometry(0.0, INFINITY, 0.1), std::invalid_argument);
  EXPECT_THROW(net.on_odometry(0.0, 0.0, NAN), std::invalid_argument);
  EXPECT_THROW(net.on_odometry(0.0, 0.0, -0.1), std::invalid_argument);
  EXPECT_THROW(net.on_odometry(1e4, 0.0, 1.0), std::invalid_argument);  // 10^4 cells
  EXPECT_THROW(net.path_integrate(0.0, 0.0, -1.0), std::invalid_argument);
  EXPECT_EQ(net.activity(), before);                // a rejected step leaves the grid alone
  EXPECT_NO_THROW(net.on_odometry(1.0, 0.1, 0.0));  // dt = 0 is allowed
}

TEST(PoseCellNetwork, StepOnTheLargestDefaultGridIsFast) {
  PoseCellParams p;
  p.pc_dim_xy = 30;
  PoseCellNetwork net(p);
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < 100; ++s) net.on_odometry(1.0, 0.05, 0.1);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
#ifdef NDEBUG
  // About 1.5 ms a step optimised; a dense 468-MAC-per-cell step would take ten times as long.
  EXPECT_LT(seconds, 0.5);
#else
  (void)seconds;  // unoptimised builds only check that it runs
#endif
}

// ---- view injection ---------------------------------------------------------------------

double energy_at(double decay, double inject = 0.15) {
  return inject * (30.0 - std::exp(1.2 * decay)) / 30.0;
}

void add_new_views(PoseCellNetwork& net, int count) {
  for (int i = 0; i < count; ++i) net.on_view(i, true, 0.0);
}

TEST(PoseCellNetwork, NewestTenViewsDoNotInject) {
  const PoseCellParams p = defaults();
  PoseCellNetwork net(p);
  add_new_views(net, 10);
  const auto before = net.activity();
  net.on_view(0, false, 0.0);  // 0 < 10 - 10 is false: no injection with ten templates
  EXPECT_EQ(net.activity(), before);
  net.on_view(10, true, 0.0);
  net.on_view(1, false, 0.0);  // 1 < 11 - 10 is false
  EXPECT_EQ(net.activity(), before);
  net.on_view(0, false, 0.0);  // 0 < 1: injects
  EXPECT_NEAR(net.activity()[idx(p, 10, 10, 18)], 1.0 + energy_at(1.0), 1e-15);
}

TEST(PoseCellNetwork, HeldViewInjectsOnItsFirstTwoFramesAndRecovers) {
  const PoseCellParams p = defaults();
  PoseCellNetwork net(p);
  add_new_views(net, 11);
  auto& a = net.mutable_activity();
  const int c = idx(p, 10, 10, 18);
  a[c] = 0.0;
  const double e1 = energy_at(1.0), e2 = energy_at(2.0);
  EXPECT_NEAR(e1 / 0.15, 0.889, 5e-4);
  EXPECT_NEAR(e2 / 0.15, 0.633, 5e-4);

  net.on_view(0, false, 0.0);  // decay 1 -> E1, restored to 1
  EXPECT_NEAR(net.activity()[c], e1, 1e-15);
  net.on_view(0, false, 0.0);  // held: decay 2 -> E2, restored to 1.95
  EXPECT_NEAR(net.activity()[c], e1 + e2, 1e-15);
  net.on_view(0, false, 0.0);  // held: decay 2.95 -> negative energy, restored to 2.90
  EXPECT_NEAR(net.activity()[c], e1 + e2, 1e-15);
  // Every message restores every template, not only the one seen: two messages of another
  // view bring view 0 down to 2.80, where it injects again.
  net.on_view(10, false, 0.0);
  net.on_view(10, false, 0.0);
  EXPECT_NEAR(net.activity()[c], e1 + e2, 1e-15);
  net.on_view(0, false, 0.0);
  ASSERT_GT(energy_at(2.8), 0.0);
  EXPECT_NEAR(net.activity()[c], e1 + e2 + energy_at(2.8), 1e-9);
}

TEST(PoseCellNetwork, InjectionGoesToTheRoundedStoredPoseWithHeadingOffset) {
  const PoseCellParams p = defaults();
  PoseCellNetwork net(p);
  // A packet decoding to about (10.6, 9.7, 18): truncation would give (10, 9).
  auto& a = net.mutable_activity();
  std::fill(a.begin(), a.end(), 0.0);
  a[idx(p, 10, 9, 18)] = 0.4 * 0.3;
  a[idx(p, 11, 9, 18)] = 0.6 * 0.3;
  a[idx(p, 10, 10, 18)] = 0.4 * 0.7;
  a[idx(p, 11, 10, 18)] = 0.6 * 0.7;
  net.find_best();
  ASSERT_NEAR(net.best().x, 10.6, 0.05);
  ASSERT_NEAR(net.best().y, 9.7, 0.05);
  ASSERT_LT(ring_diff(net.best().th, 18.0, 36), 1e-9);
  add_new_views(net, 12);  // views 0 and 1 are old enough to inject
  EXPECT_EQ(net.view_delta_th_cells(), 0.0);

  std::fill(a.begin(), a.end(), 0.0);
  net.on_view(0, false, 2.6 * kCellRad);  // 18 + 2.6 = 20.6 -> layer 21
  EXPECT_NEAR(net.view_delta_th_cells(), 2.6, 1e-12);
  EXPECT_NEAR(net.activity()[idx(p, 11, 10, 21)], energy_at(1.0), 1e-15);
  EXPECT_NEAR(std::accumulate(a.begin(), a.end(), 0.0), energy_at(1.0), 1e-15);

  std::fill(a.begin(), a.end(), 0.0);
  net.on_view(1, false, -20.6 * kCellRad);  // 18 - 20.6 = -2.6 -> 33.4 -> layer 33
  EXPECT_NEAR(net.view_delta_th_cells(), -20.6, 1e-12);
  EXPECT_NEAR(net.activity()[idx(p, 11, 10, 33)], energy_at(1.0), 1e-15);
}

TEST(PoseCellNetwork, ViewHeadingOffsetIsSetOnEveryMessage) {
  PoseCellNetwork net(defaults());
  add_new_views(net, 3);
  net.on_view(1, false, 0.5);  // among the newest: no injection, offset still updated
  EXPECT_NEAR(net.view_delta_th_cells(), 0.5 * 36 / kTwoPi, 1e-12);
  net.on_view(3, true, 0.0);
  EXPECT_EQ(net.view_delta_th_cells(), 0.0);
}

TEST(PoseCellNetwork, NewViewStoresTheCurrentBestPose) {
  const PoseCellParams p = defaults();
  PoseCellNetwork net(p);
  set_single(net, 3, 4, 5);
  net.find_best();
  net.on_view(0, true, 0.0);  // stored at (3, 4, 5)
  set_single(net, 10, 10, 18);
  net.find_best();
  for (int i = 1; i <= 10; ++i) net.on_view(i, true, 0.0);
  auto& a = net.mutable_activity();
  std::fill(a.begin(), a.end(), 0.0);
  net.on_view(0, false, 0.0);
  EXPECT_NEAR(net.activity()[idx(p, 3, 4, 5)], energy_at(1.0), 1e-15);
}

TEST(PoseCellNetwork, InconsistentViewMessagesThrow) {
  PoseCellNetwork net(defaults());
  EXPECT_THROW(net.on_view(1, true, 0.0), std::invalid_argument);   // new must be next id
  EXPECT_THROW(net.on_view(0, false, 0.0), std::invalid_argument);  // not known yet
  net.on_view(0, true, 0.0);
  EXPECT_THROW(net.on_view(-1, false, 0.0), std::invalid_argument);
  EXPECT_THROW(net.on_view(0, false, NAN), std::invalid_argument);
  EXPECT_NO_THROW(net.on_view(0, false, 0.0));
}

TEST(PoseCellNetwork, ReseatAnchorMovesThePacketToTheNamedPose) {
  PoseCellNetwork net(defaults());
  net.on_view(0, true, 0.0);
  net.on_odometry(0.0, 0.0, 1.0);  // spread the packet at the centre
  net.anchor({3.2, 17.6, 4.4}, ExperienceAnchorKind::kReseat);
  const auto& a = net.activity();
  EXPECT_DOUBLE_EQ(std::accumulate(a.begin(), a.end(), 0.0), 1.0);
  EXPECT_DOUBLE_EQ(a[idx(defaults(), 3, 18, 4)], 1.0);  // the nearest cell
  EXPECT_DOUBLE_EQ(net.best().x, 3.2);
  EXPECT_DOUBLE_EQ(net.best().y, 17.6);
  EXPECT_DOUBLE_EQ(net.best().th, 4.4);
  net.find_best();  // the grid agrees: one cell, decoded at its centre
  EXPECT_NEAR(net.best().x, 3.0, 1e-9);
  EXPECT_NEAR(net.best().y, 18.0, 1e-9);
}

TEST(PoseCellNetwork, InjectAnchorAddsOneInjectionAtThePoseAndTemplateNothing) {
  PoseCellNetwork net(defaults());
  const std::vector<double> before = net.activity();
  net.anchor({5.0, 6.0, 7.0}, ExperienceAnchorKind::kTemplate);
  EXPECT_EQ(net.activity(), before);
  net.anchor({5.0, 6.0, 7.0}, ExperienceAnchorKind::kInject);
  EXPECT_DOUBLE_EQ(net.activity()[idx(defaults(), 5, 6, 7)], defaults().pc_vt_inject_energy);
  // Injecting again adds again: no decay for a place a sequence named.
  net.anchor({5.0, 6.0, 7.0}, ExperienceAnchorKind::kInject);
  EXPECT_DOUBLE_EQ(net.activity()[idx(defaults(), 5, 6, 7)], 2 * defaults().pc_vt_inject_energy);
  EXPECT_THROW(net.anchor({NAN, 0.0, 0.0}, ExperienceAnchorKind::kReseat), std::invalid_argument);
}

TEST(PoseCellNetwork, ViewWithoutInjectionKeepsItsBookkeepingButAddsNoEnergy) {
  PoseCellParams p = defaults();
  PoseCellNetwork with(p), without(p);
  for (int id = 0; id < 12; ++id) {  // 12 views: view 0 is older than the 10 newest
    with.on_view(id, true, 0.0);
    without.on_view(id, true, 0.0);
  }
  with.on_view(0, false, kCellRad);
  without.on_view(0, false, kCellRad, false);
  EXPECT_NE(with.activity(), without.activity());
  EXPECT_DOUBLE_EQ(without.view_delta_th_cells(), 1.0);
  EXPECT_EQ(without.state().current_view, 0);
  EXPECT_DOUBLE_EQ(std::accumulate(without.activity().begin(), without.activity().end(), 0.0), 1.0);
}

TEST(PoseCellParams, ExpAnchorTakesItsThreeNamesOnly) {
  PoseCellParams p;
  EXPECT_EQ(p.anchor_kind(), ExperienceAnchorKind::kTemplate);
  p.exp_anchor = "reseat";
  EXPECT_EQ(p.anchor_kind(), ExperienceAnchorKind::kReseat);
  p.exp_anchor = "inject";
  EXPECT_EQ(p.anchor_kind(), ExperienceAnchorKind::kInject);
  p.exp_anchor = "frame";
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "exp_anchor");
}

TEST(PoseCellParams, ExpLocaliseTakesItsTwoNamesOnly) {
  PoseCellParams p;
  EXPECT_FALSE(p.localises_by_mapping_rule());  // nearest, as before
  p.exp_localise = "mapping";
  EXPECT_TRUE(p.localises_by_mapping_rule());
  EXPECT_NO_THROW(p.validate());
  p.exp_localise = "nearest_within";
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "exp_localise");
}

}  // namespace
}  // namespace ratslam
