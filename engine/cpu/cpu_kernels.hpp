// Internal: the cpu backend's kernels, one per file with the kernel's stem (sad_match.cpp,
// gist_distance.cpp, posecell_step.cpp, contrast_enhancement.cpp, sequence_search.cpp). oneTBB
// across templates (or grid slabs) and layouts the compiler auto-vectorises; results equal the
// reference exactly for integer kernels, within rounding for float and double ones.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "ratslam/engine/gist_distance.hpp"
#include "ratslam/engine/posecell_step.hpp"
#include "ratslam/engine/sad_match.hpp"
#include "ratslam/engine/sequence_search.hpp"

namespace ratslam::engine::cpu {

//! Column-major (transposed) 8-bit templates so every offset's compared region is one
//! contiguous run; prune enables the exact lower-bound skipping. Throws std::invalid_argument
//! on a bad shape.
std::unique_ptr<SadTemplateStore> make_sad_store(const SadShape& shape, bool prune);
//! Float accumulation in 8 independent lanes. Throws std::invalid_argument if dimension is 0.
std::unique_ptr<GistStore> make_gist_store(std::size_t dimension);

//! The enhancement of sequence_search.hpp: prefix sums in double, O(n) whatever the radius; e
//! agrees with the reference within 1e-6 (flat windows exactly 0).
void contrast_enhancement(const float* distances, std::size_t n, int radius, float* enhanced);
//! Resident columns in a ring of L reused, geometrically grown buffers; the search in oneTBB
//! blocks of candidate ends. Throws std::invalid_argument on bad params.
std::unique_ptr<SequenceSearch> make_sequence_search(const SequenceSearchParams& params);

//! Sparse scatter into a padded grid (no wrap in the inner loops), then a fold that wraps the
//! padding back. Keeps its scratch buffers between calls; not thread-safe.
class PoseCellStepper {
 public:
  //! Throws std::invalid_argument on bad params.
  void step(double* grid, const PoseCellStepParams& params);

 private:
  void spread(const double* in, const std::vector<double>& weights, int side, double* out);

  int n_ = 0;
  int nth_ = 0;
  //! (n+side-1)^2 * (nth+side-1) for the widest kernel; all zero between calls.
  std::vector<double> padded_;
  std::vector<int> wrap_xy_, wrap_th_;  // padded coordinate -> grid coordinate
  std::vector<double> excited_;         // n*n*nth
  std::vector<double> inhibition_;
};

}  // namespace ratslam::engine::cpu
