#include "robot/recorded_source.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "io/depth_png.hpp"
#include "io/file_bytes.hpp"

namespace rb5::robot {
namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) {
    while (!field.empty() && (field.back() == ' ' || field.back() == '\r')) field.pop_back();
    while (!field.empty() && field.front() == ' ') field.erase(0, 1);
    fields.push_back(field);
  }
  return fields;
}

double parse_number(const std::string& text, const std::string& where, const char* column) {
  double value = 0.0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) {
    throw std::runtime_error(where + ": " + column + " is not a finite number: '" + text + "'");
  }
  return value;
}

/// The data rows of a CSV whose header must be `expected` (optionally followed by `optional`).
struct CsvRows {
  bool has_optional = false;
  std::vector<std::pair<int, std::vector<std::string>>> rows;  ///< line number, fields
};

CsvRows read_csv(const std::filesystem::path& path, const std::string& expected,
                 const std::string& optional) {
  const std::string text = io::read_file_text(path);
  std::istringstream in(text);
  std::string line;
  CsvRows out;
  int line_no = 0;
  bool header_seen = false;
  std::size_t columns = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    auto fields = split_fields(line);
    if (!header_seen) {
      std::string header;
      for (std::size_t i = 0; i < fields.size(); ++i) header += (i ? "," : "") + fields[i];
      if (header == expected) {
        columns = split_fields(expected).size();
      } else if (!optional.empty() && header == expected + "," + optional) {
        out.has_optional = true;
        columns = split_fields(expected).size() + 1;
      } else {
        throw std::runtime_error(
            path.string() + ":" + std::to_string(line_no) + ": header must be '" + expected + "'" +
            (optional.empty() ? "" : " (optionally '," + optional + "')") + ", got '" + line + "'");
      }
      header_seen = true;
      continue;
    }
    if (fields.size() != columns) {
      throw std::runtime_error(path.string() + ":" + std::to_string(line_no) + ": expected " +
                               std::to_string(columns) + " fields, got " +
                               std::to_string(fields.size()));
    }
    out.rows.emplace_back(line_no, std::move(fields));
  }
  if (!header_seen) throw std::runtime_error(path.string() + ": empty file (no header)");
  return out;
}

void check_increasing(double t_s, double previous_s, const std::string& where) {
  if (t_s <= previous_s) {
    throw std::runtime_error(where + ": t_s must increase (" + std::to_string(t_s) + " after " +
                             std::to_string(previous_s) + ")");
  }
}

}  // namespace

Recording load_recording(const std::filesystem::path& folder) {
  Recording rec;
  rec.folder = folder;
  rec.stream = io::load_realsense_intrinsics(folder / "intrinsics.json");

  const auto frames_path = folder / "frames.csv";
  double previous_s = -INFINITY;
  for (const auto& [line_no, fields] : read_csv(frames_path, "t_s,depth_png", "").rows) {
    const std::string where = frames_path.string() + ":" + std::to_string(line_no);
    RecordedFrameEntry entry;
    entry.t_s = parse_number(fields[0], where, "t_s");
    check_increasing(entry.t_s, previous_s, where);
    previous_s = entry.t_s;
    if (fields[1].empty()) throw std::runtime_error(where + ": depth_png is empty");
    entry.depth_png = folder / fields[1];
    rec.frames.push_back(std::move(entry));
  }
  if (rec.frames.empty()) throw std::runtime_error(frames_path.string() + ": no frames");

  const auto poses_path = folder / "poses.csv";
  previous_s = -INFINITY;
  const auto poses = read_csv(poses_path, "t_s,x_m,y_m,yaw_rad", "loop_closure");
  for (const auto& [line_no, fields] : poses.rows) {
    const std::string where = poses_path.string() + ":" + std::to_string(line_no);
    PoseSample sample;
    sample.stamp_s = parse_number(fields[0], where, "t_s");
    check_increasing(sample.stamp_s, previous_s, where);
    previous_s = sample.stamp_s;
    sample.pose_map = {parse_number(fields[1], where, "x_m"), parse_number(fields[2], where, "y_m"),
                       parse_number(fields[3], where, "yaw_rad")};
    if (poses.has_optional) {
      if (fields[4] != "0" && fields[4] != "1") {
        throw std::runtime_error(where + ": loop_closure must be 0 or 1, got '" + fields[4] + "'");
      }
      sample.loop_closure = fields[4] == "1";
    }
    rec.poses.push_back(sample);
  }
  if (rec.poses.empty()) throw std::runtime_error(poses_path.string() + ": no poses");
  return rec;
}

RecordedSensorSource::RecordedSensorSource(const Recording& recording, double time_offset_s)
    : recording_(recording), offset_s_(time_offset_s) {}

std::optional<SensorFrame> RecordedSensorSource::poll(double now_s) {
  std::optional<std::size_t> newest;
  while (next_ < recording_.frames.size() && recording_.frames[next_].t_s + offset_s_ <= now_s) {
    newest = next_++;
  }
  if (!newest) return std::nullopt;
  const auto& entry = recording_.frames[*newest];
  io::DepthImage image = io::load_depth_png(entry.depth_png);
  const auto& intr = recording_.stream.intrinsics;
  if (image.width_px != intr.width_px || image.height_px != intr.height_px) {
    throw std::runtime_error(entry.depth_png.string() + ": image is " +
                             std::to_string(image.width_px) + "x" +
                             std::to_string(image.height_px) + " but intrinsics.json says " +
                             std::to_string(intr.width_px) + "x" + std::to_string(intr.height_px));
  }
  SensorFrame frame;
  frame.stamp_s = entry.t_s + offset_s_;
  frame.image = std::move(image);
  frame.depth_scale_m = recording_.stream.depth_unit_m;
  frame.intrinsics = intr;
  return frame;
}

RecordedPoseSource::RecordedPoseSource(const Recording& recording, double time_offset_s)
    : recording_(recording), offset_s_(time_offset_s) {}

std::optional<PoseSample> RecordedPoseSource::poll(double now_s) {
  std::optional<PoseSample> newest;
  bool loop_closure = false;
  while (next_ < recording_.poses.size() && recording_.poses[next_].stamp_s + offset_s_ <= now_s) {
    newest = recording_.poses[next_++];
    loop_closure = loop_closure || newest->loop_closure;
  }
  if (newest) {
    newest->stamp_s += offset_s_;
    newest->loop_closure = loop_closure;
  }
  return newest;
}

}  // namespace rb5::robot
