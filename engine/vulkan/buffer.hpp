// Buffer: one VkBuffer with its own memory, move-only, named for the validation layer
// ("sad_match.templates"). GrowableBuffer: a device buffer whose capacity doubles, keeping its
// contents with a device-side copy, so resident templates are never re-sent from the host.
#pragma once

#include <vulkan/vulkan.h>

#include <string>

#include "vulkan/context.hpp"

namespace ratslam::engine::vulkan {

class CommandStream;

class Buffer {
 public:
  Buffer() = default;
  //! Storage + transfer usage. Host-visible uses (kUpload, kReadback) stay mapped for life.
  Buffer(Context& context, VkDeviceSize bytes, MemoryUse use, std::string name);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  const std::string& name() const { return name_; }
  MemoryUse use() const { return use_; }
  Context* context() const { return context_; }
  //! Host pointer to the whole buffer; nullptr unless host-visible.
  void* mapped() const { return mapped_; }
  explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }

 private:
  void release();

  Context* context_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
  MemoryUse use_ = MemoryUse::kDevice;
  std::string name_;
};

class GrowableBuffer {
 public:
  GrowableBuffer() = default;
  //! keep_contents: on growth, copy the old bytes into the new buffer on the device (inputs);
  //! false for outputs that every dispatch rewrites.
  GrowableBuffer(Context& context, MemoryUse use, std::string name, bool keep_contents);

  //! Makes capacity >= bytes (doubling from 256 bytes; never above max_bytes, which must be
  //! >= bytes). Submits the copy of the old contents through `commands` when keep_contents.
  void reserve(VkDeviceSize bytes, VkDeviceSize max_bytes, CommandStream& commands);
  const Buffer& buffer() const { return buffer_; }

 private:
  Context* context_ = nullptr;
  MemoryUse use_ = MemoryUse::kDevice;
  std::string name_;
  bool keep_contents_ = true;
  Buffer buffer_;
};

}  // namespace ratslam::engine::vulkan
