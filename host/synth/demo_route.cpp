#include "synth/demo_route.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "io/atomic_file.hpp"
#include "slam/angle_constants.hpp"

namespace ratslam {
namespace {

// The scene is designed for a 96 m lap and scaled uniformly to lap_length_m, so any lap length
// renders the same pictures; all constants below are in these "design" metres.
constexpr double kDesignLap = 96.0;
constexpr double kCornerRadius = 3.0;  // route corner radius
constexpr double kHalfCorridor = 2.5;  // route runs along the corridor centre line
constexpr double kWallHeight = 2.6;
constexpr double kCameraHeight = 1.1;
constexpr double kFovRad = 65.0 * kPi / 180.0;
constexpr double kTexelM = 0.02;       // texture resolution along a wall
constexpr double kFogDistance = 45.0;  // distance at which walls fade fully to the fog grey
constexpr double kFogGrey = 120.0;

double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

// splitmix64: turns (seed, stream) into well-spread RNG states, so each frame's noise and each
// wall's texture come from an independent but reproducible stream.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + stream + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return z == 0 ? 1 : z;  // cv::RNG treats 0 specially
}

struct Pose {
  double x, y, th;
};

// The closed route: a counter-clockwise rounded rectangle starting mid-way along its bottom
// straight, heading +x. Straights are 2:1 (long:short).
class Route {
 public:
  Route() {
    const double straights = kDesignLap - 2.0 * kPi * kCornerRadius;
    short_ = straights / 6.0;
    long_ = 2.0 * short_;
    const double arc = 0.5 * kPi * kCornerRadius;
    pieces_ = {{{long_ / 2, false},
                {arc, true},
                {short_, false},
                {arc, true},
                {long_, false},
                {arc, true},
                {short_, false},
                {arc, true},
                {long_ / 2, false}}};
  }
  double long_straight() const { return long_; }
  double short_straight() const { return short_; }

  Pose pose_at(double s) const {
    s = std::fmod(s, kDesignLap);
    if (s < 0) s += kDesignLap;
    Pose p{0.0, -(short_ / 2 + kCornerRadius), 0.0};
    for (const Piece& piece : pieces_) {
      const double step = std::min(s, piece.length);
      if (piece.arc) {
        const double phi = step / kCornerRadius;
        p.x += kCornerRadius * (std::sin(p.th + phi) - std::sin(p.th));
        p.y -= kCornerRadius * (std::cos(p.th + phi) - std::cos(p.th));
        p.th += phi;
      } else {
        p.x += step * std::cos(p.th);
        p.y += step * std::sin(p.th);
      }
      s -= step;
      if (s <= 0) break;
    }
    p.th = wrap_angle(p.th);
    return p;
  }

 private:
  struct Piece {
    double length;
    bool arc;
  };
  double long_ = 0, short_ = 0;
  std::array<Piece, 9> pieces_{};
};

// One wall: a segment with a 1-D texture along its length (prefix-summed so a pixel can average
// the texels its footprint covers, which keeps distant walls from aliasing into noise) and, per
// vertical bar, an optional horizontal band (posters/doors) so the view looks 2-D.
struct Wall {
  cv::Point2d a, b;
  double length = 0;
  std::vector<double> prefix;     // prefix[i] = sum of base texels [0, i)
  std::vector<int> bar_of_texel;  // which bar each texel belongs to
  struct Bar {
    double band_lo, band_hi, band_offset;
  };
  std::vector<Bar> bars;

