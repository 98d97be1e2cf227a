#include "eval/image_quality.hpp"

#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace ratslam::eval {
namespace {

void check_nonempty(const cv::Mat& image, const char* what) {
  if (image.empty()) throw std::invalid_argument(std::string(what) + ": empty image");
}

}  // namespace

double image_entropy(const cv::Mat& image) {
  check_nonempty(image, "image_entropy");
  if (image.depth() != CV_8U) throw std::invalid_argument("image_entropy: image must be 8-bit");
  cv::Mat grey;
  if (image.channels() == 1)
    grey = image;
  else if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else
    throw std::invalid_argument("image_entropy: image must have 1, 3 or 4 channels");
  std::array<double, 256> histogram{};
  for (int r = 0; r < grey.rows; ++r) {
    const unsigned char* row = grey.ptr<unsigned char>(r);
    for (int c = 0; c < grey.cols; ++c) histogram[row[c]] += 1.0;
  }
  const double total = static_cast<double>(grey.total());
  double entropy = 0.0;
  for (double count : histogram) {
    if (count <= 0.0) continue;
    const double p = count / total;
    entropy -= p * std::log2(p);
  }
  return entropy;
}

double pixel_mean(const cv::Mat& image) {
  check_nonempty(image, "pixel_mean");
  const cv::Scalar per_channel = cv::mean(image);
  double sum = 0.0;
  for (int c = 0; c < image.channels(); ++c) sum += per_channel[c];
  return sum / image.channels();
}

double pixel_variance(const cv::Mat& image) {
  check_nonempty(image, "pixel_variance");
  cv::Mat values;
  image.reshape(1).convertTo(values, CV_64F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(values, mean, stddev);
  return stddev[0] * stddev[0];
}

double cosine_similarity(const cv::Mat& a, const cv::Mat& b) {
  check_nonempty(a, "cosine_similarity");
  check_nonempty(b, "cosine_similarity");
  if (a.size() != b.size() || a.type() != b.type())
    throw std::invalid_argument("cosine_similarity: the images differ in size or type");
  cv::Mat va, vb;
  a.reshape(1).convertTo(va, CV_64F);
  b.reshape(1).convertTo(vb, CV_64F);
  const double dot = va.dot(vb);
  const double na = std::sqrt(va.dot(va)), nb = std::sqrt(vb.dot(vb));
  if (na == 0.0 && nb == 0.0) return 1.0;
  if (na == 0.0 || nb == 0.0) return 0.0;
  return dot / (na * nb);
}

}  // namespace ratslam::eval
