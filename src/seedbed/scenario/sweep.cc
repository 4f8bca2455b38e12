#include "seedbed/scenario/sweep.h"

#include <fcntl.h>
#include <omp.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>
#include <thread>

#include "seedbed/core/log.h"
#include "seedbed/core/progress.h"
#include "seedbed/core/version.h"
#include "seedbed/io/atomic_file.h"
#include "seedbed/io/csv.h"
#include "seedbed/io/h5.h"
#include "seedbed/scenario/bed.h"
#include "seedbed/scenario/run_context.h"
#include "seedbed/scenario/scene.h"

#ifdef SEEDBED_HAVE_MPI
// The C API only (the build links MPI::MPI_C): no OpenMPI/MPICH C++ bindings.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

extern char** environ;

namespace seedbed::scenario {

namespace fs = std::filesystem;
using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Grid, names, rows

SweepGrid SweepGrid::FromConfig(const Config& root) {
  SweepGrid g;
  Config s = root.ChildOrEmpty("sweep");
  g.depths_mm = s.Get<std::vector<double>>("depths_mm", g.depths_mm);
  g.speeds_mps = s.Get<std::vector<double>>("speeds_mps", g.speeds_mps);
  auto check = [&](const std::vector<double>& v, const char* key, bool zero_allowed) {
    if (v.empty()) Fail(root.Origin(), ": ", s.KeyPath(key), ": empty list");
    std::set<double> seen;
    for (double x : v) {
      if (!std::isfinite(x) || x < 0 || (!zero_allowed && x == 0)) {
        Fail(root.Origin(), ": ", s.KeyPath(key), ": ", x, ": must be ",
             zero_allowed ? ">= 0" : "> 0");
      }
      if (!seen.insert(x).second)
        Fail(root.Origin(), ": ", s.KeyPath(key), ": ", x, " is given twice");
    }
  };
  check(g.depths_mm, "depths_mm", true);
  check(g.speeds_mps, "speeds_mps", false);
  return g;
}

// The shortest text that reads back as the same double: distinct grid values get distinct
// names (0.6 and 0.6000001 m/s), the usual ones stay short (40, 12.5, 0.45).
static std::string Shortest(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string PointName(double depth_mm, double speed_mps) {
  return StrCat("h", Shortest(depth_mm), "mm_v", Shortest(speed_mps), "mps");
}

const char* PointStatusName(PointStatus status) {
  switch (status) {
    case PointStatus::kPending:
      return "pending";
    case PointStatus::kDone:
      return "done";
    case PointStatus::kFailed:
      return "failed";
    case PointStatus::kStopped:
      return "stopped";
  }
  return "?";
}

SweepPaths SweepPaths::For(const std::string& out, const std::string& bed) {
  if (out.size() < 4 || out.substr(out.size() - 3) != ".h5") {
    Fail("--out ", out, ": the sweep file must end in .h5");
  }
  SweepPaths p;
  p.out = out;
  const std::string base = out.substr(0, out.size() - 3);
  p.csv = base + ".csv";
  p.bed = bed.empty() ? base + "_bed.h5" : bed;
  p.points_dir = base + "_points";
  p.config = (fs::path(p.points_dir) / "config.yaml").string();
  return p;
}

std::string SweepPaths::PassFile(const std::string& point_name) const {
  return (fs::path(points_dir) / (point_name + ".h5")).string();
}

double MeanStandardError(std::span<const double> x, double* effective) {
  const std::size_t n = x.size();
  if (n < 2) Fail("standard error of a mean: need at least 2 samples, got ", n);
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double c0 = 0;
  for (std::size_t i = 0; i < n; ++i) c0 += (x[i] - mean) * (x[i] - mean);
  const double n_eff = EffectiveSamples(x);
  if (effective != nullptr) *effective = n_eff;
  const double s = std::sqrt(c0 / (n - 1));
  return s / std::sqrt(n_eff);
}

SweepRow SweepRow::FromResult(const CompactionResult& r) {
  SweepRow row;
  row.speed_mps = r.speed_mps;
  row.depth_mm = r.depth_mm;
  row.Fn0_N = r.Fn0_N;
  row.Fn_std_N = r.Fn0_std_N;
  std::vector<double> window;
  for (std::size_t k = 0; k < r.time_s.size(); ++k) {
    if (r.time_s[k] >= r.window.t1 && r.time_s[k] <= r.window.t2) window.push_back(r.Fn_N[k]);
  }
  row.Fn0_samples = static_cast<double>(window.size());
  if (window.size() >= 2) {
    row.Fn0_std_N = MeanStandardError(window, &row.Fn0_effective_samples);
  }
  row.SC_kPa = r.SC_kPa;
  row.SC_mean_kPa = r.SC_mean_kPa;
  row.SC_probe_std_kPa = r.SC_std_kPa;
  row.probes = static_cast<double>(r.SC_probe_kPa.size());
  row.SC_std_kPa = row.probes > 0 ? r.SC_std_kPa / std::sqrt(row.probes) : 0;
  row.draught_N = r.draught_mean_N;
  row.t1_s = r.window.t1;
  row.t2_s = r.window.t2;
  row.Fn_slope_N_per_m = r.Fn_trend.slope;
  row.Fn_rise = r.Fn_trend.rise;
  row.Fn_rise_se = r.Fn_trend.rise_se;
  row.wall_s = r.wall_s;
  row.steps = static_cast<double>(r.steps);
  row.spheres = r.spheres;
  row.sphere_steps_per_s = r.SphereStepsPerSecond();
  return row;
}

namespace {

struct Column {
  const char* name;
  double SweepRow::*member;
  const char* unit;
};

// The numeric /results datasets, in order; docs/scenario.md describes each.
constexpr Column kColumns[] = {
    {"speed_mps", &SweepRow::speed_mps, "m/s"},
    {"depth_mm", &SweepRow::depth_mm, "mm"},
    {"Fn0_N", &SweepRow::Fn0_N, "N"},
    {"Fn0_std_N", &SweepRow::Fn0_std_N, "N"},
    {"SC_kPa", &SweepRow::SC_kPa, "kPa"},
    {"SC_std_kPa", &SweepRow::SC_std_kPa, "kPa"},
    {"Fn_std_N", &SweepRow::Fn_std_N, "N"},
    {"Fn0_samples", &SweepRow::Fn0_samples, "1"},
    {"Fn0_effective_samples", &SweepRow::Fn0_effective_samples, "1"},
    {"SC_probe_std_kPa", &SweepRow::SC_probe_std_kPa, "kPa"},
    {"SC_mean_kPa", &SweepRow::SC_mean_kPa, "kPa"},
    {"probes", &SweepRow::probes, "1"},
    {"draught_N", &SweepRow::draught_N, "N"},
    {"t1_s", &SweepRow::t1_s, "s"},
    {"t2_s", &SweepRow::t2_s, "s"},
    {"Fn_slope_N_per_m", &SweepRow::Fn_slope_N_per_m, "N/m"},
    {"Fn_rise", &SweepRow::Fn_rise, "1"},
    {"Fn_rise_se", &SweepRow::Fn_rise_se, "1"},
    {"wall_s", &SweepRow::wall_s, "s"},
    {"steps", &SweepRow::steps, "1"},
    {"spheres", &SweepRow::spheres, "1"},
    {"sphere_steps_per_s", &SweepRow::sphere_steps_per_s, "1/s"},
};

// The CSV: exactly the five columns of issue 4 (the fit's input; its Fn0 weights, Fn0_std_N,
// are in the HDF5 file's /results only).
constexpr const char* kCsvColumns[] = {"speed_mps", "depth_mm", "Fn0_N", "SC_kPa", "SC_std_kPa"};

double RowValue(const SweepRow& row, std::string_view name) {
  for (const Column& c : kColumns) {
    if (name == c.name) return row.*c.member;
  }
  SEEDBED_ASSERT(false);
  return 0;
}

json RowToJson(const SweepRow& row) {
  json j = json::object();
  for (const Column& c : kColumns) j[c.name] = row.*c.member;
  return j;
}

SweepRow RowFromJson(const json& j) {
  SweepRow row;
  for (const Column& c : kColumns) row.*c.member = j.at(c.name).get<double>();
  return row;
}

std::string FormatNumber(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

void WriteText(const std::string& path, const std::string& text) {
  io::WriteFileAtomically(path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary);
    out << text;
    out.close();
    if (!out) Fail(path, ": cannot write");
  });
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, ": cannot read (", std::strerror(errno), ")");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// "line 12: 'a' there, 'b' now" for the first line where the two texts differ.
std::string FirstDifferentLine(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ha = static_cast<bool>(std::getline(sa, la));
    const bool hb = static_cast<bool>(std::getline(sb, lb));
    if (!ha && !hb) return "";
    if (ha != hb || la != lb) {
      return StrCat("line ", line, ": '", ha ? la : "(end)", "' there, '", hb ? lb : "(end)",
                    "' now");
    }
  }
}

std::uint64_t Fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

// ---------------------------------------------------------------------------------------------
// Stopping: Ctrl-C / SIGTERM. In-process points use RunContext's handler; while worker
// processes run, the sweep installs its own and passes SIGTERM on to the workers, which then
// checkpoint and end.

std::atomic<bool> g_stop{false};

extern "C" void OnSweepSignal(int) { g_stop = true; }

bool Stopping() { return g_stop || RunContext::Interrupted(); }

class SignalGuard {
 public:
  SignalGuard() {
    struct sigaction sa {};
    sa.sa_handler = OnSweepSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// ---------------------------------------------------------------------------------------------
// MPI: active only when launched by mpirun (or another PMI launcher) and built with MPI.
// Collectives are non-blocking and polled with sleeps so that a rank waiting for rank 0 (which
// makes the bed) or for the slowest rank does not spin a core.

bool LaunchedByMpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

class Mpi {
 public:
  Mpi() {
#ifdef SEEDBED_HAVE_MPI
    if (!LaunchedByMpirun()) return;
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      owned_ = true;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &local_size_);
    MPI_Comm_free(&node);
#else
    if (LaunchedByMpirun()) {
      Fail(
          "sweep: launched by mpirun, but this seedbed was built without MPI (every process "
          "would run every point); rebuild with MPI (libopenmpi-dev) or run without mpirun");
    }
#endif
  }
  ~Mpi() {
#ifdef SEEDBED_HAVE_MPI
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (owned_ && !finalized) MPI_Finalize();
#endif
  }
  Mpi(const Mpi&) = delete;
  Mpi& operator=(const Mpi&) = delete;

  // Ends every rank of the job (a rank failed alone).
  [[noreturn]] void Abort(int code) const {
#ifdef SEEDBED_HAVE_MPI
    MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::exit(code);
  }

  int rank() const { return rank_; }
  int size() const { return size_; }
  int local_size() const { return local_size_; }

  // `text` of rank 0 on every rank.
  std::string Broadcast(std::string text) const {
#ifdef SEEDBED_HAVE_MPI
    if (size_ == 1) return text;
    std::uint64_t n = text.size();
    MPI_Request req;
    MPI_Ibcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD, &req);
    Wait(req);
    text.resize(n);
    constexpr std::uint64_t kChunk = 1ull << 30;
    for (std::uint64_t at = 0; at < n; at += kChunk) {
      const int count = static_cast<int>(std::min(kChunk, n - at));
      MPI_Ibcast(text.data() + at, count, MPI_CHAR, 0, MPI_COMM_WORLD, &req);
      Wait(req);
    }
#endif
    return text;
  }

