#include "experiments/plants/surrogate_plant.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "seedbed/core/config.h"
#include "seedbed/core/error.h"
#include "seedbed/io/h5.h"

namespace seedbed::experiments {

namespace {
// Stream ids of the run seed: one independent stream per random process.
enum Stream : std::uint64_t {
  kGround = 11,
  kSlope = 12,
  kLoose = 13,
  kStrength = 14,
  kSensor = 15,
  kPenetrometer = 16,
};
}  // namespace

SurrogateOptions SurrogateOptions::FromConfig(const Config& node) {
  SurrogateOptions o;
  o.force_lag_s = node.NonNegative("force_lag_s", o.force_lag_s);
  o.grid_m = node.Positive("grid_m", o.grid_m);
  Config field = node.ChildOrEmpty("field");
  o.strength_factor = field.Positive("strength_factor", o.strength_factor);
  o.depth_scale = field.Positive("depth_scale", o.depth_scale);
  o.speed_sensitivity = field.NonNegative("speed_sensitivity", o.speed_sensitivity);
  o.reference_speed_mps = field.Positive("reference_speed_mps", o.reference_speed_mps);
  o.strength_sc_exponent = field.NonNegative("strength_sc_exponent", o.strength_sc_exponent);

  Config d = node.ChildOrEmpty("disturbances");
  Config ground = d.ChildOrEmpty("ground");
  o.ground_std_mm = ground.NonNegative("std_mm", o.ground_std_mm);
  o.ground_correlation_m = ground.Positive("correlation_m", o.ground_correlation_m);
  Config slope = d.ChildOrEmpty("slope");
  o.slope_std_mm = slope.NonNegative("std_mm", o.slope_std_mm);
  o.slope_mean_spacing_m = slope.Positive("mean_spacing_m", o.slope_mean_spacing_m);
  o.slope_transition_m = slope.NonNegative("transition_m", o.slope_transition_m);
  Config loose = d.ChildOrEmpty("loose_soil");
  o.loose_std_mm = loose.NonNegative("std_mm", o.loose_std_mm);
  o.loose_correlation_m = loose.Positive("correlation_m", o.loose_correlation_m);
  o.loose_speed_exponent = loose.Get<double>("speed_exponent", o.loose_speed_exponent);
  Config strength = d.ChildOrEmpty("strength");
  o.strength_std = strength.InRange("std", o.strength_std, 0.0, 2.0);
  o.strength_correlation_m = strength.Positive("correlation_m", o.strength_correlation_m);
  o.strength_speed_exponent = strength.Get<double>("speed_exponent", o.strength_speed_exponent);
  Config sensor = d.ChildOrEmpty("sensor");
  o.sensor_noise_N = sensor.NonNegative("noise_N", o.sensor_noise_N);
  Config spikes = sensor.ListOrEmpty("spikes");
  for (std::size_t i = 0; i < spikes.Size(); ++i) {
    Config s = spikes.Element(i);
    Spike spike;
    spike.time_s = s.Require<double>("time_s");
    spike.duration_s = s.RequirePositive("duration_s");
    spike.force_N = s.Require<double>("force_N");
    o.spikes.push_back(spike);
  }
  Config pen = d.ChildOrEmpty("penetrometer");
  o.penetrometer_relative_std = pen.InRange("relative_std", o.penetrometer_relative_std, 0.0, 1.0);
  return o;
}

SurrogatePlant::SurrogatePlant(calibration::ResponseSurface surface,
                               const SurrogateOptions& options, std::string source)
    : surface_(std::move(surface)), options_(options), source_(std::move(source)) {}

double SurrogatePlant::EquivalentSpeed_mps() const {
  return options_.reference_speed_mps +
         options_.speed_sensitivity * (setup_.speed_mps - options_.reference_speed_mps);
}

void SurrogatePlant::Start(const PlantSetup& setup) {
  if (!(setup.speed_mps > 0) || !(setup.track_length_m > 0) || !(setup.sample_period_s > 0)) {
    Fail("surrogate plant: speed, track length and sample period must be > 0");
  }
  setup_ = setup;
  const double v_eq = EquivalentSpeed_mps();
  // The linear extrapolation of the surfaces in v must stay physical at the equivalent speed.
  if (!(v_eq > 0) || !(surface_.Fn0_N(50, v_eq) > 0) || !(surface_.SC_kPa(50, v_eq) > 0)) {
    Fail("surrogate plant: the equivalent DEM speed v_eq = ", v_eq,
         " m/s for v = ", setup.speed_mps,
         " m/s (field.speed_sensitivity = ", options_.speed_sensitivity,
         ") leaves the range where the response surfaces are positive");
  }
  const double length = setup.track_length_m + 1.0;
  ground_ = GaussMarkovProfile(Rng::Stream(setup.seed, kGround), length,
                               options_.ground_correlation_m, options_.grid_m);
  slope_ = StepProfile(Rng::Stream(setup.seed, kSlope), length, options_.slope_mean_spacing_m,
                       options_.slope_transition_m);
  loose_ = GaussMarkovProfile(Rng::Stream(setup.seed, kLoose), length, options_.loose_correlation_m,
                              options_.grid_m);
  strength_ = GaussMarkovProfile(Rng::Stream(setup.seed, kStrength), length,
                                 options_.strength_correlation_m, options_.grid_m);
  sensor_rng_ = std::make_unique<Rng>(Rng::Stream(setup.seed, kSensor));
  const double speed_ratio = setup.speed_mps / options_.reference_speed_mps;
  loose_amplitude_mm_ =
      options_.loose_std_mm * std::pow(speed_ratio, options_.loose_speed_exponent);
  strength_log_std_ =
      options_.strength_std * std::pow(speed_ratio, options_.strength_speed_exponent);
  k_ = 0;
  profile_x_.clear();
  profile_sc_.clear();
  const State s0 = StaticState(0.0, setup.initial_roller_height_mm);
  force_ = s0.static_force_N;
  started_ = true;
}

SurrogatePlant::State SurrogatePlant::StaticState(double x_m, double height_mm) const {
  const auto& o = options_;
  State s;
  s.depth_mm = -height_mm + o.ground_std_mm * ground_(x_m) + o.slope_std_mm * slope_(x_m) +
               loose_amplitude_mm_ * loose_(x_m);
  const double sk = strength_log_std_;
  const double log_s = sk * strength_(x_m) - 0.5 * sk * sk;
  s.strength = std::exp(log_s);
  const double h_eq = o.depth_scale * s.depth_mm;
  const double v_eq = EquivalentSpeed_mps();
  if (s.depth_mm > 0) {
    const double s_sc =
        o.strength_sc_exponent == 1 ? s.strength : std::exp(o.strength_sc_exponent * log_s);
    s.static_force_N = o.strength_factor * s.strength * surface_.Fn0_N(h_eq, v_eq);
    s.compactness_kPa = o.strength_factor * s_sc * surface_.SC_kPa(h_eq, v_eq);
  } else {
    s.static_force_N = 0;
    s.compactness_kPa = 0;
  }
  return s;
}

PlantSample SurrogatePlant::Advance(double /*height_from_mm*/, double height_to_mm) {
  SEEDBED_ASSERT(started_);
  ++k_;
  const double t = static_cast<double>(k_) * setup_.sample_period_s;
  const double x = setup_.speed_mps * t;
  const State s = StaticState(x, height_to_mm);
  const double alpha = options_.force_lag_s > 0
                           ? 1.0 - std::exp(-setup_.sample_period_s / options_.force_lag_s)
                           : 1.0;
  force_ += alpha * (s.static_force_N - force_);
  double measured = force_ + options_.sensor_noise_N * sensor_rng_->Normal();
  for (const auto& spike : options_.spikes) {
    if (t >= spike.time_s && t < spike.time_s + spike.duration_s) measured += spike.force_N;
  }
  profile_x_.push_back(x);
  profile_sc_.push_back(s.compactness_kPa);

  PlantSample out;
  out.force_N = measured;
  out.travel_m = x;
  out.true_force_N = force_;
  out.depth_mm = s.depth_mm;
  out.compactness_kPa = s.compactness_kPa;
  return out;
}

std::vector<double> SurrogatePlant::Compactness_kPa(const std::vector<double>& positions_m) {
  SEEDBED_ASSERT(started_);
  if (profile_x_.empty()) Fail("surrogate plant: compactness asked before the roller moved");
  Rng rng = Rng::Stream(setup_.seed, kPenetrometer);
  std::vector<double> out;
  out.reserve(positions_m.size());
  for (double p : positions_m) {
    double sc;
    auto it = std::lower_bound(profile_x_.begin(), profile_x_.end(), p);
    if (it == profile_x_.begin()) {
      sc = profile_sc_.front();
    } else if (it == profile_x_.end()) {
      sc = profile_sc_.back();
    } else {
      const auto i = static_cast<std::size_t>(it - profile_x_.begin());
      const double f = (p - profile_x_[i - 1]) / (profile_x_[i] - profile_x_[i - 1]);
      sc = (1 - f) * profile_sc_[i - 1] + f * profile_sc_[i];
    }
    const double noise = rng.Normal();
    out.push_back(std::max(0.0, sc * (1 + options_.penetrometer_relative_std * noise)));
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> SurrogatePlant::Info() const {
  return {{"surface", source_},
          {"equivalent_speed_mps", StrCat(EquivalentSpeed_mps())},
          {"slope_changes", StrCat(slope_.ChangePositions().size())}};
}

void SurrogatePlant::WriteCheckpoint(const std::string& path,
                                     const std::function<void(io::Group&)>& extra) const {
  SEEDBED_ASSERT(started_);
  io::WriteH5Atomically(path, [&](io::H5File& f) {
    io::Group root = f.CreateGroup("extra");
    io::Group g = root.CreateGroup("plant");
    g.SetAttribute("plant", Name());
    g.SetAttribute("k", k_);
    g.SetAttribute("force_N", force_);
    g.SetAttribute("speed_mps", setup_.speed_mps);
    g.SetAttribute("sample_period_s", setup_.sample_period_s);
    g.SetAttribute("seed", static_cast<std::int64_t>(setup_.seed));
    g.WriteVector("profile_x_m", profile_x_);
    g.WriteVector("profile_sc_kPa", profile_sc_);
    if (extra) extra(root);
  });
}

void SurrogatePlant::Resume(const PlantSetup& setup, const std::string& path) {
  Start(setup);
  io::H5File f = io::H5File::OpenRead(path);
  if (!f.Exists("extra/plant") ||
      f.OpenGroup("extra/plant").Attribute<std::string>("plant") != Name()) {
    Fail(path, ": not a checkpoint of the surrogate plant");
  }
  const io::Group g = f.OpenGroup("extra/plant");
  if (g.Attribute<double>("speed_mps") != setup.speed_mps ||
      g.Attribute<double>("sample_period_s") != setup.sample_period_s ||
      g.Attribute<std::int64_t>("seed") != static_cast<std::int64_t>(setup.seed)) {
    Fail(path, ": written for another speed, sample period or seed");
  }
  k_ = g.Attribute<std::int64_t>("k");
  force_ = g.Attribute<double>("force_N");
  profile_x_ = g.ReadVector<double>("profile_x_m");
  profile_sc_ = g.ReadVector<double>("profile_sc_kPa", profile_x_.size());
  // One sensor draw per sample so far.
  for (std::int64_t i = 0; i < k_; ++i) sensor_rng_->Normal();
}

std::unique_ptr<Plant> MakeSurrogatePlant(const Config& node) {
  // "paper", or a `seedbed fit` result (fit.json); a relative path is taken from the folder of
  // the config file.
  const std::string surface = node.Get<std::string>("surface", "paper");
  SurrogateOptions options = SurrogateOptions::FromConfig(node);
  if (surface == "paper") {
    return std::make_unique<SurrogatePlant>(calibration::ResponseSurface::Paper(), options);
  }
  std::filesystem::path path(surface);
  if (path.is_relative()) {
    const std::filesystem::path origin(node.Origin());
    if (std::filesystem::exists(origin)) path = origin.parent_path() / path;
  }
  try {
    return std::make_unique<SurrogatePlant>(
        calibration::ResponseSurface::FromFitJson(path.string()), options, path.string());
  } catch (const Error& e) {
    Fail(node.Origin(), ": ", node.KeyPath("surface"), " = ", surface, ": ", e.what());
  }
}

}  // namespace seedbed::experiments
