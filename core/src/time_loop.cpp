// The time loop of a run: rate evaluations, the step, guards, frames, the report.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "flumen/error.hpp"
#include "flumen/parallel.hpp"
#include "plugin_errors.hpp"
#include "run_report.hpp"
#include "simulation_impl.hpp"

namespace flumen {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  std::ostringstream os;
  if (t >= 3600) os << t / 3600 << "h";
  if (t >= 60) os << (t / 60) % 60 << "m";
  os << t % 60 << "s";
  return os.str();
}

// The files of a run in its folder: summary.json, particles.pvd, the checkpoint (and
// its temporary), failed_step.vtp, frames/frame_*.vtp and probes/*.csv; nothing else the
// folder holds.
std::vector<std::filesystem::path> run_files(const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const char* name : {"summary.json", "particles.pvd", "particles.pvd.tmp", "checkpoint.bin",
                           "checkpoint.bin.tmp", "failed_step.vtp"})
    if (fs::exists(out / name)) files.push_back(out / name);
  std::error_code ec;
  for (const char* sub : {"frames", "probes"}) {
    if (!fs::is_directory(out / sub, ec)) continue;
    for (const auto& e : fs::directory_iterator(out / sub, ec)) {
      const std::string name = e.path().filename().string();
      const bool frame = std::string(sub) == "frames" && name.rfind("frame_", 0) == 0;
      const bool probe = std::string(sub) == "probes" && e.path().extension() == ".csv";
      if (frame || probe) files.push_back(e.path());
    }
  }
  return files;
}

// Refuses a folder with an earlier run's files, or (overwrite) removes them.
void clear_earlier_results(const std::string& out, bool overwrite) {
  const auto files = run_files(out);
  if (files.empty()) return;
  if (!overwrite) {
    std::size_t frames = 0, probes = 0;
    for (const auto& f : files)
      frames += f.parent_path().filename() == "frames",
          probes += f.parent_path().filename() == "probes";
    throw InputError(out + ": holds the results of an earlier run (" +
                     std::to_string(files.size() - frames - probes) + " run files, " +
                     std::to_string(frames) + " frames, " + std::to_string(probes) +
                     " probe files); give --overwrite to replace them, or another --out");
  }
  for (const auto& f : files) {
    std::error_code ec;
    std::filesystem::remove(f, ec);
    if (ec)
      throw InputError(f.string() + ": cannot remove the earlier run's file: " + ec.message());
  }
}

