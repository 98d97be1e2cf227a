#include "slam/pose_cell_network.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "slam/angle_constants.hpp"

namespace ratslam {
namespace {

constexpr int kCellsToAverage = 3;  // find_best sums the +-3 box around the argmax
// A view cell is only injected once it is older than the 10 newest (OpenRatSLAM's guard, with
// signed arithmetic so that fewer than 11 templates inject nothing).
constexpr int kRecentViewsWithoutInjection = 10;

// Non-negative remainder for any sign of i.
int wrap_index(long long i, int n) {
  const long long r = i % n;
  return static_cast<int>(r < 0 ? r + n : r);
}

// Wraps a real coordinate into [0, n).
double wrap_coord(double v, double n) {
  v -= n * std::floor(v / n);
  if (v >= n) v -= n;  // v/n rounded up to 1
  if (v < 0.0) v = 0.0;
  return v;
}

int round_to_cell(double v, int n) {
  return wrap_index(static_cast<long long>(std::floor(v + 0.5)), n);
}

// Circular mean of marginal sums s_i, with OpenRatSLAM's 1-based angles 2pi(i+1)/n.
double circular_mean(const std::vector<double>& sums, const std::vector<double>& sin_lookup,
                     const std::vector<double>& cos_lookup) {
  double s = 0.0, c = 0.0;
  for (std::size_t i = 0; i < sums.size(); ++i) {
    s += sin_lookup[i] * sums[i];
    c += cos_lookup[i] * sums[i];
  }
  const double n = static_cast<double>(sums.size());
  return wrap_coord(std::atan2(s, c) * n / kTwoPi - 1.0, n);
}

}  // namespace

PoseCellNetwork::PoseCellNetwork(const PoseCellParams& params,
                                 std::shared_ptr<engine::ComputeBackend> backend)
    : params_(params),
      backend_(backend ? std::move(backend) : engine::create_backend(engine::BackendKind::kCpu)) {
  params_.validate();
  n_ = params_.pc_dim_xy;
  nth_ = params_.pc_dim_th;
  const std::size_t cells = static_cast<std::size_t>(n_) * n_ * nth_;
  cells_.assign(cells, 0.0);
  scratch_.assign(cells, 0.0);
  excite_weights_ = engine::gaussian_kernel_3d(params_.pc_w_e_dim, params_.pc_w_e_var);
  inhibit_weights_ = engine::gaussian_kernel_3d(params_.pc_w_i_dim, params_.pc_w_i_var);
  step_params_.dim_xy = n_;
  step_params_.dim_th = nth_;
  step_params_.excite_dim = params_.pc_w_e_dim;
  step_params_.inhibit_dim = params_.pc_w_i_dim;
  step_params_.excite_weights = excite_weights_;
  step_params_.inhibit_weights = inhibit_weights_;
  step_params_.global_inhibition = params_.pc_global_inhib;
  step_params_.validate();

  auto lookups = [](int n, std::vector<double>& s, std::vector<double>& c) {
    s.resize(n);
    c.resize(n);
    for (int i = 0; i < n; ++i) {
      s[i] = std::sin((i + 1) * kTwoPi / n);
      c[i] = std::cos((i + 1) * kTwoPi / n);
    }
  };
  lookups(n_, xy_sin_, xy_cos_);
  lookups(nth_, th_sin_, th_cos_);

  best_.x = n_ / 2;
  best_.y = n_ / 2;
  best_.th = nth_ / 2;
  cells_[index(n_ / 2, n_ / 2, nth_ / 2)] = 1.0;
}

void PoseCellNetwork::on_view(int view_id, bool is_new, double relative_rad, bool inject) {
  const int count = static_cast<int>(views_.size());
  if (!std::isfinite(relative_rad))
    throw std::invalid_argument("PoseCellNetwork::on_view: relative_rad is not finite");
  if (is_new ? view_id != count : (view_id < 0 || view_id >= count))
    throw std::invalid_argument("PoseCellNetwork::on_view: view id " + std::to_string(view_id) +
                                (is_new ? " is new but " : " is known but ") +
                                std::to_string(count) + " view cells exist");

  if (is_new) {
    views_.push_back({best_.x, best_.y, best_.th, params_.vt_active_decay});
    vt_delta_pc_th_ = 0.0;
  } else {
    // Defect 2 of the reference: set on every message, not only when energy is injected.
    vt_delta_pc_th_ = relative_rad * nth_ / kTwoPi;
    if (inject && view_id < count - kRecentViewsWithoutInjection) {
      ViewCellRecord& view = views_[view_id];
      // Holding the same view raises its decay, so a held view stops injecting after two frames.
      if (view_id == current_view_) view.decay += params_.vt_active_decay;
      const double energy =
          params_.pc_vt_inject_energy * (30.0 - std::exp(1.2 * view.decay)) / 30.0;
      if (energy > 0.0) {
        // Defect 4 of the reference: round to the nearest cell rather than truncate.
        const int x = round_to_cell(view.x, n_);
        const int y = round_to_cell(view.y, n_);
        const int th = round_to_cell(wrap_coord(view.th + vt_delta_pc_th_, nth_), nth_);
        cells_[index(x, y, th)] += energy;
      }
    }
  }

  for (ViewCellRecord& view : views_)
    view.decay = std::max(view.decay - params_.pc_vt_restore, params_.vt_active_decay);
  current_view_ = view_id;
}

void PoseCellNetwork::anchor(const PoseCellPose& pose, ExperienceAnchorKind kind) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.th))
    throw std::invalid_argument("PoseCellNetwork::anchor: pose is not finite");
  if (kind == ExperienceAnchorKind::kTemplate) return;
  const int x = round_to_cell(pose.x, n_);
  const int y = round_to_cell(pose.y, n_);
  const double th = wrap_coord(pose.th + vt_delta_pc_th_, nth_);
  const int th_cell = round_to_cell(th, nth_);
  if (kind == ExperienceAnchorKind::kInject) {
    cells_[index(x, y, th_cell)] += params_.exp_anchor_energy;
    return;
  }
  std::fill(cells_.begin(), cells_.end(), 0.0);
  cells_[index(x, y, th_cell)] = 1.0;
  best_ = {wrap_coord(pose.x, n_), wrap_coord(pose.y, n_), th};
}

