// Soak (issue 12): `rb5 robot --sim` for a long simulated time with the faults of the issue
// injected at random (seeded), checking at every tick that nothing non-finite reaches the
// motors, and at the end: no collision, every fault noticed in the log, the run still exploring.
// With the radio (default): the RN2903 emulator pair and the person, the e-stop and radio
// outages among the faults. CI runs 10 simulated minutes; scripts/soak.sh sets RB5_SOAK_S=7200
// and RB5_SOAK_WORLD.
#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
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

/// A field of /proc/self/status [kB, or a count] (Linux); 0 when absent.
long proc_status(const std::string& field) {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == field) {
      long v = 0;
      status >> v;
      return v;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0;
}

/// Resident set size [kB].
long rss_kb() {
  return proc_status("VmRSS:");
}

/// Heap bytes in use [kB] in the main arena (glibc's mallinfo2; 0 where the allocator does not
/// say, ASan).
long heap_in_use_kb() {
  const struct mallinfo2 mi = ::mallinfo2();
  return static_cast<long>((mi.uordblks + mi.hblkhd) / 1024);
}

/// The allocator over all its arenas [kB] (mallinfo2 counts the main arena only, and the
/// planning, radio and pty threads allocate in their own): what it holds from the system, what
/// of that is free (held but unused: fragmentation, or the high-water mark of a peak not given
/// back), and the arenas' count. Zeros where the allocator does not say (ASan).
struct AllocatorSample {
  long system_kb = 0;  ///< arenas' current size + mmapped chunks
  long free_kb = 0;    ///< free chunks inside the arenas (fast + rest)
  int arenas = 0;
};

AllocatorSample allocator_kb() {
  AllocatorSample a;
  char* buf = nullptr;
  std::size_t len = 0;
  FILE* f = ::open_memstream(&buf, &len);
  if (f == nullptr) return a;
  const bool ok = ::malloc_info(0, f) == 0;
  std::fclose(f);
  const std::string xml = ok && buf != nullptr ? std::string(buf, len) : std::string();
  std::free(buf);
  const std::size_t last_heap = xml.rfind("</heap>");
  if (last_heap == std::string::npos) return a;
  for (std::size_t p = xml.find("<heap nr="); p != std::string::npos;
       p = xml.find("<heap nr=", p + 1))
    ++a.arenas;
  // The totals over all arenas follow the last arena.
  const auto size_of = [&](const std::string& tag) -> long {
    const std::size_t at = xml.find(tag, last_heap);
    if (at == std::string::npos) return 0;
    const std::size_t q = xml.find("size=\"", at);
    return q == std::string::npos ? 0 : std::strtol(xml.c_str() + q + 6, nullptr, 10) / 1024;
  };
  a.free_kb = size_of("<total type=\"fast\"") + size_of("<total type=\"rest\"");
  a.system_kb = size_of("<system type=\"current\"") + size_of("<total type=\"mmap\"");
  return a;
}

/// One memory sample of the soak, with the sizes of what a run keeps as it goes.
struct MemorySample {
  double t_s = 0.0;
  long rss_kb = 0;
  long heap_kb = 0;
  std::size_t trajectory = 0;      ///< trajectory.csv rows kept
  std::size_t coverage_stack = 0;  ///< the explorer's coverage stack entries
  std::size_t log_kb = 0;          ///< the test's in-memory event log
  double explored_m2 = 0.0;        ///< the explorer's explored area (its grids' work grows with it)
  const char* next_fault = "";     ///< injected right after the sample
  AllocatorSample allocator;       ///< all arenas
  long threads = 0;
};

