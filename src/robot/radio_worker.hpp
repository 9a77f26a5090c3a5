// The radio worker moved to src/radio (radio/radio_worker.hpp), next to the driver whose clock
// holds it hands over; this name stays for the robot's code.
#pragma once

#include "radio/radio_worker.hpp"

namespace rb5::robot {
using radio::RadioWorker;
using radio::RadioWorkerStats;
}  // namespace rb5::robot