  // Every rank's `text` on rank 0 (in rank order); other ranks get an empty list.
  std::vector<std::string> Gather(const std::string& text) const {
    if (size_ == 1) return {text};
#ifdef SEEDBED_HAVE_MPI
    int n = static_cast<int>(text.size());
    std::vector<int> sizes(size_);
    MPI_Request req;
    MPI_Igather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD, &req);
    Wait(req);
    std::vector<int> offsets(size_, 0);
    for (int r = 1; r < size_; ++r) offsets[r] = offsets[r - 1] + sizes[r - 1];
    std::string all(rank_ == 0 ? offsets.back() + sizes.back() : 0, '\0');
    MPI_Igatherv(text.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
                 MPI_COMM_WORLD, &req);
    Wait(req);
    std::vector<std::string> out;
    if (rank_ == 0) {
      for (int r = 0; r < size_; ++r) out.push_back(all.substr(offsets[r], sizes[r]));
    }
    return out;
#else
    return {text};
#endif
  }

  // Every rank's `value`, on every rank.
  std::vector<int> AllGather(int value) const {
    std::vector<int> out(size_, value);
#ifdef SEEDBED_HAVE_MPI
    if (size_ > 1) {
      MPI_Request req;
      MPI_Iallgather(&value, 1, MPI_INT, out.data(), 1, MPI_INT, MPI_COMM_WORLD, &req);
      Wait(req);
    }
#endif
    return out;
  }

