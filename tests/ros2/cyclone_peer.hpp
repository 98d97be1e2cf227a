// CyclonePeer: the other side of the ROS 2 interoperability tests, a ROS 2 node as one running
// on rmw_cyclonedds would be: Eclipse Cyclone DDS (not the Fast DDS `ratslam` uses), the message
// types made by Cyclone's idlc from tests/ros2/idl/ros2_test_messages.idl, ROS 2's topic names
// ("rt/...") and QoS (reliable, volatile; keep all on the writers so that no frame a test sends
// is overwritten before it is delivered), XCDR1 (plain CDR) as rmw_cyclonedds sends. Everything
// on 127.0.0.1 with unicast discovery, on the domain the test picks, so that parallel tests do
// not meet.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "ros2_test_messages.h"

namespace ratslam::test {

class CyclonePeer {
 public:
  explicit CyclonePeer(int domain) {
    const std::string config =
        "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface "
        "address=\"127.0.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast></General>"
        "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>9"
        "</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
        "</Domain></CycloneDDS>";
    domain_ = dds_create_domain(static_cast<dds_domainid_t>(domain), config.c_str());
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    if (participant_ < 0) throw std::runtime_error("Cyclone DDS: no participant");
  }
  ~CyclonePeer() {
    dds_delete(participant_);
    if (domain_ > 0) dds_delete(domain_);
  }
  CyclonePeer(const CyclonePeer&) = delete;
  CyclonePeer& operator=(const CyclonePeer&) = delete;

  //! A writer of ROS 2 topic `ros_topic` ("/camera/image") with the type of `descriptor`.
  dds_entity_t writer(const std::string& ros_topic, const dds_topic_descriptor_t* descriptor) {
    dds_qos_t* qos = ros2_qos(DDS_HISTORY_KEEP_ALL);
    const dds_entity_t w =
        dds_create_writer(participant_, topic(ros_topic, descriptor), qos, nullptr);
    dds_delete_qos(qos);
    if (w < 0) throw std::runtime_error("Cyclone DDS: no writer for " + ros_topic);
    return w;
  }
  //! A reader of ROS 2 topic `ros_topic`, keeping every sample until taken.
  dds_entity_t reader(const std::string& ros_topic, const dds_topic_descriptor_t* descriptor) {
    dds_qos_t* qos = ros2_qos(DDS_HISTORY_KEEP_ALL);
    const dds_entity_t r =
        dds_create_reader(participant_, topic(ros_topic, descriptor), qos, nullptr);
    dds_delete_qos(qos);
    if (r < 0) throw std::runtime_error("Cyclone DDS: no reader for " + ros_topic);
    return r;
  }

  //! Waits until `writer` has matched a reader; false after `timeout`.
  static bool wait_for_reader(dds_entity_t writer, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      dds_publication_matched_status_t status;
      if (dds_get_publication_matched_status(writer, &status) == DDS_RETCODE_OK &&
          status.current_count > 0)
        return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

 private:
  static dds_qos_t* ros2_qos(dds_history_kind_t history) {
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, history, 10);
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(qos, 1, &xcdr1);
    return qos;
  }
  dds_entity_t topic(const std::string& ros_topic, const dds_topic_descriptor_t* descriptor) {
    const std::string name = "rt" + ros_topic;
    const dds_entity_t t =
        dds_create_topic(participant_, descriptor, name.c_str(), nullptr, nullptr);
    if (t < 0) throw std::runtime_error("Cyclone DDS: no topic " + name);
    return t;
  }

  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
};

}  // namespace ratslam::test
