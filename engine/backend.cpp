#include "ratslam/engine/backend.hpp"

#include <spdlog/spdlog.h>

#include "backend_factories.hpp"

namespace ratslam::engine {

BackendKind parse_backend_kind(const std::string& name) {
  if (name == "reference") return BackendKind::kReference;
  if (name == "cpu") return BackendKind::kCpu;
  if (name == "vulkan") return BackendKind::kVulkan;
  if (name == "auto") return BackendKind::kAuto;
  throw std::invalid_argument("unknown backend '" + name +
                              "' (valid: reference, cpu, vulkan, auto)");
}

std::unique_ptr<ComputeBackend> create_backend(BackendKind kind, const BackendOptions& options) {
  switch (kind) {
    case BackendKind::kReference:
      return create_reference_backend();
    case BackendKind::kCpu:
      return create_cpu_backend(options);
    case BackendKind::kVulkan:
      return create_vulkan_backend(options, /*prefer_gpu_only=*/false);
    case BackendKind::kAuto:
      // A software rasteriser (lavapipe) is slower than the cpu backend, so auto only takes a
      // real GPU; `--backend vulkan` still runs on lavapipe.
      try {
        return create_vulkan_backend(options, /*prefer_gpu_only=*/true);
      } catch (const BackendUnavailable& e) {
        spdlog::info("backend auto: no Vulkan GPU ({}); using the cpu backend", e.what());
        return create_cpu_backend(options);
      }
  }
  throw std::invalid_argument("invalid backend kind");
}

}  // namespace ratslam::engine
