#include "ros2/dds_node.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>

#include "io/ros_topics.hpp"
#include "ros2/raw_cdr_type.hpp"

namespace ratslam::ros2 {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// ROS 2's default QoS for topics (rmw_qos_profile_default), with the history memory that grows
// for unbounded types as rmw_fastrtps sets it.
template <typename Qos>
void ros2_default_qos(Qos& qos, bool best_effort) {
  qos.reliability().kind =
      best_effort ? dds::BEST_EFFORT_RELIABILITY_QOS : dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 10;
  qos.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

// A reliable writer repairs a lost sample only after its next heartbeat; Fast DDS's default of
// 3 s is longer than a keep-last-10 history lasts at camera rates (1 s at 10 Hz), so a sample
// lost on the wire would be overwritten before it is resent. 100 ms repairs it in time.
void repair_in_time(dds::DataWriterQos& qos) {
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000u);
}

// How long a closing node waits for its subscribers to acknowledge what it published last, so
// that a run that ends does not take its final pose, view template and map with it.
constexpr std::chrono::seconds kFinalAcknowledgmentWait(2);

class ReaderListener final : public dds::DataReaderListener {
 public:
  explicit ReaderListener(DdsNode::Receive receive) : receive_(std::move(receive)) {}
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) receive_(sample_.bytes);
  }

 private:
  DdsNode::Receive receive_;
  RawCdrMessage sample_;
};

class FastDdsWriter final : public DdsNode::Writer {
 public:
  explicit FastDdsWriter(dds::DataWriter* writer) : writer_(writer) {}
  bool write(const std::vector<std::uint8_t>& bytes) override {
    sample_.bytes = bytes;
    return writer_->write(&sample_);
  }
  dds::DataWriter* writer() const { return writer_; }

 private:
  dds::DataWriter* writer_;
  RawCdrMessage sample_;
};

}  // namespace

struct DdsNode::Impl {
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::map<std::string, dds::TypeSupport> types;
  std::map<std::string, dds::Topic*> topics;
  std::vector<std::unique_ptr<ReaderListener>> listeners;
  std::vector<dds::DataReader*> readers;
  std::map<std::string, std::unique_ptr<FastDdsWriter>> writers;

  dds::Topic* topic(const std::string& ros_topic, const std::string& type,
                    std::uint32_t typical_size) {
    const std::string name = dds_topic_name(ros_topic);
    if (auto it = topics.find(name); it != topics.end()) return it->second;
    if (!types.count(type)) {
      dds::TypeSupport support(new RawCdrType(type, typical_size));
      if (support.register_type(participant) != ReturnCode_t::RETCODE_OK)
        throw DdsError("DDS: cannot register type " + type);
      types.emplace(type, support);
    }
    dds::Topic* made = participant->create_topic(name, type, dds::TOPIC_QOS_DEFAULT);
    if (!made) throw DdsError("DDS: cannot make topic " + name + " of type " + type);
    topics.emplace(name, made);
    return made;
  }
};

DdsNode::DdsNode(const DdsNodeOptions& options) : impl_(std::make_unique<Impl>()) {
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name(options.name);
  if (options.localhost_only) {
    // Loopback only, as ROS 2 does for ROS_LOCALHOST_ONLY; peers on it are found by unicast
    // (the well-known ports of the first participants of the domain), so no multicast is needed.
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(udp);
    rtps::Locator_t peer;
    peer.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
    qos.wire_protocol().builtin.initialPeersList.push_back(peer);
  }
  impl_->participant = dds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<dds::DomainId_t>(options.domain), qos);
  if (!impl_->participant)
    throw DdsError("DDS: cannot join domain " + std::to_string(options.domain));
  impl_->publisher = impl_->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber = impl_->participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!impl_->publisher || !impl_->subscriber)
    throw DdsError("DDS: cannot make a publisher and a subscriber");
}

DdsNode::~DdsNode() {
  unsubscribe_all();  // first, so that no listener runs while the rest goes
  // One deadline for all writers, so that a subscriber that vanished costs the wait once.
  const auto deadline = std::chrono::steady_clock::now() + kFinalAcknowledgmentWait;
  for (auto& [name, writer] : impl_->writers) {
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    writer->writer()->wait_for_acknowledgments(
        eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(left.count() / 1000000000),
                                       static_cast<std::uint32_t>(left.count() % 1000000000)));
  }
  for (auto& [name, writer] : impl_->writers) impl_->publisher->delete_datawriter(writer->writer());
  impl_->participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
}

void DdsNode::subscribe(const std::string& topic, const std::string& type, bool best_effort,
                        Receive receive) {
  dds::Topic* t = impl_->topic(topic, type, 4096);
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  ros2_default_qos(qos, best_effort);
  auto listener = std::make_unique<ReaderListener>(std::move(receive));
  dds::DataReader* reader = impl_->subscriber->create_datareader(t, qos, listener.get());
  if (!reader) throw DdsError("DDS: cannot subscribe to " + topic + " (" + type + ")");
  impl_->listeners.push_back(std::move(listener));
  impl_->readers.push_back(reader);
}

void DdsNode::unsubscribe_all() {
  for (dds::DataReader* reader : impl_->readers) {
    reader->set_listener(nullptr);
    impl_->subscriber->delete_datareader(reader);
  }
  impl_->readers.clear();
  impl_->listeners.clear();
}

DdsNode::Writer& DdsNode::advertise(const std::string& topic, const std::string& type,
                                    std::uint32_t typical_size) {
  dds::Topic* t = impl_->topic(topic, type, typical_size);
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  ros2_default_qos(qos, false);
  repair_in_time(qos);
  dds::DataWriter* writer = impl_->publisher->create_datawriter(t, qos);
  if (!writer) throw DdsError("DDS: cannot publish " + topic + " (" + type + ")");
  auto& slot = impl_->writers[dds_topic_name(topic)];
  slot = std::make_unique<FastDdsWriter>(writer);
  return *slot;
}

int DdsNode::matched_readers(const std::string& topic) const {
  const auto it = impl_->writers.find(dds_topic_name(topic));
  if (it == impl_->writers.end()) return 0;
  dds::PublicationMatchedStatus status;
  it->second->writer()->get_publication_matched_status(status);
  return status.current_count;
}

std::string dds_topic_name(const std::string& ros_topic) {
  return "rt" + normalise_ros_topic(ros_topic);
}

}  // namespace ratslam::ros2
