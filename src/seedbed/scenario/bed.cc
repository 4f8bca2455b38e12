#include "seedbed/scenario/bed.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "seedbed/core/log.h"
#include "seedbed/core/rng.h"
#include "seedbed/io/checkpoint.h"
#include "seedbed/particles/size_distribution.h"
#include "seedbed/scenario/compaction.h"
#include "seedbed/scenario/run_context.h"
#include "seedbed/scenario/scene.h"

namespace seedbed::scenario {

namespace {

double MaxSpeed(const particles::ParticleStore& s) {
  double v2 = 0;
  for (std::size_t i = 0; i < s.NumClumps(); ++i) v2 = std::max(v2, s.velocity[i].squaredNorm());
  return std::sqrt(v2);
}

double TopOfBed(const particles::ParticleStore& s) {
  double top = 0;
  for (std::size_t k = 0; k < s.NumSpheres(); ++k) {
    top = std::max(top, s.sphere_world[k].centre.z() + s.sphere_world[k].radius);
  }
  return top;
}

}  // namespace

std::string BedReport::Describe() const {
  return StrCat(clumps, " clumps, ", spheres, " spheres; surface height ", surface_height * 1e3,
                " mm (10-90 %: ", surface_p10 * 1e3, "-", surface_p90 * 1e3, " mm); bulk density ",
                bulk_density, " kg/m3; solid fraction ", solid_fraction, "; ",
                settled ? "settled" : "NOT settled", " after ", simulated_s, " s");
}

SurfaceOptions ReadSurfaceOptions(const Config& node, const BinOptions& bin) {
  SurfaceOptions o;
  o.ball_radius = node.Positive("ball_radius_m", o.ball_radius);
  o.spacing = node.Positive("spacing_m", o.spacing);
  o.periodic_axis = bin.periodic ? 1 : -1;
  o.period = bin.width;
  return o;
}

SurfaceMap MeasureBinSurface(const particles::ParticleStore& store, const BinOptions& bin,
                             const SurfaceOptions& options) {
  return MeasureSurface(store, 0, bin.length, 0, bin.width, options);
}

namespace {

void FillReport(const dynamics::World& world, const BinOptions& bin, const SurfaceOptions& so,
                BedReport& r) {
  const auto& s = world.store();
  r.clumps = static_cast<int>(s.NumClumps());
  r.spheres = static_cast<int>(s.NumSpheres());
  r.map = MeasureBinSurface(s, bin, so);
  // Away from the end walls, where the packing is disturbed by them.
  const double edge = std::min(0.05, 0.1 * bin.length);
  r.surface_height = r.map.Median(edge, bin.length - edge);
  r.surface_p10 = r.map.Percentile(0.1, edge, bin.length - edge);
  r.surface_p90 = r.map.Percentile(0.9, edge, bin.length - edge);
  double mass = 0, volume = 0;
  const double rho =
      world.contact_setup().materials.at(s.material.empty() ? 0 : s.material[0]).density;
  for (std::size_t i = 0; i < s.NumClumps(); ++i) mass += s.mass[i];
  volume = mass / rho;
  const double box = bin.length * bin.width * r.surface_height;
  r.bulk_density = mass / box;
  r.solid_fraction = volume / box;
  r.simulated_s = world.time();
}

void WriteReport(io::Group& g, const BedReport& r, const BinOptions& bin) {
  g.SetAttribute("clumps", static_cast<std::int64_t>(r.clumps));
  g.SetAttribute("spheres", static_cast<std::int64_t>(r.spheres));
  g.SetAttribute("surface_height_m", r.surface_height);
  g.SetAttribute("surface_p10_m", r.surface_p10);
  g.SetAttribute("surface_p90_m", r.surface_p90);
  g.SetAttribute("bulk_density_kg_m3", r.bulk_density);
  g.SetAttribute("solid_fraction", r.solid_fraction);
  g.SetAttribute("simulated_s", r.simulated_s);
  g.SetAttribute("settled", static_cast<std::int64_t>(r.settled ? 1 : 0));
  g.SetAttribute("length_m", bin.length);
  g.SetAttribute("width_m", bin.width);
  g.SetAttribute("depth_m", bin.depth);
  g.SetAttribute("description", r.Describe());
  io::Group m = g.CreateGroup("surface_map");
  m.SetAttribute("x0_m", r.map.x0);
  m.SetAttribute("y0_m", r.map.y0);
  m.SetAttribute("dx_m", r.map.dx);
  m.SetAttribute("dy_m", r.map.dy);
  m.WriteMatrix("height", r.map.height, r.map.ny, r.map.nx).SetAttribute("unit", "m");
}

}  // namespace

BedReport ReadBedReport(const std::string& path) {
  io::H5File f = io::H5File::OpenRead(path);
  if (!f.Exists("extra/scenario/bed"))
    Fail(path, ": not a bed file (no /extra/scenario/bed group)");
  io::Group g = f.OpenGroup("extra/scenario/bed");
  BedReport r;
  r.clumps = static_cast<int>(g.Attribute<std::int64_t>("clumps"));
  r.spheres = static_cast<int>(g.Attribute<std::int64_t>("spheres"));
  r.surface_height = g.Attribute<double>("surface_height_m");
  r.surface_p10 = g.Attribute<double>("surface_p10_m");
  r.surface_p90 = g.Attribute<double>("surface_p90_m");
  r.bulk_density = g.Attribute<double>("bulk_density_kg_m3");
  r.solid_fraction = g.Attribute<double>("solid_fraction");
  r.simulated_s = g.Attribute<double>("simulated_s");
  r.settled = g.Attribute<std::int64_t>("settled") != 0;
  io::Group m = g.OpenGroup("surface_map");
  r.map.x0 = m.Attribute<double>("x0_m");
  r.map.y0 = m.Attribute<double>("y0_m");
  r.map.dx = m.Attribute<double>("dx_m");
  r.map.dy = m.Attribute<double>("dy_m");
  io::Matrix<double> h = m.ReadMatrix<double>("height");
  r.map.nx = static_cast<int>(h.cols);
  r.map.ny = static_cast<int>(h.rows);
  r.map.height = std::move(h.data);
  return r;
}

BedOptions BedOptions::FromConfig(const Config& root) {
  BedOptions o;
  Config bed = root.ChildOrEmpty("bed");
  o.bin = BinOptions::FromConfig(bed);
  o.fill_node = bed.ChildOrEmpty("fill");
  FillOptions& fill = o.fill;
  const Config& fn = o.fill_node;
  fill.solid_fraction = fn.InRange("solid_fraction", fill.solid_fraction, 0.05, 0.9);
  fill.excess = fn.InRange("excess", fill.excess, 1.0, 3.0);
  fill.batch_height = fn.Positive("batch_height_m", fill.batch_height);
  fill.gap = fn.NonNegative("gap_m", fill.gap);
  fill.drop_speed = fn.NonNegative("drop_speed_mps", fill.drop_speed);
  fill.batch_time = fn.Positive("batch_time_s", fill.batch_time);
  particles::SizeDistribution::FromConfig(fn.ChildOrEmpty("scale"));
  if (fn.Has("templates")) o.templates = fn.Require<std::vector<std::string>>("templates");
  Config settle_node = bed.ChildOrEmpty("settle");
  o.settle.max_time = settle_node.Positive("max_time_s", o.settle.max_time);
  o.settle.speed = settle_node.Positive("speed_mps", o.settle.speed);
  o.settle.check_interval = settle_node.Positive("check_interval_s", o.settle.check_interval);
  o.trim = bed.Get<bool>("trim", true);
  o.surface = ReadSurfaceOptions(bed.ChildOrEmpty("surface"), o.bin);
  return o;
}

BedReport MakeBed(const Config& root, const std::string& out, bool resume) {
  const BedOptions options = BedOptions::FromConfig(root);
  const BinOptions& bin = options.bin;
  const FillOptions& fill = options.fill;
  const SettleOptions& settle = options.settle;
  const bool trim = options.trim;
  const SurfaceOptions& surface = options.surface;
  const Config& fill_node = options.fill_node;
  bin.SetDomain(root);
  const particles::SizeDistribution size =
      particles::SizeDistribution::FromConfig(fill_node.ChildOrEmpty("scale"));

  OutputOptions output;
  output.file = out.size() > 3 && out.substr(out.size() - 3) == ".h5"
                    ? out.substr(0, out.size() - 3) + ".run.h5"
                    : out + ".run.h5";
  Config output_node = root.ChildOrEmpty("output");
  output.snapshot_interval_s = output_node.NonNegative("snapshot_interval_s", 0.05);
  output.checkpoint_interval_s = output_node.NonNegative("checkpoint_interval_s", 0.25);
  output_node.MarkUsed();
  const sensors::RecorderOptions sensors =
      sensors::RecorderOptions::FromConfig(root.ChildOrEmpty("sensors"));

  // The compaction sections share the file: check them now, before the long run.
  CompactionOptions::FromConfig(root);
  auto scene = Scene::FromConfig(root, Scene::Particles::kNone);
  std::vector<int> which;
  {
    std::vector<std::string> names = options.templates;
    if (names.empty()) {
      for (const auto& t : scene->templates()) names.push_back(t.name);
    }
    for (const auto& n : names) which.push_back(scene->TemplateIndex(n));
    if (which.empty()) Fail(root.Origin(), ": bed.fill.templates: empty list");
  }
  root.CheckAllUsed();
  bin.AddWalls(*scene);
  dynamics::World& world = scene->world();

  // Clump count: the bin volume up to depth x solid fraction x excess / mean clump volume.
  double mean_volume = 0;
  double reach = 0;
  for (int t : which) {
    mean_volume += scene->templates()[t].volume / which.size();
    reach = std::max(reach, scene->templates()[t].bounding_radius);
  }
  mean_volume *= size.MeanCube();
  const long target = static_cast<long>(std::ceil(bin.length * bin.width * bin.depth *
                                                  fill.solid_fraction * fill.excess / mean_volume));
  const double spacing = 2 * reach * size.Max() * 1.05;
  log::Info("bed: ", bin.length, " x ", bin.width, " x ", bin.depth, " m, about ", target,
            " clumps of ", which.size(), " templates, scale ", size.Describe());

  // State of the pluviation, kept in checkpoints.
  enum Phase : std::int64_t { kRain = 0, kSettle = 1, kTrimmed = 2, kDone = 3 };
  std::int64_t phase = kRain;
  std::int64_t generated = 0;
  std::int64_t batch = 0;
  // Every batch draws from its own stream so that a resumed run places the same clods.
  auto rain = [&]() {
    Rng batch_rng = Rng::Stream(scene->seed(), 1000 + static_cast<std::uint64_t>(batch));
    const double z0 = std::max(TopOfBed(world.store()), 0.0) + fill.gap + spacing / 2;
    const int nx = std::max(1, static_cast<int>(std::floor((bin.length - 2 * 0.001) / spacing)));
    const int ny = std::max(1, static_cast<int>(std::floor(bin.width / spacing)));
    const int nz = std::max(1, static_cast<int>(std::floor(fill.batch_height / spacing)));
    const double ox = (bin.length - nx * spacing) / 2 + spacing / 2;
    const double oy = (bin.width - ny * spacing) / 2 + spacing / 2;
    const double jitter = 0.1 * spacing;
    for (int k = 0; k < nz && generated < target; ++k) {
      for (int j = 0; j < ny && generated < target; ++j) {
        for (int i = 0; i < nx && generated < target; ++i) {
          Vec3 p(ox + i * spacing, oy + j * spacing, z0 + k * spacing);
          p += jitter *
               Vec3(batch_rng.Uniform(-1, 1), batch_rng.Uniform(-1, 1), batch_rng.Uniform(-1, 1));
          const int t = which[batch_rng.Index(which.size())];
          const double s = size.Sample(batch_rng);
          const Quat q =
              Quat(batch_rng.Normal(), batch_rng.Normal(), batch_rng.Normal(), batch_rng.Normal())
                  .normalized();
          particles::ClumpSpec c = scene->MakeClump(t, s, scene->particle_material(), p, q);
          c.velocity = Vec3(0, 0, -fill.drop_speed);
          world.AddClump(c);
          ++generated;
        }
      }
    }
    ++batch;
  };

  if (!resume || !std::filesystem::exists(output.CheckpointPath())) {
    rain();
    scene->FinishSetup();
  } else {
    // The time step was derived from the first batch of clods, which the checkpoint holds now.
    world.SetTimeStep(io::ReadCheckpointInfo(output.CheckpointPath()).dt);
  }
  RunContext context(*scene, output, sensors, "bed", resume);
  // When the current batch of rain, or the current settling, began: a resumed run ends it at the
  // same time as an uninterrupted one.
  double phase_start = world.time();
  context.save_extra = [&](io::Group& g) {
    g.SetAttribute("phase", phase);
    g.SetAttribute("generated", generated);
    g.SetAttribute("batch", batch);
    g.SetAttribute("phase_start", phase_start);
  };
  context.RestoreScenario([&](const io::Group& g) {
    phase = g.Attribute<std::int64_t>("phase");
    generated = g.Attribute<std::int64_t>("generated");
    batch = g.Attribute<std::int64_t>("batch");
    // (Checkpoints of earlier versions lack it: the phase then restarts at the resume.)
    phase_start = g.HasAttribute("phase_start") ? g.Attribute<double>("phase_start") : world.time();
  });

  bool running = true;
  auto settled = [&](dynamics::World& w) {
    static_cast<void>(w);
    return MaxSpeed(world.store()) < settle.speed;
  };
  while (running && phase != kDone) {
    if (phase == kRain) {
      running = context.Advance(phase_start + fill.batch_time, StrCat("bed: rain ", batch));
      if (!running) break;
      phase_start = world.time();
      if (generated < target) {
        rain();
      } else {
        phase = kSettle;
      }
    } else {
      // Settle until nothing moves, checked every check_interval.
      const double limit = phase_start + settle.max_time;
      const auto every =
          std::max<std::int64_t>(1, std::llround(settle.check_interval / world.dt()));
      bool calm = settled(world);
      if (!calm) {
        running =
            context.Advance(limit, phase == kSettle ? "bed: settle" : "bed: settle after trim",
                            [&](dynamics::World& w) {
                              if (w.step() % every != 0) return true;
                              calm = settled(w);
                              return !calm;
                            });
      }
      if (!running) break;
      if (!calm) {
        log::Warning("bed: still moving after ", settle.max_time, " s of settling (max speed ",
                     MaxSpeed(world.store()), " m/s > ", settle.speed, " m/s)");
      }
      if (phase == kSettle && trim) {
        const auto& s = world.store();
        std::vector<char> above(s.NumClumps(), 0);
        int removed = 0;
        for (std::size_t i = 0; i < s.NumClumps(); ++i) {
          if (s.position[i].z() > bin.depth) above[i] = 1, ++removed;
        }
        world.RemoveClumps([&](int i) { return above[i] != 0; });
        log::Info("bed: trimmed ", removed, " clumps above ", bin.depth, " m");
        phase = kTrimmed;
        phase_start = world.time();
      } else {
        phase = kDone;
      }
    }
  }

  BedReport report;
  FillReport(world, bin, surface, report);
  report.settled = MaxSpeed(world.store()) < settle.speed;
  context.Finish(phase == kDone);
  if (phase != kDone) {
    log::Info("bed: stopped; resume with --resume");
    report.stopped = true;
    return report;
  }
  // The bed file: a checkpoint of the settled packing with the report.
  io::WriteCheckpoint(out, world, {scene->config().Dump(), scene->seed(), "bed"},
                      [&](io::Group& extra) {
                        io::Group s = extra.CreateGroup("scenario");
                        io::Group b = s.CreateGroup("bed");
                        WriteReport(b, report, bin);
                      });
  log::Info("bed: ", report.Describe());
  return report;
}

}  // namespace seedbed::scenario