 private:
#ifdef SEEDBED_HAVE_MPI
  static void Wait(MPI_Request& req) {
    for (;;) {
      int done = 0;
      MPI_Test(&req, &done, MPI_STATUS_IGNORE);
      if (done) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  bool owned_ = false;
#endif
  int rank_ = 0;
  int size_ = 1;
  int local_size_ = 1;
};

// ---------------------------------------------------------------------------------------------
// Points

struct Setup {
  SweepPaths paths;
  std::string worker_yaml;  // the resolved config minus `sweep`: what every point runs
  std::string full_yaml;    // the resolved config
  std::uint64_t seed = 1;
  SweepGrid grid;
  BinOptions bin;
  CompactionOptions compaction;
  int threads = 1;
};

// Simulated duration of a pass with probes [s]: the cost by which the points are shared.
double SimulatedDuration(const Setup& s, const SweepPoint& p) {
  const RollerOptions& r = s.compaction.roller;
  const ProbeOptions& q = s.compaction.probes;
  return (s.bin.length - r.ExitGap() + r.approach) / p.speed_mps +
         (p.depth_mm * 1e-3 + 0.02) / r.lift_speed + q.settle + (q.clearance + q.depth) / q.speed;
}

// Longest-processing-time-first: each point, longest first, to the least loaded rank. Returns,
// per rank, its points in the order to run them (longest first).
std::vector<std::vector<std::size_t>> Share(const Setup& s, const std::vector<SweepPoint>& points,
                                            int ranks) {
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> cost(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) cost[i] = SimulatedDuration(s, points[i]);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  std::vector<std::vector<std::size_t>> share(ranks);
  std::vector<double> load(ranks, 0.0);
  for (std::size_t i : order) {
    const int r = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    share[r].push_back(i);
    load[r] += cost[i];
  }
  return share;
}

std::string FailedPath(const SweepPaths& paths, const std::string& name) {
  return (fs::path(paths.points_dir) / (name + ".failed.json")).string();
}

std::string LogPath(const SweepPaths& paths, const std::string& name) {
  return (fs::path(paths.points_dir) / (name + ".log")).string();
}

// The result of a finished point, read from its pass file; false if it has none.
bool ReadFinished(const std::string& pass, SweepRow& row) {
  if (!fs::exists(pass)) return false;
  try {
    io::H5File f = io::H5File::OpenRead(pass);
    if (!f.IsGroup("compaction")) return false;
    row = SweepRow::FromResult(ReadCompactionResult(f.OpenGroup("compaction")));
    return true;
  } catch (const Error&) {
    return false;  // truncated or unfinished: run it again
  }
}

// The state of a point from its files.
void Scan(const SweepPaths& paths, bool retry_failed, SweepPoint& p) {
  if (ReadFinished(paths.PassFile(p.name), p.row)) {
    p.status = PointStatus::kDone;
    return;
  }
  const std::string failed = FailedPath(paths, p.name);
  if (fs::exists(failed) && !retry_failed) {
    p.status = PointStatus::kFailed;
    try {
      p.message = json::parse(ReadText(failed)).at("message").get<std::string>();
    } catch (const std::exception& e) {
      p.message = StrCat("(", failed, " unreadable: ", e.what(), ")");
    }
    return;
  }
  p.status = PointStatus::kPending;
}

void RecordFailure(const SweepPaths& paths, SweepPoint& p, std::string message) {
  p.status = PointStatus::kFailed;
  p.message = std::move(message);
  log::Warning("sweep: ", p.name, " failed: ", p.message);
  const json j = {{"depth_mm", p.depth_mm}, {"speed_mps", p.speed_mps}, {"message", p.message}};
  try {
    WriteText(FailedPath(paths, p.name), j.dump(1) + "\n");
  } catch (const Error& e) {
    log::Warning("sweep: ", e.what());
  }
}

void RecordDone(const SweepPaths& paths, SweepPoint& p, const SweepRow& row) {
  p.status = PointStatus::kDone;
  p.row = row;
  p.message.clear();
  std::error_code ec;
  fs::remove(FailedPath(paths, p.name), ec);
}

void RunInProcess(const Setup& s, const std::string& bed, SweepPoint& p) {
  p.ran = true;
  omp_set_num_threads(s.threads);
  try {
    const Config root = Config::FromString(s.worker_yaml, {}, s.paths.config);
    const CompactionResult r =
        RunCompaction(root, bed, p.speed_mps, p.depth_mm, s.paths.PassFile(p.name), true);
    if (RunContext::Interrupted()) {
      p.status = PointStatus::kStopped;
      return;
    }
    RecordDone(s.paths, p, SweepRow::FromResult(r));
  } catch (const Error& e) {
    RecordFailure(s.paths, p, e.what());
  } catch (const InternalError& e) {
    RecordFailure(s.paths, p, StrCat("internal error: ", e.what()));
  } catch (const std::exception& e) {
    RecordFailure(s.paths, p, StrCat("unexpected error: ", e.what()));
  }
}

// A `seedbed compact` worker process for one point, its output appended to the point's log.
struct Worker {
  pid_t pid = -1;
  std::size_t point = 0;
  std::uintmax_t log_start = 0;  // size of the log when this attempt started
  bool told_to_stop = false;
};

pid_t Spawn(const std::vector<std::string>& argv, const std::string& log_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) Fail("cannot start the worker ", argv[0], ": ", std::strerror(rc));
  return pid;
}

// The last "error: ..." line a worker wrote after `from` in its log.
std::string LastError(const std::string& log_path, std::uintmax_t from) {
  std::ifstream in(log_path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(from));
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.rfind("error: ", 0) == 0) last = line.substr(7);
  }
  return last;
}

