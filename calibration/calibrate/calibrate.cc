#include "calibration/calibrate/calibrate.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include "calibration/calibrate/calibration_file.h"
#include "calibration/calibrate/interpolation.h"
#include "calibration/calibrate/least_squares.h"
#include "calibration/calibrate/lhs.h"
#include "calibration/calibrate/plot.h"
#include "seedbed/core/log.h"
#include "seedbed/core/progress.h"
#include "seedbed/io/atomic_file.h"
#include "seedbed/io/h5.h"
#include "seedbed/scenario/bed.h"
#include "seedbed/scenario/compaction.h"

namespace seedbed::calibration {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// FNV-1a of the run's overrides: names the work folder of a point by its parameter values.
std::string Hash(const std::vector<std::string>& parts) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& s : parts) {
    for (unsigned char c : s + "\n") h = (h ^ c) * 1099511628211ull;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%08llx", static_cast<unsigned long long>(h & 0xffffffffull));
  return buf;
}

std::string Fmt(double v, int digits = 4) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// What the calibration file records of each surrogate: kind and its cross-validation.
std::vector<SurrogateSummary> Summarise(const std::vector<std::unique_ptr<Surrogate>>& s) {
  std::vector<SurrogateSummary> out;
  for (const auto& m : s) {
    out.push_back({std::string(SurrogateKindName(m->Kind())), m->Describe(), m->Loo().rmse,
                   m->Loo().q2, m->Loo().max_abs, m->NoiseStd()});
  }
  return out;
}

class Driver {
 public:
  Driver(const Problem& p, const std::string& out, Executor& ex, const CalibrateOptions& o)
      : p_(p), out_(out), ex_(ex), options_(o), passes_(p.measurements.Passes()) {}

  CalibrationResult Run();

 private:
  int AddPoint(const Eigen::VectorXd& u, int round, const std::string& role);
  bool RunPending();
  void Observe(PointRecord& point) const;
  double Misfit(const PointRecord& point) const;
  std::vector<std::unique_ptr<Surrogate>> FitSurrogates(RoundRecord* round) const;
  Eigen::VectorXd Weights(const std::vector<std::unique_ptr<Surrogate>>& s) const;
  void Optimise(RoundRecord& round, const std::vector<std::unique_ptr<Surrogate>>& s);
  void Finalise();
  void Save();
  std::string PointDir(const PointRecord& point) const;
  DemJob BedJob(const PointRecord& point) const;
  DemJob PassJob(const PointRecord& point, std::size_t pass) const;
  void Cleanup(const PointRecord& point) const;
  int RunsUsed() const;

