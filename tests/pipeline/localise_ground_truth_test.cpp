// `ratslam localise --ground-truth`: the localised frames' map-level scores. A map made from a
// route whose single frames repeat (sequence view cells over the raw front end), localised with a
// noisy second traversal: a sequence match names the mapped frame's experience under
// exp_anchor = reseat, while OpenRatSLAM's rule picks among the repeated looks' experiences.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "pipeline/localise_runner.hpp"
#include "pipeline/sequence_runner.hpp"
#include "pipeline/view_cells_factory.hpp"
#include "sequence_matching/repeating_route.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

namespace fs = std::filesystem;
constexpr int kFrames = 80;

SystemConfig route_config(const char* anchor) {
  SystemConfig c;
  c.view.template_x_size = 16;
  c.view.template_y_size = 8;
  c.view.vt_shift_match = 0;
  c.view.vt_match_threshold = 0.05;
  c.pose_cells.exp_anchor = anchor;
  // A torus larger than the route (a 40 m circle): the mapping run's packet never comes back
  // onto an earlier place's cells, so its map has no false loop of its own.
  c.pose_cells.pc_dim_xy = 51;
  c.sequence.length = 8;
  c.sequence.enhancement_radius = 4;
  c.sequence.uniqueness_radius = 4;
  c.sequence.exclude_recent = 20;
  c.sequence.uniqueness_threshold = 0.5;
  c.sequence.single_frame_loops = false;  // the mapping run closes no loop from one frame
  return c;
}

std::string write_odometry(const fs::path& path, int frames = kFrames) {
  std::ofstream out(path);
  out << "time,vtrans,vrot\n";
  for (int f = 0; f < frames; ++f) out << f << ",1.0,0.05\n";
  return path.string();
}

std::unique_ptr<ViewCells> cells(const SystemConfig& c) {
  return make_view_cells("raw", c, engine::create_backend(engine::BackendKind::kCpu));
}

LocaliseSummary map_and_localise(const char* anchor, const test::SavedRoute& route,
                                 const fs::path& root) {
  const SystemConfig config = route_config(anchor);
  const std::string odometry = write_odometry(root / "odometry.csv");
  const std::string db = (root / (std::string(anchor) + ".db")).string();
  SequenceInput mapping;
  mapping.image_folders = {route.reference};
  mapping.odometry_csv = odometry;
  RunOptions run;
  run.out_dir = (root / (std::string(anchor) + "_map")).string();
  run.progress = false;
  run.plots = false;
  run.map_store = db;
  run.make_view_cells = cells;
  run_sequence(config, mapping, run);

  SequenceInput query;
  query.image_folders = {route.query};
  query.odometry_csv = odometry;
  LocaliseOptions options;
  options.map_store = db;
  options.out_dir = (root / (std::string(anchor) + "_loc")).string();
  options.progress = false;
  options.make_view_cells = [](const std::string&, const SystemConfig& c, const std::string&) {
    return cells(c);
  };
  options.ground_truth = route.ground_truth;
  options.map_image_folders = {route.reference};
  options.tolerance = 2;
  return localise_sequence(query, options);
}

TEST(LocaliseGroundTruth, ScoresTheLocalisedFramesOnTheMap) {
  test::TempDir dir;
  const test::SavedRoute route =
      test::save_repeating_route(test::make_repeating_route(kFrames, 12, 4), dir.path());
  const LocaliseSummary anchored = map_and_localise("reseat", route, dir.path());
  const LocaliseSummary openratslam = map_and_localise("template", route, dir.path());
  std::printf("localised %zu / wrong %zu (reseat), %zu / %zu (template) of %zu\n",
              anchored.map_localised, anchored.map_wrong, openratslam.map_localised,
              openratslam.map_wrong, anchored.map_scored);
  EXPECT_EQ(anchored.map_scored, static_cast<std::size_t>(kFrames));
  // The first L - 1 frames have no sequence yet (the front end's look-alikes place them);
  // nearly all the rest land on their place (measured: 72 of 80, 8 wrong; template: 37, 43).
  EXPECT_GE(anchored.map_localised, static_cast<std::size_t>(kFrames * 0.85));
  EXPECT_LE(anchored.map_wrong, 8u);
  EXPECT_LT(openratslam.map_localised + 10, anchored.map_localised);
  std::ifstream json(fs::path(dir.path()) / "reseat_loc" / "localisation_summary.json");
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"map_localised\""), std::string::npos);
}

TEST(LocaliseGroundTruth, RefusesMapImagesThatAreNotTheMapsFrames) {
  test::TempDir dir;
  const test::SavedRoute route =
      test::save_repeating_route(test::make_repeating_route(30, 4, 6), dir.path());
  const SystemConfig config = route_config("reseat");
  SequenceInput mapping;
  mapping.image_folders = {route.reference};
  mapping.odometry_csv = write_odometry(dir.path() / "odometry.csv", 30);
  RunOptions run;
  run.out_dir = (dir.path() / "map").string();
  run.progress = false;
  run.plots = false;
  run.map_store = (dir.path() / "m.db").string();
  run.make_view_cells = cells;
  run_sequence(config, mapping, run);
  SequenceInput query;
  query.image_folders = {route.query};
  query.odometry_csv = mapping.odometry_csv;
  LocaliseOptions options;
  options.map_store = run.map_store;
  options.out_dir = (dir.path() / "loc").string();
  options.progress = false;
  options.make_view_cells = [](const std::string&, const SystemConfig& c, const std::string&) {
    return cells(c);
  };
  options.ground_truth = route.ground_truth;
  EXPECT_ERROR_MENTIONING(std::invalid_argument, localise_sequence(query, options), "--map-images");
  fs::remove(fs::path(route.reference) / "frame029.png");  // one frame fewer than the map's
  options.map_image_folders = {route.reference};
  EXPECT_ERROR_MENTIONING(std::invalid_argument, localise_sequence(query, options),
                          "map store holds");
  EXPECT_FALSE(fs::exists(options.out_dir));  // refused before anything was written
}

}  // namespace
}  // namespace ratslam
