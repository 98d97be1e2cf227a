#include "frontends/semantic_view_cells.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <utility>

#include "slam/angle_constants.hpp"
#include "slam/parameter_check.hpp"
#include "slam/view_template_matcher.hpp"

namespace ratslam::frontends {
namespace {

cv::Mat to_bgr(const cv::Mat& image, ChannelOrder order) {
  cv::Mat bgr = image;
  if (image.channels() == 1)
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else if (image.channels() == 4)
    cv::cvtColor(image, bgr, order == ChannelOrder::kRGB ? cv::COLOR_RGBA2BGR : cv::COLOR_BGRA2BGR);
  else if (order == ChannelOrder::kRGB)
    cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

}  // namespace

void SemanticParams::validate() const {
  check_rule(alpha >= 0 && std::isfinite(alpha), "semantic_alpha", "must be >= 0 and finite");
  check_rule(beta > 0 && std::isfinite(beta), "semantic_beta", "must be > 0 and finite");
  check_range("semantic_coarse_threshold", coarse_threshold, 0.0, 4.0);
  check_range("semantic_recent_templates_excluded", recent_templates_excluded, 0, 1000000);
  check_range("semantic_min_label_count", min_label_count, 0LL, 1000000000LL);
  placement.validate();
}

SemanticViewCells::SemanticViewCells(const ViewTemplateParams& view, const SemanticParams& params,
                                     std::shared_ptr<detection::ObjectDetector> detector,
                                     std::shared_ptr<engine::ComputeBackend> backend,
                                     DepthSource depth)
    : view_((view.validate(), view)),
      params_((params.validate(), params)),
      encoder_(view_),
      detector_(std::move(detector)),
      backend_(backend ? std::move(backend) : engine::create_backend(engine::BackendKind::kCpu)),
      store_(backend_->create_sad_store(sad_shape_of(view_))),
      query_options_(sad_query_of(view_)),
      depth_(std::move(depth)) {}

ViewMatch SemanticViewCells::process(const cv::Mat& image, ChannelOrder order) {
  if (!detector_) throw std::logic_error("SemanticViewCells::process needs a detector");
  const cv::Mat bgr = to_bgr(image, order);
  const std::size_t frame = frames_;
  last_boxes_ = detector_->detect(bgr, frame);
  const ViewMatch match =
      process_template(encoder_.encode(bgr, ChannelOrder::kBGR), last_boxes_, bgr.size());
  last_objects_.clear();
  const cv::Mat depth = depth_ ? depth_(frame) : cv::Mat();
  for (const detection::Detection& box : last_boxes_) {
    MapObject o = depth.empty() ? place_from_bearing(box, bgr.size(), params_.placement)
                                : place_from_depth(box, bgr.size(), depth, params_.placement);
    o.frame = frame;
    last_objects_.push_back(std::move(o));
  }
  return match;
}

ViewMatch SemanticViewCells::recognise(const cv::Mat& image, ChannelOrder order) {
  if (!detector_) throw std::logic_error("SemanticViewCells::recognise needs a detector");
  const cv::Mat bgr = to_bgr(image, order);
  last_boxes_ = detector_->detect(bgr, frames_);
  last_objects_.clear();
  return decide(encoder_.encode(bgr, ChannelOrder::kBGR), last_boxes_, bgr.size(), false);
}

ViewCellsState SemanticViewCells::state(std::size_t) const {
  throw std::logic_error(
      "the semantic front end cannot be saved in a map store yet (its labels and label totals "
      "have no store records)");
}

void SemanticViewCells::restore(const ViewCellsState&) {
  throw std::logic_error("the semantic front end cannot be restored from a map store yet");
}

ViewMatch SemanticViewCells::process_template(const ViewTemplate& templ,
                                              const std::vector<detection::Detection>& boxes,
                                              cv::Size image_size) {
  return decide(templ, boxes, image_size, true);
}

ViewMatch SemanticViewCells::decide(const ViewTemplate& templ,
                                    const std::vector<detection::Detection>& boxes,
                                    cv::Size image_size, bool learn) {
  if (learn) ++frames_;
  const std::size_t expected =
      static_cast<std::size_t>(view_.template_x_size) * view_.template_y_size;
  if (templ.pixels.size() != expected)
    throw std::invalid_argument("SemanticViewCells: template has " +
                                std::to_string(templ.pixels.size()) + " values, expected " +
                                std::to_string(expected));
  // Without learning (localise) the query's labels count towards eq. 2 only for this query,
  // and every stored template is eligible: the stored map has no "recent" templates.
  SemanticDescriptor query = make_semantic_descriptor(boxes, image_size, vocabulary_);
  std::vector<long long> totals = label_totals_;
  totals.resize(vocabulary_.size(), 0);
  for (std::size_t j = 0; j < query.counts.size(); ++j)
    for (int q = 0; q < 4; ++q) totals[j] += query.counts[j][q];
  const std::vector<double> weights = label_weights(totals, params_.min_label_count);
  if (learn) label_totals_ = totals;

  const std::size_t stored = descriptors_.size();
  const std::size_t recent = static_cast<std::size_t>(params_.recent_templates_excluded);
  const std::size_t eligible = !learn ? stored : stored > recent ? stored - recent : 0;
  last_semantic_.assign(stored, -1.0);
  bool any_candidate = false;
  for (std::size_t t = 0; t < eligible; ++t) {
    last_semantic_[t] = semantic_dissimilarity(query, descriptors_[t], weights);
    any_candidate = any_candidate || last_semantic_[t] <= params_.coarse_threshold;
  }

  const std::vector<std::uint8_t> bytes = ViewTemplateMatcher::quantise(templ.pixels);
  ViewMatch result;
  if (any_candidate) {
    engine::SadPerTemplate per;
    const engine::SadMatch scan = store_->match(bytes.data(), query_options_, &per);
    statistics_.templates_scanned += stored;
    statistics_.templates_read += scan.templates_read;
    const double norm = 255.0 * store_->shape().compared_pixels();
    int best = -1;
    double best_err = 0.0;
    for (std::size_t t = 0; t < eligible; ++t) {
      if (last_semantic_[t] > params_.coarse_threshold) continue;
      if (per.sad[t] == engine::SadMatch::kNoMatch) continue;  // mean prefilter
      const double err = params_.alpha * last_semantic_[t] + params_.beta * (per.sad[t] / norm);
      if (best < 0 || err < best_err) {
        best = static_cast<int>(t);
        best_err = err;
      }
    }
    if (best >= 0) {
      result.error = best_err / params_.beta;
      if (result.error <= view_.vt_match_threshold) {
        result.id = best;
        if (view_.vt_panoramic) {
          result.relative_rad = 2.0 * kPi * per.offset[best] / view_.template_x_size;
          if (result.relative_rad > kPi) result.relative_rad -= 2.0 * kPi;
        }
        return result;
      }
    }
  }
  if (!learn) {
    result.id = -1;
    return result;
  }
  store_->append(bytes.data(), 1);
  descriptors_.push_back(std::move(query));
  result.id = static_cast<int>(stored);
  result.is_new = true;
  return result;
}

}  // namespace ratslam::frontends
