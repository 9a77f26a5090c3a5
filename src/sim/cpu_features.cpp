#include "sim/cpu_features.hpp"

namespace rb5::sim {

bool avx2_available() {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool available = __builtin_cpu_supports("avx2");
  return available;
#else
  return false;
#endif
}

bool avx512_available() {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool available =
      __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
  return available;
#else
  return false;
#endif
}

}  // namespace rb5::sim
