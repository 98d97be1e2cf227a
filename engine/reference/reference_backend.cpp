// The reference backend: scalar double-precision loops, single-threaded.
#include "backend_factories.hpp"
#include "reference/reference_kernels.hpp"

namespace ratslam::engine {
namespace {

class ReferenceBackend final : public ComputeBackend {
 public:
  std::string name() const override { return "reference"; }
  BackendKind kind() const override { return BackendKind::kReference; }
  std::unique_ptr<SadTemplateStore> create_sad_store(const SadShape& shape) override {
    return reference::make_sad_store(shape);
  }
  std::unique_ptr<GistStore> create_gist_store(std::size_t dimension) override {
    return reference::make_gist_store(dimension);
  }
  std::unique_ptr<SequenceSearch> create_sequence_search(
      const SequenceSearchParams& params) override {
    return reference::make_sequence_search(params);
  }
  void posecell_step(double* grid, const PoseCellStepParams& params) override {
    reference::posecell_step(grid, params);
  }
};

}  // namespace

std::unique_ptr<ComputeBackend> create_reference_backend() {
  return std::make_unique<ReferenceBackend>();
}

}  // namespace ratslam::engine
