// ExperienceAction: the pose cells' decision for one frame (OpenRatSLAM's TopologicalAction),
// which the experience map applies.
#pragma once

#include <ostream>

namespace ratslam {

enum class ExperienceActionType {
  kNone = 0,        //!< nothing to do this frame
  kCreateNode = 1,  //!< create a new experience, linked from the current one
  kCreateEdge = 2,  //!< link the current experience to an existing one and switch to it (loop
                    //!< closure)
  kSetNode = 3,     //!< switch to an existing experience without a new link (never produced by
                    //!< OpenRatSLAM's decision; kept for completeness of the action set)
};

struct ExperienceAction {
  ExperienceActionType type = ExperienceActionType::kNone;
  int src_id = -1;            //!< the current experience before the action (-1 if none)
  int dest_id = -1;           //!< the experience created or switched to
  double relative_rad = 0.0;  //!< view heading offset applied on a switch, rad
};

inline void PrintTo(const ExperienceAction& a, std::ostream* os) {
  *os << "ExperienceAction{type=" << static_cast<int>(a.type) << ", src=" << a.src_id
      << ", dest=" << a.dest_id << ", rel=" << a.relative_rad << "}";
}

}  // namespace ratslam
