#include "io/realsense_intrinsics.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/file_bytes.hpp"

namespace rb5::io {
namespace {

double number_at(const nlohmann::json& depth, const char* key, const std::string& source) {
  const auto it = depth.find(key);
  if (it == depth.end()) throw std::runtime_error(source + ": missing key depth." + key);
  if (!it->is_number()) throw std::runtime_error(source + ": depth." + key + " is not a number");
  const double v = it->get<double>();
  if (!std::isfinite(v)) throw std::runtime_error(source + ": depth." + key + " is not finite");
  return v;
}

}  // namespace

DepthStreamInfo parse_realsense_intrinsics(std::string_view json_text,
                                           const std::string& source_name) {
  const nlohmann::json root = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) throw std::runtime_error(source_name + ": malformed JSON");
  if (!root.is_object() || !root.contains("depth") || !root["depth"].is_object()) {
    throw std::runtime_error(source_name + ": missing object \"depth\"");
  }
  const nlohmann::json& depth = root["depth"];
  DepthStreamInfo info;
  const double width = number_at(depth, "width", source_name);
  const double height = number_at(depth, "height", source_name);
  if (width < 1 || width > 4096 || width != std::floor(width) || height < 1 || height > 4096 ||
      height != std::floor(height)) {
    throw std::runtime_error(source_name + ": depth.width/height must be integers in [1, 4096]");
  }
  info.intrinsics.width_px = static_cast<int>(width);
  info.intrinsics.height_px = static_cast<int>(height);
  info.intrinsics.fx_px = number_at(depth, "fx", source_name);
  info.intrinsics.fy_px = number_at(depth, "fy", source_name);
  info.intrinsics.cx_px = number_at(depth, "cx", source_name);
  info.intrinsics.cy_px = number_at(depth, "cy", source_name);
  if (!(info.intrinsics.fx_px > 0.0) || !(info.intrinsics.fy_px > 0.0)) {
    throw std::runtime_error(source_name + ": depth.fx and depth.fy must be > 0");
  }
  info.depth_unit_m = number_at(depth, "depth_unit_m", source_name);
  if (!(info.depth_unit_m > 0.0) || info.depth_unit_m > 1.0) {
    throw std::runtime_error(source_name + ": depth.depth_unit_m must be in (0, 1]");
  }
  if (const auto d = depth.find("D"); d != depth.end()) {
    if (!d->is_array()) throw std::runtime_error(source_name + ": depth.D is not an array");
    for (const auto& c : *d) {
      if (!c.is_number() || c.get<double>() != 0.0) {
        throw std::runtime_error(source_name +
                                 ": depth.D has non-zero distortion, which rb5 does not model");
      }
    }
  }
  return info;
}

DepthStreamInfo load_realsense_intrinsics(const std::filesystem::path& path) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  return parse_realsense_intrinsics(
      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path.string());
}

}  // namespace rb5::io
