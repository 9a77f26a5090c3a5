#include "sim/map_server_map.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "sim/world.hpp"

namespace rb5::sim {

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw WorldError(file + ": " + what);
}

double read_number(const YAML::Node& node, const std::string& key, const std::string& file) {
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) fail(file, "'" + key + "' is not a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail(file, "'" + key + "' is not a number");
  }
}

bool read_flag(const YAML::Node& node, const std::string& key, const std::string& file) {
  // map_server reads negate as an int; nav2 as a bool. Accept both spellings.
  try {
    const std::string s = node.as<std::string>();
    if (s == "0" || s == "false" || s == "False") return false;
    if (s == "1" || s == "true" || s == "True") return true;
  } catch (const YAML::Exception&) {
  }
  fail(file, "'" + key + "' must be 0 or 1");
}

}  // namespace

MapServerMetadata read_map_server_yaml(const std::string& yaml_path) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    fail(yaml_path, "cannot open the file");
  } catch (const YAML::Exception& e) {
    fail(yaml_path, std::string("not valid YAML: ") + e.what());
  }
  if (!doc.IsMap()) fail(yaml_path, "expected a mapping of map_server keys");
  MapServerMetadata meta;
  static const std::set<std::string> known = {"image",           "resolution",  "origin", "negate",
                                              "occupied_thresh", "free_thresh", "mode"};
  for (const auto& kv : doc) {
    const std::string key = kv.first.as<std::string>("?");
    if (!known.count(key)) {
      meta.warnings.push_back(yaml_path + ": unknown key '" + key +
                              "' ignored (map_server keys: image, resolution, origin, negate, "
                              "occupied_thresh, free_thresh, mode)");
    }
  }
  for (const char* key :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    if (!doc[key]) fail(yaml_path, std::string("missing required key '") + key + "'");
  }
  const std::string image = doc["image"].as<std::string>("");
  if (image.empty()) fail(yaml_path, "'image' is empty");
  std::filesystem::path image_path(image);
  if (image_path.is_relative()) {
    image_path = std::filesystem::path(yaml_path).parent_path() / image_path;
  }
  meta.image_path = image_path.string();
  meta.resolution_m = read_number(doc["resolution"], "resolution", yaml_path);
  if (!(meta.resolution_m > 0.0) || meta.resolution_m > 10.0) {
    fail(yaml_path, "bad resolution " + doc["resolution"].as<std::string>() +
                        " (metres per pixel, must be in (0, 10])");
  }
  const YAML::Node origin = doc["origin"];
  if (!origin.IsSequence() || origin.size() != 3) {
    fail(yaml_path, "'origin' must be [x, y, yaw]");
  }
  meta.origin_map = {read_number(origin[0], "origin", yaml_path),
                     read_number(origin[1], "origin", yaml_path),
                     read_number(origin[2], "origin", yaml_path)};
  meta.negate = read_flag(doc["negate"], "negate", yaml_path);
  meta.occupied_thresh = read_number(doc["occupied_thresh"], "occupied_thresh", yaml_path);
  meta.free_thresh = read_number(doc["free_thresh"], "free_thresh", yaml_path);
  if (meta.occupied_thresh < 0.0 || meta.occupied_thresh > 1.0 || meta.free_thresh < 0.0 ||
      meta.free_thresh > 1.0) {
    fail(yaml_path, "occupied_thresh and free_thresh must be in [0, 1]");
  }
  if (meta.free_thresh > meta.occupied_thresh) {
    fail(yaml_path, "free_thresh is larger than occupied_thresh");
  }
  if (doc["mode"]) {
    const std::string mode = doc["mode"].as<std::string>("");
    if (mode == "trinary") {
      meta.mode = MapMode::kTrinary;
    } else if (mode == "scale") {
      meta.mode = MapMode::kScale;
    } else if (mode == "raw") {
      meta.mode = MapMode::kRaw;
    } else {
      fail(yaml_path, "invalid mode '" + mode + "' (trinary, scale or raw)");
    }
  }
  return meta;
}

