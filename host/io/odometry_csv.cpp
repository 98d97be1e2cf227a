// Odometry CSV reader: `time,vtrans,vrot` rows, strictly checked so that a malformed file fails
// with the line to fix instead of silently feeding bad speeds into the pose cells.
#include "io/odometry_csv.hpp"

#include <fstream>
#include <sstream>

#include "io/frame_source.hpp"
#include "io/numeric_csv.hpp"

namespace ratslam {
std::vector<OdometrySample> parse_odometry_csv(const std::string& text,
                                               const std::string& source_name) {
  std::vector<OdometrySample> samples;
  for (const NumericCsvRow& row :
       parse_numeric_csv(text, source_name, {"time", "vtrans", "vrot"}, 3, "time,vtrans,vrot")) {
    const OdometrySample sample{row.values[0], row.values[1], row.values[2]};
    if (!samples.empty()) {
      const double prev = samples.back().time;
      if (sample.time == prev)
        fail_at_line(
            source_name, row.line,
            "time " + row.fields[0] + " repeats the previous row's (time must strictly increase)");
      if (sample.time < prev) {
        std::ostringstream os;
        os << "negative time step: time " << row.fields[0] << " is before the previous row's "
           << prev;
        fail_at_line(source_name, row.line, os.str());
      }
    }
    samples.push_back(sample);
  }
  return samples;
}

std::vector<OdometrySample> load_odometry_csv(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError("cannot read odometry file '" + path + "'");
  std::ostringstream contents;
  contents << file.rdbuf();
  if (file.bad()) throw InputError("error while reading odometry file '" + path + "'");
  return parse_odometry_csv(contents.str(), path);
}

}  // namespace ratslam
