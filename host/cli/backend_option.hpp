// --backend and --device, shared by every subcommand that runs the system.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <stdexcept>
#include <string>

#include "pipeline/sequence_runner.hpp"

namespace ratslam::cli {

struct BackendChoice {
  std::string backend = "auto";
  std::string device;
  //! Copies the choice into run options (kind, device).
  void apply(RunOptions& options) const {
    // A device only picks among Vulkan devices; silently ignoring it would hide a typo.
    if (!device.empty() && backend != "auto" && backend != "vulkan")
      throw std::invalid_argument("--device " + device + " picks a Vulkan device; --backend " +
                                  backend + " uses none (give --backend vulkan or auto)");
    options.backend = engine::parse_backend_kind(backend);
    options.backend_options.vulkan_device = device;
  }
  //! The backend itself, for commands that build one without a RunOptions (`match`); the same
  //! checks as apply().
  std::shared_ptr<engine::ComputeBackend> create() const {
    RunOptions options;
    apply(options);
    return engine::create_backend(options.backend, options.backend_options);
  }
};

inline void add_backend_option(CLI::App* command, BackendChoice& choice) {
  command
      ->add_option("--backend", choice.backend,
                   "compute backend: auto (a Vulkan GPU if present, else cpu), cpu, vulkan "
                   "(also on lavapipe), reference (scalar double loops)")
      ->check(CLI::IsMember({"auto", "cpu", "vulkan", "reference"}))
      ->capture_default_str();
  command->add_option("--device", choice.device,
                      "Vulkan device: index or part of its name (default: "
                      "$RATSLAM_VULKAN_DEVICE, else the first discrete GPU); a named device "
                      "must exist, also under --backend auto");
}

}  // namespace ratslam::cli
