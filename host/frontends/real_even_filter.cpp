#include "frontends/real_even_filter.hpp"

#include <stdexcept>
#include <vector>

#ifdef RATSLAM_HAVE_FFTW
#include "frontends/fftw_buffers.hpp"
#endif

namespace ratslam::frontends {

#ifdef RATSLAM_HAVE_FFTW
struct RealEvenFilter::FftwPlans {
  fftwf_plan r2c = nullptr, c2r = nullptr;

  explicit FftwPlans(cv::Size size) {
    // Planned on aligned scratch buffers, executed on the callers' aligned ones (fftw_buffers.hpp).
    const std::size_t n = static_cast<std::size_t>(size.area());
    const std::size_t half = static_cast<std::size_t>(size.height * (size.width / 2 + 1));
    const FftwFloats real = fftw_floats(n);
    const FftwComplexes spec = fftw_complexes(half);
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    r2c = fftwf_plan_dft_r2c_2d(size.height, size.width, real.get(), spec.get(),
                                fftw_planner_flags());
    c2r = fftwf_plan_dft_c2r_2d(size.height, size.width, spec.get(), real.get(),
                                fftw_planner_flags());
    if (!r2c || !c2r) throw std::runtime_error("FFTW planning failed");
  }
  ~FftwPlans() {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    if (r2c) fftwf_destroy_plan(r2c);
    if (c2r) fftwf_destroy_plan(c2r);
  }
};
#else
struct RealEvenFilter::FftwPlans {};
#endif

RealEvenFilter::RealEvenFilter(const cv::Mat& h, FftLibrary library)
    : size_(h.size()), library_(library) {
  if (h.empty() || h.type() != CV_32F)
    throw std::invalid_argument("RealEvenFilter: the transfer function must be non-empty CV_32F");
  check_fft_library(library, "RealEvenFilter");
#ifdef RATSLAM_HAVE_FFTW
  if (library == FftLibrary::kFftw) {
    fftw_ = std::make_unique<FftwPlans>(size_);
    // FFTW's inverse is unnormalised: the 1 / area goes into h, saving a pass per call.
    h(cv::Rect(0, 0, size_.width / 2 + 1, size_.height))
        .convertTo(prepared_h_, CV_32F, 1.0 / static_cast<double>(size_.area()));
    return;
  }
#endif
  // The inverse DFT of an even real H is a real image; its forward real DFT is H in cv::dft's
  // packed (CCS) layout, which mulSpectrums applies to the packed spectrum of x.
  cv::Mat complex_h, impulse;
  cv::merge(std::vector<cv::Mat>{h, cv::Mat::zeros(h.size(), CV_32F)}, complex_h);
  cv::idft(complex_h, impulse, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  cv::dft(impulse, prepared_h_);
}

RealEvenFilter::~RealEvenFilter() = default;

cv::Mat RealEvenFilter::apply(const cv::Mat& x) const {
  cv::Mat out;
  apply(x, out);
  return out;
}

void RealEvenFilter::apply(const cv::Mat& x, cv::Mat& out) const {
  if (x.type() != CV_32F || x.size() != size_)
    throw std::invalid_argument("RealEvenFilter::apply: need a CV_32F image of the filter's size");
  if (!out.empty() && out.data == x.data)
    throw std::invalid_argument("RealEvenFilter::apply: out must not be x");
  if (!out.isContinuous()) out.release();
  out.create(size_, CV_32F);
#ifdef RATSLAM_HAVE_FFTW
  if (library_ == FftLibrary::kFftw) {
    // New-array execution needs the planning buffers' alignment: a view may need a copy.
    const cv::Mat in = fftw_aligned(x) ? x : x.clone();
    if (!fftw_aligned(out)) {
      out.release();
      out.create(size_, CV_32F);
    }
    thread_local cv::Mat spec;  // the half spectrum, kept between calls (several sizes share it)
    spec.create(prepared_h_.size(), CV_32FC2);
    CV_Assert(fftw_aligned(spec));  // a cv::Mat allocation
    auto* s = reinterpret_cast<fftwf_complex*>(spec.ptr<float>());
    fftwf_execute_dft_r2c(fftw_->r2c, const_cast<float*>(in.ptr<float>()), s);
    const std::size_t n = prepared_h_.total();
    const float* h = prepared_h_.ptr<float>();
    for (std::size_t i = 0; i < n; ++i) {
      s[i][0] *= h[i];
      s[i][1] *= h[i];
    }
    fftwf_execute_dft_c2r(fftw_->c2r, s, out.ptr<float>());  // (destroys spec)
    return;
  }
#endif
  thread_local cv::Mat spec;
  cv::dft(x, spec);
  cv::mulSpectrums(spec, prepared_h_, spec, 0);
  cv::idft(spec, out, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
}

}  // namespace ratslam::frontends
