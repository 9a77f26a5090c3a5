// Small rb5 worlds for the bench tests, and a temporary folder to write them into.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace rb5::bench::testing {

// A 12 m corridor (2.0 m clear) with a dead end and a crate near its left wall.
inline const char* kCorridorWorld = R"(rb5_world: 1
name: short-corridor
start: {x_m: 1.0, y_m: 1.1, yaw_deg: 0}
boundary: [[0, 0], [12.2, 0], [12.2, 2.2], [0, 2.2]]
walls:
  - polyline: [[0, 0], [12.2, 0], [12.2, 2.2], [0, 2.2]]
    closed: true
    thickness_m: 0.2
obstacles:
  - name: crate
    box: {centre: [6.0, 1.8], size: [0.4, 0.4]}
    height_m: 0.5
)";

// A 6 m x 6 m room with a pillar.
inline const char* kRoomWorld = R"(rb5_world: 1
name: small-room
start: {x_m: 1.0, y_m: 1.0, yaw_deg: 45}
boundary: [[0, 0], [6.2, 0], [6.2, 6.2], [0, 6.2]]
walls:
  - polyline: [[0, 0], [6.2, 0], [6.2, 6.2], [0, 6.2]]
    closed: true
    thickness_m: 0.2
obstacles:
  - name: pillar
    box: {centre: [3.1, 3.1], size: [0.6, 0.6]}
    height_m: 1.5
)";

/// A temporary folder (named after `tag` and the process) removed at the end of the test.
class TempFolder {
 public:
  explicit TempFolder(const std::string& tag)
      : path_(std::filesystem::temp_directory_path() /
              ("rb5_bench_" + tag + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::filesystem::create_directories((path_ / name).parent_path());
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }

 private:
  std::filesystem::path path_;
};

}  // namespace rb5::bench::testing
