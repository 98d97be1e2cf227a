// FFTW scratch buffers and the alignment check of its new-array execution, for the .cpp files
// that call FFTW (included only in a build with RATSLAM_HAVE_FFTW). A plan may use SIMD codelets
// only when its planning arrays are SIMD-aligned, and may then be executed only on arrays aligned
// as they were: so plans are made on fftwf_alloc_* buffers (always aligned) and executed only on
// aligned ones, and the same codelets run in every process.
#pragma once

#include <fftw3.h>

#include <cstddef>
#include <memory>
#include <opencv2/core.hpp>

namespace ratslam::frontends {

struct FftwFree {
  void operator()(void* p) const { fftwf_free(p); }
};
using FftwFloats = std::unique_ptr<float[], FftwFree>;
using FftwComplexes = std::unique_ptr<fftwf_complex[], FftwFree>;

inline FftwFloats fftw_floats(std::size_t n) { return FftwFloats(fftwf_alloc_real(n)); }
inline FftwComplexes fftw_complexes(std::size_t n) { return FftwComplexes(fftwf_alloc_complex(n)); }

//! True when a plan made on fftwf_alloc_* buffers may run on m's pixels: m is continuous and
//! aligned as they are (cv::Mat allocations are 64-byte aligned; a view may not be).
inline bool fftw_aligned(const cv::Mat& m) {
  return m.isContinuous() && fftwf_alignment_of(const_cast<float*>(m.ptr<float>())) == 0;
}

}  // namespace ratslam::frontends
