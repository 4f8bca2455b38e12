#include "calibration/calibrate/executor.h"

#include <fcntl.h>
#include <omp.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "seedbed/core/config.h"
#include "seedbed/core/log.h"
#include "seedbed/io/csv.h"
#include "seedbed/io/h5.h"
#include "seedbed/scenario/bed.h"
#include "seedbed/scenario/compaction.h"
#include "seedbed/scenario/run_context.h"

extern char** environ;

namespace seedbed::calibration {

namespace {

std::atomic<bool> g_stop{false};
void OnCalibrationStop(int) { g_stop = true; }

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string Base(const std::string& out) {
  return out.size() > 3 && out.compare(out.size() - 3, 3, ".h5") == 0
             ? out.substr(0, out.size() - 3)
             : out;
}

// The last lines of a worker log that say what went wrong.
std::string LogTail(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
    if (it->find("error") != std::string::npos || it->find("Error") != std::string::npos) {
      return *it;
    }
  }
  return lines.empty() ? std::string("(no output)") : lines.back();
}

}  // namespace

void DiscardInterruptedOutput(const DemJob& job) {
  // An interrupted `seedbed bed` still writes its (unsettled) bed beside the checkpoint; only the
  // checkpoint may be used, by resuming.
  std::error_code ec;
  if (job.kind == DemJob::Kind::kBed && std::filesystem::exists(job.CheckpointPath(), ec)) {
    std::filesystem::remove(job.out, ec);
  }
}

bool StopRequested() { return g_stop || scenario::RunContext::Interrupted(); }

void InstallStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnCalibrationStop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string DemJob::Describe() const {
  return kind == Kind::kBed
             ? StrCat("bed ", out)
             : StrCat("pass v = ", speed_mps, " m/s, h = ", depth_mm, " mm -> ", out);
}

std::string DemJob::CheckpointPath() const {
  // MakeBed runs into <out>.run.h5; RunCompaction into <out> itself (scenario/run_context.h).
  return kind == Kind::kBed ? Base(out) + ".run.checkpoint.h5" : Base(out) + ".checkpoint.h5";
}

std::vector<std::string> DemJob::Argv(const std::string& program, int threads) const {
  std::vector<std::string> a{program, "-q", kind == Kind::kBed ? "bed" : "compact", config};
  for (const auto& o : overrides) {
    a.push_back("--set");
    a.push_back(o);
  }
  if (kind == Kind::kPass) {
    a.insert(a.end(), {"--bed", bed, "--speed", io::FormatDouble(speed_mps), "--depth",
                       io::FormatDouble(depth_mm)});
  }
  a.insert(a.end(), {"--out", out, "--threads", std::to_string(threads)});
  if (resume) a.push_back("--resume");
  return a;
}

bool JobOutputComplete(const DemJob& job) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(job.out, ec)) return false;
  try {
    if (job.kind == DemJob::Kind::kBed) {
      scenario::ReadBedReport(job.out);
      return true;
    }
    return io::H5File::OpenRead(job.out).Exists("compaction");
  } catch (const Error&) {
    return false;
  }
}

JobOutcome RunJobHere(const DemJob& job) {
  const auto t0 = std::chrono::steady_clock::now();
  // The job's own progress bars and reports would drown the calibration's log (as `seedbed -q`
  // does for worker processes); warnings and errors still show, and everything with --verbose.
  const log::Level level = log::GetLevel();
  if (level == log::Level::kInfo) log::SetLevel(log::Level::kWarning);
  struct Restore {
    log::Level level;
    ~Restore() { log::SetLevel(level); }
  } restore{level};
  JobOutcome outcome;
  try {
    const Config root = Config::LoadFile(job.config, job.overrides);
    if (job.kind == DemJob::Kind::kBed) {
      scenario::MakeBed(root, job.out, job.resume);
    } else {
      scenario::RunCompaction(root, job.bed, job.speed_mps, job.depth_mm, job.out, job.resume);
    }
    if (StopRequested()) {
      outcome.status = JobStatus::kInterrupted;
      DiscardInterruptedOutput(job);
    } else if (!JobOutputComplete(job)) {
      outcome.status = JobStatus::kFailed;
      outcome.message = "the job ended without writing its result";
    }
  } catch (const Error& e) {
    outcome.status = JobStatus::kFailed;
    outcome.message = e.what();
  }
  outcome.wall_s = Since(t0);
  return outcome;
}

