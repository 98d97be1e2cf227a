#include "eval/trajectory_error.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/parameter_check.hpp"
#include "io/frame_source.hpp"
#include "io/numeric_csv.hpp"
#include "io/tuc_dataset.hpp"

namespace ratslam::eval {
namespace {

std::vector<TimedPosition> parse_csv(const std::string& text, const std::string& source_name) {
  std::vector<TimedPosition> rows;
  for (const NumericCsvRow& row :
       parse_numeric_csv(text, source_name, {"time", "x", "y", "th"}, 3, "time,x,y[,th]")) {
    if (!rows.empty() && !(row.values[0] > rows.back().time))
      fail_at_line(
          source_name, row.line,
          "time " + row.fields[0] + " is not after the previous row's (times must increase)");
    rows.push_back({row.values[0], row.values[1], row.values[2]});
  }
  return rows;
}

bool looks_like_tuc(const std::string& text) {
  std::istringstream in(text);
  std::string token;
  in >> token;
  return token == "point2" || token == "angle" || token == "odom2" || token == "loop";
}

}  // namespace

void TrajectoryErrorParams::validate() const {
  check_range("coverage_tolerance_s", coverage_tolerance_s, 0.0,
              std::numeric_limits<double>::max());
}

std::vector<TimedPosition> parse_trajectory_ground_truth(const std::string& text,
                                                         const std::string& source_name) {
  std::vector<TimedPosition> truth;
  if (looks_like_tuc(text)) {
    for (const TucPosition& p : parse_tuc_dataset(text, source_name).positions)
      truth.push_back({p.time, p.x, p.y});
    if (truth.empty()) throw InputError(source_name + ": no point2 (ground-truth position) lines");
  } else {
    truth = parse_csv(text, source_name);
    if (truth.empty()) throw InputError(source_name + ": no ground-truth rows (time,x,y[,th])");
  }
  return truth;
}

std::vector<TimedPosition> load_trajectory_ground_truth(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError("cannot read trajectory ground truth '" + path + "'");
  std::ostringstream contents;
  contents << file.rdbuf();
  if (file.bad()) throw InputError("error while reading trajectory ground truth '" + path + "'");
  return parse_trajectory_ground_truth(contents.str(), path);
}

RigidAlignment align_rigid_2d(const std::vector<TimedPosition>& estimate,
                              const std::vector<TimedPosition>& truth) {
  if (estimate.size() != truth.size() || estimate.empty())
    throw std::invalid_argument("rigid alignment needs two equally long, non-empty point sets");
  const double n = static_cast<double>(estimate.size());
  Eigen::Vector2d mean_e = Eigen::Vector2d::Zero(), mean_t = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    mean_e += Eigen::Vector2d(estimate[i].x, estimate[i].y) / n;
    mean_t += Eigen::Vector2d(truth[i].x, truth[i].y) / n;
  }
  // Cross-covariance of the centred sets; the rotation that maximises sum(q . R p) in 2-D is
  // atan2(sum p x q, sum p . q) (the SVD solution, without its reflection case).
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const Eigen::Vector2d p = Eigen::Vector2d(estimate[i].x, estimate[i].y) - mean_e;
    const Eigen::Vector2d q = Eigen::Vector2d(truth[i].x, truth[i].y) - mean_t;
    h += p * q.transpose();
  }
  RigidAlignment a;
  a.rotation_rad = std::atan2(h(0, 1) - h(1, 0), h(0, 0) + h(1, 1));
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(a.rotation_rad).toRotationMatrix();
  const Eigen::Vector2d t = mean_t - r * mean_e;
  a.tx = t.x();
  a.ty = t.y();
  return a;
}

TimedPosition apply_alignment(const RigidAlignment& alignment, const TimedPosition& p) {
  const double c = std::cos(alignment.rotation_rad), s = std::sin(alignment.rotation_rad);
  return {p.time, c * p.x - s * p.y + alignment.tx, s * p.x + c * p.y + alignment.ty};
}

RigidAlignment inverse_alignment(const RigidAlignment& alignment) {
  // p' = R p + t  =>  p = R^T p' - R^T t.
  const double c = std::cos(alignment.rotation_rad), s = std::sin(alignment.rotation_rad);
  return {-alignment.rotation_rad, -(c * alignment.tx + s * alignment.ty),
          -(-s * alignment.tx + c * alignment.ty)};
}

TrajectoryError absolute_trajectory_error(const std::vector<TimedPosition>& trajectory,
                                          const std::vector<TimedPosition>& truth,
                                          const std::string& truth_name,
                                          const TrajectoryErrorParams& params) {
  params.validate();
  if (trajectory.empty()) throw std::invalid_argument("no trajectory to compare");
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const TimedPosition& p = trajectory[i];
    if (!std::isfinite(p.time) || !std::isfinite(p.x) || !std::isfinite(p.y))
      throw std::invalid_argument("trajectory pose " + std::to_string(i) + " is not finite");
    if (i > 0 && !(p.time > trajectory[i - 1].time))
      throw std::invalid_argument("trajectory time " + std::to_string(i) + " does not increase");
  }
  if (truth.empty()) throw InputError(truth_name + ": no ground truth");
  const double start = trajectory.front().time, end = trajectory.back().time;
  auto seconds = [](double v) {
    std::ostringstream os;
    os << v << " s";
    return os.str();
  };
  if (truth.front().time > start + params.coverage_tolerance_s ||
      truth.back().time < end - params.coverage_tolerance_s)
    throw InputError(truth_name + ": the ground truth (" + seconds(truth.front().time) + " to " +
                     seconds(truth.back().time) + ") does not cover the run (" + seconds(start) +
                     " to " + seconds(end) + ")");

  std::vector<TimedPosition> estimate, matched;
  std::size_t k = 0;
  for (const TimedPosition& g : truth) {
    if (g.time < start || g.time > end) continue;
    while (k + 1 < trajectory.size() && trajectory[k + 1].time < g.time) ++k;
    TimedPosition p = trajectory[k];
    if (k + 1 < trajectory.size() && g.time > p.time) {
      const TimedPosition& q = trajectory[k + 1];
      const double w = (g.time - p.time) / (q.time - p.time);
      p = {g.time, p.x + w * (q.x - p.x), p.y + w * (q.y - p.y)};
    }
    estimate.push_back(p);
    matched.push_back(g);
  }
  if (estimate.empty())
    throw InputError(truth_name + ": no ground-truth time lies within the run (" + seconds(start) +
                     " to " + seconds(end) + ")");

  TrajectoryError error;
  error.alignment = align_rigid_2d(estimate, matched);
  error.points = estimate.size();
  error.compared.reserve(estimate.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const TimedPosition a = apply_alignment(error.alignment, estimate[i]);
    const double d = std::hypot(a.x - matched[i].x, a.y - matched[i].y);
    sum += d * d;
    error.max_m = std::max(error.max_m, d);
    error.compared.push_back({matched[i].time, matched[i].x, matched[i].y, a.x, a.y, d});
  }
  error.rmse_m = std::sqrt(sum / static_cast<double>(estimate.size()));
  return error;
}

}  // namespace ratslam::eval