  const Problem& p_;
  std::string out_;
  Executor& ex_;
  CalibrateOptions options_;
  std::vector<PassCondition> passes_;
  std::vector<PointRecord> points_;
  std::vector<PointRecord> cached_;  // finished points of an earlier invocation
  std::vector<RoundRecord> rounds_;
  CalibrationResult result_;
  std::string status_ = "running";
  int started_runs_ = 0;  // DEM runs whose bed this invocation started
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

int Driver::RunsUsed() const {
  return static_cast<int>(std::count_if(
      points_.begin(), points_.end(), [](const PointRecord& q) { return q.status != "pending"; }));
}

std::string Driver::PointDir(const PointRecord& point) const {
  return (fs::path(p_.dem.work_dir) / ("p_" + Hash(p_.RunOverrides(point.theta)))).string();
}

DemJob Driver::BedJob(const PointRecord& point) const {
  DemJob j;
  j.kind = DemJob::Kind::kBed;
  j.config = p_.scenario_path;
  j.overrides = p_.RunOverrides(point.theta);
  j.out = PointDir(point) + "/bed.h5";
  j.log = PointDir(point) + "/bed.log";
  j.resume = fs::exists(j.CheckpointPath());
  return j;
}

DemJob Driver::PassJob(const PointRecord& point, std::size_t pass) const {
  DemJob j;
  j.kind = DemJob::Kind::kPass;
  j.config = p_.scenario_path;
  j.overrides = p_.RunOverrides(point.theta);
  j.bed = PointDir(point) + "/bed.h5";
  const std::string stem = StrCat(PointDir(point), "/v", Fmt(passes_[pass].speed_mps), "_h",
                                  Fmt(passes_[pass].depth_mm));
  j.out = stem + ".h5";
  j.log = stem + ".log";
  j.speed_mps = passes_[pass].speed_mps;
  j.depth_mm = passes_[pass].depth_mm;
  j.resume = fs::exists(j.CheckpointPath());
  return j;
}

void Driver::Cleanup(const PointRecord& point) const {
  if (p_.dem.keep_files) return;
  std::error_code ec;
  fs::remove_all(PointDir(point), ec);
}

int Driver::AddPoint(const Eigen::VectorXd& u, int round, const std::string& role) {
  PointRecord point;
  point.round = round;
  point.role = role;
  point.u = u.cwiseMax(0).cwiseMin(1);
  point.theta = ToPhysical(p_.params, point.u);
  for (const auto& c : cached_) {
    if (c.u.size() == point.u.size() && (c.u - point.u).cwiseAbs().maxCoeff() < 1e-12) {
      point.status = c.status;
      point.message = c.message;
      point.bed_surface_mm = c.bed_surface_mm;
      point.bed_solid_fraction = c.bed_solid_fraction;
      point.bed_wall_s = c.bed_wall_s;
      point.clumps = c.clumps;
      point.passes = c.passes;
      point.observations = c.observations;
      point.setpoint_depth_mm = c.setpoint_depth_mm;
      point.wall_s = c.wall_s;
      // The DEM results are what is reused; the observations follow from them again (the
      // measured set points may have changed since).
      if (point.Done() && point.passes.size() == passes_.size()) Observe(point);
      break;
    }
  }
  points_.push_back(point);
  return static_cast<int>(points_.size()) - 1;
}

void Driver::Observe(PointRecord& point) const {
  const Measurements& m = p_.measurements;
  const int n = p_.NumObservations();
  point.observations.resize(n);
  point.setpoint_depth_mm = Eigen::VectorXd::Constant(n, kNaN);
  auto pass_index = [&](double v, double h) {
    const auto it = std::find(passes_.begin(), passes_.end(), PassCondition{v, h});
    SEEDBED_ASSERT(it != passes_.end());
    return static_cast<std::size_t>(it - passes_.begin());
  };
  auto sc_of = [&](const PassRecord& r) {
    return m.sc == ScDefinition::kMeanOfMax ? r.SC_mean_kPa : r.SC_kPa;
  };
  for (int k = 0; k < n; ++k) {
    const Observation& o = m.observations[k];
    const Condition& c = m.conditions[o.condition];
    if (!c.setpoint) {
      const PassRecord& r = point.passes[pass_index(c.speed_mps, c.depth_mm)];
      point.observations(k) = o.quantity == Quantity::kSC ? sc_of(r) : r.Fn0_N;
      continue;
    }
    std::vector<double> fn0, sc;
    for (double h : m.setpoint_depths_mm) {
      const PassRecord& r = point.passes[pass_index(c.speed_mps, h)];
      fn0.push_back(r.Fn0_N);
      sc.push_back(sc_of(r));
    }
    const SetpointDepth d = DepthForForce(m.setpoint_depths_mm, fn0, c.force_setpoint_N);
    if (d.extrapolated) {
      log::Warning("calibrate: ", c.Label(), ": the set point lies beyond the deepest pass (",
                   m.setpoint_depths_mm.back(), " mm); extrapolated to ", Fmt(d.depth_mm), " mm");
    }
    point.setpoint_depth_mm(k) = d.depth_mm;
    point.observations(k) = Pchip(m.setpoint_depths_mm, sc)(d.depth_mm);
  }
}

double Driver::Misfit(const PointRecord& point) const {
  if (!point.Done()) return kNaN;
  double chi2 = 0;
  for (int k = 0; k < p_.NumObservations(); ++k) {
    const Observation& o = p_.measurements.observations[k];
    const double r = (point.observations(k) - o.value) / o.std;
    chi2 += r * r;
  }
  return chi2;
}

bool Driver::RunPending() {
  std::vector<int> todo;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (points_[i].status == "pending") todo.push_back(static_cast<int>(i));
  }
  if (todo.empty()) return true;
  enum State { kToDo, kRunning, kDone };
  std::map<int, State> bed_state;
  std::map<int, std::vector<State>> pass_state;
  int total_jobs = 0, done_jobs = 0;

