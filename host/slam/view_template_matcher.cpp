#include "slam/view_template_matcher.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace ratslam {
namespace {

constexpr double kPi = 3.14159265358979323846;
// OpenRatSLAM widens the mean pre-filter by this much beyond vt_match_threshold.
constexpr double kMeanFilterSlack = 0.005;

void check_size(const ViewTemplate& templ, std::size_t expected, const char* what) {
  if (templ.pixels.size() != expected) {
    throw std::invalid_argument(std::string("ViewTemplateMatcher::") + what + ": template has " +
                                std::to_string(templ.pixels.size()) + " values, expected " +
                                std::to_string(expected));
  }
}

// SAD of one row segment: a[0..n) against b[0..n).
double row_sad(const double* a, const double* b, int n) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += std::fabs(a[i] - b[i]);
  return sum;
}

// Normal mode: query columns [S, X-S) against template columns [o, o+X-2S). Stops once the
// partial sum exceeds `bound` (it can then only lose).
double sad_shifted(const double* query, const double* templ, int cells_x, int cells_y, int shift,
                   int offset, double bound) {
  const int width = cells_x - 2 * shift;
  double sum = 0.0;
  for (int y = 0; y < cells_y && sum <= bound; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * cells_x;
    sum += row_sad(query + row + shift, templ + row + offset, width);
  }
  return sum;
}

// Panoramic mode: query column c against template column (c + o) mod X, all columns.
double sad_circular(const double* query, const double* templ, int cells_x, int cells_y, int offset,
                    double bound) {
  const int head = cells_x - offset;  // columns before the template index wraps
  double sum = 0.0;
  for (int y = 0; y < cells_y && sum <= bound; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * cells_x;
    sum += row_sad(query + row, templ + row + offset, head);
    sum += row_sad(query + row + head, templ + row, offset);
  }
  return sum;
}

}  // namespace

ViewTemplateMatcher::ViewTemplateMatcher(const ViewTemplateParams& params) : params_(params) {
  params_.validate();
}

TemplateMatch ViewTemplateMatcher::match(const ViewTemplate& query) const {
  const int cells_x = params_.template_x_size;
  const int cells_y = params_.template_y_size;
  const int shift = params_.vt_shift_match;
  const bool panoramic = params_.vt_panoramic;
  check_size(query, static_cast<std::size_t>(cells_x) * cells_y, "match");

  const int last_offset = panoramic ? cells_x - 1 : 2 * shift;
  const double mean_limit = params_.vt_match_threshold + kMeanFilterSlack;
  TemplateMatch best;
  double best_sad = std::numeric_limits<double>::infinity();
  for (std::size_t id = 0; id < templates_.size(); ++id) {
    const ViewTemplate& templ = templates_[id];  // by reference: no per-frame copies
    if (std::fabs(query.mean - templ.mean) > mean_limit) continue;
    for (int offset = 0; offset <= last_offset; offset += params_.vt_step_match) {
      const double sad = panoramic ? sad_circular(query.pixels.data(), templ.pixels.data(), cells_x,
                                                  cells_y, offset, best_sad)
                                   : sad_shifted(query.pixels.data(), templ.pixels.data(), cells_x,
                                                 cells_y, shift, offset, best_sad);
      if (sad < best_sad) {  // strict: ties keep the earlier id and offset
        best_sad = sad;
        best.template_id = static_cast<int>(id);
        best.offset = offset;
      }
    }
  }
  if (best.template_id < 0) return best;

  const int compared_columns = panoramic ? cells_x : cells_x - 2 * shift;
  best.error = best_sad / (static_cast<double>(compared_columns) * cells_y);
  if (panoramic) {
    best.relative_rad = 2.0 * kPi * best.offset / cells_x;
    if (best.relative_rad > kPi) best.relative_rad -= 2.0 * kPi;
  }
  return best;
}

int ViewTemplateMatcher::add(ViewTemplate templ) {
  check_size(templ, static_cast<std::size_t>(params_.template_x_size) * params_.template_y_size,
             "add");
  templates_.push_back(std::move(templ));
  return static_cast<int>(templates_.size()) - 1;
}

}  // namespace ratslam
