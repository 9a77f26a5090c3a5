// Aggregate configuration: SPEC defaults, YAML loading, errors naming the key and the file.
#include "config/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/config_yaml.hpp"

namespace rb5 {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    load_config_yaml_string(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.key() + " | " + e.what();
  }
  return "no error";
}

TEST(Config, DefaultsAreTheSpecs) {
  const Config c;
  EXPECT_DOUBLE_EQ(c.robot.length_m, 0.991);
  EXPECT_DOUBLE_EQ(c.robot.width_m, 0.762);
  EXPECT_DOUBLE_EQ(c.robot.clearance_m, 0.19);
  EXPECT_DOUBLE_EQ(c.robot.max_speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(c.robot.max_turn_rate_radps, 0.8);
  EXPECT_DOUBLE_EQ(c.perception.range_limit_m, 3.0);
  EXPECT_DOUBLE_EQ(c.perception.cluster_epsilon_m, 0.15);
  EXPECT_DOUBLE_EQ(c.control.k_e_straight, 0.05);
  EXPECT_DOUBLE_EQ(c.control.k_e_normal, 0.1);
  EXPECT_DOUBLE_EQ(c.control.k_e_sharp, 0.4);
  EXPECT_DOUBLE_EQ(c.control.stop_distance_m, 0.4);
  EXPECT_NEAR(c.camera.extrinsics.pitch_down_rad, deg_to_rad(13.0), 1e-12);
  // Issue 11's help memory and the global layer stay off until a bench says better (core.md).
  EXPECT_FALSE(c.explorer.help_memory);
  EXPECT_FALSE(c.global.enabled);
  EXPECT_NO_THROW(validate(c));
}

TEST(Config, LoadsKeysOverTheDefaults) {
  const Config c = load_config_yaml_string(R"(
planning:
  safety_margin_m: 0.2
  candidate_count: 21
  gap_candidates: false
control:
  k_e_normal: 0.2
camera:
  extrinsics:
    z_m: 0.5
explorer:
  boundary_map: [[0, 0], [10, 0], [10, 5]]
  help_memory: true
)");
  EXPECT_TRUE(c.explorer.help_memory);
  EXPECT_DOUBLE_EQ(c.planning.safety_margin_m, 0.2);
  EXPECT_EQ(c.planning.candidate_count, 21u);
  EXPECT_FALSE(c.planning.gap_candidates);
  EXPECT_DOUBLE_EQ(c.control.k_e_normal, 0.2);
  EXPECT_DOUBLE_EQ(c.camera.extrinsics.z_m, 0.5);
  ASSERT_EQ(c.explorer.boundary_map.size(), 3u);
  EXPECT_DOUBLE_EQ(c.explorer.boundary_map[1].x(), 10.0);
  EXPECT_DOUBLE_EQ(c.robot.width_m, 0.762);      // untouched keys keep their defaults
  EXPECT_NO_THROW(load_config_yaml_string(""));  // every key optional
}

TEST(Config, ErrorsNameTheKeyAndTheSource) {
  EXPECT_EQ(error_of("planning:\n  safety_margin_m: -0.1\n").substr(0, 27),
            "planning.safety_margin_m | ");
  EXPECT_NE(error_of("planning:\n  safety_margin_m: -0.1\n").find("test.yaml"), std::string::npos);
  EXPECT_EQ(error_of("planning:\n  safty_margin_m: 0.1\n").substr(0, 24),
            "planning.safty_margin_m ");
  EXPECT_NE(error_of("planning:\n  safty_margin_m: 0.1\n").find("unknown key"), std::string::npos);
  EXPECT_EQ(error_of("plan:\n  x: 1\n").substr(0, 7), "plan | ");
  EXPECT_EQ(error_of("control:\n  k_e_sharp: fast\n").substr(0, 20), "control.k_e_sharp | ");
  EXPECT_EQ(error_of("perception:\n  range_limit_m: .nan\n").substr(0, 27),
            "perception.range_limit_m | ");
  EXPECT_EQ(error_of("robot:\n  width_m: [1, 2]\n").substr(0, 16), "robot.width_m | ");
  EXPECT_EQ(error_of("planning:\n  candidate_count: -3\n").substr(0, 27),
            "planning.candidate_count | ");
  EXPECT_EQ(error_of("explorer:\n  boundary_map: [[0, 0], [1, 1]]\n").substr(0, 24),
            "explorer.boundary_map | ");
  EXPECT_EQ(error_of("control:\n  slow_distance_m: 0.2\n").substr(0, 26),
            "control.slow_distance_m | ");
  EXPECT_NE(error_of("planning: [1, 2\n").find("YAML syntax error"), std::string::npos);
  EXPECT_EQ(error_of("- 1\n- 2\n").substr(0, 3), " | ");  // not a mapping at the top
}

TEST(Config, FileErrorsNameTheFile) {
  try {
    load_config_yaml("/nonexistent/rb5.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/rb5.yaml"), std::string::npos);
  }
  const auto path = std::filesystem::temp_directory_path() / "rb5_config_test.yaml";
  {
    std::ofstream f(path);
    f << "control:\n  theta: 0\n";
  }
  try {
    load_config_yaml(path.string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "control.theta");
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(Config, YamlRoundTrip) {
  Config c;
  c.planning.safety_margin_m = 0.25;
  c.explorer.boundary_map = {{0, 0}, {4, 0}, {4, 3}};
  const Config back = load_config_yaml_string(to_yaml(c));
  EXPECT_DOUBLE_EQ(back.planning.safety_margin_m, 0.25);
  EXPECT_EQ(back.explorer.boundary_map.size(), 3u);
  EXPECT_DOUBLE_EQ(back.camera.extrinsics.pitch_down_rad, c.camera.extrinsics.pitch_down_rad);
}

TEST(Config, EveryKeyHasItsRangeInTheTableAndTheErrorStatesIt) {
  Config c;
  const std::vector<KeyEntry> table = key_table(c);
  EXPECT_GT(table.size(), 100u);
  for (const KeyEntry& k : table) {
    if (k.range.none) continue;
    EXPECT_EQ(range_text(k.range).rfind("must be in ", 0), 0u) << k.key;
  }
  // The error text comes from the range: a new explorer key, an open bound, a key as a bound.
  EXPECT_NE(error_of("explorer:\n  travel_progress_m: 0\n").find("must be in [0.01, 10]"),
            std::string::npos);
  EXPECT_NE(error_of("robot:\n  max_speed_mps: 0\n").find("must be in (0, 20]"), std::string::npos);
  EXPECT_NE(error_of("robot:\n  max_speed_mps: 20.5\n").find("robot.max_speed_mps"),
            std::string::npos);
  EXPECT_NO_THROW(load_config_yaml_string("robot:\n  max_speed_mps: 20\n"));
  EXPECT_NE(error_of("robot:\n  clearance_m: 0.5\n  height_m: 0.5\n")
                .find("must be in (robot.clearance_m, 10]"),
            std::string::npos);
  EXPECT_EQ(error_of("explorer:\n  blocked_recovery_s: .inf\n").substr(0, 30),
            "explorer.blocked_recovery_s | ");
  EXPECT_NE(error_of("explorer: {grid_cell_m: 0.01, grid_size_m: 1000}").find("20000 cells"),
            std::string::npos);
}

TEST(Config, ValidateChecksAConfigBuiltInCode) {
  Config c;
  c.explorer.safety_memory_radius_m = 0.1;
  try {
    validate(c, "code");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "explorer.safety_memory_radius_m");
    EXPECT_NE(std::string(e.what()).find("code: "), std::string::npos);
  }
}

}  // namespace
}  // namespace rb5
