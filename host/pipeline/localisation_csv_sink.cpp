#include "pipeline/localisation_csv_sink.hpp"

#include <cmath>
#include <iomanip>
#include <limits>

namespace ratslam {
namespace {

std::ostream& number(std::ostream& out, double v) {
  return std::isfinite(v) ? (out << v) : (out << "inf");
}

}  // namespace

LocalisationCsvSink::LocalisationCsvSink(const std::string& path) : csv_(path) {
  csv_.stream() << "frame,time,template_id,match_error,experience_id,pose_cell_distance,pc_x,pc_y,"
                   "pc_th,map_x,map_y,map_th\n"
                << std::setprecision(std::numeric_limits<double>::max_digits10);
}

void LocalisationCsvSink::add(const FrameEvent& event) {
  const LocalisationResult& r = *event.localised;
  std::ostream& out = csv_.stream();
  out << r.frame << ',' << r.time << ',' << r.view.id << ',';
  number(out, r.view.error) << ',' << r.experience_id << ',';
  number(out, r.pose_cell_distance)
      << ',' << r.pose_cells.x << ',' << r.pose_cells.y << ',' << r.pose_cells.th << ',' << r.map_x
      << ',' << r.map_y << ',' << r.map_th << '\n';
}

}  // namespace ratslam
