// A ROS 1 message kept serialized, for a topic whose message package is not installed (RTAB-Map's
// Info): subscribing with it accepts any type (md5 "*", as topic_tools::ShapeShifter does, which
// Debian does not package for C++), and the publisher's type and definition come from the
// connection header. Publishing one (tests) sends `type`, `md5sum` and `definition` as given.
#pragma once
#include <ros/message_traits.h>
#include <ros/serialization.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace rb5::ros1 {

struct RawMessage {
  std::string type = "*";
  std::string md5sum = "*";
  std::string definition;
  std::vector<std::uint8_t> bytes;

  using Ptr = boost::shared_ptr<RawMessage>;
  using ConstPtr = boost::shared_ptr<const RawMessage>;
};

}  // namespace rb5::ros1

namespace ros {
namespace message_traits {
template <>
struct IsMessage<rb5::ros1::RawMessage> : TrueType {};
template <>
struct IsMessage<const rb5::ros1::RawMessage> : TrueType {};
template <>
struct MD5Sum<rb5::ros1::RawMessage> {
  static const char* value(const rb5::ros1::RawMessage& m) { return m.md5sum.c_str(); }
  static const char* value() { return "*"; }
};
template <>
struct DataType<rb5::ros1::RawMessage> {
  static const char* value(const rb5::ros1::RawMessage& m) { return m.type.c_str(); }
  static const char* value() { return "*"; }
};
template <>
struct Definition<rb5::ros1::RawMessage> {
  static const char* value(const rb5::ros1::RawMessage& m) { return m.definition.c_str(); }
  static const char* value() { return ""; }
};
}  // namespace message_traits

namespace serialization {
template <>
struct Serializer<rb5::ros1::RawMessage> {
  template <typename Stream>
  static void write(Stream& stream, const rb5::ros1::RawMessage& m) {
    if (!m.bytes.empty())
      std::memcpy(stream.advance(m.bytes.size()), m.bytes.data(), m.bytes.size());
  }
  template <typename Stream>
  static void read(Stream& stream, rb5::ros1::RawMessage& m) {
    m.bytes.resize(stream.getLength());
    if (!m.bytes.empty())
      std::memcpy(m.bytes.data(), stream.advance(m.bytes.size()), m.bytes.size());
  }
  static std::uint32_t serializedLength(const rb5::ros1::RawMessage& m) {
    return static_cast<std::uint32_t>(m.bytes.size());
  }
};
template <>
struct PreDeserialize<rb5::ros1::RawMessage> {
  static void notify(const PreDeserializeParams<rb5::ros1::RawMessage>& params) {
    auto& header = *params.connection_header;
    params.message->type = header["type"];
    params.message->md5sum = header["md5sum"];
    params.message->definition = header["message_definition"];
  }
};
}  // namespace serialization
}  // namespace ros
