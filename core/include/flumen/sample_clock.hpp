// When a probe samples: at t = 0 and then every `interval` of simulated time.
#pragma once

#include <string>

#include "flumen/component_state.hpp"

namespace flumen {

// Decides when a probe samples: at t = 0 and then every `interval` of simulated time
// (a sample is due at the first step at or after each multiple of the interval);
// interval 0 (or less) samples at every step.
struct SampleClock {
  double interval = 0, next = 0;
  bool due(double t) {
    if (!(interval > 0)) return true;  // every step; the loop below would never end
    if (t < next * (1 - 1e-9)) return false;
    next += interval;
    while (next <= t) next += interval;
    return true;
  }
  // The clock in a checkpoint (Component::save_state): only `next` changes.
  void save(ComponentState& state, const std::string& key) const { state.put(key, next); }
  void restore(const ComponentState& state, const std::string& key) { next = state.number(key); }
};

}  // namespace flumen
