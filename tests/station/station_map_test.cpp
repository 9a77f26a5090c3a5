// The live map (docs/station.md, "The live map"): the robot's explored grid and path reach the
// station's RobotMap over a real RobotLink / BaseLink pair in simulated time, tile for tile;
// the coarse summary's cells; the messages' codec; and the page messages the station pushes.
#include <gtest/gtest.h>

#include <optional>

#include "../radio/test_support.hpp"
#include "radio/airtime.hpp"
#include "radio/frame.hpp"
#include "radio/robot_link.hpp"
#include "robot/map_report.hpp"
#include "station/station.hpp"

namespace rb5::station {
namespace {

using robot::MapReportConfig;
using robot::MapReporter;

// One step of a lossless link between the robot and the station: the robot's frame (if any)
// reaches the station and its reply comes back, the station's next frame reaches the robot and
// its reply goes back, then both ends run their timers.
template <typename Frame>
void exchange(radio::RobotLink& robot, Station& station, const std::optional<Frame>& frame,
              double t) {
  if (frame) {
    auto in = station.on_frame(0, {*frame, {}, {}}, t);
    if (in.reply) robot.on_frame(*in.reply, t);
  }
  if (auto up = station.next_frame(0, t)) {
    auto in = robot.on_frame(*up, t);
    if (in.reply) station.on_frame(0, {*in.reply, {}, {}}, t);
  }
  robot.update(t);
  station.tick(t);
}

/// An 8 m grid of 10 cm cells around (1, 1): a free room 3 x 2 m with an occupied wall.
ExploredGrid room_grid() {
  ExploredGrid grid(Vec2(1.0, 1.0), 8.0, 0.1);
  for (int ix = 10; ix < 40; ++ix)
    for (int iy = 20; iy < 40; ++iy) grid.set_cell({ix, iy}, CellState::kFree);
  for (int iy = 20; iy < 40; ++iy) grid.set_cell({40, iy}, CellState::kOccupied);
  return grid;
}

TEST(MapMessages, TileAndPathSurviveTheCodec) {
  radio::MapTile tile;
  tile.origin_x_m = -3.2;
  tile.origin_y_m = 1.6;
  tile.cell_cm = 200;
  for (std::size_t i = 0; i < tile.cells.size(); ++i)
    tile.cells[i] = static_cast<radio::MapCell>(i % 3);
  const auto decoded =
      radio::decode_payload(radio::MessageType::map_tile, radio::encode_payload(tile));
  ASSERT_TRUE(decoded.message) << decoded.error;
  EXPECT_EQ(std::get<radio::MapTile>(*decoded.message), tile);
  radio::PathPreview path;
  path.count = 3;
  path.points[0] = {1.0, 2.0};
  path.points[1] = {1.5, 2.5};
  path.points[2] = {-600.0, 654.0};
  const auto p =
      radio::decode_payload(radio::MessageType::path_preview, radio::encode_payload(path));
  ASSERT_TRUE(p.message) << p.error;
  EXPECT_EQ(std::get<radio::PathPreview>(*p.message), path);
  // Bad payloads are refused naming what is wrong.
  auto bytes = radio::encode_payload(tile);
  bytes[5] = 0xFF;  // cells 0..3 = 3 (reserved)
  EXPECT_NE(radio::decode_payload(radio::MessageType::map_tile, bytes).error.find("reserved"),
            std::string::npos);
  bytes = radio::encode_payload(path);
  bytes[0] = 9;
  EXPECT_NE(radio::decode_payload(radio::MessageType::path_preview, bytes).error.find("above 8"),
            std::string::npos);
  // Frame sizes: 77 bytes on LoRa (4-byte MIC), 41 for the path.
  EXPECT_EQ(radio::frame_size(radio::MessageType::map_tile, radio::kLoraMicBytes), 77u);
  EXPECT_EQ(radio::frame_size(radio::MessageType::path_preview, radio::kLoraMicBytes), 41u);
}

TEST(MapReport, CoarseCellsSummariseTheGridCellsTheyCover) {
  const ExploredGrid grid = room_grid();  // origin (-3, -3): the room is x -2..1, y -1..1
  // 1 m cells: the tile at (-4, -4) covers the grid; the room's cells are free.
  const radio::MapTile t = robot::summarise_tile(grid, -4.0, -4.0, 100);
  auto cell = [&](int col, int row) { return t.cells[static_cast<std::size_t>(row * 16 + col)]; };
  EXPECT_EQ(cell(2, 3), radio::MapCell::free);     // x -2..-1, y -1..0: inside the room
  EXPECT_EQ(cell(0, 0), radio::MapCell::unknown);  // outside the grid
  EXPECT_EQ(cell(2, 1), radio::MapCell::unknown);  // in the grid, never seen
  // 10 cm cells (the grid's own): the wall at x 1.0..1.1 is occupied.
  const radio::MapTile fine = robot::summarise_tile(grid, 0.0, -1.0, 10);
  EXPECT_EQ(fine.cells[static_cast<std::size_t>(5 * 16 + 10)], radio::MapCell::occupied);
  EXPECT_EQ(fine.cells[static_cast<std::size_t>(5 * 16 + 9)], radio::MapCell::free);
  EXPECT_EQ(fine.cells[static_cast<std::size_t>(5 * 16 + 11)], radio::MapCell::unknown);
  EXPECT_THROW(MapReporter(MapReportConfig{.cell_cm = 0}), std::invalid_argument);
  EXPECT_THROW(MapReporter(MapReportConfig{.tile_interval_s = 0.0}), std::invalid_argument);
}

TEST(MapReport, TheGridAndPathReachTheStationTileForTile) {
  StationCoreConfig core;
  core.robots.push_back({1, radio::testing::test_key()});
  core.timing = {0.05, 0.1};
  Station station(core, nullptr);
  radio::RobotLinkConfig link_config;
  link_config.robot_id = 1;
  radio::RobotLink robot(radio::testing::test_key(), link_config);
  ExploredGrid grid = room_grid();
  MapReporter reporter(MapReportConfig{});  // Wi-Fi: 10 cm cells, 20 tiles/s
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(0.5, 0.1), Vec2(1.0, 0.3)};
  int map_frames = 0;
  const auto run = [&](double from_s, double until_s) {
    for (double t = from_s; t < until_s; t += 0.01) {
      auto frame = robot.next_frame(t, radio::Telemetry{});
      if (!frame && robot.has_session()) {
        if (auto m = reporter.next(grid, path, t)) frame = robot.map_frame(t, *m);
        if (frame) ++map_frames;
      }
      exchange(robot, station, frame, t);
    }
  };
  run(0.0, 10.0);
  ASSERT_TRUE(robot.has_session());
  EXPECT_GT(map_frames, 0);
  // Every tile with something seen is at the station, equal to the grid's; none more.
  std::uint64_t next = 0;
  const auto updates = station.map_updates(0, &next);
  std::size_t tiles = 0;
  for (const auto& u : updates) {
    EXPECT_EQ(u["type"], "map_tiles");
    EXPECT_EQ(u["robot"], 1);
    for (const auto& t : u["tiles"]) {
      ++tiles;
      const radio::MapTile expected = robot::summarise_tile(grid, t["x"], t["y"], 10);
      EXPECT_EQ(t["cells"], tile_json(expected)["cells"]) << t["x"] << "," << t["y"];
    }
  }
  // The room (x -2..1.1, y -1..1) on the 1.6 m lattice: x tiles -2..0, y tiles -1..0.
  EXPECT_EQ(tiles, 6u);
  EXPECT_EQ(station.map(0).size(), 6u);
  const auto state = station.state(10.0)["robots"][0];
  ASSERT_EQ(state["path"].size(), 3u);
  EXPECT_NEAR(state["path"][2][0].get<double>(), 1.0, 0.011);
  EXPECT_NEAR(state["path"][2][1].get<double>(), 0.3, 0.011);
  // Only what changed is news: a new cell seen changes one tile, and only it is pushed again.
  EXPECT_TRUE(station.map_updates(next, nullptr).empty());
  grid.set_cell({60, 60}, CellState::kFree);  // (3.05, 3.05): a new tile
  run(10.0, 14.0);
  const auto news = station.map_updates(next, &next);
  ASSERT_EQ(news.size(), 1u);
  ASSERT_EQ(news[0]["tiles"].size(), 1u);
  EXPECT_NEAR(news[0]["tiles"][0]["x"].get<double>(), 1.6, 1e-9);
  EXPECT_NEAR(news[0]["tiles"][0]["y"].get<double>(), 1.6, 1e-9);
  EXPECT_EQ(station.map(0).size(), 7u);
}

// A message the link refused (the air taken) is not lost: it comes again after the retry
// interval, the same tile, and counts once.
TEST(MapReport, AMessageTheLinkRefusedComesAgain) {
  const ExploredGrid grid = room_grid();
  MapReporter reporter(robot::lora_map_report());  // a tile and a path every 30 s at most
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(1, 0)};
  const auto is_path = [](const std::optional<radio::Message>& m) {
    return m && std::holds_alternative<radio::PathPreview>(*m);
  };
  const auto is_tile = [](const std::optional<radio::Message>& m) {
    return m && std::holds_alternative<radio::MapTile>(*m);
  };
  EXPECT_TRUE(is_path(reporter.next(grid, path, 0.0)));
  reporter.not_sent(0.0);
  // The path is due again after kRetryS, not at once; a tile may go meanwhile.
  const auto tile = reporter.next(grid, path, 0.5);
  ASSERT_TRUE(is_tile(tile));
  EXPECT_EQ(reporter.tiles_sent(), 1u);
  reporter.not_sent(0.5);
  EXPECT_EQ(reporter.tiles_sent(), 0u);
  EXPECT_TRUE(is_path(reporter.next(grid, path, MapReporter::kRetryS)));
  EXPECT_FALSE(reporter.next(grid, path, 0.5 + 0.5 * MapReporter::kRetryS));
  const auto again = reporter.next(grid, path, 0.5 + MapReporter::kRetryS);
  ASSERT_TRUE(is_tile(again));
  EXPECT_EQ(std::get<radio::MapTile>(*again), std::get<radio::MapTile>(*tile));
  EXPECT_EQ(reporter.tiles_sent(), 1u);
  // Sent: the next tile and path wait their whole interval (30 s on LoRa).
  EXPECT_FALSE(reporter.next(grid, path, 20.0));
  EXPECT_TRUE(is_tile(reporter.next(grid, path, 0.5 + MapReporter::kRetryS + 30.0)));
}

