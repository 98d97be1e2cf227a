#include "eval/result_warnings.hpp"

#include <sstream>

namespace ratslam::eval {

std::vector<std::string> result_warnings(const std::vector<PrPoint>& curve,
                                         const PrSummary& summary, std::size_t frames,
                                         const ResultWarningLimits& limits) {
  std::vector<std::string> warnings;
  if (curve.empty() || summary.best_index >= curve.size() || frames == 0) return warnings;
  const PrPoint& best = curve[summary.best_index];
  std::ostringstream threshold;
  threshold << best.threshold;
  const double fraction = static_cast<double>(best.counts.view_cells) / frames;
  if (fraction < limits.min_view_cell_fraction)
    warnings.push_back("at the best threshold " + threshold.str() + " the store collapsed to " +
                       std::to_string(best.counts.view_cells) + " view cells for " +
                       std::to_string(frames) +
                       " frames: nearly every frame matches one of them, so the figures say "
                       "little (try a lower match threshold or another preset)");
  if (best.counts.true_matches < limits.min_true_matches)
    warnings.push_back("the recall at the best threshold " + threshold.str() + " rests on " +
                       std::to_string(best.counts.true_matches) + " true match" +
                       (best.counts.true_matches == 1 ? "" : "es") + " of " +
                       std::to_string(best.counts.positives) + " frames with a true place");
  return warnings;
}

std::string template_collapse_warning(std::size_t templates, std::size_t frames,
                                      const ResultWarningLimits& limits) {
  constexpr std::size_t kMinFrames = 20;
  if (frames < kMinFrames) return "";
  if (static_cast<double>(templates) >= limits.min_view_cell_fraction * static_cast<double>(frames))
    return "";
  return "the view cells collapsed: " + std::to_string(templates) + " template" +
         (templates == 1 ? "" : "s") + " for " + std::to_string(frames) +
         " frames, so nearly every frame matched one of a few templates and the map says little "
         "about where the images were taken; the configuration does not suit these images (try "
         "a lower vt_match_threshold or another preset, or `ratslam tune` on a short labelled "
         "stretch)";
}

}  // namespace ratslam::eval
