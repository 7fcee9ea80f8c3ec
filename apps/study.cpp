// `flumen study STUDY.json`: a grid of scene variants run as child processes, resumable,
// with the metric of each against a reference, its wall time and memory; writes
// study.csv, study.md and (through tools/plot_study.py) the plots.
#include "study.hpp"

#include <fcntl.h>
#include <signal.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "flumen/error.hpp"
#include "flumen/plugin_catalog.hpp"
#include "flumen/simulation.hpp"
#include "study_model.hpp"

#include <cstring>

extern char** environ;

namespace flumen {
namespace {

using namespace study;

struct Run {
  const Point* point;
  int repetition;
  fs::path dir;
  bool resume = false;  // continue its checkpoint (a run that was stopped)
};

// The file in a run's folder that keys it to its point's resolved scene.
const char* kSceneKeyFile = "study_scene_hash.txt";

std::string hex(std::uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// A run of flumen in its own process group (a Ctrl-C at the terminal reaches only the
// study, which stops each run with one SIGTERM), its output in <run>.log.
pid_t spawn_run(const Study& s, const Run& r, const StudyOptions& o) {
  std::vector<std::string> args = {fs::read_symlink("/proc/self/exe").string()};
  if (r.resume) {
    args.insert(args.end(), {"resume", r.dir.string()});
  } else {
    args.insert(args.end(), {"run", s.scene.string(), "--out", r.dir.string()});
    for (const auto& set : s.sets) args.insert(args.end(), {"--set", set});
    for (const auto& set : r.point->sets) args.insert(args.end(), {"--set", set});
    for (const auto& p : o.plugin_paths) args.insert(args.end(), {"--plugin-path", p});
  }
  args.insert(args.end(), {"--threads", std::to_string(s.threads_per_run), "--log-level", "warn"});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = (r.dir.parent_path() / (r.dir.filename().string() + ".log")).string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(),
                                   O_WRONLY | O_CREAT | (r.resume ? O_APPEND : O_TRUNC), 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw InputError("cannot start " + args[0] + ": " + std::strerror(rc));
  return pid;
}

// Each point's scene as a run would resolve and validate it (the simulation is made, as
// `flumen plan` does, no step is taken), and each metric against what that scene writes:
// a probe_reference metric needs the probe and its column, a summary figure of a
// component (/component_figures/<component>/<name>) needs that figure. Returns the hash
// of each point's resolved scene; throws the first error in full, naming the point.
std::vector<std::uint64_t> check_points(const Study& s, const std::vector<Point>& points,
                                        const StudyOptions& o) {
  PluginCatalog catalog(plugin_search_path(o.plugin_paths));
  std::vector<std::uint64_t> hashes;
  for (const auto& p : points) {
    const std::string point = where(s, "/grid") + "point " + p.id + ": ";
    std::vector<std::string> sets = s.sets;
    sets.insert(sets.end(), p.sets.begin(), p.sets.end());
    Plan plan;
    try {
      const Scene scene = load_scene(s.scene.string(), sets);
      const std::string text = scene.root.dump();
      hashes.push_back(fnv1a(text.data(), text.size()));
      plan = Simulation::create(scene, catalog)->plan();
    } catch (const InputError& e) {
      throw InputError(point + e.what());
    }
    std::vector<const Metric*> metrics = {&s.metric};
    for (const auto& m : s.also_report) metrics.push_back(&m);
    for (const Metric* m : metrics) {
      if (m->type == "probe_reference") {
        const auto probe = std::find_if(plan.probes.begin(), plan.probes.end(),
                                        [&](const auto& q) { return q.first == m->probe; });
        std::string known;
        for (const auto& q : plan.probes) known += (known.empty() ? "" : ", ") + q.first;
        if (probe == plan.probes.end())
          throw InputError(point + "metric '" + m->name + "': the scene writes no probe '" +
                           m->probe + "' (its probes: " + (known.empty() ? "none" : known) + ")");
        const auto& columns = probe->second;
        if (std::find(columns.begin(), columns.end(), m->column) == columns.end()) {
          std::string names;
          for (const auto& c : columns) names += (names.empty() ? "" : ", ") + c;
          throw InputError(point + "metric '" + m->name + "': probe '" + m->probe +
                           "' has no column '" + m->column + "' (its columns: " + names + ")");
        }
      } else if (m->pointer.rfind("/component_figures/", 0) == 0) {
        const std::string rest = m->pointer.substr(19);
        const auto slash = rest.find('/');
        const std::string component = rest.substr(0, slash),
                          name = slash == std::string::npos ? "" : rest.substr(slash + 1);
        std::string known;
        bool found = false;
        for (const auto& [c, n] : plan.summary_figures) {
          known += (known.empty() ? "" : ", ") + c + "/" + n;
          found = found || (c == component && n == name);
        }
        if (!found)
          throw InputError(point + "metric '" + m->name + "': the scene gives no summary figure " +
                           m->pointer + " (its figures: /component_figures/" +
                           (known.empty() ? "none" : "{" + known + "}") + ")");
      }
    }
  }
  return hashes;
}

std::string read_key(const fs::path& dir) {
  std::ifstream in(dir / kSceneKeyFile);
  std::string key;
  in >> key;
  return key;
}

// The signal that asked the study to stop, 0 while none has (no SA_RESTART: waitpid
// returns, and the study forwards it to its runs).
volatile std::sig_atomic_t study_stop = 0;
extern "C" void on_study_signal(int signal) {
  study_stop = signal;
}

// Least-squares slope of log(error) against log(resolution): the convergence order.
double fitted_order(const std::vector<std::pair<double, double>>& xy) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& [x, y] : xy) {
    if (!(x > 0 && y > 0)) continue;
    const double lx = std::log(x), ly = std::log(y);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, ++n;
  }
  if (n < 2 || n * sxx - sx * sx == 0) return NAN;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::string number(double v, const char* format = "%.4g") {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

int run_study(const StudyOptions& o) {
  const Study s = parse_study(o.study_file);
  const auto points = grid_points(s);
  fs::create_directories(s.out / "runs");
  int jobs = o.jobs > 0 ? o.jobs : s.parallel_runs;
  if (jobs <= 0) jobs = std::max(1, int(std::thread::hardware_concurrency()) / s.threads_per_run);

  std::printf("study %s: checking the scenes of its %zu points\n", s.name.c_str(), points.size());
  std::fflush(stdout);
  const std::vector<std::uint64_t> keys = check_points(s, points, o);

  // Finished runs (a summary.json, completed or failed) of the point's scene as it is now
  // are kept; stopped runs of it are resumed; the others are run (again).
  std::vector<Run> all, pending;
  std::vector<std::string> changed;
  std::size_t resumed = 0;
  for (const auto& p : points)
    for (int k = 0; k < s.repetitions; ++k) {
      Run r{&p, k, s.out / "runs" / p.id / ("rep" + std::to_string(k))};
      all.push_back(r);
      const json summary = read_summary(r.dir);
      const bool same = read_key(r.dir) == hex(keys[p.index]);
      const std::string status = summary.is_object() ? summary.value("status", "") : "";
      if (same && status == "interrupted" && fs::exists(r.dir / "checkpoint.bin")) {
        r.resume = true;
        pending.push_back(r);
        ++resumed;
      } else if (!same || summary.is_null() || status == "interrupted") {
        if (!summary.is_null() && !same) changed.push_back(p.id + "/rep" + std::to_string(k));
        fs::remove_all(r.dir);
        fs::create_directories(r.dir);
        std::ofstream(r.dir / kSceneKeyFile) << hex(keys[p.index]) << '\n';
        pending.push_back(r);
      }
    }
  if (!changed.empty()) {
    std::string list;
    for (const auto& c : changed) list += (list.empty() ? "" : ", ") + c;
    std::printf("%zu run(s) of points whose scene changed since they ran, run again: %s\n",
                changed.size(), list.c_str());
  }
  std::printf(
      "study %s: %zu points x %d repetitions; %zu runs to do (%zu finished before, %zu to "
      "resume), %d at a time, %d thread(s) each\n",
      s.name.c_str(), points.size(), s.repetitions, pending.size(), all.size() - pending.size(),
      resumed, jobs, s.threads_per_run);
  std::fflush(stdout);
  struct sigaction action {};
  action.sa_handler = on_study_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  bool forwarded = false;
  const auto start = std::chrono::steady_clock::now();
  std::map<pid_t, Run> running;
  std::size_t next = 0, done = 0;
  while ((next < pending.size() && !study_stop) || !running.empty()) {
    while (next < pending.size() && int(running.size()) < jobs && !study_stop) {
      const Run& r = pending[next++];
      running.emplace(spawn_run(s, r, o), r);
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (study_stop && !forwarded) {
      // Each run stops at the end of its step with a checkpoint; the next call resumes it.
      for (const auto& [child, run] : running) kill(child, SIGTERM);
      forwarded = true;
    }
    if (pid < 0 && errno == EINTR) continue;
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Run r = it->second;
    running.erase(it);
    ++done;
    const json summary = read_summary(r.dir);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::string label;
    for (std::size_t a = 0; a < s.axes.size(); ++a)
      label += (a ? ", " : "") + s.axes[a].name + " " + s.axes[a].labels[r.point->value[a]];
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const bool stopped = summary.is_object() && summary.value("status", "") == "interrupted";
    std::printf("[%zu/%zu] %s (rep %d): %s, %s = %s, %.1f s; elapsed %.0f s, about %.0f s left\n",
                done, pending.size(), label.c_str(), r.repetition,
                stopped     ? "stopped (checkpoint kept)"
                : code == 0 ? "done"
                            : ("exit " + std::to_string(code)).c_str(),
                s.metric.name.c_str(), stopped ? "-" : number(metric_of(s, r.dir, summary)).c_str(),
                summary.is_object() ? summary.value("wall_time_s", 0.0) : 0.0, elapsed,
                elapsed / done * (pending.size() - done));
    std::fflush(stdout);
    if (summary.is_null())  // the run was refused or crashed before writing a summary
      std::ofstream(r.dir / "summary.json")
          << json{{"status", "failed: exit code " + std::to_string(code) + ", see " +
                                 r.dir.filename().string() + ".log"}}
                 .dump()
          << '\n';
  }

  if (study_stop) {
    std::fprintf(stderr,
                 "flumen: study %s stopped by %s: its running runs stopped with a checkpoint, %zu "
                 "not started; run flumen study %s again to continue\n",
                 s.name.c_str(), study_stop == SIGINT ? "SIGINT" : "SIGTERM", pending.size() - next,
                 o.study_file.c_str());
    return 128 + study_stop;
  }

  // One row per run; per point the mean wall time and throughput over the repetitions.
  struct Row {
    double metric = NAN, wall = 0, rate = 0, memory = 0;
    std::vector<double> extra;  // also_report, in order
    long particles = 0, steps = 0;
    std::string status;
  };
  std::vector<std::vector<Row>> rows(points.size());
  for (const auto& r : all) {
    const json summary = read_summary(r.dir);
    Row row;
    row.status = summary.value("status", "missing");
    row.metric = row.status == "completed" ? metric_of(s, r.dir, summary) : NAN;
    for (const auto& m : s.also_report)
      row.extra.push_back(row.status == "completed" ? metric_value(m, r.dir, summary) : NAN);
    row.wall = summary.value("wall_time_s", 0.0);
    row.rate = summary.value("particle_steps_per_second", 0.0);
    row.memory = summary.value("peak_memory_mib", 0.0);
    row.particles = summary.contains("particles") ? summary["particles"].value("total", 0L) : 0L;
    row.steps = summary.value("steps", 0L);
    rows[r.point->index].push_back(row);
  }
  std::vector<double> metric(points.size()), wall(points.size()), rate(points.size()),
      memory(points.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    metric[p] = rows[p][0].metric;
    for (const auto& r : rows[p]) {
      wall[p] += r.wall / rows[p].size();
      rate[p] += r.rate / rows[p].size();
      memory[p] = std::max(memory[p], r.memory);
    }
  }
  // Pareto front of (wall time, metric): no other point is as good in both and better in one.
  std::vector<bool> pareto(points.size(), false);
  for (std::size_t p = 0; p < points.size(); ++p) {
    if (!std::isfinite(metric[p])) continue;
    pareto[p] = true;
    for (std::size_t q = 0; q < points.size() && pareto[p]; ++q)
      if (q != p && std::isfinite(metric[q]) && metric[q] <= metric[p] && wall[q] <= wall[p] &&
          (metric[q] < metric[p] || wall[q] < wall[p]))
        pareto[p] = false;
  }

  std::ofstream csv(s.out / "study.csv");
  csv << "point,repetition";
  for (const auto& a : s.axes) csv << "," << a.name;
  if (s.resolution_axis >= 0) csv << ",resolution";
  csv << "," << s.metric.name;
  for (const auto& m : s.also_report) csv << "," << m.name;
  csv << ",wall_time_s,particle_steps_per_second,peak_memory_mib,particles,steps,pareto,status\n";
  for (std::size_t p = 0; p < points.size(); ++p)
    for (std::size_t k = 0; k < rows[p].size(); ++k) {
      const Row& r = rows[p][k];
      csv << points[p].id << "," << k;
      for (std::size_t a = 0; a < s.axes.size(); ++a)
        csv << ",\"" << s.axes[a].labels[points[p].value[a]] << "\"";
      if (s.resolution_axis >= 0)
        csv << "," << s.axes[s.resolution_axis].numbers[points[p].value[s.resolution_axis]];
      csv << "," << number(r.metric, "%.6g");
      for (const double e : r.extra) csv << "," << number(e, "%.6g");
      csv << "," << r.wall << "," << r.rate << "," << r.memory << "," << r.particles << ","
          << r.steps << "," << (pareto[p] ? 1 : 0) << ",\"" << r.status << "\"\n";
    }
  csv.close();

  std::ofstream md(s.out / "study.md");
  md << "# Study: " << s.name << "\n\n";
  if (!s.summary.empty()) md << s.summary << "\n\n";
  if (!s.description.empty()) md << s.description << "\n\n";
  md << "Generated by `flumen study " << fs::relative(s.file, fs::current_path()).string()
     << "` (do not edit); metric: " << s.metric.name << " (lower is better); wall time over "
     << s.repetitions << " repetition(s), " << s.threads_per_run << " thread(s) per run, " << jobs
     << " run(s) at a time.\n\n";
  md << "![error against wall time](error_vs_time.png)\n";
  if (s.resolution_axis >= 0) md << "![error against resolution](error_vs_resolution.png)\n";
  md << "\n|";
  for (const auto& a : s.axes) md << " " << a.name << " |";
  md << " " << s.metric.name << " |";
  for (const auto& m : s.also_report) md << " " << m.name << " |";
  md << " wall time (s) | particle-steps/s | peak memory (MiB) | Pareto |\n|";
  for (std::size_t a = 0; a < s.axes.size() + s.also_report.size() + 5; ++a) md << "---|";
  md << "\n";
  for (std::size_t p = 0; p < points.size(); ++p) {
    md << "|";
    for (std::size_t a = 0; a < s.axes.size(); ++a)
      md << " " << s.axes[a].labels[points[p].value[a]] << " |";
    const std::string status = rows[p][0].status;
    md << " " << (status == "completed" ? number(metric[p]) : "failed") << " |";
    for (const double e : rows[p][0].extra)
      md << " " << (status == "completed" ? number(e) : "failed") << " |";
    md << " " << number(wall[p], "%.1f") << " | " << number(rate[p], "%.3g") << " | "
       << number(memory[p], "%.0f") << " | " << (pareto[p] ? "yes" : "") << " |\n";
  }
  if (s.resolution_axis >= 0) {
    // Convergence order per combination of the other axes.
    md << "\nFitted convergence order (slope of log " << s.metric.name << " against log "
       << s.axes[s.resolution_axis].name << "):\n\n| variant | order |\n|---|---|\n";
    std::map<std::string, std::vector<std::pair<double, double>>> groups;
    for (std::size_t p = 0; p < points.size(); ++p) {
      std::string key;
      for (std::size_t a = 0; a < s.axes.size(); ++a)
        if (int(a) != s.resolution_axis)
          key += (key.empty() ? "" : ", ") + s.axes[a].labels[points[p].value[a]];
      groups[key].emplace_back(
          s.axes[s.resolution_axis].numbers[points[p].value[s.resolution_axis]], metric[p]);
    }
    for (const auto& [key, xy] : groups)
      md << "| " << (key.empty() ? "all" : key) << " | " << number(fitted_order(xy), "%.2f")
         << " |\n";
  }
  md.close();
  json meta = {{"name", s.name},
               {"metric", s.metric.name},
               {"axes", json::array()},
               {"resolution", s.resolution_axis >= 0 ? s.axes[s.resolution_axis].name : ""},
               {"group", s.plot_group}};
  for (const auto& a : s.axes) meta["axes"].push_back(a.name);
  std::ofstream(s.out / "study_meta.json") << meta.dump(2) << '\n';
  std::printf("wrote %s and %s\n", (s.out / "study.csv").c_str(), (s.out / "study.md").c_str());
  // A failed run is a result of the study (e.g. a CFL beyond the stable range): listed
  // here with its log, marked "failed" in the table, and the study still succeeds.
  for (const auto& r : all) {
    const std::string status = read_summary(r.dir).value("status", "missing");
    if (status != "completed")
      std::printf("run %s/rep%d did not complete: %s (log: %s.log)\n", r.point->id.c_str(),
                  r.repetition, status.c_str(), r.dir.string().c_str());
  }

  if (!o.plots) return 0;
  // The plots come from matplotlib: tools/plot_study.py beside the sources, or installed.
  std::vector<fs::path> scripts;
  if (const char* env = std::getenv("FLUMEN_PLOT_SCRIPT")) scripts.emplace_back(env);
  const fs::path exe = fs::read_symlink("/proc/self/exe").parent_path();
  scripts.push_back(exe / ".." / "share" / "flumen" / "plot_study.py");
  scripts.push_back(fs::path(FLUMEN_SOURCE_TOOLS_DIR) / "plot_study.py");
  for (const auto& script : scripts) {
    if (!fs::exists(script)) continue;
    // Debian's interpreter, where python3-matplotlib installs (FLUMEN_PYTHON overrides).
    const char* env_python = std::getenv("FLUMEN_PYTHON");
    const std::string python = env_python                       ? env_python
                               : fs::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                                : "python3";
    const std::string cmd = python + " '" + script.string() + "' '" + s.out.string() + "' 2>&1";
    // The script's own output: on a failure its last lines are the cause.
    std::string output;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (pipe) {
      char buf[4096];
      for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) output.append(buf, n);
    }
    const int rc = pipe ? pclose(pipe) : -1;
    if (rc != 0) {
      while (!output.empty() && output.back() == '\n') output.pop_back();
      std::size_t from = output.size();
      for (int lines = 0; lines < 6 && from != std::string::npos && from > 0; ++lines)
        from = output.rfind('\n', from - 1);
      const std::string cause = output.substr(from == std::string::npos ? 0 : from + 1);
      throw InputError("plotting failed: " + cmd + " exited with " + std::to_string(rc) + ":\n" +
                       (cause.empty() ? "(no output)" : cause) +
                       "\nstudy.csv and study.md are written" +
                       (output.find("No module named 'matplotlib'") != std::string::npos
                            ? "; install python3-matplotlib"
                            : ""));
    }
    std::fputs(output.c_str(), stdout);
    return 0;
  }
  throw InputError("plot_study.py not found; study.csv and study.md are written");
}

}  // namespace flumen
