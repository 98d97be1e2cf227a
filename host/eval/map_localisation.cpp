#include "eval/map_localisation.hpp"

#include <stdexcept>
#include <string>

namespace ratslam::eval {

const char* map_placement_name(MapPlacement p) {
  switch (p) {
    case MapPlacement::kLocalised:
      return "localised";
    case MapPlacement::kWrong:
      return "wrong";
    case MapPlacement::kNew:
      return "new";
    case MapPlacement::kNotScored:
      break;
  }
  return "-";
}

MapCounts MapLocalisationScores::counts_of(std::size_t first, std::size_t last) const {
  MapCounts c;
  for (std::size_t f = first; f < last; ++f) {
    const MapPlacement p = placement.at(f);
    if (p == MapPlacement::kNotScored) continue;
    ++c.frames;
    if (p == MapPlacement::kLocalised) ++c.localised;
    if (p == MapPlacement::kWrong) ++c.wrong;
    if (p == MapPlacement::kNew) ++c.made_new;
  }
  return c;
}

MapLocalisationScores score_map_localisation(const std::vector<int>& experience_of_frame,
                                             const LoopGroundTruth& truth) {
  if (experience_of_frame.size() != truth.frames())
    throw std::invalid_argument("map localisation: " + std::to_string(experience_of_frame.size()) +
                                " frames for a ground truth of " + std::to_string(truth.frames()));
  MapLocalisationScores s;
  const std::size_t n = experience_of_frame.size();
  s.placement.assign(n, MapPlacement::kNotScored);
  s.maker.assign(n, -1);
  std::vector<long long> maker_of;  // experience id -> the first frame it was current after
  for (std::size_t f = 0; f < n; ++f) {
    const int id = experience_of_frame[f];
    if (id >= 0) {
      const auto e = static_cast<std::size_t>(id);
      if (e >= maker_of.size()) maker_of.resize(e + 1, -1);
      if (maker_of[e] < 0) maker_of[e] = static_cast<long long>(f);
      s.maker[f] = maker_of[e];
    }
    if (!truth.has_true_place(f)) continue;
    const long long m = s.maker[f];
    MapPlacement p = MapPlacement::kNew;
    if (m >= 0 && truth.counts(f, static_cast<std::size_t>(m)))
      p = truth.correct(f, static_cast<std::size_t>(m)) ? MapPlacement::kLocalised
                                                        : MapPlacement::kWrong;
    s.placement[f] = p;
  }
  static_cast<MapCounts&>(s) = s.counts_of(0, n);
  return s;
}

}  // namespace ratslam::eval
