// What a finished (or stopped) run tells its user: the time report and summary.json.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "flumen/simulation.hpp"
#include "flumen/types.hpp"

namespace flumen {

// The facts of a run that summary.json records besides its RunSummary.
struct RunDescription {
  std::string scene_file, scene_name;
  int dimension = 2;
  std::vector<std::pair<std::string, std::string>> components;  // name, library
  std::vector<std::string> libraries;
  SceneConstants constants;
  double sound_speed = 0;
};

// Logs the phase times and the costliest three stages (info) and every stage (debug).
void log_run_times(const RunSummary& summary);

// Writes `path` (summary.json): status, particles, steps, times, conservation figures,
// state hash, constants, stage and phase times, component figures.
void write_summary_json(const std::string& path, const RunSummary& summary,
                        const RunDescription& run);

// Peak resident memory of this process (MiB).
double peak_memory_mib();

}  // namespace flumen
