// `--view` without an X display: a clear error, and nothing left behind. (The window itself is
// tested under xvfb-run: tests/live_view/live_view_window_xvfb.cpp.)
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

namespace ratslam::test {
namespace {

TEST(LiveViewCli, RunWithViewAndNoDisplayFailsClearlyAndWritesNothing) {
  TempDir dir("live_view_cli");
  DemoRouteParams p;
  p.laps = 1;
  p.frames_per_lap = 5;
  const DemoRoute route = generate_demo_route(p, dir.str("route"));
  unsetenv("DISPLAY");  // the program inherits it
  const CommandResult r =
      run_cli("run --preset demo --images " + route.image_dir + " --odometry " +
                  route.odometry_csv + " --out " + dir.str("out") + " --no-progress --view",
              dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--view needs an X display, and DISPLAY is not set"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.str("out")));
}

}  // namespace
}  // namespace ratslam::test
