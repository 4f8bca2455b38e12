// `seedbed compact`: one roller pass over a settled bed, then penetrometer probes (SPEC
// section 4, paper sections 2.2 and 3.1).
//
//   roller:
//     diameter_m: 0.23
//     length_m: 1.1        # the real roller; forces of the slice are scaled to it
//     rpm: 175             # driven spin
//     sense: rolling       # rolling (bottom moving backwards, as when rolling) or counter
//     material: steel
//     approach_m: 0.02     # gap between the roller and the start wall at t = 0
//     exit_gap_m: 0.23     # the roller stops and rises when its front is this far from the far
//                          # wall (default: one diameter), so that the soil it pushes ahead is
//                          # never squeezed against the wall
//     lift_speed_mps: 0.2  # ... rising out of the soil at this speed
//   probes:
//     count: 19
//     diameter_m: 0.012    # TJSD-750
//     tip_angle_deg: 30
//     length_m: 0.3
//     speed_mps: 0.05      # penetration speed
//     depth_m: 0.1         # penetration depth below the local compacted surface
//     clearance_m: 0.01    # the tips start this far above the local surface
//     material: steel
//     settle_s: 0.1        # wait after the roller has left, before the probes start
//     time_step: pass      # or probe_speed: see below
//   window: {onset_fraction: 0.05, smooth_s: 0.05, band_sigmas: 3, band_fraction: 0.05}
//   active_zone: {roller_behind_m: 0.5, roller_ahead_m: 0.8, probe_reach_m: 0.1}
//                        # move only the soil near the roller, then near the probes
//                        # (scenario/active_zone.h); absent: all of the soil moves
//
// Phases: (1) the roller, its bottom at depth h below the bed's surface height (h = 0, see
// scenario/surface.h), enters from the start wall at speed v while spinning, travels until its
// front is exit_gap_m from the far wall and rises out; Fn (vertical force on the roller) and the
// draught force are sampled at 100 Hz and scaled to the roller length; the full-contact window
// t1..t2 is detected (scenario/window.h) and Fn0 is the mean of Fn over it. (2) After settle_s the
// probes, spread evenly over the track the roller compacted in t1..t2 (two staggered rows across
// the slice), penetrate synchronously; the force on each is sampled at 100 Hz; SC_i = max F_i / S
// with S = pi d^2 / 4, and SC = max of the average force / S (the paper's definition), in kPa.
//
// Time step of the probe phase: by default (`time_step: pass`) that of the roller phase. With
// `time_step: probe_speed` the probe phase re-applies the run's time-step rule (Scene) with the
// probe speed as the reference speed instead of time_step.reference_speed_mps, kept within the
// stable limit (10 steps per contact) at the speed of the fastest clump when the probes start;
// on the default slice that is the Rayleigh bound, 1.7 times the roller-phase step, and it
// lowered SC by 8-10 % on the 0.2 m and the default slice (docs/convergence.md), so it is not
// the default.
#pragma once

#include <string>
#include <vector>

#include "seedbed/core/config.h"
#include "seedbed/io/h5.h"
#include "seedbed/scenario/active_zone.h"
#include "seedbed/scenario/window.h"

