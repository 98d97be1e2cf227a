// Instance, device choice, logical device, limits and the validation messenger.
#include "vulkan/context.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <sstream>

namespace ratslam::engine::vulkan {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr std::size_t kKeptMessages = 8;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

const char* type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "CPU";
    default:
      return "other";
  }
}

// Lower is better: discrete, integrated, virtual, CPU, other.
int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return 3;
    default:
      return 4;
  }
}

// Parses a positive integer environment override; 0 when unset. Throws naming the variable.
std::uint64_t env_limit(const char* variable) {
  const char* text = std::getenv(variable);
  if (text == nullptr || *text == '\0') return 0;
  char* end = nullptr;
  const unsigned long long value = std::strtoull(text, &end, 10);
  if (*end != '\0' || value == 0)
    throw std::invalid_argument(std::string(variable) + "='" + text +
                                "': expected a positive integer");
  return value;
}

bool has_compute_queue(VkPhysicalDevice device, std::uint32_t* family) {
  std::uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
  for (std::uint32_t i = 0; i < count; ++i) {
    if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) {
      if (family) *family = i;
      return true;
    }
  }
  return false;
}

}  // namespace

const char* result_name(VkResult result) {
  switch (result) {
#define RATSLAM_VK_RESULT_CASE(r) \
  case r:                         \
    return #r;
    RATSLAM_VK_RESULT_CASE(VK_SUCCESS)
    RATSLAM_VK_RESULT_CASE(VK_NOT_READY)
    RATSLAM_VK_RESULT_CASE(VK_TIMEOUT)
    RATSLAM_VK_RESULT_CASE(VK_INCOMPLETE)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_DEVICE_LOST)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    RATSLAM_VK_RESULT_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
#undef RATSLAM_VK_RESULT_CASE
    default:
      return "VkResult (unnamed)";
  }
}

void throw_vk_error(const char* call, VkResult result, const char* file, int line) {
  std::ostringstream what;
  what << call << " failed: " << result_name(result) << " (" << static_cast<int>(result) << ") at "
       << file << ":" << line;
  throw VulkanError(what.str(), result);
}

Context::Context(const BackendOptions& options, bool prefer_gpu_only) {
  try {
    create_instance(options.vulkan_validation);
    std::string override_name = options.vulkan_device;
    if (override_name.empty()) {
      const char* env = std::getenv("RATSLAM_VULKAN_DEVICE");
      if (env) override_name = env;
    }
    choose_device(override_name, prefer_gpu_only);
    create_device();
    read_limits();
  } catch (...) {
    release();  // a throwing constructor runs no destructor
    throw;
  }
}

Context::~Context() { release(); }

void Context::release() {
  if (device_) vkDestroyDevice(device_, nullptr);
  device_ = VK_NULL_HANDLE;
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  messenger_ = VK_NULL_HANDLE;
  if (instance_) vkDestroyInstance(instance_, nullptr);
  instance_ = VK_NULL_HANDLE;
}

void Context::create_instance(bool validation) {
  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  if (validation) {
    std::uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> available(count);
    vkEnumerateInstanceLayerProperties(&count, available.data());
    const bool found = std::any_of(available.begin(), available.end(), [](const auto& layer) {
      return std::string(layer.layerName) == kValidationLayer;
    });
    if (!found)
      throw BackendUnavailable(std::string("vulkan_validation is on but ") + kValidationLayer +
                               " is not installed (Debian: vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }

  VkApplicationInfo app{};

  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "ratslam";
  app.pEngineName = "ratslam_engine";
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  const VkResult result = vkCreateInstance(&info, nullptr, &instance_);
  if (result != VK_SUCCESS)
    throw BackendUnavailable(std::string("cannot create a Vulkan instance (") +
                             result_name(result) + "): no Vulkan driver (ICD) installed?");

  if (validation) {
    VkDebugUtilsMessengerCreateInfoEXT messenger{};
    messenger.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    messenger.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger.pfnUserCallback = &Context::on_message;
    messenger.pUserData = this;
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) throw BackendUnavailable("VK_EXT_debug_utils is not available");
    RATSLAM_VK_CHECK(create(instance_, &messenger, nullptr, &messenger_));
    set_object_name_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
        vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));
  }
}

