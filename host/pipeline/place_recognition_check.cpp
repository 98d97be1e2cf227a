#include "pipeline/place_recognition_check.hpp"

#include <stdexcept>

namespace ratslam {

PlaceRecognitionCount count_lap_recognitions(const std::vector<FrameResult>& results,
                                             std::size_t frames_per_lap,
                                             std::size_t tolerance_frames, bool closed_loop) {
  if (frames_per_lap == 0) throw std::invalid_argument("frames_per_lap must be positive");
  std::vector<std::size_t> created_at;  // template id -> frame that created it
  PlaceRecognitionCount count;
  for (const FrameResult& r : results) {
    if (r.view.is_new) {
      if (static_cast<std::size_t>(r.view.id) != created_at.size())
        throw std::invalid_argument("template ids are not created in order");
      created_at.push_back(r.frame);
    }
    if (r.frame < frames_per_lap) continue;
    ++count.frames;
    if (r.view.is_new || r.view.id < 0) continue;
    const std::size_t origin = created_at.at(static_cast<std::size_t>(r.view.id));
    if (origin >= frames_per_lap) continue;  // recognised a later lap's template
    ++count.recognised;
    // Places repeat every lap; compare positions within the lap, on the circle.
    const std::size_t here = r.frame % frames_per_lap;
    const std::size_t gap = here > origin ? here - origin : origin - here;
    const std::size_t distance =
        closed_loop && frames_per_lap - gap < gap ? frames_per_lap - gap : gap;
    if (distance <= tolerance_frames) ++count.correct;
  }
  return count;
}

}  // namespace ratslam