  auto fail = [&](int i, const std::string& what) {
    PointRecord& point = points_[i];
    if (point.status == "failed") return;
    point.status = "failed";
    point.message = what;
    log::Warning("calibrate: DEM run ", i, " failed: ", what);
    Save();
  };
  auto read_bed = [&](int i, double wall_s) {
    PointRecord& point = points_[i];
    const scenario::BedReport r = scenario::ReadBedReport(BedJob(point).out);
    point.bed_surface_mm = r.surface_height * 1e3;
    point.bed_solid_fraction = r.solid_fraction;
    point.clumps = r.clumps;
    point.bed_wall_s = wall_s;
    point.wall_s += wall_s;
    bed_state[i] = kDone;
  };
  auto read_pass = [&](int i, std::size_t j, double wall_s) {
    PointRecord& point = points_[i];
    io::H5File f = io::H5File::OpenRead(PassJob(point, j).out);
    const scenario::CompactionResult c = scenario::ReadCompactionResult(f.OpenGroup("compaction"));
    PassRecord& r = point.passes[j];
    r.Fn0_N = c.Fn0_N;
    r.Fn0_std_N = c.Fn0_std_N;
    r.SC_kPa = c.SC_kPa;
    r.SC_mean_kPa = c.SC_mean_kPa;
    r.SC_std_kPa = c.SC_std_kPa;
    r.wall_s = wall_s > 0 ? wall_s : c.wall_s;
    point.wall_s += r.wall_s;
    pass_state[i][j] = kDone;
    const auto& ps = pass_state[i];
    if (std::all_of(ps.begin(), ps.end(), [](State st) { return st == kDone; })) {
      Observe(point);
      point.status = "done";
      log::Info("calibrate: DEM run ", i, " done: chi2 = ", Fmt(Misfit(point)), " (",
                FormatDuration(point.wall_s), ")");
      Save();
      Cleanup(point);
    }
  };

  // What an earlier, interrupted invocation finished already is read from its files.
  for (int i : todo) {
    PointRecord& point = points_[i];
    fs::create_directories(PointDir(point));
    point.passes.assign(passes_.size(), PassRecord{});
    point.wall_s = 0;
    pass_state[i].assign(passes_.size(), kToDo);
    bed_state[i] = kToDo;
    total_jobs += 1 + static_cast<int>(passes_.size());
    try {
      if (!JobOutputComplete(BedJob(point))) continue;
      read_bed(i, 0);
      ++done_jobs;
      for (std::size_t j = 0; j < passes_.size() && point.status == "pending"; ++j) {
        if (!JobOutputComplete(PassJob(point, j))) continue;
        read_pass(i, j, 0);
        ++done_jobs;
      }
    } catch (const Error& e) {
      fail(i, e.what());
    }
  }
  log::Info("calibrate: ", todo.size(), " DEM run", todo.size() == 1 ? "" : "s", " (a bed and ",
            passes_.size(), " pass", passes_.size() == 1 ? "" : "es", " each) on ", ex_.Describe());
  Progress progress("calibrate", total_jobs, "jobs", 30);
  progress.Update(done_jobs);
  struct Ticket {
    int point;
    int pass;  // -1: the bed
  };
  std::map<int, Ticket> tickets;
  std::set<std::pair<int, int>> retried;  // (point, pass) started again after a failed resume
  int next_ticket = 0;
  bool stopping = false;
  while (true) {
    while (!stopping && !StopRequested() && ex_.Running() < ex_.Slots()) {
      // Passes of points whose bed exists first (so that points finish early), then new beds.
      int pick = -1, pick_pass = -1;
      for (int i : todo) {
        if (points_[i].status != "pending" || bed_state[i] != kDone) continue;
        const auto& ps = pass_state[i];
        const auto it = std::find(ps.begin(), ps.end(), kToDo);
        if (it == ps.end()) continue;
        pick = i;
        pick_pass = static_cast<int>(it - ps.begin());
        break;
      }
      const bool may_start = options_.max_new_runs < 0 || started_runs_ < options_.max_new_runs;
      if (pick < 0 && may_start) {
        for (int i : todo) {
          if (points_[i].status == "pending" && bed_state[i] == kToDo) {
            pick = i;
            break;
          }
        }
      }
      if (pick < 0) break;
      if (pick_pass < 0) {
        bed_state[pick] = kRunning;
        ++started_runs_;
      } else {
        pass_state[pick][pick_pass] = kRunning;
      }
      tickets[next_ticket] = {pick, pick_pass};
      ex_.Start(next_ticket++,
                pick_pass < 0 ? BedJob(points_[pick]) : PassJob(points_[pick], pick_pass));
    }
    if (ex_.Running() == 0) break;
    const auto [ticket, outcome] = ex_.Wait();
    const Ticket t = tickets.at(ticket);
    tickets.erase(ticket);
    if (outcome.status == JobStatus::kInterrupted) {
      stopping = true;
      continue;
    }
    ++done_jobs;
    progress.Update(done_jobs, StrCat("run ", t.point));
    PointRecord& point = points_[t.point];
    if (outcome.status == JobStatus::kFailed) {
      const DemJob job = t.pass < 0 ? BedJob(point) : PassJob(point, t.pass);
      if (job.resume && retried.insert({t.point, t.pass}).second) {
        // Resuming from the checkpoint failed: start this job again from the beginning.
        log::Warning("calibrate: DEM run ", t.point, ": resuming ", job.Describe(), " failed (",
                     outcome.message, "); starting it again");
        std::error_code ec;
        fs::remove(job.CheckpointPath(), ec);
        fs::remove(job.out, ec);
        if (t.pass < 0) {
          bed_state[t.point] = kToDo;
        } else {
          pass_state[t.point][t.pass] = kToDo;
        }
        --done_jobs;
        continue;
      }
      fail(t.point, StrCat(job.Describe(), ": ", outcome.message));
      continue;
    }
    if (point.status != "pending") continue;
    try {
      if (t.pass < 0) {
        read_bed(t.point, outcome.wall_s);
      } else {
        read_pass(t.point, static_cast<std::size_t>(t.pass), outcome.wall_s);
      }
    } catch (const Error& e) {
      fail(t.point, e.what());
    }
  }
  const bool complete =
      std::none_of(todo.begin(), todo.end(), [&](int i) { return points_[i].status == "pending"; });
  progress.Finish(complete ? "" : "stopped");
  return complete;
}

