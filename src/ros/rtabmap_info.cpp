#include "ros/rtabmap_info.hpp"

#include <cstring>
#include <map>
#include <sstream>

namespace rb5::ros1 {
namespace {

// The fixed-size ROS field types by their serialized size [bytes].
const std::map<std::string, std::size_t, std::less<>>& fixed_sizes() {
  static const std::map<std::string, std::size_t, std::less<>> sizes = {
      {"bool", 1},
      {"byte", 1},
      {"char", 1},
      {"int8", 1},
      {"uint8", 1},
      {"int16", 2},
      {"uint16", 2},
      {"int32", 4},
      {"uint32", 4},
      {"float32", 4},
      {"int64", 8},
      {"uint64", 8},
      {"float64", 8},
      {"time", 8},
      {"duration", 8},
      {"geometry_msgs/Vector3", 24},
      {"geometry_msgs/Quaternion", 32},
      {"geometry_msgs/Transform", 56},
      {"geometry_msgs/Point", 24}};
  return sizes;
}

bool is_loop_closure_field(std::string_view name) {
  return name == "loopClosureId" || name == "loop_closure_id";
}
bool is_proximity_field(std::string_view name) {
  return name == "proximityDetectionId" || name == "proximity_detection_id" ||
         name == "localLoopClosureId";
}

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  // Little-endian, as ROS 1 serializes (and every platform rb5 runs on).
  template <typename T>
  bool read(T& value) {
    if (offset_ + sizeof(T) > bytes_.size()) return false;
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return true;
  }
  bool skip(std::size_t n) {
    if (offset_ + n > bytes_.size()) return false;
    offset_ += n;
    return true;
  }
  std::size_t offset() const { return offset_; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t offset_ = 0;
};

RtabmapInfoDecoding fail(const std::string& what) {
  return {std::nullopt, what};
}

}  // namespace

RtabmapInfoDecoding decode_rtabmap_info(std::string_view type, std::string_view definition,
                                        std::span<const std::uint8_t> bytes) {
  if (type != "rtabmap_ros/Info" && type != "rtabmap_msgs/Info") {
    return fail("type '" + std::string(type) + "' is not rtabmap_ros/Info or rtabmap_msgs/Info");
  }
  RtabmapInfo info;
  bool have_closure = false, have_proximity = false;
  Reader in(bytes);
  std::istringstream lines{std::string(definition)};
  std::string line;
  // The top-level fields in order, up to the ids (the ones after them do not matter).
  while (!(have_closure && have_proximity) && std::getline(lines, line)) {
    if (line.rfind("===", 0) == 0) break;  // the embedded types' definitions follow
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    if (line.find('=') != std::string::npos) continue;  // a constant: not serialized
    std::istringstream words(line);
    std::string field_type, name;
    if (!(words >> field_type >> name)) continue;  // blank or a comment
    const std::size_t at = in.offset();
    const auto truncated = [&] {
      return fail("the message ends inside '" + name + "' (byte " + std::to_string(at) + " of " +
                  std::to_string(bytes.size()) + ")");
    };
    if (field_type == "Header" || field_type == "std_msgs/Header") {
      std::uint32_t seq = 0, sec = 0, nsec = 0, frame_id_length = 0;
      if (!in.read(seq) || !in.read(sec) || !in.read(nsec) || !in.read(frame_id_length) ||
          !in.skip(frame_id_length)) {
        return truncated();
      }
      info.stamp_s = static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec);
    } else if (is_loop_closure_field(name) || is_proximity_field(name)) {
      if (field_type != "int32") return fail("'" + name + "' is " + field_type + ", not int32");
      std::int32_t id = 0;
      if (!in.read(id)) return truncated();
      if (is_loop_closure_field(name)) {
        info.loop_closure_id = id;
        have_closure = true;
      } else {
        info.proximity_id = id;
        have_proximity = true;
      }
    } else if (const auto size = fixed_sizes().find(field_type); size != fixed_sizes().end()) {
      if (!in.skip(size->second)) return truncated();
    } else if (have_closure) {
      break;  // an array or a nested message after the ids: the layout has no proximity id
    } else {
      return fail("field '" + name + "' (" + field_type +
                  ") of unknown size comes before the loop-closure id");
    }
  }
  if (!have_closure) {
    return fail("no loopClosureId / loop_closure_id field in the message definition");
  }
  return {info, ""};
}

}  // namespace rb5::ros1
