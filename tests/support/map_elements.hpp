// Experiences and links for hand-made maps in tests: only the fields a drawing or a graph check
// reads (id, position; the two ends).
#pragma once

#include "slam/experience_map.hpp"

namespace ratslam::test {

inline Experience experience_at(int id, double x, double y) {
  Experience e;
  e.id = id;
  e.x = x;
  e.y = y;
  return e;
}

inline ExperienceLink link_between(int from, int to) {
  ExperienceLink l;
  l.from = from;
  l.to = to;
  return l;
}

}  // namespace ratslam::test