  double base_average(double s0, double s1) const {
    const int n = static_cast<int>(prefix.size()) - 1;
    if (s0 > s1) std::swap(s0, s1);
    const double i0 = std::clamp(s0 / kTexelM, 0.0, static_cast<double>(n));
    const double i1 = std::clamp(s1 / kTexelM, 0.0, static_cast<double>(n));
    if (i1 - i0 < 1.0) {  // footprint below one texel: point sample
      const int i = std::min(n - 1, static_cast<int>(0.5 * (i0 + i1)));
      return prefix[i + 1] - prefix[i];
    }
    auto interp = [&](double i) {
      const int k = std::min(n - 1, static_cast<int>(i));
      return prefix[k] + (i - k) * (prefix[k + 1] - prefix[k]);
    };
    return (interp(i1) - interp(i0)) / (i1 - i0);
  }
};

Wall make_wall(cv::Point2d a, cv::Point2d b, cv::RNG& rng) {
  Wall w;
  w.a = a;
  w.b = b;
  w.length = cv::norm(b - a);
  const int texels = std::max(2, static_cast<int>(std::ceil(w.length / kTexelM)));
  std::vector<double> base(texels);
  w.bar_of_texel.resize(texels);
  // Vertical bars of random width and grey level: the main, non-repeating signature.
  int i = 0;
  while (i < texels) {
    const int width = static_cast<int>(rng.uniform(0.12, 1.3) / kTexelM);
    const double grey = rng.uniform(35.0, 225.0);
    Wall::Bar bar{0, 0, 0};
    if (rng.uniform(0.0, 1.0) < 0.45) {
      bar.band_lo = rng.uniform(0.2, 1.6);
      bar.band_hi = bar.band_lo + rng.uniform(0.3, 0.9);
      bar.band_offset = rng.uniform(-70.0, 70.0);
    }
    w.bars.push_back(bar);
    for (int k = 0; k < width && i < texels; ++k, ++i) {
      base[i] = grey;
      w.bar_of_texel[i] = static_cast<int>(w.bars.size()) - 1;
    }
  }
  // Smooth noise: random knots every 1.5 m, cosine-interpolated, so even long bars shade.
  const double knot_m = 1.5;
  const int knots = static_cast<int>(w.length / knot_m) + 2;
  std::vector<double> knot(knots);
  for (double& k : knot) k = rng.uniform(-22.0, 22.0);
  for (int t = 0; t < texels; ++t) {
    const double u = t * kTexelM / knot_m;
    const int k = static_cast<int>(u);
    const double f = 0.5 - 0.5 * std::cos((u - k) * kPi);
    base[t] += knot[k] * (1 - f) + knot[std::min(k + 1, knots - 1)] * f;
  }
  w.prefix.assign(texels + 1, 0.0);
  for (int t = 0; t < texels; ++t) w.prefix[t + 1] = w.prefix[t] + base[t];
  return w;
}

struct Hit {
  int wall = -1;
  double t = 0;  // distance along the (unit) ray
  double s = 0;  // arc length along the wall
};

Hit cast_ray(const std::vector<Wall>& walls, cv::Point2d p, cv::Point2d d) {
  Hit best;
  best.t = 1e300;
  for (int i = 0; i < static_cast<int>(walls.size()); ++i) {
    const cv::Point2d e = walls[i].b - walls[i].a;
    const double denom = d.x * e.y - d.y * e.x;
    if (std::abs(denom) < 1e-12) continue;
    const cv::Point2d q = walls[i].a - p;
    const double t = (q.x * e.y - q.y * e.x) / denom;
    const double u = (q.x * d.y - q.y * d.x) / denom;
    if (t > 1e-6 && u >= 0.0 && u <= 1.0 && t < best.t) {
      best.wall = i;
      best.t = t;
      best.s = u * walls[i].length;
    }
  }
  return best;
}

class Scene {
 public:
  Scene(const Route& route, unsigned seed) {
    const double hx = route.long_straight() / 2 + kCornerRadius;
    const double hy = route.short_straight() / 2 + kCornerRadius;
    const double ox = hx + kHalfCorridor, oy = hy + kHalfCorridor;
    const double ix = hx - kHalfCorridor, iy = hy - kHalfCorridor;
    const std::array<cv::Point2d, 4> outer{{{-ox, -oy}, {ox, -oy}, {ox, oy}, {-ox, oy}}};
    const std::array<cv::Point2d, 4> inner{{{-ix, -iy}, {ix, -iy}, {ix, iy}, {-ix, iy}}};
    for (int k = 0; k < 4; ++k) {
      cv::RNG rng(mix_seed(seed, 1000 + k));
      walls_.push_back(make_wall(outer[k], outer[(k + 1) % 4], rng));
    }
    for (int k = 0; k < 4; ++k) {
      cv::RNG rng(mix_seed(seed, 2000 + k));
      walls_.push_back(make_wall(inner[k], inner[(k + 1) % 4], rng));
    }
  }

