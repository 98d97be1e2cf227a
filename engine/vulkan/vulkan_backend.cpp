// The Vulkan backend: a Context (instance, device, limits) shared by the stores it creates.
#include <memory>

#include "backend_factories.hpp"
#include "ratslam/engine/vulkan_diagnostics.hpp"
#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine {
namespace {

class VulkanBackend final : public ComputeBackend {
 public:
  VulkanBackend(const BackendOptions& options, bool prefer_gpu_only)
      : context_(std::make_shared<vulkan::Context>(options, prefer_gpu_only)),
        posecell_(context_) {}

  std::string name() const override { return "vulkan (" + context_->device_name() + ")"; }
  BackendKind kind() const override { return BackendKind::kVulkan; }
  TransferCounters transfers() const override {
    return {context_->host_to_device_bytes.load(), context_->device_to_host_bytes.load()};
  }
  std::unique_ptr<SadTemplateStore> create_sad_store(const SadShape& shape) override {
    return std::make_unique<vulkan::VulkanSadStore>(context_, shape);
  }
  std::unique_ptr<GistStore> create_gist_store(std::size_t dimension) override {
    return std::make_unique<vulkan::VulkanGistStore>(context_, dimension);
  }
  std::unique_ptr<SequenceSearch> create_sequence_search(
      const SequenceSearchParams& params) override {
    return std::make_unique<vulkan::VulkanSequenceSearch>(context_, params);
  }
  std::unique_ptr<WindowSequenceSearch> create_window_sequence_search(
      SadTemplateStore& store, const SequenceSearchParams& params) override {
    auto* own = dynamic_cast<vulkan::VulkanSadStore*>(&store);
    if (!own) return ComputeBackend::create_window_sequence_search(store, params);  // not ours
    return std::make_unique<vulkan::VulkanWindowSequenceSearch>(context_, *own, params);
  }
  void posecell_step(double* grid, const PoseCellStepParams& params) override {
    posecell_.run(grid, params);
  }

  VulkanDiagnostics diagnostics() const {
    const vulkan::Limits& limits = context_->limits();
    VulkanDiagnostics d;
    d.device_name = context_->device_name();
    d.validation_enabled = context_->validation_enabled();
    d.validation_errors = context_->validation_errors();
    d.validation_warnings = context_->validation_warnings();
    d.max_buffer_bytes = limits.max_buffer_bytes;
    d.max_groups = limits.max_groups;
    d.local_size = limits.local_size;
    d.device_storage_range = limits.device_storage_range;
    d.device_max_allocation = limits.device_max_allocation;
    d.device_max_group_count_x = limits.device_max_group_count[0];
    d.dispatches = context_->dispatch_count.load();
    d.growth_copies = context_->growth_copies.load();
    return d;
  }

 private:
  std::shared_ptr<vulkan::Context> context_;
  vulkan::VulkanPosecellStep posecell_;
};

}  // namespace

std::unique_ptr<ComputeBackend> create_vulkan_backend(const BackendOptions& options,
                                                      bool prefer_gpu_only) {
  return std::make_unique<VulkanBackend>(options, prefer_gpu_only);
}

std::optional<VulkanDiagnostics> vulkan_diagnostics(const ComputeBackend& backend) {
  const auto* vulkan = dynamic_cast<const VulkanBackend*>(&backend);
  if (!vulkan) return std::nullopt;
  return vulkan->diagnostics();
}

}  // namespace ratslam::engine
