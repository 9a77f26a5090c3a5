// RTAB-Map's /rtabmap/info (rtabmap_ros/Info, or rtabmap_msgs/Info since rtabmap_ros 0.21) read
// without its message package (not in Debian): the node subscribes to the serialized message
// (ros/raw_message.hpp) and this decodes the loop-closure ids from the bytes, locating them
// through the message definition the publisher sends in its connection header. That covers
// every published layout: camelCase (loopClosureId, localLoopClosureId in old releases,
// proximityDetectionId) and snake_case (loop_closure_id, proximity_detection_id).
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace rb5::ros1 {

struct RtabmapInfo {
  double stamp_s = 0.0;
  std::int32_t loop_closure_id = 0;  ///< > 0: a global loop closure with that node
  /// > 0: a proximity detection (a local loop closure); 0 also when the layout has none.
  std::int32_t proximity_id = 0;
  bool loop_closure() const { return loop_closure_id > 0 || proximity_id > 0; }
};

struct RtabmapInfoDecoding {
  std::optional<RtabmapInfo> info;
  std::string error;  ///< why not, naming the type, field or byte offset
};

/// `type` and `definition` are the publisher's (connection header "type" and
/// "message_definition"); `bytes` the serialized message.
RtabmapInfoDecoding decode_rtabmap_info(std::string_view type, std::string_view definition,
                                        std::span<const std::uint8_t> bytes);

}  // namespace rb5::ros1
