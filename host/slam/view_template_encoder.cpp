#include "slam/view_template_encoder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ratslam {
namespace {

void check_encoder_input(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("ViewTemplateEncoder: empty image");
  if (image.depth() != CV_8U) {
    throw std::invalid_argument("ViewTemplateEncoder: image must be 8-bit, got depth " +
                                std::to_string(image.depth()));
  }
  const int channels = image.channels();
  if (channels != 1 && channels != 3 && channels != 4) {
    throw std::invalid_argument("ViewTemplateEncoder: image must have 1, 3 or 4 channels, got " +
                                std::to_string(channels));
  }
}

// Resolves one crop axis ([lo, hi), hi == -1 meaning the image extent) and checks it fits.
void resolve_axis(const char* axis, int lo, int hi, int extent, int cells, int* start,
                  int* length) {
  const int end = hi == -1 ? extent : hi;
  // Named by the INI keys a user sets, not by this class.
  const std::string keys = std::string("[ratslam] image_crop_") + axis + "_min/image_crop_" + axis +
                           "_max = " + std::to_string(lo) + "/" + std::to_string(hi);
  const char* dimension = axis[0] == 'x' ? "width" : "height";
  if (lo >= extent || end > extent) {
    throw std::invalid_argument(keys + " lies outside the image " + dimension + " of " +
                                std::to_string(extent) +
                                " px (set the crop in the config, or --no-crop for the whole "
                                "image)");
  }
  if (end - lo < cells) {
    throw std::invalid_argument(keys + " crops " + std::to_string(end - lo) + " px, fewer than " +
                                "template_" + axis + "_size = " + std::to_string(cells));
  }
  *start = lo;
  *length = end - lo;
}

cv::Rect crop_rect(const ViewTemplateParams& p, cv::Size size) {
  cv::Rect rect;
  resolve_axis("x", p.image_crop_x_min, p.image_crop_x_max, size.width, p.template_x_size, &rect.x,
               &rect.width);
  resolve_axis("y", p.image_crop_y_min, p.image_crop_y_max, size.height, p.template_y_size, &rect.y,
               &rect.height);
  return rect;
}

// Sum of one pixel's first three channels (or its grey value); alpha is ignored.
std::uint64_t block_sum(const cv::Mat& crop, int x0, int y0, int width, int height) {
  const int channels = crop.channels();
  const int summed = std::min(channels, 3);
  std::uint64_t sum = 0;
  for (int y = y0; y < y0 + height; ++y) {
    const std::uint8_t* row = crop.ptr<std::uint8_t>(y);
    for (int x = x0; x < x0 + width; ++x) {
      for (int c = 0; c < summed; ++c) sum += row[x * channels + c];
    }
  }
  return sum;
}

// Block averages of the crop into X*Y cells; pixels beyond the last whole block are dropped.
std::vector<double> block_average(const cv::Mat& crop, int cells_x, int cells_y) {
  const int block_w = crop.cols / cells_x;
  const int block_h = crop.rows / cells_y;
  const double full_scale = 255.0 * std::min(crop.channels(), 3) * block_w * block_h;
  std::vector<double> pixels(static_cast<std::size_t>(cells_x) * cells_y);
  for (int by = 0; by < cells_y; ++by) {
    for (int bx = 0; bx < cells_x; ++bx) {
      const std::uint64_t sum = block_sum(crop, bx * block_w, by * block_h, block_w, block_h);
      pixels[bx + static_cast<std::size_t>(by) * cells_x] = static_cast<double>(sum) / full_scale;
    }
  }
  return pixels;
}

double mean_of(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

void normalise_global(std::vector<double>& pixels, double target_mean) {
  const double mean = mean_of(pixels);
  if (mean <= 0.0) return;  // all black: nothing to scale
  for (double& p : pixels) p = std::clamp(p * target_mean / mean, 0.0, 1.0);
}

// Mean and population std of the (2r+1)^2 neighbourhood of (x, y), edges clamped.
void patch_stats(const std::vector<double>& src, int cells_x, int cells_y, int x, int y, int r,
                 double* mean, double* stddev) {
  auto at = [&](int dx, int dy) {
    const int cx = std::clamp(x + dx, 0, cells_x - 1);
    const int cy = std::clamp(y + dy, 0, cells_y - 1);
    return src[cx + static_cast<std::size_t>(cy) * cells_x];
  };
  const double count = static_cast<double>(2 * r + 1) * (2 * r + 1);
  double sum = 0.0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) sum += at(dx, dy);
  *mean = sum / count;
  // Two passes, so a flat patch gives exactly zero spread.
  double squares = 0.0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) squares += (at(dx, dy) - *mean) * (at(dx, dy) - *mean);
  *stddev = std::sqrt(squares / count);
}

void normalise_patches(std::vector<double>& pixels, int cells_x, int cells_y, int radius,
                       double min_std) {
  const std::vector<double> src = pixels;            // statistics come from the unmodified values
  const double floor_std = std::max(min_std, 1e-9);  // OpenRatSLAM's 0 floor divides 0/0
  for (int y = 0; y < cells_y; ++y) {
    for (int x = 0; x < cells_x; ++x) {
      double mean = 0.0;
      double stddev = 0.0;
      patch_stats(src, cells_x, cells_y, x, y, radius, &mean, &stddev);
      double& p = pixels[x + static_cast<std::size_t>(y) * cells_x];
      p = stddev < floor_std ? 0.5 : std::clamp(((p - mean) / stddev + 3.0) / 6.0, 0.0, 1.0);
    }
  }
}

}  // namespace

ViewTemplateEncoder::ViewTemplateEncoder(const ViewTemplateParams& params) : params_(params) {
  params_.validate();
}

// The channel sum is the same for BGR and RGB, so the order needs no handling here.
ViewTemplate ViewTemplateEncoder::encode(const cv::Mat& image, ChannelOrder /*order*/) const {
  check_encoder_input(image);
  const cv::Mat crop = image(crop_rect(params_, image.size()));
  const int cells_x = params_.template_x_size;
  const int cells_y = params_.template_y_size;
  ViewTemplate templ;
  templ.pixels = block_average(crop, cells_x, cells_y);
  if (params_.vt_normalisation > 0.0) normalise_global(templ.pixels, params_.vt_normalisation);
  if (params_.vt_patch_normalise > 0) {
    normalise_patches(templ.pixels, cells_x, cells_y, params_.vt_patch_normalise,
                      params_.vt_min_patch_normalisation_std);
  }
  templ.mean = mean_of(templ.pixels);
  return templ;
}

}  // namespace ratslam