enum class Fault {
  kMotorUnplug,
  kCameraStop,
  kCameraBlind,
  kPoseNan,
  kPoseJump,
  kSlowPlan,
  kEstop,        ///< the person's e-stop, released 3 s later (radio only)
  kRadioOutage,  ///< every frame lost for kOutageS (radio only)
};
constexpr int kFaultKinds = 8;
/// A radio outage: long enough for the robot to notice it in autonomy too (3 telemetry frames of
/// 2 s unanswered, RobotLinkConfig::quiet_after_telemetry), with a frame of slack.
constexpr double kOutageS = 10.0;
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
  std::vector<MemorySample> memory;
  const auto sample_memory = [&] {
    MemorySample s;
    s.t_s = run_->time_s();
    s.rss_kb = rss_kb();
    s.heap_kb = heap_in_use_kb();
    s.trajectory = run_->trajectory().size();
    s.log_kb = events_.tellp() > 0 ? static_cast<std::size_t>(events_.tellp()) / 1024 : 0;
    run_->runtime().wait_planning_idle();
    s.allocator = allocator_kb();
    s.threads = proc_status("Threads:");
    s.coverage_stack = run_->runtime().explorer().coverage_stack().size();
    s.explored_m2 = run_->runtime().explorer_status().explored_area_m2;
    memory.push_back(s);
  };
  double next_fault_s = gap_s(rng);
  while (!run_->finished() && run_->time_s() < duration_s) {
    run_until([&] { return run_->time_s() >= next_fault_s; }, duration_s);
    if (run_->finished()) break;
    sample_memory();
    const Fault f = static_cast<Fault>(kind(rng));
    memory.back().next_fault = name(f);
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
        run_for(kOutageS);
        run_->radio_host()->with_channel(
            [](radio::SimulatedChannel& c) { c.set_loss_probability(0.0); });
        break;
    }
    next_fault_s = run_->time_s() + gap_s(rng);
  }
  sample_memory();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  run_->shutdown();
  const nlohmann::json m = run_->metrics();
  std::printf(
      "soak %s seed %llu%s: %.0f s simulated in %.0f s wall, %s, coverage %.3f, %d "
      "collisions; faults:",
      world.c_str(), static_cast<unsigned long long>(seed), radio ? " (radio)" : "", run_->time_s(),
      wall_s, run_->end_reason().c_str(), m["coverage"].get<double>(), m["collisions"].get<int>());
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
  // Every outage noticed (whoever drove), and no alarm on a good link: one quiet spell each.
  const int outages = injected[static_cast<int>(Fault::kRadioOutage)];
  int quiet_spells = 0;
  {
    std::istringstream lines(events());
    for (std::string line; std::getline(lines, line);) {
      if (line.find("\"event\":\"fault\"") != std::string::npos &&
          line.find("\"what\":\"radio_link\"") != std::string::npos)
        ++quiet_spells;
    }
  }
  std::printf("soak radio outages: %d injected, %d quiet spells logged\n", outages, quiet_spells);
  if (radio) {
    EXPECT_EQ(quiet_spells, outages) << "a radio outage went unnoticed, or a good link alarmed";
  }
  if (radio) {
    std::printf("soak radio: %s\n", m["radio"].dump().c_str());
    // The person's interventions (their planner's peak allocations are the simulator's).
    std::printf("soak interventions (start-end s):");
    for (const SimIntervention& iv : run_->base_station()->interventions())
      std::printf(" %.0f-%.0f", iv.start_s, iv.end_s);
    std::printf("\n");
    EXPECT_EQ(m["radio"]["robot_driver"]["resets"].get<int>(), 0);
    EXPECT_EQ(m["radio"]["base_driver"]["resets"].get<int>(), 0);
  }
  // Memory: the largest resident set of the first 10 minutes against that of the last 10
  // (a tenth of the run each for a soak shorter than 20 minutes: warm-up dominates those).
  const double window_s = duration_s >= 1200.0 ? 600.0 : 0.1 * duration_s;
  const double end_s = run_->time_s();
  long rss_first = 0;
  long rss_last = 0;
  for (const MemorySample& s : memory) {
    if (s.t_s <= window_s) rss_first = std::max(rss_first, s.rss_kb);
    if (s.t_s >= end_s - window_s) rss_last = std::max(rss_last, s.rss_kb);
    std::printf(
        "soak memory t %.0f s: rss %ld kB, heap %ld kB, arenas %d: %ld kB held, %ld kB free; "
        "threads %ld, trajectory %zu, stack %zu, log %zu kB, explored %.0f m^2, then %s\n",
        s.t_s, s.rss_kb, s.heap_kb, s.allocator.arenas, s.allocator.system_kb, s.allocator.free_kb,
        s.threads, s.trajectory, s.coverage_stack, s.log_kb, s.explored_m2, s.next_fault);
  }
  std::printf("soak rss: first %.0f s max %ld kB, last %.0f s max %ld kB (%+.1f %%)\n", window_s,
              rss_first, window_s, rss_last,
              rss_first > 0 ? 100.0 * (static_cast<double>(rss_last) / rss_first - 1.0) : 0.0);
  if (rss_first > 0 && duration_s >= 1800.0) {
    // Memory growth under 10 % over a long soak (a short one is dominated by warm-up).
    EXPECT_LT(static_cast<double>(rss_last), 1.1 * static_cast<double>(rss_first));
  }
}

}  // namespace
}  // namespace rb5::robot
