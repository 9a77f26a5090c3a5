// The ROS adapter's cost per frame beside the core's: converting the RealSense driver's messages
// into the runtime's SensorFrame (depth 16UC1, 32FC1, PointCloud2), the explorer's update on the
// same frame, and building the messages the node publishes per plan. A 640 x 480 synthetic
// corridor (perception/synthetic_scene.hpp).
#include <benchmark/benchmark.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cstring>
#include <limits>

#include "config/config.hpp"
#include "explorer/explorer.hpp"
#include "perception/synthetic_scene.hpp"
#include "ros/depth_image_conversion.hpp"
#include "ros/explorer_messages.hpp"
#include "ros/point_cloud_conversion.hpp"

namespace rb5::ros1 {
namespace {

struct Frame {
  Config config;
  std::vector<std::uint16_t> depth;
  sensor_msgs::Image image;
  sensor_msgs::CameraInfo info;
  Frame() {
    render_depth(SyntheticScene::corridor(1.2, 8.0, 1.5), config.camera, depth);
    const auto& k = config.camera.intrinsics;
    image.header.stamp = ros::Time(1.0);
    image.encoding = "16UC1";
    image.width = static_cast<std::uint32_t>(k.width_px);
    image.height = static_cast<std::uint32_t>(k.height_px);
    image.step = image.width * 2;
    image.data.resize(depth.size() * 2);
    std::memcpy(image.data.data(), depth.data(), image.data.size());
    info.width = image.width;
    info.height = image.height;
    info.K = {k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1};
  }
};

const Frame& frame() {
  static const Frame f;
  return f;
}

void BM_DepthImage16UC1ToFrame(benchmark::State& state) {
  const Frame& f = frame();
  for (auto _ : state) {
    auto out = convert_depth_image(f.image, f.info, f.config.camera.intrinsics, 0.001);
    benchmark::DoNotOptimize(out.frame);
  }
}
BENCHMARK(BM_DepthImage16UC1ToFrame)->Unit(benchmark::kMillisecond);

void BM_DepthImage32FC1ToFrame(benchmark::State& state) {
  const Frame& f = frame();
  sensor_msgs::Image img = f.image;
  img.encoding = "32FC1";
  img.step = img.width * 4;
  img.data.resize(f.depth.size() * 4);
  for (std::size_t i = 0; i < f.depth.size(); ++i) {
    const float m = static_cast<float>(f.depth[i]) * 0.001f;
    std::memcpy(img.data.data() + 4 * i, &m, 4);
  }
  for (auto _ : state) {
    auto out = convert_depth_image(img, f.info, f.config.camera.intrinsics, 0.001);
    benchmark::DoNotOptimize(out.frame);
  }
}
BENCHMARK(BM_DepthImage32FC1ToFrame)->Unit(benchmark::kMillisecond);

void BM_PointCloud2ToFrame(benchmark::State& state) {
  const Frame& f = frame();
  sensor_msgs::PointCloud2 cloud;
  cloud.header.stamp = ros::Time(1.0);
  sensor_msgs::PointCloud2Modifier mod(cloud);
  mod.setPointCloud2FieldsByString(1, "xyz");  // x, y, z FLOAT32 + padding, as PCL's PointXYZ
  mod.resize(f.depth.size());
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  const auto& k = f.config.camera.intrinsics;
  for (std::size_t i = 0; i < f.depth.size(); ++i, ++x, ++y, ++z) {
    const double d = f.depth[i] * 0.001;
    const double u = static_cast<double>(i % static_cast<std::size_t>(k.width_px));
    const double v = static_cast<double>(i / static_cast<std::size_t>(k.width_px));
    *x = static_cast<float>((u - k.cx_px) / k.fx_px * d);
    *y = static_cast<float>((v - k.cy_px) / k.fy_px * d);
    *z = f.depth[i] == 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(d);
  }
  for (auto _ : state) {
    auto out = convert_point_cloud(cloud);
    benchmark::DoNotOptimize(out.frame);
  }
}
BENCHMARK(BM_PointCloud2ToFrame)->Unit(benchmark::kMillisecond);

// The core's own cost on the same frame (what the conversion is added to).
void BM_ExplorerUpdateSameFrame(benchmark::State& state) {
  const Frame& f = frame();
  Explorer explorer(f.config);
  const DepthImageView view = depth_view(f.depth, f.config.camera);
  double t_s = 0.0;
  for (auto _ : state) {
    t_s += 0.5;
    benchmark::DoNotOptimize(explorer.update(view, Pose2{}, t_s));
  }
}
BENCHMARK(BM_ExplorerUpdateSameFrame)->Unit(benchmark::kMillisecond);

// What the node publishes per plan: the markers and the grid (the grid every grid_period_s).
void BM_PlanMessages(benchmark::State& state) {
  const Frame& f = frame();
  Explorer explorer(f.config);
  explorer.update(depth_view(f.depth, f.config.camera), Pose2{}, 1.0);
  for (auto _ : state) {
    auto markers = plan_markers(explorer, "map", ros::Time(1.0));
    auto grid = occupancy_grid(explorer.explored(), "map", ros::Time(1.0));
    benchmark::DoNotOptimize(markers);
    benchmark::DoNotOptimize(grid);
  }
}
BENCHMARK(BM_PlanMessages)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rb5::ros1

BENCHMARK_MAIN();
