#include "experiments/control/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

#include "seedbed/core/error.h"
#include "seedbed/core/progress.h"

namespace seedbed::experiments {

double RunOptions::SetpointAt(double t_s) const {
  if (setpoint.empty()) return kNaN;
  double value = setpoint.front().setpoint_N;
  for (const auto& step : setpoint) {
    if (step.time_s <= t_s) value = step.setpoint_N;
  }
  return value;
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double SampleStd(const std::vector<double>& v) {
  if (v.size() < 2) return kNaN;
  const double m = Mean(v);
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

Metrics ComputeMetrics(const RunOptions& options, const TimeSeries& s,
                       const std::vector<double>& readings_kPa, double dt) {
  Metrics m;
  m.sc_mean_kPa = Mean(readings_kPa);
  m.sc_std_kPa = SampleStd(readings_kPa);
  m.sc_cv_percent = 100.0 * m.sc_std_kPa / m.sc_mean_kPa;

  const std::size_t n = s.Size();
  // Contact.
  std::size_t contact = n;
  const bool has_depth = n > 0 && std::none_of(s.depth_mm.begin(), s.depth_mm.end(),
                                               [](double d) { return std::isnan(d); });
  if (has_depth) {
    for (std::size_t k = 0; k < n && contact == n; ++k) {
      if (s.depth_mm[k] > 0) contact = k;
    }
  } else {
    const auto hold = static_cast<std::size_t>(std::ceil(options.contact_hold_s / dt));
    std::size_t run = 0;
    for (std::size_t k = 0; k < n && contact == n; ++k) {
      run = s.force_N[k] > options.contact_force_N ? run + 1 : 0;
      if (run > hold) contact = k + 1 - run;
    }
  }
  if (contact < n) m.contact_time_s = s.time_s[contact];

  if (contact < n) {
    std::vector<double> forces;
    for (std::size_t k = contact; k < n; ++k) {
      if (s.travel_m[k] >= options.lead_in_m) forces.push_back(s.force_N[k]);
    }
    m.force_mean_N = Mean(forces);
    m.force_std_N = SampleStd(forces);
  }
  if (!options.setpoint.empty() && contact < n) {
    std::size_t count = 0, inside = 0;
    double iae = 0;
    for (std::size_t k = contact; k < n; ++k) {
      if (s.travel_m[k] < options.lead_in_m) continue;
      const double e = s.force_N[k] - s.setpoint_N[k];
      ++count;
      if (std::abs(e) <= options.band_N) ++inside;
      iae += std::abs(e) * dt;
    }
    std::size_t reach = n, count_after = 0, inside_after = 0;
    for (std::size_t k = contact; k < n; ++k) {
      const bool in_band = std::abs(s.force_N[k] - s.setpoint_N[k]) <= options.band_N;
      if (reach == n && in_band) reach = k;
      if (reach == n || s.travel_m[k] < options.lead_in_m) continue;
      ++count_after;
      inside_after += in_band;
    }
    if (reach < n) m.reach_time_s = s.time_s[reach];
    if (count_after > 0) {
      m.within_band_after_reach_fraction =
          static_cast<double>(inside_after) / static_cast<double>(count_after);
    }
    if (count > 0) {
      m.within_band_fraction = static_cast<double>(inside) / static_cast<double>(count);
      m.iae_Ns = iae;
    }
  }

  int last_direction = 0;
  for (std::size_t k = 1; k < n; ++k) {
    const double dz = s.rod_mm[k] - s.rod_mm[k - 1];
    m.rod_travel_mm += std::abs(dz);
    if (dz == 0) continue;
    const int direction = dz > 0 ? 1 : -1;
    if (last_direction != 0 && direction != last_direction) ++m.rod_reversals;
    last_direction = direction;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (s.drive_cmd_s[k] != 0 && !std::isnan(s.drive_cmd_s[k])) ++m.moves;
  }
  return m;
}

RunResult RunClosedLoop(const RunOptions& options, Controller& controller,
                        ElectricCylinder& cylinder, Plant& plant) {
  if (!(options.speed_mps > 0)) Fail("run ", options.name, ": speed_mps must be > 0");
  if (!(options.track_length_m > options.lead_in_m) || options.lead_in_m < 0) {
    Fail("run ", options.name, ": track_length_m = ", options.track_length_m,
         " must exceed lead_in_m = ", options.lead_in_m, " >= 0");
  }
  if (options.readings < 2) Fail("run ", options.name, ": readings must be >= 2");
  const double dt = controller.SamplePeriod_s();
  const auto n =
      static_cast<std::size_t>(std::ceil(options.track_length_m / (options.speed_mps * dt) - 1e-9));

  RunResult result;
  result.options = options;
  result.controller = controller.Name();
  result.plant = plant.Name();
  result.sample_period_s = dt;

  PlantSetup setup;
  setup.speed_mps = options.speed_mps;
  setup.track_length_m = options.track_length_m;
  setup.sample_period_s = dt;
  setup.initial_roller_height_mm = cylinder.RollerHeight_mm();
  setup.seed = options.seed;
  plant.Start(setup);
  controller.Reset();

  TimeSeries& s = result.series;
  auto reserve = [n](auto&... v) { (v.reserve(n), ...); };
  reserve(s.time_s, s.travel_m, s.force_N, s.setpoint_N, s.e_N, s.ec_N, s.e_norm, s.ec_norm,
          s.output, s.weight_s, s.c0_s, s.drive_cmd_s, s.rod_mm, s.roller_height_mm, s.depth_mm,
          s.true_force_N, s.compactness_kPa, s.label, s.moving);

  std::unique_ptr<Progress> progress;
  if (options.progress) {
    progress =
        std::make_unique<Progress>("control " + options.name, static_cast<double>(n), "samples");
  }
  double height_before = cylinder.RollerHeight_mm();
  double rod_before = cylinder.Rod_mm();
  for (std::size_t k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double height_now = cylinder.RollerHeight_mm();
    const PlantSample p = plant.Advance(height_before, height_now);
    if (!std::isfinite(p.force_N)) {
      Fail("run ", options.name, ": plant '", plant.Name(),
           "' returned a non-finite force at t = ", t, " s");
    }
    ControlInput in;
    in.time_s = t;
    in.force_N = p.force_N;
    in.setpoint_N = options.SetpointAt(t);
    const ControlOutput out = controller.Update(in);

    s.time_s.push_back(t);
    s.travel_m.push_back(p.travel_m);
    s.force_N.push_back(p.force_N);
    s.setpoint_N.push_back(in.setpoint_N);
    s.e_N.push_back(out.e_N);
    s.ec_N.push_back(out.ec_N);
    s.e_norm.push_back(out.e_norm);
    s.ec_norm.push_back(out.ec_norm);
    s.output.push_back(out.output);
    s.label.push_back(out.label);
    s.weight_s.push_back(out.weight_s);
    s.c0_s.push_back(out.c0_s);
    s.drive_cmd_s.push_back(out.drive_s ? *out.drive_s : 0.0);
    s.rod_mm.push_back(cylinder.Rod_mm());
    s.moving.push_back(cylinder.Rod_mm() != rod_before ? 1 : 0);
    s.roller_height_mm.push_back(height_now);
    s.depth_mm.push_back(p.depth_mm);
    s.true_force_N.push_back(p.true_force_N);
    s.compactness_kPa.push_back(p.compactness_kPa);

    if (out.drive_s) cylinder.Command(*out.drive_s);
    rod_before = cylinder.Rod_mm();
    height_before = height_now;
    cylinder.Advance(dt, p.force_N);
    if (progress) progress->Update(static_cast<double>(k));
  }
  if (progress) progress->Finish();

  const double measured = options.track_length_m - options.lead_in_m;
  for (int i = 0; i < options.readings; ++i) {
    result.reading_position_m.push_back(options.lead_in_m +
                                        (i + 0.5) * measured / options.readings);
  }
  result.reading_sc_kPa = plant.Compactness_kPa(result.reading_position_m);
  if (result.reading_sc_kPa.size() != result.reading_position_m.size()) {
    throw InternalError(StrCat("plant '", plant.Name(), "' returned ", result.reading_sc_kPa.size(),
                               " compactness values for ", result.reading_position_m.size(),
                               " positions"));
  }
  result.metrics = ComputeMetrics(options, s, result.reading_sc_kPa, dt);
  result.plant_info = plant.Info();
  return result;
}

}  // namespace seedbed::experiments
