// The robot program's YAML: robot_io keys validated with errors naming the key and the file,
// the core's keys passed to the core's loader, and --print-config output that loads back.
#include "robot/robot_io_config.hpp"

#include <gtest/gtest.h>

namespace rb5::robot {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    load_robot_config_yaml_string(yaml, "robot.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(RobotIoConfig, LoadsTheSectionAndTheCoreKeys) {
  const auto c = load_robot_config_yaml_string(
      "robot_io: {serial_device: /dev/ttyACM0, radio: udp, udp_bind: '127.0.0.1:4700', "
      "key_file: k.key, robot_id: 7, control_rate_hz: 25}\nrobot: {max_speed_mps: 0.8}\n",
      "robot.yaml");
  EXPECT_EQ(c.io.serial_device, "/dev/ttyACM0");
  EXPECT_EQ(c.io.radio, RadioKind::kUdp);
  EXPECT_EQ(c.io.robot_id, 7);
  EXPECT_DOUBLE_EQ(c.io.control_rate_hz, 25.0);
  EXPECT_DOUBLE_EQ(c.core.robot.max_speed_mps, 0.8);
  // --print-config loads back to the same values.
  const auto again = load_robot_config_yaml_string(to_yaml(c), "printed");
  EXPECT_EQ(again.io.udp_bind, "127.0.0.1:4700");
  EXPECT_EQ(again.io.key_file, "k.key");
  EXPECT_DOUBLE_EQ(again.core.robot.max_speed_mps, 0.8);
}

TEST(RobotIoConfig, ErrorsNameTheKeyAndTheFile) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"robot: {max_speed_mps: 0.8}\n", "robot_io"},
      {"robot_io: {serial_baud: 115200}\n", "robot_io.serial_device"},
      {"robot_io: {serial_device: /dev/x, serial_baud: 12}\n", "robot_io.serial_baud"},
      {"robot_io: {serial_device: /dev/x, serial_baud: fast}\n", "robot_io.serial_baud"},
      {"robot_io: {serial_device: /dev/x, radio: wifi}\n", "robot_io.radio"},
      {"robot_io: {serial_device: /dev/x, radio: rn2903, key_file: k}\n", "robot_io.radio_device"},
      {"robot_io: {serial_device: /dev/x, radio: udp}\n", "robot_io.key_file"},
      {"robot_io: {serial_device: /dev/x, radio: udp, key_file: k, udp_bind: nope}\n",
       "robot_io.udp_bind"},
      {"robot_io: {serial_device: /dev/x, robot_id: 300}\n", "robot_io.robot_id"},
      {"robot_io: {serial_device: /dev/x, control_rate_hz: .nan}\n", "robot_io.control_rate_hz"},
      {"robot_io: {serial_device: /dev/x, colour: red}\n", "robot_io.colour"},
      {"robot_io: {serial_device: /dev/x}\nrobot: {max_speed_mps: -1}\n", "robot.max_speed_mps"},
      {"robot_io: {serial_device: /dev/x}\nrobto: {}\n", "robto"},
  };
  for (const auto& [yaml, key] : cases) {
    const std::string error = error_of(yaml);
    EXPECT_NE(error.find(key), std::string::npos) << yaml << " -> " << error;
    EXPECT_NE(error.find("robot.yaml"), std::string::npos) << yaml << " -> " << error;
  }
}

// robot_io.map_report: the live map for the base station, the preset of the radio it goes over.
TEST(RobotIoConfig, MapReportFollowsTheRadio) {
  const auto io = [](const std::string& keys) {
    return load_robot_config_yaml_string("robot_io: {serial_device: /dev/x, " + keys + "}\n",
                                         "robot.yaml")
        .io;
  };
  EXPECT_FALSE(map_report_config(io("radio: none")));
  const auto wifi = map_report_config(io("radio: udp, key_file: k"));
  ASSERT_TRUE(wifi);
  EXPECT_EQ(wifi->cell_cm, 10);
  EXPECT_DOUBLE_EQ(wifi->tile_interval_s, 0.05);
  const auto lora = map_report_config(io("radio: rn2903, radio_device: /dev/y, key_file: k"));
  ASSERT_TRUE(lora);
  EXPECT_EQ(lora->cell_cm, 200);
  EXPECT_DOUBLE_EQ(lora->tile_interval_s, 30.0);
  EXPECT_TRUE(validate(*lora).empty());
  EXPECT_FALSE(map_report_config(io("radio: udp, key_file: k, map_report: false")));
  const auto printed = load_robot_config_yaml_string(
      to_yaml(load_robot_config_yaml_string(
          "robot_io: {serial_device: /dev/x, map_report: false}\n", "robot.yaml")),
      "printed");
  EXPECT_FALSE(printed.io.map_report);
  const std::string error = error_of("robot_io: {serial_device: /dev/x, map_report: often}\n");
  EXPECT_NE(error.find("robot_io.map_report"), std::string::npos) << error;
}

TEST(RobotIoConfig, AMissingFileIsNamed) {
  try {
    load_robot_config_yaml("/nonexistent/robot.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace rb5::robot