namespace seedbed::scenario {

struct RollerOptions {
  double diameter = 0.23;
  double length = 1.1;
  double rpm = 175;
  bool rolling = true;
  std::string material = "steel";
  double approach = 0.02;
  double exit_gap = -1;  // < 0: one diameter
  double lift_speed = 0.2;
  double ExitGap() const { return exit_gap < 0 ? diameter : exit_gap; }
  // Fails unless a bed of `bed_length` leaves the roller a full-contact stretch: its centre
  // travels to L - R - exit_gap and is fully in the bed from about x = R on.
  void CheckBedLength(double bed_length) const;
};

struct ProbeOptions {
  int count = 19;
  double diameter = 0.012;
  double tip_angle_deg = 30;
  double length = 0.3;
  double speed = 0.05;
  double depth = 0.1;
  double clearance = 0.01;
  std::string material = "steel";
  double settle = 0.1;
  bool own_time_step = false;  // time_step: probe_speed (true) or pass
};

struct CompactionOptions {
  RollerOptions roller;
  ProbeOptions probes;
  WindowOptions window;
  ActiveZoneOptions active_zone;
  // Reads roller, probes, window and active_zone from the config root.
  static CompactionOptions FromConfig(const Config& root);
};

struct CompactionResult {
  double speed_mps = 0;
  double depth_mm = 0;
  double surface_height_m = 0;  // the bed's h = 0
  double slice_width_m = 0;
  double scale = 0;  // roller length / slice width
  // Roller, 100 Hz, scaled to the roller length.
  std::vector<double> time_s, Fn_N, draught_N, roller_x_m;
  ContactWindow window;       // of Fn
  WindowTrend Fn_trend;       // how much Fn still rises with x over t1..t2
  double Fn0_N = 0;           // mean Fn over t1..t2
  double Fn0_std_N = 0;       // standard deviation of Fn over t1..t2
  double draught_mean_N = 0;  // mean draught over t1..t2
  // Probes, 100 Hz.
  std::vector<double> probe_x_m, probe_y_m, probe_surface_m;
  std::vector<double> probe_time_s;
  std::vector<std::vector<double>> probe_force_N;  // [probe][sample]
  std::vector<double> probe_depth_m;               // penetration depth of the tips at each sample
  std::vector<double> Fp_mean_N;                   // average over the probes
  std::vector<double> SC_probe_kPa;                // max F_i / S
  double SC_kPa = 0;                               // max of Fp_mean / S
  double SC_mean_kPa = 0;                          // mean of SC_probe
  double SC_std_kPa = 0;                           // standard deviation of SC_probe
  double probe_dt_s = 0;                           // time step of the probe phase
  // Mean fraction of the clumps free to move in the roller phase and in the probe phase
  // (active_zone; 1 without it).
  double free_fraction_pass = 1;
  double free_fraction_probes = 1;
  bool stopped = false;  // interrupted (Ctrl-C): only the checkpoint was written, no result
  // Cost.
  int clumps = 0;
  int spheres = 0;
  std::int64_t steps = 0;
  double wall_s = 0;
  double SphereStepsPerSecond() const { return wall_s > 0 ? spheres * double(steps) / wall_s : 0; }
  std::string Describe() const;
};

// Checks the inputs before any simulation (depth deeper than the bed, speed <= 0, a bed made
// with other config sections) and runs the pass with probes. Writes `out` (HDF5: the run's
// snapshots, sensor series and the /compaction group). With `resume` an interrupted run
// continues from its checkpoint.
CompactionResult RunCompaction(const Config& root, const std::string& bed_path, double speed_mps,
                               double depth_mm, const std::string& out, bool resume);

// The smallest distance in the horizontal plane between two probes at (x, y), or between a
// probe and a periodic image of any probe when period > 0 (the slice width). `compact` warns
// when it is below kMinProbeSpacingDiameters probe diameters: synchronous probes closer than
// that compress the same soil and measure a higher SC. On the 0.2 m slice at h = 40 mm,
// probes 2.75 diameters apart measured twice the SC of probes 4.8 diameters apart; at h = 120 mm
// probes 4.8 diameters apart measured 8 % more SC than probes 5.8 diameters apart on the same
// passes, and 5.8 diameters agreed with a slice twice as wide (docs/convergence.md).
inline constexpr double kMinProbeSpacingDiameters = 5.0;
double NearestProbeSpacing(const std::vector<double>& x, const std::vector<double>& y,
                           double period);

void WriteCompactionResult(io::Group& group, const CompactionResult& result);
CompactionResult ReadCompactionResult(const io::Group& group);

// Throws Error naming the first key of the bed-defining sections (kBedSections of bed.h) whose
// value differs between the bed file's config and `root`.
void CheckBedMatchesConfig(const std::string& bed_path, const Config& root);

}  // namespace seedbed::scenario
