#include "slam/loop_region.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace ratslam {

void LinkAdjacency::sync(const std::vector<ExperienceLink>& links, std::size_t experiences) {
  if (head_.size() < experiences) head_.resize(experiences, -1);
  for (std::size_t i = synced(); i < links.size(); ++i) {
    const ExperienceLink& l = links[i];
    const auto from = static_cast<std::size_t>(l.from), to = static_cast<std::size_t>(l.to);
    if (l.from < 0 || l.to < 0 || from >= head_.size() || to >= head_.size())
      throw std::invalid_argument("link adjacency: link " + std::to_string(i) +
                                  " joins unknown experiences");
    const auto slot = static_cast<std::int32_t>(2 * i);
    next_.push_back(head_[from]);
    head_[from] = slot;
    next_.push_back(head_[to]);
    head_[to] = slot + 1;
  }
}

LoopRegion find_loop_region(const LinkAdjacency& adjacency,
                            const std::vector<ExperienceLink>& links, std::size_t loop,
                            std::size_t max_experiences) {
  if (loop >= adjacency.synced())
    throw std::invalid_argument("loop region: link " + std::to_string(loop) + " is not synced");
  if (max_experiences < 2)
    throw std::invalid_argument("loop region: a region holds at least the link's two ends");
  // Hash sets, not per-experience marks: the work stays O(region) on a graph of any size.
  std::unordered_set<int> in_region;
  in_region.reserve(2 * max_experiences);
  std::vector<int> order;  // breadth-first order, the seeds first
  order.reserve(max_experiences);
  for (int seed : {links[loop].from, links[loop].to})
    if (in_region.insert(seed).second) order.push_back(seed);
  for (std::size_t next = 0; next < order.size() && order.size() < max_experiences; ++next)
    adjacency.for_each(order[next], links, [&](std::size_t, int other) {
      if (order.size() < max_experiences && in_region.insert(other).second) order.push_back(other);
    });

  LoopRegion region;
  region.free = order;
  std::sort(region.free.begin(), region.free.end());
  for (int e : region.free)
    adjacency.for_each(
        e, links, [&](std::size_t link, int) { region.links.push_back(static_cast<int>(link)); });
  std::sort(region.links.begin(), region.links.end());
  region.links.erase(std::unique(region.links.begin(), region.links.end()), region.links.end());
  return region;
}

}  // namespace ratslam
