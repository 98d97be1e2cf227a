#include "frontends/gist_transforms.hpp"

#include <stdexcept>
#include <vector>

#ifdef RATSLAM_HAVE_FFTW
#include "frontends/fftw_buffers.hpp"
#endif

namespace ratslam::frontends {

namespace {

// Multiplies interleaved complex values by real factors, out(y, x) = spec(y, x) * g(y, x), into
// `out`'s rows as they are (a view of a wider buffer stays one).
void multiply_by_real(const cv::Mat& spec, const cv::Mat& g, cv::Mat& out) {
  CV_Assert(out.size() == spec.size() && out.type() == CV_32FC2);
  for (int y = 0; y < spec.rows; ++y) {
    const float* s = spec.ptr<float>(y);
    const float* gk = g.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < spec.cols; ++x) {
      o[2 * x] = s[2 * x] * gk[x];
      o[2 * x + 1] = s[2 * x + 1] * gk[x];
    }
  }
}

// magnitude = |c| * scale for interleaved complex c (rows of any stride).
void scaled_modulus(const cv::Mat& c, double scale, cv::Mat& magnitude) {
  magnitude.create(c.size(), CV_32F);
  const float s2 = static_cast<float>(scale * scale);
  for (int y = 0; y < c.rows; ++y) {
    const float* in = c.ptr<float>(y);
    float* m = magnitude.ptr<float>(y);
    for (int x = 0; x < c.cols; ++x)
      m[x] = (in[2 * x] * in[2 * x] + in[2 * x + 1] * in[2 * x + 1]) * s2;
  }
  cv::sqrt(magnitude, magnitude);
}

}  // namespace

#ifdef RATSLAM_HAVE_FFTW
namespace {
fftwf_complex* as_complex(cv::Mat& m) { return reinterpret_cast<fftwf_complex*>(m.ptr<float>()); }

// FFTW's transforms run on rows padded by this many complex values: with a power-of-two row
// stride (the 256-wide Gist grid), the column passes of FFTW_ESTIMATE's plan thrash the cache
// (10x slower than a measured plan); with the padded stride they are as fast (docs/performance.md).
constexpr int kRowPad = 4;

}  // namespace

struct GistTransforms::FftwPlans {
  fftwf_plan forward = nullptr, backward = nullptr;

  explicit FftwPlans(cv::Size image) {
    // Planned on aligned scratch buffers, executed on the callers' aligned ones (fftw_buffers.hpp).
    const int n[] = {image.height, image.width}, padded[] = {image.height, image.width + kRowPad};
    const std::size_t size = static_cast<std::size_t>(image.height) * (image.width + kRowPad);
    const FftwComplexes a = fftw_complexes(size), b = fftw_complexes(size);
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    forward = fftwf_plan_many_dft(2, n, 1, a.get(), padded, 1, 0, b.get(), padded, 1, 0,
                                  FFTW_FORWARD, fftw_planner_flags());
    backward = fftwf_plan_many_dft(2, n, 1, a.get(), padded, 1, 0, b.get(), padded, 1, 0,
                                   FFTW_BACKWARD, fftw_planner_flags());
    if (!forward || !backward) throw std::runtime_error("gist: FFTW planning failed");
  }
  ~FftwPlans() {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    for (fftwf_plan p : {forward, backward})
      if (p) fftwf_destroy_plan(p);
  }

  // A padded complex plane for the plans (continuous, aligned) and its image-sized view.
  static cv::Mat& padded_plane(cv::Mat& buffer, cv::Size image) {
    buffer.create(image.height, image.width + kRowPad, CV_32FC2);
    CV_Assert(fftw_aligned(buffer));  // a cv::Mat allocation
    return buffer;
  }
};
#else
struct GistTransforms::FftwPlans {};
#endif

GistTransforms::GistTransforms(const cv::Mat& prefilter, cv::Size image, FftLibrary library)
    : prefilter_(prefilter, library), image_(image), library_(library) {
  if (image.empty()) throw std::invalid_argument("gist: empty image grid");
#ifdef RATSLAM_HAVE_FFTW
  if (library == FftLibrary::kFftw) fftw_ = std::make_unique<FftwPlans>(image);
#endif
}

GistTransforms::~GistTransforms() = default;

cv::Mat GistTransforms::spectrum(const cv::Mat& z) const {
  CV_Assert(z.type() == CV_32F && z.size() == image_);
  cv::Mat spec;
#ifdef RATSLAM_HAVE_FFTW
  if (library_ == FftLibrary::kFftw) {
    thread_local cv::Mat in_buffer, out_buffer;
    cv::Mat& in = FftwPlans::padded_plane(in_buffer, image_);
    cv::Mat& out = FftwPlans::padded_plane(out_buffer, image_);
    for (int y = 0; y < image_.height; ++y) {
      const float* zr = z.ptr<float>(y);
      float* c = in.ptr<float>(y);
      for (int x = 0; x < image_.width; ++x) {
        c[2 * x] = zr[x];
        c[2 * x + 1] = 0.0f;
      }
    }
    fftwf_execute_dft(fftw_->forward, as_complex(in), as_complex(out));
    out.colRange(0, image_.width).copyTo(spec);
    return spec;
  }
#endif
  cv::dft(z, spec, cv::DFT_COMPLEX_OUTPUT);
  return spec;
}

void GistTransforms::filtered_magnitude(const cv::Mat& spec, const cv::Mat& g,
                                        cv::Mat& magnitude) const {
  CV_Assert(spec.type() == CV_32FC2 && spec.size() == image_ && g.type() == CV_32F &&
            g.size() == image_);
  // Per-thread buffers: the descriptor calls this from a parallel loop, once per filter.
  thread_local cv::Mat product, result;
#ifdef RATSLAM_HAVE_FFTW
  if (library_ == FftLibrary::kFftw) {
    cv::Mat& in = FftwPlans::padded_plane(product, image_);
    cv::Mat& out = FftwPlans::padded_plane(result, image_);
    cv::Mat in_view = in.colRange(0, image_.width);
    multiply_by_real(spec, g, in_view);
    fftwf_execute_dft(fftw_->backward, as_complex(in), as_complex(out));
    scaled_modulus(out.colRange(0, image_.width), 1.0 / static_cast<double>(image_.area()),
                   magnitude);
    return;
  }
#endif
  product.create(image_, CV_32FC2);
  multiply_by_real(spec, g, product);
  cv::dft(product, result, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_COMPLEX_OUTPUT);
  scaled_modulus(result, 1.0, magnitude);
}

}  // namespace ratslam::frontends
