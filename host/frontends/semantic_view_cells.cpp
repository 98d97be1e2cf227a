#include "frontends/semantic_view_cells.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/parameter_check.hpp"
#include "slam/angle_constants.hpp"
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
  // Detector frame k is the k-th frame recognised (a localised sequence's own numbering).
  last_boxes_ = detector_->detect(bgr, recognised_frames_++);
  last_objects_.clear();
  return decide(encoder_.encode(bgr, ChannelOrder::kBGR), last_boxes_, bgr.size(), false);
}

namespace {

// Little byte writer/reader for the state records (host byte order, as the store's blobs).
template <typename T>
void put(std::vector<std::uint8_t>& out, T value) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
  out.insert(out.end(), p, p + sizeof value);
}

class ByteReader {
 public:
  ByteReader(const std::vector<std::uint8_t>& bytes, std::string what)
      : bytes_(bytes), what_(std::move(what)) {}
  template <typename T>
  T get() {
    if (bytes_.size() - at_ < sizeof(T))
      throw std::invalid_argument("semantic view cells state: " + what_ + " is truncated");
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof value);
    at_ += sizeof value;
    return value;
  }
  std::string text(std::size_t length) {
    if (bytes_.size() - at_ < length)
      throw std::invalid_argument("semantic view cells state: " + what_ + " is truncated");
    std::string s(reinterpret_cast<const char*>(bytes_.data() + at_), length);
    at_ += length;
    return s;
  }
  //! A count of items of at least `item_bytes` each: no more than the bytes left can hold.
  std::size_t count(std::size_t item_bytes) {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > (bytes_.size() - at_) / item_bytes)
      throw std::invalid_argument("semantic view cells state: " + what_ + " is truncated (it " +
                                  "claims " + std::to_string(n) + " entries, more than it holds)");
    return static_cast<std::size_t>(n);
  }
  void expect_end() const {
    if (at_ != bytes_.size())
      throw std::invalid_argument("semantic view cells state: " + what_ + " has " +
                                  std::to_string(bytes_.size() - at_) + " bytes too many");
  }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::string what_;
  std::size_t at_ = 0;
};

// A state the semantic view cells can restore: their kind, from cell 0, one label descriptor
// per template.
void check_state_kind_and_records(const ViewCellsState& state) {
  if (state.kind != "semantic")
    throw std::invalid_argument("view cells of kind '" + state.kind +
                                "' cannot be restored as semantic templates");
  if (state.first != 0) throw std::invalid_argument("view cells restore must start at cell 0");
  if (state.annotations.size() != state.records.size())
    throw std::invalid_argument(
        "semantic view cells state: " + std::to_string(state.annotations.size()) +
        " label descriptors for " + std::to_string(state.records.size()) + " templates");
}

// The front-end record of a saved state: frames seen, the label vocabulary, each label's total.
struct FrontEndRecord {
  std::uint64_t frames = 0;
  LabelVocabulary vocabulary;
  std::vector<long long> totals;
};

FrontEndRecord read_front_end_record(const std::vector<std::uint8_t>& bytes) {
  ByteReader front(bytes, "the front-end record");
  FrontEndRecord r;
  r.frames = front.get<std::uint64_t>();
  const std::size_t labels = front.count(sizeof(std::uint64_t));
  for (std::size_t j = 0; j < labels; ++j) {
    const std::string name = front.text(front.count(1));
    if (r.vocabulary.id(name) != static_cast<int>(j))
      throw std::invalid_argument("semantic view cells state: label '" + name +
                                  "' is in the vocabulary twice");
  }
  r.totals.resize(front.count(sizeof(std::int64_t)));
  if (r.totals.size() > labels)
    throw std::invalid_argument("semantic view cells state: " + std::to_string(r.totals.size()) +
                                " label totals for " + std::to_string(labels) + " labels");
  for (long long& total : r.totals) {
    total = front.get<std::int64_t>();
    if (total < 0)
      throw std::invalid_argument("semantic view cells state: a label total is negative");
  }
  front.expect_end();
  return r;
}