// The LoRa summary over a RobotLink on the air (SF7/125, US915 dwell limit) in simulated time:
// every tile with something seen reaches the station within its budget (one tile and one path
// every 30 s), and map frames take under 1 % of the channel; telemetry and the link's own
// frames go first.
TEST(MapReport, TheLoraSummaryReachesTheStationWithinItsAirtime) {
  const radio::LoraAirtime lora{radio::LoraParams{}, radio::TxPolicy{}};
  StationCoreConfig core;
  core.robots.push_back({1, radio::testing::test_key()});
  core.timing = radio::lora_link_timing(lora.params, lora.policy);
  core.lora = lora;
  Station station(core, nullptr);
  radio::RobotLinkConfig link_config;
  link_config.robot_id = 1;
  link_config.lora = lora;
  radio::RobotLink robot(radio::testing::test_key(), link_config);
  // 64 x 40 m seen (free, a wall on one side): 2 x 2 tiles of 32 m (2 m cells) from (0, 0).
  // (Cells of 0.5 m keep the test fast; the summary's rule is the same as for 10 cm.)
  ExploredGrid grid(Vec2(32.0, 20.0), 70.0, 0.5);
  for (int ix = 0; ix < 128; ++ix)
    for (int iy = 0; iy < 80; ++iy) {
      const auto i = grid.index_of(Vec2(0.25 + 0.5 * ix, 0.25 + 0.5 * iy));
      if (i) grid.set_cell(*i, iy == 0 ? CellState::kOccupied : CellState::kFree);
    }
  MapReporter reporter(robot::lora_map_report());
  const std::vector<Vec2> path = {Vec2(1, 1), Vec2(3, 2)};
  double map_airtime_ms = 0.0;
  int refused = 0;
  constexpr double kEndS = 130.0;  // the join, then 4 tiles 30 s apart
  for (double t = 0.0; t < kEndS; t += 0.02) {
    auto frame = robot.next_frame(t, radio::Telemetry{});
    if (!frame && robot.has_session()) {
      if (auto m = reporter.next(grid, path, t)) {
        frame = robot.map_frame(t, *m);
        if (frame) {
          map_airtime_ms += radio::airtime_ms(lora.params, frame->size());
        } else {
          ++refused;
          reporter.not_sent(t);
        }
      }
    }
    exchange(robot, station, frame, t);
  }
  ASSERT_TRUE(robot.has_session());
  // 4 tiles at one per 30 s: all there, each as the robot summarised it.
  EXPECT_EQ(station.map(0).size(), 4u);
  std::uint64_t next = 0;
  for (const auto& u : station.map_updates(0, &next))
    for (const auto& t : u["tiles"]) {
      EXPECT_DOUBLE_EQ(t["cell_m"].get<double>(), 2.0);
      EXPECT_EQ(t["cells"], tile_json(robot::summarise_tile(grid, t["x"], t["y"], 200))["cells"]);
    }
  EXPECT_EQ(station.state(kEndS)["robots"][0]["path"].size(), 2u);
  EXPECT_GT(map_airtime_ms, 0.0);
  EXPECT_LT(map_airtime_ms / (kEndS * 1000.0), 0.01) << map_airtime_ms << " ms of map frames";
  std::printf(
      "LoRa summary SF7/125: %.1f ms of map frames in %.0f s (%.2f %% of the air), %d "
      "refused and sent again\n",
      map_airtime_ms, kEndS, 100.0 * map_airtime_ms / (kEndS * 1000.0), refused);
}

TEST(MapReport, TheStationsMapIsBounded) {
  RobotMap map(4);
  radio::MapTile t;
  for (int i = 0; i < 10; ++i) {
    t.origin_x_m = 1.6 * i;
    map.add(t, static_cast<std::uint64_t>(i));
  }
  EXPECT_EQ(map.size(), 4u);
  EXPECT_EQ(map.dropped(), 6u);
  t.origin_x_m = 0.0;
  t.cells[0] = radio::MapCell::free;
  EXPECT_TRUE(map.add(t, 20));  // an update of a stored place is always taken
  EXPECT_EQ(map.tiles_since(20).size(), 1u);
}

}  // namespace
}  // namespace rb5::station
