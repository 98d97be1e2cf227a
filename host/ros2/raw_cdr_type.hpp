// RawCdrType: a Fast DDS type support that carries a ROS 2 message as its CDR bytes (the 4-byte
// encapsulation header and the fields), under the type name ROS 2 gives the message
// ("sensor_msgs::msg::dds_::Image_"). The bytes are decoded and encoded by io/cdr_messages.hpp
// and ros2/ros2_messages.hpp, the same code the bag reader uses, so no generated type code is
// needed and a payload of the wrong layout reaches the decoder (and its error) intact.
#pragma once

#include <cstdint>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <string>
#include <vector>

namespace ratslam::ros2 {

//! One sample of a RawCdrType topic: a whole CDR payload, encapsulation header first.
struct RawCdrMessage {
  std::vector<std::uint8_t> bytes;
};

class RawCdrType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  //! `type_name`: the DDS name of the ROS 2 type; `typical_size`: the bytes a payload usually
  //! needs (Fast DDS preallocates that much per sample and grows it for larger ones).
  RawCdrType(const std::string& type_name, std::uint32_t typical_size);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  //! ROS 2 topics have no key.
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5) override;
};

}  // namespace ratslam::ros2