PoseCellState PoseCellNetwork::state() const {
  PoseCellState state;
  state.activity = cells_;
  state.views = views_;
  state.current_view = current_view_;
  state.view_delta_th_cells = vt_delta_pc_th_;
  state.best = best_;
  return state;
}

void PoseCellNetwork::restore(const PoseCellState& state) {
  if (state.activity.size() != cells_.size())
    throw std::invalid_argument("pose-cell state has " + std::to_string(state.activity.size()) +
                                " cells, the network " + std::to_string(cells_.size()));
  auto finite = [](double v) { return std::isfinite(v); };
  const bool all_finite =
      std::all_of(state.activity.begin(), state.activity.end(), finite) &&
      std::all_of(state.views.begin(), state.views.end(),
                  [&](const ViewCellRecord& v) {
                    return finite(v.x) && finite(v.y) && finite(v.th) && finite(v.decay);
                  }) &&
      finite(state.view_delta_th_cells) && finite(state.best.x) && finite(state.best.y) &&
      finite(state.best.th);
  if (!all_finite) throw std::invalid_argument("pose-cell state holds a non-finite value");
  if (state.current_view < -1 || state.current_view >= static_cast<int>(state.views.size()))
    throw std::invalid_argument("pose-cell state's current view " +
                                std::to_string(state.current_view) + " is not one of its " +
                                std::to_string(state.views.size()) + " view cells");
  cells_ = state.activity;
  views_ = state.views;
  current_view_ = state.current_view;
  vt_delta_pc_th_ = state.view_delta_th_cells;
  best_ = state.best;
}

void PoseCellNetwork::check_odometry(double vtrans, double vrot, double dt) {
  if (!std::isfinite(vtrans) || !std::isfinite(vrot) || !std::isfinite(dt))
    throw std::invalid_argument("PoseCellNetwork: odometry is not finite");
  if (dt < 0.0) throw std::invalid_argument("PoseCellNetwork: negative time step");
}

void PoseCellNetwork::on_odometry(double vtrans, double vrot, double dt) {
  check_odometry(vtrans, vrot, dt);
  // Reject an oversized translation before the grid is touched, so a throw leaves it intact.
  if (std::abs(vtrans * dt) / params_.pc_cell_x_size > kMaxTranslationCells)
    throw std::invalid_argument("PoseCellNetwork: translation of more than " +
                                std::to_string(kMaxTranslationCells) + " cells in one step");
  attractor_step();
  path_integrate(vtrans, vrot, dt);
  find_best();
}

void PoseCellNetwork::attractor_step() {
  // Excite, inhibit, global inhibition and normalisation, in the backend.
  backend_->posecell_step(cells_.data(), step_params_);
  // Nothing survived global inhibition: the backend leaves all zeros; restart from the best pose
  // instead of dividing by zero.
  if (std::all_of(cells_.begin(), cells_.end(), [](double v) { return v == 0.0; })) reset_to_best();
}

void PoseCellNetwork::reset_to_best() {
  std::fill(cells_.begin(), cells_.end(), 0.0);
  cells_[index(round_to_cell(best_.x, n_), round_to_cell(best_.y, n_),
               round_to_cell(best_.th, nth_))] = 1.0;
}

