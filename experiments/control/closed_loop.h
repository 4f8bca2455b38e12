// One field run: controller, electric cylinder and plant in a closed loop, sampled at the
// controller's rate, plus the run's metrics (paper section 3.2-3.3, Table 2).
//
// Sample k = 1 ... N (t_k = k dt, N = ceil(track_length / (v dt))):
//   1. the plant advances one period with the roller moving from the height at t_{k-1} to the
//      height at t_k and returns the measured force F_k;
//   2. the controller sees (t_k, F_k, F0(t_k)) and may command a new drive;
//   3. the cylinder runs over [t_k, t_{k+1}] (with F_k as its load), which sets the height the
//      plant sees in the next period.
// After the last sample the plant is probed at `readings` equally spaced positions over the
// measured part of the track, x_i = lead_in + (i + 1/2) L / readings, L = track - lead_in.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "experiments/control/actuator.h"
#include "experiments/control/controller.h"
#include "experiments/control/plant.h"

namespace seedbed {
class Progress;
}

namespace seedbed::experiments {

// A piecewise-constant set point: F0(t) = value of the last step with time_s <= t (the first
// step holds before its time too).
struct SetpointStep {
  double time_s = 0;
  double setpoint_N = 0;
};

struct RunOptions {
  std::string name = "run";
  double speed_mps = 0.95;      // forward speed [m/s]
  double track_length_m = 100;  // total travel [m]
  double lead_in_m = 0;         // travel before the measured part of the track [m]
  std::uint64_t seed = 1;
  double initial_rod_mm = 285;  // rod position at t = 0 (the constant position without control)
  std::vector<SetpointStep> setpoint;  // empty: no set point (constant-position runs)
  int readings = 40;                   // penetrometer readings along the measured track
  double band_N = 300;                 // |F - F0| band of the "within band" metric [N]
  // When the roller first reached the soil: the first sample with depth_mm > 0 if the plant
  // reports depth; otherwise the first sample from which the measured force stays above
  // contact_force_N [N] for contact_hold_s [s].
  double contact_force_N = 300;
  double contact_hold_s = 0.25;
  bool progress = false;  // show a progress bar (stderr) while the run goes (long DEM runs)

  double SetpointAt(double t_s) const;
};

// One row per sample.
struct TimeSeries {
  std::vector<double> time_s, travel_m, force_N, setpoint_N, e_N, ec_N, e_norm, ec_norm, output,
      weight_s, c0_s, drive_cmd_s, rod_mm, roller_height_mm, depth_mm, true_force_N,
      compactness_kPa;
  std::vector<std::int32_t> label, moving;
  std::size_t Size() const { return time_s.size(); }
};

struct Metrics {
  // Penetrometer readings (the paper's 40 points).
  double sc_mean_kPa = kNaN, sc_std_kPa = kNaN, sc_cv_percent = kNaN;
  // Force, over the measured track after the roller first reached the soil (NaN without
  // contact; the band metrics and IAE also need a set point).
  double contact_time_s = kNaN;        // when the roller first reached the soil
  double within_band_fraction = kNaN;  // share of samples with |F - F0| <= band_N
  // The same from the first sample (after contact) inside the band: the paper's "force held
  // within 2200 +- 300 N" once the set point was reached (Test #1, from t2).
  double reach_time_s = kNaN;
  double within_band_after_reach_fraction = kNaN;
  double iae_Ns = kNaN;  // integral of |F - F0| dt
  double force_mean_N = kNaN, force_std_N = kNaN;
  // Rod motion over the whole run.
  double rod_travel_mm = 0;  // total |dz|
  int rod_reversals = 0;     // changes of the direction of rod motion
  int moves = 0;             // drive commands issued
};

struct RunResult {
  RunOptions options;
  std::string controller, plant;
  double sample_period_s = 0;
  TimeSeries series;
  std::vector<double> reading_position_m, reading_sc_kPa;
  Metrics metrics;
  std::vector<std::pair<std::string, std::string>> plant_info;
};

// Runs the loop. The controller's sample period is the loop's; the plant gets the run seed.
RunResult RunClosedLoop(const RunOptions& options, Controller& controller,
                        ElectricCylinder& cylinder, Plant& plant);

// The same loop one sample at a time, so that a run can be stopped, checkpointed and resumed
// (SPEC section 6): RunClosedLoop is Start(), Step() until Done(), Finish(). A checkpoint holds
// the plant's state (Plant::WriteCheckpoint), and in /extra/control/loop the sample count, the
// series so far, the controller's state (e and ec history, the C0 window and the phase of the
// statistical period) and the cylinder's; Resume() in a new process continues to the bit.
class ClosedLoop {
 public:
  // Throws seedbed::Error for bad options (speed, track, readings). The objects must outlive
  // the loop.
  ClosedLoop(const RunOptions& options, Controller& controller, ElectricCylinder& cylinder,
             Plant& plant);
  ~ClosedLoop();

  void Start();
  // Instead of Start: continues from a checkpoint written by WriteCheckpoint for the same run.
  void Resume(const std::string& path);
  bool Done() const { return k_ >= n_; }
  // One sample (precondition: started and not Done).
  void Step();
  std::size_t SamplesDone() const { return k_; }
  std::size_t TotalSamples() const { return n_; }
  double SamplePeriod_s() const { return dt_; }
  // Writes a checkpoint through the plant (Error if it cannot be checkpointed); `extra`, if
  // given, adds to the group /extra/control.
  void WriteCheckpoint(const std::string& path,
                       const std::function<void(io::Group&)>& extra = {}) const;
  // Probes the plant and computes the metrics (precondition: Done).
  RunResult Finish();

 private:
  RunOptions options_;
  Controller& controller_;
  ElectricCylinder& cylinder_;
  Plant& plant_;
  double dt_ = 0;
  std::size_t n_ = 0, k_ = 0;
  bool started_ = false;
  double height_before_ = 0, rod_before_ = 0;
  RunResult result_;
  std::unique_ptr<Progress> progress_;
  PlantSetup Setup() const;
};

// The series in a group (one dataset per column) and back; Read checks the column lengths.
void WriteSeries(io::Group& group, const TimeSeries& series);
TimeSeries ReadSeries(const io::Group& group);

// Metrics of a finished series and readings (exposed for tests).
Metrics ComputeMetrics(const RunOptions& options, const TimeSeries& series,
                       const std::vector<double>& readings_kPa, double sample_period_s);

// Sample mean and sample standard deviation (n - 1); NaN for fewer than two values.
double Mean(const std::vector<double>& v);
double SampleStd(const std::vector<double>& v);

}  // namespace seedbed::experiments
