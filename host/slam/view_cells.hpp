// ViewCells: the local view cells of a front end. One frame in, one ViewMatch out: either a
// stored view cell is recognised or a new one is created. Front ends (raw SAD here; HSI, Gist,
// semantic later) implement this interface; the pose cells only see the ViewMatch.
#pragma once

#include <cstddef>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "slam/experience_map.hpp"
#include "slam/view_match.hpp"
#include "slam/view_template_encoder.hpp"
#include "slam/view_template_matcher.hpp"

namespace ratslam {

class ViewCells {
 public:
  virtual ~ViewCells() = default;
  //! Processes one camera frame (8-bit grey or colour in `order`).
  virtual ViewMatch process(const cv::Mat& image, ChannelOrder order) = 0;
  //! Number of view cells created so far.
  virtual std::size_t size() const = 0;
  //! How much of the store the scans read so far (front ends without a scan report zeros).
  virtual ViewScanStatistics scan_statistics() const { return {}; }
  //! Objects seen in the last processed frame, placed relative to the camera (experience_id is
  //! left unset): RatSlamSystem attaches them to the experience current after that frame.
  //! Front ends without a detector see none.
  virtual std::vector<MapObject> last_frame_objects() const { return {}; }
};

//! OpenRatSLAM's local view cells: encode, SAD-match against all templates, and create a new
//! template when the best error exceeds vt_match_threshold.
class TemplateViewCells final : public ViewCells {
 public:
  //! backend: where the templates live and the SAD scan runs (null: a cpu backend of its own).
  explicit TemplateViewCells(const ViewTemplateParams& params,
                             std::shared_ptr<engine::ComputeBackend> backend = nullptr);
  ViewMatch process(const cv::Mat& image, ChannelOrder order) override;
  std::size_t size() const override { return matcher_.size(); }
  ViewScanStatistics scan_statistics() const override { return matcher_.scan_statistics(); }

  //! Matching decision on an already encoded template (used by process and by tests).
  ViewMatch process_template(ViewTemplate templ);

  const ViewTemplateMatcher& matcher() const { return matcher_; }

 private:
  ViewTemplateEncoder encoder_;
  ViewTemplateMatcher matcher_;
};

}  // namespace ratslam
