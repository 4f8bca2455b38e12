#include "seedbed/scenario/run_context.h"

#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "seedbed/core/log.h"
#include "seedbed/core/progress.h"
#include "seedbed/core/version.h"
#include "seedbed/io/checkpoint.h"
#include "seedbed/io/h5md.h"

namespace seedbed::scenario {

namespace {

std::atomic<bool> g_interrupted{false};
std::size_t g_baseline_rss = 0;

extern "C" void OnSignal(int) { g_interrupted = true; }

void InstallHandlers() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

}  // namespace

std::size_t CurrentRss() {
  std::ifstream in("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

std::size_t PeakRss() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;
}

bool RunContext::Interrupted() { return g_interrupted; }

void RecordBaselineRss() { g_baseline_rss = CurrentRss(); }

OutputOptions OutputOptions::FromConfig(const Config& node) {
  OutputOptions o;
  o.file = node.Get<std::string>("file", o.file);
  if (o.file.size() < 4 || o.file.substr(o.file.size() - 3) != ".h5") {
    Fail(node.Origin(), ": ", node.KeyPath("file"), " = '", o.file, "': must end in .h5");
  }
  o.snapshot_interval_s = node.NonNegative("snapshot_interval_s", 0.0);
  o.checkpoint_interval_s = node.NonNegative("checkpoint_interval_s", 0.0);
  o.keep_checkpoint = node.Get<bool>("keep_checkpoint", false);
  return o;
}

std::string OutputOptions::Base() const { return file.substr(0, file.size() - 3); }

std::string RunSummary::Describe(const dynamics::StageTimes& t, double contacts_per_sphere,
                                 double bytes_per_sphere, std::int64_t builds,
                                 std::int64_t partial_builds) const {
  const double total = t.Total() > 0 ? t.Total() : 1;
  auto pct = [&](double x) { return StrCat(static_cast<int>(std::lround(100 * x / total)), "%"); };
  char rate[64];
  std::snprintf(rate, sizeof rate, "%.3g", SphereStepsPerSecond());
  return StrCat(spheres, " spheres (", clumps, " clumps), ", steps, " steps in ",
                FormatDuration(wall_s), " on ", threads, " thread", threads == 1 ? "" : "s", ": ",
                rate, " sphere-steps/s; stages: broadphase ", pct(t.broadphase), ", narrowphase ",
                pct(t.narrowphase), ", forces ", pct(t.forces), ", sums ", pct(t.accumulate),
                ", integration ", pct(t.integrate), "; ", builds, " neighbour-list builds (",
                partial_builds, " partial); ", contacts_per_sphere, " contacts per sphere; ",
                static_cast<long>(bytes_per_sphere), " bytes per sphere");
}

RunContext::RunContext(Scene& scene, const OutputOptions& output,
                       const sensors::RecorderOptions& sensors, std::string kind, bool resume)
    : scene_(scene), output_(output), kind_(std::move(kind)) {
  InstallHandlers();
  baseline_rss_ = g_baseline_rss > 0 ? g_baseline_rss : CurrentRss();
  std::filesystem::path dir = std::filesystem::path(output_.file).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  dynamics::World& world = scene_.world();
  const std::string checkpoint = output_.CheckpointPath();
  resumed_ = resume && std::filesystem::exists(checkpoint);
  if (resumed_) {
    log::Info("resuming from ", checkpoint);
    io::ReadCheckpoint(checkpoint, world);
    scene_.FinishSetup(/*keep_time_step=*/true);
  }
  recorder_ = std::make_unique<sensors::Recorder>(sensors, world);
  if (resumed_) {
    io::H5File cp = io::H5File::OpenRead(checkpoint);
    recorder_->Restore(cp.OpenGroup("extra/recorder"));
    if (cp.Exists("extra/run")) {
      const io::Group run = cp.OpenGroup("extra/run");
      summary_.steps = run.Attribute<std::int64_t>("steps");
      summary_.wall_s = run.Attribute<double>("wall_s");
    }
    if (!std::filesystem::exists(output_.file)) {
      Fail(output_.file, ": missing; it is needed to resume from ", checkpoint);
    }
    file_ = std::make_unique<io::H5File>(io::H5File::OpenReadWrite(output_.file));
    snapshots_ = std::make_unique<io::SnapshotWriter>(*file_, output_.Base(), true, world.step());
    for (const char* group : {"sensors", "summary"}) {
      if (file_->Exists(group)) file_->Delete(group);
    }
  } else {
    file_ = std::make_unique<io::H5File>(io::H5File::Create(output_.file));
    io::WriteH5mdHeader(*file_, {.author_name = "seedbed user"});
    file_->SetAttribute("seedbed_version", kVersion);
    file_->SetAttribute("kind", kind_);
    io::Group input = file_->CreateGroup("input");
    input.WriteString("config", scene_.config().Dump());
    input.WriteScalar<std::int64_t>("seed", static_cast<std::int64_t>(scene_.seed()));
    input.WriteString("seedbed_version", kVersion);
    io::Group tg = input.CreateGroup("templates");
    for (const auto& t : scene_.used_templates()) {
      io::Group g = tg.CreateGroup(t.name);
      std::vector<double> centres, radii;
      for (const auto& s : t.spheres) {
        centres.insert(centres.end(), {s.center.x(), s.center.y(), s.center.z()});
        radii.push_back(s.radius);
      }
      g.WriteMatrix("centre", centres, t.spheres.size(), 3).SetAttribute("unit", "m");
      g.WriteVector("radius", radii).SetAttribute("unit", "m");
      g.SetAttribute("volume_m3", t.volume);
      g.SetAttribute("principal_moments_m5",
                     std::vector<double>{t.principal_moments.x(), t.principal_moments.y(),
                                         t.principal_moments.z()});
    }
    RecordTimeStep();
    snapshots_ = std::make_unique<io::SnapshotWriter>(*file_, output_.Base());
  }
  next_snapshot_ = world.time();
  if (output_.snapshot_interval_s > 0) {
    next_snapshot_ =
        output_.snapshot_interval_s *
        (std::floor(world.time() / output_.snapshot_interval_s + 1e-9) + (resumed_ ? 1 : 0));
  }
  next_checkpoint_ = world.time() + output_.checkpoint_interval_s;
  summary_.threads = omp_get_max_threads();
  if (!resumed_) MaybeSnapshot(true);
}

RunContext::~RunContext() = default;

void RunContext::RecordTimeStep() {
  io::Group input = file_->OpenGroup("input");
  input.SetAttribute("dt_s", scene_.world().dt());
  const TimeStepReport& rep = scene_.time_step();
  if (rep.rayleigh_time > 0 && std::isfinite(rep.rayleigh_time)) {
    input.SetAttribute("time_step", rep.Describe());
  }
}

void RunContext::RestoreScenario(const std::function<void(const io::Group&)>& restore) {
  if (!resumed_) return;
  io::H5File cp = io::H5File::OpenRead(output_.CheckpointPath());
  if (!cp.Exists("extra/scenario")) {
    Fail(output_.CheckpointPath(), ": has no scenario state (written by another command?)");
  }
  restore(cp.OpenGroup("extra/scenario"));
}

void RunContext::ResetSummary() {
  summary_ = RunSummary{};
  summary_.threads = omp_get_max_threads();
  scene_.world().ResetStageTimes();
}

void RunContext::MaybeSnapshot(bool force) {
  const dynamics::World& world = scene_.world();
  if (world.step() == last_snapshot_step_) return;  // the final one may fall on an interval
  if (force ||
      (output_.snapshot_interval_s > 0 && world.time() + 0.5 * world.dt() >= next_snapshot_)) {
    if (!snapshots_->Write(world)) return;  // no particles yet: the first frame is still due
    last_snapshot_step_ = world.step();
    if (output_.snapshot_interval_s > 0) {
      while (next_snapshot_ <= world.time() + 0.5 * world.dt()) {
        next_snapshot_ += output_.snapshot_interval_s;
      }
    }
  }
}

void RunContext::WriteCheckpointNow() {
  const dynamics::World& world = scene_.world();
  file_->Flush();
  io::WriteCheckpoint(output_.CheckpointPath(), world,
                      {scene_.config().Dump(), scene_.seed(), kind_}, [&](io::Group& extra) {
                        io::Group r = extra.CreateGroup("recorder");
                        recorder_->Save(r);
                        io::Group run = extra.CreateGroup("run");
                        run.SetAttribute("steps", summary_.steps);
                        run.SetAttribute("wall_s", summary_.wall_s);
                        if (save_extra) {
                          io::Group s = extra.CreateGroup("scenario");
                          save_extra(s);
                        }
                      });
  log::Debug("checkpoint at t = ", world.time(), " s written to ", output_.CheckpointPath());
}

bool RunContext::Advance(double end_time, const std::string& label,
                         const std::function<bool(dynamics::World&)>& after_step,
                         std::int64_t steps) {
  dynamics::World& world = scene_.world();
  const std::int64_t total =
      steps >= 0 ? steps
                 : std::max<std::int64_t>(0, std::llround((end_time - world.time()) / world.dt()));
  Progress progress(label, static_cast<double>(total));
  // The steps and wall time so far go into the summary before each checkpoint, so that a run
  // resumed from it reports the whole run.
  auto t_mark = std::chrono::steady_clock::now();
  std::int64_t done_mark = 0;
  auto account = [&](std::int64_t steps_done) {
    const auto now = std::chrono::steady_clock::now();
    summary_.wall_s += std::chrono::duration<double>(now - t_mark).count();
    summary_.steps += steps_done - done_mark;
    t_mark = now;
    done_mark = steps_done;
  };
  bool interrupted = false;
  std::int64_t done = 0;
  for (; done < total; ++done) {
    world.Step();
    recorder_->AfterStep(world);
    MaybeSnapshot(false);
    const bool more = !after_step || after_step(world);
    if (output_.checkpoint_interval_s > 0 && world.time() + 0.5 * world.dt() >= next_checkpoint_) {
      account(done + 1);
      WriteCheckpointNow();
      next_checkpoint_ += output_.checkpoint_interval_s;
    }
    progress.Update(static_cast<double>(done + 1));
    if (!more) {
      ++done;
      break;
    }
    if (g_interrupted) {
      interrupted = true;
      ++done;
      break;
    }
  }
  account(done);
  summary_.simulated_s = world.time();
  summary_.spheres = world.store().NumSpheres();
  summary_.clumps = world.store().NumClumps();
  progress.Finish();
  world.store().CheckFinite();
  if (interrupted) {
    log::Info("stopped at t = ", world.time(), " s; writing a checkpoint to resume from");
    WriteCheckpointNow();
    return false;
  }
  return true;
}

void RunContext::Finish(bool completed) {
  dynamics::World& world = scene_.world();
  if (completed) MaybeSnapshot(true);
  const double contacts =
      world.store().NumSpheres() > 0
          ? 2.0 * world.last_stats().sphere_contacts / world.store().NumSpheres()
          : 0;
  const std::size_t peak = PeakRss();
  const double bytes = world.store().NumSpheres() > 0
                           ? static_cast<double>(peak > baseline_rss_ ? peak - baseline_rss_ : 0) /
                                 world.store().NumSpheres()
                           : 0;
  const auto& t = world.stage_times();
  const auto& list = world.neighbor_list();
  summary_line_ =
      summary_.Describe(t, contacts, bytes, list.num_builds(), list.num_partial_builds());
  {
    io::Group sensors = file_->CreateGroup("sensors");
    recorder_->Write(sensors);
    io::Group summary = file_->CreateGroup("summary");
    summary.SetAttribute("completed", static_cast<std::int64_t>(completed ? 1 : 0));
    summary.SetAttribute("steps", summary_.steps);
    summary.SetAttribute("wall_s", summary_.wall_s);
    summary.SetAttribute("time_s", world.time());
    summary.SetAttribute("spheres", static_cast<std::int64_t>(summary_.spheres));
    summary.SetAttribute("clumps", static_cast<std::int64_t>(summary_.clumps));
    summary.SetAttribute("threads", static_cast<std::int64_t>(summary_.threads));
    summary.SetAttribute("sphere_steps_per_s", summary_.SphereStepsPerSecond());
    summary.SetAttribute("stage_broadphase_s", t.broadphase);
    summary.SetAttribute("stage_narrowphase_s", t.narrowphase);
    summary.SetAttribute("stage_forces_s", t.forces);
    summary.SetAttribute("stage_sums_s", t.accumulate);
    summary.SetAttribute("stage_integration_s", t.integrate);
    summary.SetAttribute("neighbor_builds", list.num_builds());
    summary.SetAttribute("neighbor_partial_builds", list.num_partial_builds());
    summary.SetAttribute("peak_rss_bytes", static_cast<std::int64_t>(peak));
    summary.SetAttribute("bytes_per_sphere", bytes);
    summary.SetAttribute("removed_clumps", world.num_removed());
    summary.SetAttribute("line", summary_line_);
  }
  snapshots_->WriteSidecars();
  snapshots_.reset();
  file_->Close();
  if (completed && !output_.keep_checkpoint) std::filesystem::remove(output_.CheckpointPath());
}

}  // namespace seedbed::scenario
