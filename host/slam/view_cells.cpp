#include "slam/view_cells.hpp"

#include <utility>

namespace ratslam {

TemplateViewCells::TemplateViewCells(const ViewTemplateParams& params,
                                     std::shared_ptr<engine::ComputeBackend> backend)
    : encoder_(params), matcher_(params, std::move(backend)) {}

ViewMatch TemplateViewCells::process(const cv::Mat& image, ChannelOrder order) {
  return process_template(encoder_.encode(image, order));
}

ViewMatch TemplateViewCells::process_template(ViewTemplate templ) {
  const TemplateMatch found = matcher_.match(templ);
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