// An exclusive lock (flock) on a run's output folder for as long as the run writes into
// it: a second flumen process with the same folder (a resume of a run still alive, two
// runs with one --out) is refused before it touches a file. The kernel releases the lock
// when the process ends, however it ends; nothing is written into the folder.
class OutputFolderLock {
 public:
  explicit OutputFolderLock(const std::string& out) {
    fd_ = ::open(out.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0) throw InputError(out + ": cannot open the output folder: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      ::close(fd_);
      if (e == EWOULDBLOCK)
        throw InputError(out +
                         ": another flumen process is writing into this folder; wait for it "
                         "to end or stop it (SIGINT writes a checkpoint), or give another --out");
      throw InputError(out + ": cannot lock the output folder: " + std::strerror(e));
    }
  }
  ~OutputFolderLock() { ::close(fd_); }
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

template <int D>
StepContext<D> SimulationImpl<D>::step_context(double time) {
  StepContext<D> c(particles_, neighbours_, cells_, constants_, *kernel_, *eos_, time, dt_, step_,
                   objects_);
  c.write_probe = [this](int probe, std::span<const double> values) {
    if (!write_probes_ || probe < 0 || probe >= static_cast<int>(probe_files_.size()) ||
        !probe_files_[probe])
      return;
    auto& out = *probe_files_[probe];
    out << time_;
    for (double v : values) out << ',' << v;
    out << '\n';
  };
  return c;
}

template <int D>
void SimulationImpl<D>::run_phase(Phase phase, double time, RateTerms terms) {
  auto ctx = step_context(time);
  ctx.terms = terms;
  for (std::size_t k : phase_stages_[static_cast<int>(phase)]) {
    auto& entry = stages_[k];
    const auto t0 = Clock::now();
    try {
      entry.stage.run(ctx);
    } catch (...) {
      error_placed_ = true;
      rethrow_run_error(scene_.file, entry.path,
                        when() + ", stage '" + entry.stage.name + "' of " + entry.component + " (" +
                            to_string(phase) + ")");
    }
    entry.seconds += seconds_since(t0);
  }
}

template <int D>
void SimulationImpl<D>::report_start(const std::string& out, bool writes, long max_steps) {
  // One block before the first step: what is being simulated, how finely, how long it
  // will take in steps, and where the results go.
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) fluid += particles_.kind()[i] == kFluid;
  spdlog::info("scene {} ({}, {}D): {} particles, {} fluid and {} wall, in {} objects", scene_.name,
               scene_.file, D, particles_.size(), fluid, particles_.size() - fluid,
               object_names_.size());
  spdlog::info(
      "dp = {:.4g} m, h = {:.4g} m, support {:.4g} m, c0 = {:.4g} m/s, end time {:.4g} s{}",
      constants_.spacing, constants_.smoothing_length, constants_.support_radius,
      eos_->reference_sound_speed(), end_time_,
      max_steps > 0 ? fmt::format(" or {} steps", max_steps) : std::string());
  if (!writes) return;
  std::string probes;
  if (write_probes_)
    for (const auto& [name, columns] : probe_outputs_)
      probes += (probes.empty() ? "" : ", ") + name;
  spdlog::info("output: {}/ ({}; probes: {})", out,
               frame_interval_ > 0 ? fmt::format("a frame every {:.4g} s", frame_interval_)
                                   : std::string("no frames"),
               probes.empty() ? std::string("none") : probes);
}

template <int D>
void SimulationImpl<D>::report_first_step() const {
  const double steps = dt_ > 0 ? (end_time_ - time_) / dt_ : 0;
  spdlog::info("first dt = {:.3e} s: about {:.0f} more steps at this dt", dt_, steps);
}

template <int D>
std::string SimulationImpl<D>::when() const {
  std::ostringstream os;
  os.precision(6);
  os << "step " << step_ << " (t = " << time_ << " s)";
  return os.str();
}

template <int D>
bool SimulationImpl<D>::list_outdated() const {
  if (list_stale_ || skin_ <= 0) return true;
  // Rebuild once some particle has moved half the skin: no pair can then have
  // crossed into the support unseen (Verlet 1967).
  const auto x = particles_.position();
  const double limit = 0.25 * skin_ * skin_;
  const double d2 = reduce_max(
      x.size(), 0.0, [&](std::size_t i) { return (x[i] - reference_positions_[i]).squaredNorm(); });
  return d2 > limit;
}

template <int D>
void SimulationImpl<D>::wrap_periodic() {
  if (!constants_.periodic()) return;
  auto x = particles_.position();
  for_each_particle(x.size(), [&](std::size_t i) {
    for (int k = 0; k < D; ++k) {
      const double L = constants_.period[k];
      if (L == 0 || !std::isfinite(x[i][k])) continue;
      if (x[i][k] < domain_lo_[k] || x[i][k] >= domain_hi_[k]) {
        x[i][k] = domain_lo_[k] + std::fmod(x[i][k] - domain_lo_[k], L);
        if (x[i][k] < domain_lo_[k]) x[i][k] += L;
        if (x[i][k] >= domain_hi_[k]) x[i][k] -= L;  // fmod round-off at the edge
      }
    }
  });
}