  // Renders a grey view (float, 0..255) from pose p (design metres).
  cv::Mat render(const Pose& p, int width, int height) const {
    cv::Mat img(height, width, CV_32F);
    const double f = 0.5 * width / std::tan(0.5 * kFovRad);
    const cv::Point2d origin(p.x, p.y);
    // Rays through the column edges: the wall span between neighbouring edges is the pixel's
    // footprint, averaged from the prefix sums.
    std::vector<Hit> edges(width + 1);
    for (int c = 0; c <= width; ++c) {
      const double a = p.th + std::atan((0.5 * width - c) / f);
      edges[c] = cast_ray(walls_, origin, {std::cos(a), std::sin(a)});
    }
    for (int c = 0; c < width; ++c) {
      const double rel = std::atan((0.5 * width - c - 0.5) / f);
      const Hit hit = cast_ray(walls_, origin, {std::cos(p.th + rel), std::sin(p.th + rel)});
      const double perp = std::max(1e-3, hit.t * std::cos(rel));
      double base = kFogGrey;
      const Wall* wall = hit.wall >= 0 ? &walls_[hit.wall] : nullptr;
      if (wall) {
        const bool same = edges[c].wall == hit.wall && edges[c + 1].wall == hit.wall;
        base = same ? wall->base_average(edges[c].s, edges[c + 1].s)
                    : wall->base_average(hit.s, hit.s);
      }
      const double fog = std::min(1.0, hit.t / kFogDistance);
      const Wall::Bar* bar = nullptr;
      if (wall) {
        const int texel = std::clamp(static_cast<int>(hit.s / kTexelM), 0,
                                     static_cast<int>(wall->bar_of_texel.size()) - 1);
        bar = &wall->bars[wall->bar_of_texel[texel]];
      }
      for (int r = 0; r < height; ++r) {
        const double yc = 0.5 * height - r - 0.5;  // up from the horizon, px
        const double h = kCameraHeight + yc * perp / f;
        double v;
        if (h > kWallHeight) {
          // Ceiling: brighter overhead (lights), darker towards the horizon.
          const double dist = (kWallHeight - kCameraHeight) * f / yc;
          v = 150.0 + 70.0 / (1.0 + dist / 3.0);
        } else if (h < 0.0) {
          const double dist = kCameraHeight * f / -yc;
          v = 45.0 + 55.0 / (1.0 + dist / 2.5);
        } else {
          v = base;
          if (bar && h >= bar->band_lo && h <= bar->band_hi) v += bar->band_offset;
          if (h < 0.12) v *= 0.55;                          // skirting board
          if (h > kWallHeight - 0.08) v = 0.5 * v + 110.0;  // top trim
          v = v * (1.0 - fog) + kFogGrey * fog;
        }
        img.at<float>(r, c) = static_cast<float>(v);
      }
    }
    return img;
  }

 private:
  std::vector<Wall> walls_;
};

void check_params(const DemoRouteParams& p) {
  if (p.laps < 1) throw std::invalid_argument("demo route: laps must be >= 1");
  if (p.frames_per_lap < 4) throw std::invalid_argument("demo route: frames_per_lap must be >= 4");
  if (!(p.lap_length_m > 0)) throw std::invalid_argument("demo route: lap_length_m must be > 0");
  if (!(p.camera_hz > 0)) throw std::invalid_argument("demo route: camera_hz must be > 0");
  if (p.image_width < 8 || p.image_height < 8)
    throw std::invalid_argument("demo route: image size must be at least 8x8");
  if (!(p.pixel_noise >= 0) || !(p.odometry_noise >= 0))
    throw std::invalid_argument("demo route: noise levels must be >= 0");
}

void prepare_image_dir(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error("cannot create folder '" + dir.string() + "': " + ec.message());
  // Stale frames from a longer earlier run would otherwise be read as part of this route.
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const bool frame_file = name.rfind("frame_", 0) == 0 &&
                            (name.size() >= 4 && (name.compare(name.size() - 4, 4, ".png") == 0 ||
                                                  name.find(".png.partial") != std::string::npos));
    if (frame_file && entry.is_regular_file()) {
      fs::remove(entry.path(), ec);
      if (ec) throw std::runtime_error("cannot remove '" + entry.path().string() + "'");
    }
  }
}

}  // namespace

