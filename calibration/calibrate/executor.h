// Where the DEM jobs of a calibration run: in this process, in worker processes on this machine,
// or on the ranks of an MPI job. A job is one `seedbed bed` or one `seedbed compact` on the
// scenario config with --set overrides (the parameter values of its point); its result is the
// file it writes, which the calibration reads back (so every executor leaves the same files).
//
// - InProcess: one job at a time, run by MakeBed / RunCompaction in this process with `threads`
//   OpenMP threads.
// - Processes: up to `workers` jobs at once, each the `seedbed` program re-executed
//   (`seedbed -q bed|compact ... --threads T`, output into the job's .log): a fresh process per
//   job has a fresh OpenMP runtime and HDF5 library, and a crash or out-of-memory kill of one
//   job is that job's failure, not the calibration's.
// - Mpi (calibrate/mpi.h): rank 0 hands jobs to ranks 1..N-1 as they become free; each runs them
//   in-process. The work directory must be on a file system all ranks see.
//
// Stopping: SIGINT/SIGTERM make running jobs write their checkpoints and end ("interrupted");
// a job started again with `resume` continues from its checkpoint.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace seedbed::calibration {

struct DemJob {
  enum class Kind { kBed, kPass };
  Kind kind = Kind::kBed;
  std::string config;                  // the scenario config file
  std::vector<std::string> overrides;  // --set key=value
  std::string bed;                     // kPass: the bed to compact
  std::string out;                     // the file the job writes
  std::string log;                     // worker output (Processes)
  double speed_mps = 0;                // kPass
  double depth_mm = 0;                 // kPass
  bool resume = false;                 // continue from the job's checkpoint
  std::string Describe() const;
  // The checkpoint an interrupted job leaves (and a resumed one reads).
  std::string CheckpointPath() const;
  // The seedbed command line of the job (argv[0] = `program`).
  std::vector<std::string> Argv(const std::string& program, int threads) const;
};

enum class JobStatus { kOk, kFailed, kInterrupted };

struct JobOutcome {
  JobStatus status = JobStatus::kOk;
  std::string message;  // why it failed
  double wall_s = 0;
};

// Runs `job` here (MakeBed / RunCompaction) and checks that its output is complete. Its info
// messages and progress bars are silenced (warnings and errors stay; --verbose shows all).
JobOutcome RunJobHere(const DemJob& job);
// Whether `job.out` holds a complete result (a bed report, a /compaction group).
bool JobOutputComplete(const DemJob& job);
// After an interrupted job: removes what it wrote that is not a result (an interrupted bed job
// writes its unsettled bed beside the checkpoint it resumes from).
void DiscardInterruptedOutput(const DemJob& job);

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::string Describe() const = 0;
  // Jobs that can run at once.
  virtual int Slots() const = 0;
  virtual int Running() const = 0;
  // Starts a job (precondition: Running() < Slots()); `ticket` identifies it in Wait().
  virtual void Start(int ticket, const DemJob& job) = 0;
  // Blocks until a started job ends (precondition: Running() > 0).
  virtual std::pair<int, JobOutcome> Wait() = 0;
};

std::unique_ptr<Executor> MakeInProcessExecutor(int threads);
// `program`: absolute path of the seedbed executable.
std::unique_ptr<Executor> MakeProcessExecutor(const std::string& program, int workers, int threads);

// True once SIGINT or SIGTERM has arrived (InstallStopHandlers installs the handlers; the
// scenario's own RunContext handler counts too).
bool StopRequested();
void InstallStopHandlers();

}  // namespace seedbed::calibration
