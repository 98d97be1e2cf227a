#include "eval/trajectory_csv.hpp"

#include <sstream>

#include "io/atomic_file.hpp"

namespace ratslam::eval {

std::string trajectory_csv(const TrajectoryError& error) {
  std::ostringstream out;
  out.precision(10);  // mm over km-scale routes, and times to sub-ms over hours
  out << "time,gt_x,gt_y,map_x,map_y,error_m\n";
  for (const ComparedPosition& p : error.compared)
    out << p.time << ',' << p.truth_x << ',' << p.truth_y << ',' << p.aligned_x << ','
        << p.aligned_y << ',' << p.error_m << '\n';
  return out.str();
}

void write_trajectory_csv(const TrajectoryError& error, const std::string& path) {
  write_file_atomically(path, trajectory_csv(error));
}

}  // namespace ratslam::eval
