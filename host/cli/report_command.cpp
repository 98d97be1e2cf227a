// `ratslam report`: a self-contained HTML page of an evaluation (host/eval/html_report.hpp).
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "eval/html_report.hpp"

namespace ratslam::cli {
namespace {

struct ReportArguments {
  std::string eval_dir;
  std::string run_dir;
  std::string out = "report.html";
};

}  // namespace

void add_report_command(CLI::App& app) {
  auto args = std::make_shared<ReportArguments>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Write a self-contained HTML report (plots inline) of a `ratslam eval` folder");
  cmd->add_option("--eval", args->eval_dir, "folder written by `ratslam eval --out`")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--run", args->run_dir,
                  "a `ratslam run` output folder whose experience map to show (default: each "
                  "configuration's run inside the eval folder)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "HTML file to write")->capture_default_str();
  cmd->callback([args] {
    eval::write_report(args->eval_dir, args->run_dir, args->out);
    spdlog::info("report written to {}", args->out);
  });
}

}  // namespace ratslam::cli
