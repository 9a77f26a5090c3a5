// Loop closures from RTAB-Map's Info, decoded from its serialized bytes through the publisher's
// message definition (src/ros/rtabmap_info.hpp), and the raw message type that carries them.
#include "ros/rtabmap_info.hpp"

#include <gtest/gtest.h>

#include "ros/raw_message.hpp"
#include "rtabmap_info_bytes.hpp"

namespace rb5::ros1 {
namespace {

using test::info_bytes;
using test::kInfoDefinitionOld;
using test::kInfoDefinitionSnakeCase;

TEST(RtabmapInfo, ReadsTheLoopClosureAndProximityIdsOfTheCurrentLayout) {
  const auto bytes = info_bytes(12.25, {5, 3, 0, 0});
  const auto d = decode_rtabmap_info("rtabmap_msgs/Info", kInfoDefinitionSnakeCase, bytes);
  ASSERT_TRUE(d.info) << d.error;
  EXPECT_DOUBLE_EQ(d.info->stamp_s, 12.25);
  EXPECT_EQ(d.info->loop_closure_id, 3);
  EXPECT_EQ(d.info->proximity_id, 0);
  EXPECT_TRUE(d.info->loop_closure());
}

TEST(RtabmapInfo, AProximityDetectionAloneIsALoopClosure) {
  const auto d = decode_rtabmap_info("rtabmap_msgs/Info", kInfoDefinitionSnakeCase,
                                     info_bytes(1.0, {9, 0, 4, 0}));
  ASSERT_TRUE(d.info) << d.error;
  EXPECT_EQ(d.info->proximity_id, 4);
  EXPECT_TRUE(d.info->loop_closure());
}

TEST(RtabmapInfo, NoIdsIsNoLoopClosure) {
  const auto d = decode_rtabmap_info("rtabmap_msgs/Info", kInfoDefinitionSnakeCase,
                                     info_bytes(1.0, {9, 0, 0, 0}));
  ASSERT_TRUE(d.info) << d.error;
  EXPECT_FALSE(d.info->loop_closure());
}

TEST(RtabmapInfo, ReadsTheOldCamelCaseLayout) {
  const auto d =
      decode_rtabmap_info("rtabmap_ros/Info", kInfoDefinitionOld, info_bytes(2.0, {8, 0, 6}, 1));
  ASSERT_TRUE(d.info) << d.error;
  EXPECT_EQ(d.info->loop_closure_id, 0);
  EXPECT_EQ(d.info->proximity_id, 6);  // localLoopClosureId
}

TEST(RtabmapInfo, ALayoutWithoutAProximityIdStillGivesTheLoopClosure) {
  const char* definition = "Header header\nint32 refId\nint32 loopClosureId\nint32[] wmState\n";
  const auto d = decode_rtabmap_info("rtabmap_ros/Info", definition, info_bytes(2.0, {8, 11}, 0));
  ASSERT_TRUE(d.info) << d.error;
  EXPECT_EQ(d.info->loop_closure_id, 11);
  EXPECT_EQ(d.info->proximity_id, 0);
}

TEST(RtabmapInfo, ConstantsAndCommentsAreNotFields) {
  const char* definition =
      "Header header\nint32 KIND_A=1 # not serialized\n# int32 loopClosureId (a comment)\n"
      "int32 refId\nint32 loopClosureId\n";
  const auto d = decode_rtabmap_info("rtabmap_ros/Info", definition, info_bytes(2.0, {8, 12}, 0));
  ASSERT_TRUE(d.info) << d.error;
  EXPECT_EQ(d.info->loop_closure_id, 12);
}

TEST(RtabmapInfo, RefusesAnotherType) {
  const auto d = decode_rtabmap_info("nav_msgs/Odometry", kInfoDefinitionSnakeCase,
                                     info_bytes(1.0, {1, 2, 0, 0}));
  EXPECT_FALSE(d.info);
  EXPECT_NE(d.error.find("'nav_msgs/Odometry' is not rtabmap_ros/Info"), std::string::npos)
      << d.error;
}

TEST(RtabmapInfo, RefusesATruncatedMessageNamingTheField) {
  auto bytes = info_bytes(1.0, {1, 2, 0, 0});
  bytes.resize(4 + 8 + 4 + 3 + 4 + 2);  // inside loop_closure_id
  const auto d = decode_rtabmap_info("rtabmap_msgs/Info", kInfoDefinitionSnakeCase, bytes);
  EXPECT_FALSE(d.info);
  EXPECT_NE(d.error.find("ends inside 'loop_closure_id' (byte 23 of 25)"), std::string::npos)
      << d.error;
  EXPECT_FALSE(decode_rtabmap_info("rtabmap_msgs/Info", kInfoDefinitionSnakeCase, {}).info);
}

// Every prefix of a message: decoded only when the ids are inside it, refused otherwise (and
// never read past the end: the sanitizer build would see it).
TEST(RtabmapInfo, EveryTruncationIsRefusedUntilTheIdsAreIn) {
  const auto bytes = info_bytes(1.0, {1, 2, 3, 4});
  const std::size_t ids_end = 4 + 8 + 4 + 3 + 3 * 4;  // header, ref, loop closure, proximity
  for (std::size_t n = 0; n <= bytes.size(); ++n) {
    const auto d = decode_rtabmap_info("rtabmap_msgs/Info", kInfoDefinitionSnakeCase,
                                       std::span(bytes.data(), n));
    EXPECT_EQ(d.info.has_value(), n >= ids_end) << n << " bytes: " << d.error;
    if (d.info) {
      EXPECT_EQ(d.info->proximity_id, 3);
    }
  }
}

TEST(RtabmapInfo, RefusesADefinitionWithoutTheId) {
  const auto d = decode_rtabmap_info("rtabmap_msgs/Info", "std_msgs/Header header\nint32 ref_id\n",
                                     info_bytes(1.0, {1}));
  EXPECT_FALSE(d.info);
  EXPECT_NE(d.error.find("no loopClosureId / loop_closure_id"), std::string::npos) << d.error;
}

TEST(RtabmapInfo, RefusesAFieldOfUnknownSizeBeforeTheId) {
  const auto d = decode_rtabmap_info("rtabmap_msgs/Info",
                                     "std_msgs/Header header\nint32[] ids\nint32 loop_closure_id\n",
                                     info_bytes(1.0, {0, 1}));
  EXPECT_FALSE(d.info);
  EXPECT_NE(d.error.find("field 'ids' (int32[]) of unknown size"), std::string::npos) << d.error;
}

TEST(RtabmapInfo, RefusesAnIdThatIsNotInt32) {
  const auto d =
      decode_rtabmap_info("rtabmap_msgs/Info", "std_msgs/Header header\nfloat64 loop_closure_id\n",
                          info_bytes(1.0, {0, 1}));
  EXPECT_FALSE(d.info);
  EXPECT_NE(d.error.find("'loop_closure_id' is float64, not int32"), std::string::npos) << d.error;
}

// What roscpp does with a RawMessage: the bytes as they came, and out again unchanged.
TEST(RawMessage, KeepsTheSerializedBytesBothWays) {
  RawMessage in;
  in.type = "rtabmap_msgs/Info";
  in.md5sum = "0123";
  in.bytes = info_bytes(3.5, {1, 2, 3, 4});
  std::vector<std::uint8_t> wire(ros::serialization::serializationLength(in));
  ros::serialization::OStream out_stream(wire.data(), static_cast<std::uint32_t>(wire.size()));
  ros::serialization::serialize(out_stream, in);
  EXPECT_EQ(wire, in.bytes);
  RawMessage back;
  ros::serialization::IStream in_stream(wire.data(), static_cast<std::uint32_t>(wire.size()));
  ros::serialization::deserialize(in_stream, back);
  EXPECT_EQ(back.bytes, in.bytes);
  EXPECT_STREQ(ros::message_traits::md5sum(in), "0123");
  EXPECT_STREQ(ros::message_traits::datatype(in), "rtabmap_msgs/Info");
  EXPECT_STREQ(ros::message_traits::MD5Sum<RawMessage>::value(), "*");  // subscribes to any type
}

}  // namespace
}  // namespace rb5::ros1
