// Must not compile: a stage declares a write of the core's kind column.
#include <flumen/registry.hpp>

namespace {
void declare(flumen::StageBuilder<2>& stage) {
  stage.writes(flumen::field::kind);
}
}  // namespace
void (*keep)(flumen::StageBuilder<2>&) = declare;
