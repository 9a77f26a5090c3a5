// Where the shipped worlds are: `rb5 explore` without --world runs worlds/hallway-loop.yaml.
#pragma once

#include <string>
#include <vector>

namespace rb5::sim {

/// The folders searched for the shipped worlds, in order: $RB5_WORLDS_DIR, <exe dir>/worlds,
/// <exe dir>/../worlds, <exe dir>/../share/rb5/worlds, and the source checkout's worlds/.
std::vector<std::string> world_search_dirs();

/// Resolves a --world argument: an existing path as given; otherwise a shipped world's name
/// ("hallway-tunnel" or "hallway-tunnel.yaml") in the search folders. Throws std::runtime_error
/// listing where it looked.
std::string resolve_world_path(const std::string& world);

}  // namespace rb5::sim
