#include "frontends/gist_transforms.hpp"

#include <stdexcept>
#include <vector>

#ifdef RATSLAM_HAVE_FFTW
#include <fftw3.h>
#endif

namespace ratslam::frontends {

namespace {

// Multiplies interleaved complex values by real factors: out[i] = spec[i] * g[i].
void multiply_by_real(const cv::Mat& spec, const cv::Mat& g, cv::Mat& out) {
  out.create(spec.size(), CV_32FC2);
  const std::size_t n = spec.total();
  const float* s = spec.ptr<float>();
  const float* gk = g.ptr<float>();
  float* o = out.ptr<float>();
  for (std::size_t i = 0; i < n; ++i) {
    o[2 * i] = s[2 * i] * gk[i];
    o[2 * i + 1] = s[2 * i + 1] * gk[i];
  }
}

// magnitude = |c| * scale for interleaved complex c.
void scaled_modulus(const cv::Mat& c, double scale, cv::Mat& magnitude) {
  magnitude.create(c.size(), CV_32F);
  const std::size_t n = c.total();
  const float s2 = static_cast<float>(scale * scale);
  const float* in = c.ptr<float>();
  float* m = magnitude.ptr<float>();
  for (std::size_t i = 0; i < n; ++i)
    m[i] = (in[2 * i] * in[2 * i] + in[2 * i + 1] * in[2 * i + 1]) * s2;
  cv::sqrt(magnitude, magnitude);
}

}  // namespace

#ifdef RATSLAM_HAVE_FFTW
namespace {
fftwf_complex* as_complex(cv::Mat& m) { return reinterpret_cast<fftwf_complex*>(m.ptr<float>()); }

}  // namespace

struct GistTransforms::FftwPlans {
  fftwf_plan forward = nullptr, backward = nullptr;

  explicit FftwPlans(cv::Size image) {
    // Planned on scratch buffers (FFTW_MEASURE overwrites them); executed on the callers'.
    cv::Mat a(image, CV_32FC2), b(image, CV_32FC2);
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    forward = fftwf_plan_dft_2d(image.height, image.width, as_complex(a), as_complex(b),
                                FFTW_FORWARD, FFTW_MEASURE);
    backward = fftwf_plan_dft_2d(image.height, image.width, as_complex(a), as_complex(b),
                                 FFTW_BACKWARD, FFTW_MEASURE);
    if (!forward || !backward) throw std::runtime_error("gist: FFTW planning failed");
  }
  ~FftwPlans() {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    for (fftwf_plan p : {forward, backward})
      if (p) fftwf_destroy_plan(p);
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
    cv::Mat complex;
    cv::merge(std::vector<cv::Mat>{z, cv::Mat::zeros(image_, CV_32F)}, complex);
    spec.create(image_, CV_32FC2);
    fftwf_execute_dft(fftw_->forward, as_complex(complex), as_complex(spec));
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
  multiply_by_real(spec, g, product);
#ifdef RATSLAM_HAVE_FFTW
  if (library_ == FftLibrary::kFftw) {
    result.create(image_, CV_32FC2);
    fftwf_execute_dft(fftw_->backward, as_complex(product), as_complex(result));
    scaled_modulus(result, 1.0 / static_cast<double>(image_.area()), magnitude);
    return;
  }
#endif
  cv::dft(product, result, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_COMPLEX_OUTPUT);
  scaled_modulus(result, 1.0, magnitude);
}

}  // namespace ratslam::frontends
