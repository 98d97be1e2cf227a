// OpenRatSLAM export: python_float's text, the four files' headers and rows on a hand-built
// five-action run (every value worked out below), map.dat's snapshot rule, atomic writing, and
// run_sequence's --openratslam-export hook on a short generated route.
#include "io/openratslam_export.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config/ini_config.hpp"
#include "pipeline/sequence_runner.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

namespace ratslam {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

bool is_float_text(const std::string& s) {
  return s.find_first_of(".e") != std::string::npos || s == "nan" || s == "inf" || s == "-inf";
}

// Integers, strings and empty fields must match exactly; floats (the expected text has a '.' or
// an exponent) must be printed as floats and agree to 1e-12 (last-bit libm differences aside).
void expect_row(const std::string& actual, const std::string& expected) {
  SCOPED_TRACE("row:      " + actual + "\nexpected: " + expected);
  const auto a = split(actual);
  const auto e = split(expected);
  ASSERT_EQ(a.size(), e.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (is_float_text(e[i])) {
      EXPECT_TRUE(is_float_text(a[i])) << "column " << i << ": " << a[i];
      EXPECT_NEAR(std::strtod(a[i].c_str(), nullptr), std::strtod(e[i].c_str(), nullptr), 1e-12)
          << "column " << i;
    } else {
      EXPECT_EQ(a[i], e[i]) << "column " << i;
    }
  }
}

void expect_file(const std::string& path, const std::vector<std::string>& expected) {
  SCOPED_TRACE(path);
  const auto lines = read_lines(path);
  ASSERT_EQ(lines.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    if (i == 0)
      EXPECT_EQ(lines[0], expected[0]);  // headers exactly
    else
      expect_row(lines[i], expected[i]);
  }
}

std::string pose_columns(const std::string& prefix) {
  std::string s;
  for (const char* f : {"position.x", "position.y", "position.z", "orientation.x", "orientation.y",
                        "orientation.z", "orientation.w"})
    s += "," + prefix + f;
  return s;
}

std::string edge_columns(int i) {
  std::string s;
  const std::string p = ",field.edge" + std::to_string(i) + ".";
  for (const char* f :
       {"id", "source_id", "destination_id", "duration", "transform.translation.x",
        "transform.translation.y", "transform.translation.z", "transform.rotation.x",
        "transform.rotation.y", "transform.rotation.z", "transform.rotation.w"})
    s += p + f;
  return s;
}

const std::string kHeader = "%time,field.header.seq,field.header.stamp,field.header.frame_id";

TEST(PythonFloat, PrintsAsPythonStr) {
  EXPECT_EQ(python_float(0.0), "0.0");
  EXPECT_EQ(python_float(-0.0), "-0.0");
  EXPECT_EQ(python_float(1.0), "1.0");
  EXPECT_EQ(python_float(-2.5), "-2.5");
  EXPECT_EQ(python_float(0.1), "0.1");
  EXPECT_EQ(python_float(123.25), "123.25");
  EXPECT_EQ(python_float(kPi), "3.141592653589793");
  EXPECT_EQ(python_float(0.0001), "0.0001");
  EXPECT_EQ(python_float(1e-5), "1e-05");
  EXPECT_EQ(python_float(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(python_float(1e15), "1000000000000000.0");
  EXPECT_EQ(python_float(1e16), "1e+16");
  EXPECT_EQ(python_float(1e100), "1e+100");
  EXPECT_EQ(python_float(5e-324), "5e-324");
  EXPECT_EQ(python_float(1.7976931348623157e308), "1.7976931348623157e+308");
  EXPECT_EQ(python_float(std::nan("")), "nan");
  EXPECT_EQ(python_float(INFINITY), "inf");
  EXPECT_EQ(python_float(-INFINITY), "-inf");
  EXPECT_EQ(std::strtod(python_float(0.7071067811865476).c_str(), nullptr), 0.7071067811865476);
}

TEST(ToNanoseconds, Rounds) {
  EXPECT_EQ(to_nanoseconds(0.0), 0);
  EXPECT_EQ(to_nanoseconds(0.1), 100000000);
  EXPECT_EQ(to_nanoseconds(34.0), 34000000000);
  EXPECT_EQ(to_nanoseconds(1.0000000004), 1000000000);
  EXPECT_EQ(to_nanoseconds(-0.5), -500000000);
}

FrameResult frame(std::size_t index, double time, int view, double view_rad,
                  ExperienceActionType type = ExperienceActionType::kNone, int src = -1,
                  int dest = -1, double action_rad = 0.0) {
  FrameResult r;
  r.frame = index;
  r.time = time;
  r.view.id = view;
  r.view.relative_rad = view_rad;
  r.action = {type, src, dest, action_rad};
  return r;
}

// Six frames (times 0, 0.5, 1, 2, 34, 35 s), actions on frames 0, 2, 4 and 5:
//  f0 create node 0 at the origin, heading 0 (exp_initial_em_deg = 0, no relaxation)
//  f1, f2 drive 2 m along x; f2 creates node 1 at (2, 0), link 0: 0->1, d 2, dt 1 s
//  f3 turns +pi/2 in 1 s; f4 drives 3 m (0.09375 m/s for 32 s) along +y and creates node 2 at
//     (2, 3, pi/2), link 1: 1->2, d 3, heading pi/2, facing pi/2, dt 33 s
//  f5 (1 s standing) closes to node 0 with relative_rad 0.5: link 2: 2->0, d 0, heading
//     0 - pi/2, facing 0.5; the pose becomes node 0's
void run_hand_built(OpenRatSlamExporter& exporter, ExperienceMap& map) {
  using T = ExperienceActionType;
  auto step = [&](const FrameResult& r) {
    map.apply(r.action, r.view.id);
    exporter.add_frame(r, map);
  };
  step(frame(0, 0.0, 0, 0.0, T::kCreateNode, -1, 0));
  map.on_odometry(2.0, 0.0, 0.5);
  step(frame(1, 0.5, 1, 0.25));
  map.on_odometry(2.0, 0.0, 0.5);
  step(frame(2, 1.0, 0, -0.5, T::kCreateNode, 0, 1));
  map.on_odometry(0.0, kPi / 2, 1.0);
  step(frame(3, 2.0, 2, 0.0));
  map.on_odometry(0.09375, 0.0, 32.0);
  step(frame(4, 34.0, 3, 0.0, T::kCreateNode, 1, 2));
  map.on_odometry(0.0, 0.0, 1.0);
  step(frame(5, 35.0, 0, 0.5, T::kCreateEdge, 2, 0, 0.5));
}

ExperienceMapParams map_params() {
  ExperienceMapParams p;
  p.exp_initial_em_deg = 0.0;
  p.exp_loops = 0;
  return p;
}

TEST(OpenRatSlamExport, FilesMatchRostopicEchoLayout) {
  test::TempDir dir;
  ExperienceMap map(map_params());
  OpenRatSlamExporter exporter(dir.str());
  run_hand_built(exporter, map);
  exporter.commit(map);

  expect_file(dir.str("vt_id.dat"),
              {kHeader + ",field.current_id,field.relative_rad",
               "0,1,0,,0,0.0",  //
               "500000000,2,500000000,,1,0.25", "1000000000,3,1000000000,,0,-0.5",
               "2000000000,4,2000000000,,2,0.0", "34000000000,5,34000000000,,3,0.0",
               "35000000000,6,35000000000,,0,0.5"});
  // Only frames with an action; the first node's src (no current experience) is 0 as in
  // OpenRatSLAM, whose ids are uint32 and whose current experience starts at 0.
  expect_file(dir.str("em_id.dat"),
              {kHeader + ",field.action,field.src_id,field.dest_id,field.relative_rad",
               "0,1,0,,1,0,0,0.0",  //
               "1000000000,2,1000000000,,1,0,1,0.0", "34000000000,3,34000000000,,1,1,2,0.0",
               "35000000000,4,35000000000,,2,2,0,0.5"});
  expect_file(dir.str("pose.dat"),
              {kHeader + pose_columns("field.pose."), "0,1,0,map,0.0,0.0,0.0,0.0,0.0,0.0,1.0",
               "1000000000,2,1000000000,map,2.0,0.0,0.0,0.0,0.0,0.0,1.0",
               "34000000000,3,34000000000,map,2.0,3.0,0.0,0.0,0.0,0.7071067811865475,"
               "0.7071067811865476",
               "35000000000,4,35000000000,map,0.0,0.0,0.0,0.0,0.0,0.0,1.0"});

  // Snapshots: the first action (t 0), the first action more than 30 s later (t 34), and the
  // final map, which changed at t 35. The header names the first snapshot's columns only.
  const std::string nodes3 =
      "3,0,0.0,0.0,0.0,0.0,0.0,0.0,1.0,1,2.0,0.0,0.0,0.0,0.0,0.0,1.0,"
      "2,2.0,3.0,0.0,0.0,0.0,0.7071067811865475,0.7071067811865476";
  const std::string edge0 = "0,0,1,1000000000,2.0,0.0,0.0,0.0,0.0,0.0,1.0";
  const std::string edge1 =
      "1,1,2,33000000000,1.8369701987210297e-16,3.0,0.0,0.0,0.0,0.7071067811865475,"
      "0.7071067811865476";
  const std::string edge2 =
      "2,2,0,1000000000,0.0,-0.0,0.0,0.0,0.0,0.24740395925452294,"
      "0.9689124217106447";  // sin(0.25), cos(0.25)
  expect_file(dir.str("map.dat"),
              {kHeader + ",field.node_count,field.node0.id" + pose_columns("field.node0.pose.") +
                   ",field.edge_count",
               "0,1,0,,1,0,0.0,0.0,0.0,0.0,0.0,0.0,1.0,0",
               "34000000000,2,34000000000,," + nodes3 + ",2," + edge0 + "," + edge1,
               "35000000000,3,35000000000,," + nodes3 + ",3," + edge0 + "," + edge1 + "," + edge2});
  EXPECT_EQ(exporter.map_snapshots(), 3u);
}

TEST(OpenRatSlamExport, ZeroPeriodWritesOnlyTheFinalMap) {
  test::TempDir dir;
  ExperienceMap map(map_params());
  OpenRatSlamExporter exporter(dir.str(), 0.0);
  run_hand_built(exporter, map);
  exporter.commit(map);
  const auto lines = read_lines(dir.str("map.dat"));
  ASSERT_EQ(lines.size(), 2u);
  // The header now names the final map's 3 nodes and 3 edges.
  std::string header = kHeader + ",field.node_count";
  for (int i = 0; i < 3; ++i)
    header += ",field.node" + std::to_string(i) + ".id" +
              pose_columns("field.node" + std::to_string(i) + ".pose.");
  header += ",field.edge_count" + edge_columns(0) + edge_columns(1) + edge_columns(2);
  EXPECT_EQ(lines[0], header);
  EXPECT_EQ(split(lines[1]).size(), split(lines[0]).size());
  EXPECT_EQ(lines[1].rfind("35000000000,1,35000000000,,3,0,", 0), 0u) << lines[1];
  EXPECT_EQ(exporter.map_snapshots(), 1u);
}

TEST(OpenRatSlamExport, NoFinalSnapshotWhenTheMapIsUnchanged) {
  test::TempDir dir;
  ExperienceMap map(map_params());
  OpenRatSlamExporter exporter(dir.str());
  map.apply({ExperienceActionType::kCreateNode, -1, 0, 0.0}, 0);
  exporter.add_frame(frame(0, 0.0, 0, 0.0, ExperienceActionType::kCreateNode, -1, 0), map);
  map.on_odometry(1.0, 0.0, 0.1);
  exporter.add_frame(frame(1, 0.1, 0, 0.0), map);
  exporter.commit(map);
  EXPECT_EQ(read_lines(dir.str("map.dat")).size(), 2u);
  EXPECT_EQ(read_lines(dir.str("vt_id.dat")).size(), 3u);
  EXPECT_EQ(exporter.map_snapshots(), 1u);
}

TEST(OpenRatSlamExport, NothingIsLeftWithoutCommit) {
  test::TempDir dir;
  {
    ExperienceMap map(map_params());
    OpenRatSlamExporter exporter(dir.str());
    run_hand_built(exporter, map);
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(OpenRatSlamExport, UnwritableFolderThrows) {
  test::TempDir dir;
  EXPECT_THROW(OpenRatSlamExporter((dir.path() / "missing").string()), std::runtime_error);
}

TEST(OpenRatSlamExport, RunSequenceWritesTheFilesWhenAsked) {
  test::TempDir dir;
  DemoRouteParams route_params;
  route_params.laps = 1;
  route_params.frames_per_lap = 30;
  const DemoRoute route = generate_demo_route(route_params, dir.str("route"));
  SequenceInput input;
  input.image_folders = {route.image_dir};
  input.odometry_csv = route.odometry_csv;
  RunOptions options;
  options.progress = false;
  options.plots = false;
  options.keep_results = true;

  options.out_dir = dir.str("plain");
  run_sequence(preset_config("demo"), input, options);
  EXPECT_FALSE(std::filesystem::exists(dir.str("plain/vt_id.dat")));

  options.out_dir = dir.str("export");
  options.openratslam_export = true;
  const RunSummary s = run_sequence(preset_config("demo"), input, options);
  std::size_t actions = 0;
  for (const FrameResult& r : s.results)
    if (r.action.type != ExperienceActionType::kNone) ++actions;
  ASSERT_GT(actions, 0u);
  const auto vt = read_lines(dir.str("export/vt_id.dat"));
  ASSERT_EQ(vt.size(), s.frames + 1);
  expect_row(vt.back(), std::to_string(to_nanoseconds(s.results.back().time)) + "," +
                            std::to_string(s.frames) + "," +
                            std::to_string(to_nanoseconds(s.results.back().time)) + ",," +
                            std::to_string(s.results.back().view.id) + ",0.0");
  EXPECT_EQ(read_lines(dir.str("export/em_id.dat")).size(), actions + 1);
  EXPECT_EQ(read_lines(dir.str("export/pose.dat")).size(), actions + 1);
  // 3 s of route: one snapshot at the first action, then the final map; its node and edge
  // counts are the run's.
  const auto map_lines = read_lines(dir.str("export/map.dat"));
  ASSERT_EQ(map_lines.size(), 3u);
  const auto last = split(map_lines.back());
  ASSERT_GT(last.size(), 5u);
  EXPECT_EQ(last[4], std::to_string(s.experiences));
  EXPECT_EQ(last.size(), 5 + 8 * s.experiences + 1 + 11 * s.links);
  EXPECT_EQ(last[5 + 8 * s.experiences], std::to_string(s.links));
}

}  // namespace
}  // namespace ratslam
