// `flumen study`: runs a grid of scene variants and tabulates accuracy against cost.
#pragma once

#include <string>
#include <vector>

namespace flumen {

struct StudyOptions {
  std::string study_file;
  int jobs = 0;                           // concurrent runs; 0: the study's parallel_runs
  bool plots = true;                      // call the plotting script after the table
  std::vector<std::string> plugin_paths;  // --plugin-path, for the checks and each run
};

// Checks every point's scene and the metrics first (the first error in full, naming the
// point); then runs every point that has no finished result of its scene as it is now
// (a run is keyed by the hash of its resolved scene: a changed point runs again), resumes
// runs that were stopped, and writes study.csv, study.md and the plots into the study's
// output folder. SIGINT or SIGTERM stops the runs (each with a checkpoint) and returns
// 128 + the signal; the next call continues them. Returns the exit code.
int run_study(const StudyOptions& options);

}  // namespace flumen
