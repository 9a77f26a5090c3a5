// Soak (issue 12): `rb5 robot --sim` for a long simulated time with the faults of the issue
// injected at random (seeded), checking at every tick that nothing non-finite reaches the
// motors, and at the end: no collision, every fault noticed in the log, the run still exploring.
// With the radio (default): the RN2903 emulator pair and the person, the e-stop and radio
// outages among the faults. CI runs 10 simulated minutes; scripts/soak.sh sets RB5_SOAK_S=7200
// and RB5_SOAK_WORLD.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "system_harness.hpp"

namespace rb5::robot {
namespace {

using testing::SystemTest;

double env_or(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::strtod(v, nullptr) : fallback;
}

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : fallback;
}

/// Resident set size [kB] (Linux).
long rss_kb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      long kb = 0;
      status >> kb;
      return kb;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0;
}

enum class Fault {
  kMotorUnplug,
  kCameraStop,
  kCameraBlind,
  kPoseNan,
  kPoseJump,
  kSlowPlan,
  kEstop,        ///< the person's e-stop, released 3 s later (radio only)
  kRadioOutage,  ///< every frame lost for 3 s (radio only)
};
constexpr int kFaultKinds = 8;
constexpr int kRadioFaultKinds = 2;  ///< the last ones
const char* name(Fault f) {
  switch (f) {
    case Fault::kMotorUnplug:
      return "motor_unplug";
    case Fault::kCameraStop:
      return "camera_stop";
    case Fault::kCameraBlind:
      return "camera_blind";
    case Fault::kPoseNan:
      return "pose_nan";
    case Fault::kPoseJump:
      return "pose_jump";
    case Fault::kSlowPlan:
      return "slow_plan";
    case Fault::kEstop:
      return "estop";
    case Fault::kRadioOutage:
      return "radio_outage";
  }
  return "?";
}