std::vector<std::unique_ptr<Surrogate>> Driver::FitSurrogates(RoundRecord* round) const {
  std::vector<int> done;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (points_[i].Done()) done.push_back(static_cast<int>(i));
  }
  const int np = p_.NumParams(), no = p_.NumObservations();
  Eigen::MatrixXd x(done.size(), np);
  Eigen::MatrixXd y(done.size(), no);
  for (std::size_t r = 0; r < done.size(); ++r) {
    x.row(r) = points_[done[r]].u.transpose();
    y.row(r) = points_[done[r]].observations.transpose();
  }
  std::vector<std::unique_ptr<Surrogate>> s;
  for (int k = 0; k < no; ++k) {
    SurrogateOptions o = p_.surrogate;
    o.seed = p_.design.seed + static_cast<std::uint64_t>(k);
    s.push_back(
        FitSurrogate(x, y.col(k), p_.measurements.Label(p_.measurements.observations[k]), o));
  }
  if (round) {
    round->fitted_points = static_cast<int>(done.size());
    round->surrogates = Summarise(s);
  }
  return s;
}

Eigen::VectorXd Driver::Weights(const std::vector<std::unique_ptr<Surrogate>>& s) const {
  Eigen::VectorXd sigma(p_.NumObservations());
  for (int k = 0; k < p_.NumObservations(); ++k) {
    const double meas = p_.measurements.observations[k].std;
    const double noise = p_.include_noise ? s[k]->NoiseStd() : 0.0;
    sigma(k) = std::sqrt(meas * meas + noise * noise);
  }
  return sigma;
}

LeastSquaresProblem MakeProblem(const Problem& p, const std::vector<std::unique_ptr<Surrogate>>& s,
                                const Eigen::VectorXd& sigma) {
  LeastSquaresProblem lsq;
  for (const auto& m : s) lsq.models.push_back(m.get());
  lsq.target.resize(p.NumObservations());
  for (int k = 0; k < p.NumObservations(); ++k)
    lsq.target(k) = p.measurements.observations[k].value;
  lsq.sigma = sigma;
  return lsq;
}

