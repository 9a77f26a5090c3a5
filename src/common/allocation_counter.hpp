// Counts heap allocations in test and benchmark programs, to check that the per-frame and
// per-tick paths allocate nothing in steady state. Linking rb5::allocation_counter into a program
// replaces every form of the global operator new/delete (plain, array, aligned) with a counting
// one; never link it into the rb5 libraries or the rb5 program.
#pragma once

#include <cstdint>

namespace rb5 {

/// Calls of any global operator new since the program started.
std::int64_t allocation_count();

}  // namespace rb5
