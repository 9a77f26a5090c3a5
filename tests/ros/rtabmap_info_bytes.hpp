// Serialized RTAB-Map Info messages as rtabmap_ros publishes them, for the tests (its message
// package is not in Debian): the leading fields of each layout's definition, and the bytes up
// to the loop-closure transform (the decoder reads no further).
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace rb5::ros1::test {

/// rtabmap_msgs/Info (rtabmap_ros 0.21 and later; snake_case).
inline const char* kInfoDefinitionSnakeCase =
    "# RTAB-Map info\n"
    "std_msgs/Header header\n"
    "\n"
    "int32 ref_id\n"
    "int32 loop_closure_id\n"
    "int32 proximity_detection_id\n"
    "int32 landmark_id\n"
    "geometry_msgs/Transform loop_closure_transform\n"
    "int32[] wm_state\n"
    "string[] stats_keys\n"
    "float32[] stats_values\n"
    "================================================================================\n"
    "MSG: std_msgs/Header\n"
    "uint32 seq\ntime stamp\nstring frame_id\n";

/// rtabmap_ros/Info of old releases (camelCase, localLoopClosureId, no landmark id).
inline const char* kInfoDefinitionOld =
    "Header header\n"
    "int32 refId\n"
    "int32 loopClosureId\n"
    "int32 localLoopClosureId\n"
    "geometry_msgs/Transform loopClosureTransform\n"
    "int32[] posteriorKeys\n";

inline void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

/// Header (seq, stamp, frame_id "map"), then `ids` as int32 (ref, loop closure, proximity, ...),
/// then an identity transform and `empty_arrays` empty arrays.
inline std::vector<std::uint8_t> info_bytes(double stamp_s, const std::vector<std::int32_t>& ids,
                                            int empty_arrays = 3) {
  std::vector<std::uint8_t> out;
  put_u32(out, 7);
  const auto sec = static_cast<std::uint32_t>(stamp_s);
  put_u32(out, sec);
  put_u32(out, static_cast<std::uint32_t>((stamp_s - sec) * 1e9 + 0.5));
  put_u32(out, 3);
  for (char c : std::string("map")) out.push_back(static_cast<std::uint8_t>(c));
  for (std::int32_t id : ids) put_u32(out, static_cast<std::uint32_t>(id));
  const double transform[7] = {0, 0, 0, 0, 0, 0, 1};
  for (double v : transform) {
    std::uint8_t b[8];
    std::memcpy(b, &v, 8);
    out.insert(out.end(), b, b + 8);
  }
  for (int i = 0; i < empty_arrays; ++i) put_u32(out, 0);
  return out;
}

}  // namespace rb5::ros1::test
