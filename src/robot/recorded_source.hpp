// A recording on disk as the robot's sensor and pose sources, so a user can replay a run:
//   DIR/intrinsics.json   the depth stream's intrinsics (src/io/realsense_intrinsics.hpp)
//   DIR/frames.csv        header `t_s,depth_png`; one row per frame, file names relative to DIR
//   DIR/poses.csv         header `t_s,x_m,y_m,yaw_rad` and optionally `,loop_closure` (0/1)
// Times must increase strictly in each CSV. The CSVs are read and checked at load time (errors
// name the file and line); the depth PNGs are decoded when their frame is delivered (errors name
// the PNG).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "io/realsense_intrinsics.hpp"
#include "robot/sensor_source.hpp"

namespace rb5::robot {

struct RecordedFrameEntry {
  double t_s = 0.0;
  std::filesystem::path depth_png;  ///< absolute (DIR joined)
};

struct Recording {
  std::filesystem::path folder;
  io::DepthStreamInfo stream;
  std::vector<RecordedFrameEntry> frames;
  std::vector<PoseSample> poses;
};

/// Throws std::runtime_error "<file>:<line>: <problem>" (or "<file>: <problem>").
Recording load_recording(const std::filesystem::path& folder);

/// `time_offset_s` is added to the recorded times (to start a replay at the runtime's t = 0).
class RecordedSensorSource : public SensorSource {
 public:
  RecordedSensorSource(const Recording& recording, double time_offset_s = 0.0);
  std::optional<SensorFrame> poll(double now_s) override;

 private:
  const Recording& recording_;
  double offset_s_;
  std::size_t next_ = 0;
};

class RecordedPoseSource : public PoseSource {
 public:
  RecordedPoseSource(const Recording& recording, double time_offset_s = 0.0);
  std::optional<PoseSample> poll(double now_s) override;

 private:
  const Recording& recording_;
  double offset_s_;
  std::size_t next_ = 0;
};

}  // namespace rb5::robot