void RunWorkers(const Setup& s, const std::string& bed, const std::string& program, int jobs,
                std::vector<SweepPoint>& points, const std::vector<std::size_t>& todo) {
  if (program.empty() || access(program.c_str(), X_OK) != 0) {
    Fail("sweep: --jobs ", jobs, " needs the seedbed program to start workers (",
         program.empty() ? std::string("none given") : program + " is not executable", ")");
  }
  SignalGuard signals;
  std::vector<Worker> running;
  std::size_t next = 0, finished = 0;
  Progress progress("sweep", static_cast<double>(todo.size()), "points");
  auto start = [&](std::size_t i) {
    SweepPoint& p = points[i];
    p.ran = true;
    const std::string log_path = LogPath(s.paths, p.name);
    {
      std::ofstream log(log_path, std::ios::app);
      const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
      log << "=== sweep: point " << p.name << " (v = " << p.speed_mps << " m/s, h = " << p.depth_mm
          << " mm), started " << std::ctime(&now);
    }
    std::error_code ec;
    Worker w;
    w.point = i;
    w.log_start = fs::file_size(log_path, ec);
    const std::vector<std::string> argv = {program,
                                           "compact",
                                           s.paths.config,
                                           "--bed",
                                           bed,
                                           "--speed",
                                           FormatNumber(p.speed_mps),
                                           "--depth",
                                           FormatNumber(p.depth_mm),
                                           "--out",
                                           s.paths.PassFile(p.name),
                                           "--threads",
                                           std::to_string(s.threads),
                                           "--resume"};
    try {
      w.pid = Spawn(argv, log_path);
      running.push_back(w);
    } catch (const Error& e) {
      RecordFailure(s.paths, p, e.what());
      ++finished;
    }
  };
  auto finish = [&](const Worker& w, int status) {
    SweepPoint& p = points[w.point];
    const std::string pass = s.paths.PassFile(p.name);
    const std::string log_path = LogPath(s.paths, p.name);
    SweepRow row;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      OutputOptions output;
      output.file = pass;
      if (ReadFinished(pass, row)) {
        RecordDone(s.paths, p, row);
      } else if (fs::exists(output.CheckpointPath())) {
        p.status = PointStatus::kStopped;
      } else {
        RecordFailure(s.paths, p, StrCat("the worker ended without a result (see ", log_path, ")"));
      }
    } else if (WIFEXITED(status)) {
      const std::string error = LastError(log_path, w.log_start);
      RecordFailure(s.paths, p,
                    error.empty() ? StrCat("the worker exited with status ", WEXITSTATUS(status),
                                           " (see ", log_path, ")")
                                  : error);
    } else {
      RecordFailure(s.paths, p,
                    StrCat("the worker was killed by signal ", WTERMSIG(status), " (",
                           strsignal(WTERMSIG(status)), "; see ", log_path, ")"));
    }
    ++finished;
    progress.Update(static_cast<double>(finished), p.name + " " + PointStatusName(p.status));
  };

  while (next < todo.size() || !running.empty()) {
    while (!Stopping() && running.size() < static_cast<std::size_t>(jobs) && next < todo.size()) {
      start(todo[next++]);
    }
    if (Stopping()) {
      for (Worker& w : running) {
        if (w.told_to_stop) continue;
        kill(w.pid, SIGTERM);
        w.told_to_stop = true;
      }
      if (running.empty()) break;
    }
    for (std::size_t k = 0; k < running.size();) {
      int status = 0;
      const pid_t r = waitpid(running[k].pid, &status, WNOHANG);
      if (r == 0 || (r < 0 && errno == EINTR)) {
        ++k;
        continue;
      }
      if (r == running[k].pid) {
        finish(running[k], status);
      } else {
        RecordFailure(
            s.paths, points[running[k].point],
            StrCat("lost the worker process ", running[k].pid, ": ", std::strerror(errno)));
        ++finished;
      }
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  progress.Finish();
}

// ---------------------------------------------------------------------------------------------
// Preparation (rank 0): the points folder and its config, the bed.

// "<size> bytes, FNV-1a <hash>": which bed a sweep uses, whatever its path.
std::string BedIdentity(const std::string& bed) {
  const std::string bytes = ReadText(bed);
  return StrCat(bytes.size(), " bytes, FNV-1a ", Fnv1a(bytes));
}

struct Prepared {
  std::string bed;
  BedReport report;
  bool stopped = false;
};

Prepared Prepare(const Setup& s, const SweepOptions& options) {
  const SweepPaths& paths = s.paths;
  const fs::path out_dir = fs::path(paths.out).parent_path();
  if (!out_dir.empty()) fs::create_directories(out_dir);
  std::error_code ec;
  const bool points_exist =
      fs::is_directory(paths.points_dir, ec) && !fs::is_empty(paths.points_dir, ec);
  if (!options.resume) {
    if (points_exist) {
      Fail(paths.points_dir,
           ": holds the points of an earlier sweep; continue it with --resume, "
           "or remove the folder (or choose another --out)");
    }
    if (options.bed.empty() && fs::exists(paths.bed)) {
      Fail(paths.bed,
           ": the bed of an earlier sweep; continue that sweep with --resume, pass the "
           "bed with --bed, or remove it");
    }
  }
  if (fs::exists(paths.config)) {
    const std::string stored = ReadText(paths.config);
    const std::string d = FirstDifferentLine(stored, s.worker_yaml);
    if (!d.empty()) {
      Fail(paths.config, ": the sweep in ", paths.points_dir,
           " was started with another config (only the `sweep` grid may change on --resume): ", d);
    }
  }

  Prepared prep;
  prep.bed = paths.bed;
  const Config worker = Config::FromString(s.worker_yaml, {}, paths.config);
  if (!options.bed.empty() && !fs::exists(options.bed)) {
    Fail("--bed ", options.bed, ": no such file");
  }
  const std::string record = (fs::path(paths.points_dir) / "bed.txt").string();
  // Bed, grid and earlier points agree: checked before anything is written, so that bad input
  // leaves no points folder behind.
  auto check_bed = [&] {
    CheckBedMatchesConfig(prep.bed, worker);
    prep.report = ReadBedReport(prep.bed);
    if (fs::exists(record)) {
      const std::string stored = ReadText(record);
      const std::string identity = BedIdentity(prep.bed);
      if (stored != identity) {
        Fail(paths.points_dir, ": the sweep was started from another bed (", record, ": ", stored,
             "; now ", identity, ")");
      }
    }
    for (double h : s.grid.depths_mm) {
      if (h * 1e-3 >= prep.report.surface_height) {
        Fail("sweep.depths_mm: ", h, " mm is deeper than the bed ", prep.bed, " (its surface is ",
             prep.report.surface_height * 1e3, " mm above the floor)");
      }
    }
  };
  const bool have_bed = fs::exists(prep.bed);
  if (have_bed) check_bed();
  if (!fs::exists(paths.config)) {
    fs::create_directories(paths.points_dir);
    WriteText(paths.config, s.worker_yaml);
  }
  if (!have_bed) {
    log::Info("sweep: making the bed ", paths.bed);
    MakeBed(worker, paths.bed, /*resume=*/true);
    if (!fs::exists(paths.bed)) {
      prep.stopped = true;
      return prep;
    }
    check_bed();
  }
  // The points of a resumed sweep must come from the same bed.
  if (!fs::exists(record)) WriteText(record, BedIdentity(prep.bed));
  return prep;
}

// A rank that cannot see the bed of rank 0 (no shared file system) gets a copy of it.
void ShareBed(const Mpi& mpi, const std::string& bed) {
  if (mpi.size() == 1) return;
  std::string info;
  if (mpi.rank() == 0) info = BedIdentity(bed);
  info = mpi.Broadcast(info);
  int state = 0;  // 0: same file, 1: missing, 2: a different file
  if (mpi.rank() != 0) state = !fs::exists(bed) ? 1 : BedIdentity(bed) == info ? 0 : 2;
  const std::vector<int> states = mpi.AllGather(state);
  for (std::size_t r = 0; r < states.size(); ++r) {
    if (states[r] == 2) {
      Fail("sweep: the bed ", bed, " of rank ", r,
           " differs from that of rank 0 (remove it there "
           "to have rank 0's copy sent, or give every rank the same bed)");
    }
  }
  if (std::none_of(states.begin(), states.end(), [](int x) { return x == 1; })) return;
  const std::string bytes = mpi.Broadcast(mpi.rank() == 0 ? ReadText(bed) : std::string());
  if (state == 1) {
    const fs::path dir = fs::path(bed).parent_path();
    if (!dir.empty()) fs::create_directories(dir);
    WriteText(bed, bytes);
    log::Info("sweep: rank ", mpi.rank(), " received the bed ", bed, " from rank 0");
  }
}

// ---------------------------------------------------------------------------------------------
// The merged file

json PointsToJson(const std::vector<SweepPoint>& points, const std::vector<std::size_t>& which) {
  json a = json::array();
  for (std::size_t i : which) {
    const SweepPoint& p = points[i];
    a.push_back({{"index", i},
                 {"status", static_cast<int>(p.status)},
                 {"message", p.message},
                 {"ran", p.ran},
                 {"rank", p.rank},
                 {"row", RowToJson(p.row)}});
  }
  return a;
}

void PointsFromJson(const json& a, std::vector<SweepPoint>& points) {
  for (const json& j : a) {
    SweepPoint& p = points.at(j.at("index").get<std::size_t>());
    p.status = static_cast<PointStatus>(j.at("status").get<int>());
    p.message = j.at("message").get<std::string>();
    p.ran = j.at("ran").get<bool>();
    p.rank = j.at("rank").get<int>();
    p.row = RowFromJson(j.at("row"));
  }
}

// A sigma column is written only when every finished point has a usable value (> 0, finite):
// the fit rejects a sweep with one bad sigma.
bool SigmaUsable(const std::vector<const SweepPoint*>& done, const char* column) {
  for (const SweepPoint* p : done) {
    const double v = RowValue(p->row, column);
    if (!(v > 0) || !std::isfinite(v)) {
      log::Warning("sweep: ", column, " of ", p->name, " is ", v,
                   ": the column is left out of the results (the fit needs it > 0 everywhere)");
      return false;
    }
  }
  return true;
}

void WriteMerged(const Setup& s, const Prepared& prep, const SweepResult& result) {
  std::vector<const SweepPoint*> done;
  for (const SweepPoint& p : result.points) {
    if (p.status == PointStatus::kDone) done.push_back(&p);
  }
  std::set<std::string> left_out;
  for (const char* sigma : {"SC_std_kPa", "Fn0_std_N"}) {
    if (!SigmaUsable(done, sigma)) left_out.insert(sigma);
  }
  const std::string points_folder = fs::path(s.paths.points_dir).filename().string();
  io::WriteH5Atomically(s.paths.out, [&](io::H5File& f) {
    f.SetAttribute("seedbed_version", kVersion);
    f.SetAttribute("kind", "sweep");
    io::Group input = f.CreateGroup("input");
    input.WriteString("config", s.full_yaml);
    input.WriteScalar<std::int64_t>("seed", static_cast<std::int64_t>(s.seed));
    input.WriteString("seedbed_version", kVersion);
    io::Group bed = input.CreateGroup("bed");
    bed.SetAttribute("file", prep.bed);
    bed.SetAttribute("surface_height_m", prep.report.surface_height);
    bed.SetAttribute("clumps", static_cast<std::int64_t>(prep.report.clumps));
    bed.SetAttribute("spheres", static_cast<std::int64_t>(prep.report.spheres));
    bed.SetAttribute("bulk_density_kg_m3", prep.report.bulk_density);
    bed.SetAttribute("solid_fraction", prep.report.solid_fraction);
    bed.SetAttribute("description", prep.report.Describe());

    io::Group results = f.CreateGroup("results");
    for (const Column& c : kColumns) {
      if (left_out.count(c.name)) continue;
      std::vector<double> v;
      for (const SweepPoint* p : done) v.push_back(p->row.*c.member);
      results.WriteVector(c.name, v).SetAttribute("unit", c.unit);
    }
    std::vector<std::string> files;
    for (const SweepPoint* p : done) files.push_back(points_folder + "/" + p->name + ".h5");
    results.WriteStrings("point", files);
    results.SetAttribute("count", static_cast<std::int64_t>(done.size()));
    results.SetAttribute("SC_std_kPa",
                         "standard error of SC_kPa: the probes' standard deviation / sqrt(probes)");
    results.SetAttribute("Fn0_std_N",
                         "standard error of Fn0_N: the window's standard deviation / "
                         "sqrt(effective samples), lag-1 autocorrelation");

    io::Group pts = f.CreateGroup("points");
    std::vector<double> depth, speed, fn0, sc;
    std::vector<std::string> status, message, file;
    std::vector<std::int64_t> rank, ran;
    for (const SweepPoint& p : result.points) {
      depth.push_back(p.depth_mm);
      speed.push_back(p.speed_mps);
      const bool ok = p.status == PointStatus::kDone;
      fn0.push_back(ok ? p.row.Fn0_N : std::nan(""));
      sc.push_back(ok ? p.row.SC_kPa : std::nan(""));
      status.push_back(PointStatusName(p.status));
      message.push_back(p.message);
      file.push_back(points_folder + "/" + p.name + ".h5");
      rank.push_back(p.rank);
      ran.push_back(p.ran ? 1 : 0);
    }
    pts.WriteVector("speed_mps", speed).SetAttribute("unit", "m/s");
    pts.WriteVector("depth_mm", depth).SetAttribute("unit", "mm");
    pts.WriteVector("Fn0_N", fn0).SetAttribute("unit", "N");
    pts.WriteVector("SC_kPa", sc).SetAttribute("unit", "kPa");
    pts.WriteStrings("status", status);
    pts.WriteStrings("message", message);
    pts.WriteStrings("file", file);
    pts.WriteVector("rank", rank);
    pts.WriteVector("ran", ran);

    io::Group summary = f.CreateGroup("summary");
    summary.SetAttribute("points", static_cast<std::int64_t>(result.points.size()));
    summary.SetAttribute("done", result.Count(PointStatus::kDone));
    summary.SetAttribute("failed", result.Count(PointStatus::kFailed));
    summary.SetAttribute("pending",
                         result.Count(PointStatus::kPending) + result.Count(PointStatus::kStopped));
    summary.SetAttribute(
        "complete",
        result.Count(PointStatus::kPending) + result.Count(PointStatus::kStopped) == 0 ? 1 : 0);
    summary.SetAttribute("ranks", result.ranks);
    summary.SetAttribute("jobs", result.jobs);
    summary.SetAttribute("threads_per_point", result.threads);
    summary.SetAttribute("wall_s", result.wall_s);
    summary.SetAttribute("total_wall_s", result.total_wall_s);
    summary.SetAttribute("invocations", result.invocations);
    summary.SetAttribute("line", result.Describe());
  });

  std::vector<std::string> header;
  for (const char* c : kCsvColumns) {
    if (!left_out.count(c)) header.push_back(c);
  }
  io::CsvWriter csv(s.paths.csv, header,
                    {StrCat("seedbed ", kVersion, " sweep, merged file ", s.paths.out),
                     "SC_std_kPa: standard error (1-sigma uncertainty) of SC_kPa; the Fn0 standard "
                     "errors (Fn0_std_N) are in the HDF5 file; docs/scenario.md"});
  for (const SweepPoint* p : done) {
    std::vector<double> row;
    for (const auto& c : header) row.push_back(RowValue(p->row, c));
    csv.Row(row);
  }
  csv.Close();
}

}  // namespace

