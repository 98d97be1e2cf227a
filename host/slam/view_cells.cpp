#include "slam/view_cells.hpp"

#include <stdexcept>
#include <utility>

namespace ratslam {

TemplateViewCells::TemplateViewCells(const ViewTemplateParams& params,
                                     std::shared_ptr<engine::ComputeBackend> backend)
    : encoder_(params), matcher_(params, std::move(backend)) {}

ViewMatch TemplateViewCells::process(const cv::Mat& image, ChannelOrder order) {
  return process_template(encoder_.encode(image, order));
}

ViewMatch TemplateViewCells::recognise(const cv::Mat& image, ChannelOrder order) {
  return recognised(matcher_.match(encoder_.encode(image, order)));
}

ViewMatch TemplateViewCells::recognise_among(const cv::Mat& image, ChannelOrder order,
                                             const std::vector<int>& candidates) {
  return recognised(matcher_.match_among(encoder_.encode(image, order), candidates));
}

ViewMatch TemplateViewCells::recognised(const TemplateMatch& found) const {
  ViewMatch result;
  result.error = found.error;
  if (found.template_id >= 0 && found.error <= encoder_.params().vt_match_threshold) {
    result.id = found.template_id;
    result.relative_rad = found.relative_rad;
  }
  return result;
}

ViewCellsState TemplateViewCells::state(std::size_t first) const {
  ViewCellsState state;
  state.kind = "templates";
  state.first = first;
  const std::size_t bytes = static_cast<std::size_t>(encoder_.params().template_x_size) *
                            encoder_.params().template_y_size;
  if (first >= matcher_.size()) return state;
  std::vector<std::uint8_t> pixels((matcher_.size() - first) * bytes);
  matcher_.read_pixels(first, matcher_.size() - first, pixels.data());
  for (std::size_t k = 0; k < matcher_.size() - first; ++k)
    state.records.emplace_back(pixels.begin() + k * bytes, pixels.begin() + (k + 1) * bytes);
  return state;
}

void TemplateViewCells::restore(const ViewCellsState& state) {
  matcher_.clear();
  if (state.kind != "templates")
    throw std::invalid_argument("view cells of kind '" + state.kind +
                                "' cannot be restored as templates");
  if (state.first != 0) throw std::invalid_argument("view cells restore must start at cell 0");
  try {
    for (const std::vector<std::uint8_t>& record : state.records) matcher_.add_pixels(record);
  } catch (...) {
    matcher_.clear();
    throw;
  }
}

cv::Mat TemplateViewCells::template_image(int id) const {
  if (id < 0 || static_cast<std::size_t>(id) >= matcher_.size()) return {};
  const ViewTemplateParams& p = encoder_.params();
  cv::Mat image(p.template_y_size, p.template_x_size, CV_8UC1);  // continuous: X*Y bytes
  matcher_.read_pixels(static_cast<std::size_t>(id), 1, image.data);
  return image;
}

cv::Mat TemplateViewCells::frame_template_image(const cv::Mat& image, ChannelOrder order) const {
  const ViewTemplateParams& p = encoder_.params();
  const std::vector<std::uint8_t> bytes =
      ViewTemplateMatcher::quantise(encoder_.encode(image, order).pixels);
  return cv::Mat(p.template_y_size, p.template_x_size, CV_8UC1,
                 const_cast<std::uint8_t*>(bytes.data()))
      .clone();
}

ViewMatch TemplateViewCells::process_among(const cv::Mat& image, ChannelOrder order,
                                           const std::vector<int>& candidates) {
  ViewTemplate templ = encoder_.encode(image, order);
  const TemplateMatch found = matcher_.match_among(templ, candidates);
  return decide(found, std::move(templ));
}

ViewMatch TemplateViewCells::process_template(ViewTemplate templ) {
  const TemplateMatch found = matcher_.match(templ);
  return decide(found, std::move(templ));
}

ViewMatch TemplateViewCells::decide(const TemplateMatch& found, ViewTemplate templ) {
  ViewMatch result;
  result.error = found.error;
  if (found.template_id >= 0 && found.error <= encoder_.params().vt_match_threshold) {
    result.id = found.template_id;
    result.relative_rad = found.relative_rad;
    return result;
  }
  // No stored view is close enough: this view becomes a new cell, seen at heading 0.
  result.id = matcher_.add(std::move(templ));
  result.is_new = true;
  return result;
}

}  // namespace ratslam
