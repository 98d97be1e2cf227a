#include "ros2/raw_cdr_type.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>

namespace ratslam::ros2 {

namespace rtps = eprosima::fastrtps::rtps;

RawCdrType::RawCdrType(const std::string& type_name, std::uint32_t typical_size) {
  setName(type_name.c_str());
  m_typeSize = typical_size;
  m_isGetKeyDefined = false;
}

bool RawCdrType::serialize(void* data, rtps::SerializedPayload_t* payload) {
  const auto& message = *static_cast<const RawCdrMessage*>(data);
  if (message.bytes.size() < 4 || message.bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, message.bytes.data(), message.bytes.size());
  payload->length = static_cast<std::uint32_t>(message.bytes.size());
  payload->encapsulation = message.bytes[1] == 1 ? CDR_LE : CDR_BE;
  return true;
}

bool RawCdrType::deserialize(rtps::SerializedPayload_t* payload, void* data) {
  auto& message = *static_cast<RawCdrMessage*>(data);
  message.bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<std::uint32_t()> RawCdrType::getSerializedSizeProvider(void* data) {
  const auto* message = static_cast<const RawCdrMessage*>(data);
  return [message] { return static_cast<std::uint32_t>(message->bytes.size()); };
}

void* RawCdrType::createData() { return new RawCdrMessage(); }

void RawCdrType::deleteData(void* data) { delete static_cast<RawCdrMessage*>(data); }

bool RawCdrType::getKey(void*, rtps::InstanceHandle_t*, bool) { return false; }

}  // namespace ratslam::ros2
