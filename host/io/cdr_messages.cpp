#include "io/cdr_messages.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <cstdio>

#include "io/frame_source.hpp"

namespace ratslam {
namespace {

namespace fcdr = eprosima::fastcdr;

// Fast CDR reads primitives (alignment, byte order, bounds); strings and sequences are read here
// so that their lengths are checked against the bytes left before anything is allocated (a
// corrupt length must not ask for gigabytes) and each error names its field.
class CdrReader {
 public:
  CdrReader(const std::uint8_t* data, std::size_t size, const char* type, const std::string& what)
      : buffer_(reinterpret_cast<char*>(const_cast<std::uint8_t*>(data)), size),
        cdr_(buffer_, fcdr::Cdr::DEFAULT_ENDIAN, fcdr::Cdr::DDS_CDR),
        size_(size),
        type_(type),
        what_(what) {
    if (size < 4)
      fail("a CDR payload of " + std::to_string(size) +
           " bytes has no 4-byte encapsulation header");
    if (data[0] != 0 || data[1] > 1) {
      char header[16];
      std::snprintf(header, sizeof header, "%02x %02x", data[0], data[1]);
      fail(std::string("encapsulation ") + header +
           " is not plain CDR (00 00 big endian or 00 01 little endian)");
    }
    cdr_.read_encapsulation();
  }

  template <typename T>
  T read(const char* field) {
    T value{};
    try {
      cdr_ >> value;
    } catch (const fcdr::exception::Exception&) {
      truncated(field);
    }
    return value;
  }

  template <std::size_t N>
  void read_array(std::array<double, N>& values, const char* field) {
    try {
      cdr_.deserializeArray(values.data(), N);
    } catch (const fcdr::exception::Exception&) {
      truncated(field);
    }
  }

  RosVector3 read_vector3(const char* field) {
    RosVector3 v;
    v.x = read<double>(field);
    v.y = read<double>(field);
    v.z = read<double>(field);
    return v;
  }

  // A CDR string: uint32 length counting a terminating NUL, the characters, the NUL. Length 0
  // (no NUL) is read as "", as Fast CDR itself reads it.
  std::string read_string(const char* field) {
    const std::uint32_t length = read_length(field);
    if (length == 0) return {};
    std::string text(length, '\0');
    read_raw(&text[0], length, field);
    if (text.back() != '\0') fail(std::string(field) + " does not end with a NUL");
    text.pop_back();
    if (text.find('\0') != std::string::npos)
      fail(std::string(field) + " holds a NUL before its end");
    return text;
  }

  std::vector<std::uint8_t> read_bytes(const char* field) {
    const std::uint32_t length = read_length(field);
    std::vector<std::uint8_t> bytes(length);
    if (length > 0) read_raw(reinterpret_cast<char*>(bytes.data()), length, field);
    return bytes;
  }

  RosHeader read_header() {
    RosHeader header;
    header.stamp.sec = read<std::int32_t>("header.stamp.sec");
    header.stamp.nanosec = read<std::uint32_t>("header.stamp.nanosec");
    if (header.stamp.nanosec >= 1000000000u)
      fail("header.stamp.nanosec " + std::to_string(header.stamp.nanosec) + " is not below 10^9");
    header.frame_id = read_string("header.frame_id");
    return header;
  }

  void finish() {
    const std::size_t left = size_ - cdr_.getSerializedDataLength();
    if (left > 3)
      fail(std::to_string(left) + " bytes follow the last field (payload of " +
           std::to_string(size_) + " bytes; another message type?)");
  }

 private:
  std::size_t left() const { return size_ - cdr_.getSerializedDataLength(); }

  // A sequence or string length, checked against the bytes left.
  std::uint32_t read_length(const char* field) {
    const std::uint32_t length = read<std::uint32_t>(field);
    if (length > left())
      fail("truncated: " + std::string(field) + " holds " + std::to_string(length) +
           " bytes but only " + std::to_string(left()) + " of the payload's " +
           std::to_string(size_) + " are left");
    return length;
  }

  void read_raw(char* out, std::size_t count, const char* field) {
    try {
      cdr_.deserializeArray(out, count);
    } catch (const fcdr::exception::Exception&) {
      truncated(field);
    }
  }

  [[noreturn]] void truncated(const char* field) {
    fail("truncated: the payload of " + std::to_string(size_) + " bytes ends inside " + field);
  }
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(what_ + ": " + type_ + ": " + problem);
  }

  fcdr::FastBuffer buffer_;
  fcdr::Cdr cdr_;
  std::size_t size_;
  const char* type_;
  const std::string& what_;
};

}  // namespace

RosImage decode_cdr_image(const std::uint8_t* data, std::size_t size, const std::string& what) {
  CdrReader in(data, size, kRos2ImageType, what);
  RosImage msg;
  msg.header = in.read_header();
  msg.height = in.read<std::uint32_t>("height");
  msg.width = in.read<std::uint32_t>("width");
  msg.encoding = in.read_string("encoding");
  msg.is_bigendian = in.read<std::uint8_t>("is_bigendian");
  msg.step = in.read<std::uint32_t>("step");
  msg.data = in.read_bytes("data");
  in.finish();
  return msg;
}

RosCompressedImage decode_cdr_compressed_image(const std::uint8_t* data, std::size_t size,
                                               const std::string& what) {
  CdrReader in(data, size, kRos2CompressedImageType, what);
  RosCompressedImage msg;
  msg.header = in.read_header();
  msg.format = in.read_string("format");
  msg.data = in.read_bytes("data");
  in.finish();
  return msg;
}

RosOdometry decode_cdr_odometry(const std::uint8_t* data, std::size_t size,
                                const std::string& what) {
  CdrReader in(data, size, kRos2OdometryType, what);
  RosOdometry msg;
  msg.header = in.read_header();
  msg.child_frame_id = in.read_string("child_frame_id");
  msg.position = in.read_vector3("pose.pose.position");
  in.read_array(msg.orientation, "pose.pose.orientation");
  in.read_array(msg.pose_covariance, "pose.covariance");
  msg.linear = in.read_vector3("twist.twist.linear");
  msg.angular = in.read_vector3("twist.twist.angular");
  in.read_array(msg.twist_covariance, "twist.covariance");
  in.finish();
  return msg;
}

}  // namespace ratslam