std::vector<std::string> SweepResultColumns() {
  std::vector<std::string> names;
  for (const Column& c : kColumns) names.push_back(c.name);
  names.push_back("point");
  return names;
}

int SweepResult::Count(PointStatus status) const {
  return static_cast<int>(std::count_if(points.begin(), points.end(),
                                        [&](const SweepPoint& p) { return p.status == status; }));
}

std::string SweepResult::Describe() const {
  return StrCat(
      points.size(), " points: ", Count(PointStatus::kDone), " done, ", Count(PointStatus::kFailed),
      " failed, ", Count(PointStatus::kPending) + Count(PointStatus::kStopped), " to run; ", ranks,
      ranks == 1 ? " rank x " : " ranks x ", jobs, jobs == 1 ? " job x " : " jobs x ", threads,
      threads == 1 ? " thread" : " threads", "; ", FormatDuration(wall_s),
      invocations > 1
          ? StrCat(" (", FormatDuration(total_wall_s), " over ", invocations, " invocations)")
          : std::string(),
      interrupted ? " (stopped: resume with --resume)" : "");
}

namespace {
// Thrown on every rank alike (the same bad input): MPI can then finalise normally.
class AllRanksError : public Error {
 public:
  using Error::Error;
};
SweepResult RunOnRanks(const Mpi& mpi, Setup& s, const SweepOptions& options,
                       std::chrono::steady_clock::time_point t0);
}  // namespace