OccupancyGrid occupancy_from_image(const MapImage& image, const MapServerMetadata& meta) {
  OccupancyGrid grid;
  grid.width = image.width;
  grid.height = image.height;
  grid.resolution_m = meta.resolution_m;
  grid.origin_map = meta.origin_map.position();
  grid.origin_yaw_rad = meta.origin_map.yaw_rad;
  grid.data.assign(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height),
                   -1);
  const int n_channels = image.channels;
  // map_server: "Trinary mode still overrides here": alpha is averaged in with the colour
  // channels in trinary mode or when the image has no alpha channel.
  const int avg_channels =
      (meta.mode == MapMode::kTrinary || !image.has_alpha) ? n_channels : n_channels - 1;
  for (int j = 0; j < image.height; ++j) {
    for (int i = 0; i < image.width; ++i) {
      const std::uint8_t* p = image.pixels.data() +
                              (static_cast<std::size_t>(j) * static_cast<std::size_t>(image.width) +
                               static_cast<std::size_t>(i)) *
                                  static_cast<std::size_t>(n_channels);
      int color_sum = 0;
      for (int k = 0; k < avg_channels; ++k) color_sum += p[k];
      double color_avg = color_sum / static_cast<double>(avg_channels);
      const int alpha = n_channels == 1 ? 1 : p[n_channels - 1];
      if (meta.negate) color_avg = 255.0 - color_avg;
      int value = 0;
      if (meta.mode == MapMode::kRaw) {
        value = static_cast<int>(color_avg);
        if (value > 127) value -= 256;  // int8 as in nav_msgs/OccupancyGrid
      } else {
        const double occ = (255.0 - color_avg) / 255.0;
        if (occ > meta.occupied_thresh) {
          value = 100;
        } else if (occ < meta.free_thresh) {
          value = 0;
        } else if (meta.mode == MapMode::kTrinary || alpha < 1) {
          value = -1;
        } else {
          const double ratio = (occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
          value = static_cast<int>(1.0 + 98.0 * ratio);
        }
      }
      const std::size_t idx =
          static_cast<std::size_t>(image.height - j - 1) * static_cast<std::size_t>(image.width) +
          static_cast<std::size_t>(i);
      grid.data[idx] = static_cast<std::int8_t>(value);
    }
  }
  return grid;
}

OccupancyGrid axis_aligned(const OccupancyGrid& grid) {
  if (grid.origin_yaw_rad == 0.0) return grid;
  const double res = grid.resolution_m;
  const double c = std::cos(grid.origin_yaw_rad), s = std::sin(grid.origin_yaw_rad);
  const auto to_map = [&](double u, double v) {
    return Vec2(grid.origin_map.x() + c * u - s * v, grid.origin_map.y() + s * u + c * v);
  };
  Vec2 lo = to_map(0.0, 0.0), hi = lo;
  for (const Vec2& p : {to_map(grid.width * res, 0.0), to_map(0.0, grid.height * res),
                        to_map(grid.width * res, grid.height * res)}) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  OccupancyGrid out;
  out.resolution_m = res;
  out.origin_map = lo;
  // 1e-6 cell: a rotation by 90 degrees keeps the size despite rounding.
  out.width = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / res - 1e-6)));
  out.height = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / res - 1e-6)));
  out.data.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height), -1);
  for (int iy = 0; iy < out.height; ++iy) {
    for (int ix = 0; ix < out.width; ++ix) {
      const Vec2 d = lo + Vec2((ix + 0.5) * res, (iy + 0.5) * res) - grid.origin_map;
      // Into the source grid's frame: rotate back by the yaw.
      const int i = static_cast<int>(std::floor((c * d.x() + s * d.y()) / res));
      const int j = static_cast<int>(std::floor((-s * d.x() + c * d.y()) / res));
      if (i < 0 || j < 0 || i >= grid.width || j >= grid.height) continue;
      out.data[static_cast<std::size_t>(iy) * static_cast<std::size_t>(out.width) +
               static_cast<std::size_t>(ix)] =
          grid.data[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid.width) +
                    static_cast<std::size_t>(i)];
    }
  }
  return out;
}

}  // namespace rb5::sim