void PoseCellNetwork::path_integrate(double vtrans, double vrot, double dt) {
  check_odometry(vtrans, vrot, dt);
  const double cells = vtrans * dt / params_.pc_cell_x_size;  // signed
  const double magnitude = std::abs(cells);
  if (magnitude > kMaxTranslationCells)
    throw std::invalid_argument("PoseCellNetwork: translation of more than " +
                                std::to_string(kMaxTranslationCells) + " cells in one step");
  if (magnitude > 0.0) {
    // Defect 3 of the reference: bilinear weights go negative at one cell or more, so split the
    // move into equal sub-steps of under one cell each.
    const int steps = magnitude < 1.0 ? 1 : static_cast<int>(std::floor(magnitude)) + 1;
    for (int s = 0; s < steps; ++s) translate_layers(cells / steps);
  }
  const double omega = vrot * dt;
  if (omega != 0.0) rotate_layers(omega / (kTwoPi / nth_));
}

void PoseCellNetwork::translate_layers(double cells) {
  // The reference rotates each plane by q quarter turns, shifts it by (v cos th', v sin th')
  // along (y, x) and rotates back; that equals one bilinear shift by (v sin dir, v cos dir) in
  // (x, y), done here directly (a gather, so the plane wraps with no padding).
  const int plane = n_ * n_;
  for (int k = 0; k < nth_; ++k) {
    double* layer = cells_.data() + static_cast<std::size_t>(k) * plane;
    if (std::all_of(layer, layer + plane, [](double v) { return v == 0.0; })) continue;
    const double dir = k * kTwoPi / nth_;
    const double dx = cells * std::sin(dir);
    const double dy = cells * std::cos(dir);
    const double ax = std::abs(dx), ay = std::abs(dy);
    const int sx = dx < 0.0 ? -1 : 1, sy = dy < 0.0 ? -1 : 1;
    const double w_stay = (1.0 - ax) * (1.0 - ay), w_x = ax * (1.0 - ay), w_y = (1.0 - ax) * ay,
                 w_xy = ax * ay;
    double* src = scratch_.data();
    std::copy(layer, layer + plane, src);
    for (int y = 0; y < n_; ++y) {
      const double* row = src + y * n_;
      const double* row_from = src + wrap_index(y - sy, n_) * n_;  // the row moving into y
      double* out = layer + y * n_;
      for (int x = 0; x < n_; ++x) {
        const int xf = wrap_index(x - sx, n_);
        out[x] = w_stay * row[x] + w_x * row[xf] + w_y * row_from[x] + w_xy * row_from[xf];
      }
    }
  }
}

void PoseCellNetwork::rotate_layers(double cells) {
  const double magnitude = std::abs(cells);
  const double lo = std::floor(magnitude), hi = std::ceil(magnitude);
  double w = magnitude - lo;
  if (w == 0.0) w = 1.0;  // an exact integer shift takes all of its weight from the ceil layer
  const int sign = cells < 0.0 ? -1 : 1;
  // Reduce mod Ntheta in floating point first: a huge rotation must not overflow an int.
  const int shift_lo = sign * static_cast<int>(std::fmod(lo, nth_));
  const int shift_hi = sign * static_cast<int>(std::fmod(hi, nth_));
  const std::size_t plane = static_cast<std::size_t>(n_) * n_;
  std::copy(cells_.begin(), cells_.end(), scratch_.begin());
  for (int k = 0; k < nth_; ++k) {
    const double* from_lo = scratch_.data() + wrap_index(k - shift_lo, nth_) * plane;
    const double* from_hi = scratch_.data() + wrap_index(k - shift_hi, nth_) * plane;
    double* out = cells_.data() + k * plane;
    for (std::size_t i = 0; i < plane; ++i) out[i] = (1.0 - w) * from_lo[i] + w * from_hi[i];
  }
}

void PoseCellNetwork::find_best() {
  // Argmax: the first strict maximum in [th][y][x] order, as in the reference.
  double max = 0.0;
  long long arg = -1;
  for (std::size_t i = 0; i < cells_.size(); ++i)
    if (cells_[i] > max) {
      max = cells_[i];
      arg = static_cast<long long>(i);
    }
  if (arg < 0) return;  // no positive cell: keep the previous pose
  const int x0 = static_cast<int>(arg % n_);
  const int y0 = static_cast<int>((arg / n_) % n_);
  const int th0 = static_cast<int>(arg / (static_cast<long long>(n_) * n_));

  std::vector<double> x_sums(n_, 0.0), y_sums(n_, 0.0), th_sums(nth_, 0.0);
  for (int dz = -kCellsToAverage; dz <= kCellsToAverage; ++dz) {
    const int th = wrap_index(th0 + dz, nth_);
    for (int dy = -kCellsToAverage; dy <= kCellsToAverage; ++dy) {
      const int y = wrap_index(y0 + dy, n_);
      for (int dx = -kCellsToAverage; dx <= kCellsToAverage; ++dx) {
        const int x = wrap_index(x0 + dx, n_);
        const double v = cells_[index(x, y, th)];
        x_sums[x] += v;
        y_sums[y] += v;
        th_sums[th] += v;
      }
    }
  }
  best_.x = circular_mean(x_sums, xy_sin_, xy_cos_);
  best_.y = circular_mean(y_sums, xy_sin_, xy_cos_);
  best_.th = circular_mean(th_sums, th_sin_, th_cos_);
}

}  // namespace ratslam
