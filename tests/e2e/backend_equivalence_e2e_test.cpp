// A whole run of the system on a real sequence gives the same templates, experiences and map on
// every backend: the SAD is exact integer arithmetic everywhere; the pose-cell step is double on
// reference/cpu and float on vulkan, so poses agree to a stated tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "config/ini_config.hpp"
#include "pipeline/sequence_runner.hpp"
#include "pipeline/view_cells_factory.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

const std::filesystem::path kImages =
    std::filesystem::path(RATSLAM_SHARED_DATA_DIR) / "rtabmap_loop_samples" / "images";

RunSummary run_on(engine::BackendKind kind, const test::TempDir& dir, const std::string& name,
                  int sequence_length = 0) {
  SequenceInput input;
  input.image_folders = {kImages.string()};
  RunOptions options;
  options.out_dir = dir.str(name);
  options.progress = false;
  options.plots = false;
  options.keep_results = true;
  options.backend = kind;
  options.backend_options.vulkan_validation = true;
  SystemConfig config = preset_config("gardens_point");
  if (sequence_length > 0) {  // `--sequence L`, with a window short enough for 84 frames
    config.sequence.length = sequence_length;
    config.sequence.exclude_recent = 20;
    config.sequence.enhancement_radius = 5;
    config.sequence.uniqueness_radius = 5;
    config.sequence.uniqueness_threshold = 0.2;  // low enough that sequences decide here
    // The raw front end's view cells wrapped in sequence view cells, as `run --sequence` makes.
    options.make_view_cells = [kind](const SystemConfig& c) {
      engine::BackendOptions backend_options;
      backend_options.vulkan_validation = true;
      std::shared_ptr<engine::ComputeBackend> backend =
          engine::create_backend(kind, backend_options);
      return make_view_cells("raw", c, backend);
    };
  }
  return run_sequence(config, input, options);
}

void expect_same_run(const RunSummary& a, const RunSummary& b, double pose_tolerance) {
  ASSERT_EQ(a.results.size(), b.results.size());
  EXPECT_EQ(a.templates, b.templates);
  EXPECT_EQ(a.experiences, b.experiences);
  EXPECT_EQ(a.links, b.links);
  for (std::size_t i = 0; i < a.results.size(); ++i) {
    const FrameResult& x = a.results[i];
    const FrameResult& y = b.results[i];
    ASSERT_EQ(x.view.id, y.view.id) << "frame " << i;
    ASSERT_EQ(x.view.is_new, y.view.is_new) << "frame " << i;
    ASSERT_EQ(x.view.error, y.view.error) << "frame " << i;  // exact: integer SAD
    ASSERT_EQ(x.experience_id, y.experience_id) << "frame " << i;
    ASSERT_EQ(x.action.type, y.action.type) << "frame " << i;
    EXPECT_NEAR(x.pose_cells.x, y.pose_cells.x, pose_tolerance) << "frame " << i;
    EXPECT_NEAR(x.pose_cells.y, y.pose_cells.y, pose_tolerance) << "frame " << i;
    EXPECT_NEAR(x.pose_cells.th, y.pose_cells.th, pose_tolerance) << "frame " << i;
    EXPECT_NEAR(x.map_x, y.map_x, pose_tolerance) << "frame " << i;
    EXPECT_NEAR(x.map_y, y.map_y, pose_tolerance) << "frame " << i;
  }
}

class BackendEquivalence : public ::testing::Test {
 protected:
  void SetUp() override { RATSLAM_SHARED_DATA_OR_SKIP(kImages); }
  test::TempDir dir_;
};

TEST_F(BackendEquivalence, CpuRunEqualsReferenceRun) {
  const RunSummary cpu = run_on(engine::BackendKind::kCpu, dir_, "cpu");
  const RunSummary reference = run_on(engine::BackendKind::kReference, dir_, "reference");
  ASSERT_EQ(cpu.frames, 84u);
  EXPECT_GT(cpu.recognised_frames, 0u);  // the comparison covers matches, not only new templates
  expect_same_run(cpu, reference, 1e-9);
}

TEST_F(BackendEquivalence, VulkanRunEqualsCpuRun) {
  RunSummary vulkan;
  try {
    vulkan = run_on(engine::BackendKind::kVulkan, dir_, "vulkan");
  } catch (const engine::BackendUnavailable& e) {
    if (test::running_in_ci()) FAIL() << "CI must have lavapipe: " << e.what();
    GTEST_SKIP() << e.what();
  }
  const RunSummary cpu = run_on(engine::BackendKind::kCpu, dir_, "cpu");
  // Float pose cells on the GPU: decoded poses within 1e-4 cells / metres.
  expect_same_run(cpu, vulkan, 1e-4);
}

// With `--sequence`: the distance columns are exact (integer SAD) everywhere; the enhancement is
// double on cpu and float on vulkan, and the line sums are float sums in one order on both
// (`precise` in the shaders), so scores agree within L * 1e-4 and the decisions agree unless two
// ends' scores or a uniqueness and its threshold come that close. On this sequence they do not:
// the same sequence decisions (ViewMatch::frame), templates and map.
TEST_F(BackendEquivalence, VulkanSequenceRunEqualsCpuSequenceRun) {
  RunSummary vulkan;
  try {
    vulkan = run_on(engine::BackendKind::kVulkan, dir_, "vulkan_seq", 5);
  } catch (const engine::BackendUnavailable& e) {
    const char* ci = std::getenv("CI");
    if (ci != nullptr && std::string(ci) == "true") FAIL() << "CI must have lavapipe: " << e.what();
    GTEST_SKIP() << e.what();
  }
  const RunSummary cpu = run_on(engine::BackendKind::kCpu, dir_, "cpu_seq", 5);
  std::size_t sequence_decisions = 0;
  for (std::size_t i = 0; i < cpu.results.size() && i < vulkan.results.size(); ++i) {
    ASSERT_EQ(cpu.results[i].view.frame, vulkan.results[i].view.frame) << "frame " << i;
    sequence_decisions += cpu.results[i].view.frame >= 0;
  }
  EXPECT_GT(sequence_decisions, 0u);  // the comparison covers sequence decisions
  expect_same_run(cpu, vulkan, 1e-4);
}

}  // namespace
}  // namespace ratslam
