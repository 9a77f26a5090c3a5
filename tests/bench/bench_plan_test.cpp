// The sweep: every combination in a fixed order, folder names, shards covering the plan once,
// and the command line's lists with their errors.
#include "bench/bench_plan.hpp"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

namespace rb5::bench {
namespace {

BenchGrid small_grid() {
  BenchGrid g;
  g.worlds = {{"mit_csail", "/m/mit.yaml"}, {"hallway-loop", "/w/loop.yaml"}};
  g.planners = {"rb5", "frontier", "gap"};
  g.rates_hz = {0.5, 2.0};
  g.seeds = {1, 2, 3};
  g.max_time_s = 600.0;
  return g;
}

TEST(BenchPlan, EveryCombinationOnceInWorldPlannerRateSeedOrder) {
  const std::vector<BenchRun> plan = make_plan(small_grid());
  ASSERT_EQ(plan.size(), 2u * 3u * 2u * 3u);
  EXPECT_EQ(run_folder_name(plan.front()), "mit_csail__rb5__0.5hz__s1");
  EXPECT_EQ(run_folder_name(plan[1]), "mit_csail__rb5__0.5hz__s2");
  EXPECT_EQ(run_folder_name(plan[3]), "mit_csail__rb5__2hz__s1");
  EXPECT_EQ(run_folder_name(plan.back()), "hallway-loop__gap__2hz__s3");
  std::set<std::string> names;
  for (const BenchRun& r : plan) {
    names.insert(run_folder_name(r));
    EXPECT_DOUBLE_EQ(r.max_time_s, 600.0);
  }
  EXPECT_EQ(names.size(), plan.size());
}

TEST(BenchPlan, FolderNameReplacesOddCharacters) {
  BenchRun r;
  r.world.label = "my map/1 (b)";
  r.planner = "gap";
  r.rate_hz = 10.0;
  r.seed = 7;
  EXPECT_EQ(run_folder_name(r), "my_map_1__b___gap__10hz__s7");
}

TEST(BenchPlan, ShardsCoverThePlanExactlyOnce) {
  const std::vector<BenchRun> plan = make_plan(small_grid());
  for (std::size_t n : {1u, 2u, 5u, 36u, 40u}) {
    std::multiset<std::string> all;
    for (std::size_t i = 1; i <= n; ++i) {
      for (const BenchRun& r : shard_of(plan, {i, n})) all.insert(run_folder_name(r));
    }
    ASSERT_EQ(all.size(), plan.size()) << n << " shards";
    for (const BenchRun& r : plan) EXPECT_EQ(all.count(run_folder_name(r)), 1u);
  }
  // Round robin: the first shard of two starts with the first run, the second with the second.
  EXPECT_EQ(run_folder_name(shard_of(plan, {2, 2}).front()), run_folder_name(plan[1]));
}

TEST(BenchPlan, ParsesShards) {
  EXPECT_EQ(parse_shard("2/3").index, 2u);
  EXPECT_EQ(parse_shard("2/3").count, 3u);
  for (const char* bad : {"0/2", "3/2", "1", "a/b", "1/2/3", "/2", "1/"}) {
    EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
  }
}

TEST(BenchPlan, ParsesSeedsRatesAndPlanners) {
  EXPECT_EQ(parse_seeds("1-3"), (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(parse_seeds("5,1-2,2"), (std::vector<std::uint64_t>{5, 1, 2}));
  EXPECT_EQ(parse_rates("0.5,1,2,10"), (std::vector<double>{0.5, 1.0, 2.0, 10.0}));
  EXPECT_EQ(parse_planners("gap,rb5"), (std::vector<std::string>{"gap", "rb5"}));
  for (const char* bad : {"", "3-1", "a", "1-", "1,,2", "-1"}) {
    EXPECT_THROW(parse_seeds(bad), std::invalid_argument) << bad;
  }
  EXPECT_THROW(parse_rates("2,x"), std::invalid_argument);
  EXPECT_THROW(parse_rates("2,"), std::invalid_argument);
  try {
    parse_planners("rb5,nav2");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'nav2'"), std::string::npos) << e.what();
  }
}

TEST(BenchPlan, RefusesBadGrids) {
  BenchGrid g = small_grid();
  g.rates_hz = {20.0};
  EXPECT_THROW(make_plan(g), std::invalid_argument);
  g = small_grid();
  g.worlds.push_back({"mit_csail", "/other/mit.yaml"});
  EXPECT_THROW(make_plan(g), std::invalid_argument);
  g = small_grid();
  g.seeds.clear();
  EXPECT_THROW(make_plan(g), std::invalid_argument);
  g = small_grid();
  g.planners = {"explore_lite"};
  EXPECT_THROW(make_plan(g), std::invalid_argument);
  g = small_grid();
  g.max_time_s = 0.0;
  EXPECT_THROW(make_plan(g), std::invalid_argument);
}

}  // namespace
}  // namespace rb5::bench
