#include "ratslam/engine/backend.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <string>

#include "backend_factories.hpp"
#include "ratslam/engine/vulkan_device_name.hpp"

namespace ratslam::engine {

BackendKind parse_backend_kind(const std::string& name) {
  if (name == "reference") return BackendKind::kReference;
  if (name == "cpu") return BackendKind::kCpu;
  if (name == "vulkan") return BackendKind::kVulkan;
  if (name == "auto") return BackendKind::kAuto;
  throw std::invalid_argument("unknown backend '" + name +
                              "' (valid: reference, cpu, vulkan, auto)");
}

std::string named_vulkan_device(const BackendOptions& options) {
  if (!options.vulkan_device.empty()) return options.vulkan_device;
  const char* env = std::getenv("RATSLAM_VULKAN_DEVICE");
  return env ? env : "";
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
      // A device the user named must exist: falling back to the cpu backend would hide a typo
      // or a stale RATSLAM_VULKAN_DEVICE. Named, it is used even if it is lavapipe.
      if (const std::string named = named_vulkan_device(options); !named.empty()) {
        try {
          return create_vulkan_backend(options, /*prefer_gpu_only=*/false);
        } catch (const BackendUnavailable& e) {
          throw BackendUnavailable(
              "backend auto: the Vulkan device '" + named + "' named by " +
              (options.vulkan_device.empty() ? "RATSLAM_VULKAN_DEVICE" : "--device") +
              " is not usable: " + e.what());
        }
      }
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
