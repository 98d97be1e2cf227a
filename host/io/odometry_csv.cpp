// Odometry CSV reader: `time,vtrans,vrot` rows, strictly checked so that a malformed file fails
// with the line to fix instead of silently feeding bad speeds into the pose cells.
#include "io/odometry_csv.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "io/frame_source.hpp"
#include "io/text_fields.hpp"

namespace ratslam {
std::vector<OdometrySample> parse_odometry_csv(const std::string& text,
                                               const std::string& source_name) {
  static const char* const kColumns[] = {"time", "vtrans", "vrot"};
  std::vector<OdometrySample> samples;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  bool first_row = true;
  auto fail = [&](const std::string& what) {
    throw InputError(source_name + ":" + std::to_string(line_no) + ": " + what);
  };

  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim_whitespace(raw);  // also drops the CR of CRLF files
    if (line.empty()) continue;
    const auto fields = split_trimmed(line, ',');
    const bool header = first_row && fields.size() == 3 && fields[0] == kColumns[0] &&
                        fields[1] == kColumns[1] && fields[2] == kColumns[2];
    first_row = false;
    if (header) continue;
    if (fields.size() != 3) {
      fail("expected 3 columns (time,vtrans,vrot), found " + std::to_string(fields.size()));
    }
    double values[3];
    for (int i = 0; i < 3; ++i) {
      if (!parse_whole_double(fields[i], values[i])) {
        fail(std::string("column '") + kColumns[i] + "': '" + fields[i] + "' is not a number");
      }
      if (!std::isfinite(values[i])) {
        fail(std::string("column '") + kColumns[i] + "': '" + fields[i] + "' is not finite");
      }
    }
    const OdometrySample sample{values[0], values[1], values[2]};
    if (!samples.empty()) {
      const double prev = samples.back().time;
      if (sample.time == prev) {
        fail("time " + fields[0] + " repeats the previous row's (time must strictly increase)");
      }
      if (sample.time < prev) {
        std::ostringstream os;
        os << "negative time step: time " << fields[0] << " is before the previous row's " << prev;
        fail(os.str());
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