void Driver::Optimise(RoundRecord& round, const std::vector<std::unique_ptr<Surrogate>>& s) {
  round.sigma = Weights(s);
  const LeastSquaresProblem lsq = MakeProblem(p_, s, round.sigma);
  // Starts: the previous optimum, the best runs so far, the centre, and a small design.
  std::vector<Eigen::VectorXd> starts;
  if (!rounds_.empty() && rounds_.back().optimum_u.size())
    starts.push_back(rounds_.back().optimum_u);
  std::vector<std::pair<double, int>> ranked;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (points_[i].Done()) ranked.push_back({Misfit(points_[i]), static_cast<int>(i)});
  }
  std::sort(ranked.begin(), ranked.end());
  for (std::size_t i = 0; i < std::min<std::size_t>(3, ranked.size()); ++i) {
    starts.push_back(points_[ranked[i].second].u);
  }
  starts.push_back(Eigen::VectorXd::Constant(p_.NumParams(), 0.5));
  const int extra = std::max(0, p_.optimiser_starts - static_cast<int>(starts.size()));
  if (extra > 0) {
    LhsOptions lo;
    lo.seed = p_.design.seed + 1000 + static_cast<std::uint64_t>(round.index);
    const Eigen::MatrixXd d = LatinHypercube(extra, p_.NumParams(), lo);
    for (Eigen::Index r = 0; r < d.rows(); ++r) starts.push_back(d.row(r).transpose());
  }
  const LeastSquaresFit fit = MinimiseLeastSquares(lsq, starts);
  round.optimum_u = fit.u;
  round.optimum_theta = ToPhysical(p_.params, fit.u);
  round.predicted = fit.predicted;
  round.chi2_surrogate = fit.chi2;
}

void Driver::Finalise() {
  // The optimum whose confirmation had the lowest misfit.
  int best = -1;
  for (std::size_t r = 0; r < rounds_.size(); ++r) {
    const double c = rounds_[r].chi2_confirmed;
    if (std::isfinite(c) && (best < 0 || c < rounds_[best].chi2_confirmed))
      best = static_cast<int>(r);
  }
  if (best < 0)
    Fail("calibrate: no confirmation run succeeded (see the failed runs in ", out_, ")");
  const RoundRecord& chosen = rounds_[best];
  CalibrationResult& res = result_;
  res.chosen_round = best;
  res.chosen_point = chosen.confirm_point;
  res.theta = chosen.optimum_theta;
  // Uncertainty at that optimum with the surrogates of every run made.
  const auto s = FitSurrogates(nullptr);
  res.surrogates = Summarise(s);
  const Eigen::VectorXd sigma = Weights(s);
  const LeastSquaresProblem lsq = MakeProblem(p_, s, sigma);
  LeastSquaresFit at = EvaluateLeastSquares(lsq, chosen.optimum_u);
  const int n = p_.NumObservations(), np = p_.NumParams();
  res.covariance_scale = 1;
  if (p_.ScaleCovariance()) {
    if (n > np) {
      res.covariance_scale = at.chi2 / (n - np);
    } else {
      log::Warning(
          "calibrate: as many observations as parameters: the covariance cannot be "
          "scaled by the residuals; it assumes the given (or relative) std");
    }
  }
  Eigen::MatrixXd cov_u = at.covariance * res.covariance_scale;
  Eigen::MatrixXd fisher = at.fisher / res.covariance_scale;
  std::vector<bool> at_bound(np);
  for (int j = 0; j < np; ++j) {
    at_bound[j] = chosen.optimum_u(j) < 1e-6 || chosen.optimum_u(j) > 1 - 1e-6;
  }
  res.identifiability =
      AnalyseIdentifiability(p_.params, chosen.optimum_u, cov_u, fisher, at_bound);
  if (!at.covariance_message.empty()) res.identifiability.report += at.covariance_message + "\n";
  const PointRecord& confirm = points_[chosen.confirm_point];
  res.measured.resize(n);
  res.sigma.resize(n);
  for (int k = 0; k < n; ++k) {
    res.measured(k) = p_.measurements.observations[k].value;
    res.sigma(k) = p_.measurements.observations[k].std;
  }
  res.simulated = confirm.observations;
  res.surrogate = at.predicted;
  res.chi2 = Misfit(confirm);
  // Relative to the measured value, over the observations where it is not zero (a probe SC of 0
  // has no relative error); 0 when there is none.
  double sum2 = 0;
  int counted = 0;
  for (Eigen::Index i = 0; i < res.measured.size(); ++i) {
    if (res.measured(i) == 0) continue;
    const double rel = (res.simulated(i) - res.measured(i)) / res.measured(i);
    sum2 += rel * rel;
    ++counted;
  }
  res.rms_relative = counted > 0 ? std::sqrt(sum2 / counted) : 0;
  res.material_yaml =
      MaterialYaml(p_, res.theta,
                   StrCat("Calibrated by `seedbed calibrate ", p_.config_path, "` (", out_,
                          ")\nmisfit chi2 = ", Fmt(res.chi2), " over ", n, " observations; round ",
                          best, ", DEM run ", res.chosen_point, "\n"));
}

