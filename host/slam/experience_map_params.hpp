// ExperienceMapParams: graph relaxation and dead reckoning of the experience map
// (OpenRatSLAM section [ratslam], exp_* keys).
#pragma once

namespace ratslam {

struct ExperienceMapParams {
  double exp_correction = 0.5;     //!< `exp_correction`: fraction of a link's error corrected
  int exp_loops = 10;              //!< `exp_loops`: relaxation passes after each action
  double exp_initial_em_deg = 90;  //!< `exp_initial_em_deg`: initial map heading, degrees

  //! Throws ParameterError naming the key if a value is out of range.
  void validate() const;
};

}  // namespace ratslam