// A saved template's label descriptor (`which` names the template in the messages), of at most
// `labels` label types.
SemanticDescriptor read_label_descriptor(const std::vector<std::uint8_t>& bytes,
                                         const std::string& which, std::size_t labels) {
  ByteReader annotation(bytes, "the label descriptor of " + which);
  SemanticDescriptor d;
  d.counts.resize(annotation.count(4 * sizeof(std::int32_t)));
  if (d.counts.size() > labels)
    throw std::invalid_argument("semantic view cells state: " + which + " counts " +
                                std::to_string(d.counts.size()) + " label types of " +
                                std::to_string(labels));
  for (std::array<int, 4>& quadrants : d.counts)
    for (int& c : quadrants) {
      c = annotation.get<std::int32_t>();
      if (c < 0)
        throw std::invalid_argument("semantic view cells state: " + which +
                                    " has a negative label count");
    }
  annotation.expect_end();
  return d;
}

}  // namespace

ViewCellsState SemanticViewCells::state(std::size_t first) const {
  ViewCellsState state;
  state.kind = "semantic";
  state.first = first;
  const std::size_t bytes = static_cast<std::size_t>(view_.template_x_size) * view_.template_y_size;
  for (std::size_t id = first; id < descriptors_.size(); ++id) {
    const std::uint8_t* pixels = pixels_.data() + id * bytes;
    state.records.emplace_back(pixels, pixels + bytes);
    std::vector<std::uint8_t> annotation;
    const SemanticDescriptor& d = descriptors_[id];
    put<std::uint64_t>(annotation, d.counts.size());
    for (const std::array<int, 4>& quadrants : d.counts)
      for (int c : quadrants) put<std::int32_t>(annotation, c);
    state.annotations.push_back(std::move(annotation));
  }
  put<std::uint64_t>(state.front_end, frames_);
  put<std::uint64_t>(state.front_end, vocabulary_.size());
  for (const std::string& name : vocabulary_.names()) {
    put<std::uint64_t>(state.front_end, name.size());
    state.front_end.insert(state.front_end.end(), name.begin(), name.end());
  }
  put<std::uint64_t>(state.front_end, label_totals_.size());
  for (long long total : label_totals_) put<std::int64_t>(state.front_end, total);
  return state;
}

void SemanticViewCells::restore(const ViewCellsState& state) {
  // Empty first, so a rejected state leaves no templates (as the interface promises).
  store_ = backend_->create_sad_store(sad_shape_of(view_));
  pixels_.clear();
  descriptors_.clear();
  vocabulary_ = LabelVocabulary();
  label_totals_.clear();
  frames_ = 0;
  recognised_frames_ = 0;
  last_semantic_.clear();
  last_boxes_.clear();
  last_objects_.clear();
  check_state_kind_and_records(state);

  FrontEndRecord front = read_front_end_record(state.front_end);
  const std::uint64_t frames = front.frames;
  if (frames < state.records.size())
    throw std::invalid_argument(
        "semantic view cells state: " + std::to_string(state.records.size()) +
        " templates from only " + std::to_string(frames) + " frames");

  const std::size_t bytes = static_cast<std::size_t>(view_.template_x_size) * view_.template_y_size;
  std::vector<std::uint8_t> pixels;
  std::vector<SemanticDescriptor> descriptors;
  for (std::size_t id = 0; id < state.records.size(); ++id) {
    const std::string which = "template " + std::to_string(id);
    if (state.records[id].size() != bytes)
      throw std::invalid_argument("semantic view cells state: " + which + " has " +
                                  std::to_string(state.records[id].size()) + " bytes, expected " +
                                  std::to_string(bytes));
    pixels.insert(pixels.end(), state.records[id].begin(), state.records[id].end());
    SemanticDescriptor d =
        read_label_descriptor(state.annotations[id], which, front.vocabulary.size());
    descriptors.push_back(std::move(d));
  }

  if (!descriptors.empty()) store_->append(pixels.data(), descriptors.size());
  pixels_ = std::move(pixels);
  descriptors_ = std::move(descriptors);
  vocabulary_ = std::move(front.vocabulary);
  label_totals_ = std::move(front.totals);
  frames_ = static_cast<std::size_t>(frames);
}

ViewMatch SemanticViewCells::process_template(const ViewTemplate& templ,
                                              const std::vector<detection::Detection>& boxes,
                                              cv::Size image_size) {
  return decide(templ, boxes, image_size, true);
}

// long: eq. 1-3 of Deng et al. in one pass: label weights, the coarse semantic filter, the
// fused error over the candidates, then a match or a new template.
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
  pixels_.insert(pixels_.end(), bytes.begin(), bytes.end());
  descriptors_.push_back(std::move(query));
  result.id = static_cast<int>(stored);
  result.is_new = true;
  return result;
}

}  // namespace ratslam::frontends
