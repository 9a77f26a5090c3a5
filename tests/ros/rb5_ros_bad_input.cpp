// rb5_ros_bad_input: feeds a running rb5 node (wall clock, no simulator) good frames, then each
// kind of bad message, and checks from the node's own topics that every bad one was refused
// (frames_refused grows, planning_steps does not, /diagnostics names the problem) and that the
// node still plans on good frames afterwards. Prints one line per case; exit status 0 = all
// passed. Used by ros_graph_test.sh.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "common/robot_config.hpp"
#include "ros/raw_message.hpp"
#include "ros/tf_conversion.hpp"
#include "rtabmap_info_bytes.hpp"

namespace rb5::ros1 {
namespace {

constexpr int kW = 64, kH = 48;

struct Graph {
  ros::NodeHandle nh;
  ros::Publisher image = nh.advertise<sensor_msgs::Image>("/camera/depth/image_rect_raw", 10);
  ros::Publisher info = nh.advertise<sensor_msgs::CameraInfo>("/camera/depth/camera_info", 1, true);
  ros::Publisher tf = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  ros::Publisher tf_static = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
  nlohmann::json state;
  std::string diagnostics;  ///< the camera status's key=values, latest
  bool publish_tf = true;
  double map_odom_x_m = 0.0;
  ros::Time last_good;           ///< stamp of the last good frame sent
  geometry_msgs::Twist cmd_vel;  ///< the last /cmd_vel the node sent
  std::size_t cmd_vels = 0;
  int failures = 0;
  /// The node's ~state_period_s and ~diagnostics_period_s (argv[1]): a wait of this plus a
  /// margin sees the state and diagnostics after a change [s].
  double period_s = 1.0;
  double settle_s() const { return period_s + 0.2; }
};

sensor_msgs::CameraInfo info_msg(int w, int h) {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = "camera_depth_optical_frame";
  info.width = static_cast<std::uint32_t>(w);
  info.height = static_cast<std::uint32_t>(h);
  const double fx = 0.5 * w / std::tan(deg_to_rad(43.5)), fy = 0.5 * h / std::tan(deg_to_rad(29.0));
  info.K = {fx, 0, 0.5 * (w - 1), 0, fy, 0.5 * (h - 1), 0, 0, 1};
  return info;
}

// A flat floor as the default mount (0.45 m high, pitched 13 deg down) sees it, in mm.
sensor_msgs::Image floor_image(const ros::Time& stamp) {
  const auto info = info_msg(kW, kH);
  const CameraExtrinsics e;
  const double c = std::cos(e.pitch_down_rad), s = std::sin(e.pitch_down_rad);
  sensor_msgs::Image img;
  img.header.stamp = stamp;
  img.header.frame_id = "camera_depth_optical_frame";
  img.encoding = "16UC1";
  img.width = kW;
  img.height = kH;
  img.step = 2 * kW;
  img.data.assign(std::size_t{img.step} * kH, 0);
  for (int v = 0; v < kH; ++v) {
    const double yo = (v - info.K[5]) / info.K[4];
    const double down = c * yo + s;  // -z of the ray per unit optical depth
    const double z_m = down > 1e-3 ? e.z_m / down : 0.0;
    const auto mm = static_cast<std::uint16_t>(z_m > 0.3 && z_m < 8.0 ? z_m * 1000.0 : 0.0);
    for (int u = 0; u < kW; ++u) {
      img.data[v * img.step + 2 * u] = static_cast<std::uint8_t>(mm & 0xFF);
      img.data[v * img.step + 2 * u + 1] = static_cast<std::uint8_t>(mm >> 8);
    }
  }
  return img;
}

geometry_msgs::TransformStamped stamped(const geometry_msgs::Transform& t, const char* parent,
                                        const char* child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped s;
  s.header.frame_id = parent;
  s.header.stamp = stamp;
  s.child_frame_id = child;
  s.transform = t;
  return s;
}

void spin_for(Graph& g, double seconds, const std::function<void(const ros::Time&)>& each = {}) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  ros::WallTime next_tf = ros::WallTime::now();
  while (ros::ok() && ros::WallTime::now() < end) {
    const ros::Time now = ros::Time::now();
    if (ros::WallTime::now() >= next_tf) {
      next_tf += ros::WallDuration(0.02);
      if (g.publish_tf) {
        tf2_msgs::TFMessage m;
        m.transforms.push_back(
            stamped(transform_from_pose({g.map_odom_x_m, 0, 0}), "map", "odom", now));
        m.transforms.push_back(stamped(transform_from_pose({0, 0, 0}), "odom", "base_link", now));
        g.tf.publish(m);
      }
    }
    if (each) each(now);
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
}

// Sends `bad` five times over a second (with tf running) and checks it was refused.
void expect_refused(Graph& g, const std::string& name, const std::string& diag_text,
                    const std::function<void(const ros::Time&)>& bad) {
  spin_for(g, g.settle_s());
  const int planned = g.state.value("planning_steps", -1);
  const int refused = g.state.value("frames_refused", -1);
  int sent = 0;
  double next = 0.0;
  spin_for(g, 1.1, [&](const ros::Time& now) {
    if (sent < 5 && now.toSec() >= next) {
      bad(now);
      ++sent;
      next = now.toSec() + 0.2;
    }
  });
  spin_for(g, g.settle_s());  // the state and diagnostics come periodically
  const int planned_after = g.state.value("planning_steps", -1);
  const int refused_after = g.state.value("frames_refused", -1);
  const bool named = g.diagnostics.find(diag_text) != std::string::npos;
  const bool ok = planned_after == planned && refused_after >= refused + 1 && named;
  std::printf("%s %s: planning_steps %d -> %d, frames_refused %d -> %d, diagnostics %s '%s'\n",
              ok ? "PASS" : "FAIL", name.c_str(), planned, planned_after, refused, refused_after,
              named ? "name" : "do not name", diag_text.c_str());
  std::fflush(stdout);
  if (!ok) ++g.failures;
}

void good_frames(Graph& g, double seconds) {
  double next = 0.0;
  spin_for(g, seconds, [&](const ros::Time& now) {
    if (now.toSec() >= next) {
      g.image.publish(floor_image(now));
      g.last_good = now;
      next = now.toSec() + 0.2;
    }
  });
}

// RTAB-Map's /rtabmap/info (its message package is not in Debian: the Info is sent serialized with
// its type and definition, as rtabmap_ros's publisher sends it): one that cannot be decoded is
// named and not used; ids 0 are no loop closure; a loop closure id is one (no map -> odom jump).
void check_rtabmap_info(Graph& g) {
  auto publisher = [&](const char* definition) {
    ros::AdvertiseOptions options("/rtabmap/info", 10, "c8f2f5a9b3d1e7a6c4b2d0e9f8a7b6c5",
                                  "rtabmap_msgs/Info", definition);
    return g.nh.advertise(options);
  };
  auto message = [](const char* definition, const std::vector<std::int32_t>& ids) {
    rb5::ros1::RawMessage m;
    m.type = "rtabmap_msgs/Info";
    m.md5sum = "c8f2f5a9b3d1e7a6c4b2d0e9f8a7b6c5";
    m.definition = definition;
    m.bytes = test::info_bytes(ros::Time::now().toSec(), ids);
    return m;
  };
  auto send = [&](ros::Publisher& pub, const char* definition,
                  const std::vector<std::int32_t>& ids) {
    for (int i = 0; i < 50 && pub.getNumSubscribers() == 0; ++i) spin_for(g, 0.1);
    for (int i = 0; i < 3; ++i) {
      pub.publish(message(definition, ids));
      spin_for(g, 0.3);
    }
    spin_for(g, g.settle_s());  // the state and diagnostics come periodically
  };
  const char* broken = "std_msgs/Header header\nint32 ref_id\n";
  const int closures0 = g.state.value("loop_closures", 0);
  {
    ros::Publisher pub = publisher(broken);
    send(pub, broken, {1});
  }
  const int closures1 = g.state.value("loop_closures", 0);
  const bool named = g.diagnostics.find("no loopClosureId / loop_closure_id") != std::string::npos;
  const bool broken_ok = named && closures1 == closures0;
  std::printf("%s undecodable /rtabmap/info: loop_closures %d -> %d, diagnostics %s it\n",
              broken_ok ? "PASS" : "FAIL", closures0, closures1, named ? "name" : "do not name");
  if (!broken_ok) ++g.failures;
  spin_for(g, 1.0);  // the broken publisher gone before the next one comes up
  ros::Publisher pub = publisher(test::kInfoDefinitionSnakeCase);
  send(pub, test::kInfoDefinitionSnakeCase, {12, 0, 0, 0});
  const int closures2 = g.state.value("loop_closures", 0);
  // Three messages 0.3 s apart: one correction (closure_merge_s 1 s), counted once.
  send(pub, test::kInfoDefinitionSnakeCase, {13, 4, 0, 0});
  const int closures3 = g.state.value("loop_closures", 0);
  const bool told =
      g.diagnostics.find("rtabmap/info: loop closure (loop closure id 4") != std::string::npos;
  const bool info_ok = closures2 == closures1 && closures3 == closures2 + 1 && told;
  std::printf(
      "%s /rtabmap/info: no ids: loop_closures %d -> %d; loop closure id 4: %d -> %d, "
      "diagnostics %s it\n",
      info_ok ? "PASS" : "FAIL", closures1, closures2, closures2, closures3,
      told ? "name" : "do not name");
  if (!info_ok) ++g.failures;
}

bool call(Graph& g, const std::string& service, std::string* message = nullptr) {
  std_srvs::Trigger srv;
  if (!ros::service::waitForService("/rb5/" + service, ros::Duration(2.0)) ||
      !ros::service::call("/rb5/" + service, srv)) {
    std::printf("FAIL service /rb5/%s not callable\n", service.c_str());
    ++g.failures;
    return false;
  }
  if (message) *message = srv.response.message;
  return srv.response.success;
}

// The node's /cmd_vel over `seconds` is all `linear`, `angular` (after a settling time).
void expect_cmd_vel(Graph& g, const std::string& name, double linear, double angular,
                    const std::function<void(const ros::Time&)>& each = {}, double settle_s = 0.3) {
  spin_for(g, settle_s, each);
  bool all = true;
  const std::size_t before = g.cmd_vels;
  spin_for(g, 0.7, [&](const ros::Time& now) {
    if (each) each(now);
    all = all && std::fabs(g.cmd_vel.linear.x - linear) < 1e-9 &&
          std::fabs(g.cmd_vel.angular.z - angular) < 1e-9;
  });
  const bool ok = all && g.cmd_vels > before + 5;
  std::printf("%s %s: /cmd_vel (%.3f, %.3f) over 0.7 s, %zu messages\n", ok ? "PASS" : "FAIL",
              name.c_str(), g.cmd_vel.linear.x, g.cmd_vel.angular.z, g.cmd_vels - before);
  if (!ok) ++g.failures;
}

// The state's who-drives fields are `driver`, `ros_teleop` and `explorer_state`.
void expect_state(Graph& g, const std::string& name, const std::string& driver,
                  const std::string& ros_teleop, bool explorer_manual) {
  const std::string d = g.state.value("driver", ""), t = g.state.value("ros_teleop", "");
  const std::string e = g.state.value("explorer_state", "");
  const bool ok = d == driver && t == ros_teleop && (e == "manual") == explorer_manual;
  std::printf("%s %s: driver '%s', ros_teleop '%s', explorer '%s'\n", ok ? "PASS" : "FAIL",
              name.c_str(), d.c_str(), t.c_str(), e.c_str());
  if (!ok) ++g.failures;
}

// ROS-side take-over / hold / e-stop through the node's services: the runtime's local teleop
// (the LoRa rules), so a take-over puts the explorer into Manual and a hand-back resumes it.
void check_teleop(Graph& g) {
  auto good = [&](const ros::Time& now) {
    if (now.toSec() >= g.last_good.toSec() + 0.2) {
      g.image.publish(floor_image(now));
      g.last_good = now;
    }
  };
  call(g, "hold");
  expect_cmd_vel(g, "hold", 0.0, 0.0, good);
  spin_for(g, g.settle_s(), good);  // the state comes periodically
  expect_state(g, "hold", "hold", "hold", true);
  std::string message;
  const bool estop = call(g, "estop");
  const bool refused = !call(g, "hand_back", &message);
  std::printf("%s estop latched: hand_back refused ('%s')\n", estop && refused ? "PASS" : "FAIL",
              message.c_str());
  if (!(estop && refused)) ++g.failures;
  call(g, "release_estop");
  call(g, "take_over");
  // 40 % of the top speed (0.5 m/s) and 20 % of the top turn rate (0.8 rad/s) to the right: the
  // joystick command that gives exactly this Twist.
  geometry_msgs::Twist teleop;
  teleop.linear.x = 0.2;
  teleop.angular.z = -0.16;
  ros::Publisher teleop_pub = g.nh.advertise<geometry_msgs::Twist>("/rb5/teleop/cmd_vel", 1);
  spin_for(g, 0.5);
  auto drive = [&](const ros::Time& now) {
    good(now);
    teleop_pub.publish(teleop);
  };
  expect_cmd_vel(g, "take_over drives with the teleop's command", 0.2, -0.16, drive);
  spin_for(g, g.settle_s(), drive);
  expect_state(g, "take_over", "manual", "manual", true);
  // Beyond the robot's top speed: clamped as a joystick at its stop.
  teleop.linear.x = 3.0;
  expect_cmd_vel(g, "teleop command clamped to the top speed", 0.5, -0.16, drive);
  // The node's teleop_command_lifetime_s is 0.5 s.
  expect_cmd_vel(g, "teleop command expired", 0.0, 0.0, good, 0.7);
  call(g, "hand_back");
  spin_for(g, g.settle_s(), good);
  expect_state(g, "hand_back", "autonomy", "autonomous", false);
}

int run(int argc, char** argv) {
  ros::init(argc, argv, "rb5_ros_bad_input");
  Graph g;
  if (argc > 1) g.period_s = std::stod(argv[1]);
  auto state_sub = g.nh.subscribe<std_msgs::String>(
      "/rb5/state", 10,
      boost::function<void(const std_msgs::String::ConstPtr&)>(
          [&g](const std_msgs::String::ConstPtr& m) { g.state = nlohmann::json::parse(m->data); }));
  auto diag_sub = g.nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10,
      boost::function<void(const diagnostic_msgs::DiagnosticArray::ConstPtr&)>(
          [&g](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
            for (const auto& s : m->status) {
              if (s.name != "rb5: camera") continue;
              g.diagnostics.clear();
              for (const auto& v : s.values) g.diagnostics += v.key + "=" + v.value + "\n";
            }
          }));
  auto cmd_sub = g.nh.subscribe<geometry_msgs::Twist>(
      "/cmd_vel", 100,
      boost::function<void(const geometry_msgs::Twist::ConstPtr&)>(
          [&g](const geometry_msgs::Twist::ConstPtr& m) {
            g.cmd_vel = *m;
            ++g.cmd_vels;
          }));
  g.info.publish(info_msg(kW, kH));
  CameraExtrinsics mount;
  tf2_msgs::TFMessage tree;
  tree.transforms.push_back(stamped(transform_from_extrinsics(mount), "base_link",
                                    "camera_depth_optical_frame", ros::Time(0)));
  g.tf_static.publish(tree);

