#include "synth/demo_route.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;
using ratslam::DemoRouteParams;
using ratslam::generate_demo_route;
using ratslam::test::TempDir;

namespace {

constexpr double kPi = 3.14159265358979323846;

DemoRouteParams small_params() {
  DemoRouteParams p;
  p.frames_per_lap = 40;
  p.image_width = 160;
  p.image_height = 60;
  return p;
}

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<double>> read_csv(const fs::path& path, std::string* header) {
  std::ifstream in(path);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

std::string frame_name(int k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%05d.png", k);
  return buf;
}

cv::Mat load(const std::string& dir, int k) {
  cv::Mat img = cv::imread((fs::path(dir) / frame_name(k)).string(), cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(img.empty()) << frame_name(k);
  return img;
}

double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  return cv::mean(d)[0];
}

}  // namespace

TEST(DemoRoute, WritesImagesAndFillsFields) {
  TempDir dir;
  const DemoRouteParams p = small_params();
  const auto route = generate_demo_route(p, dir.path().string());
  const int total = p.laps * p.frames_per_lap;
  EXPECT_EQ(fs::path(route.image_dir), dir.path() / "images");
  EXPECT_EQ(fs::path(route.odometry_csv), dir.path() / "odometry.csv");
  EXPECT_EQ(fs::path(route.ground_truth_csv), dir.path() / "ground_truth.csv");
  ASSERT_EQ(route.x.size(), static_cast<std::size_t>(total));
  ASSERT_EQ(route.y.size(), route.x.size());
  ASSERT_EQ(route.th.size(), route.x.size());
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(route.image_dir)) {
    EXPECT_EQ(e.path().extension(), ".png") << e.path();
    ++pngs;
  }
  EXPECT_EQ(pngs, total);
  const cv::Mat first = load(route.image_dir, 0);
  EXPECT_EQ(first.cols, p.image_width);
  EXPECT_EQ(first.rows, p.image_height);
  // Textured, not flat: a wide spread of grey levels.
  cv::Scalar mean, stddev;
  cv::meanStdDev(first, mean, stddev);
  EXPECT_GT(stddev[0], 20.0);
}

TEST(DemoRoute, SameParamsGiveIdenticalFiles) {
  TempDir a, b;
  const DemoRouteParams p = small_params();
  const auto ra = generate_demo_route(p, a.path().string());
  const auto rb = generate_demo_route(p, b.path().string());
  EXPECT_EQ(read_all(ra.odometry_csv), read_all(rb.odometry_csv));
  EXPECT_EQ(read_all(ra.ground_truth_csv), read_all(rb.ground_truth_csv));
  for (int k = 0; k < p.laps * p.frames_per_lap; ++k)
    ASSERT_EQ(read_all(fs::path(ra.image_dir) / frame_name(k)),
              read_all(fs::path(rb.image_dir) / frame_name(k)))
        << frame_name(k);

  // Another seed gives another scene.
  DemoRouteParams q = p;
  q.seed = p.seed + 1;
  TempDir c;
  const auto rc = generate_demo_route(q, c.path().string());
  EXPECT_GT(mean_abs_diff(load(ra.image_dir, 0), load(rc.image_dir, 0)), 10.0);
}

TEST(DemoRoute, SecondLapLooksLikeFirstButNotIdentical) {
  TempDir dir;
  const DemoRouteParams p = small_params();
  const auto route = generate_demo_route(p, dir.path().string());
  const int n = p.frames_per_lap;
  double same_sum = 0, far_sum = 0;
  for (int k = 0; k < n; ++k) {
    const cv::Mat lap1 = load(route.image_dir, k);
    const cv::Mat lap2 = load(route.image_dir, n + k);
    const cv::Mat far = load(route.image_dir, n + (k + n / 2) % n);
    const double same = mean_abs_diff(lap1, lap2);
    EXPECT_GT(same, 0.5) << "lap 2 must carry fresh pixel noise, frame " << k;
    EXPECT_LT(same, 8.0) << "frame " << k;
    // Each place is nearer its own revisit than any place 5 or more frames (> 10 m) away.
    for (int j = 0; j < n; ++j) {
      const int gap = std::min(std::abs(j - k), n - std::abs(j - k));
      if (gap < 5) continue;
      EXPECT_LT(same, mean_abs_diff(lap1, load(route.image_dir, n + j)))
          << "place " << k << " vs " << j;
    }
    same_sum += same;
    far_sum += mean_abs_diff(lap1, far);
  }
  EXPECT_GT(far_sum, 4.0 * same_sum);
}