template <int D>
void SimulationImpl<D>::evaluate_rates(double time, bool frozen, RateTerms terms) {
  ++evaluations_;
  run_phase(Phase::boundary_motion, time);
  const auto t0 = Clock::now();
  // Dual time stepping's acoustic sub-step keeps pairs and kernel values, and so also
  // the periodic images of the pairs: particles are wrapped after the step.
  // Once an integrator has kept the geometry, the list keeps x_ij for good: each renewal
  // writes it with w and f (the same values as from x), so no sub-step copies it.
  const bool keep = frozen && !list_stale_;
  if (!keep) wrap_periodic();
  const auto x = particles_.position();
  if (keep) {
    if (neighbours_.frozen.empty()) freeze_pair_geometry();
  } else if (list_outdated()) {
    cells_.build(x);
    cells_.find_neighbours(x, constants_.support_radius + skin_, *kernel_,
                           constants_.smoothing_length, neighbours_, particles_.kind());
    reference_positions_.assign(x.begin(), x.end());
    list_stale_ = false;
    ++list_builds_;
  } else {
    CellLinkedList<D>::refresh_pairs(x, *kernel_, constants_.smoothing_length, neighbours_);
  }
  neighbour_seconds_ += seconds_since(t0);
  run_phase(Phase::state, time, terms);
  run_phase(Phase::rates, time, terms);
  run_phase(Phase::coupling, time, terms);
}

template <int D>
void SimulationImpl<D>::remove_outflow() {
  if (outflow_probe_ < 0) return;
  const auto x = particles_.position();
  const auto kind = particles_.kind();
  // The face a fluid particle left through, or -1 (inside, a wall, or through a closed
  // face: the guard then stops the run).
  auto leaving = [&](std::size_t i) {
    if (kind[i] != kFluid) return -1;
    int face = -1;
    for (int k = 0; k < D; ++k) {
      if (x[i][k] < domain_lo_[k]) face = open_faces_[2 * k] ? 2 * k : -2;
      if (x[i][k] > domain_hi_[k]) face = open_faces_[2 * k + 1] ? 2 * k + 1 : -2;
      if (face == -2) return -1;
    }
    return face;
  };
  const double any = reduce_max(x.size(), -1.0, [&](std::size_t i) { return double(leaving(i)); });
  if (any < 0) return;
  kept_.clear();
  std::array<long, 6> removed{};
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int face = leaving(i);
    if (face < 0) {
      kept_.push_back(static_cast<std::uint32_t>(i));
    } else {
      ++removed[face];
      outflow_mass_ += particles_.mass()[i];
    }
  }
  particles_.keep(kept_);
  list_stale_ = true;
  long total = 0;
  std::vector<double> row;
  for (int f = 0; f < 2 * D; ++f) {
    outflow_[f] += removed[f];
    total += outflow_[f];
    if (open_faces_[f]) row.push_back(double(outflow_[f]));
  }
  row.push_back(double(total));
  step_context(time_).write_probe(outflow_probe_, row);
}

template <int D>
void SimulationImpl<D>::freeze_pair_geometry() {
  // x_ij as it was when w and f were computed (the positions of the last renewal).
  auto& nl = neighbours_;
  nl.frozen.resize(nl.pair_count() * D);
  const double* const x0 = nl.positions.data();
  for_each_particle(nl.positions.size() / D, [&](std::size_t i) {
    for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
      Vec<D> d = Eigen::Map<const Vec<D>>(x0 + D * i) - Eigen::Map<const Vec<D>>(x0 + D * nl.j[k]);
      if (!nl.image.empty() && nl.image[k] != NeighbourList::kSameImage)
        for (int a = 0; a < D; ++a) d[a] += nl.shift[nl.image[k]][a];
      for (int a = 0; a < D; ++a) nl.frozen[D * k + a] = d[a];
    }
  });
}

template <int D>
double SimulationImpl<D>::time_step_limit() {
  // Monaghan & Kos (1999) as in DualSPHysics DtVariable: force condition sqrt(h/|a|)
  // and acoustic condition h / max(c0, 10 v_max); components add their own limits.
  const double h = constants_.smoothing_length;
  auto a = particles_.acceleration();
  auto u = particles_.velocity();
  auto kind = particles_.kind();
  const double amax = reduce_max(
      a.size(), 0.0, [&](std::size_t i) { return kind[i] == kFluid ? a[i].norm() : 0.0; });
  const double vmax = reduce_max(
      u.size(), 0.0, [&](std::size_t i) { return kind[i] == kFluid ? u[i].norm() : 0.0; });
  const double c0 = eos_->reference_sound_speed();
  double dt = h / std::max(c0, 10 * vmax);
  std::size_t decided = c0 >= 10 * vmax ? 0 : 1;
  if (amax > 0 && std::sqrt(h / amax) < dt) dt = std::sqrt(h / amax), decided = 2;
  for (std::size_t k = 0; k < limits_.size(); ++k) {
    const auto& l = limits_[k];
    try {
      const double limit = l.limit(particles_);
      if (limit < dt) dt = limit, decided = 3 + k;
    } catch (...) {
      error_placed_ = true;
      rethrow_run_error(scene_.file, l.path, when() + ", time-step limit " + l.name);
    }
  }
  limit_decisions_.resize(3 + limits_.size());
  ++limit_decisions_[decided];
  return dt;
}

