// `seedbed sweep`: the compaction scenario over a grid of depths and speeds (paper section 3.1,
// Figs. 7, 9 and 10), every point a roller pass with probes (scenario/compaction.h) from the
// same settled bed.
//
//   sweep:
//     depths_mm: [0, 20, 40, 60, 80, 100, 120]     # default: the paper's grid
//     speeds_mps: [0.4, 0.6, 0.8, 1.0, 1.2, 1.4]
//
// Files, for --out DIR/NAME.h5:
//   DIR/NAME.h5           the merged results (layout in docs/scenario.md; /results is the input
//                         of `seedbed fit`, docs/fit.md), written atomically at the end, also
//                         when the sweep was stopped (then with the points finished so far)
//   DIR/NAME.csv          speed_mps,depth_mm,Fn0_N,SC_kPa,SC_std_kPa (exactly these columns)
//   DIR/NAME_bed.h5       the bed, made first with MakeBed when no --bed is given
//   DIR/NAME_points/      config.yaml: the resolved config every point runs (the sweep's minus
//                         its `sweep` section); per point <h40mm_v1mps>.h5, the pass as
//                         `seedbed compact` writes it, with its .xdmf sidecar, a .log (worker
//                         output), a .checkpoint.h5 while it is interrupted, a .failed.json when
//                         it failed
//
// Execution. Points run one after the other in this process (jobs = 1), or in `jobs` worker
// processes, each `seedbed compact` re-executed from `worker_program` with cores / jobs OpenMP
// threads: a fresh process per point has a fresh OpenMP runtime and HDF5 library (GCC's libgomp
// does not survive fork() after a parallel region, and HDF5 handles must not be shared), and a
// crash or an out-of-memory kill of one point is recorded as its failure instead of ending the
// sweep. Under `mpirun` (when seedbed was built with MPI) each rank takes a share of the points,
// balanced by their simulated duration, rank 0 makes the bed and hands it to ranks that cannot
// see it (no shared file system), and rank 0 writes the merged file.
//
// Resuming (`resume`): finished points are skipped, an interrupted point continues from its
// checkpoint, failed points are skipped unless `retry_failed`. The grid may change between runs;
// the rest of the config may not. Without `resume` an existing points folder or bed beside the
// output is an error rather than overwritten.
//
// A point that fails (e.g. no full-contact window at h = 0) is recorded with its message and the
// sweep goes on. Bad input (grid, config, bed, a depth at or below the bed's floor) stops
// everything before any simulation time is spent on a point.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "seedbed/core/config.h"
#include "seedbed/scenario/compaction.h"

namespace seedbed::scenario {

struct SweepGrid {
  std::vector<double> depths_mm = {0, 20, 40, 60, 80, 100, 120};
  std::vector<double> speeds_mps = {0.4, 0.6, 0.8, 1.0, 1.2, 1.4};
  // Reads root.sweep (recording the defaults); Error for an empty list, a depth < 0, a speed <= 0
  // or a value given twice.
  static SweepGrid FromConfig(const Config& root);
};

struct SweepOptions {
  std::string out = "out/sweep.h5";
  std::string bed;      // empty: DIR/NAME_bed.h5, made when missing
  int jobs = 1;         // worker processes on this machine (per MPI rank)
  int threads = 0;      // OpenMP threads per point; 0: cores / (jobs x MPI ranks on this node)
  bool resume = false;  // continue an earlier sweep into the same --out
  bool retry_failed = false;   // with resume: run the failed points again
  std::string worker_program;  // absolute path of the seedbed program (needed for jobs > 1)
};

// The results of one finished point (the /results row of the merged file).
struct SweepRow {
  double speed_mps = 0;
  double depth_mm = 0;
  double Fn0_N = 0;      // mean Fn over the full-contact window, 1100 mm roller
  double Fn0_std_N = 0;  // standard error of Fn0 (MeanStandardError of Fn over the window)
  double Fn_std_N = 0;   // standard deviation of Fn over the window (its fluctuation)
  double Fn0_samples = 0;
  double Fn0_effective_samples = 0;
  double SC_kPa = 0;            // max of the probes' mean force / S
  double SC_std_kPa = 0;        // standard error: SC_probe_std_kPa / sqrt(probes)
  double SC_probe_std_kPa = 0;  // standard deviation of the probes' own SC
  double SC_mean_kPa = 0;       // mean of the probes' own SC
  double probes = 0;
  double draught_N = 0;
  double t1_s = 0, t2_s = 0;
  double Fn_slope_N_per_m = 0;  // slope of Fn against x over the window (WindowTrend)
  double Fn_rise = 0;           // the change it makes over the window, relative to Fn0
  double Fn_rise_se = 0;        // its standard error
  double wall_s = 0;
  double steps = 0;
  double spheres = 0;
  double sphere_steps_per_s = 0;
  static SweepRow FromResult(const CompactionResult& result);
};

enum class PointStatus { kPending, kDone, kFailed, kStopped };
const char* PointStatusName(PointStatus status);  // "pending", "done", "failed", "stopped"

struct SweepPoint {
  double depth_mm = 0;
  double speed_mps = 0;
  std::string name;  // file stem: "h40mm_v1mps"
  PointStatus status = PointStatus::kPending;
  std::string message;  // why it failed
  bool ran = false;     // run (or continued) by this invocation; false: found finished
  int rank = 0;         // MPI rank that owns it
  SweepRow row;         // when done
};

struct SweepPaths {
  std::string out, csv, bed, points_dir, config;
  std::string PassFile(const std::string& point_name) const;
  static SweepPaths For(const std::string& out, const std::string& bed);
};

struct SweepResult {
  SweepPaths paths;
  std::vector<SweepPoint> points;  // ascending speed, then depth
  int rank = 0;                    // of this process (0 without MPI)
  int ranks = 1;
  int jobs = 1;
  int threads = 1;    // OpenMP threads per point
  double wall_s = 0;  // of this invocation
  // Of every invocation that wrote the merged file (a resumed sweep adds the earlier ones) and
  // their number; set on rank 0.
  double total_wall_s = 0;
  int invocations = 1;
  bool interrupted = false;
  int Count(PointStatus status) const;
  std::string Describe() const;
};

// Runs the sweep (see above). Call at most once per process when launched by mpirun: it
// initialises and finalises MPI.
SweepResult RunSweep(const Config& root, const SweepOptions& options);

// "h40mm_v1mps", "h12.5mm_v0.45mps": the file stem of a point.
std::string PointName(double depth_mm, double speed_mps);

// Standard error of the mean of a correlated series (a force record): s / sqrt(n_eff) with
// n_eff = EffectiveSamples (scenario/window.h). `effective` receives n_eff. Error for n < 2.
double MeanStandardError(std::span<const double> samples, double* effective = nullptr);

// The datasets of the merged file's /results group, in order (docs/scenario.md lists each).
std::vector<std::string> SweepResultColumns();

}  // namespace seedbed::scenario
