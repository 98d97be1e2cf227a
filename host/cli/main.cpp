// The `ratslam` command-line program: one file per subcommand, registered here. Every error
// ends the program with one line naming the problem and a non-zero exit status.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "cli/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "ratslam: brain-inspired SLAM (RatSLAM) with view cells, pose cells and an "
      "experience map"};
  // Log lines go to stderr so stdout stays free for data.
  spdlog::set_default_logger(spdlog::stderr_color_mt("ratslam"));
  spdlog::set_pattern("%v");
  app.require_subcommand(1);
  app.set_version_flag("--version", "ratslam 0.1.0");
  ratslam::cli::add_demo_command(app);
  ratslam::cli::add_run_command(app);
  ratslam::cli::add_localise_command(app);
  ratslam::cli::add_eval_command(app);
  ratslam::cli::add_match_command(app);
  ratslam::cli::add_tune_command(app);
  ratslam::cli::add_report_command(app);
  ratslam::cli::add_config_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "ratslam: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
