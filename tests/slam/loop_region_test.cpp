// The region a loop link affects (slam/loop_region.hpp), worked out by hand on a chain with one
// loop: breadth first from both ends, cut at the size asked for, with every link touching it.
#include "slam/loop_region.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace ratslam {
namespace {

// 0 -> 1 -> ... -> 9 (links 0..8), then the loop link 9 -> 2 (link 9).
std::vector<ExperienceLink> chain_with_loop() {
  std::vector<ExperienceLink> links;
  for (int i = 0; i < 9; ++i) links.push_back({i, i + 1, 1.0, 0.0, 0.0, 1.0});
  links.push_back({9, 2, 0.0, 0.0, 0.0, 1.0});
  return links;
}

TEST(LoopRegion, BreadthFirstFromBothEndsCutAtTheSizeAsked) {
  const std::vector<ExperienceLink> links = chain_with_loop();
  LinkAdjacency adjacency;
  adjacency.sync(links, 10);
  EXPECT_EQ(adjacency.synced(), 10u);
  // Seeds 9 and 2; 9's other neighbour 8, then 2's neighbours (newest link first: 3, then 1):
  // four experiences are 9, 2, 8, 3.
  const LoopRegion four = find_loop_region(adjacency, links, 9, 4);
  EXPECT_EQ(four.free, (std::vector<int>{2, 3, 8, 9}));
  // Every link with an end among them: 1->2, 2->3, 3->4, 7->8, 8->9 and the loop; 1, 4 and 7 are
  // the boundary.
  EXPECT_EQ(four.links, (std::vector<int>{1, 2, 3, 7, 8, 9}));
  // Five adds 1 (the next of 2's neighbours).
  EXPECT_EQ(find_loop_region(adjacency, links, 9, 5).free, (std::vector<int>{1, 2, 3, 8, 9}));
  // Large enough: the whole graph and all its links.
  const LoopRegion all = find_loop_region(adjacency, links, 9, 1000);
  EXPECT_EQ(all.free, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(all.links.size(), links.size());
}

TEST(LoopRegion, GrowsLinkByLinkAndRefusesWhatItHasNotSeen) {
  std::vector<ExperienceLink> links = chain_with_loop();
  const ExperienceLink loop = links.back();
  links.pop_back();
  LinkAdjacency adjacency;
  adjacency.sync(links, 10);
  EXPECT_THROW(find_loop_region(adjacency, links, 9, 4), std::invalid_argument);  // not synced
  links.push_back(loop);
  adjacency.sync(links, 10);  // appends only the new link
  EXPECT_EQ(find_loop_region(adjacency, links, 9, 4).free, (std::vector<int>{2, 3, 8, 9}));
  EXPECT_THROW(find_loop_region(adjacency, links, 9, 1), std::invalid_argument);
  links.push_back({3, 12, 1.0, 0.0, 0.0, 1.0});  // an experience the graph does not have
  EXPECT_THROW(adjacency.sync(links, 10), std::invalid_argument);
}

}  // namespace
}  // namespace ratslam