  good_frames(g, 2.0);
  spin_for(g, g.settle_s());
  const int planned0 = g.state.value("planning_steps", 0);
  std::printf("%s good frames: planning_steps %d\n", planned0 > 0 ? "PASS" : "FAIL", planned0);
  if (planned0 == 0) ++g.failures;

  expect_refused(g, "wrong encoding", "encoding 'rgb8'", [&](const ros::Time& t) {
    auto img = floor_image(t);
    img.encoding = "rgb8";
    g.image.publish(img);
  });
  expect_refused(g, "empty image", "empty image", [&](const ros::Time& t) {
    auto img = floor_image(t);
    img.width = img.height = 0;
    img.data.clear();
    g.image.publish(img);
  });
  expect_refused(g, "wrong data size", "data holds", [&](const ros::Time& t) {
    auto img = floor_image(t);
    img.data.resize(img.data.size() / 2);
    g.image.publish(img);
  });
  expect_refused(g, "camera_info of another size", "camera_info is 32x24", [&](const ros::Time& t) {
    g.info.publish(info_msg(32, 24));
    ros::WallDuration(0.05).sleep();
    g.image.publish(floor_image(t));
  });
  g.info.publish(info_msg(kW, kH));
  expect_refused(g, "old frame", "s old at",
                 [&](const ros::Time& t) { g.image.publish(floor_image(t - ros::Duration(2.0))); });
  // Before the last frame planned on (the refused ones in between do not count).
  expect_refused(g, "stamp going backwards", "is not after the previous", [&](const ros::Time&) {
    g.image.publish(floor_image(g.last_good - ros::Duration(0.1)));
  });
  g.publish_tf = false;
  spin_for(g, 0.3);
  expect_refused(g, "missing tf", "no tf map -> base_link",
                 [&](const ros::Time& t) { g.image.publish(floor_image(t)); });
  g.publish_tf = true;
  // The good frames in between must not be counted as refused: wait for tf to be back.
  spin_for(g, 0.5);

  // A 5 m jump of map -> odom: a loop closure (warned, counted), then planning goes on.
  const int closures = g.state.value("loop_closures", 0);
  const int planned1 = g.state.value("planning_steps", 0);
  g.map_odom_x_m = 5.0;
  good_frames(g, 2.0);
  spin_for(g, g.settle_s());
  const int closures_after = g.state.value("loop_closures", 0);
  const int planned2 = g.state.value("planning_steps", 0);
  const bool jump_ok = closures_after == closures + 1 && planned2 > planned1 &&
                       g.diagnostics.find("map -> odom jumped 5.00 m") != std::string::npos;
  std::printf("%s 5 m map -> odom jump: loop_closures %d -> %d, planning_steps %d -> %d\n",
              jump_ok ? "PASS" : "FAIL", closures, closures_after, planned1, planned2);
  if (!jump_ok) ++g.failures;
  check_rtabmap_info(g);
  check_teleop(g);
  std::printf("%d failures\n", g.failures);
  return g.failures == 0 ? 0 : 1;
}

}  // namespace
}  // namespace rb5::ros1

int main(int argc, char** argv) {
  return rb5::ros1::run(argc, argv);
}