TEST(DemoRoute, OdometryDeadReckonsToClosedLoop) {
  TempDir dir;
  const DemoRouteParams p = small_params();
  const auto route = generate_demo_route(p, dir.path().string());
  std::string header;
  const auto rows = read_csv(route.odometry_csv, &header);
  EXPECT_EQ(header, "time,vtrans,vrot");
  const int total = p.laps * p.frames_per_lap;
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(total));
  EXPECT_EQ(rows[0], (std::vector<double>{0.0, 0.0, 0.0}));
  // Dead reckoning as the experience map does it: turn, then move along the new heading.
  double x = route.x[0], y = route.y[0], th = route.th[0], turned = 0;
  const double dt = 1.0 / p.camera_hz;
  for (int k = 1; k < total; ++k) {
    ASSERT_EQ(rows[k].size(), 3u);
    EXPECT_NEAR(rows[k][0], k * dt, 1e-9);
    EXPECT_NEAR(rows[k][1], p.lap_length_m / p.frames_per_lap * p.camera_hz,
                5 * p.odometry_noise * rows[k][1]);
    EXPECT_GE(rows[k][2], 0.0) << "counter-clockwise route turns left only";
    th += rows[k][2] * dt;
    turned += rows[k][2] * dt;
    x += rows[k][1] * dt * std::cos(th);
    y += rows[k][1] * dt * std::sin(th);
    EXPECT_NEAR(x, route.x[k], 0.05 * p.lap_length_m) << "frame " << k;
    EXPECT_NEAR(y, route.y[k], 0.05 * p.lap_length_m) << "frame " << k;
    if (k == p.frames_per_lap) {  // back at place 0 after one lap
      EXPECT_NEAR(turned, 2 * kPi, 0.05);
      EXPECT_LT(std::hypot(x - route.x[0], y - route.y[0]), 0.02 * p.lap_length_m);
    }
  }
  // The route is a loop of the requested length.
  double length = 0;
  for (int k = 1; k <= p.frames_per_lap; ++k) {
    const int j = k % p.frames_per_lap;
    length += std::hypot(route.x[j] - route.x[k - 1], route.y[j] - route.y[k - 1]);
  }
  EXPECT_NEAR(length, p.lap_length_m, 0.01 * p.lap_length_m);
}

TEST(DemoRoute, NoiselessOdometryIsExact) {
  TempDir dir;
  DemoRouteParams p = small_params();
  p.odometry_noise = 0;
  const auto route = generate_demo_route(p, dir.path().string());
  std::string header;
  const auto rows = read_csv(route.odometry_csv, &header);
  double th = route.th[0];
  for (std::size_t k = 1; k < rows.size(); ++k) {
    th += rows[k][2] / p.camera_hz;
    EXPECT_NEAR(std::remainder(th - route.th[k], 2 * kPi), 0.0, 1e-6) << k;
  }
}

TEST(DemoRoute, GroundTruthRows) {
  TempDir dir;
  const DemoRouteParams p = small_params();
  const auto route = generate_demo_route(p, dir.path().string());
  std::string header;
  const auto rows = read_csv(route.ground_truth_csv, &header);
  EXPECT_EQ(header, "frame,x,y,th,place");
  ASSERT_EQ(rows.size(), route.x.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), 5u);
    EXPECT_EQ(rows[k][0], static_cast<double>(k));
    EXPECT_NEAR(rows[k][1], route.x[k], 1e-6);
    EXPECT_NEAR(rows[k][2], route.y[k], 1e-6);
    EXPECT_NEAR(rows[k][3], route.th[k], 1e-6);
    EXPECT_GT(route.th[k], -kPi - 1e-12);
    EXPECT_LE(route.th[k], kPi + 1e-12);
    EXPECT_EQ(rows[k][4], static_cast<double>(k % p.frames_per_lap));
    const std::size_t same_place = k % p.frames_per_lap;
    EXPECT_DOUBLE_EQ(route.x[k], route.x[same_place]);
    EXPECT_DOUBLE_EQ(route.y[k], route.y[same_place]);
  }
  // lap_length_m scales the world: the default 96 m loop spans about 32 m x 19 m.
  const auto [xmin, xmax] = std::minmax_element(route.x.begin(), route.x.end());
  const auto [ymin, ymax] = std::minmax_element(route.y.begin(), route.y.end());
  EXPECT_NEAR(*xmax - *xmin, 31.7, 0.5);
  EXPECT_NEAR(*ymax - *ymin, 18.9, 0.5);
}

TEST(DemoRoute, RemovesStaleFramesOfAnEarlierRun) {
  TempDir dir;
  DemoRouteParams p = small_params();
  p.laps = 1;
  p.frames_per_lap = 8;
  fs::create_directories(dir.path() / "images");
  std::ofstream(dir.path() / "images" / "frame_00500.png") << "stale";
  std::ofstream(dir.path() / "images" / "notes.txt") << "kept";
  const auto route = generate_demo_route(p, dir.path().string());
  EXPECT_FALSE(fs::exists(dir.path() / "images" / "frame_00500.png"));
  EXPECT_TRUE(fs::exists(dir.path() / "images" / "notes.txt"));
  EXPECT_TRUE(fs::exists(dir.path() / "images" / frame_name(7)));
  EXPECT_FALSE(fs::exists(dir.path() / "images" / frame_name(8)));
}

TEST(DemoRoute, UnwritableFolderThrowsNamingIt) {
  TempDir dir;
  const fs::path blocker = dir.path() / "a_file";
  std::ofstream(blocker) << "x";
  DemoRouteParams p = small_params();
  p.frames_per_lap = 4;
  EXPECT_ERROR_MENTIONING(std::runtime_error, generate_demo_route(p, (blocker / "out").string()),
                          "a_file");
}

TEST(DemoRoute, RejectsBadParams) {
  TempDir dir;
  DemoRouteParams p = small_params();
  p.laps = 0;
  EXPECT_THROW(generate_demo_route(p, dir.path().string()), std::invalid_argument);
  p = small_params();
  p.camera_hz = 0;
  EXPECT_THROW(generate_demo_route(p, dir.path().string()), std::invalid_argument);
}