void Driver::Save() {
  result_.dem_runs = RunsUsed();
  result_.dem_wall_s = 0;
  for (const auto& q : points_) result_.dem_wall_s += q.wall_s;
  result_.wall_s = Since(start_);
  WriteCalibrationFile(out_, p_, points_, rounds_, result_, status_);
}

CalibrationResult Driver::Run() {
  const int np = p_.NumParams();
  if (fs::exists(out_)) {
    if (!options_.resume) {
      Fail(out_, " exists: continue it with --resume, or remove it to start again");
    }
    CheckCalibrationFile(out_, p_);
    cached_ = ReadCalibrationPoints(out_, p_);
    int done = 0;
    for (const auto& c : cached_) done += c.Done() ? 1 : 0;
    log::Info("calibrate: resuming ", out_, ": ", cached_.size(), " finished DEM runs (", done,
              " done)");
  } else if (options_.resume) {
    log::Info("calibrate: --resume: ", out_, " does not exist yet; starting");
  }
  fs::create_directories(p_.dem.work_dir);
  InstallStopHandlers();

  // Step 1: the initial design.
  LhsOptions lo;
  lo.seed = p_.design.seed;
  lo.exchanges = p_.design.exchanges;
  const Eigen::MatrixXd design = LatinHypercube(p_.design.initial_points, np, lo);
  RoundRecord round;
  round.index = 0;
  round.box_lower = Eigen::VectorXd::Zero(np);
  round.box_upper = Eigen::VectorXd::Ones(np);
  for (Eigen::Index r = 0; r < design.rows(); ++r) {
    round.design_points.push_back(AddPoint(design.row(r).transpose(), 0, "design"));
  }
  log::Info("calibrate: round 0: Latin hypercube of ", design.rows(), " points in ", np,
            " parameters (min distance ", Fmt(MinDistance(design), 3), " in unit coordinates)");
  Save();
  double best_chi2 = std::numeric_limits<double>::infinity();
  while (true) {
    if (!RunPending()) {
      status_ = "stopped";
      rounds_.push_back(round);
      Save();
      log::Info("calibrate: stopped; run the same command with --resume to continue");
      return result_;
    }
    // Too many failures mean a problem with the scenario or the bounds, not bad luck.
    int failed = 0, done = 0;
    for (int i : round.design_points) {
      failed += points_[i].status == "failed" ? 1 : 0;
      done += points_[i].Done() ? 1 : 0;
    }
    if (round.confirm_point < 0 && failed * 2 > static_cast<int>(round.design_points.size())) {
      std::string first;
      for (int i : round.design_points) {
        if (points_[i].status == "failed") {
          first = points_[i].message;
          break;
        }
      }
      status_ = "failed";
      Save();
      Fail("calibrate: ", failed, " of ", round.design_points.size(), " DEM runs of round ",
           round.index, " failed; the first: ", first);
    }
    if (round.confirm_point < 0) {
      // Steps 2 and 3: surrogates and least squares; then the confirmation run.
      const auto s = FitSurrogates(&round);
      for (int k = 0; k < p_.NumObservations(); ++k) {
        log::Info("calibrate: surrogate ", p_.measurements.Label(p_.measurements.observations[k]),
                  ": ", round.surrogates[k].description, "; LOO rmse ",
                  Fmt(round.surrogates[k].loo_rmse, 3), " Q2 ", Fmt(round.surrogates[k].loo_q2, 3));
      }
      Optimise(round, s);
      std::string theta;
      for (int j = 0; j < np; ++j) {
        theta += StrCat(j ? ", " : "", p_.params[j].name, " = ", Fmt(round.optimum_theta(j)));
      }
      log::Info("calibrate: round ", round.index, " optimum on the surrogates: ", theta, " (chi2 ",
                Fmt(round.chi2_surrogate), "); confirming with a DEM run");
      round.confirm_point = AddPoint(round.optimum_u, round.index, "confirm");
      Save();
      continue;
    }
    // Step 4: the confirmed misfit decides whether to refine.
    const PointRecord& confirm = points_[round.confirm_point];
    round.chi2_confirmed = Misfit(confirm);
    log::Info("calibrate: round ", round.index, " confirmed: chi2 = ", Fmt(round.chi2_confirmed),
              confirm.Done() ? "" : StrCat(" (the run failed: ", confirm.message, ")"));
    std::string stop;
    const double improvement = std::isfinite(best_chi2) && std::isfinite(round.chi2_confirmed)
                                   ? (best_chi2 - round.chi2_confirmed) / best_chi2
                                   : 1.0;
    if (std::isfinite(round.chi2_confirmed) && round.chi2_confirmed < best_chi2) {
      best_chi2 = round.chi2_confirmed;
    }
    const int remaining = p_.budget - static_cast<int>(points_.size());
    if (round.index > 0 && improvement < p_.refine.min_improvement) {
      stop = StrCat("the confirmed misfit improved by ", Fmt(100 * improvement, 3), " % (< ",
                    Fmt(100 * p_.refine.min_improvement, 3), " %)");
    } else if (round.index >= p_.refine.max_rounds) {
      stop = StrCat("refine.max_rounds = ", p_.refine.max_rounds, " reached");
    } else if (remaining < 2) {
      stop = StrCat("the budget of ", p_.budget, " DEM runs is spent");
    }
    if (!stop.empty()) {
      round.note = stop;
      rounds_.push_back(round);
      log::Info("calibrate: stopping after round ", round.index, ": ", stop);
      break;
    }
    rounds_.push_back(round);
    // The next round: a smaller design around the optimum (maximin with the runs inside it).
    RoundRecord next;
    next.index = round.index + 1;
    const double half = 0.5 * std::pow(p_.refine.shrink, next.index);
    next.box_lower.resize(np);
    next.box_upper.resize(np);
    for (int j = 0; j < np; ++j) {
      const double lo_j = std::clamp(round.optimum_u(j) - half, 0.0, std::max(0.0, 1 - 2 * half));
      next.box_lower(j) = lo_j;
      next.box_upper(j) = std::min(1.0, lo_j + 2 * half);
    }
    const Eigen::VectorXd width = next.box_upper - next.box_lower;
    std::vector<Eigen::VectorXd> inside;
    for (const auto& q : points_) {
      const Eigen::VectorXd z = (q.u - next.box_lower).cwiseQuotient(width);
      if ((z.array() >= 0).all() && (z.array() <= 1).all()) inside.push_back(z);
    }
    Eigen::MatrixXd existing(inside.size(), np);
    for (std::size_t i = 0; i < inside.size(); ++i) existing.row(i) = inside[i].transpose();
    const int m = std::min(p_.refine.points, remaining - 1);
    LhsOptions ro;
    ro.seed = p_.design.seed + static_cast<std::uint64_t>(next.index);
    ro.exchanges = p_.design.exchanges;
    const Eigen::MatrixXd d = LatinHypercube(m, np, ro, existing);
    for (Eigen::Index r = 0; r < d.rows(); ++r) {
      const Eigen::VectorXd u = next.box_lower + d.row(r).transpose().cwiseProduct(width);
      next.design_points.push_back(AddPoint(u, next.index, "design"));
    }
    log::Info("calibrate: round ", next.index, ": ", m,
              " points around the optimum (box half-width ", Fmt(100 * half, 3),
              " % of the range)");
    round = next;
    Save();
  }
  // Step 5: uncertainty at the chosen optimum; step 6: material file and plots.
  Finalise();
  status_ = "done";
  result_.complete = true;
  Save();
  io::WriteFileAtomically(p_.material_out, [&](const std::string& tmp) {
    std::ofstream f(tmp);
    f << result_.material_yaml;
    if (!f) Fail("cannot write ", p_.material_out);
  });
  if (options_.plots && p_.plots_dir != "none") {
    try {
      result_.plots = PlotCalibration(out_, p_.plots_dir);
    } catch (const Error& e) {
      log::Warning("calibrate: plots: ", e.what());
    }
  }
  return result_;
}

}  // namespace

