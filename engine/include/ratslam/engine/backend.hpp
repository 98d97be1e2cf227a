// ComputeBackend: the one interface to the heavy kernels (batch SAD, Gist distance, similarity
// matrix, pose-cell step, sequence search). Chosen once per run (--backend
// reference|cpu|vulkan|auto); the rest of the host never branches on it. The engine knows kernels,
// not RatSLAM.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "ratslam/engine/gist_distance.hpp"
#include "ratslam/engine/posecell_step.hpp"
#include "ratslam/engine/sad_match.hpp"
#include "ratslam/engine/sequence_search.hpp"
#include "ratslam/engine/window_sequence_search.hpp"

namespace ratslam::engine {

enum class BackendKind {
  kReference,  //!< scalar double loops: the truth the others are tested against
  kCpu,        //!< oneTBB + SIMD-friendly layouts
  kVulkan,     //!< Vulkan compute shaders
  kAuto,       //!< vulkan on a GPU device if one exists, else cpu
};

//! Parses "reference", "cpu", "vulkan", "auto"; throws std::invalid_argument listing them.
BackendKind parse_backend_kind(const std::string& name);

struct BackendOptions {
  //! Vulkan device: index or a substring of its name; empty = RATSLAM_VULKAN_DEVICE from the
  //! environment, else the first discrete GPU, then integrated, then any (lavapipe).
  std::string vulkan_device;
  //! Enable VK_LAYER_KHRONOS_validation and turn its errors into exceptions (tests).
  bool vulkan_validation = false;
  //! cpu backend: skip templates whose sum lower bound cannot beat the best (exact).
  bool prune = true;
};

//! Thrown when a requested backend cannot be created (e.g. no Vulkan device).
class BackendUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! Bytes moved between host and device memory since the backend was created. Vulkan counts what
//! crosses: bytes the device copies out of host-visible staging (host -> device), and bytes it
//! copies or its shaders write into host-visible read-back memory (device -> host). Reference and
//! cpu keep everything in host memory: zeros.
struct TransferCounters {
  std::uint64_t host_to_device_bytes = 0;
  std::uint64_t device_to_host_bytes = 0;
};

class ComputeBackend {
 public:
  virtual ~ComputeBackend() = default;
  //! e.g. "reference", "cpu (2 threads)", "vulkan (llvmpipe (LLVM 15.0.6, 256 bits))".
  virtual std::string name() const = 0;
  virtual BackendKind kind() const = 0;
  //! What has crossed between host and device so far (TransferCounters); zeros by default.
  virtual TransferCounters transfers() const { return {}; }

  virtual std::unique_ptr<SadTemplateStore> create_sad_store(const SadShape& shape) = 0;
  virtual std::unique_ptr<GistStore> create_gist_store(std::size_t dimension) = 0;
  //! Resident columns + line search for sequence matching (sequence_search.hpp). Throws
  //! std::invalid_argument for invalid params.
  virtual std::unique_ptr<SequenceSearch> create_sequence_search(
      const SequenceSearchParams& params) = 0;
  //! The windowed search over `store`'s templates (window_sequence_search.hpp), where the store
  //! keeps them; `store` must outlive it. Null when this backend has none (reference, cpu: their
  //! templates are in host memory, where the host computes the windows itself) or `store` is not
  //! one of its own. Throws std::invalid_argument for invalid params.
  virtual std::unique_ptr<WindowSequenceSearch> create_window_sequence_search(
      SadTemplateStore& store, const SequenceSearchParams& params) {
    (void)store;
    params.validate();
    return nullptr;
  }

  //! One attractor step on `grid` (dim_th*dim_xy*dim_xy values, layout in posecell_step.hpp),
  //! in place. The reference and cpu backends compute in double; vulkan in float (agrees within
  //! 1e-5 relative to the grid maximum).
  virtual void posecell_step(double* grid, const PoseCellStepParams& params) = 0;
};

//! Creates a backend. kAuto never throws for lack of Vulkan: it falls back to cpu and says so in
//! one log line. kVulkan throws BackendUnavailable when no device can be used.
std::unique_ptr<ComputeBackend> create_backend(BackendKind kind,
                                               const BackendOptions& options = {});

}  // namespace ratslam::engine
