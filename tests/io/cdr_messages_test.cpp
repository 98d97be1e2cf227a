// CDR decoding of the ROS 2 messages: payloads laid out by hand (byte offsets and alignment
// worked out from the CDR rules, independent of Fast CDR) decode to their fields; Fast CDR's own
// serialisation (support/cdr_writer.hpp) round-trips in both byte orders; truncated, mistyped
// and malformed payloads are errors that name the message and the problem.
#include "io/cdr_messages.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "io/frame_source.hpp"
#include "support/cdr_writer.hpp"
#include "support/expect_error.hpp"

namespace ratslam {
namespace {

using test::CdrByteOrder;

// Little-endian payload assembled field by field; pad() aligns relative to the end of the
// 4-byte encapsulation header, as CDR does.
struct HandPayload {
  std::vector<std::uint8_t> bytes{0x00, 0x01, 0x00, 0x00};  // CDR_LE, no options
  void pad(std::size_t alignment) {
    while ((bytes.size() - 4) % alignment != 0) bytes.push_back(0xEE);  // padding is not read
  }
  template <typename T>
  void put(T value) {
    pad(sizeof(T));
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));  // this host is little endian (x86-64, arm64)
    bytes.insert(bytes.end(), raw, raw + sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    bytes.insert(bytes.end(), s.begin(), s.end());
    bytes.push_back(0);
  }
};

const std::uint8_t* at(const std::vector<std::uint8_t>& v) { return v.data(); }

TEST(CdrMessages, HandLaidCompressedImageDecodes) {
  HandPayload p;
  p.put<std::int32_t>(1700000000);
  p.put<std::uint32_t>(250000000);
  p.put_string("cam");      // offsets 8..16
  p.put_string("jpeg");     // 16..25
  p.put<std::uint32_t>(3);  // padded from 25 to 28
  for (std::uint8_t b : {0xFF, 0xD8, 0x42}) p.bytes.push_back(b);
  ASSERT_EQ(p.bytes.size(), 4u + 32u + 3u);
  const RosCompressedImage msg = decode_cdr_compressed_image(at(p.bytes), p.bytes.size(), "m");
  EXPECT_EQ(msg.header.stamp.sec, 1700000000);
  EXPECT_EQ(msg.header.stamp.nanosec, 250000000u);
  EXPECT_DOUBLE_EQ(msg.header.stamp.seconds(), 1700000000.25);
  EXPECT_EQ(msg.header.frame_id, "cam");
  EXPECT_EQ(msg.format, "jpeg");
  EXPECT_EQ(msg.data, (std::vector<std::uint8_t>{0xFF, 0xD8, 0x42}));
}

TEST(CdrMessages, HandLaidOdometryDecodesWithItsDoublesAlignedToEight) {
  HandPayload p;
  p.put<std::int32_t>(12);
  p.put<std::uint32_t>(5);
  p.put_string("odom");  // 8..17
  p.put_string("base");  // length at 20, characters to 29
  std::vector<double> values;
  for (int i = 0; i < 3 + 4 + 36 + 3 + 3 + 36; ++i) values.push_back(0.5 * i);
  values[3 + 4 + 36] = 0.75;                 // twist.twist.linear.x
  values[3 + 4 + 36 + 5] = -0.2;             // twist.twist.angular.z
  for (double v : values) p.put<double>(v);  // the first one padded from 29 to 32
  ASSERT_EQ(p.bytes.size(), 4u + 32u + 8u * values.size());
  const RosOdometry msg = decode_cdr_odometry(at(p.bytes), p.bytes.size(), "m");
  EXPECT_EQ(msg.header.stamp.sec, 12);
  EXPECT_EQ(msg.header.stamp.nanosec, 5u);
  EXPECT_EQ(msg.header.frame_id, "odom");
  EXPECT_EQ(msg.child_frame_id, "base");
  EXPECT_EQ(msg.position.x, 0.0);
  EXPECT_EQ(msg.position.z, 1.0);
  EXPECT_EQ(msg.orientation[3], 3.0);
  EXPECT_EQ(msg.pose_covariance[35], 0.5 * 42);
  EXPECT_EQ(msg.linear.x, 0.75);
  EXPECT_EQ(msg.linear.y, 0.5 * 44);
  EXPECT_EQ(msg.angular.z, -0.2);
  EXPECT_EQ(msg.twist_covariance[0], 0.5 * 49);
}

RosImage sample_image() {
  RosImage msg;
  msg.header = test::ros2_stamped(3.5, "camera_optical");
  msg.height = 2;
  msg.width = 3;
  msg.encoding = "rgb8";
  msg.is_bigendian = 1;
  msg.step = 10;
  for (int i = 0; i < 20; ++i) msg.data.push_back(static_cast<std::uint8_t>(7 * i));
  return msg;
}

RosOdometry sample_odometry() {
  RosOdometry msg;
  msg.header = test::ros2_stamped(2.0, "odom");
  msg.child_frame_id = "base_link";
  msg.position = {1.0, 2.0, 3.0};
  msg.orientation = {0.0, 0.0, 0.6, 0.8};
  msg.pose_covariance[7] = 0.01;
  msg.linear = {0.4, 99.0, 0.0};
  msg.angular = {-99.0, 0.0, 0.3};
  msg.twist_covariance[35] = 0.02;
  return msg;
}

TEST(CdrMessages, FastCdrSerialisationRoundTripsInBothByteOrders) {
  for (CdrByteOrder order : {CdrByteOrder::kLittle, CdrByteOrder::kBig}) {
    const RosImage image = sample_image();
    const std::vector<std::uint8_t> bytes = test::cdr_image(image, order);
    EXPECT_EQ(bytes[1], order == CdrByteOrder::kLittle ? 1 : 0);
    const RosImage back = decode_cdr_image(at(bytes), bytes.size(), "m");
    EXPECT_EQ(back.header.stamp.sec, 3);
    EXPECT_EQ(back.header.stamp.nanosec, 500000000u);
    EXPECT_EQ(back.header.frame_id, "camera_optical");
    EXPECT_EQ(back.height, 2u);
    EXPECT_EQ(back.width, 3u);
    EXPECT_EQ(back.encoding, "rgb8");
    EXPECT_EQ(back.is_bigendian, 1);
    EXPECT_EQ(back.step, 10u);
    EXPECT_EQ(back.data, image.data);

    const RosOdometry odom = sample_odometry();
    const std::vector<std::uint8_t> odom_bytes = test::cdr_odometry(odom, order);
    const RosOdometry odom_back = decode_cdr_odometry(at(odom_bytes), odom_bytes.size(), "m");
    EXPECT_EQ(odom_back.child_frame_id, "base_link");
    EXPECT_EQ(odom_back.position.y, 2.0);
    EXPECT_EQ(odom_back.orientation, odom.orientation);
    EXPECT_EQ(odom_back.pose_covariance, odom.pose_covariance);
    EXPECT_EQ(odom_back.linear.x, 0.4);
    EXPECT_EQ(odom_back.angular.z, 0.3);
    EXPECT_EQ(odom_back.twist_covariance, odom.twist_covariance);
  }
  // Big endian really is another byte order: the same stamp's bytes reversed.
  const auto le = test::cdr_image(sample_image(), CdrByteOrder::kLittle);
  const auto be = test::cdr_image(sample_image(), CdrByteOrder::kBig);
  EXPECT_EQ(le[4], be[7]);
  EXPECT_EQ(le[7], be[4]);
}

TEST(CdrMessages, UpToThreeBytesOfEndPaddingAreAcceptedMoreAreNot) {
  std::vector<std::uint8_t> bytes = test::cdr_image(sample_image());
  for (int i = 0; i < 3; ++i) bytes.push_back(0);
  EXPECT_EQ(decode_cdr_image(at(bytes), bytes.size(), "m").data.size(), 20u);
  bytes.push_back(0);
  EXPECT_ERROR_MENTIONING(InputError, decode_cdr_image(at(bytes), bytes.size(), "msg#4"),
                          {"msg#4", "sensor_msgs/msg/Image", "4 bytes follow the last field"});
}

TEST(CdrMessages, EveryTruncationIsNamedAsTruncated) {
  const std::vector<std::uint8_t> full = test::cdr_odometry(sample_odometry());
  for (std::size_t size = 4; size < full.size(); ++size) {
    SCOPED_TRACE(size);
    EXPECT_ERROR_MENTIONING(InputError, decode_cdr_odometry(at(full), size, "odom#0"),
                            {"odom#0", "nav_msgs/msg/Odometry", "truncated"});
  }
  const std::vector<std::uint8_t> image = test::cdr_image(sample_image());
  // Cut inside the pixel bytes: the data length names what is missing.
  EXPECT_ERROR_MENTIONING(InputError, decode_cdr_image(at(image), image.size() - 5, "img#2"),
                          {"img#2", "truncated: data holds 20 bytes but only 15"});
}

TEST(CdrMessages, AnotherTypesPayloadIsRefused) {
  // An Image payload read as Odometry runs out of bytes; Odometry read as CompressedImage has
  // bytes over or a format string that does not fit.
  const std::vector<std::uint8_t> image = test::cdr_image(sample_image());
  EXPECT_THROW(decode_cdr_odometry(at(image), image.size(), "m"), InputError);
  const std::vector<std::uint8_t> odom = test::cdr_odometry(sample_odometry());
  EXPECT_THROW(decode_cdr_compressed_image(at(odom), odom.size(), "m"), InputError);
}

TEST(CdrMessages, BadHeadersAndFieldsAreNamed) {
  const std::vector<std::uint8_t> two{0x00, 0x01};
  EXPECT_ERROR_MENTIONING(InputError, decode_cdr_image(at(two), two.size(), "m"),
                          {"2 bytes", "encapsulation header"});
  std::vector<std::uint8_t> bytes = test::cdr_image(sample_image());
  bytes[1] = 0x03;  // PL_CDR_LE: a parameter list, not what ROS 2 writes
  EXPECT_ERROR_MENTIONING(InputError, decode_cdr_image(at(bytes), bytes.size(), "m"),
                          {"encapsulation 00 03", "not plain CDR"});

  RosImage image = sample_image();
  image.header.stamp.nanosec = 1000000000u;
  bytes = test::cdr_image(image);
  EXPECT_ERROR_MENTIONING(InputError, decode_cdr_image(at(bytes), bytes.size(), "m"),
                          {"header.stamp.nanosec 1000000000"});

  HandPayload p;  // a frame_id whose last byte is not the NUL
  p.put<std::int32_t>(1);
  p.put<std::uint32_t>(0);
  p.put<std::uint32_t>(3);
  for (char c : std::string("cam")) p.bytes.push_back(static_cast<std::uint8_t>(c));
  EXPECT_ERROR_MENTIONING(InputError, decode_cdr_compressed_image(at(p.bytes), p.bytes.size(), "m"),
                          {"header.frame_id does not end with a NUL"});
}

TEST(CdrMessages, AHugeLengthIsRefusedBeforeAnythingIsAllocated) {
  HandPayload p;
  p.put<std::int32_t>(1);
  p.put<std::uint32_t>(0);
  p.put_string("");
  p.put_string("png");
  p.put<std::uint32_t>(0xFFFFFFF0u);  // data: ~4 GB claimed, 2 bytes present
  p.bytes.push_back(1);
  p.bytes.push_back(2);
  EXPECT_ERROR_MENTIONING(InputError, decode_cdr_compressed_image(at(p.bytes), p.bytes.size(), "m"),
                          {"data holds 4294967280 bytes but only 2"});
}

}  // namespace
}  // namespace ratslam
