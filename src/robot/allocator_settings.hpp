// The robot process's allocator settings. glibc's malloc raises its mmap threshold to the size
// of each large block freed (up to 32 MB), so after the first large temporary (a planner's
// grid, the simulated person's path search) every later one is carved out of the heap, and its
// pages stay resident once freed: the resident set then grows with each new peak, not with what
// is in use (the 2-hour soak: +16 % resident, +5.5 % in use, on hallway-tunnel; docs/robot.md).
// A fixed threshold keeps large blocks mmapped, so they go back to the system when freed.
#pragma once

#include <cstddef>

namespace rb5::robot {

/// The mmap threshold's range (besides 0): a page .. glibc's upper bound for it.
constexpr std::size_t kMinMmapThresholdBytes = 4096;
constexpr std::size_t kMaxMmapThresholdBytes = std::size_t{32} << 20;

/// Throws std::invalid_argument naming `name` unless `mmap_threshold_bytes` is 0 or in
/// [kMinMmapThresholdBytes, kMaxMmapThresholdBytes].
void check_mmap_threshold(std::size_t mmap_threshold_bytes, const char* name);

/// Blocks of at least `mmap_threshold_bytes` are mapped on their own and unmapped when freed
/// (glibc: mallopt(M_MMAP_THRESHOLD), which also stops the threshold's growth). 0 leaves the
/// allocator as it is. Range: 0 or [kMinMmapThresholdBytes, kMaxMmapThresholdBytes]; throws
/// std::invalid_argument outside it. A no-op (true) where the allocator has no such setting (not
/// glibc, or a sanitizer's). Returns false if the allocator refused the setting.
bool set_mmap_threshold(std::size_t mmap_threshold_bytes);

}  // namespace rb5::robot
