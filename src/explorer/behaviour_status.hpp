// The outcome of one step of a behaviour (as nav2's behaviours report it): still running, done
// as meant, or given up. Only Explorer::update() turns an outcome into a state change.
#pragma once

namespace rb5 {

enum class BehaviourStatus { kRunning, kSucceeded, kFailed };
const char* to_string(BehaviourStatus status);

}  // namespace rb5