std::string CalibrationResult::Summary(const Problem& p) const {
  std::string s;
  if (!complete) return "calibration stopped; resume with --resume\n";
  const Identifiability& id = identifiability;
  s += StrCat("calibrated parameters (round ", chosen_round, ", DEM run ", chosen_point, "):\n");
  for (int j = 0; j < p.NumParams(); ++j) {
    s +=
        StrCat("  ", p.params[j].name, " = ", Fmt(theta(j)), " +- ", Fmt(id.std(j), 2),
               p.params[j].unit.empty() ? "" : " " + p.params[j].unit, "  [", id.verdict[j], "]\n");
  }
  if (id.correlation.size()) {
    s += "correlations:\n";
    for (int i = 0; i < p.NumParams(); ++i) {
      s += "  ";
      for (int j = 0; j < p.NumParams(); ++j)
        s += StrCat(j ? " " : "", Fmt(id.correlation(i, j), 2));
      s += StrCat("  ", p.params[i].name, "\n");
    }
  }
  s += StrCat("observations (measured, DEM at the optimum, surrogate, std):\n");
  for (int k = 0; k < p.NumObservations(); ++k) {
    s += StrCat("  ", p.measurements.Label(p.measurements.observations[k]), ": ", Fmt(measured(k)),
                "  ", Fmt(simulated(k)), "  ", Fmt(surrogate(k)), "  +-", Fmt(sigma(k), 3), "\n");
  }
  if (surrogates.size() == static_cast<std::size_t>(p.NumObservations())) {
    s += StrCat("surrogates over all ", dem_runs, " runs (leave-one-out cross-validation):\n");
    for (int k = 0; k < p.NumObservations(); ++k) {
      const SurrogateSummary& m = surrogates[k];
      s += StrCat("  ", p.measurements.Label(p.measurements.observations[k]), ": ", m.kind,
                  ", LOO rmse ", Fmt(m.loo_rmse, 3), " (Q2 ", Fmt(m.loo_q2, 3), ", largest ",
                  Fmt(m.loo_max_abs, 3), "), noise ", Fmt(m.noise_std, 3), "\n");
    }
  }
  s += StrCat("misfit chi2 = ", Fmt(chi2), " over ", p.NumObservations(), " observations, rms ",
              Fmt(100 * rms_relative, 3), " %",
              covariance_scale != 1
                  ? StrCat("; covariance scaled by chi2/(n-p) = ", Fmt(covariance_scale, 3))
                  : "",
              "\n");
  s += StrCat("DEM runs: ", dem_runs, " (", FormatDuration(dem_wall_s), " of job time); wall time ",
              FormatDuration(wall_s), "\n");
  s += "identifiability:\n" + id.report;
  return s;
}

