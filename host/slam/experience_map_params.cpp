#include "slam/experience_map_params.hpp"

#include <limits>

#include "common/parameter_check.hpp"

namespace ratslam {

void ExperienceMapParams::validate() const {
  // 0 leaves the map unrelaxed, 1 over-corrects every link by its full error in both nodes;
  // OpenRatSLAM uses 0.5 (each link fully satisfied, half the error moved to each end).
  check_range("exp_correction", exp_correction, 0.0, 1.0);
  check_range("exp_loops", exp_loops, 0, std::numeric_limits<int>::max());
  // check_range also rejects NaN and infinity.
  check_range("exp_initial_em_deg", exp_initial_em_deg, -360.0, 360.0);
}

}  // namespace ratslam