namespace {

class InProcessExecutor final : public Executor {
 public:
  explicit InProcessExecutor(int threads) : threads_(threads) {}
  std::string Describe() const override {
    return StrCat("in this process, ", threads_, " thread", threads_ == 1 ? "" : "s");
  }
  int Slots() const override { return 1; }
  int Running() const override { return pending_ ? 1 : 0; }
  void Start(int ticket, const DemJob& job) override {
    SEEDBED_ASSERT(!pending_);
    ticket_ = ticket;
    job_ = job;
    pending_ = true;
  }
  std::pair<int, JobOutcome> Wait() override {
    SEEDBED_ASSERT(pending_);
    pending_ = false;
    if (threads_ > 0) omp_set_num_threads(threads_);
    return {ticket_, RunJobHere(job_)};
  }

 private:
  int threads_;
  bool pending_ = false;
  int ticket_ = 0;
  DemJob job_;
};

class ProcessExecutor final : public Executor {
 public:
  ProcessExecutor(std::string program, int workers, int threads)
      : program_(std::move(program)), workers_(workers), threads_(threads) {}

  ~ProcessExecutor() override {
    // Leaving with workers still running (an exception): stop them, they checkpoint.
    for (auto& [pid, r] : running_) kill(pid, SIGTERM);
    for (auto& [pid, r] : running_) {
      int status = 0;
      waitpid(pid, &status, 0);
    }
  }

  std::string Describe() const override {
    return StrCat(workers_, " worker process", workers_ == 1 ? "" : "es", " x ", threads_,
                  " thread", threads_ == 1 ? "" : "s", " (", program_, ")");
  }
  int Slots() const override { return workers_; }
  int Running() const override { return static_cast<int>(running_.size()); }

  void Start(int ticket, const DemJob& job) override {
    SEEDBED_ASSERT(Running() < Slots());
    const std::vector<std::string> argv = job.Argv(program_, threads_);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, job.log.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, program_.c_str(), &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) Fail("cannot start the worker ", program_, ": ", std::strerror(rc));
    running_[pid] = {ticket, job, std::chrono::steady_clock::now()};
  }

  std::pair<int, JobOutcome> Wait() override {
    SEEDBED_ASSERT(!running_.empty());
    bool forwarded = false;
    while (true) {
      if (StopRequested() && !forwarded) {
        // Workers in our process group got a terminal's SIGINT already; a SIGTERM sent to this
        // process alone is passed on so that they checkpoint too.
        for (auto& [pid, r] : running_) kill(pid, SIGTERM);
        forwarded = true;
      }
      for (auto it = running_.begin(); it != running_.end(); ++it) {
        int status = 0;
        const pid_t done = waitpid(it->first, &status, WNOHANG);
        if (done == 0) continue;
        Worker r = it->second;
        running_.erase(it);
        JobOutcome o;
        o.wall_s = Since(r.start);
        const bool exited = done > 0 && WIFEXITED(status);
        const int code = exited ? WEXITSTATUS(status) : -1;
        if (StopRequested()) {
          o.status = JobStatus::kInterrupted;
          DiscardInterruptedOutput(r.job);
        } else if (exited && code == 0 && JobOutputComplete(r.job)) {
          o.status = JobStatus::kOk;
        } else {
          o.status = JobStatus::kFailed;
          o.message = done < 0 ? StrCat("lost the worker: ", std::strerror(errno))
                      : exited
                          ? StrCat("exit status ", code, ": ", LogTail(r.job.log))
                          : StrCat("killed by signal ", WTERMSIG(status), " (log ", r.job.log, ")");
        }
        return {r.ticket, o};
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

 private:
  struct Worker {
    int ticket;
    DemJob job;
    std::chrono::steady_clock::time_point start;
  };
  std::string program_;
  int workers_, threads_;
  std::map<pid_t, Worker> running_;
};

}  // namespace

std::unique_ptr<Executor> MakeInProcessExecutor(int threads) {
  return std::make_unique<InProcessExecutor>(threads);
}

std::unique_ptr<Executor> MakeProcessExecutor(const std::string& program, int workers,
                                              int threads) {
  if (workers < 1) Fail("worker processes: ", workers, ": need at least 1");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(program, ec) || access(program.c_str(), X_OK) != 0) {
    Fail("worker program '", program, "' is not an executable file");
  }
  return std::make_unique<ProcessExecutor>(program, workers, threads);
}

}  // namespace seedbed::calibration
