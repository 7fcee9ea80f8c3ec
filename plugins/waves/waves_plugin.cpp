// The wave flume: piston and flap wavemakers, velocity damping zones and wave gauges.
#include "waves.hpp"

FLUMEN_PLUGIN(flumen_waves, registry) {
  flumen::waves::register_piston(registry);
  flumen::waves::register_flap(registry);
  flumen::waves::register_damping_zone(registry);
  flumen::waves::register_wave_gauge(registry);
}
