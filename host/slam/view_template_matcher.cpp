#include "slam/view_template_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "slam/angle_constants.hpp"

namespace ratslam {
namespace {

// OpenRatSLAM widens the mean pre-filter by this much beyond vt_match_threshold.
constexpr double kMeanFilterSlack = 0.005;

}  // namespace

engine::SadShape sad_shape_of(const ViewTemplateParams& p) {
  engine::SadShape shape;
  shape.width = p.template_x_size;
  shape.height = p.template_y_size;
  shape.shift = p.vt_panoramic ? 0 : p.vt_shift_match;
  shape.step = p.vt_step_match;
  shape.panoramic = p.vt_panoramic;
  return shape;
}

engine::SadQuery sad_query_of(const ViewTemplateParams& p) {
  // |mean - mean_t| > limit on means of X*Y values in [0,1] is |sum - sum_t| > limit*255*X*Y on
  // the 8-bit sums; floor keeps a template whose difference equals the limit.
  engine::SadQuery query;
  const double pixels = static_cast<double>(p.template_x_size) * p.template_y_size;
  query.max_sum_difference = static_cast<std::uint64_t>(
      std::floor((p.vt_match_threshold + kMeanFilterSlack) * 255.0 * pixels));
  return query;
}

ViewTemplateMatcher::ViewTemplateMatcher(const ViewTemplateParams& params,
                                         std::shared_ptr<engine::ComputeBackend> backend)
    : params_((params.validate(), params)),
      backend_(backend ? std::move(backend) : engine::create_backend(engine::BackendKind::kCpu)),
      store_(backend_->create_sad_store(sad_shape_of(params_))),
      query_options_(sad_query_of(params_)) {}

void ViewTemplateMatcher::check_size(const ViewTemplate& templ, const char* what) const {
  const std::size_t expected =
      static_cast<std::size_t>(params_.template_x_size) * params_.template_y_size;
  if (templ.pixels.size() != expected)
    throw std::invalid_argument(std::string("ViewTemplateMatcher::") + what + ": template has " +
                                std::to_string(templ.pixels.size()) + " values, expected " +
                                std::to_string(expected));
}

std::vector<std::uint8_t> ViewTemplateMatcher::quantise(const std::vector<double>& values) {
  std::vector<std::uint8_t> bytes(values.size());
  std::transform(values.begin(), values.end(), bytes.begin(), [](double v) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(v * 255.0), 0L, 255L));
  });
  return bytes;
}

TemplateMatch ViewTemplateMatcher::match(const ViewTemplate& query) const {
  check_size(query, "match");
  const std::vector<std::uint8_t> bytes = quantise(query.pixels);
  const engine::SadMatch found = store_->match(bytes.data(), query_options_);
  statistics_.templates_scanned += store_->size();
  statistics_.templates_read += found.templates_read;
  return to_template_match(found);
}

TemplateMatch ViewTemplateMatcher::match_among(const ViewTemplate& query,
                                               const std::vector<int>& ids) const {
  check_size(query, "match_among");
  ids_.resize(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] < 0)
      throw std::invalid_argument("ViewTemplateMatcher::match_among: template id " +
                                  std::to_string(ids[i]));
    ids_[i] = static_cast<std::uint32_t>(ids[i]);
  }
  const std::vector<std::uint8_t> bytes = quantise(query.pixels);
  const engine::SadMatch found =
      store_->match_among(bytes.data(), query_options_, ids_.data(), ids_.size());
  statistics_.templates_scanned += store_->size();
  statistics_.templates_read += found.templates_read;
  return to_template_match(found);
}

TemplateMatch ViewTemplateMatcher::to_template_match(const engine::SadMatch& found) const {
  TemplateMatch best;
  if (found.template_index < 0) return best;
  best.template_id = static_cast<int>(found.template_index);
  best.offset = found.offset;
  best.error = found.sad / (255.0 * store_->shape().compared_pixels());
  if (params_.vt_panoramic) {
    best.relative_rad = 2.0 * kPi * found.offset / params_.template_x_size;
    if (best.relative_rad > kPi) best.relative_rad -= 2.0 * kPi;
  }
  return best;
}

int ViewTemplateMatcher::add(const ViewTemplate& templ) {
  check_size(templ, "add");
  const std::vector<std::uint8_t> bytes = quantise(templ.pixels);
  const int id = static_cast<int>(store_->size());
  store_->append(bytes.data(), 1);
  return id;
}

int ViewTemplateMatcher::add_pixels(const std::vector<std::uint8_t>& bytes) {
  const std::size_t expected =
      static_cast<std::size_t>(params_.template_x_size) * params_.template_y_size;
  if (bytes.size() != expected)
    throw std::invalid_argument("ViewTemplateMatcher::add_pixels: template has " +
                                std::to_string(bytes.size()) + " bytes, expected " +
                                std::to_string(expected));
  const int id = static_cast<int>(store_->size());
  store_->append(bytes.data(), 1);
  return id;
}

void ViewTemplateMatcher::clear() {
  store_ = backend_->create_sad_store(sad_shape_of(params_));
  statistics_ = {};
}

std::vector<std::uint8_t> ViewTemplateMatcher::pixels(int id) const {
  if (id < 0 || static_cast<std::size_t>(id) >= size())
    throw std::out_of_range("view template " + std::to_string(id) + " does not exist");
  std::vector<std::uint8_t> out(static_cast<std::size_t>(params_.template_x_size) *
                                params_.template_y_size);
  store_->read(static_cast<std::size_t>(id), 1, out.data());
  return out;
}

void ViewTemplateMatcher::read_pixels(std::size_t first, std::size_t count,
                                      std::uint8_t* out) const {
  store_->read(first, count, out);
}

ViewTemplate ViewTemplateMatcher::at(int id) const {
  const std::vector<std::uint8_t> bytes = pixels(id);
  const std::size_t count =
      static_cast<std::size_t>(params_.template_x_size) * params_.template_y_size;
  ViewTemplate templ;
  templ.pixels.resize(count);
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) sum += templ.pixels[i] = bytes[i] / 255.0;
  templ.mean = sum / static_cast<double>(count);
  return templ;
}

}  // namespace ratslam
