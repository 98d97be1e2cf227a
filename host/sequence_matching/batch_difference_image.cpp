// The difference-matrix heat map: block averages accumulated per cell, drawn with OpenCV.
#include "sequence_matching/batch_difference_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace ratslam::sequence_matching {

BatchDifferenceImage::BatchDifferenceImage(std::size_t queries, std::size_t references,
                                           std::size_t max_side)
    : queries_(queries),
      references_(references),
      rows_(std::min(queries, std::max<std::size_t>(max_side, 1))),
      cols_(std::min(references, std::max<std::size_t>(max_side, 1))) {
  if (queries == 0 || references == 0)
    throw std::invalid_argument("BatchDifferenceImage: an empty matrix");
  sums_.assign(rows_ * cols_, 0.0);
  counts_.assign(rows_ * cols_, 0);
}

void BatchDifferenceImage::add_rows(std::size_t first, const float* rows, std::size_t count) {
  for (std::size_t q = 0; q < count && first + q < queries_; ++q) {
    const std::size_t r = query_cell(first + q);
    const float* row = rows + q * references_;
    for (std::size_t j = 0; j < references_; ++j) {
      const std::size_t i = r * cols_ + reference_cell(j);
      sums_[i] += row[j];
      ++counts_[i];
    }
  }
}

double BatchDifferenceImage::cell(std::size_t r, std::size_t c) const {
  const std::size_t i = r * cols_ + c;
  return counts_[i] ? sums_[i] / static_cast<double>(counts_[i]) : 0.0;
}

void BatchDifferenceImage::write_png(const std::vector<Dot>& dots, const std::string& title,
                                     const std::string& path) const {
  // Small matrices are enlarged (nearest cell) so the picture is readable.
  const int scale = std::max(1, static_cast<int>(480 / std::max(rows_, cols_)));
  const int width = static_cast<int>(cols_) * scale, height = static_cast<int>(rows_) * scale;
  const int left = 24, top = 36, bottom = 28, right = 12;

  // Grey levels over the range of the filled cells: dark = small distance (similar).
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < sums_.size(); ++i)
    if (counts_[i]) {
      const double v = sums_[i] / static_cast<double>(counts_[i]);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  cv::Mat grey(static_cast<int>(rows_), static_cast<int>(cols_), CV_8UC1, cv::Scalar(0));
  const double span = hi > lo ? hi - lo : 1.0;
  for (std::size_t r = 0; r < rows_; ++r)
    for (std::size_t c = 0; c < cols_; ++c)
      grey.at<std::uint8_t>(static_cast<int>(r), static_cast<int>(c)) =
          counts_[r * cols_ + c] ? cv::saturate_cast<std::uint8_t>(255.0 * (cell(r, c) - lo) / span)
                                 : 0;
  cv::Mat coloured;
  cv::applyColorMap(grey, coloured, cv::COLORMAP_VIRIDIS);
  cv::resize(coloured, coloured, {width, height}, 0, 0, cv::INTER_NEAREST);

  cv::Mat img(height + top + bottom, width + left + right, CV_8UC3, cv::Scalar(255, 255, 255));
  coloured.copyTo(img(cv::Rect(left, top, width, height)));
  const int radius = std::max(1, scale / 2);
  for (const Dot& d : dots) {
    if (d.query >= queries_ || d.reference >= references_) continue;
    const cv::Point centre(left + static_cast<int>(reference_cell(d.reference)) * scale + scale / 2,
                           top + static_cast<int>(query_cell(d.query)) * scale + scale / 2);
    const cv::Scalar colour = d.kind == Dot::Kind::kTrue    ? cv::Scalar(80, 220, 80)
                              : d.kind == Dot::Kind::kFalse ? cv::Scalar(40, 40, 255)
                                                            : cv::Scalar(255, 255, 255);
    cv::circle(img, centre, radius, colour, cv::FILLED);
  }
  cv::putText(img, title, {left, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::putText(img, "references ->", {left, top + height + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, "q", {6, top + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", img, bytes)) throw std::runtime_error("cannot encode '" + path + "'");
  write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace ratslam::sequence_matching
