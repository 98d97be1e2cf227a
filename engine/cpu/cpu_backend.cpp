// The cpu backend: oneTBB over templates and SIMD-friendly layouts (see the kernels' files).
#include <tbb/info.h>

#include <mutex>

#include "backend_factories.hpp"
#include "cpu/cpu_kernels.hpp"

namespace ratslam::engine {
namespace {

class CpuBackend final : public ComputeBackend {
 public:
  explicit CpuBackend(const BackendOptions& options) : prune_(options.prune) {}

  std::string name() const override {
    const int threads = tbb::info::default_concurrency();
    return "cpu (" + std::to_string(threads) + (threads == 1 ? " thread" : " threads") +
           (prune_ ? ", pruning)" : ")");
  }
  BackendKind kind() const override { return BackendKind::kCpu; }
  std::unique_ptr<SadTemplateStore> create_sad_store(const SadShape& shape) override {
    return cpu::make_sad_store(shape, prune_);
  }
  std::unique_ptr<GistStore> create_gist_store(std::size_t dimension) override {
    return cpu::make_gist_store(dimension);
  }
  std::unique_ptr<SequenceSearch> create_sequence_search(
      const SequenceSearchParams& params) override {
    return cpu::make_sequence_search(params);
  }
  void posecell_step(double* grid, const PoseCellStepParams& params) override {
    const std::lock_guard<std::mutex> lock(stepper_mutex_);  // the stepper's scratch is shared
    stepper_.step(grid, params);
  }

 private:
  bool prune_;
  std::mutex stepper_mutex_;
  cpu::PoseCellStepper stepper_;
};

}  // namespace

std::unique_ptr<ComputeBackend> create_cpu_backend(const BackendOptions& options) {
  return std::make_unique<CpuBackend>(options);
}

}  // namespace ratslam::engine
