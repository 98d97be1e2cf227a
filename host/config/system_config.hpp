// SystemConfig: every parameter of a run, the RatSLAM core's (SlamConfig) and those of the layers
// above it that the INI file also sets. Filled from an OpenRatSLAM INI file or a preset by
// config/ini_config.hpp.
#pragma once

#include "frontends/hsi_params.hpp"
#include "sequence_matching/sequence_params.hpp"
#include "slam/slam_config.hpp"

namespace ratslam {

// The core's groups are inherited, so `config.view` etc. read as before and a SystemConfig is
// accepted wherever the core takes a SlamConfig.
struct SystemConfig : SlamConfig {
  //! `[hsi]`: the HSI front end (--frontend hsi); unused by the other front ends.
  frontends::HsiPreprocessorParams hsi;
  //! `[sequence]`: sequence matching (`ratslam match`, `--sequence L`); off by default (length 0).
  sequence_matching::SequenceParams sequence;

  //! Validates every group; throws ParameterError naming the first bad key.
  void validate() const {
    SlamConfig::validate();
    hsi.validate();
    sequence.validate();
  }
};

}  // namespace ratslam
