// The order of a step's stages: from the fields each stage declares, within each phase.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "flumen/component.hpp"

namespace flumen {

// What the planner knows of a stage: its declaration, not its code.
struct StageDeclaration {
  std::string name, component;
  Phase phase = Phase::rates;
  std::vector<std::string> reads, writes, accumulates;
};

// Whether two field names overlap: "x@g" overlaps "x" and "x@g"; "x" overlaps every
// "x@..."; "x@f" and "x@w" are disjoint (a field qualified by particle kind).
bool fields_overlap(const std::string& a, const std::string& b);

// The execution order of `stages`, as indices: by phase, and within a phase, for each
// field, plain writers first, then stages that update it (read and write it) or
// accumulate into it, then plain readers; among stages free to go, the one declared
// first. Throws InputError (a message without file) when a stage reads a field for
// which `field_exists` is false, when two plain writers of overlapping fields share a
// phase, or when the stages of a phase depend on each other in a cycle.
std::vector<std::size_t> plan_stage_order(
    const std::vector<StageDeclaration>& stages,
    const std::function<bool(const std::string& field)>& field_exists);

}  // namespace flumen
