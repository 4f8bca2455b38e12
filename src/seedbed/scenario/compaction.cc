#include "seedbed/scenario/compaction.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>

#include "seedbed/core/log.h"
#include "seedbed/io/checkpoint.h"
#include "seedbed/scenario/bed.h"
#include "seedbed/scenario/run_context.h"
#include "seedbed/scenario/scene.h"

namespace seedbed::scenario {

namespace {

constexpr const char* kRoller = "roller";

std::string ProbeName(int i) { return StrCat("probe/", i < 10 ? "0" : "", i); }

}  // namespace

double NearestProbeSpacing(const std::vector<double>& x, const std::vector<double>& y,
                           double period) {
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (period > 0) nearest = std::min(nearest, period);  // the probe's own image
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      double dy = std::abs(y[i] - y[j]);
      if (period > 0) dy = std::min(dy, period - dy);
      nearest = std::min(nearest, std::hypot(x[i] - x[j], dy));
    }
  }
  return nearest;
}

namespace {

// The first key (dotted path) at which two YAML trees differ, or "" if they are equal.
std::string FirstDifference(const YAML::Node& a, const YAML::Node& b, const std::string& path) {
  if (a.IsMap() && b.IsMap()) {
    for (const auto& kv : a) {
      const std::string key = kv.first.Scalar();
      const std::string sub = path + "." + key;
      if (!b[key]) return sub;
      const std::string d = FirstDifference(kv.second, b[key], sub);
      if (!d.empty()) return d;
    }
    for (const auto& kv : b) {
      if (!a[kv.first.Scalar()]) return path + "." + kv.first.Scalar();
    }
    return "";
  }
  if (a.IsSequence() && b.IsSequence()) {
    if (a.size() != b.size()) return path;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string d = FirstDifference(a[i], b[i], StrCat(path, ".", i));
      if (!d.empty()) return d;
    }
    return "";
  }
  if (a.IsScalar() && b.IsScalar()) {
    if (a.Scalar() == b.Scalar()) return "";
    // Numbers written with different digits are still the same number.
    try {
      if (a.as<double>() == b.as<double>()) return "";
    } catch (const YAML::Exception&) {
    }
    return path;
  }
  return a.Type() == b.Type() ? "" : path;
}

