#include "experiments/control/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

#include "seedbed/core/error.h"
#include "seedbed/core/progress.h"
#include "seedbed/io/h5.h"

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

ClosedLoop::ClosedLoop(const RunOptions& options, Controller& controller,
                       ElectricCylinder& cylinder, Plant& plant)
    : options_(options), controller_(controller), cylinder_(cylinder), plant_(plant) {
  if (!(options.speed_mps > 0)) Fail("run ", options.name, ": speed_mps must be > 0");
  if (!(options.track_length_m > options.lead_in_m) || options.lead_in_m < 0) {
    Fail("run ", options.name, ": track_length_m = ", options.track_length_m,
         " must exceed lead_in_m = ", options.lead_in_m, " >= 0");
  }
  if (options.readings < 2) Fail("run ", options.name, ": readings must be >= 2");
  dt_ = controller.SamplePeriod_s();
  n_ = static_cast<std::size_t>(
      std::ceil(options.track_length_m / (options.speed_mps * dt_) - 1e-9));
  result_.options = options;
  result_.controller = controller.Name();
  result_.plant = plant.Name();
  result_.sample_period_s = dt_;
  const double measured = options.track_length_m - options.lead_in_m;
  for (int i = 0; i < options.readings; ++i) {
    result_.reading_position_m.push_back(options.lead_in_m +
                                         (i + 0.5) * measured / options.readings);
  }
}

ClosedLoop::~ClosedLoop() = default;

PlantSetup ClosedLoop::Setup() const {
  PlantSetup setup;
  setup.speed_mps = options_.speed_mps;
  setup.track_length_m = options_.track_length_m;
  setup.sample_period_s = dt_;
  setup.initial_roller_height_mm = cylinder_.Options().RollerHeight_mm(options_.initial_rod_mm);
  setup.seed = options_.seed;
  setup.reading_positions_m = result_.reading_position_m;
  return setup;
}

void ClosedLoop::Start() {
  SEEDBED_ASSERT(!started_);
  plant_.Start(Setup());
  controller_.Reset();
  TimeSeries& s = result_.series;
  auto reserve = [this](auto&... v) { (v.reserve(n_), ...); };
  reserve(s.time_s, s.travel_m, s.force_N, s.setpoint_N, s.e_N, s.ec_N, s.e_norm, s.ec_norm,
          s.output, s.weight_s, s.c0_s, s.drive_cmd_s, s.rod_mm, s.roller_height_mm, s.depth_mm,
          s.true_force_N, s.compactness_kPa, s.label, s.moving);
  height_before_ = cylinder_.RollerHeight_mm();
  rod_before_ = cylinder_.Rod_mm();
  k_ = 0;
  started_ = true;
  if (options_.progress) {
    progress_ =
        std::make_unique<Progress>("control " + options_.name, static_cast<double>(n_), "samples");
  }
}

void ClosedLoop::Step() {
  SEEDBED_ASSERT(started_ && !Done());
  const std::size_t k = k_ + 1;
  const double t = static_cast<double>(k) * dt_;
  const double height_now = cylinder_.RollerHeight_mm();
  const PlantSample p = plant_.Advance(height_before_, height_now);
  if (!std::isfinite(p.force_N)) {
    Fail("run ", options_.name, ": plant '", plant_.Name(),
         "' returned a non-finite force at t = ", t, " s");
  }
  ControlInput in;
  in.time_s = t;
  in.force_N = p.force_N;
  in.setpoint_N = options_.SetpointAt(t);
  const ControlOutput out = controller_.Update(in);

  TimeSeries& s = result_.series;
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
  s.rod_mm.push_back(cylinder_.Rod_mm());
  s.moving.push_back(cylinder_.Rod_mm() != rod_before_ ? 1 : 0);
  s.roller_height_mm.push_back(height_now);
  s.depth_mm.push_back(p.depth_mm);
  s.true_force_N.push_back(p.true_force_N);
  s.compactness_kPa.push_back(p.compactness_kPa);

  if (out.drive_s) cylinder_.Command(*out.drive_s);
  rod_before_ = cylinder_.Rod_mm();
  height_before_ = height_now;
  cylinder_.Advance(dt_, p.force_N);
  k_ = k;
  if (progress_) progress_->Update(static_cast<double>(k_));
}

RunResult ClosedLoop::Finish() {
  SEEDBED_ASSERT(started_ && Done());
  if (progress_) progress_->Finish();
  progress_.reset();
  result_.reading_sc_kPa = plant_.Compactness_kPa(result_.reading_position_m);
  if (result_.reading_sc_kPa.size() != result_.reading_position_m.size()) {
    throw InternalError(StrCat("plant '", plant_.Name(), "' returned ",
                               result_.reading_sc_kPa.size(), " compactness values for ",
                               result_.reading_position_m.size(), " positions"));
  }
  result_.metrics = ComputeMetrics(options_, result_.series, result_.reading_sc_kPa, dt_);
  result_.plant_info = plant_.Info();
  return result_;
}

namespace {

constexpr const char* kLoopFormat = "seedbed-control-loop";

template <class T>
void ReadColumn(const io::Group& g, const char* name, std::size_t n, std::vector<T>& out) {
  out = g.ReadVector<T>(name, n);
}

}  // namespace

