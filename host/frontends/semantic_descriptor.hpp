// The semantic scene descriptor of Deng et al. 2023 (section 3.3), equations 1-3:
//   U = [Z^lu, Z^ld, Z^ru, Z^rd]: per image quadrant (origin at the image centre), the count z_j
//       of boxes of each label type j whose centre lies in that quadrant;
//   omega_j (eq. 2) = 0 for a rare label (c_j < min_label_count), else 1 - c_j / sum_k c_k, with
//       c_j the number of boxes of type j seen so far;
//   zeta (eq. 1) = sum_j omega_j |z_a,j - z_b,j| / sum_j omega_j (z_a,j + z_b,j) per quadrant
//       (the paper's |Z_a + Z_b| of non-negative counts), 0 when the denominator is 0 (neither
//       image holds a weighted label there: nothing tells them apart);
//   Vt_s (eq. 3) = the sum of zeta over the four quadrants, in [0, 4]; 0 = same labels in the same
//       quadrants. Despite the paper's word "similarity" it is a dissimilarity (like SAD).
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "detection/detection.hpp"

namespace ratslam::frontends {

//! Quadrant order of U: left-upper, left-down, right-upper, right-down (paper's order).
enum Quadrant { kLeftUpper = 0, kLeftDown = 1, kRightUpper = 2, kRightDown = 3 };

//! The quadrant of a box centre in an image of `size`: x < width/2 is left, y < height/2 upper
//! (a centre on an axis goes right / down).
Quadrant quadrant_of(double x, double y, cv::Size size);

//! Label names to dense type ids 0, 1, 2, ... in order of first sight.
class LabelVocabulary {
 public:
  int id(const std::string& label);  //!< adds the label if new
  std::size_t size() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::map<std::string, int> ids_;
  std::vector<std::string> names_;
};

//! U: counts[type][quadrant]. Types beyond counts.size() have count 0.
struct SemanticDescriptor {
  std::vector<std::array<int, 4>> counts;
  int total() const;  //!< number of boxes
};

//! U of one image's boxes (ids from `vocabulary`, which grows with new labels).
SemanticDescriptor make_semantic_descriptor(const std::vector<detection::Detection>& boxes,
                                            cv::Size image_size, LabelVocabulary& vocabulary);

//! Eq. 2 from the per-type totals c_j: 0 where c_j < min_label_count (rare labels; c_j = 0
//! included), else 1 - c_j / sum(c). One weight per type.
std::vector<double> label_weights(const std::vector<long long>& totals, long long min_label_count);

//! Eq. 1 for one quadrant.
double quadrant_dissimilarity(const SemanticDescriptor& a, const SemanticDescriptor& b,
                              Quadrant quadrant, const std::vector<double>& weights);

//! Eq. 3: sum over the four quadrants, in [0, 4].
double semantic_dissimilarity(const SemanticDescriptor& a, const SemanticDescriptor& b,
                              const std::vector<double>& weights);

}  // namespace ratslam::frontends
