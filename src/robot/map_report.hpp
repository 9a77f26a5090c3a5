// What the robot tells the base station of its map (docs/station.md, "The live map"): tiles of
// 16 x 16 cells of the explored grid P (radio::MapTile), changed ones first and every tile again
// after `refresh_s` (a page opened late still gets the whole map), at most one per
// `tile_interval_s`; and the path it follows now (radio::PathPreview) at most every
// `path_interval_s`. Over Wi-Fi the tiles have the grid's own cells; over LoRa they are a coarse
// explored-area summary (2 m cells, one tile every 30 s). Pure: the caller passes the grid, the
// path and the time, and sends what comes back when the link has room.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/geometry.hpp"
#include "explorer/explored_grid.hpp"
#include "radio/messages.hpp"

namespace rb5::robot {

struct MapReportConfig {
  /// Tile cell side [cm], 1..255. 10: the explorer's grid over Wi-Fi; 200 over LoRa.
  int cell_cm = 10;
  /// At most one tile per this long [s], 0.01..3600. 0.05 over Wi-Fi (81-byte frames: 1.6 kB/s);
  /// 30 over LoRa (a 77-byte frame of 133 ms at SF7/125: 0.44 % of the air).
  double tile_interval_s = 0.05;
  /// An unchanged tile is sent again after this long [s], 1..86400.
  double refresh_s = 30.0;
  /// The path preview at most this often [s], 0.05..3600 (LoRa: never, see docs).
  double path_interval_s = 0.5;
  /// Tiles examined per call, 1..4096: bounds one call's work (each is 256 cells, more when its
  /// cells are coarser than the grid's).
  int tiles_examined_per_call = 64;
};
/// Empty when usable, else what is out of range.
std::string validate(const MapReportConfig& config);

/// Over Wi-Fi (UDP): the grid's own 10 cm cells, 20 tiles/s at most, the path twice a second
/// (the MapReportConfig defaults; docs/station.md "The live map").
MapReportConfig wifi_map_report();
/// Over LoRa: the coarse explored-area summary, 2 m cells, one tile and one path preview every
/// 30 s at most (at SF7/125: 138.5 + 87.3 ms on air per 30 s, 0.75 % of the channel).
MapReportConfig lora_map_report();

/// The tile of `grid` with corner (origin_x_m, origin_y_m) and `cell_cm` cells. A tile cell
/// coarser than the grid's is occupied when more of its seen grid cells are occupied than free,
/// free when any is seen, else unknown.
radio::MapTile summarise_tile(const ExploredGrid& grid, double origin_x_m, double origin_y_m,
                              int cell_cm);

/// Up to 8 points of `path_map` from its start, evenly spaced along it.
radio::PathPreview preview_of(const std::vector<Vec2>& path_map);

class MapReporter {
 public:
  /// Throws std::invalid_argument naming the key when the configuration is out of range.
  explicit MapReporter(MapReportConfig config);

  /// The next map message due at `now_s`, or nullopt: the path preview when due, else a tile
  /// (tiles are aligned on the map frame's origin, so they keep their place as the grid grows).
  std::optional<radio::Message> next(const ExploredGrid& grid, const std::vector<Vec2>& path_map,
                                     double now_s);
  /// The message next() just returned at `now_s` did not go on air (the link refused it: duty
  /// cycle, dwell limit): forget it was sent, so that it is due again after at most
  /// kRetryS (not at once: a link that keeps refusing must not make every step scan tiles).
  /// Only the last message is remembered; a second call does nothing.
  void not_sent(double now_s);
  static constexpr double kRetryS = 1.0;
  std::size_t tiles_sent() const { return tiles_sent_; }

 private:
  struct Sent {
    radio::MapTile tile;
    double at_s = 0.0;
  };
  std::optional<radio::MapTile> next_tile(const ExploredGrid& grid, double now_s);

  MapReportConfig config_;
  std::map<std::pair<int, int>, Sent> sent_;  ///< by tile index (x, y)
  long cursor_ = 0;                           ///< where the round-robin scan goes on
  double next_tile_s_ = -1e300;
  double next_path_s_ = -1e300;
  std::optional<radio::PathPreview> last_path_;
  std::size_t tiles_sent_ = 0;
  /// What next() changed last, for not_sent().
  struct Undo {
    bool path = false;  ///< the path preview (else a tile)
    std::optional<radio::PathPreview> last_path;
    std::pair<int, int> key;
    std::optional<Sent> tile;  ///< the tile's entry before (none: it was never sent)
  };
  std::optional<Undo> undo_;
};

}  // namespace rb5::robot
