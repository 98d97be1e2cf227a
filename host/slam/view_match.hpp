// ViewMatch: what the local view cells report for one frame; drives the pose cells.
#pragma once

#include <limits>
#include <ostream>

namespace ratslam {

//! Result of matching one view against the stored view cells.
struct ViewMatch {
  int id = -1;          //!< view-cell (template) id that is now active; ids are 0,1,2,...
  bool is_new = false;  //!< true when this frame created the view cell `id`
  double error = std::numeric_limits<double>::infinity();  //!< best match error (mean |diff|);
                                                           //!< infinity when nothing was compared
  double relative_rad = 0.0;  //!< heading of the view relative to the stored one, rad in (-pi, pi]
                              //!< (panoramic mode only; 0 otherwise)
  //! Sequence view cells: the earlier frame whose place the sequence match recognised (the
  //! template `id` is the one active at that frame). -1: the match is to the frame that made
  //! template `id`, as for every single-frame front end.
  long long frame = -1;
  //! Sequence view cells: true when the frame's sequence recognised `frame` (a place named by
  //! an earlier frame, not by a template); false for every other match, including a front-end
  //! match held back onto the previous frame (frame = t - 1).
  bool sequence = false;
  //! With `sequence`: how unique the sequence match was ((second - best) / L, the sequence
  //! search's enhanced units); 0 otherwise.
  double sequence_uniqueness = 0.0;
};

//! How much of the template store the scans read (exact pruning reads less than all of it).
struct ViewScanStatistics {
  unsigned long long templates_scanned = 0;  //!< templates stored at each scan, summed
  unsigned long long templates_read = 0;     //!< templates whose pixels were actually read
};

inline void PrintTo(const ViewMatch& m, std::ostream* os) {
  *os << "ViewMatch{id=" << m.id << ", new=" << m.is_new << ", error=" << m.error
      << ", rel=" << m.relative_rad << ", frame=" << m.frame << ", sequence=" << m.sequence << "}";
}

}  // namespace ratslam
