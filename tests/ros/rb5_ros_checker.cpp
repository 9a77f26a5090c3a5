// rb5_ros_checker: records what the ROS graph says, for ros_graph_test.sh to assert on: one line
// per message, "<topic> <payload>", flushed as it comes (the script reads it while the graph
// runs and after the checker is stopped with SIGINT). Topics: the simulator's truth
// (/rb5_sim/coverage, /rb5_sim/collisions, /rb5_sim/status) and the rb5 node's decisions
// (/rb5/chosen_phi, /rb5/state, /rb5/events, /cmd_vel as "linear angular") and /diagnostics (one
// line per status). A second argument puts the rb5 topics under a namespace (`robot`: the
// topics of `rb5 robot --ros` run with ROS_NAMESPACE=robot, e.g. /robot/rb5/state).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Int32.h>
#include <std_msgs/String.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

std::ofstream g_out;

void line(const std::string& topic, const std::string& payload) {
  g_out << topic << ' ' << payload << '\n';
  g_out.flush();
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "rb5_ros_checker");
  if (argc < 2) {
    std::fprintf(stderr, "usage: rb5_ros_checker OUT_FILE [NAMESPACE]\n");
    return 2;
  }
  g_out.open(argv[1]);
  if (!g_out) {
    std::fprintf(stderr, "rb5_ros_checker: cannot write %s\n", argv[1]);
    return 2;
  }
  ros::NodeHandle nh;
  const std::string ns = argc > 2 ? std::string("/") + argv[2] : std::string();
  std::vector<ros::Subscriber> subs;
  for (const char* topic : {"/rb5_sim/status", "/rb5/chosen_phi", "/rb5/state", "/rb5/events"}) {
    const std::string name = (std::string(topic).rfind("/rb5/", 0) == 0 ? ns : "") + topic;
    subs.push_back(nh.subscribe<std_msgs::String>(
        name, 1000,
        boost::function<void(const std_msgs::String::ConstPtr&)>(
            [name](const std_msgs::String::ConstPtr& m) { line(name, m->data); })));
  }
  subs.push_back(nh.subscribe<geometry_msgs::Twist>(
      ns + "/cmd_vel", 100,
      boost::function<void(const geometry_msgs::Twist::ConstPtr&)>(
          [name = ns + "/cmd_vel"](const geometry_msgs::Twist::ConstPtr& m) {
            line(name, std::to_string(m->linear.x) + " " + std::to_string(m->angular.z));
          })));
  subs.push_back(
      nh.subscribe<std_msgs::Float64>("/rb5_sim/coverage", 100,
                                      boost::function<void(const std_msgs::Float64::ConstPtr&)>(
                                          [](const std_msgs::Float64::ConstPtr& m) {
                                            line("/rb5_sim/coverage", std::to_string(m->data));
                                          })));
  subs.push_back(
      nh.subscribe<std_msgs::Int32>("/rb5_sim/collisions", 100,
                                    boost::function<void(const std_msgs::Int32::ConstPtr&)>(
                                        [](const std_msgs::Int32::ConstPtr& m) {
                                          line("/rb5_sim/collisions", std::to_string(m->data));
                                        })));
  subs.push_back(nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 100,
      boost::function<void(const diagnostic_msgs::DiagnosticArray::ConstPtr&)>(
          [](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
            for (const auto& s : m->status) {
              std::string kv;
              for (const auto& v : s.values) kv += " " + v.key + "=" + v.value;
              line("/diagnostics",
                   s.name + " | " + std::to_string(s.level) + " | " + s.message + " |" + kv);
            }
          })));
  line("checker", "ready");
  ros::spin();
  return 0;
}
