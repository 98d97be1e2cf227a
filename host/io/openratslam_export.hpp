// OpenRatSlamExporter: writes vt_id.dat, em_id.dat, pose.dat and map.dat exactly as OpenRatSLAM's
// script/export_bagfile.sh leaves them (`rostopic echo -b ratslam_out.bag -p TOPIC > FILE` on
// the four recorded topics), so existing MATLAB/Python plotting scripts (showvt.m, show_id.m,
// showem.m, frame_matches.m) read them unchanged.
//
// Layout of every file (rostopic's "plot" CSV): one header line `%time,field.<path>,...` naming
// the fields of the first message, then one line per message: the record time in integer
// nanoseconds, then every field in message order. Times (header.stamp, durations) are integer
// nanoseconds; floats are printed as Python prints them (shortest round trip, "0.0"); strings
// as they are (an empty frame_id gives an empty column); an empty array contributes no columns.
// Here the record time and header.stamp are both the frame's time (s since the first frame).
//
// | file      | topic (OpenRatSLAM)              | one row                                     |
// |-----------|----------------------------------|---------------------------------------------|
// | vt_id.dat | <root>/LocalView/Template        | per frame: current_id, relative_rad         |
// | em_id.dat | <root>/PoseCell/TopologicalAction| per frame with an action: action, src, dest,|
// |           |                                  | relative_rad (no row when nothing happens)  |
// | pose.dat  | <root>/ExperienceMap/RobotPose   | per action: the current experience's pose   |
// | map.dat   | <root>/ExperienceMap/Map         | per snapshot: nodes and edges (see below)   |
//
// header.seq counts each topic's messages from 1 (as OpenRatSLAM increments it before
// publishing); pose.dat's frame_id is "map", the others' are empty. map.dat holds a snapshot at
// the first action and at each action more than map_period_s after the previous snapshot (30 s
// in OpenRatSLAM), plus the final map when it changed after the last snapshot; with
// map_period_s <= 0 it holds only the final map (showem.m plots one snapshot, the last one when
// its `row` is past the end). A snapshot row: node_count, 8 values per node (id, x, y, z=0,
// quaternion 0,0,sin(th/2),cos(th/2)), edge_count, 11 per edge (id = link index, source,
// destination, duration ns, translation d*cos(heading), d*sin(heading), 0, rotation
// 0,0,sin(facing/2),cos(facing/2)).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "io/atomic_file.hpp"
#include "slam/experience_map.hpp"
#include "slam/system.hpp"

namespace ratslam {

class OpenRatSlamExporter {
 public:
  //! Opens the four files in out_dir (which must exist) under temporary names.
  explicit OpenRatSlamExporter(const std::string& out_dir, double map_period_s = 30.0);

  //! One processed frame; `map` is the experience map after that frame.
  void add_frame(const FrameResult& result, const ExperienceMap& map);

  //! Writes the final snapshot (if the map changed since the last one) and renames all four
  //! files into place. Without commit() the destructor removes them.
  void commit(const ExperienceMap& map);

  std::size_t map_snapshots() const { return map_seq_; }

 private:
  void write_snapshot(double time, const ExperienceMap& map);

  AtomicFile vt_, em_, pose_, map_;
  double map_period_s_;
  std::uint64_t vt_seq_ = 0, em_seq_ = 0, map_seq_ = 0;
  std::optional<double> last_snapshot_time_;
  bool map_changed_ = false;  // an action since the last snapshot
  double last_time_ = 0.0;
};

//! A double as Python's str() prints it: shortest text that reads back exactly, always with a
//! '.' or an exponent ("0.0", "1.5", "1e-05", "nan", "inf").
std::string python_float(double value);
//! Seconds as integer nanoseconds (rounded), as rostopic prints a time or duration.
std::int64_t to_nanoseconds(double seconds);

}  // namespace ratslam
