#include "slam/pose_cell_params.hpp"

#include <cmath>
#include <string>

#include "common/parameter_check.hpp"

namespace ratslam {
namespace {

// Grid size limits: the network keeps two full copies of the grid as doubles, so 2^24 cells is
// already 256 MiB; anything larger is a configuration mistake, not a map.
constexpr int kMaxDimXy = 1024;
constexpr int kMaxDimTh = 3600;
constexpr long long kMaxCells = 1LL << 24;

void check_positive(const char* key, double value) {
  check_rule(std::isfinite(value) && value > 0.0, key,
             "must be a finite number > 0, got " + std::to_string(value));
}

void check_non_negative(const char* key, double value) {
  check_rule(std::isfinite(value) && value >= 0.0, key,
             "must be a finite number >= 0, got " + std::to_string(value));
}

// A kernel cube is centred on a cell (odd side) and must not wrap onto itself on any axis.
void check_kernel(const char* key, int side, int dim_xy, int dim_th) {
  check_range(key, side, 1, kMaxDimTh);
  check_rule(side % 2 == 1, key, "must be odd, got " + std::to_string(side));
  check_rule(side <= dim_xy && side <= dim_th, key,
             "must not exceed pc_dim_xy (" + std::to_string(dim_xy) + ") or pc_dim_th (" +
                 std::to_string(dim_th) + "), got " + std::to_string(side));
}

}  // namespace

void PoseCellParams::validate() const {
  check_range("pc_dim_xy", pc_dim_xy, 1, kMaxDimXy);
  check_range("pc_dim_th", pc_dim_th, 1, kMaxDimTh);
  const long long cells = static_cast<long long>(pc_dim_xy) * pc_dim_xy * pc_dim_th;
  check_rule(cells <= kMaxCells, "pc_dim_xy",
             "pc_dim_xy^2 * pc_dim_th = " + std::to_string(cells) + " cells exceeds the limit of " +
                 std::to_string(kMaxCells));
  check_kernel("pc_w_e_dim", pc_w_e_dim, pc_dim_xy, pc_dim_th);
  check_positive("pc_w_e_var", pc_w_e_var);
  check_kernel("pc_w_i_dim", pc_w_i_dim, pc_dim_xy, pc_dim_th);
  check_positive("pc_w_i_var", pc_w_i_var);
  check_non_negative("pc_global_inhib", pc_global_inhib);
  check_positive("pc_cell_x_size", pc_cell_x_size);
  check_non_negative("pc_vt_inject_energy", pc_vt_inject_energy);
  check_non_negative("pc_vt_restore", pc_vt_restore);
  check_non_negative("vt_active_decay", vt_active_decay);
  check_positive("exp_delta_pc_threshold", exp_delta_pc_threshold);
  check_non_negative("exp_anchor_energy", exp_anchor_energy);
  check_non_negative("exp_anchor_uniqueness", exp_anchor_uniqueness);
  check_range("exp_anchor_window", exp_anchor_window, 0, 1000000);
  check_rule(exp_localise == "nearest" || exp_localise == "mapping", "exp_localise",
             "must be nearest or mapping, got '" + exp_localise + "'");
  anchor_kind();
}

ExperienceAnchorKind PoseCellParams::anchor_kind() const {
  if (exp_anchor == "template") return ExperienceAnchorKind::kTemplate;
  if (exp_anchor == "inject") return ExperienceAnchorKind::kInject;
  if (exp_anchor == "reseat") return ExperienceAnchorKind::kReseat;
  check_rule(false, "exp_anchor", "must be template, inject or reseat, got '" + exp_anchor + "'");
  return ExperienceAnchorKind::kTemplate;
}

}  // namespace ratslam
