// What a robot has sent of its map (docs/station.md, "The live map"): the tiles of its explored
// grid by place and cell size (a newer tile replaces the one it updates; Wi-Fi's fine tiles and
// LoRa's coarse summary tiles live side by side) and its latest path preview. Each stored tile
// carries the station's update number, so the web side pushes only what changed. Pure data.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <tuple>

#include "radio/messages.hpp"

namespace rb5::station {

class RobotMap {
 public:
  /// `max_tiles`: a robot's map is at most this many tiles (16384 tiles of 10 cm cells are
  /// 4200 m^2 of explored ground, about 5 MB here); then tiles at new places are dropped.
  explicit RobotMap(std::size_t max_tiles = 16384) : max_tiles_(max_tiles) {}

  /// Stores `tile` as update `seq`. False when the map is full and the tile's place is new.
  bool add(const radio::MapTile& tile, std::uint64_t seq);
  /// Tiles stored as update `from` or later, as {x, y, cell_m, cells}: `cells` is 256
  /// characters row by row from the corner, '0' unknown, '1' free, '2' occupied.
  nlohmann::json tiles_since(std::uint64_t from) const;
  std::size_t size() const { return tiles_.size(); }
  /// The free ground in the tiles of the finest cell size stored [m^2] (a robot sends one size;
  /// nullopt before its first tile): the explored area as the map shows it, next to the robot's
  /// coverage estimate (docs/station.md, "Coverage: two measures").
  std::optional<double> free_area_m2() const;
  std::size_t dropped() const { return dropped_; }

  void set_path(const radio::PathPreview& path) { path_ = path; }
  /// The path preview as [[x, y], ...] (empty before the first).
  nlohmann::json path_json() const;

 private:
  struct Stored {
    radio::MapTile tile;
    std::uint64_t seq = 0;
  };
  using Key = std::tuple<long, long, int>;  ///< corner in 2 cm steps, cell size
  std::size_t max_tiles_;
  std::map<Key, Stored> tiles_;
  std::size_t dropped_ = 0;
  std::optional<radio::PathPreview> path_;
};

/// One tile as the page gets it.
nlohmann::json tile_json(const radio::MapTile& tile);

}  // namespace rb5::station
