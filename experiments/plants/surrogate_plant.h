// The surrogate plant: compact force and compactness from fitted response surfaces Fn0(h, v) and
// SC(h, v) (calibration/fit/response_surface.h: the paper's curves, or a `seedbed fit` result),
// with a first-order force lag and seeded field disturbances. A 100 m field runs in milliseconds.
//
// Model, at the end of sample k (t = k dt, roller at x = v t, roller-bottom height y [mm] as the
// closed loop commands it):
//   field depth   h(x)  = -y + ground(x) + slope(x) + loose(x)                          [mm]
//     ground(x) = ground.std_mm * G(x)      G: Gauss-Markov, correlation ground.correlation_m
//     slope(x)  = slope.std_mm * S(x)       S: steps at gaps ~ slope.mean_spacing_m, ramped
//     loose(x)  = loose_soil.std_mm * (v / v_ref)^loose_soil.speed_exponent * L(x)
//   strength      s(x)  = exp(sk * K(x) - sk^2 / 2)   (lognormal, mean 1),
//                 sk = strength.std * (v / v_ref)^strength.speed_exponent
//   equivalent DEM state: h_eq = depth_scale * h,  v_eq = v_ref + speed_sensitivity * (v - v_ref)
//   static force  F_s   = strength_factor * s * Fn0(h_eq, v_eq)            (0 for h <= 0)
//   roller force  F    += (1 - exp(-dt / force_lag_s)) * (F_s - F)         (first-order lag)
//   measured      F_m   = F + sensor.noise_N * n_k + spikes(t)             (n_k ~ N(0, 1))
//   compactness   SC(x) = strength_factor * s^strength_sc_exponent * SC(h_eq, v_eq)  (0, h <= 0)
// and a penetrometer reading at position p is SC(p) (interpolated between samples) times
// (1 + penetrometer.relative_std * n), clipped at 0.
//
// The field mapping (strength_factor, depth_scale, speed_sensitivity) carries the paper's DEM
// surfaces over to field soil: Table 2 is field soil, Fn0 and SC are the DEM soil's. The default
// values of every amplitude and of the mapping are the Table 2 fit (docs/control.md); G, S, L, K
// and the noise are independent seeded streams of the run seed.
#pragma once

#include <memory>
#include <vector>

#include "calibration/fit/response_surface.h"
#include "experiments/control/plant.h"
#include "experiments/plants/random_fields.h"
#include "seedbed/core/rng.h"

namespace seedbed::experiments {

struct SurrogateOptions {
  struct Spike {
    double time_s = 0;      // start [s]
    double duration_s = 0;  // [s], > 0
    double force_N = 0;     // added to the measured force [N]
  };
  // Defaults: the field of the paper's Table 2 as fitted by `seedbed control --table2
  // experiments/configs/table2.yaml` (rounded; docs/control.md). Correlation lengths, the slope
  // process, sensor noise, penetrometer scatter and the force lag are set, not fitted.
  double force_lag_s = 0.15;  // first-order lag of the roller force [s], >= 0
  double grid_m = 0.1;        // spacing of the sampled random profiles [m]
  // Field mapping onto the DEM surfaces.
  double strength_factor = 1.108;     // field soil strength relative to the DEM soil [-]
  double depth_scale = 0.6955;        // DEM-equivalent depth per mm of field depth [-]
  double speed_sensitivity = 3.36;    // dv_eq / dv [-]
  double reference_speed_mps = 1.0;   // v_ref [m/s]
  double strength_sc_exponent = 1.0;  // SC ~ s^exponent [-]
  // Disturbances.
  double ground_std_mm = 2.0, ground_correlation_m = 30;
  double slope_std_mm = 3.0, slope_mean_spacing_m = 40, slope_transition_m = 3;
  double loose_std_mm = 5.71, loose_correlation_m = 10, loose_speed_exponent = 4.50;
  double strength_std = 0.213, strength_correlation_m = 20, strength_speed_exponent = 0;
  double sensor_noise_N = 100;  // white noise of the force sensors at the sample rate [N]
  std::vector<Spike> spikes;
  double penetrometer_relative_std = 0.05;  // point-scale scatter of one reading [-]

  // Reads the `plant.surrogate:` mapping (see docs/control.md for the layout and defaults).
  static SurrogateOptions FromConfig(const Config& node);
};

class SurrogatePlant final : public Plant {
 public:
  // `source` names the surface in Info() ("paper" or the fit file).
  SurrogatePlant(calibration::ResponseSurface surface, const SurrogateOptions& options,
                 std::string source = "paper");

  std::string Name() const override { return "surrogate"; }
  void Start(const PlantSetup& setup) override;
  PlantSample Advance(double height_from_mm, double height_to_mm) override;
  std::vector<double> Compactness_kPa(const std::vector<double>& positions_m) override;
  std::vector<std::pair<std::string, std::string>> Info() const override;
  // Checkpoints: the sample count, the lagged force and the compactness profile so far; the
  // random profiles are rebuilt from the seed and the sensor stream is replayed.
  bool CanCheckpoint() const override { return true; }
  void WriteCheckpoint(const std::string& path,
                       const std::function<void(io::Group&)>& extra) const override;
  void Resume(const PlantSetup& setup, const std::string& path) override;

  // The noise-free static model at a position for a given roller height (used by tests and by
  // the Table 2 fit's checks).
  struct State {
    double depth_mm, strength, static_force_N, compactness_kPa;
  };
  State StaticState(double x_m, double height_mm) const;
  const SurrogateOptions& Options() const { return options_; }
  double EquivalentSpeed_mps() const;

 private:
  calibration::ResponseSurface surface_;
  SurrogateOptions options_;
  std::string source_;
  PlantSetup setup_;
  bool started_ = false;
  GaussMarkovProfile ground_, loose_, strength_;
  StepProfile slope_;
  std::unique_ptr<Rng> sensor_rng_;
  double loose_amplitude_mm_ = 0;  // loose_std_mm at this run's speed
  double strength_log_std_ = 0;    // sk at this run's speed
  std::int64_t k_ = 0;
  double force_ = 0;
  std::vector<double> profile_x_, profile_sc_;
};

// Factory for the registry: reads `plant.surrogate:`: `surface` ("paper", the default, or the
// path of a `seedbed fit` result file, fit.json, relative to the config file) and the options.
std::unique_ptr<Plant> MakeSurrogatePlant(const Config& node);

}  // namespace seedbed::experiments
