#include "io/frames_csv.hpp"

#include <cmath>
#include <iomanip>
#include <limits>

namespace ratslam {

FramesCsvWriter::FramesCsvWriter(const std::string& path) : file_(path) {
  file_.stream() << "frame,time,template_id,template_new,match_error,experience_id,pc_x,pc_y,"
                    "pc_th,map_x,map_y,map_th,action\n";
  // Enough digits that a reader recovers every double exactly.
  file_.stream() << std::setprecision(std::numeric_limits<double>::max_digits10);
}

void FramesCsvWriter::write(const FrameResult& r) {
  std::ostream& out = file_.stream();
  out << r.frame << ',' << r.time << ',' << r.view.id << ',' << (r.view.is_new ? 1 : 0) << ',';
  if (std::isfinite(r.view.error))
    out << r.view.error;
  else
    out << "inf";
  out << ',' << r.experience_id << ',' << r.pose_cells.x << ',' << r.pose_cells.y << ','
      << r.pose_cells.th << ',' << r.map_x << ',' << r.map_y << ',' << r.map_th << ','
      << static_cast<int>(r.action.type) << '\n';
}

}  // namespace ratslam
