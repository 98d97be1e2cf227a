// Map-level scores (issue 21): does a revisited place land on the right experience? For every
// frame with a true place (LoopGroundTruth::has_true_place), the experience the frame sits on
// after its step is judged by the frame that made it (the first frame after which it was
// current):
//   localised  the maker is a frame the query may close a loop onto (another traversal, or at
//              least min_gap frames earlier) and lies within the tolerance of the true place;
//   wrong      the maker is such a frame but elsewhere;
//   new        the maker is not such a frame (made in the same traversal, e.g. by the query
//              itself, or within min_gap), or the frame sits on no experience.
// Fractions are of the frames with a true place; map_precision = localised / (localised + wrong)
// (1 when both are 0). Unlike the experience-level loop closures (experience_loop_closures.hpp),
// which count only frames whose action made a link, every frame counts here: a revisit that
// follows the links the first traversal made creates no link but is on the map all the same.
#pragma once

#include <cstddef>
#include <vector>

#include "eval/ground_truth.hpp"

namespace ratslam::eval {

enum class MapPlacement {
  kNotScored,  //!< the frame has no true place
  kLocalised,
  kWrong,
  kNew,
};

//! "localised", "wrong", "new" or "-" (not scored): the names map_frames_*.csv uses.
const char* map_placement_name(MapPlacement p);

//! The counts of a set of frames (a run, or a part of one: `ratslam tune --objective map`).
struct MapCounts {
  std::size_t frames = 0;  //!< frames with a true place
  std::size_t localised = 0, wrong = 0, made_new = 0;

  double localised_fraction() const { return fraction(localised); }
  double wrong_fraction() const { return fraction(wrong); }
  double new_fraction() const { return fraction(made_new); }
  double precision() const {
    return localised + wrong == 0 ? 1.0 : static_cast<double>(localised) / (localised + wrong);
  }
  MapCounts& operator+=(const MapCounts& o) {
    frames += o.frames;
    localised += o.localised;
    wrong += o.wrong;
    made_new += o.made_new;
    return *this;
  }

 private:
  double fraction(std::size_t n) const {
    return frames == 0 ? 0.0 : static_cast<double>(n) / static_cast<double>(frames);
  }
};

struct MapLocalisationScores : MapCounts {
  //! Per frame of the run: its placement and the frame that made its experience (-1: none).
  std::vector<MapPlacement> placement;
  std::vector<long long> maker;

  //! The counts of frames first .. last-1 alone.
  MapCounts counts_of(std::size_t first, std::size_t last) const;
};

//! experience_of_frame: the experience each frame of the run sits on after its step (-1: none),
//! one per frame of the ground truth (std::invalid_argument otherwise).
MapLocalisationScores score_map_localisation(const std::vector<int>& experience_of_frame,
                                             const LoopGroundTruth& truth);

}  // namespace ratslam::eval