std::string Show(const YAML::Node& n) {
  if (!n) return "(absent)";
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

YAML::Node At(const YAML::Node& root, const std::string& dotted) {
  YAML::Node n = YAML::Clone(root);
  std::size_t start = 0;
  while (start < dotted.size()) {
    std::size_t dot = dotted.find('.', start);
    const std::string part =
        dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (n.IsSequence()) {
      n = n[std::stoul(part)];
    } else if (n.IsMap() && n[part]) {
      n = n[part];
    } else {
      return YAML::Node();
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return n;
}

double Max(const std::vector<double>& v) {
  return v.empty() ? 0 : *std::max_element(v.begin(), v.end());
}

// A window over which Fn still rises has no steady level: its mean depends on where t1 falls
// on the rise and on how long the bed is.
void WarnIfNotSteady(const WindowTrend& trend) {
  if (std::abs(trend.rise) <= std::max(kSteadyRise, 3 * trend.rise_se)) return;
  log::Warning("compact: Fn ", trend.rise > 0 ? "rises" : "falls", " by ",
               std::lround(100 * std::abs(trend.rise)), " % (+- ", std::lround(100 * trend.rise_se),
               " %) over the full-contact window (", std::lround(trend.slope), " N per m over ",
               std::lround(trend.travel * 1e3),
               " mm of travel): no steady level, so Fn0 depends on the bed's length "
               "(docs/convergence.md, \"Fn along the travel\")");
}

}  // namespace

std::string CompactionResult::Describe() const {
  return StrCat("v = ", speed_mps, " m/s, h = ", depth_mm, " mm: Fn0 = ", Fn0_N, " N (+- ",
                Fn0_std_N, ", window ", window.t1, "-", window.t2, " s), draught ", draught_mean_N,
                " N; SC = ", SC_kPa, " kPa (probes ", SC_mean_kPa, " +- ", SC_std_kPa, " kPa, ",
                SC_probe_kPa.size(), " probes)");
}

void RollerOptions::CheckBedLength(double bed_length) const {
  if (bed_length - 0.5 * diameter - ExitGap() < diameter) {
    Fail("bed.length_m = ", bed_length, " m is too short for a roller of ", diameter,
         " m stopping ", ExitGap(),
         " m before the far wall (roller.exit_gap_m): the bed must be at least 1.5 roller "
         "diameters + exit_gap_m long");
  }
}

CompactionOptions CompactionOptions::FromConfig(const Config& root) {
  CompactionOptions o;
  Config r = root.ChildOrEmpty("roller");
  o.roller.diameter = r.Positive("diameter_m", o.roller.diameter);
  o.roller.length = r.Positive("length_m", o.roller.length);
  o.roller.rpm = r.Get<double>("rpm", o.roller.rpm);
  o.roller.rolling = r.OneOf("sense", "rolling", {"rolling", "counter"}) == "rolling";
  o.roller.material = r.Get<std::string>("material", o.roller.material);
  o.roller.approach = r.NonNegative("approach_m", o.roller.approach);
  o.roller.exit_gap = r.NonNegative("exit_gap_m", o.roller.diameter);
  o.roller.lift_speed = r.Positive("lift_speed_mps", o.roller.lift_speed);
  Config p = root.ChildOrEmpty("probes");
  o.probes.count = p.Get<int>("count", o.probes.count);
  if (o.probes.count < 1)
    Fail(root.Origin(), ": probes.count = ", o.probes.count, ": must be >= 1");
  o.probes.diameter = p.Positive("diameter_m", o.probes.diameter);
  o.probes.tip_angle_deg = p.InRange("tip_angle_deg", o.probes.tip_angle_deg, 1.0, 179.0);
  o.probes.length = p.Positive("length_m", o.probes.length);
  o.probes.speed = p.Positive("speed_mps", o.probes.speed);
  o.probes.depth = p.Positive("depth_m", o.probes.depth);
  o.probes.clearance = p.NonNegative("clearance_m", o.probes.clearance);
  o.probes.material = p.Get<std::string>("material", o.probes.material);
  o.probes.settle = p.NonNegative("settle_s", o.probes.settle);
  o.probes.own_time_step = p.OneOf("time_step", "pass", {"probe_speed", "pass"}) == "probe_speed";
  Config w = root.ChildOrEmpty("window");
  o.window.onset_fraction = w.InRange("onset_fraction", o.window.onset_fraction, 0.0, 0.9);
  o.window.smooth_s = w.NonNegative("smooth_s", o.window.smooth_s);
  o.window.band_sigmas = w.Positive("band_sigmas", o.window.band_sigmas);
  o.window.band_fraction = w.NonNegative("band_fraction", o.window.band_fraction);
  o.active_zone = ActiveZoneOptions::FromConfig(root);
  return o;
}

void CheckBedMatchesConfig(const std::string& bed_path, const Config& root) {
  const io::CheckpointInfo info = io::ReadCheckpointInfo(bed_path);
  if (info.kind != "bed") Fail(bed_path, ": not a bed file (written by 'seedbed ", info.kind, "')");
  YAML::Node stored;
  try {
    stored = YAML::Load(info.config_yaml);
  } catch (const YAML::Exception& e) {
    Fail(bed_path, ": the stored config cannot be read: ", e.msg);
  }
  const YAML::Node& now = root.Node();
  for (const char* section : kBedSections) {
    const std::string d = FirstDifference(stored[section], now[section], section);
    if (d.empty()) continue;
    Fail(bed_path, " was made with another config: ", d, " = ", Show(At(stored, d)), " there, ",
         Show(At(now, d)), " in ", root.Origin(),
         " (make a new bed with 'seedbed bed' for this config)");
  }
}

CompactionResult RunCompaction(const Config& root, const std::string& bed_path, double speed,
                               double depth_mm, const std::string& out, bool resume) {
  // Everything is read and checked before any simulation time is spent.
  if (!(speed > 0) || !std::isfinite(speed)) Fail("--speed = ", speed, " m/s: must be > 0");
  if (!(depth_mm >= 0) || !std::isfinite(depth_mm))
    Fail("--depth = ", depth_mm, " mm: must be >= 0");
  const BedOptions bed = BedOptions::FromConfig(root);
  const BinOptions& bin = bed.bin;
  bin.SetDomain(root);
  const CompactionOptions opt = CompactionOptions::FromConfig(root);
  OutputOptions output = OutputOptions::FromConfig(root.ChildOrEmpty("output"));
  output.file = out;
  const sensors::RecorderOptions sensors =
      sensors::RecorderOptions::FromConfig(root.ChildOrEmpty("sensors"));
  auto scene = Scene::FromConfig(root, Scene::Particles::kNone);
  root.CheckAllUsed();
  CheckBedMatchesConfig(bed_path, root);
  const BedReport report = ReadBedReport(bed_path);
  const double surface = report.surface_height;
  const double h = depth_mm * 1e-3;
  if (h >= surface) {
    Fail("--depth = ", depth_mm, " mm is deeper than the bed (its surface is ", surface * 1e3,
         " mm above the floor)");
  }
  // The probes go `probes.depth_m` below the compacted surface, which lies about h below the
  // initial one; geometry does not touch geometry, so a stroke past the floor would push the tip
  // through it and measure the floor's neighbourhood, not the soil.
  const double floor_margin = surface - h - opt.probes.depth;
  if (floor_margin < 0.01) {
    log::Warning("compact: the probe tips reach about ", floor_margin * 1e3,
                 " mm above the bin floor (surface ", surface * 1e3, " mm, depth ", depth_mm,
                 " mm, probes.depth_m ", opt.probes.depth * 1e3,
                 " mm): SC is then that of the soil on the floor; a shorter probes.depth_m or a "
                 "deeper bed keeps them in the soil");
  }
  const double R = 0.5 * opt.roller.diameter;
  opt.roller.CheckBedLength(bin.length);
  opt.active_zone.Check(R, 0.5 * opt.probes.diameter);

  bin.AddWalls(*scene);
  dynamics::World& world = scene->world();
  // Roller: spans the slice (periodic) or has its real length (walled bin).
  {
    geometry::Geometry g;
    g.name = kRoller;
    g.material = scene->table().MaterialIndex(opt.roller.material);
    g.shape = bin.periodic ? geometry::Shape::InfiniteCylinder(R)
                           : geometry::Shape::Cylinder(R, std::min(opt.roller.length, bin.width));
    g.orientation = OrientationFromAxis(Vec3::UnitY());
    const Vec3 start(-R - opt.roller.approach, 0.5 * bin.width, surface - h + R);
    const double x_stop = bin.length - R - opt.roller.ExitGap();
    const double t_travel = (x_stop - start.x()) / speed;
    const double t_lift = (h + 0.02) / opt.roller.lift_speed;
    g.motion = geometry::Motion(start);
    g.motion.AddSegment(0.0, Vec3(speed, 0, 0));
    g.motion.AddSegment(t_travel, Vec3(0, 0, opt.roller.lift_speed));
    g.motion.AddSegment(t_travel + t_lift, Vec3::Zero());
    g.motion.spin = (opt.roller.rolling ? 1 : -1) * opt.roller.rpm * 2 * kPi / 60 * Vec3::UnitY();
    world.AddGeometry(std::move(g));
  }
  // Probes, parked high above the bed until the roller has passed.
  const int probe_material = scene->table().MaterialIndex(opt.probes.material);
  for (int i = 0; i < opt.probes.count; ++i) {
    geometry::Geometry g;
    g.name = ProbeName(i);
    g.material = probe_material;
    g.shape = geometry::Shape::ConeProbe(0.5 * opt.probes.diameter,
                                         opt.probes.tip_angle_deg * kPi / 180, opt.probes.length);
    g.motion = geometry::Motion(Vec3(0.5 * bin.length, 0.5 * bin.width, 10.0 + i));
    world.AddGeometry(std::move(g));
  }

  const geometry::Motion& roller_motion = world.geometries()[world.FindGeometry(kRoller)].motion;
  const double t_pass = roller_motion.segments().back().start_time;
  CompactionResult result;
  result.speed_mps = speed;
  result.depth_mm = depth_mm;
  result.surface_height_m = surface;
  result.slice_width_m = bin.width;
  result.scale = bin.periodic ? opt.roller.length / bin.width : 1.0;

  // Phase state (checkpointed): 0 = pass, 1 = probes placed, 2 = done.
  std::int64_t phase = 0;
  double t_probe = 0;
  auto save = [&](io::Group& g) {
    g.SetAttribute("phase", static_cast<std::int64_t>(phase));
    g.SetAttribute("t_probe", t_probe);
    g.WriteVector("probe_x", result.probe_x_m);
    g.WriteVector("probe_y", result.probe_y_m);
    g.WriteVector("probe_surface", result.probe_surface_m);
    g.SetAttribute("free_fraction_pass", result.free_fraction_pass);
  };

  // A checkpoint of the probe phase holds that phase's time step; the run continues with it.
  if (resume && std::filesystem::exists(output.CheckpointPath())) {
    world.SetTimeStep(io::ReadCheckpointInfo(output.CheckpointPath()).dt);
  }
  RunContext context(*scene, output, sensors, "compact", resume);
  context.save_extra = save;
  context.RestoreScenario([&](const io::Group& g) {
    phase = g.Attribute<std::int64_t>("phase");
    t_probe = g.Attribute<double>("t_probe");
    result.probe_x_m = g.ReadVector<double>("probe_x");
    result.probe_y_m = g.ReadVector<double>("probe_y");
    result.probe_surface_m = g.ReadVector<double>("probe_surface");
    if (g.HasAttribute("free_fraction_pass")) {
      result.free_fraction_pass = g.Attribute<double>("free_fraction_pass");
    }
  });
  if (!context.resumed()) {
    io::ReadCheckpoint(bed_path, world, {}, {.restore_clock = false, .same_geometry = false});
    scene->FinishSetup();
    context.RecordTimeStep();
    context.Snapshot();  // the bed as the pass starts from it
  }
  log::Info("compact: ", result.speed_mps, " m/s at ", depth_mm, " mm over a bed of ",
            world.store().NumClumps(), " clumps; surface at ", surface * 1e3, " mm");

  auto roller_series = [&]() {
    const sensors::WrenchSeries& w = context.recorder().Wrench(kRoller);
    result.time_s = w.time;
    result.Fn_N.resize(w.time.size());
    result.draught_N.resize(w.time.size());
    result.roller_x_m.resize(w.time.size());
    for (std::size_t k = 0; k < w.time.size(); ++k) {
      result.Fn_N[k] = w.force[k].z() * result.scale;
      result.draught_N[k] = -w.force[k].x() * result.scale;
      result.roller_x_m[k] = w.position[k].x();
    }
  };

  // The active zone (scenario/active_zone.h), set before every step from the positions the
  // roller and the probes take in it.
  ActiveZone zone;
  auto roller_zone = [&](dynamics::World& w) {
    if (!opt.active_zone.enabled) return true;
    const double x = roller_motion.PositionAt(w.time()).x();
    const std::array<double, 2> iv{x - opt.active_zone.roller_behind,
                                   x + opt.active_zone.roller_ahead};
    zone.Apply(w, {&iv, 1});
    return true;
  };
  auto probe_zone = [&](dynamics::World& w) {
    if (!opt.active_zone.enabled) return true;
    std::vector<std::array<double, 2>> ivs;
    for (const double x : result.probe_x_m) {
      ivs.push_back({x - opt.active_zone.probe_reach, x + opt.active_zone.probe_reach});
    }
    zone.Apply(w, ivs);
    return true;
  };
  auto report_zone = [&](const char* phase_name) {
    if (!opt.active_zone.enabled) return 1.0;
    const double f = zone.MeanFreeFraction();
    log::Info("compact: active zone: ", 100 * f, " % of the clumps free on average in the ",
              phase_name);
    zone.Reset();
    return f;
  };

  bool running = true;
  if (phase == 0) {
    roller_zone(world);
    running = context.Advance(t_pass + opt.probes.settle, "compact: roller pass", roller_zone);
    result.free_fraction_pass = report_zone("roller phase");
    if (running) {
      roller_series();
      result.window = DetectContactWindow(result.time_s, result.Fn_N, opt.window);
      WarnIfNotSteady(
          TrendOverWindow(result.time_s, result.roller_x_m, result.Fn_N, result.window));
      // Probes: evenly over the track the roller compacted in t1..t2, two staggered rows.
      const double x_a = std::max(roller_motion.PositionAt(result.window.t1).x(), R);
      const double x_b = std::min(roller_motion.PositionAt(result.window.t2).x(), bin.length - R);
      if (x_b - x_a < opt.probes.count * opt.probes.diameter) {
        log::Warning("compact: the steady track is only ", (x_b - x_a) * 1e3, " mm long for ",
                     opt.probes.count, " probes; they will be close together");
      }
      // The surface under a probe is that of the soil that rests on the bin: clods in the air
      // or stuck to the spinning roller are left out. One of them, carried by the roller over
      // a probe, once set that probe's start 0.17 m above the soil, and its stroke never
      // reached it.
      SurfaceOptions so = bed.surface;
      so.include_clump = world.SupportedClumps();
      for (int i = 0; i < opt.probes.count; ++i) {
        const double x = x_a + (i + 0.5) * (x_b - x_a) / opt.probes.count;
        const double y = bin.width * (i % 2 == 0 ? 0.25 : 0.75);
        result.probe_x_m.push_back(x);
        result.probe_y_m.push_back(y);
        result.probe_surface_m.push_back(SurfaceHeightAt(world.store(), x, y, so));
      }
      // Synchronous probes closer than a few diameters (periodic images across the slice
      // included) compress the same soil and measure a higher SC (docs/convergence.md).
      const double spacing =
          NearestProbeSpacing(result.probe_x_m, result.probe_y_m, bin.periodic ? bin.width : 0.0);
      if (spacing < kMinProbeSpacingDiameters * opt.probes.diameter) {
        log::Warning("compact: the probes are only ", spacing * 1e3, " mm (",
                     spacing / opt.probes.diameter,
                     " diameters) apart, periodic images included; probes closer than ",
                     kMinProbeSpacingDiameters,
                     " diameters raise SC: use fewer probes (probes.count) or a wider or longer "
                     "bed (docs/convergence.md)");
      }
      // With probes.time_step: probe_speed the probe phase takes a step of its own
      // (compaction.h); a checkpoint of the phase carries it.
      if (opt.probes.own_time_step) {
        double v_max = 0;
        for (const Vec3& v : world.store().velocity) v_max = std::max(v_max, v.norm());
        const TimeStepReport ts = scene->ChangeReferenceSpeed(opt.probes.speed, v_max);
        log::Info("compact: probe phase time step: ", ts.Describe(), "; fastest clump ", v_max,
                  " m/s");
      }
      t_probe = world.time();
      const double travel = opt.probes.clearance + opt.probes.depth;
      for (int i = 0; i < opt.probes.count; ++i) {
        geometry::Geometry& g = world.geometries()[world.FindGeometry(ProbeName(i))];
        g.motion = geometry::Motion(Vec3(result.probe_x_m[i], result.probe_y_m[i],
                                         result.probe_surface_m[i] + opt.probes.clearance),
                                    t_probe);
        g.motion.AddSegment(t_probe, Vec3(0, 0, -opt.probes.speed));
        g.motion.AddSegment(t_probe + travel / opt.probes.speed, Vec3::Zero());
      }
      world.InvalidateNeighborList();
      phase = 1;
    }
  }
  if (running && phase == 1) {
    const double t_end = t_probe + (opt.probes.clearance + opt.probes.depth) / opt.probes.speed;
    probe_zone(world);
    running = context.Advance(t_end, "compact: probes", probe_zone);
    result.free_fraction_probes = report_zone("probe phase");
    if (running) phase = 2;
  }
  context.Finish(phase == 2);
  if (phase != 2) {
    log::Info("compact: stopped; resume with --resume");
    result.stopped = true;
    return result;
  }

  // Results.
  result.probe_dt_s = world.dt();  // the step the probe phase ended with
  roller_series();
  result.window = DetectContactWindow(result.time_s, result.Fn_N, opt.window);
  result.Fn_trend = TrendOverWindow(result.time_s, result.roller_x_m, result.Fn_N, result.window);
  result.Fn0_N = result.window.mean;
  result.Fn0_std_N = result.window.std;
  {
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < result.time_s.size(); ++k) {
      if (result.time_s[k] >= result.window.t1 && result.time_s[k] <= result.window.t2) {
        sum += result.draught_N[k], ++n;
      }
    }
    result.draught_mean_N = n ? sum / n : 0;
  }
  const double area = kPi * 0.25 * opt.probes.diameter * opt.probes.diameter;
  const int np = opt.probes.count;
  result.probe_force_N.assign(np, {});
  for (int i = 0; i < np; ++i) {
    const sensors::WrenchSeries& w = context.recorder().Wrench(ProbeName(i));
    for (std::size_t k = 0; k < w.time.size(); ++k) {
      if (w.time[k] < t_probe) continue;
      if (i == 0) {
        result.probe_time_s.push_back(w.time[k]);
        // Every tip starts the same distance above its local surface: one depth for all.
        result.probe_depth_m.push_back(result.probe_surface_m[0] - w.position[k].z());
      }
      result.probe_force_N[i].push_back(w.force[k].z());
    }
  }
  const std::size_t ns = result.probe_time_s.size();
  result.Fp_mean_N.assign(ns, 0.0);
  for (int i = 0; i < np; ++i) {
    for (std::size_t k = 0; k < ns; ++k) result.Fp_mean_N[k] += result.probe_force_N[i][k] / np;
    result.SC_probe_kPa.push_back(Max(result.probe_force_N[i]) / area / 1e3);
  }
  result.SC_kPa = Max(result.Fp_mean_N) / area / 1e3;
  const double mean =
      std::accumulate(result.SC_probe_kPa.begin(), result.SC_probe_kPa.end(), 0.0) / np;
  double var = 0;
  for (double v : result.SC_probe_kPa) var += (v - mean) * (v - mean);
  result.SC_mean_kPa = mean;
  result.SC_std_kPa = np > 1 ? std::sqrt(var / (np - 1)) : 0;
  result.clumps = static_cast<int>(world.store().NumClumps());
  result.spheres = static_cast<int>(world.store().NumSpheres());
  result.steps = context.summary().steps;
  result.wall_s = context.summary().wall_s;

  io::H5File f = io::H5File::OpenReadWrite(out);
  {
    io::Group g = f.CreateGroup("compaction");
    WriteCompactionResult(g, result);
  }
  f.Close();
  log::Info("compact: ", result.Describe());
  return result;
}

void WriteCompactionResult(io::Group& g, const CompactionResult& r) {
  g.SetAttribute("speed_mps", r.speed_mps);
  g.SetAttribute("depth_mm", r.depth_mm);
  g.SetAttribute("surface_height_m", r.surface_height_m);
  g.SetAttribute("slice_width_m", r.slice_width_m);
  g.SetAttribute("force_scale", r.scale);
  g.SetAttribute("Fn0_N", r.Fn0_N);
  g.SetAttribute("Fn0_std_N", r.Fn0_std_N);
  g.SetAttribute("draught_N", r.draught_mean_N);
  g.SetAttribute("Fn_slope_N_per_m", r.Fn_trend.slope);
  g.SetAttribute("Fn_rise", r.Fn_trend.rise);
  g.SetAttribute("Fn_rise_se", r.Fn_trend.rise_se);
  g.SetAttribute("t0_s", r.window.t0);
  g.SetAttribute("t1_s", r.window.t1);
  g.SetAttribute("t2_s", r.window.t2);
  g.SetAttribute("t3_s", r.window.t3);
  g.SetAttribute("SC_kPa", r.SC_kPa);
  g.SetAttribute("SC_mean_kPa", r.SC_mean_kPa);
  g.SetAttribute("SC_std_kPa", r.SC_std_kPa);
  g.SetAttribute("probe_dt_s", r.probe_dt_s);
  g.SetAttribute("free_fraction_pass", r.free_fraction_pass);
  g.SetAttribute("free_fraction_probes", r.free_fraction_probes);
  g.SetAttribute("clumps", static_cast<std::int64_t>(r.clumps));
  g.SetAttribute("spheres", static_cast<std::int64_t>(r.spheres));
  g.SetAttribute("steps", r.steps);
  g.SetAttribute("wall_s", r.wall_s);
  g.SetAttribute("sphere_steps_per_s", r.SphereStepsPerSecond());
  g.SetAttribute("description", r.Describe());
  io::Group roller = g.CreateGroup("roller");
  roller.WriteVector("time", r.time_s).SetAttribute("unit", "s");
  roller.WriteVector("Fn", r.Fn_N).SetAttribute("unit", "N");
  roller.WriteVector("draught", r.draught_N).SetAttribute("unit", "N");
  roller.WriteVector("x", r.roller_x_m).SetAttribute("unit", "m");
  io::Group probes = g.CreateGroup("probes");
  probes.WriteVector("x", r.probe_x_m).SetAttribute("unit", "m");
  probes.WriteVector("y", r.probe_y_m).SetAttribute("unit", "m");
  probes.WriteVector("surface", r.probe_surface_m).SetAttribute("unit", "m");
  probes.WriteVector("time", r.probe_time_s).SetAttribute("unit", "s");
  probes.WriteVector("depth", r.probe_depth_m).SetAttribute("unit", "m");
  std::vector<double> flat;
  for (const auto& row : r.probe_force_N) flat.insert(flat.end(), row.begin(), row.end());
  probes.WriteMatrix("force", flat, r.probe_force_N.size(), r.probe_time_s.size())
      .SetAttribute("unit", "N");
  probes.WriteVector("Fp_mean", r.Fp_mean_N).SetAttribute("unit", "N");
  probes.WriteVector("SC", r.SC_probe_kPa).SetAttribute("unit", "kPa");
}

CompactionResult ReadCompactionResult(const io::Group& g) {
  CompactionResult r;
  r.speed_mps = g.Attribute<double>("speed_mps");
  r.depth_mm = g.Attribute<double>("depth_mm");
  r.surface_height_m = g.Attribute<double>("surface_height_m");
  r.slice_width_m = g.Attribute<double>("slice_width_m");
  r.scale = g.Attribute<double>("force_scale");
  r.Fn0_N = g.Attribute<double>("Fn0_N");
  r.Fn0_std_N = g.Attribute<double>("Fn0_std_N");
  r.draught_mean_N = g.Attribute<double>("draught_N");
  r.window.t0 = g.Attribute<double>("t0_s");
  r.window.t1 = g.Attribute<double>("t1_s");
  r.window.t2 = g.Attribute<double>("t2_s");
  r.window.t3 = g.Attribute<double>("t3_s");
  r.window.mean = r.Fn0_N;
  r.window.std = r.Fn0_std_N;
  r.SC_kPa = g.Attribute<double>("SC_kPa");
  r.SC_mean_kPa = g.Attribute<double>("SC_mean_kPa");
  r.SC_std_kPa = g.Attribute<double>("SC_std_kPa");
  if (g.HasAttribute("probe_dt_s")) {  // absent in files written before the probe-phase step
    r.probe_dt_s = g.Attribute<double>("probe_dt_s");
  }
  if (g.HasAttribute("free_fraction_pass")) {  // absent in files written before active_zone
    r.free_fraction_pass = g.Attribute<double>("free_fraction_pass");
    r.free_fraction_probes = g.Attribute<double>("free_fraction_probes");
  }
  r.clumps = static_cast<int>(g.Attribute<std::int64_t>("clumps"));
  r.spheres = static_cast<int>(g.Attribute<std::int64_t>("spheres"));
  r.steps = g.Attribute<std::int64_t>("steps");
  r.wall_s = g.Attribute<double>("wall_s");
  io::Group roller = g.OpenGroup("roller");
  r.time_s = roller.ReadVector<double>("time");
  r.Fn_N = roller.ReadVector<double>("Fn", r.time_s.size());
  r.draught_N = roller.ReadVector<double>("draught", r.time_s.size());
  r.roller_x_m = roller.ReadVector<double>("x", r.time_s.size());
  io::Group probes = g.OpenGroup("probes");
  r.probe_x_m = probes.ReadVector<double>("x");
  r.probe_y_m = probes.ReadVector<double>("y");
  r.probe_surface_m = probes.ReadVector<double>("surface");
  r.probe_time_s = probes.ReadVector<double>("time");
  r.probe_depth_m = probes.ReadVector<double>("depth", r.probe_time_s.size());
  const io::Matrix<double> force = probes.ReadMatrix<double>("force", r.probe_time_s.size());
  r.probe_force_N.assign(force.rows, {});
  for (std::size_t i = 0; i < force.rows; ++i) {
    r.probe_force_N[i].assign(force.data.begin() + i * force.cols,
                              force.data.begin() + (i + 1) * force.cols);
  }
  r.Fp_mean_N = probes.ReadVector<double>("Fp_mean", r.probe_time_s.size());
  r.SC_probe_kPa = probes.ReadVector<double>("SC");
  // From the series, so that files written before the attributes have it too.
  r.Fn_trend = TrendOverWindow(r.time_s, r.roller_x_m, r.Fn_N, r.window);
  return r;
}

}  // namespace seedbed::scenario
