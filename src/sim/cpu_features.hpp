// Which optional instruction sets this CPU has, for the simulator's hot loops that come in a
// portable build and an AVX2 (and AVX-512) build of the same source (same IEEE operations, same
// results).
#pragma once

namespace rb5::sim {

/// True on x86-64 CPUs with AVX2 (checked once); false elsewhere.
bool avx2_available();
/// True on x86-64 CPUs (and an OS) with AVX-512 F, DQ, VL and BW (checked once); false elsewhere.
bool avx512_available();

}  // namespace rb5::sim
