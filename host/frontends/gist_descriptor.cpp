#include "frontends/gist_descriptor.hpp"

#include <cmath>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "slam/angle_constants.hpp"

namespace ratslam::frontends {
namespace {

constexpr int kPad = 5;  // prefilter padding, pixels on each side (LEAR)

// Frequency of DFT bin i of an n-point axis, in cycles per image, unshifted FFT order.
double bin_frequency(int i, int n) { return i < n / 2 ? i : i - n; }

cv::Mat gaussian_lowpass(int rows, int cols, double fc) {
  const double s2 = fc * fc / std::log(2.0);
  cv::Mat g(rows, cols, CV_32F);
  for (int v = 0; v < rows; ++v) {
    const double fy = bin_frequency(v, rows);
    for (int u = 0; u < cols; ++u) {
      const double fx = bin_frequency(u, cols);
      g.at<float>(v, u) = static_cast<float>(std::exp(-(fx * fx + fy * fy) / s2));
    }
  }
  return g;
}

cv::Mat gabor(int rows, int cols, int scale, int orientation, int n_orient) {
  const double b = 0.3 / std::pow(1.85, scale);
  const double c = 16.0 * n_orient * n_orient / (32.0 * 32.0);
  const double theta = kPi * orientation / n_orient;
  cv::Mat g(rows, cols, CV_32F);
  for (int v = 0; v < rows; ++v) {
    const double fy = bin_frequency(v, rows);
    for (int u = 0; u < cols; ++u) {
      const double fx = bin_frequency(u, cols);
      const double r = std::sqrt(fx * fx + fy * fy);
      double t = std::atan2(fy, fx) + theta;
      if (t < -kPi) t += 2 * kPi;
      if (t > kPi) t -= 2 * kPi;
      const double radial = (r / (rows * b) - 1.0) * (r / (cols * b) - 1.0);
      g.at<float>(v, u) = static_cast<float>(std::exp(-3.5 * radial - 2.0 * kPi * c * t * t));
    }
  }
  return g;
}

}  // namespace

void GistParams::validate() const {
  if (image_size < 0) throw std::invalid_argument("gist: image_size must be >= 0");
  if (image_size > 0 && image_size < 8) throw std::invalid_argument("gist: image_size too small");
  if (!(prefilter_fc > 0.0)) throw std::invalid_argument("gist: prefilter_fc must be > 0");
  if (orientations_per_scale.empty())
    throw std::invalid_argument("gist: orientations_per_scale must not be empty");
  for (int n : orientations_per_scale)
    if (n < 1) throw std::invalid_argument("gist: every scale needs >= 1 orientation");
  if (blocks < 1) throw std::invalid_argument("gist: blocks must be >= 1");
  if (image_size > 0 && blocks > image_size)
    throw std::invalid_argument("gist: more blocks than pixels");
  check_fft_library(fft, "gist");
}

int GistParams::filter_count() const {
  return std::accumulate(orientations_per_scale.begin(), orientations_per_scale.end(), 0);
}

std::size_t GistParams::dimension() const {
  return static_cast<std::size_t>(colour ? 3 : 1) * filter_count() * blocks * blocks;
}

struct GistDescriptor::Bank {
  int rows = 0;
  int cols = 0;
  std::unique_ptr<GistTransforms> transforms;
  std::vector<cv::Mat> filters;  // K Gabor transfer functions on the image grid, CV_32F
};

GistDescriptor::GistDescriptor(GistParams params) : params_(std::move(params)) {
  params_.validate();
}
GistDescriptor::~GistDescriptor() = default;
GistDescriptor::GistDescriptor(GistDescriptor&&) noexcept = default;
GistDescriptor& GistDescriptor::operator=(GistDescriptor&&) noexcept = default;

const GistDescriptor::Bank& GistDescriptor::bank_for(int rows, int cols) const {
  if (bank_ && bank_->rows == rows && bank_->cols == cols) return *bank_;
  auto bank = std::make_unique<Bank>();
  bank->rows = rows;
  bank->cols = cols;
  const cv::Size padded(cols + 2 * kPad, rows + 2 * kPad);
  bank->transforms = std::make_unique<GistTransforms>(
      gaussian_lowpass(padded.height, padded.width, params_.prefilter_fc), cv::Size(cols, rows),
      params_.fft);
  for (std::size_t s = 0; s < params_.orientations_per_scale.size(); ++s) {
    const int n = params_.orientations_per_scale[s];
    for (int j = 0; j < n; ++j)
      bank->filters.push_back(gabor(rows, cols, static_cast<int>(s), j, n));
  }
  bank_ = std::move(bank);
  return *bank_;
}

// long: LEAR's Gist in its order (planes, prefilter, the bank's filtered magnitudes, block
// sums), each step filling the buffers of the next.
std::vector<float> GistDescriptor::compute(const cv::Mat& image, ChannelOrder order) const {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("gist: expects a non-empty 8-bit grey or 3-channel image");
  if (image.rows < 2 * kPad || image.cols < 2 * kPad)
    throw std::invalid_argument("gist: image too small");
  if (params_.image_size == 0 && (image.rows < params_.blocks || image.cols < params_.blocks))
    throw std::invalid_argument("gist: more blocks than pixels");

  // Channel planes in R, G, B order (or one grey plane), raw 0..255 as float.
  cv::Mat f;
  image.convertTo(f, CV_32F);
  std::vector<cv::Mat> planes;
  if (f.channels() == 1) {
    planes.assign(params_.colour ? 3 : 1, f);
  } else {
    cv::split(f, planes);
    if (order == ChannelOrder::kBGR) std::swap(planes[0], planes[2]);
    if (!params_.colour) planes = {(planes[0] + planes[1] + planes[2]) / 3.0};
  }
  if (params_.image_size > 0) {
    for (cv::Mat& p : planes) {
      cv::Mat r;
      cv::resize(p, r, cv::Size(params_.image_size, params_.image_size), 0, 0, cv::INTER_LINEAR);
      p = r;
    }
  }
  const int rows = planes[0].rows;
  const int cols = planes[0].cols;
  const Bank& bank = bank_for(rows, cols);

  // Prefilter: log, pad, whiten, local contrast normalisation (shared by the channels), crop.
  const GistTransforms& dft = *bank.transforms;
  const std::size_t nc = planes.size();
  std::vector<cv::Mat> y(nc);
  cv::Mat mean = cv::Mat::zeros(rows + 2 * kPad, cols + 2 * kPad, CV_32F);
  for (std::size_t c = 0; c < nc; ++c) {
    cv::Mat x;
    cv::log(planes[c] + 1.0f, x);
    cv::copyMakeBorder(x, x, kPad, kPad, kPad, kPad, cv::BORDER_REFLECT);
    y[c] = x - dft.prefilter(x);
    mean += y[c];
  }
  mean /= static_cast<double>(nc);
  cv::Mat sigma;
  cv::sqrt(cv::abs(dft.prefilter(mean.mul(mean))), sigma);
  cv::Mat denom = sigma + 0.2f;
  const cv::Rect crop(kPad, kPad, cols, rows);

  const int nb = params_.blocks;
  const int nf = static_cast<int>(bank.filters.size());
  std::vector<float> out(params_.dimension(), 0.0f);
  std::vector<int> nx(nb + 1), ny(nb + 1);
  for (int i = 0; i <= nb; ++i) {
    nx[i] = i * cols / nb;
    ny[i] = i * rows / nb;
  }
  for (std::size_t c = 0; c < nc; ++c) {
    const cv::Mat whitened = y[c] / denom;
    const cv::Mat z = whitened(crop).clone();
    const cv::Mat zspec = dft.spectrum(z);
    cv::parallel_for_(cv::Range(0, nf), [&](const cv::Range& range) {
      cv::Mat energy;
      std::vector<double> col_sums(static_cast<std::size_t>(nb) * nb);
      for (int k = range.start; k < range.end; ++k) {
        // |IDFT(spectrum x transfer function)| summed per block.
        dft.filtered_magnitude(zspec, bank.filters[k], energy);
        std::fill(col_sums.begin(), col_sums.end(), 0.0);
        for (int by = 0; by < nb; ++by) {
          for (int yy = ny[by]; yy < ny[by + 1]; ++yy) {
            const float* e = energy.ptr<float>(yy);
            for (int bx = 0; bx < nb; ++bx) {
              float acc = 0.0f;
              for (int xx = nx[bx]; xx < nx[bx + 1]; ++xx) acc += e[xx];
              col_sums[static_cast<std::size_t>(bx) * nb + by] += acc;
            }
          }
        }
        for (int bx = 0; bx < nb; ++bx) {
          for (int by = 0; by < nb; ++by) {
            const double area = static_cast<double>(nx[bx + 1] - nx[bx]) * (ny[by + 1] - ny[by]);
            out[c * nf * nb * nb + static_cast<std::size_t>(k) * nb * nb + bx * nb + by] =
                static_cast<float>(col_sums[static_cast<std::size_t>(bx) * nb + by] / area);
          }
        }
      }
    });
  }
  return out;
}

double normalise_l2(std::vector<float>& v) {
  double s = 0.0;
  for (float x : v) s += static_cast<double>(x) * x;
  const double n = std::sqrt(s);
  if (n > 0.0)
    for (float& x : v) x = static_cast<float>(x / n);
  return n;
}

}  // namespace ratslam::frontends
