// The names of the phases of a step, as plans, messages and summary.json print them.
#include "flumen/component.hpp"

namespace flumen {

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::boundary_motion:
      return "boundary_motion";
    case Phase::state:
      return "state";
    case Phase::rates:
      return "rates";
    case Phase::coupling:
      return "coupling";
    case Phase::post_step:
      return "post_step";
    case Phase::observe:
      return "observe";
  }
  return "?";
}

}  // namespace flumen
