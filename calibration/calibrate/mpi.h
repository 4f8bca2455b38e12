// MPI for `seedbed calibrate` under mpirun (when seedbed is built with MPI: SEEDBED_HAVE_MPI).
// Rank 0 runs the calibration and hands DEM jobs (calibrate/executor.h) to ranks 1..N-1 as they
// become free; those run each job in-process and report back. Messages are small (a job is its
// config path, overrides and file names), so the work directory must be on a file system every
// rank sees: beds made on one rank are compacted on another. Waiting ranks poll every 20 ms
// instead of spinning in MPI_Recv, so an idle rank costs no CPU.
#pragma once

#include <memory>

#include "calibration/calibrate/executor.h"

namespace seedbed::calibration {

// True when this process was started by an MPI launcher (mpirun, srun), whatever the build.
bool LaunchedByMpi();
// True when this build has MPI.
bool HaveMpi();

// Initialises MPI for the lifetime of the object (and finalises it). Without MPI in the build,
// rank 0 of 1.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  bool initialised_ = false;
  int rank_ = 0;
  int size_ = 1;
};

// On rank 0 of a session with size >= 2: an executor over ranks 1..size-1. Its destructor tells
// the workers to stop (so that they also stop when the calibration fails).
std::unique_ptr<Executor> MakeMpiExecutor(const MpiSession& session);
// On ranks > 0: runs jobs with `threads` OpenMP threads until rank 0 says stop.
void RunMpiWorker(const MpiSession& session, int threads);

}  // namespace seedbed::calibration
