// TUC dataset reader: strict, so that a damaged file fails with the line to fix rather than
// feeding a wrong speed or a loop into the future into the map.
#include "io/tuc_dataset.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/text_fields.hpp"
#include "io/frame_source.hpp"

namespace ratslam {
namespace {

struct LineType {
  const char* name;
  int numbers;  // after the type token
  const char* layout;
};

constexpr LineType kOdometry{"odom2", 7, "odom2 t vx vy omega var_vx var_vy var_omega"};
constexpr LineType kLoop{"loop", 3, "loop t1 t2 s"};
constexpr LineType kPosition{"point2", 7, "point2 t x y c00 c01 c10 c11"};
constexpr LineType kHeading{"angle", 3, "angle t theta c"};

}  // namespace

// long: one line-by-line parser; its checks share the line number, the message helpers and
// each line type's clock.
TucDataset parse_tuc_dataset(const std::string& text, const std::string& source_name) {
  TucDataset data;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  auto fail = [&](const std::string& what) {
    throw InputError(source_name + ":" + std::to_string(line_no) + ": " + what);
  };
  auto number_text = [](double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
  };
  // Each type's times must increase on their own: the files list all odom2 lines, then all loop
  // lines (point2 then angle in the ground truth), so the types' clocks restart between blocks.
  auto check_increasing = [&](const char* type, double previous, double now, bool any,
                              bool may_repeat) {
    if (!any) return;
    if (now < previous || (now == previous && !may_repeat))
      fail(std::string(type) + " time " + number_text(now) + " is not after the previous " + type +
           " line's " + number_text(previous) + " (times must increase)");
  };

  while (std::getline(in, raw)) {
    ++line_no;
    std::istringstream tokens(raw);
    std::string type;
    if (!(tokens >> type)) continue;  // blank (also a lone CR)
    const LineType* kind = nullptr;
    for (const LineType* candidate : {&kOdometry, &kLoop, &kPosition, &kHeading})
      if (type == candidate->name) kind = candidate;
    if (!kind) fail("unknown line type '" + type + "' (expected odom2, loop, point2 or angle)");
    double v[7];
    int count = 0;
    std::string token;
    while (tokens >> token) {
      if (count == kind->numbers)
        fail(std::string("too many fields: expected '") + kind->layout + "'");
      if (!parse_whole_double(token, v[count]))
        fail("field " + std::to_string(count + 2) + ": '" + token + "' is not a number");
      if (!std::isfinite(v[count]))
        fail("field " + std::to_string(count + 2) + ": '" + token + "' is not finite");
      ++count;
    }
    if (count < kind->numbers) fail(std::string("too few fields: expected '") + kind->layout + "'");

    if (kind == &kOdometry) {
      check_increasing("odom2", data.odometry.empty() ? 0.0 : data.odometry.back().time, v[0],
                       !data.odometry.empty(), false);
      data.odometry.push_back({v[0], v[1], v[2], v[3]});
    } else if (kind == &kLoop) {
      check_increasing("loop", data.loops.empty() ? 0.0 : data.loops.back().t1, v[0],
                       !data.loops.empty(), true);
      if (!(v[1] < v[0]))
        fail("loop candidate " + number_text(v[0]) + " -> " + number_text(v[1]) +
             " points to a time not yet seen (t2 must be before t1)");
      if (v[2] < 0.0 || v[2] > 1.0)
        fail("loop similarity " + number_text(v[2]) + " is outside [0, 1]");
      data.loops.push_back({v[0], v[1], v[2], line_no});
    } else if (kind == &kPosition) {
      check_increasing("point2", data.positions.empty() ? 0.0 : data.positions.back().time, v[0],
                       !data.positions.empty(), false);
      data.positions.push_back({v[0], v[1], v[2]});
    } else {
      check_increasing("angle", data.headings.empty() ? 0.0 : data.headings.back().time, v[0],
                       !data.headings.empty(), false);
      data.headings.push_back({v[0], v[1]});
    }
  }
  // Checked after the whole file: a loop line may come before the odometry lines.
  if (!data.odometry.empty())
    for (const TucLoopCandidate& loop : data.loops)
      if (loop.t2 < data.odometry.front().time) {
        line_no = loop.line;
        fail("loop candidate's t2 " + number_text(loop.t2) + " is before the first odometry time " +
             number_text(data.odometry.front().time) + " (an unknown time)");
      }
  return data;
}

TucDataset load_tuc_dataset(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError("cannot read TUC dataset file '" + path + "'");
  std::ostringstream contents;
  contents << file.rdbuf();
  if (file.bad()) throw InputError("error while reading TUC dataset file '" + path + "'");
  return parse_tuc_dataset(contents.str(), path);
}

}  // namespace ratslam
