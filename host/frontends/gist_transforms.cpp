#include "frontends/gist_transforms.hpp"

#include <mutex>
#include <stdexcept>
#include <vector>

#ifdef RATSLAM_HAVE_FFTW
#include <fftw3.h>
#endif

namespace ratslam::frontends {

bool fftw_available() {
#ifdef RATSLAM_HAVE_FFTW
  return true;
#else
  return false;
#endif
}

FftLibrary default_fft_library() {
  return fftw_available() ? FftLibrary::kFftw : FftLibrary::kOpenCv;
}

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
// FFTW's planner is not thread-safe; executing plans is.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

fftwf_complex* as_complex(cv::Mat& m) { return reinterpret_cast<fftwf_complex*>(m.ptr<float>()); }

// FFTW executes a plan on new arrays only with the planning arrays' alignment; cv::Mat buffers
// are 64-byte aligned, so only an offset view needs a copy.
cv::Mat aligned(const cv::Mat& m) {
  if (m.isContinuous() && fftwf_alignment_of(const_cast<float*>(m.ptr<float>())) == 0) return m;
  return m.clone();
}
}  // namespace

struct GistTransforms::FftwPlans {
  fftwf_plan r2c = nullptr, c2r = nullptr, forward = nullptr, backward = nullptr;

  FftwPlans(cv::Size padded, cv::Size image) {
    // Planned on scratch buffers (FFTW_MEASURE overwrites them); executed on the callers'.
    cv::Mat real(padded, CV_32F), half(padded.height, padded.width / 2 + 1, CV_32FC2);
    cv::Mat a(image, CV_32FC2), b(image, CV_32FC2);
    std::lock_guard<std::mutex> lock(planner_mutex());
    r2c = fftwf_plan_dft_r2c_2d(padded.height, padded.width, real.ptr<float>(), as_complex(half),
                                FFTW_MEASURE);
    c2r = fftwf_plan_dft_c2r_2d(padded.height, padded.width, as_complex(half), real.ptr<float>(),
                                FFTW_MEASURE);
    forward = fftwf_plan_dft_2d(image.height, image.width, as_complex(a), as_complex(b),
                                FFTW_FORWARD, FFTW_MEASURE);
    backward = fftwf_plan_dft_2d(image.height, image.width, as_complex(a), as_complex(b),
                                 FFTW_BACKWARD, FFTW_MEASURE);
    if (!r2c || !c2r || !forward || !backward)
      throw std::runtime_error("gist: FFTW planning failed");
  }
  ~FftwPlans() {
    std::lock_guard<std::mutex> lock(planner_mutex());
    for (fftwf_plan p : {r2c, c2r, forward, backward})
      if (p) fftwf_destroy_plan(p);
  }
};
#else
struct GistTransforms::FftwPlans {};
#endif

GistTransforms::GistTransforms(cv::Size padded, cv::Size image, FftLibrary library)
    : padded_(padded), image_(image), library_(library) {
  if (padded.empty() || image.empty()) throw std::invalid_argument("gist: empty DFT grid");
  if (library == FftLibrary::kFftw) {
#ifdef RATSLAM_HAVE_FFTW
    fftw_ = std::make_unique<FftwPlans>(padded, image);
#else
    throw std::invalid_argument("gist: this build has no FFTW (RATSLAM_HAVE_FFTW); use OpenCV");
#endif
  }
}

GistTransforms::~GistTransforms() = default;

cv::Mat GistTransforms::prepare_even_filter(const cv::Mat& h) const {
  CV_Assert(h.type() == CV_32F && h.size() == padded_);
  if (library_ == FftLibrary::kFftw)  // r2c keeps columns 0 .. width/2
    return h(cv::Rect(0, 0, padded_.width / 2 + 1, padded_.height)).clone();
  return h.clone();
}

cv::Mat GistTransforms::filter_even(const cv::Mat& x, const cv::Mat& prepared_h) const {
  CV_Assert(x.type() == CV_32F && x.size() == padded_);
  const double scale = 1.0 / (static_cast<double>(padded_.area()));
  cv::Mat spec, out;
#ifdef RATSLAM_HAVE_FFTW
  if (library_ == FftLibrary::kFftw) {
    const cv::Mat in = aligned(x);
    spec.create(prepared_h.size(), CV_32FC2);
    fftwf_execute_dft_r2c(fftw_->r2c, const_cast<float*>(in.ptr<float>()), as_complex(spec));
    multiply_by_real(spec, prepared_h, spec);
    out.create(padded_, CV_32F);
    fftwf_execute_dft_c2r(fftw_->c2r, as_complex(spec), out.ptr<float>());  // destroys spec
    out *= scale;
    return out;
  }
#endif
  cv::dft(x, spec, cv::DFT_COMPLEX_OUTPUT);
  multiply_by_real(spec, prepared_h, spec);
  cv::dft(spec, spec, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_COMPLEX_OUTPUT);
  cv::extractChannel(spec, out, 0);
  return out;
}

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