void Context::choose_device(const std::string& override_name, bool prefer_gpu_only) {
  std::uint32_t count = 0;
  RATSLAM_VK_CHECK(vkEnumeratePhysicalDevices(instance_, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  RATSLAM_VK_CHECK(vkEnumeratePhysicalDevices(instance_, &count, devices.data()));
  if (devices.empty()) throw BackendUnavailable("no Vulkan device found");

  std::vector<VkPhysicalDeviceProperties> properties(count);
  std::ostringstream available;
  for (std::uint32_t i = 0; i < count; ++i) {
    vkGetPhysicalDeviceProperties(devices[i], &properties[i]);
    available << (i ? ", " : "") << i << ": " << properties[i].deviceName << " ("
              << type_name(properties[i].deviceType) << ")";
  }

  std::int64_t chosen = -1;
  if (!override_name.empty()) {
    const bool is_index = std::all_of(override_name.begin(), override_name.end(),
                                      [](unsigned char c) { return std::isdigit(c); });
    for (std::uint32_t i = 0; i < count && chosen < 0; ++i) {
      const bool match = is_index ? std::to_string(i) == override_name
                                  : lower(properties[i].deviceName).find(lower(override_name)) !=
                                        std::string::npos;
      if (match) chosen = i;
    }
    if (chosen < 0)
      throw BackendUnavailable("Vulkan device '" + override_name +
                               "' not found (available: " + available.str() + ")");
    if (!has_compute_queue(devices[chosen], nullptr))
      throw BackendUnavailable("Vulkan device '" + override_name + "' has no compute queue");
  } else {
    for (std::uint32_t i = 0; i < count; ++i) {
      if (!has_compute_queue(devices[i], nullptr)) continue;
      if (chosen < 0 ||
          type_rank(properties[i].deviceType) < type_rank(properties[chosen].deviceType))
        chosen = i;
    }
    if (chosen < 0)
      throw BackendUnavailable(
          "no Vulkan device with a compute queue (available: " + available.str() + ")");
  }
  if (prefer_gpu_only && properties[chosen].deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU)
    throw BackendUnavailable(std::string("the only usable Vulkan device is a CPU rasteriser (") +
                             properties[chosen].deviceName + ")");
  physical_ = devices[chosen];
  device_name_ = properties[chosen].deviceName;
  has_compute_queue(physical_, &queue_family_);
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
}

void Context::create_device() {
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{};
  queue.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  queue.queueFamilyIndex = queue_family_;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  VkDeviceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue;
  RATSLAM_VK_CHECK(vkCreateDevice(physical_, &info, nullptr, &device_));
  vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
}

void Context::read_limits() {
  VkPhysicalDeviceMaintenance3Properties maintenance3{};
  maintenance3.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES;
  VkPhysicalDeviceProperties2 properties{};
  properties.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  properties.pNext = &maintenance3;
  vkGetPhysicalDeviceProperties2(physical_, &properties);
  const VkPhysicalDeviceLimits& device = properties.properties.limits;

  limits_.device_storage_range = device.maxStorageBufferRange;
  limits_.device_max_allocation = maintenance3.maxMemoryAllocationSize;
  for (int i = 0; i < 3; ++i)
    limits_.device_max_group_count[i] = device.maxComputeWorkGroupCount[i];
  limits_.max_buffer_bytes =
      std::min<VkDeviceSize>(device.maxStorageBufferRange, maintenance3.maxMemoryAllocationSize);
  limits_.max_groups =
      std::min(device.maxComputeWorkGroupCount[0], device.maxComputeWorkGroupCount[1]);
  if (const std::uint64_t bytes = env_limit("RATSLAM_VULKAN_MAX_BUFFER_BYTES"))
    limits_.max_buffer_bytes = std::min<VkDeviceSize>(limits_.max_buffer_bytes, bytes);
  if (const std::uint64_t groups = env_limit("RATSLAM_VULKAN_MAX_GROUPS"))
    limits_.max_groups =
        static_cast<std::uint32_t>(std::min<std::uint64_t>(limits_.max_groups, groups));
  const std::uint32_t max_local =
      std::min(device.maxComputeWorkGroupSize[0], device.maxComputeWorkGroupInvocations);
  if (const std::uint64_t local = env_limit("RATSLAM_VULKAN_LOCAL_SIZE")) {
    if ((local & (local - 1)) != 0 || local > max_local)
      throw std::invalid_argument("RATSLAM_VULKAN_LOCAL_SIZE=" + std::to_string(local) +
                                  ": expected a power of two <= " + std::to_string(max_local));
    limits_.local_size = static_cast<std::uint32_t>(local);
  }
  while (limits_.local_size > max_local) limits_.local_size /= 2;
}

std::uint32_t Context::memory_type(std::uint32_t type_bits, MemoryUse use) const {
  VkMemoryPropertyFlags required = 0;
  VkMemoryPropertyFlags preferred = 0;
  switch (use) {
    case MemoryUse::kDevice:
      preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
      break;
    case MemoryUse::kUpload:
      required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      break;
    case MemoryUse::kReadback:
      required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
      break;
  }
  std::int64_t fallback = -1;
  for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    const VkMemoryPropertyFlags flags = memory_.memoryTypes[i].propertyFlags;
    if (!(type_bits & (1u << i)) || (flags & required) != required) continue;
    if ((flags & preferred) == preferred) return i;
    if (fallback < 0) fallback = i;
  }
  if (fallback < 0) throw VulkanError("no suitable memory type", VK_ERROR_FEATURE_NOT_PRESENT);
  return static_cast<std::uint32_t>(fallback);
}

void Context::set_debug_name(VkObjectType type, std::uint64_t handle,
                             const std::string& name) const {
  if (!set_object_name_) return;
  VkDebugUtilsObjectNameInfoEXT info{};
  info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT;
  info.objectType = type;
  info.objectHandle = handle;
  info.pObjectName = name.c_str();
  RATSLAM_VK_CHECK(set_object_name_(device_, &info));
}

void Context::submit_and_wait(VkCommandBuffer commands, VkFence fence) {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    VkSubmitInfo submit{};
    submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &commands;
    RATSLAM_VK_CHECK(vkResetFences(device_, 1, &fence));
    RATSLAM_VK_CHECK(vkQueueSubmit(queue_, 1, &submit, fence));
    RATSLAM_VK_CHECK(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX));
  }
  throw_if_validation_errors();
}

void Context::throw_if_validation_errors() {
  std::lock_guard<std::mutex> lock(message_mutex_);
  const std::size_t errors = validation_errors_.load();
  if (errors == errors_reported_) return;
  errors_reported_ = errors;
  std::string what = "Vulkan validation: " + std::to_string(errors) + " error(s)";
  for (const std::string& message : error_messages_) what += "\n  " + message;
  throw VulkanError(what, VK_ERROR_VALIDATION_FAILED_EXT);
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void* self) {
  auto* context = static_cast<Context*>(self);
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    std::lock_guard<std::mutex> lock(context->message_mutex_);
    ++context->validation_errors_;
    if (context->error_messages_.size() < kKeptMessages)
      context->error_messages_.emplace_back(data->pMessage ? data->pMessage : "(no message)");
  } else {
    ++context->validation_warnings_;
  }
  return VK_FALSE;  // never abort the call that triggered the message
}

}  // namespace ratslam::engine::vulkan
