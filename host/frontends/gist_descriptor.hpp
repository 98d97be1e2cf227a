// Gist descriptor (Oliva & Torralba 2001), the LEAR / old-MATLAB variant ("B" in
// ../shared/reference/front-end-components.md): optional resize to a square, log + whitening
// prefilter with 5-px symmetric padding (fc = 4), a Gabor bank applied in the frequency domain
// on the unpadded grid (circular convolution, no boundary extension), and block means of the
// filter energy. Defaults give the 512-D grey descriptor of Gist+RatSLAM (256x256, 4 scales x 8
// orientations, 4x4 blocks). DFTs in single precision as LEAR, via GistTransforms.
#pragma once

#include <cstddef>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "frontends/gist_transforms.hpp"
#include "slam/view_template_encoder.hpp"

namespace ratslam::frontends {

struct GistParams {
  //! Side of the square the image is resized to (bilinear, no crop); 0: use the image as given.
  int image_size = 256;
  //! Prefilter cut-off in cycles per image (LEAR hard-codes 4).
  double prefilter_fc = 4.0;
  //! Orientations of each scale, finest scale first; the scale count is its size.
  std::vector<int> orientations_per_scale{8, 8, 8, 8};
  //! Blocks per side of the pooling grid.
  int blocks = 4;
  //! true: one descriptor per R, G, B plane, concatenated (LEAR colour gist); false: the mean of
  //! the channels (LMgist's grey conversion).
  bool colour = false;
  //! The DFT library: FFTW when the build has it (6x faster), else cv::dft. Descriptors from
  //! the two agree to about 1e-6; FFTW's plans are chosen by timing, so two processes may differ
  //! in the last bits.
  FftLibrary fft = default_fft_library();

  //! Throws std::invalid_argument for an unusable combination.
  void validate() const;
  //! Filters in the bank (sum of orientations_per_scale).
  int filter_count() const;
  //! channels * filter_count() * blocks^2 (512 with the defaults).
  std::size_t dimension() const;
};

//! Computes Gist descriptors; caches the filter bank per image size.
class GistDescriptor {
 public:
  explicit GistDescriptor(GistParams params = {});
  ~GistDescriptor();
  GistDescriptor(GistDescriptor&&) noexcept;
  GistDescriptor& operator=(GistDescriptor&&) noexcept;

  const GistParams& params() const { return params_; }
  std::size_t dimension() const { return params_.dimension(); }

  //! 8-bit grey or 3-channel image with channels in `order`; pixel values are used raw (0..255).
  //! Layout: index = c*(K*B*B) + k*B*B + bx*B + by (channel, filter scale-major/orientation-minor,
  //! column block, row block), as LEAR's output.
  std::vector<float> compute(const cv::Mat& image, ChannelOrder order = ChannelOrder::kBGR) const;

 private:
  struct Bank;
  const Bank& bank_for(int rows, int cols) const;

  GistParams params_;
  mutable std::unique_ptr<Bank> bank_;
};

//! L2-normalises `v` in place (left unchanged when its norm is zero); returns the norm.
double normalise_l2(std::vector<float>& v);

}  // namespace ratslam::frontends
