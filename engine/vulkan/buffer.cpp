#include "vulkan/buffer.hpp"

#include <algorithm>
#include <utility>

#include "vulkan/command.hpp"

namespace ratslam::engine::vulkan {

Buffer::Buffer(Context& context, VkDeviceSize bytes, MemoryUse use, std::string name)
    : context_(&context), size_(bytes), use_(use), name_(std::move(name)) {
  VkDevice device = context.device();
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = bytes;
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
               VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  RATSLAM_VK_CHECK(vkCreateBuffer(device, &info, nullptr, &buffer_));
  try {
    VkMemoryRequirements requirements;
    vkGetBufferMemoryRequirements(device, buffer_, &requirements);
    VkMemoryAllocateInfo allocate{};
    allocate.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    allocate.allocationSize = requirements.size;
    allocate.memoryTypeIndex = context.memory_type(requirements.memoryTypeBits, use);
    RATSLAM_VK_CHECK(vkAllocateMemory(device, &allocate, nullptr, &memory_));
    RATSLAM_VK_CHECK(vkBindBufferMemory(device, buffer_, memory_, 0));
    if (use != MemoryUse::kDevice)
      RATSLAM_VK_CHECK(vkMapMemory(device, memory_, 0, VK_WHOLE_SIZE, 0, &mapped_));
    context.set_debug_name(VK_OBJECT_TYPE_BUFFER, reinterpret_cast<std::uint64_t>(buffer_), name_);
  } catch (...) {
    release();
    throw;
  }
}

Buffer::~Buffer() { release(); }

Buffer::Buffer(Buffer&& other) noexcept { *this = std::move(other); }

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    release();
    context_ = std::exchange(other.context_, nullptr);
    buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
    size_ = std::exchange(other.size_, 0);
    mapped_ = std::exchange(other.mapped_, nullptr);
    use_ = other.use_;
    name_ = std::move(other.name_);
  }
  return *this;
}

void Buffer::release() {
  if (!context_) return;
  if (buffer_) vkDestroyBuffer(context_->device(), buffer_, nullptr);
  if (memory_) vkFreeMemory(context_->device(), memory_, nullptr);  // also unmaps
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  mapped_ = nullptr;
}

GrowableBuffer::GrowableBuffer(Context& context, MemoryUse use, std::string name,
                               bool keep_contents)
    : context_(&context), use_(use), name_(std::move(name)), keep_contents_(keep_contents) {}

void GrowableBuffer::reserve(VkDeviceSize bytes, VkDeviceSize max_bytes, CommandStream& commands) {
  const VkDeviceSize old_size = buffer_ ? buffer_.size() : 0;
  if (bytes <= old_size) return;
  VkDeviceSize capacity = std::max<VkDeviceSize>(old_size, 256);
  while (capacity < bytes) capacity *= 2;
  capacity = std::min(capacity, max_bytes);
  Buffer grown(*context_, capacity, use_, name_);
  if (keep_contents_ && old_size > 0) {
    VkCommandBuffer cmd = commands.begin();
    copy_buffer(cmd, buffer_, 0, grown, 0, old_size);
    commands.submit_and_wait();  // the old buffer may be destroyed only after the copy
    ++context_->growth_copies;
  }
  buffer_ = std::move(grown);
}

}  // namespace ratslam::engine::vulkan
