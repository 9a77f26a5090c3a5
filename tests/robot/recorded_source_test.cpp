// A recording folder (frames.csv + poses.csv + intrinsics.json + depth PNGs) as the robot's
// sources: delivery by time, and errors naming the file and line.
#include "robot/recorded_source.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace rb5::robot {
namespace {

namespace fs = std::filesystem;

class RecordingFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rb5_recording_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path real = fs::path(RB5_SHARED_DATA_DIR) / "clouds" / "realsense_d435_office_wall";
    fs::copy_file(real / "intrinsics.json", dir_ / "intrinsics.json");
    fs::copy_file(real / "depth_0.png", dir_ / "a.png");
    fs::copy_file(real / "depth_1.png", dir_ / "b.png");
    write("frames.csv", "t_s,depth_png\n0.0,a.png\n0.5,b.png\n1.0,a.png\n");
    write("poses.csv",
          "t_s,x_m,y_m,yaw_rad,loop_closure\n0.0,0,0,0,0\n0.1,0.1,0,0,1\n"
          "0.2,0.2,0,0,0\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  std::string load_error() {
    try {
      load_recording(dir_);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(loaded)";
  }
  fs::path dir_;
};

TEST_F(RecordingFolder, FramesAndPosesAreDeliveredByTimeNewestFirst) {
  const Recording rec = load_recording(dir_);
  ASSERT_EQ(rec.frames.size(), 3u);
  ASSERT_EQ(rec.poses.size(), 3u);
  RecordedSensorSource camera(rec, 10.0);
  EXPECT_FALSE(camera.poll(9.9).has_value()) << "nothing before the first frame";
  auto f = camera.poll(10.7);  // frames at 10.0 and 10.5 are due: the newer one comes
  ASSERT_TRUE(f.has_value());
  EXPECT_DOUBLE_EQ(f->stamp_s, 10.5);
  EXPECT_EQ(f->image.width_px, 640);
  EXPECT_EQ(f->image.depth.size(), 640u * 480u);
  EXPECT_NEAR(f->depth_scale_m, 0.001, 1e-9);
  EXPECT_FALSE(camera.poll(10.8).has_value()) << "each frame once";
  ASSERT_TRUE(camera.poll(11.0).has_value());
  EXPECT_FALSE(camera.poll(100.0).has_value()) << "end of the recording: no more frames";

  RecordedPoseSource pose(rec);
  auto p = pose.poll(0.15);  // skips the sample at 0.1 but keeps its loop-closure notice
  ASSERT_TRUE(p.has_value());
  EXPECT_DOUBLE_EQ(p->pose_map.x_m, 0.1);
  EXPECT_TRUE(p->loop_closure);
  p = pose.poll(0.2);
  ASSERT_TRUE(p.has_value());
  EXPECT_FALSE(p->loop_closure);
}

TEST_F(RecordingFolder, ErrorsNameTheFileAndLine) {
  write("poses.csv", "t_s,x_m,y_m,yaw_rad\n0.0,0,0,0\n0.0,1,0,0\n");
  EXPECT_NE(load_error().find("poses.csv:3: t_s must increase"), std::string::npos) << load_error();
  write("poses.csv", "t_s,x_m,y_m,yaw_rad\n0.0,0,nan,0\n");
  EXPECT_NE(load_error().find("poses.csv:2: y_m is not a finite number"), std::string::npos)
      << load_error();
  write("poses.csv", "t,x,y\n");
  EXPECT_NE(load_error().find("poses.csv:1: header must be"), std::string::npos) << load_error();
  write("poses.csv", "t_s,x_m,y_m,yaw_rad\n0.0,0,0\n");
  EXPECT_NE(load_error().find("poses.csv:2: expected 4 fields"), std::string::npos) << load_error();
  write("frames.csv", "t_s,depth_png\n");
  EXPECT_NE(load_error().find("frames.csv: no frames"), std::string::npos) << load_error();
  fs::remove(dir_ / "intrinsics.json");
  EXPECT_NE(load_error().find("intrinsics.json"), std::string::npos) << load_error();
}

TEST_F(RecordingFolder, AMissingOrMismatchedPngIsAnErrorNamingIt) {
  write("frames.csv", "t_s,depth_png\n0.0,missing.png\n");
  const Recording rec = load_recording(dir_);  // PNGs are read on delivery
  RecordedSensorSource camera(rec);
  try {
    camera.poll(1.0);
    FAIL() << "a missing PNG was delivered";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos) << e.what();
  }
  std::string json =
      "{\"depth\": {\"width\": 320, \"height\": 240, \"fx\": 200, \"fy\": 200, "
      "\"cx\": 160, \"cy\": 120, \"D\": [0,0,0,0,0], \"depth_unit_m\": 0.001}}";
  write("intrinsics.json", json);
  write("frames.csv", "t_s,depth_png\n0.0,a.png\n");
  const Recording small = load_recording(dir_);
  RecordedSensorSource camera2(small);
  try {
    camera2.poll(1.0);
    FAIL() << "a 640x480 PNG was delivered with 320x240 intrinsics";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("intrinsics.json says 320x240"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rb5::robot
