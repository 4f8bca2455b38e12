// RunContext: what every long run shares — the output file with its provenance, snapshots,
// sensor recording, periodic checkpoints, a progress bar, a clean stop on Ctrl-C (SIGINT/SIGTERM
// write a checkpoint and end the run), resuming from a checkpoint, and the closing summary with
// the throughput in sphere-steps per second.
//
//   output:
//     file: out/run.h5               # the HDF5 result (--out overrides)
//     snapshot_interval_s: 0.01      # 0 = first and last frame only
//     checkpoint_interval_s: 0.05    # 0 = only when stopped or at the end
//   sensors: {rate_hz: 100, mode: mean}
//
// Files: <file>, its ParaView sidecar <file without .h5>.xdmf, and the checkpoint
// <file without .h5>.checkpoint.h5 (written atomically; removed when a run completes unless
// output.keep_checkpoint is true).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "seedbed/io/h5.h"
#include "seedbed/io/snapshot.h"
#include "seedbed/scenario/scene.h"
#include "seedbed/sensors/recorder.h"

namespace seedbed::scenario {

struct OutputOptions {
  std::string file = "out/run.h5";
  double snapshot_interval_s = 0;
  double checkpoint_interval_s = 0;
  bool keep_checkpoint = false;
  static OutputOptions FromConfig(const Config& node);
  std::string Base() const;  // file without ".h5"
  std::string CheckpointPath() const { return Base() + ".checkpoint.h5"; }
};

// Throughput and cost figures of a run.
struct RunSummary {
  std::int64_t steps = 0;
  double wall_s = 0;
  double simulated_s = 0;
  std::size_t spheres = 0;
  std::size_t clumps = 0;
  int threads = 1;
  double SphereStepsPerSecond() const { return wall_s > 0 ? spheres * steps / wall_s : 0; }
  std::string Describe(const dynamics::StageTimes& times, double contacts_per_sphere,
                       double bytes_per_sphere, std::int64_t builds,
                       std::int64_t partial_builds) const;
};

class RunContext {
 public:
  // `kind` names the command in the files ("run", "bed", ...). With `resume` the run continues
  // from the checkpoint if one exists (the scene must have been built without particles).
  RunContext(Scene& scene, const OutputOptions& output, const sensors::RecorderOptions& sensors,
             std::string kind, bool resume);
  ~RunContext();

  // Steps until the world reaches `end_time` (or `steps` more steps if end_time < 0), with a
  // progress bar labelled `label`. `after_step` runs after every step and may return false to
  // end early. Returns false if the run was interrupted (a checkpoint has then been written).
  bool Advance(double end_time, const std::string& label,
               const std::function<bool(dynamics::World&)>& after_step = {},
               std::int64_t steps = -1);

  // Writes the sensor series, the summary and the sidecars, and closes the file. Removes the
  // checkpoint unless asked to keep it (or the run was interrupted).
  void Finish(bool completed);
  void WriteCheckpointNow();
  // Writes the time step into /input (dt_s and its report). The constructor does; a scenario
  // that sets up its particles after it (compact reads its bed then) calls it again.
  void RecordTimeStep();
  // Writes a snapshot frame now. The constructor writes the first one; a scenario that sets up
  // its particles after it (compact) calls this once they are there, so that the file starts
  // with the state the run starts from.
  void Snapshot() { MaybeSnapshot(true); }

  io::H5File& file() { return *file_; }
  sensors::Recorder& recorder() { return *recorder_; }
  bool resumed() const { return resumed_; }
  // Steps and wall time of the whole run: a resumed run adds those its checkpoint carries.
  const RunSummary& summary() const { return summary_; }
  // The closing summary line (after Finish).
  const std::string& summary_line() const { return summary_line_; }
  // A scenario's own state in checkpoints: `save_extra` writes it into /extra/scenario; after a
  // resume, RestoreScenario() hands that group to `restore`.
  std::function<void(io::Group&)> save_extra;
  void RestoreScenario(const std::function<void(const io::Group&)>& restore);
  // Forgets the timings so far (after a warm-up that should not count).
  void ResetSummary();
  static bool Interrupted();

 private:
  void MaybeSnapshot(bool force);

  Scene& scene_;
  OutputOptions output_;
  std::string kind_;
  std::unique_ptr<io::H5File> file_;
  std::unique_ptr<io::SnapshotWriter> snapshots_;
  std::unique_ptr<sensors::Recorder> recorder_;
  RunSummary summary_;
  double next_snapshot_ = 0;
  std::int64_t last_snapshot_step_ = -1;
  double next_checkpoint_ = 0;
  bool resumed_ = false;
  std::size_t baseline_rss_ = 0;
  std::string summary_line_;
};

// Resident set size of this process now and at its peak [bytes].
std::size_t CurrentRss();
std::size_t PeakRss();
// Records the current RSS as the process's baseline (before any scene exists); the memory per
// sphere in run summaries is (peak - baseline) / spheres. main() calls it first thing.
void RecordBaselineRss();

}  // namespace seedbed::scenario
