// Shared by window_enhancement.comp, window_lines.comp and window_reduce.comp: the tables of a
// windowed sequence search (engine/vulkan/window_sequence_search.cpp), one uint array:
//   [0, LENGTH)                       column k's length n_k (stored frames it was compared with)
//   [pc.segments_at, + 3 * segments)  the raw segments: (first entry, first position, entries),
//                                     disjoint and ascending; position p of the raw layout is
//                                     entry first + (p - first position) of its segment
//   [pc.windows_at, + 3 * windows)    the windows: (first end, first end position, segment),
//                                     ascending; end position e is end first + (e - first end
//                                     position) of its window, whose lines read its segment
// The including shader declares `tables[]` before including this.

// The last of `count` triples at `at` whose element `field` is <= value (triples ascending in it).
uint find_triple(uint at, uint count, uint field, uint value) {
  uint lo = 0u, hi = count - 1u;
  while (lo < hi) {
    const uint mid = (lo + hi + 1u) >> 1;
    if (tables[at + 3u * mid + field] <= value)
      lo = mid;
    else
      hi = mid - 1u;
  }
  return lo;
}
