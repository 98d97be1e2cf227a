#include "eval/experience_loop_closures.hpp"

#include <stdexcept>
#include <string>

namespace ratslam::eval {

MatchCounts score_experience_loop_closures(const std::vector<FrameResult>& results,
                                           const LoopGroundTruth& truth) {
  if (results.size() != truth.frames())
    throw std::invalid_argument("experience loop closures: " + std::to_string(results.size()) +
                                " frames for a ground truth of " + std::to_string(truth.frames()));
  MatchCounts counts;
  counts.positives = truth.positives();
  std::vector<std::size_t> creator;  // experience id -> the frame it was first current after
  for (std::size_t f = 0; f < results.size(); ++f) {
    const int id = results[f].experience_id;
    if (id < 0) continue;
    const auto index = static_cast<std::size_t>(id);
    if (index >= creator.size()) {
      creator.resize(index + 1, f);
      continue;  // a new experience: no loop
    }
    if (results[f].action.type != ExperienceActionType::kCreateEdge) continue;
    const std::size_t reference = creator[index];
    if (!truth.counts(f, reference)) continue;
    if (truth.correct(f, reference))
      ++counts.true_matches;
    else
      ++counts.false_matches;
  }
  counts.view_cells = creator.size();
  return counts;
}

}  // namespace ratslam::eval
