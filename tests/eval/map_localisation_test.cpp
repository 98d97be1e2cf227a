// Map-level scores on hand-made frames and experiences (eval/map_localisation.hpp).
#include "eval/map_localisation.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace ratslam::eval {
namespace {

// Two traversals of 5 places each (frames 0-4, then 5-9 at places 0-4), tolerance 1.
LoopGroundTruth two_traversals() {
  return LoopGroundTruth::traversals({0, 0, 0, 0, 0, 1, 1, 1, 1, 1}, {0, 1, 2, 3, 4, 0, 1, 2, 3, 4},
                                     1);
}

TEST(MapLocalisation, ClassifiesEachRevisitFrameByTheFrameThatMadeItsExperience) {
  // Traversal 1 makes experiences 0, 0, 1, 2, 3 (experience 0 made at frame 0, 1 at frame 2,
  // 2 at frame 3, 3 at frame 4). Traversal 2:
  //   frame 5 (place 0) on experience 0 (made at place 0)       -> localised
  //   frame 6 (place 1) on experience 0 (place 0, within 1)     -> localised
  //   frame 7 (place 2) on experience 3 (made at place 4)       -> wrong
  //   frame 8 (place 3) on a new experience 4 (made at frame 8) -> new
  //   frame 9 (place 4) on experience 4 (made in traversal 2)   -> new
  const std::vector<int> experiences{0, 0, 1, 2, 3, 0, 0, 3, 4, 4};
  const MapLocalisationScores s = score_map_localisation(experiences, two_traversals());
  EXPECT_EQ(s.frames, 5u);
  EXPECT_EQ(s.localised, 2u);
  EXPECT_EQ(s.wrong, 1u);
  EXPECT_EQ(s.made_new, 2u);
  EXPECT_DOUBLE_EQ(s.localised_fraction(), 0.4);
  EXPECT_DOUBLE_EQ(s.wrong_fraction(), 0.2);
  EXPECT_DOUBLE_EQ(s.new_fraction(), 0.4);
  EXPECT_DOUBLE_EQ(s.precision(), 2.0 / 3.0);
  const std::vector<long long> makers{0, 0, 2, 3, 4, 0, 0, 4, 8, 8};
  EXPECT_EQ(s.maker, makers);
  EXPECT_EQ(s.placement[0], MapPlacement::kNotScored);  // traversal 1 has nothing to revisit
  EXPECT_EQ(s.placement[7], MapPlacement::kWrong);
  EXPECT_STREQ(map_placement_name(s.placement[5]), "localised");
  EXPECT_STREQ(map_placement_name(s.placement[8]), "new");
  EXPECT_STREQ(map_placement_name(s.placement[0]), "-");
}

TEST(MapLocalisation, AFrameOnNoExperienceIsNewAndNoRevisitGivesPrecisionOne) {
  const std::vector<int> experiences{0, 1, 2, 3, 4, -1, 5, 6, 7, 8};
  const MapLocalisationScores s = score_map_localisation(experiences, two_traversals());
  EXPECT_EQ(s.made_new, 5u);
  EXPECT_EQ(s.maker[5], -1);
  EXPECT_DOUBLE_EQ(s.precision(), 1.0);
  EXPECT_DOUBLE_EQ(s.localised_fraction(), 0.0);
}

TEST(MapLocalisation, OneSequenceCountsOnlyMakersAtLeastMinGapEarlier) {
  // 12 frames; frames 10 and 11 show the places of frames 0 and 1; min gap 5, tolerance 0.
  const LoopGroundTruth truth = LoopGroundTruth::sequence(12, {{10, 0}, {11, 1}}, 5, 0);
  //               frame: 0  1  2  3  4  5  6  7  8  9 10 11
  std::vector<int> exps{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 0, 9};
  MapLocalisationScores s = score_map_localisation(exps, truth);
  EXPECT_EQ(s.frames, 2u);
  EXPECT_EQ(s.localised, 1u);  // frame 10 on frame 0's experience
  EXPECT_EQ(s.made_new, 1u);   // frame 11 on frame 9's: only 2 frames earlier
  exps[11] = 3;                // frame 3's experience: far enough back, but not the place
  s = score_map_localisation(exps, truth);
  EXPECT_EQ(s.wrong, 1u);
}

TEST(MapLocalisation, RefusesAFrameCountOtherThanTheGroundTruths) {
  EXPECT_THROW(score_map_localisation({0, 1, 2}, two_traversals()), std::invalid_argument);
}

}  // namespace
}  // namespace ratslam::eval