template <int D>
RunSummary SimulationImpl<D>::run(const RunOptions& options) {
  namespace fs = std::filesystem;
  RunSummary s;
  const long max_steps = options.max_steps > 0 ? options.max_steps : max_steps_;
  const std::string out = options.out_dir.empty() ? "results/" + scene_.name : options.out_dir;
  s.out_dir = out;
  std::unique_ptr<PvdCollection> pvd;
  const std::string checkpoint = (fs::path(out) / "checkpoint.bin").string();
  std::unique_ptr<OutputFolderLock> lock;
  if (options.write_output) {
    const auto make_folder = [](const fs::path& folder) {
      std::error_code ec;
      fs::create_directories(folder, ec);
      if (ec)
        throw InputError(folder.string() + ": cannot create output directory: " + ec.message());
    };
    make_folder(out);
    lock = std::make_unique<OutputFolderLock>(out);
    if (!resumed_) clear_earlier_results(out, options.overwrite);
    // A checkpoint cut short by a crash is only a temporary file: the last whole one stays.
    std::error_code stale;
    fs::remove(checkpoint + ".tmp", stale);
    make_folder(fs::path(out) / "frames");
    if (write_probes_ && !probe_outputs_.empty()) make_folder(fs::path(out) / "probes");
    if (write_probes_)
      for (const auto& [name, columns] : probe_outputs_) {
        const fs::path path = fs::path(out) / "probes" / (name + ".csv");
        std::unique_ptr<std::ofstream> f;
        if (resumed_) {
          // The file as it was at the checkpoint: rows written after it are cut.
          const std::string& probe = name;  // (a structured binding is not captured)
          const auto kept = std::find_if(probe_bytes_.begin(), probe_bytes_.end(),
                                         [&](const auto& p) { return p.first == probe; });
          if (kept == probe_bytes_.end())
            throw InputError(checkpoint + ": holds no probe '" + name + "'");
          if (!fs::exists(path) || fs::file_size(path) < kept->second)
            throw InputError(path.string() + ": shorter than at the checkpoint (" +
                             std::to_string(kept->second) +
                             " bytes): the run's files were altered; cannot continue them");
          fs::resize_file(path, kept->second);
          f = std::make_unique<std::ofstream>(path, std::ios::app);
          f->precision(10);
        } else {
          f = std::make_unique<std::ofstream>(path);
          f->precision(10);
          *f << "t";
          for (const auto& c : columns) *f << ',' << c;
          *f << '\n';
        }
        if (!*f) throw InputError(path.string() + ": cannot write probe file");
        probe_files_.push_back(std::move(f));
      }
    if (resumed_) {
      // The state that failed the guard in an earlier call is not of this one.
      std::error_code ec;
      fs::remove(fs::path(out) / "failed_step.vtp", ec);
    }
    if (frame_interval_ > 0) {
      pvd = std::make_unique<PvdCollection>((fs::path(out) / "particles.pvd").string(),
                                            frames_written_);
      if (resumed_) {
        // Frames written after the checkpoint are remade by this run.
        std::error_code ec;
        for (long k = frame_count_;; ++k) {
          char name[64];
          std::snprintf(name, sizeof name, "frame_%06ld.vtp", k);
          if (!fs::remove(fs::path(out) / "frames" / name, ec)) break;
        }
        pvd->write();
      }
    }
  }
  double output_seconds = 0;
  // Probe rows reach the disk at every frame (before it, so that a frame on disk means its
  // rows are too) and at least every kProbeFlushSeconds of wall time: a running gauge can
  // be watched, and a crash loses only the rows since the last flush.
  constexpr double kProbeFlushSeconds = 2.0;
  auto last_probe_flush = Clock::now();
  auto flush_probes = [&]() {
    for (std::size_t k = 0; k < probe_files_.size(); ++k) {
      probe_files_[k]->flush();
      if (!*probe_files_[k])
        throw SimulationError(
            (fs::path(out) / "probes" / (probe_outputs_[k].first + ".csv")).string() +
            ": cannot write the probe's rows (" + std::strerror(errno) + ")");
    }
    last_probe_flush = Clock::now();
  };
  auto write_frame = [&]() {
    flush_probes();
    if (!pvd) return;
    const auto t0 = Clock::now();
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06ld.vtp", frame_count_++);
    write_vtp_frame<D>((fs::path(out) / "frames" / name).string(), particles_, time_,
                       frame_fields_);
    pvd->add(time_, std::string("frames/") + name);
    frames_written_ = pvd->frames();
    output_seconds += seconds_since(t0);
  };

  IntegratorContext<D> ictx{particles_, constants_, 0.0, 0, {}, {}, {}};
  ictx.evaluate_rates = [this](double t) { evaluate_rates(t); };
  ictx.evaluate_rates_as = [this](double t, bool keep, RateTerms terms) {
    evaluate_rates(t, keep, terms);
  };
  ictx.time_step = [this]() { return time_step_limit(); };
  ictx.integrands = &integrands_;

  auto wall0 = Clock::now();
  auto last_checkpoint = wall0;
  auto last_progress = wall0;
  long last_progress_step = 0;
  // Any exception (a guard, or plugin code already given its place) stops the run;
  // what was written stays, summary.json records the failure, then it is rethrown.
  std::exception_ptr failure;
  auto fail = [&](std::exception_ptr e) {
    if (failure) return;
    failure = e;
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      s.status = std::string("failed: ") + x.what();
    } catch (...) {
      s.status = "failed: unknown exception";
    }
  };
  try {
    if (!resumed_) {
      // Initial state: pressure from the EOS (and any boundary state) before frame 0.
      cells_.build(particles_.position());
      particles_.permute(cells_.order());
      list_stale_ = true;
      evaluate_rates(time_);
      run_phase(Phase::observe, time_);
    }
    if (options.progress) report_start(out, options.write_output, max_steps);
    if (resumed_ && options.progress) spdlog::info("resuming at {} from its checkpoint", when());
    if (!resumed_) {
      write_frame();
      mass_start_ = total_mass();
      energy_start_ = total_energy();
      next_frame_ = frame_interval_;
      next_checkpoint_ = options.checkpoint_interval;
      // Counts of the time loop only, not of the initial evaluation.
      list_builds_ = evaluations_ = 0;
      limit_decisions_.assign(limit_decisions_.size(), 0);
    }
    // Stage times count the time loop only (of this call, when resumed).
    for (auto& st : stages_) st.seconds = 0;
    neighbour_seconds_ = output_seconds = 0;  // frame 0 is written before the timed loop
    wall0 = last_progress = last_checkpoint = wall_start_ = Clock::now();
    while (time_ < end_time_ * (1 - 1e-12) && (max_steps == 0 || step_ < max_steps)) {
      if (step_ % reorder_interval_ == 0 && list_outdated()) {
        // Reorder by cell only when the neighbour list must be rebuilt anyway.
        const auto t0 = Clock::now();
        cells_.build(particles_.position());
        particles_.permute(cells_.order());
        list_stale_ = true;
        neighbour_seconds_ += seconds_since(t0);
      }
      ictx.time = time_;
      ictx.step = step_;
      try {
        dt_ = integrator_(ictx);
      } catch (...) {
        if (error_placed_) throw;
        rethrow_run_error(scene_.file, integrator_path_,
                          when() + ", integrator " + integrator_name_);
      }
      wrap_periodic();
      time_ += dt_;
      ++step_;
      min_dt_ = std::min(min_dt_, dt_);
      max_dt_ = std::max(max_dt_, dt_);
      if (step_ == 1 && options.progress) report_first_step();
      run_phase(Phase::post_step, time_);
      remove_outflow();
      try {
        guard();
      } catch (...) {
        // The state that failed the guard, every field, beside the frames: where the run
        // went wrong is then there to see (the particle the message names, its neighbours).
        if (options.write_output) write_failed_step(out);
        throw;
      }
      run_phase(Phase::observe, time_);
      if (frame_interval_ > 0 && time_ >= next_frame_ * (1 - 1e-9)) {
        try {
          write_frame();
        } catch (const SimulationError& e) {
          throw SimulationError(when() + ": " + e.what());
        }
        while (next_frame_ <= time_ * (1 + 1e-9)) next_frame_ += frame_interval_;
      } else if (seconds_since(last_probe_flush) >= kProbeFlushSeconds) {
        flush_probes();
      }
      // Checkpoints: by simulated time, by wall time, and when asked to stop.
      const int stop = options.stop ? options.stop->load() : 0;
      const bool by_time =
          options.checkpoint_interval > 0 && time_ >= next_checkpoint_ * (1 - 1e-9);
      if (by_time)
        while (next_checkpoint_ <= time_ * (1 + 1e-9))
          next_checkpoint_ += options.checkpoint_interval;
      const bool by_wall = options.checkpoint_wall_interval > 0 &&
                           seconds_since(last_checkpoint) >= options.checkpoint_wall_interval;
      if (options.write_output && (by_time || by_wall || stop)) {
        const auto t0 = Clock::now();
        try {
          write_checkpoint(checkpoint, options.invocation);
        } catch (const SimulationError& e) {
          throw SimulationError(when() + ": " + e.what());
        }
        s.checkpoint = checkpoint;
        last_checkpoint = Clock::now();
        output_seconds += seconds_since(t0);
      }
      if (stop) {
        s.status = "interrupted";
        s.stop_signal = stop;
        break;
      }
      if (options.progress && seconds_since(last_progress) >= progress_interval_) {
        const double el = seconds_since(last_progress);
        const double rate = (step_ - last_progress_step) / el;
        const double sim_rate = dt_ * rate;
        spdlog::info("t = {:.5f} / {:.5f} s, dt = {:.3e} s, step {}, {:.0f} steps/s, ETA {}", time_,
                     end_time_, dt_, step_, rate, format_duration((end_time_ - time_) / sim_rate));
        last_progress = Clock::now();
        last_progress_step = step_;
      }
    }
  } catch (...) {
    fail(std::current_exception());
  }
  s.call_wall_seconds = seconds_since(wall0);
  s.wall_seconds = wall_seconds_before_ + s.call_wall_seconds;
  try {
    flush_probes();
  } catch (...) {
    fail(std::current_exception());
  }
  s.steps = step_;
  s.end_time = time_;
  s.particles = particles_.size();
  for (std::size_t i = 0; i < particles_.size(); ++i)
    s.fluid_particles += particles_.kind()[i] == kFluid;
  s.particle_steps_per_second =
      s.wall_seconds > 0 ? s.particles * double(s.steps) / s.wall_seconds : 0;
  s.neighbours_per_particle =
      particles_.size() ? double(neighbours_.pair_count()) / particles_.size() : 0;
  {
    const auto& nl = neighbours_;
    const double bytes =
        4.0 * (nl.offset.capacity() + nl.j.capacity()) +
        8.0 * (nl.w.capacity() + nl.f.capacity() + nl.frozen.capacity() + nl.positions.capacity()) +
        nl.image.capacity();
    s.neighbour_list_bytes_per_particle = particles_.size() ? bytes / particles_.size() : 0;
  }
  s.mass_start = mass_start_;
  s.energy_start = energy_start_;
  s.min_dt = min_dt_;
  s.max_dt = max_dt_;
  s.resumed = resumed_;
  for (int f = 0; f < 2 * D; ++f)
    if (open_faces_[f]) s.outflow.emplace_back(face_name(f, D).substr(0, 5), outflow_[f]);
  s.outflow_mass = outflow_mass_;
  s.mass_end = total_mass();
  s.energy_end = total_energy();
  s.state_hash = state_hash();
  s.neighbour_list_builds = list_builds_;
  s.rate_evaluations = evaluations_;
  for (std::size_t k = 0; k < limit_decisions_.size(); ++k) {
    const std::string name = k == 0   ? "acoustic h/c0"
                             : k == 1 ? "speed h/(10 |u|max)"
                             : k == 2 ? "force sqrt(h/|a|max)"
                                      : limits_[k - 3].name + " (" + limits_[k - 3].path + ")";
    s.time_step_decisions.emplace_back(name, limit_decisions_[k]);
  }
  s.stage_times.push_back({"neighbours (core)", neighbour_seconds_});
  double in_stages = neighbour_seconds_;
  for (const auto& st : stages_) {
    s.stage_times.push_back(
        {st.stage.name + " (" + st.component + ", " + to_string(st.stage.phase) + ")", st.seconds});
    in_stages += st.seconds;
  }
  s.stage_times.push_back({"output (core)", output_seconds});
  s.stage_times.push_back({"integration and other (" + integrator_name_ + ")",
                           std::max(0.0, s.call_wall_seconds - in_stages - output_seconds)});
  // The same per phase, with the core's own parts (neighbour search, output, the rest).
  std::array<double, kPhaseCount> phase{};
  for (const auto& st : stages_) phase[static_cast<int>(st.stage.phase)] += st.seconds;
  s.phase_times.push_back({"neighbour search", neighbour_seconds_});
  for (int k = 0; k < kPhaseCount; ++k)
    s.phase_times.push_back({to_string(static_cast<Phase>(k)), phase[k]});
  s.phase_times.push_back({"output", output_seconds});
  s.phase_times.push_back({"integration and other", s.stage_times.back().seconds});
  log_run_times(s);
  for (const auto& f : summary_figures_) {
    double value = NAN;
    try {
      value = f.value();
    } catch (...) {
      try {
        rethrow_run_error(scene_.file, f.path, "summary figure '" + f.name + "' of " + f.component);
      } catch (...) {
        fail(std::current_exception());
      }
    }
    s.component_figures.push_back({f.component, f.name, value});
    spdlog::info("{}: {} = {}", f.component, f.name, value);
  }

  if (options.write_output) {
    RunDescription d{scene_.file,
                     scene_.name,
                     D,
                     component_libraries_,
                     {},
                     constants_,
                     eos_->reference_sound_speed()};
    for (const auto& l : libraries_) d.libraries.push_back(l->path);
    try {
      write_summary_json((fs::path(out) / "summary.json").string(), s, d);
    } catch (const std::exception& e) {
      if (!failure) throw;
      // The first cause stays the message (a full disk fails both).
      std::string first = "unknown exception";
      try {
        std::rethrow_exception(failure);
      } catch (const std::exception& x) {
        first = x.what();
      } catch (...) {
      }
      throw SimulationError(first + "; " + e.what());
    }
  }
  if (failure) std::rethrow_exception(failure);
  return s;
}

// The members defined here, for both dimensions (the others: simulation.cpp).
#define FLUMEN_TIME_LOOP(D)                                                      \
  template StepContext<D> SimulationImpl<D>::step_context(double);               \
  template void SimulationImpl<D>::run_phase(Phase, double, RateTerms);          \
  template void SimulationImpl<D>::report_start(const std::string&, bool, long); \
  template void SimulationImpl<D>::report_first_step() const;                    \
  template std::string SimulationImpl<D>::when() const;                          \
  template bool SimulationImpl<D>::list_outdated() const;                        \
  template void SimulationImpl<D>::wrap_periodic();                              \
  template void SimulationImpl<D>::evaluate_rates(double, bool, RateTerms);      \
  template void SimulationImpl<D>::freeze_pair_geometry();                       \
  template void SimulationImpl<D>::remove_outflow();                             \
  template double SimulationImpl<D>::time_step_limit();                          \
  template RunSummary SimulationImpl<D>::run(const RunOptions&);
FLUMEN_TIME_LOOP(2)
FLUMEN_TIME_LOOP(3)

}  // namespace flumen