SweepResult RunSweep(const Config& root, const SweepOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  // Everything is read and checked before any simulation, identically on every rank.
  if (options.jobs < 1) Fail("--jobs = ", options.jobs, ": must be >= 1");
  if (options.threads < 0) Fail("--threads = ", options.threads, ": must be >= 0");
  if (options.retry_failed && !options.resume) Fail("--retry-failed needs --resume");
  Setup s;
  s.paths = SweepPaths::For(options.out, options.bed);
  s.grid = SweepGrid::FromConfig(root);
  // Checkpoints every 0.25 s of simulated time, so that a killed worker loses little.
  root.ChildOrEmpty("output").SetDefault("checkpoint_interval_s", "0.25");
  OutputOptions::FromConfig(root.ChildOrEmpty("output"));
  const BedOptions bed = BedOptions::FromConfig(root);
  s.bin = bed.bin;
  s.bin.SetDomain(root);
  s.compaction = CompactionOptions::FromConfig(root);
  sensors::RecorderOptions::FromConfig(root.ChildOrEmpty("sensors"));
  s.seed = Scene::FromConfig(root, Scene::Particles::kNone)->seed();
  root.CheckAllUsed();
  if (s.compaction.probes.count < 2) {
    Fail(root.Origin(), ": probes.count = ", s.compaction.probes.count,
         ": a sweep needs at least 2 probes per pass (SC_std_kPa is their standard error)");
  }
  s.compaction.roller.CheckBedLength(bed.bin.length);
  for (double h : s.grid.depths_mm) {
    if (h * 1e-3 >= bed.bin.depth) {
      Fail(root.Origin(), ": sweep.depths_mm: ", h,
           " mm is deeper than the bed (bed.depth_m = ", bed.bin.depth, " m)");
    }
  }
  s.full_yaml = root.Dump();
  {
    YAML::Node worker = YAML::Clone(root.Node());
    worker.remove("sweep");
    YAML::Emitter e;
    e << worker;
    s.worker_yaml = e.c_str();
  }

  Mpi mpi;
  try {
    return RunOnRanks(mpi, s, options, t0);
  } catch (const AllRanksError&) {
    throw;  // every rank stops with the same message
  } catch (const std::exception& e) {
    if (mpi.size() == 1) throw;
    // One rank alone cannot leave: the others would wait for it in the merge.
    log::Write(log::Level::kError, StrCat("sweep (rank ", mpi.rank(), "): ", e.what()));
    mpi.Abort(2);
  }
}

