#include "sim/map_server_map.hpp"

#include <png.h>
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
  static const std::set<std::string> known = {"image",           "resolution",  "origin", "negate",
                                              "occupied_thresh", "free_thresh", "mode"};
  for (const auto& kv : doc) {
    const std::string key = kv.first.as<std::string>();
    if (!known.count(key)) {
      fail(yaml_path, "unknown key '" + key +
                          "' (map_server keys: image, resolution, origin, negate, "
                          "occupied_thresh, free_thresh, mode)");
    }
  }
  for (const char* key :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    if (!doc[key]) fail(yaml_path, std::string("missing required key '") + key + "'");
  }
  MapServerMetadata meta;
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
  if (std::abs(meta.origin_map.yaw_rad) > 1e-9) {
    fail(yaml_path, "origin yaw " + origin[2].as<std::string>() +
                        " is not supported (most of ROS ignores it too); rotate the image");
  }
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

namespace {

// PGM header token reader: skips whitespace and '#' comments.
bool next_token(std::istream& in, std::string& token) {
  token.clear();
  int c = in.get();
  while (c != EOF) {
    if (c == '#') {
      while (c != EOF && c != '\n') c = in.get();
    } else if (std::isspace(c)) {
      c = in.get();
    } else {
      break;
    }
  }
  while (c != EOF && !std::isspace(c) && c != '#') {
    token.push_back(static_cast<char>(c));
    c = in.get();
  }
  if (c == '#') in.unget();
  return !token.empty();
}

int parse_positive(const std::string& token, const std::string& file, const char* what) {
  try {
    std::size_t used = 0;
    const long v = std::stol(token, &used);
    if (used != token.size() || v <= 0 || v > 100000) throw std::invalid_argument(what);
    return static_cast<int>(v);
  } catch (const std::exception&) {
    fail(file, std::string("bad PGM header: ") + what + " '" + token + "'");
  }
}

MapImage read_pgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the image");
  std::string magic, tw, th, tm;
  if (!next_token(in, magic) || (magic != "P5" && magic != "P2")) {
    fail(path, "not a PGM image (expected P5 or P2)");
  }
  if (!next_token(in, tw) || !next_token(in, th) || !next_token(in, tm)) {
    fail(path, "truncated PGM header");
  }
  MapImage img;
  img.width = parse_positive(tw, path, "width");
  img.height = parse_positive(th, path, "height");
  const int maxval = parse_positive(tm, path, "maxval");
  if (maxval > 65535) fail(path, "PGM maxval above 65535");
  const std::size_t n = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
  img.pixels.resize(n);
  const auto scale = [maxval](int v) {
    return static_cast<std::uint8_t>(maxval == 255 ? v : (v * 255 + maxval / 2) / maxval);
  };
  if (magic == "P5") {
    const std::size_t bytes = maxval > 255 ? 2 : 1;
    std::vector<unsigned char> raw(n * bytes);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
    if (static_cast<std::size_t>(in.gcount()) != raw.size()) {
      fail(path, "truncated PGM data (expected " + std::to_string(raw.size()) + " bytes, got " +
                     std::to_string(in.gcount()) + ")");
    }
    for (std::size_t i = 0; i < n; ++i) {
      int v = bytes == 2 ? (raw[2 * i] << 8) | raw[2 * i + 1] : raw[i];
      if (v > maxval) v = maxval;
      img.pixels[i] = scale(v);
    }
  } else {
    std::string tok;
    for (std::size_t i = 0; i < n; ++i) {
      if (!next_token(in, tok)) fail(path, "truncated P2 data");
      int v = 0;
      try {
        v = std::stoi(tok);
      } catch (const std::exception&) {
        fail(path, "bad P2 pixel '" + tok + "'");
      }
      if (v < 0 || v > maxval) fail(path, "P2 pixel " + tok + " outside 0..maxval");
      img.pixels[i] = scale(v);
    }
  }
  return img;
}

MapImage read_png(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    const std::string msg = image.message;
    png_image_free(&image);
    fail(path, "cannot read PNG: " + msg);
  }
  MapImage img;
  img.width = static_cast<int>(image.width);
  img.height = static_cast<int>(image.height);
  const bool colour = (image.format & PNG_FORMAT_FLAG_COLOR) != 0;
  img.has_alpha = (image.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  if (colour) {
    image.format = img.has_alpha ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
  } else {
    image.format = img.has_alpha ? PNG_FORMAT_GA : PNG_FORMAT_GRAY;
  }
  img.channels = static_cast<int>(PNG_IMAGE_PIXEL_CHANNELS(image.format));
  img.pixels.resize(PNG_IMAGE_SIZE(image));
  // The simplified API converts 16-bit data to 8 bits; no gamma change for grey/RGB sources in
  // the sRGB colour space (map images are plain 8-bit files in practice).
  if (!png_image_finish_read(&image, nullptr, img.pixels.data(), 0, nullptr)) {
    const std::string msg = image.message;
    png_image_free(&image);
    fail(path, "cannot decode PNG: " + msg);
  }
  return img;
}

}  // namespace

MapImage read_map_image(const std::string& image_path) {
  std::ifstream probe(image_path, std::ios::binary);
  if (!probe) fail(image_path, "missing image (cannot open the file)");
  unsigned char sig[8] = {};
  probe.read(reinterpret_cast<char*>(sig), 8);
  if (probe.gcount() >= 2 && sig[0] == 'P' && (sig[1] == '5' || sig[1] == '2')) {
    return read_pgm(image_path);
  }
  if (probe.gcount() == 8 && png_sig_cmp(sig, 0, 8) == 0) return read_png(image_path);
  fail(image_path, "unsupported image format (PGM P5/P2 or PNG)");
}

OccupancyGrid occupancy_from_image(const MapImage& image, const MapServerMetadata& meta) {
  OccupancyGrid grid;
  grid.width = image.width;
  grid.height = image.height;
  grid.resolution_m = meta.resolution_m;
  grid.origin_map = meta.origin_map.position();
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

}  // namespace rb5::sim
