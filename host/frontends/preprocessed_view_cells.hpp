// View cells that pre-process each frame (HSI, FT saliency, ...) and then run OpenRatSLAM's
// template view cells (encode, SAD) on the result; and the matching `ratslam eval` front end.
#pragma once

#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "eval/eval_frontend.hpp"
#include "slam/view_cells.hpp"

namespace ratslam::frontends {

//! An 8-bit BGR frame in, an 8-bit image (grey or BGR) out.
using Preprocessor = std::function<cv::Mat(const cv::Mat&)>;

//! A fresh preprocessor for a named front end: "hsi" (HsiPreprocessor with config.hsi),
//! "ft" (ft_saliency), "raw" (identity). Throws std::invalid_argument otherwise.
Preprocessor make_preprocessor(const std::string& name, const SystemConfig& config);

class PreprocessedViewCells final : public ViewCells {
 public:
  PreprocessedViewCells(Preprocessor preprocess, const ViewTemplateParams& params,
                        std::shared_ptr<engine::ComputeBackend> backend = nullptr);
  //! RGB input is swapped to BGR before the preprocessor sees it.
  ViewMatch process(const cv::Mat& image, ChannelOrder order) override;
  std::size_t size() const override { return cells_.size(); }
  ViewScanStatistics scan_statistics() const override { return cells_.scan_statistics(); }
  ViewMatch recognise(const cv::Mat& image, ChannelOrder order) override;
  ViewCellsState state(std::size_t first = 0) const override { return cells_.state(first); }
  void restore(const ViewCellsState& state) override { cells_.restore(state); }

 private:
  cv::Mat preprocessed(const cv::Mat& image, ChannelOrder order) const;

  Preprocessor preprocess_;
  TemplateViewCells cells_;
};

//! `ratslam eval` front end ("raw", "hsi", "ft"): the preprocessor runs in add_frame (once per
//! frame, before the one encode), replay is the raw front end's on the encoded templates.
std::unique_ptr<eval::EvalFrontEnd> make_preprocessed_eval_frontend(const std::string& name,
                                                                    const SystemConfig& config);

}  // namespace ratslam::frontends
