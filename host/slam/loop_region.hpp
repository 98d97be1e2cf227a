// The part of the experience graph a new loop link affects, for the local pose-graph solve
// (map_local_size): the experiences nearest the link's two ends, found breadth first over the
// links (either direction), and the links that touch them. Experiences outside the region that
// those links reach are its boundary, held where they are by the solve; the rest of the graph is
// not read. The cost is O(region + its links), whatever the size of the graph.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "slam/experience_map.hpp"

namespace ratslam {

//! Every link incident to each experience, both directions, grown link by link in creation
//! order. Stored as singly linked lists through two slots per link (one per end), so it costs
//! 4 bytes per experience and 8 per link, and appending is O(1).
class LinkAdjacency {
 public:
  //! Takes links[synced()..] (the graph only grows); `experiences` is the graph's size.
  void sync(const std::vector<ExperienceLink>& links, std::size_t experiences);
  std::size_t synced() const { return next_.size() / 2; }
  //! Calls f(link index, other end) for every link incident to `experience`, newest first.
  template <typename F>
  void for_each(int experience, const std::vector<ExperienceLink>& links, F f) const {
    for (std::int32_t slot = head_[static_cast<std::size_t>(experience)]; slot >= 0;
         slot = next_[static_cast<std::size_t>(slot)]) {
      const std::size_t link = static_cast<std::size_t>(slot) / 2;
      const ExperienceLink& l = links[link];
      f(link, (slot & 1) == 0 ? l.to : l.from);
    }
  }

 private:
  std::vector<std::int32_t> head_;  // per experience: newest slot (2 * link + end), -1: none
  std::vector<std::int32_t> next_;  // per slot: the next older slot of the same experience
};

struct LoopRegion {
  std::vector<int> free;   //!< experiences the solve moves, ascending id
  std::vector<int> links;  //!< links with at least one end in `free`, ascending (creation order)
};

//! The at most `max_experiences` experiences nearest (in hops) to either end of links[loop],
//! breadth first from both ends at once; ties within a ring are taken in the order the lists
//! give them, so the region is a function of the graph alone. Throws std::invalid_argument for
//! a loop index the adjacency has not synced or max_experiences < 2.
LoopRegion find_loop_region(const LinkAdjacency& adjacency,
                            const std::vector<ExperienceLink>& links, std::size_t loop,
                            std::size_t max_experiences);

}  // namespace ratslam
