// Semantic-pixel view cells (Deng et al. 2023, section 3.3). Each view template stores the
// frame's labelled boxes next to its pixels. A query is matched in three steps:
//   1. no matching against the recent_templates_excluded most recently stored templates (a frame
//      closes no loop with the frames just before it);
//   2. semantic coarse matching: templates whose Vt_s (eq. 3) to the query exceeds
//      coarse_threshold are excluded;
//   3. the fused error Vt_err = alpha * Vt_s + beta * Vt_p (eq. 4), Vt_p the SAD error of
//      OpenRatSLAM's template matching (mean |diff| over the best column shift, computed by the
//      compute backend), is minimised over the rest (ties: lowest id).
// The best template is recognised when Vt_err <= beta * vt_match_threshold, otherwise the frame
// becomes a new template. The paper gives no threshold value; this one makes the decision
// OpenRatSLAM's SAD rule whenever the label descriptors agree (Vt_s = 0; e.g. frames with no
// detections), and ViewMatch::error reports Vt_err / beta on the same scale as vt_match_threshold.
//
// The engine scans every stored template (it has no subset scan), so the coarse exclusion
// changes the decision, not the SAD work; the mean prefilter (|mean - mean_t| >
// vt_match_threshold + 0.005 skips t) stays exact because alpha * Vt_s >= 0.
//
// The label totals c_j of eq. 2 count the boxes of every frame processed so far (the query's
// included), so a label is "rare" until it has been seen min_label_count times.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "detection/detection.hpp"
#include "frontends/object_placement.hpp"
#include "frontends/semantic_descriptor.hpp"
#include "ratslam/engine/backend.hpp"
#include "slam/view_cells.hpp"
#include "slam/view_template_encoder.hpp"
#include "slam/view_template_params.hpp"

namespace ratslam::frontends {

struct SemanticParams {
  //! Eq. 4 weight of the semantic term Vt_s (paper: 0.9 New College left, 0.8 City Centre left,
  //! 0.9 / 0.8 on the right images).
  double alpha = 0.9;
  //! Eq. 4 weight of the SAD term Vt_p (paper: 0.09, 0.01, 0.05, 0.09 on the four sets).
  double beta = 0.09;
  //! Templates with Vt_s above this (range [0, 4]) are excluded before the fused comparison.
  //! The paper gives no value; with the default alpha, beta any Vt_s above
  //! beta / alpha * vt_match_threshold cannot match anyway.
  double coarse_threshold = 1.0;
  //! The most recent templates a query is never matched against (paper: "recently saved", no
  //! number given). 0 disables the rule.
  int recent_templates_excluded = 5;
  //! Eq. 2: a label type seen fewer times than this weighs 0 ("c_j -> 0").
  long long min_label_count = 3;
  //! Where detected objects are placed (depth or bearing; camera field of view).
  ObjectPlacementParams placement;

  void validate() const;  //!< throws ParameterError naming the field
};

class SemanticViewCells final : public ViewCells {
 public:
  //! Depth image aligned with colour frame `frame` (0-based); an empty Mat: no depth there.
  using DepthSource = std::function<cv::Mat(std::size_t frame)>;

  //! detector: runs on every frame in process() (may be null when only process_template is
  //! used). backend: where the templates live and SAD runs (null: a cpu backend of its own).
  SemanticViewCells(const ViewTemplateParams& view, const SemanticParams& params,
                    std::shared_ptr<detection::ObjectDetector> detector,
                    std::shared_ptr<engine::ComputeBackend> backend = nullptr,
                    DepthSource depth = nullptr);

  //! Detects, encodes, matches; then places the frame's boxes (last_frame_objects).
  ViewMatch process(const cv::Mat& image, ChannelOrder order) override;
  std::size_t size() const override { return descriptors_.size(); }
  ViewScanStatistics scan_statistics() const override { return statistics_; }
  std::vector<MapObject> last_frame_objects() const override { return last_objects_; }
  //! The fused decision without learning: every stored template is eligible, none is made.
  //! The detector sees the recognised frames numbered 0, 1, 2, ... (their own sequence).
  ViewMatch recognise(const cv::Mat& image, ChannelOrder order) override;
  //! Kind "semantic". Record i: template first + i's X*Y 8-bit pixels (as TemplateViewCells).
  //! Annotation i: its descriptor U, a uint64 type count n and n x 4 int32 counts (quadrants
  //! lu, ld, ru, rd). front_end: uint64 frames learned from, uint64 vocabulary size V, V labels
  //! (uint64 byte length, UTF-8 bytes) in type-id order, uint64 total count T <= V, T int64
  //! totals c_j. All little-endian as on the host. The recent-template exclusion needs nothing
  //! more: it depends only on the number of templates.
  ViewCellsState state(std::size_t first = 0) const override;
  //! Throws std::invalid_argument naming the bad part (and then holds no templates).
  void restore(const ViewCellsState& state) override;

  //! The matching decision for an already encoded template and its boxes (image_size: the frame
  //! the boxes are in). Used by process and by the eval front end's replay.
  ViewMatch process_template(const ViewTemplate& templ,
                             const std::vector<detection::Detection>& boxes, cv::Size image_size);

  const std::vector<detection::Detection>& last_detections() const { return last_boxes_; }
  const LabelVocabulary& vocabulary() const { return vocabulary_; }
  //! U of stored template `id`.
  const SemanticDescriptor& descriptor(int id) const { return descriptors_.at(id); }
  //! Vt_s of the last query to every stored template it was compared with (-1: not eligible).
  const std::vector<double>& last_semantic_errors() const { return last_semantic_; }

 private:
  ViewMatch decide(const ViewTemplate& templ, const std::vector<detection::Detection>& boxes,
                   cv::Size image_size, bool learn);

  ViewTemplateParams view_;
  SemanticParams params_;
  ViewTemplateEncoder encoder_;
  std::shared_ptr<detection::ObjectDetector> detector_;
  std::shared_ptr<engine::ComputeBackend> backend_;
  std::unique_ptr<engine::SadTemplateStore> store_;
  std::vector<std::uint8_t> pixels_;  // every template's 8-bit pixels, contiguous (for state())
  engine::SadQuery query_options_;
  DepthSource depth_;
  LabelVocabulary vocabulary_;
  std::vector<long long> label_totals_;
  std::vector<SemanticDescriptor> descriptors_;
  std::vector<double> last_semantic_;
  std::vector<detection::Detection> last_boxes_;
  std::vector<MapObject> last_objects_;
  ViewScanStatistics statistics_;
  std::size_t frames_ = 0;             // frames learned from (process, process_template)
  std::size_t recognised_frames_ = 0;  // frames recognise() was given
};

}  // namespace ratslam::frontends
