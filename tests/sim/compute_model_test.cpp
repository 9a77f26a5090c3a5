// When planning steps happen: the rate, the latency, skipped steps while running or busy.
#include "sim/compute_model.hpp"

#include <gtest/gtest.h>

namespace rb5::sim {
namespace {

TEST(ComputeModel, LatencyAndSkippedStepsWhileRunning) {
  ComputeModelConfig config;
  config.planning_rate_hz = 2.0;
  config.latency_mean_s = 0.8;  // longer than the 0.5 s period: every other step is skipped
  config.latency_jitter_s = 0.0;
  config.busy_probability = 0.0;
  ComputeModel model(config, 1);
  EXPECT_DOUBLE_EQ(model.period_s(), 0.5);
  ASSERT_TRUE(model.start_step(0.0));
  EXPECT_DOUBLE_EQ(model.ready_at_s(), 0.8);
  EXPECT_FALSE(model.start_step(0.5));  // still computing
  model.finish_step();
  EXPECT_TRUE(model.start_step(1.0));
  EXPECT_EQ(model.skipped_steps(), 1);
  EXPECT_EQ(model.started_steps(), 2);
}

TEST(ComputeModel, BusyPeriodsSkipSteps) {
  ComputeModelConfig config;
  config.planning_rate_hz = 10.0;
  config.latency_mean_s = 0.0;
  config.latency_jitter_s = 0.0;
  config.busy_probability = 0.1;
  config.busy_mean_s = 1.0;
  ComputeModel model(config, 3);
  for (int k = 0; k < 10000; ++k) {
    if (model.start_step(k * 0.1)) model.finish_step();
  }
  // About 10 % of the steps start a busy period of ~1 s (10 steps): most steps are skipped then.
  const double skipped = static_cast<double>(model.skipped_steps()) / 10000.0;
  EXPECT_GT(skipped, 0.3);
  EXPECT_LT(skipped, 0.8);
  EXPECT_THROW(ComputeModel(ComputeModelConfig{.planning_rate_hz = 20.0}, 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace rb5::sim
