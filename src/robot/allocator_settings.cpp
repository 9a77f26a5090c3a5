#include "robot/allocator_settings.hpp"

#include <stdexcept>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace rb5::robot {

void check_mmap_threshold(std::size_t mmap_threshold_bytes, const char* name) {
  if (mmap_threshold_bytes == 0) return;
  if (mmap_threshold_bytes < kMinMmapThresholdBytes ||
      mmap_threshold_bytes > kMaxMmapThresholdBytes) {
    throw std::invalid_argument(std::string(name) + " " + std::to_string(mmap_threshold_bytes) +
                                " is neither 0 nor in [" + std::to_string(kMinMmapThresholdBytes) +
                                ", " + std::to_string(kMaxMmapThresholdBytes) + "]");
  }
}

bool set_mmap_threshold(std::size_t mmap_threshold_bytes) {
  check_mmap_threshold(mmap_threshold_bytes, "mmap_threshold_bytes");
  if (mmap_threshold_bytes == 0) return true;
#if defined(__GLIBC__)
  return ::mallopt(M_MMAP_THRESHOLD, static_cast<int>(mmap_threshold_bytes)) == 1;
#else
  return true;
#endif
}

}  // namespace rb5::robot
