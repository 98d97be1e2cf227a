// --out and --overwrite, shared by every subcommand that writes an output folder
// (io/output_folder.hpp says what --overwrite removes).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace ratslam::cli {

inline void add_output_options(CLI::App* command, std::string& out_dir, bool& overwrite) {
  command->add_option("--out", out_dir, "output folder")->required();
  command->add_flag("--overwrite", overwrite,
                    "the output folder may hold an earlier run's outputs: remove exactly those "
                    "first (without it, such a folder is refused)");
}

}  // namespace ratslam::cli
