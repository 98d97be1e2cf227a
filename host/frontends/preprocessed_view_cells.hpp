// View cells that pre-process each frame (HSI, FT saliency, ...) and then run OpenRatSLAM's
// template view cells (encode, SAD) on the result. (The matching `ratslam eval` front end:
// eval/preprocessed_eval_frontend.hpp.)
#pragma once

#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "frontends/hsi_params.hpp"
#include "slam/view_cells.hpp"

namespace ratslam::frontends {

//! An 8-bit BGR frame in, an 8-bit image (grey or BGR) out.
using Preprocessor = std::function<cv::Mat(const cv::Mat&)>;

//! The HSI front end's stage (HsiPreprocessor with `hsi`), a fresh one.
Preprocessor hsi_preprocessor(const HsiPreprocessorParams& hsi);
//! The FT front end's stage: frequency-tuned saliency (ft_saliency).
Preprocessor ft_preprocessor();

class PreprocessedViewCells final : public ViewCells {
 public:
  PreprocessedViewCells(Preprocessor preprocess, const ViewTemplateParams& params,
                        std::shared_ptr<engine::ComputeBackend> backend = nullptr);
  //! RGB input is swapped to BGR before the preprocessor sees it.
  ViewMatch process(const cv::Mat& image, ChannelOrder order) override;
  //! The preprocessed frame against the candidate templates only (TemplateViewCells').
  ViewMatch process_among(const cv::Mat& image, ChannelOrder order,
                          const std::vector<int>& candidates) override;
  bool restricts_to_candidates() const override { return true; }
  std::size_t size() const override { return cells_.size(); }
  ViewScanStatistics scan_statistics() const override { return cells_.scan_statistics(); }
  ViewMatch recognise(const cv::Mat& image, ChannelOrder order) override;
  ViewMatch recognise_among(const cv::Mat& image, ChannelOrder order,
                            const std::vector<int>& candidates) override;
  ViewCellsState state(std::size_t first = 0) const override { return cells_.state(first); }
  void restore(const ViewCellsState& state) override { cells_.restore(state); }
  //! The stored template; the current frame's is left empty (the preprocessor may keep state,
  //! so the view must not run it a second time).
  cv::Mat template_image(int id) const override { return cells_.template_image(id); }

 private:
  cv::Mat preprocessed(const cv::Mat& image, ChannelOrder order) const;

  Preprocessor preprocess_;
  TemplateViewCells cells_;
};

}  // namespace ratslam::frontends