// long: one loop over the route's frames that renders each frame and writes its odometry
// row, its image and the ground truth together.
DemoRoute generate_demo_route(const DemoRouteParams& params, const std::string& out_dir) {
  namespace fs = std::filesystem;
  check_params(params);
  const fs::path root(out_dir);
  const fs::path images = root / "images";
  prepare_image_dir(images);

  const Route route;
  const Scene scene(route, params.seed);
  const double scale = params.lap_length_m / kDesignLap;  // real metres per design metre
  const int total = params.laps * params.frames_per_lap;
  const double dt = 1.0 / params.camera_hz;
  const double step_design = kDesignLap / params.frames_per_lap;

  DemoRoute out;
  out.image_dir = images.string();
  out.odometry_csv = (root / "odometry.csv").string();
  out.ground_truth_csv = (root / "ground_truth.csv").string();
  out.x.reserve(total);
  out.y.reserve(total);
  out.th.reserve(total);

  std::ostringstream odo, truth;
  odo << std::setprecision(10) << "time,vtrans,vrot\n";
  truth << std::setprecision(10) << "frame,x,y,th,place\n";
  cv::RNG odo_rng(mix_seed(params.seed, 1));
  std::vector<uchar> png;
  cv::Mat grey;

  for (int k = 0; k < total; ++k) {
    const int place = k % params.frames_per_lap;
    // Same place index => same pose on every lap, so laps differ only by the noise.
    const Pose pd = route.pose_at(place * step_design);
    const Pose pose{pd.x * scale, pd.y * scale, pd.th};
    out.x.push_back(pose.x);
    out.y.push_back(pose.y);
    out.th.push_back(pose.th);

    cv::Mat img = scene.render(pd, params.image_width, params.image_height);
    if (params.pixel_noise > 0) {
      cv::RNG pixel_rng(mix_seed(params.seed, 0x100000000ULL + static_cast<std::uint64_t>(k)));
      cv::Mat noise(img.size(), CV_32F);
      pixel_rng.fill(noise, cv::RNG::NORMAL, 0.0, params.pixel_noise);
      img += noise;
    }
    img.convertTo(grey, CV_8U);  // rounds and saturates
    std::ostringstream name;
    name << "frame_" << std::setw(5) << std::setfill('0') << k << ".png";
    const std::string path = (images / name.str()).string();
    if (!cv::imencode(".png", grey, png)) throw std::runtime_error("cannot encode '" + path + "'");
    write_file_atomically(path, std::string(png.begin(), png.end()));

    double vtrans = 0.0, vrot = 0.0;
    if (k > 0) {
      // Speeds of the interval ending at this frame: true arc speed and mean turn rate.
      vtrans = step_design * scale / dt;
      vrot = wrap_angle(pose.th - out.th[k - 1]) / dt;
      vtrans *= 1.0 + odo_rng.gaussian(params.odometry_noise);
      vrot *= 1.0 + odo_rng.gaussian(params.odometry_noise);
    }
    odo << k * dt << ',' << vtrans << ',' << vrot << '\n';
    truth << k << ',' << pose.x << ',' << pose.y << ',' << pose.th << ',' << place << '\n';
  }
  write_file_atomically(out.odometry_csv, odo.str());
  write_file_atomically(out.ground_truth_csv, truth.str());
  return out;
}

}  // namespace ratslam
