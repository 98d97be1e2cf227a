// Context: the Vulkan instance, the chosen physical device, its logical device and compute
// queue, the effective device limits (storage-buffer range, workgroup counts) and, in tests,
// the validation layer's messenger. Created once per VulkanBackend; every other wrapper in
// engine/vulkan/ borrows it.
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "ratslam/engine/backend.hpp"

namespace ratslam::engine::vulkan {

//! A failed Vulkan call (or a validation-layer error), with the VkResult it returned.
class VulkanError : public std::runtime_error {
 public:
  VulkanError(const std::string& what, VkResult result)
      : std::runtime_error(what), result_(result) {}
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

const char* result_name(VkResult result);

//! Throws VulkanError naming the call, the result, the file and the line unless VK_SUCCESS.
[[noreturn]] void throw_vk_error(const char* call, VkResult result, const char* file, int line);

#define RATSLAM_VK_CHECK(call)                                                                  \
  do {                                                                                          \
    const VkResult ratslam_vk_result_ = (call);                                                 \
    if (ratslam_vk_result_ != VK_SUCCESS)                                                       \
      ::ratslam::engine::vulkan::throw_vk_error(#call, ratslam_vk_result_, __FILE__, __LINE__); \
  } while (0)

//! The limits the backend works within: the device's, lowered by the environment overrides
//! RATSLAM_VULKAN_MAX_BUFFER_BYTES, RATSLAM_VULKAN_MAX_GROUPS and RATSLAM_VULKAN_LOCAL_SIZE
//! (read once, when the Context is created; tests use them to cross chunk boundaries cheaply).
struct Limits {
  VkDeviceSize max_buffer_bytes = 0;  //!< largest buffer bound as storage (range and allocation)
  std::uint32_t max_groups = 0;       //!< workgroups per dispatch along x (and y)
  std::uint32_t local_size = 64;      //!< workgroup size x of every kernel (a power of two)
  VkDeviceSize device_storage_range = 0;         //!< maxStorageBufferRange as reported
  VkDeviceSize device_max_allocation = 0;        //!< maxMemoryAllocationSize as reported
  std::uint32_t device_max_group_count[3] = {};  //!< maxComputeWorkGroupCount as reported
};

//! Where a buffer's memory lives.
enum class MemoryUse {
  kDevice,    //!< device-local (resident templates, queries); written by transfers
  kUpload,    //!< host-visible, coherent: staging for uploads
  kReadback,  //!< host-visible, coherent, cached if possible: kernel outputs read by the host
};

class Context {
 public:
  //! Throws BackendUnavailable when no instance, no (matching) device, or no compute queue.
  Context(const BackendOptions& options, bool prefer_gpu_only);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queue_family() const { return queue_family_; }
  const std::string& device_name() const { return device_name_; }
  const Limits& limits() const { return limits_; }
  bool validation_enabled() const { return messenger_ != VK_NULL_HANDLE; }

  //! Memory type index with all `required` flags (and `preferred` ones when possible).
  std::uint32_t memory_type(std::uint32_t type_bits, MemoryUse use) const;

  //! Names an object for validation messages (no-op without VK_EXT_debug_utils).
  void set_debug_name(VkObjectType type, std::uint64_t handle, const std::string& name) const;

  //! Submits one command buffer and waits for `fence`; the queue is shared, so this locks.
  //! Throws VulkanError if the validation layer reported an error since the last check.
  void submit_and_wait(VkCommandBuffer commands, VkFence fence);

  //! Validation errors seen so far (error-severity messages) and the first few messages.
  std::size_t validation_errors() const { return validation_errors_.load(); }
  std::size_t validation_warnings() const { return validation_warnings_.load(); }
  void throw_if_validation_errors();

  //! Statistics for tests: dispatches recorded, buffers grown by a device copy.
  std::atomic<std::uint64_t> dispatch_count{0};
  std::atomic<std::uint64_t> growth_copies{0};
  //! Bytes across the host-device boundary (TransferCounters): copy_buffer counts copies out of
  //! upload and into read-back buffers; a kernel whose shader writes a read-back buffer counts
  //! the bytes it writes with count_shader_readback.
  std::atomic<std::uint64_t> host_to_device_bytes{0};
  std::atomic<std::uint64_t> device_to_host_bytes{0};
  void count_shader_readback(std::uint64_t bytes) { device_to_host_bytes += bytes; }

 private:
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT types,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void* self);
  void create_instance(bool validation);
  void choose_device(const std::string& override_name, bool prefer_gpu_only);
  void create_device();
  void read_limits();
  void release();  // destroys the handles created so far, newest first

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::uint32_t queue_family_ = 0;
  std::string device_name_;
  VkPhysicalDeviceMemoryProperties memory_{};
  Limits limits_;
  PFN_vkSetDebugUtilsObjectNameEXT set_object_name_ = nullptr;

  std::mutex queue_mutex_;
  std::mutex message_mutex_;
  std::atomic<std::size_t> validation_errors_{0};
  std::atomic<std::size_t> validation_warnings_{0};
  std::size_t errors_reported_ = 0;          // errors already turned into an exception
  std::vector<std::string> error_messages_;  // the first few, for the exception text
};

}  // namespace ratslam::engine::vulkan