TEST_F(SystemTest, SoakWithSeededRandomFaults) {
  const double duration_s = env_or("RB5_SOAK_S", 600.0);
  const std::string world = env_or("RB5_SOAK_WORLD", std::string("hallway-tunnel"));
  const auto seed = static_cast<std::uint64_t>(env_or("RB5_SOAK_SEED", 7.0));
  // RB5_SOAK_RADIO=0: without the LoRa pair and the person (a stuck robot then stands).
  const bool radio = env_or("RB5_SOAK_RADIO", 1.0) != 0.0;
  SimRunOptions options;
  options.max_time_s = duration_s;
  options.seed = seed;
  options.radio = radio;
  options.max_speed = 1000.0;         // as fast as the machine runs it (simulated time only)
  options.end_when_stuck = false;     // without a radio nobody helps: it stands, the faults go on
  options.end_when_explored = false;  // a soak keeps going once the world is explored
  start(world, options);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> gap_s(20.0, 60.0);
  std::uniform_int_distribution<int> kind(0, kFaultKinds - 1 - (radio ? 0 : kRadioFaultKinds));
  std::atomic<bool> slow_once{false};
  make_next_planning_step_slow(slow_once);
  int injected[kFaultKinds] = {};
  int estop_moving_steps = 0;  ///< steps with the e-stop latched and the wheels turning
  const auto wall0 = std::chrono::steady_clock::now();
  long rss_first = 0;
  long rss_last = 0;
  double next_fault_s = gap_s(rng);
  while (!run_->finished() && run_->time_s() < duration_s) {
    run_until([&] { return run_->time_s() >= next_fault_s; }, duration_s);
    if (run_->finished()) break;
    // Resident set: after the first 10 minutes (a tenth of a soak shorter than 20 minutes),
    // against the end.
    const double rss_first_s = duration_s >= 1200.0 ? 600.0 : 0.1 * duration_s;
    if (rss_first == 0 && run_->time_s() >= rss_first_s) rss_first = rss_kb();
    const Fault f = static_cast<Fault>(kind(rng));
    ++injected[static_cast<int>(f)];
    switch (f) {
      case Fault::kMotorUnplug:
        run_->teensy().unplug();
        run_for(2.0);
        run_->teensy().plug();
        break;
      case Fault::kCameraStop:
        run_->world().set_camera_stopped(true);
        run_for(2.0);
        run_->world().set_camera_stopped(false);
        break;
      case Fault::kCameraBlind:
        run_->world().set_camera_blind(true);
        run_for(2.0);
        run_->world().set_camera_blind(false);
        break;
      case Fault::kPoseNan:
        run_->world().set_pose_nan(true);
        run_for(1.0);
        run_->world().set_pose_nan(false);
        break;
      case Fault::kPoseJump:
        run_->world().jump_pose({std::uniform_real_distribution<double>(-5.0, 5.0)(rng),
                                 std::uniform_real_distribution<double>(-5.0, 5.0)(rng)});
        break;
      case Fault::kSlowPlan:
        slow_once = true;
        run_->set_lockstep_planning(false);
        run_for(4.0);
        run_->set_lockstep_planning(true);
        break;
      case Fault::kEstop: {
        run_->base_station()->press_estop(run_->time_s());
        // Latched: the wheels stop and stay stopped until the release.
        run_until([&] { return run_->runtime().driver() == Driver::kEstop; }, 3.0);
        const double latched_s = run_->time_s();
        run_until(
            [&] {
              if (run_->runtime().driver() == Driver::kEstop && moving() &&
                  run_->time_s() > latched_s + 0.1)
                ++estop_moving_steps;
              return false;
            },
            3.0);
        run_->base_station()->release_estop();
        break;
      }
      case Fault::kRadioOutage:
        run_->radio_host()->with_channel(
            [](radio::SimulatedChannel& c) { c.set_loss_probability(1.0); });
        run_for(3.0);
        run_->radio_host()->with_channel(
            [](radio::SimulatedChannel& c) { c.set_loss_probability(0.0); });
        break;
    }
    next_fault_s = run_->time_s() + gap_s(rng);
  }
  rss_last = rss_kb();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  run_->shutdown();
  const nlohmann::json m = run_->metrics();
  std::printf(
      "soak %s seed %llu%s: %.0f s simulated in %.0f s wall, %s, coverage %.3f, %d "
      "collisions, rss %ld -> %ld kB; faults:",
      world.c_str(), static_cast<unsigned long long>(seed), radio ? " (radio)" : "", run_->time_s(),
      wall_s, run_->end_reason().c_str(), m["coverage"].get<double>(), m["collisions"].get<int>(),
      rss_first, rss_last);
  for (int k = 0; k < kFaultKinds; ++k)
    std::printf(" %s %d", name(static_cast<Fault>(k)), injected[k]);
  std::printf("\n");
  EXPECT_EQ(m["collisions"].get<int>(), 0);
  // Every fault noticed in the log.
  if (injected[static_cast<int>(Fault::kMotorUnplug)] > 0) {
    EXPECT_GE(count_events("\"what\":\"motor_link\""), 2);
  }
  if (injected[static_cast<int>(Fault::kCameraStop)] +
          injected[static_cast<int>(Fault::kCameraBlind)] >
      0) {
    EXPECT_GE(count_events("\"what\":\"camera_frames\"") + count_events("\"blind_frame\""), 1);
  }
  if (injected[static_cast<int>(Fault::kPoseNan)] > 0) {
    EXPECT_GE(count_events("\"pose_not_finite\""), injected[static_cast<int>(Fault::kPoseNan)]);
  }
  if (injected[static_cast<int>(Fault::kPoseJump)] > 0) {
    EXPECT_GE(count_events("\"loop_closure\""), injected[static_cast<int>(Fault::kPoseJump)]);
  }
  if (injected[static_cast<int>(Fault::kSlowPlan)] > 0) {
    EXPECT_GE(count_events("\"slow_planning\""), 1);
  }
  if (injected[static_cast<int>(Fault::kEstop)] > 0) {
    EXPECT_GE(count_events("\"to\":\"estop\""), injected[static_cast<int>(Fault::kEstop)]);
  }
  EXPECT_EQ(estop_moving_steps, 0) << "the wheels turned with the e-stop latched";
  if (radio) {
    std::printf("soak radio: %s\n", m["radio"].dump().c_str());
    EXPECT_EQ(m["radio"]["robot_driver"]["resets"].get<int>(), 0);
    EXPECT_EQ(m["radio"]["base_driver"]["resets"].get<int>(), 0);
  }
  if (rss_first > 0 && duration_s >= 1800.0) {
    // Memory growth under 10 % over a long soak (a short one is dominated by warm-up).
    EXPECT_LT(static_cast<double>(rss_last), 1.1 * static_cast<double>(rss_first));
  }
}

}  // namespace
}  // namespace rb5::robot