void WriteSeries(io::Group& g, const TimeSeries& s) {
  const std::pair<const char*, const std::vector<double>*> columns[] = {
      {"time_s", &s.time_s},
      {"travel_m", &s.travel_m},
      {"force_N", &s.force_N},
      {"setpoint_N", &s.setpoint_N},
      {"e_N", &s.e_N},
      {"ec_N", &s.ec_N},
      {"e_norm", &s.e_norm},
      {"ec_norm", &s.ec_norm},
      {"output", &s.output},
      {"weight_s", &s.weight_s},
      {"c0_s", &s.c0_s},
      {"drive_cmd_s", &s.drive_cmd_s},
      {"rod_mm", &s.rod_mm},
      {"roller_height_mm", &s.roller_height_mm},
      {"depth_mm", &s.depth_mm},
      {"true_force_N", &s.true_force_N},
      {"compactness_kPa", &s.compactness_kPa}};
  const io::DatasetOptions gz{4};
  for (const auto& [name, column] : columns) g.WriteVector(name, *column, gz);
  g.WriteVector("label", s.label, gz);
  g.WriteVector("moving", s.moving, gz);
}

TimeSeries ReadSeries(const io::Group& g) {
  TimeSeries s;
  s.time_s = g.ReadVector<double>("time_s");
  const std::size_t n = s.time_s.size();
  ReadColumn(g, "travel_m", n, s.travel_m);
  ReadColumn(g, "force_N", n, s.force_N);
  ReadColumn(g, "setpoint_N", n, s.setpoint_N);
  ReadColumn(g, "e_N", n, s.e_N);
  ReadColumn(g, "ec_N", n, s.ec_N);
  ReadColumn(g, "e_norm", n, s.e_norm);
  ReadColumn(g, "ec_norm", n, s.ec_norm);
  ReadColumn(g, "output", n, s.output);
  ReadColumn(g, "weight_s", n, s.weight_s);
  ReadColumn(g, "c0_s", n, s.c0_s);
  ReadColumn(g, "drive_cmd_s", n, s.drive_cmd_s);
  ReadColumn(g, "rod_mm", n, s.rod_mm);
  ReadColumn(g, "roller_height_mm", n, s.roller_height_mm);
  ReadColumn(g, "depth_mm", n, s.depth_mm);
  ReadColumn(g, "true_force_N", n, s.true_force_N);
  ReadColumn(g, "compactness_kPa", n, s.compactness_kPa);
  ReadColumn(g, "label", n, s.label);
  ReadColumn(g, "moving", n, s.moving);
  return s;
}

void ClosedLoop::WriteCheckpoint(const std::string& path,
                                 const std::function<void(io::Group&)>& extra) const {
  SEEDBED_ASSERT(started_);
  if (!plant_.CanCheckpoint()) {
    Fail("run ", options_.name, ": plant '", plant_.Name(), "' cannot be checkpointed");
  }
  plant_.WriteCheckpoint(path, [&](io::Group& root) {
    io::Group control = root.CreateGroup("control");
    io::Group loop = control.CreateGroup("loop");
    loop.SetAttribute("format", kLoopFormat);
    loop.SetAttribute("run", options_.name);
    loop.SetAttribute("samples_done", static_cast<std::int64_t>(k_));
    loop.SetAttribute("total_samples", static_cast<std::int64_t>(n_));
    loop.SetAttribute("sample_period_s", dt_);
    loop.SetAttribute("height_before_mm", height_before_);
    loop.SetAttribute("rod_before_mm", rod_before_);
    io::Group series = loop.CreateGroup("series");
    WriteSeries(series, result_.series);
    io::Group c = loop.CreateGroup("controller");
    controller_.Save(c);
    io::Group cyl = loop.CreateGroup("cylinder");
    cylinder_.Save(cyl);
    if (extra) extra(control);
  });
}

void ClosedLoop::Resume(const std::string& path) {
  SEEDBED_ASSERT(!started_);
  {
    io::H5File f = io::H5File::OpenRead(path);
    if (!f.Exists("extra/control/loop")) Fail(path, ": not a checkpoint of a control run");
    const io::Group loop = f.OpenGroup("extra/control/loop");
    if (loop.Attribute<std::string>("format") != kLoopFormat) {
      Fail(path, ": not a checkpoint of a control run");
    }
    if (loop.Attribute<std::string>("run") != options_.name ||
        loop.Attribute<std::int64_t>("total_samples") != static_cast<std::int64_t>(n_) ||
        loop.Attribute<double>("sample_period_s") != dt_) {
      Fail(path, ": written for run '", loop.Attribute<std::string>("run"), "' of ",
           loop.Attribute<std::int64_t>("total_samples"), " samples, not for run '", options_.name,
           "' of ", n_, " samples");
    }
    k_ = static_cast<std::size_t>(loop.Attribute<std::int64_t>("samples_done"));
    height_before_ = loop.Attribute<double>("height_before_mm");
    rod_before_ = loop.Attribute<double>("rod_before_mm");
    result_.series = ReadSeries(loop.OpenGroup("series"));
    if (result_.series.Size() != k_) Fail(path, ": series length differs from the sample count");
    controller_.Restore(loop.OpenGroup("controller"));
    cylinder_.Restore(loop.OpenGroup("cylinder"));
  }
  plant_.Resume(Setup(), path);
  started_ = true;
  if (options_.progress) {
    progress_ =
        std::make_unique<Progress>("control " + options_.name, static_cast<double>(n_), "samples");
    progress_->Update(static_cast<double>(k_));
  }
}

RunResult RunClosedLoop(const RunOptions& options, Controller& controller,
                        ElectricCylinder& cylinder, Plant& plant) {
  ClosedLoop loop(options, controller, cylinder, plant);
  loop.Start();
  while (!loop.Done()) loop.Step();
  return loop.Finish();
}

}  // namespace seedbed::experiments
