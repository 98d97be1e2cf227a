// The TUC SLAM dataset format (TU Chemnitz; libRSF's datasets/SLAM): whitespace-separated text,
// one measurement per line, the first token naming its type. Map-only data, no images:
//   odom2  t vx vy omega var_vx var_vy var_omega   2-D odometry (m/s, m/s, rad/s; variances)
//   loop   t1 t2 s                                 a loop candidate: the place at t1 looks like
//                                                  the place at the earlier t2, similarity s
//   point2 t x y c00 c01 c10 c11                   ground-truth position (m; covariance zeros)
//   angle  t theta c                               ground-truth heading (rad; undocumented)
// An input file holds odom2 and loop lines, a ground-truth file point2 and angle lines; one
// reader takes either (or both mixed), so that `--tuc` and `--trajectory-gt` read the same way.
#pragma once

#include <string>
#include <vector>

namespace ratslam {

struct TucOdometry {
  double time = 0.0;   //!< s
  double vx = 0.0;     //!< forward speed, m/s
  double vy = 0.0;     //!< sideways speed, m/s (RatSLAM has no sideways motion: not used)
  double omega = 0.0;  //!< turn rate, rad/s
};

struct TucLoopCandidate {
  double t1 = 0.0;          //!< s, the later pose
  double t2 = 0.0;          //!< s, the earlier pose it is said to revisit (t2 < t1)
  double similarity = 0.0;  //!< in [0, 1], 1 = most similar
  int line = 0;             //!< source line (for messages)
};

struct TucPosition {
  double time = 0.0;        //!< s
  double x = 0.0, y = 0.0;  //!< m
};

struct TucHeading {
  double time = 0.0;   //!< s
  double theta = 0.0;  //!< rad
};

struct TucDataset {
  std::vector<TucOdometry> odometry;    //!< times strictly increasing
  std::vector<TucLoopCandidate> loops;  //!< t1 non-decreasing (the file groups them by t1)
  std::vector<TucPosition> positions;   //!< point2; times strictly increasing
  std::vector<TucHeading> headings;     //!< angle; times strictly increasing
};

//! Parses TUC text. Throws InputError (io/frame_source.hpp) naming `source_name` and the line for:
//! an unknown line type, a wrong field count, a non-number, NaN or infinity, a time that does not
//! increase within its type (loop t1 may repeat), a similarity outside [0, 1], a loop candidate
//! whose t2 is not before its t1 (a time not yet seen) or, when odometry came earlier in the file,
//! whose t2 lies before the first odometry time (a time never seen).
TucDataset parse_tuc_dataset(const std::string& text, const std::string& source_name);
//! Reads and parses a file; InputError naming the path if it cannot be read.
TucDataset load_tuc_dataset(const std::string& path);

}  // namespace ratslam