std::string MaterialYaml(const Problem& problem, const Eigen::VectorXd& theta,
                         const std::string& header) {
  std::vector<std::string> overrides = problem.scenario_overrides;
  for (std::size_t i = 0; i < problem.params.size(); ++i) {
    for (const auto& k : problem.params[i].keys) overrides.push_back(k + "=" + Fmt(theta(i), 6));
  }
  const Config root = Config::LoadFile(problem.scenario_path, overrides);
  YAML::Node materials = YAML::Clone(root.Node()["materials"]);
  YAML::Node contact = YAML::Clone(root.Node()["contact"]);
  if (contact["plugins"] && contact["plugins"].IsSequence()) {
    // Plugin paths are relative to the scenario's folder; the material file lives elsewhere.
    for (std::size_t i = 0; i < contact["plugins"].size(); ++i) {
      fs::path pth(contact["plugins"][i].as<std::string>());
      if (pth.is_relative()) pth = fs::path(problem.scenario_path).parent_path() / pth;
      contact["plugins"][i] = pth.lexically_normal().string();
    }
  }
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "materials" << YAML::Value << materials << YAML::Key
    << "contact" << YAML::Value << contact << YAML::EndMap;
  std::string text;
  std::size_t start = 0;
  while (start < header.size()) {
    const std::size_t end = header.find('\n', start);
    text += "# " +
            header.substr(start, end == std::string::npos ? std::string::npos : end - start) + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
  text += "# Use it as it is (seedbed bed THIS_FILE) or from any config: include: [THIS_FILE]\n";
  std::string names;
  for (std::size_t i = 0; i < problem.params.size(); ++i) {
    text += StrCat("#   ", problem.params[i].name, " = ", Fmt(theta(i), 6), "\n");
  }
  return text + e.c_str() + "\n";
}

CalibrationResult Calibrate(const Problem& problem, const std::string& out, Executor& executor,
                            const CalibrateOptions& options) {
  Driver d(problem, out, executor, options);
  return d.Run();
}

}  // namespace seedbed::calibration