namespace {

// The wall time and count of the invocations before this one, from the merged file they left
// (a file without them, from an older version, counts as one invocation of its wall_s).
void AddEarlierInvocations(const std::string& out, bool resume, SweepResult& result) {
  result.total_wall_s = result.wall_s;
  result.invocations = 1;
  if (!resume || !fs::exists(out)) return;
  try {
    io::H5File f = io::H5File::OpenRead(out);
    const io::Group g = f.OpenGroup("summary");
    result.total_wall_s += g.HasAttribute("total_wall_s") ? g.Attribute<double>("total_wall_s")
                                                          : g.Attribute<double>("wall_s");
    result.invocations += g.HasAttribute("invocations")
                              ? static_cast<int>(g.Attribute<std::int64_t>("invocations"))
                              : 1;
  } catch (const std::exception& e) {
    log::Warning("sweep: ", out, ": no earlier wall time (", e.what(), "); counting this run only");
  }
}

SweepResult RunOnRanks(const Mpi& mpi, Setup& s, const SweepOptions& options,
                       std::chrono::steady_clock::time_point t0) {
  SweepResult result;
  result.paths = s.paths;
  result.rank = mpi.rank();
  result.ranks = mpi.size();
  result.jobs = options.jobs;
  const int cores = omp_get_num_procs();
  s.threads = options.threads > 0 ? options.threads
                                  : std::max(1, cores / (options.jobs * mpi.local_size()));
  result.threads = s.threads;
  for (double v : s.grid.speeds_mps) {
    for (double h : s.grid.depths_mm) {
      SweepPoint p;
      p.depth_mm = h;
      p.speed_mps = v;
      p.name = PointName(h, v);
      result.points.push_back(p);
    }
  }
  std::sort(
      result.points.begin(), result.points.end(), [](const SweepPoint& a, const SweepPoint& b) {
        return a.speed_mps != b.speed_mps ? a.speed_mps < b.speed_mps : a.depth_mm < b.depth_mm;
      });

  // Rank 0 prepares the folder and the bed; every rank learns the outcome.
  Prepared prep;
  std::string outcome;
  if (mpi.rank() == 0) {
    try {
      prep = Prepare(s, options);
      outcome = prep.stopped ? "stopped" : "ok";
    } catch (const std::exception& e) {
      outcome = StrCat("error:", e.what());
    }
  }
  outcome = mpi.Broadcast(outcome);
  if (outcome.rfind("error:", 0) == 0) {
    throw AllRanksError(mpi.rank() == 0 ? outcome.substr(6)
                                        : StrCat("sweep (rank 0): ", outcome.substr(6)));
  }
  if (outcome == "stopped") {
    result.interrupted = true;
    log::Info("sweep: stopped while making the bed; resume with --resume");
    return result;
  }
  prep.bed = mpi.Broadcast(prep.bed);
  ShareBed(mpi, prep.bed);
  if (mpi.rank() != 0) {
    prep.report = ReadBedReport(prep.bed);
    if (!fs::exists(s.paths.config)) {  // no shared file system
      fs::create_directories(s.paths.points_dir);
      WriteText(s.paths.config, s.worker_yaml);
    }
  }

  // This rank's share, longest first.
  const auto share = Share(s, result.points, mpi.size());
  for (int r = 0; r < mpi.size(); ++r) {
    for (std::size_t i : share[r]) result.points[i].rank = r;
  }
  const std::vector<std::size_t>& mine = share[mpi.rank()];
  std::vector<std::size_t> todo;
  for (std::size_t i : mine) {
    Scan(s.paths, options.retry_failed, result.points[i]);
    if (result.points[i].status == PointStatus::kPending) todo.push_back(i);
  }
  log::Info("sweep: rank ", mpi.rank(), " of ", mpi.size(), ": ", mine.size(), " points, ",
            todo.size(), " to run (", options.jobs, " job", options.jobs == 1 ? "" : "s", " x ",
            s.threads, " thread", s.threads == 1 ? "" : "s", "), bed ", prep.bed);
  try {
    if (options.jobs == 1) {
      for (std::size_t k = 0; k < todo.size() && !Stopping(); ++k) {
        SweepPoint& p = result.points[todo[k]];
        log::Info("sweep: point ", k + 1, " of ", todo.size(), ": ", p.name);
        RunInProcess(s, prep.bed, p);
      }
    } else {
      RunWorkers(s, prep.bed, options.worker_program, std::min<int>(options.jobs, todo.size()),
                 result.points, todo);
    }
  } catch (const Error& e) {
    // A rank must reach the merge below whatever happens, or the others would wait forever.
    for (std::size_t i : todo) {
      SweepPoint& p = result.points[i];
      if (p.status == PointStatus::kPending) {
        p.status = PointStatus::kFailed;
        p.message = StrCat("rank ", mpi.rank(), ": ", e.what());
      }
    }
  }
  result.interrupted = Stopping();

  // Merge on rank 0, and hand the merged state back to every rank.
  const std::vector<std::string> parts = mpi.Gather(PointsToJson(result.points, mine).dump());
  if (mpi.rank() == 0) {
    for (const std::string& part : parts) PointsFromJson(json::parse(part), result.points);
  }
  std::vector<std::size_t> all(result.points.size());
  std::iota(all.begin(), all.end(), 0);
  PointsFromJson(json::parse(mpi.Broadcast(PointsToJson(result.points, all).dump())),
                 result.points);
  const std::vector<int> stopped = mpi.AllGather(result.interrupted ? 1 : 0);
  result.interrupted = std::any_of(stopped.begin(), stopped.end(), [](int x) { return x != 0; });
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (mpi.rank() == 0) {
    AddEarlierInvocations(s.paths.out, options.resume, result);
    WriteMerged(s, prep, result);
    log::Info("sweep: ", result.Describe());
    log::Info("sweep: wrote ", s.paths.out, " and ", s.paths.csv);
  }
  return result;
}

}  // namespace

}  // namespace seedbed::scenario
