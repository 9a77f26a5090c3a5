// `rb5 demo`: the exploration core on one depth frame. Perception + one planning step (paper
// Algorithm 1, Lines 3-9) on the real D435 frame of ../shared/data (or a synthetic corridor), then
// the first control ticks (Line 14) with the robot moving as commanded.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "config/config.hpp"
#include "config/config_yaml.hpp"
#include "explorer/explorer.hpp"
#include "io/depth_png.hpp"
#include "io/realsense_intrinsics.hpp"
#include "perception/synthetic_scene.hpp"

namespace rb5::cli {
namespace {

namespace fs = std::filesystem;

struct DemoOptions {
  std::string depth_path;
  std::string intrinsics_path;
  std::string config_path;
  bool synthetic = false;
  bool print_config = false;
  int ticks = 10;
};

// The shared data folder: $RB5_SHARED_DATA_DIR, ../shared/data from here, or beside the checkout
// holding this program (build/rb5 -> ../../shared/data).
fs::path default_depth_frame() {
  const fs::path rel = "clouds/realsense_d435_office_wall/depth_0.png";
  std::vector<fs::path> roots;
  if (const char* env = std::getenv("RB5_SHARED_DATA_DIR")) roots.emplace_back(env);
  roots.emplace_back("../shared/data");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) roots.push_back(exe.parent_path() / "../../shared/data");
  for (const fs::path& r : roots) {
    if (fs::exists(r / rel, ec)) return fs::weakly_canonical(r / rel, ec);
  }
  return {};
}

const char* path_kind(const PathFunction& phi) {
  if (std::holds_alternative<LinePath>(phi)) return "line";
  if (std::holds_alternative<CirclePath>(phi)) return "circle";
  return "cubic (Eq. 9)";
}

void print_phi(const PathFunction& phi) {
  if (const auto* l = std::get_if<LinePath>(&phi)) {
    std::printf("  line through (%.3f, %.3f) m, heading %.1f deg\n", l->point_map.x(),
                l->point_map.y(), rad_to_deg(l->heading_rad));
  } else if (const auto* k = std::get_if<CubicPath>(&phi)) {
    std::printf(
        "  cubic y = a x^3 + b x^2 in the robot frame at t: a = %.4f 1/m^2, b = %.4f 1/m, "
        "x_end = %.2f m\n",
        k->a, k->b, k->x_end_m);
  }
}

void run_demo(const DemoOptions& opt) {
  Config config = opt.config_path.empty() ? Config{} : load_config_yaml(opt.config_path);
  if (opt.print_config) {
    std::printf("%s\n", to_yaml(config).c_str());
    return;
  }
  io::DepthImage image;
  std::vector<std::uint16_t> synthetic;
  DepthImageView view;
  std::string source;
  fs::path depth = opt.depth_path.empty() ? default_depth_frame() : fs::path(opt.depth_path);
  if (!opt.synthetic && !depth.empty()) {
    const fs::path intr = opt.intrinsics_path.empty() ? depth.parent_path() / "intrinsics.json"
                                                      : fs::path(opt.intrinsics_path);
    const io::DepthStreamInfo info = io::load_realsense_intrinsics(intr);
    image = io::load_depth_png(depth);
    config.camera.intrinsics = info.intrinsics;  // Perception takes frames of exactly these
    config.camera.depth_scale_m = info.depth_unit_m;
    view = image.view(info.intrinsics, info.depth_unit_m);
    source = depth.string();
    if (opt.depth_path.empty() && opt.config_path.empty()) {
      // The shared office-wall frame was recorded by a level hand-held camera (its wall has no
      // depth gradient and no floor is in view), not on the robot's mast: use that mount.
      config.camera.extrinsics.z_m = 1.2;
      config.camera.extrinsics.pitch_down_rad = 0.0;
      source += " (assumed mount: level, 1.2 m above the floor)";
    }
  } else {
    // A corridor 2.4 m wide with a 0.5 m box on its right, 2 m ahead.
    SyntheticScene scene = SyntheticScene::corridor(1.2, 12.0, 1.0);
    scene.boxes.push_back({Vec3(2.0, -1.2, 0.0), Vec3(2.5, -0.7, 0.5)});
    render_depth(scene, config.camera, synthetic);
    view = depth_view(synthetic, config.camera);
    source = "synthetic corridor (2.4 m wide, box 0.5 m on the right 2 m ahead)";
  }

  Explorer explorer(config);
  const Pose2 start{};
  const ExplorerOutput& out = explorer.update(view, start, 0.0);
  const Scan& scan = explorer.last_scan();
  std::printf("frame: %s (%d x %d)\n", source.c_str(), view.width_px, view.height_px);
  std::printf(
      "perception: %zu of %zu returns valid, %zu obstacle points, %zu obstacles, "
      "nearest ahead %.2f m\n",
      scan.valid_points, scan.input_points, scan.points.size(), scan.obstacles.size(),
      scan.nearest_ahead_m);
  for (std::size_t i = 0; i < scan.obstacles.size(); ++i) {
    const Obstacle& o = scan.obstacles[i];
    std::printf("  O_%zu: right (%.2f, %.2f) left (%.2f, %.2f) nearest (%.2f, %.2f) at %.2f m\n",
                i + 1, o.right_vertex_base.x(), o.right_vertex_base.y(), o.left_vertex_base.x(),
                o.left_vertex_base.y(), o.nearest_vertex_base.x(), o.nearest_vertex_base.y(),
                o.nearest_range_m);
  }
  const PlanResult& plan = explorer.last_plan();
  std::printf("candidates (bearing from the robot, end point in base_link, result):\n");
  for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
    const Candidate& c = plan.candidates[i];
    std::printf("  %c %6.1f deg  (%5.2f, %5.2f) m  %-12s%s%s\n",
                !plan.stuck && i == plan.chosen_index ? '*' : ' ', rad_to_deg(c.bearing_rad),
                c.end_base.x(), c.end_base.y(), to_string(c.infeasible), c.from_gap ? " gap" : "",
                c.reaches_frontier ? " frontier" : "");
  }
  if (plan.stuck) {
    std::printf("chosen phi: none, no feasible candidate (Algorithm 1 Line 6): state %s\n",
                to_string(out.state));
  } else {
    std::printf("chosen phi: %s%s, Eq. 4 direction s = %+.0f, k_e = %.2f; state %s\n",
                path_kind(out.phi), plan.straight ? " (nothing ahead: straight)" : "",
                out.direction_sign, out.k_e, to_string(out.state));
    print_phi(out.phi);
  }
  std::printf("explored region P: %.2f m^2\n", out.explored_area_m2);
  std::printf("first wheel commands at 20 Hz (robot moved as commanded):\n");
  Pose2 pose = start;
  const double dt = 0.05;
  for (int k = 0; k < opt.ticks; ++k) {
    const double t = 0.05 * (k + 1);
    const WheelCommand cmd = explorer.control(pose, t);
    std::printf("  t %.2f s  v %.3f m/s  w %+.3f rad/s  (pose %.3f, %.3f, %.1f deg)%s\n", t,
                cmd.linear_mps, cmd.angular_radps, pose.x_m, pose.y_m, rad_to_deg(pose.yaw_rad),
                explorer.last_control().safety_stop ? "  safety stop" : "");
    pose.x_m += cmd.linear_mps * std::cos(pose.yaw_rad) * dt;
    pose.y_m += cmd.linear_mps * std::sin(pose.yaw_rad) * dt;
    pose.yaw_rad = wrap_angle(pose.yaw_rad + cmd.angular_radps * dt);
  }
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto opt = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "The exploration core on one depth frame: obstacles, candidates, chosen phi, "
      "first wheel commands");
  cmd->add_option("--depth", opt->depth_path,
                  "16-bit depth PNG (default: the D435 office-wall frame of ../shared/data if "
                  "present, else a synthetic corridor)");
  cmd->add_option("--intrinsics", opt->intrinsics_path,
                  "RealSense intrinsics.json (default: beside the depth PNG)");
  cmd->add_option("--config", opt->config_path, "YAML configuration (keys: docs/core.md)");
  cmd->add_flag("--synthetic", opt->synthetic, "use the synthetic corridor frame");
  cmd->add_flag("--print-config", opt->print_config, "print the configuration as YAML and exit");
  cmd->add_option("--ticks", opt->ticks, "control ticks to print")->check(CLI::Range(0, 10000));
  cmd->callback([opt] { run_demo(*opt); });
}

}  // namespace rb5::cli
