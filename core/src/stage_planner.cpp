// The stage planner: a topological order per phase of the declared field dependencies.
#include "stage_planner.hpp"

#include <algorithm>

#include "flumen/error.hpp"

namespace flumen {

bool fields_overlap(const std::string& a, const std::string& b) {
  const auto pa = a.find('@'), pb = b.find('@');
  if (a.substr(0, pa) != b.substr(0, pb)) return false;
  return pa == std::string::npos || pb == std::string::npos || a.substr(pa) == b.substr(pb);
}

namespace {

bool has(const std::vector<std::string>& v, const std::string& f) {
  return std::any_of(v.begin(), v.end(),
                     [&](const std::string& x) { return fields_overlap(x, f); });
}
bool plain_writer(const StageDeclaration& s, const std::string& f) {
  return has(s.writes, f) && !has(s.reads, f);
}
bool modifier(const StageDeclaration& s, const std::string& f) {
  return has(s.accumulates, f) || (has(s.writes, f) && has(s.reads, f));
}
bool plain_reader(const StageDeclaration& s, const std::string& f) {
  return has(s.reads, f) && !has(s.writes, f) && !has(s.accumulates, f);
}

// Must `a` run before `b` in their phase?
bool before(const StageDeclaration& a, const StageDeclaration& b) {
  auto fields = a.writes;
  fields.insert(fields.end(), a.accumulates.begin(), a.accumulates.end());
  for (const auto& f : fields) {
    if (plain_writer(a, f) && (modifier(b, f) || plain_reader(b, f))) return true;
    if (modifier(a, f) && plain_reader(b, f)) return true;
  }
  return false;
}

std::string who(const StageDeclaration& s) {
  return s.component + " (" + s.name + ")";
}

}  // namespace

std::vector<std::size_t> plan_stage_order(
    const std::vector<StageDeclaration>& stages,
    const std::function<bool(const std::string& field)>& field_exists) {
  for (const auto& s : stages)
    for (const auto& f : s.reads)
      if (!field_exists(f.substr(0, f.find('@'))))
        throw InputError("stage '" + s.name + "' of " + s.component + " reads field '" + f +
                         "' that no named component provides");
  std::vector<std::size_t> order;
  for (int ph = 0; ph < kPhaseCount; ++ph) {
    const auto phase = static_cast<Phase>(ph);
    std::vector<std::size_t> in;
    for (std::size_t k = 0; k < stages.size(); ++k)
      if (stages[k].phase == phase) in.push_back(k);
    for (std::size_t a = 0; a < in.size(); ++a)
      for (std::size_t b = 0; b < a; ++b)
        for (const auto& f : stages[in[a]].writes)
          if (plain_writer(stages[in[a]], f) && plain_writer(stages[in[b]], f))
            throw InputError("field '" + f + "' is written in phase " + to_string(phase) +
                             " by both " + who(stages[in[b]]) + " and " + who(stages[in[a]]));
    // Kahn's algorithm, taking the first declared stage among those free to go, so that
    // the order (and the summation order of accumulators) follows the scene.
    std::vector<bool> done(in.size(), false);
    for (std::size_t placed = 0; placed < in.size(); ++placed) {
      std::size_t pick = in.size();
      for (std::size_t a = 0; a < in.size() && pick == in.size(); ++a) {
        if (done[a]) continue;
        bool ready = true;
        for (std::size_t b = 0; b < in.size() && ready; ++b)
          if (!done[b] && b != a && before(stages[in[b]], stages[in[a]])) ready = false;
        if (ready) pick = a;
      }
      if (pick == in.size()) {
        std::string cycle;
        for (std::size_t a = 0; a < in.size(); ++a)
          if (!done[a]) cycle += (cycle.empty() ? "" : ", ") + who(stages[in[a]]);
        throw InputError(std::string("stages of phase ") + to_string(phase) +
                         " depend on each other in a cycle: " + cycle);
      }
      done[pick] = true;
      order.push_back(in[pick]);
    }
  }
  return order;
}

}  // namespace flumen
