#include "calibration/calibrate/mpi.h"

#include <omp.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "seedbed/core/error.h"
#include "seedbed/core/log.h"

#ifdef SEEDBED_HAVE_MPI
// The C API only (seedbed links MPI::MPI_C, not Open MPI's deprecated C++ bindings).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace seedbed::calibration {

bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"}) {
    if (std::getenv(v)) return true;
  }
  return false;
}

#ifdef SEEDBED_HAVE_MPI

bool HaveMpi() { return true; }

namespace {

constexpr int kTagJob = 1;
constexpr int kTagStop = 2;
constexpr int kTagOutcome = 3;
constexpr auto kPoll = std::chrono::milliseconds(20);

std::string Encode(const DemJob& j) {
  std::ostringstream o;
  o.precision(17);
  o << (j.kind == DemJob::Kind::kBed ? "bed" : "pass") << '\n'
    << j.config << '\n'
    << j.bed << '\n'
    << j.out << '\n'
    << j.log << '\n'
    << j.speed_mps << '\n'
    << j.depth_mm << '\n'
    << (j.resume ? 1 : 0) << '\n'
    << j.overrides.size() << '\n';
  for (const auto& s : j.overrides) o << s << '\n';
  return o.str();
}

DemJob DecodeJob(const std::string& text) {
  std::istringstream in(text);
  DemJob j;
  std::string kind, line;
  std::getline(in, kind);
  j.kind = kind == "bed" ? DemJob::Kind::kBed : DemJob::Kind::kPass;
  std::getline(in, j.config);
  std::getline(in, j.bed);
  std::getline(in, j.out);
  std::getline(in, j.log);
  std::getline(in, line);
  j.speed_mps = std::stod(line);
  std::getline(in, line);
  j.depth_mm = std::stod(line);
  std::getline(in, line);
  j.resume = line == "1";
  std::getline(in, line);
  const std::size_t n = std::stoul(line);
  for (std::size_t i = 0; i < n && std::getline(in, line); ++i) j.overrides.push_back(line);
  return j;
}

std::string Encode(const JobOutcome& o) {
  std::ostringstream s;
  s.precision(17);
  s << static_cast<int>(o.status) << '\n' << o.wall_s << '\n' << o.message;
  return s.str();
}

JobOutcome DecodeOutcome(const std::string& text) {
  std::istringstream in(text);
  JobOutcome o;
  std::string line;
  std::getline(in, line);
  o.status = static_cast<JobStatus>(std::stoi(line));
  std::getline(in, line);
  o.wall_s = std::stod(line);
  std::ostringstream rest;
  rest << in.rdbuf();
  o.message = rest.str();
  return o;
}

void Send(const std::string& text, int dest, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

// Waits (polling) for a message from `source` (or any) with `tag` (or any); returns its text.
std::string Receive(int source, int tag, MPI_Status* status) {
  while (true) {
    int flag = 0;
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, status);
    if (flag) break;
    std::this_thread::sleep_for(kPoll);
  }
  int count = 0;
  MPI_Get_count(status, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, status->MPI_SOURCE, status->MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

class MpiExecutor final : public Executor {
 public:
  explicit MpiExecutor(int size) : size_(size) {
    for (int r = 1; r < size; ++r) free_.insert(r);
  }
  ~MpiExecutor() override {
    for (int r = 1; r < size_; ++r) Send("", r, kTagStop);
  }
  std::string Describe() const override {
    return StrCat(size_ - 1, " MPI worker rank", size_ == 2 ? "" : "s", " (rank 0 coordinates)");
  }
  int Slots() const override { return size_ - 1; }
  int Running() const override { return static_cast<int>(busy_.size()); }
  void Start(int ticket, const DemJob& job) override {
    SEEDBED_ASSERT(!free_.empty());
    const int rank = *free_.begin();
    free_.erase(free_.begin());
    busy_[rank] = ticket;
    Send(Encode(job), rank, kTagJob);
  }
  std::pair<int, JobOutcome> Wait() override {
    SEEDBED_ASSERT(!busy_.empty());
    MPI_Status status;
    const std::string text = Receive(MPI_ANY_SOURCE, kTagOutcome, &status);
    const int rank = status.MPI_SOURCE;
    const int ticket = busy_.at(rank);
    busy_.erase(rank);
    free_.insert(rank);
    return {ticket, DecodeOutcome(text)};
  }

 private:
  int size_;
  std::set<int> free_;
  std::map<int, int> busy_;  // rank -> ticket
};

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  int already = 0;
  MPI_Initialized(&already);
  if (!already) {
    MPI_Init(argc, argv);
    initialised_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (initialised_) MPI_Finalize();
}

std::unique_ptr<Executor> MakeMpiExecutor(const MpiSession& session) {
  if (session.rank() != 0 || session.size() < 2) {
    throw InternalError("MakeMpiExecutor: needs rank 0 of two or more ranks");
  }
  return std::make_unique<MpiExecutor>(session.size());
}

void RunMpiWorker(const MpiSession& session, int threads) {
  if (threads > 0) omp_set_num_threads(threads);
  log::Info("calibrate: rank ", session.rank(), " waiting for DEM jobs");
  while (true) {
    MPI_Status status;
    const std::string text = Receive(0, MPI_ANY_TAG, &status);
    if (status.MPI_TAG == kTagStop) break;
    const DemJob job = DecodeJob(text);
    log::Info("calibrate: rank ", session.rank(), ": ", job.Describe());
    Send(Encode(RunJobHere(job)), 0, kTagOutcome);
  }
}

#else  // no MPI in this build

bool HaveMpi() { return false; }

MpiSession::MpiSession(int*, char***) {}
MpiSession::~MpiSession() = default;

std::unique_ptr<Executor> MakeMpiExecutor(const MpiSession&) {
  Fail("this seedbed was built without MPI (SEEDBED_HAVE_MPI): run without mpirun");
}

void RunMpiWorker(const MpiSession&, int) {
  Fail("this seedbed was built without MPI (SEEDBED_HAVE_MPI): run without mpirun");
}

#endif

}  // namespace seedbed::calibration
