#include "experiments/plants/dem_plant.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>

#include "seedbed/core/config.h"
#include "seedbed/core/error.h"
#include "seedbed/core/log.h"
#include "seedbed/io/checkpoint.h"
#include "seedbed/io/h5.h"
#include "seedbed/scenario/bed.h"
#include "seedbed/scenario/scene.h"
#include "seedbed/scenario/surface.h"

namespace seedbed::experiments {

namespace {

constexpr const char* kRoller = "roller";
constexpr double kLocalSurfaceHalfWidth = 0.02;  // window of the local surface height [m]

std::string SlotName(int i) { return StrCat("probe/", i < 10 ? "0" : "", i); }

// Contact history as io/checkpoint.cc stores it: keys (pair_class, a, b) and `stride` values
// per contact.
void ReadRawHistory(const io::Group& g, int stride, std::vector<collision::PairKey>& keys,
                    std::vector<double>& values) {
  const auto stored = g.Attribute<std::int64_t>("stride");
  if (stored != stride) {
    Fail(g.FileName(), ": ", g.Path(), ": contact history has ", stored,
         " slots per contact, the configured models have ", stride);
  }
  const io::Matrix<std::int64_t> k = g.ReadMatrix<std::int64_t>("keys", 3);
  keys.clear();
  for (std::size_t i = 0; i < k.rows; ++i) {
    keys.push_back({static_cast<std::uint32_t>(k(i, 0)), std::bit_cast<std::uint64_t>(k(i, 1)),
                    std::bit_cast<std::uint64_t>(k(i, 2))});
  }
  values.clear();
  if (stride > 0) values = g.ReadMatrix<double>("values", stride, k.rows).data;
}

// Sorted copy of (keys, values) as HistoryStore::Restore wants it.
contact::HistoryStore::Entries SortedEntries(const std::vector<collision::PairKey>& keys,
                                             const std::vector<double>& values, int stride) {
  std::vector<std::size_t> order(keys.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  contact::HistoryStore::Entries e;
  e.keys.reserve(keys.size());
  e.values.reserve(values.size());
  for (std::size_t i : order) {
    e.keys.push_back(keys[i]);
    e.values.insert(e.values.end(), values.begin() + static_cast<std::ptrdiff_t>(i * stride),
                    values.begin() + static_cast<std::ptrdiff_t>((i + 1) * stride));
  }
  return e;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

// Tile coordinate xi in [0, L] of world x in tile k = floor(x / L) (mirrored tiles run backwards).
double TileCoordinate(double x, double length, bool mirror) {
  const double k = std::floor(x / length);
  const double xi = x - k * length;
  const bool mirrored = mirror && static_cast<std::int64_t>(k) % 2 != 0;
  return mirrored ? length - xi : xi;
}

// The ball drop of scenario/surface.h at (x, y) over the clumps slower than `max_speed` only: the
// resting soil's surface, so that a clod the roller throws or carries over the spot does not
// count. `fallback` if no resting sphere is in reach.
double RestingSurfaceAt(const particles::ParticleStore& s, double x, double y,
                        const scenario::SurfaceOptions& o, double max_speed, double fallback) {
  const double ball = o.ball_radius;
  double top = -std::numeric_limits<double>::infinity();
  const double v2 = max_speed * max_speed;
  for (std::size_t i = 0; i < s.NumClumps(); ++i) {
    if (s.velocity[i].squaredNorm() > v2) continue;
    if (std::abs(s.position[i].x() - x) > s.bounding_radius[i] + ball) continue;
    for (int k = s.first_sphere[i]; k < s.first_sphere[i + 1]; ++k) {
      const auto& sw = s.sphere_world[k];
      double dy = sw.centre.y() - y;
      if (o.periodic_axis == 1 && o.period > 0) dy -= o.period * std::round(dy / o.period);
      const double dx = sw.centre.x() - x;
      const double reach2 = (ball + sw.radius) * (ball + sw.radius);
      const double d2 = dx * dx + dy * dy;
      if (d2 >= reach2) continue;
      top = std::max(top, sw.centre.z() + std::sqrt(reach2 - d2));
    }
  }
  return std::isfinite(top) ? top - ball : fallback;
}

}  // namespace

DemPlantOptions DemPlantOptions::FromConfig(const Config& node) {
  DemPlantOptions o;
  if (!node.Has("bed")) {
    Fail(node.Origin(), ": ", node.KeyPath("bed"),
         ": missing (required): the bed file from 'seedbed bed' that the track is tiled with");
  }
  std::filesystem::path bed(node.Require<std::string>("bed"));
  if (bed.is_relative()) {
    const std::filesystem::path origin(node.Origin());
    if (std::filesystem::exists(origin)) bed = origin.parent_path() / bed;
  }
  o.bed = bed.string();
  Config r = node.ChildOrEmpty("roller");
  o.roller_diameter_m = r.Positive("diameter_m", o.roller_diameter_m);
  o.roller_length_m = r.Positive("length_m", o.roller_length_m);
  o.rpm = r.Get<double>("rpm", o.rpm);
  o.rolling = r.OneOf("sense", "rolling", {"rolling", "counter"}) == "rolling";
  o.roller_material = r.Get<std::string>("material", o.roller_material);
  o.approach_m = r.NonNegative("approach_m", o.approach_m);
  Config t = node.ChildOrEmpty("tiling");
  o.mirror = t.Get<bool>("mirror", o.mirror);
  o.lookahead_m = t.NonNegative("lookahead_m", o.lookahead_m);
  o.keep_behind_m = t.NonNegative("keep_behind_m", o.keep_behind_m);
  o.drop_step_m = t.Positive("drop_step_m", o.drop_step_m);
  Config p = node.ChildOrEmpty("probes");
  o.probe_count = p.Get<int>("count", o.probe_count);
  if (o.probe_count < 0) {
    Fail(p.Origin(), ": ", p.KeyPath("count"), " = ", o.probe_count,
         ": must be >= 0 (0: one probe per reading)");
  }
  if (p.Has("from_m")) o.probe_from_m = p.NonNegative("from_m", 0);
  o.probe_diameter_m = p.Positive("diameter_m", o.probe_diameter_m);
  o.probe_tip_angle_deg = p.InRange("tip_angle_deg", o.probe_tip_angle_deg, 1.0, 179.0);
  o.probe_length_m = p.Positive("length_m", o.probe_length_m);
  o.probe_speed_mps = p.Positive("speed_mps", o.probe_speed_mps);
  o.probe_depth_m = p.Positive("depth_m", o.probe_depth_m);
  o.probe_clearance_m = p.NonNegative("clearance_m", o.probe_clearance_m);
  o.probe_gap_m = p.NonNegative("gap_m", o.probe_gap_m);
  o.probe_rate_hz = p.Positive("rate_hz", o.probe_rate_hz);
  o.probe_material = p.Get<std::string>("material", o.probe_material);
  o.probe_resting_speed_mps = p.Positive("resting_speed_mps", o.probe_resting_speed_mps);
  o.min_floor_clearance_m = node.NonNegative("min_floor_clearance_m", o.min_floor_clearance_m);
  return o;
}

DemTile DemTile::Load(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    Fail("dem plant: bed file ", path,
         " not found (plant.dem.bed: a relative path is taken from the config file's folder, also "
         "with --set; make the bed with 'seedbed bed')");
  }
  const io::CheckpointInfo info = io::ReadCheckpointInfo(path);
  if (info.kind != "bed") {
    Fail(path, ": not a bed file (written by 'seedbed ", info.kind,
         "'); the DEM plant tiles a bed from 'seedbed bed'");
  }
  DemTile tile;
  tile.config_yaml = info.config_yaml;
  const scenario::BedReport report = scenario::ReadBedReport(path);
  Config cfg = Config::FromString(info.config_yaml, {}, path);
  const scenario::BedOptions bed = scenario::BedOptions::FromConfig(cfg);
  if (!bed.bin.periodic) {
    Fail(path,
         ": the bed is not a periodic slice (bed.periodic: false); the DEM plant tiles a "
         "periodic slice across the roller axis");
  }
  tile.length = bed.bin.length;
  tile.width = bed.bin.width;
  tile.depth = bed.bin.depth;
  tile.surface = report.surface_height;
  {
    io::H5File f = io::H5File::OpenRead(path);
    tile.dt = f.ReadScalar<double>("run/dt");
  }
  // The bed's clumps, through the engine's own reader (a scratch world like the bed's).
  bed.bin.SetDomain(cfg);
  auto scene = scenario::Scene::FromConfig(cfg, scenario::Scene::Particles::kNone);
  bed.bin.AddWalls(*scene);
  dynamics::World& world = scene->world();
  io::ReadCheckpoint(path, world, {}, {.restore_clock = false, .same_geometry = false});
  for (const auto& g : world.geometries()) tile.geometry_names.push_back(g.name);
  const auto& s = world.store();
  std::vector<int> order(s.NumClumps());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return s.id[a] < s.id[b]; });
  for (int i : order) {
    particles::ClumpSpec c;
    for (int k = s.first_sphere[i]; k < s.first_sphere[i + 1]; ++k) {
      c.sphere_centres.push_back(s.sphere_offset[k]);
      c.sphere_radii.push_back(s.sphere_radius[k]);
    }
    c.mass = s.mass[i];
    c.inertia = s.inertia[i];
    c.type = s.type[i];
    c.material = s.material[i];
    c.scale = s.scale[i];
    c.position = s.position[i];
    c.orientation = s.orientation[i];
    c.velocity = s.velocity[i];
    tile.clumps.push_back(std::move(c));
    tile.angular_momentum.push_back(s.angular_momentum[i]);
    tile.ids.push_back(s.id[i]);
  }
  tile.max_bounding_radius = s.MaxBoundingRadius();
  tile.spheres = static_cast<int>(s.NumSpheres());
  tile.stride = world.contact_setup().HistoryStride();
  {
    io::H5File f = io::H5File::OpenRead(path);
    ReadRawHistory(f.OpenGroup("history/spheres"), tile.stride, tile.sphere_keys,
                   tile.sphere_values);
    ReadRawHistory(f.OpenGroup("history/geometry"), tile.stride, tile.geometry_keys,
                   tile.geometry_values);
  }
  // Local surface: the median over y of the bed's surface map, per x cell.
  const scenario::SurfaceMap& map = report.map;
  tile.profile_x0 = map.x0;
  tile.profile_dx = map.dx;
  for (int ix = 0; ix < map.nx; ++ix) {
    std::vector<double> column;
    for (int iy = 0; iy < map.ny; ++iy) column.push_back(map.At(ix, iy));
    tile.surface_profile.push_back(Median(column));
  }
  if (tile.clumps.empty()) Fail(path, ": the bed has no clumps");
  return tile;
}

DemPlant::DemPlant(const DemPlantOptions& options) : options_(options) {}
DemPlant::~DemPlant() = default;

std::size_t DemPlant::NumClumps() const { return scene_ ? scene_->world().store().NumClumps() : 0; }

double DemPlant::RollerX_m() const { return scene_->world().geometries()[roller_].position.x(); }

double DemPlant::RollerXAt(std::int64_t k) const {
  return x0_ + setup_.speed_mps * static_cast<double>(k) * setup_.sample_period_s;
}

double DemPlant::BottomZ(double height_mm) const { return tile_.surface + 1e-3 * height_mm; }

double DemPlant::LocalSurface(double x) const {
  const double xi = TileCoordinate(std::max(x, 0.0), tile_.length, options_.mirror);
  const int n = static_cast<int>(tile_.surface_profile.size());
  if (n == 0 || !(tile_.profile_dx > 0)) return tile_.surface;
  const int half =
      std::max(0, static_cast<int>(std::lround(kLocalSurfaceHalfWidth / tile_.profile_dx)));
  const int c = std::clamp(
      static_cast<int>(std::lround((xi - tile_.profile_x0) / tile_.profile_dx)), 0, n - 1);
  double sum = 0;
  int count = 0;
  for (int i = std::max(0, c - half); i <= std::min(n - 1, c + half); ++i) {
    sum += tile_.surface_profile[i];
    ++count;
  }
  return sum / count;
}

void DemPlant::Build(const PlantSetup& setup) {
  if (!(setup.speed_mps > 0) || !(setup.track_length_m > 0) || !(setup.sample_period_s > 0)) {
    Fail("dem plant: speed, track length and sample period must be > 0");
  }
  setup_ = setup;
  tile_ = DemTile::Load(options_.bed);
  radius_ = 0.5 * options_.roller_diameter_m;
  x0_ = -radius_ - options_.approach_m;
  scale_ = options_.roller_length_m / tile_.width;
  if (tile_.length < 2 * radius_) {
    Fail("dem plant: the bed ", options_.bed, " is ", tile_.length,
         " m long, shorter than the roller diameter ", options_.roller_diameter_m,
         " m; make a longer tile");
  }
  if (!(tile_.surface - options_.probe_depth_m > options_.min_floor_clearance_m)) {
    Fail("dem plant: probes.depth_m = ", options_.probe_depth_m,
         " m reaches the floor of the bed (its surface is ", tile_.surface,
         " m above the floor); use a deeper bed or a shallower probe depth");
  }

  // Probes: at the reading positions, or `count` equally spaced over [from, track].
  probes_.clear();
  std::vector<double> xs;
  if (options_.probe_count == 0) {
    xs = setup.reading_positions_m;
    if (xs.empty()) {
      Fail(
          "dem plant: probes.count = 0 places one probe per reading, but the run gave no "
          "reading positions; set plant.dem.probes.count");
    }
  } else {
    const double from =
        options_.probe_from_m >= 0 ? options_.probe_from_m : 2 * radius_ + options_.approach_m;
    if (!(from < setup.track_length_m)) {
      Fail("dem plant: probes.from_m = ", from, " m is not before the end of the track (",
           setup.track_length_m, " m)");
    }
    for (int j = 0; j < options_.probe_count; ++j) {
      xs.push_back(from + (j + 0.5) * (setup.track_length_m - from) / options_.probe_count);
    }
  }
  std::sort(xs.begin(), xs.end());
  const double first_soil = radius_ + options_.approach_m + options_.probe_diameter_m;
  for (std::size_t j = 0; j < xs.size(); ++j) {
    if (xs[j] < first_soil) {
      Fail("dem plant: a compactness reading at ", xs[j],
           " m of track lies before the bed (the roller enters it at ",
           radius_ + options_.approach_m, " m and is fully on it from ",
           2 * radius_ + options_.approach_m, " m); give the run a lead-in (run.lead_in_m)");
    }
    Probe p;
    p.x = xs[j];
    p.y = tile_.width * (j % 2 == 0 ? 0.25 : 0.75);
    probes_.push_back(p);
  }
  // Pool: as many probes as can penetrate at once (they start at sample boundaries).
  const double t_probe =
      (options_.probe_clearance_m + options_.probe_depth_m) / options_.probe_speed_mps;
  double spacing = std::numeric_limits<double>::infinity();
  for (std::size_t j = 1; j < probes_.size(); ++j) {
    spacing = std::min(spacing, probes_[j].x - probes_[j - 1].x);
  }
  const double per_sample = setup.speed_mps * setup.sample_period_s;
  const int pool =
      std::min(static_cast<int>(probes_.size()),
               2 + static_cast<int>(std::ceil((setup.speed_mps * t_probe + per_sample) /
                                              std::max(spacing, 1e-9))));

  // The scene: the bed's own config (materials, contact models, templates), the bed's time
  // step, a domain along the whole track.
  YAML::Node doc = YAML::Load(tile_.config_yaml);
  const YAML::Node stored_domain = doc["domain"];
  const std::vector<double> lo = stored_domain["min"].as<std::vector<double>>();
  const std::vector<double> hi = stored_domain["max"].as<std::vector<double>>();
  const double finish = radius_ + options_.probe_gap_m + setup.speed_mps * t_probe + 2 * per_sample;
  const double x_hi =
      x0_ + setup.track_length_m + finish + radius_ + options_.lookahead_m + 2 * tile_.length + 0.5;
  YAML::Node domain;
  domain["min"] = std::vector<double>{x0_ - radius_ - 0.1, lo.at(1), lo.at(2)};
  domain["max"] = std::vector<double>{x_hi, hi.at(1), hi.at(2)};
  domain["periodic"] = "y";
  domain["on_exit"] = "remove";
  doc["domain"] = domain;
  YAML::Node ts;
  ts["dt"] = tile_.dt;  // a resumed run checks the checkpoint's against it
  doc["time_step"] = ts;
  Config cfg = Config::FromString(YAML::Dump(doc), {}, options_.bed);
  const scenario::BedOptions bed = scenario::BedOptions::FromConfig(cfg);
  surface_options_ = bed.surface;
  scene_ = scenario::Scene::FromConfig(cfg, scenario::Scene::Particles::kNone);
  dynamics::World& world = scene_->world();
  floor_ = bed.bin.AddWalls(*scene_);
  rear_ = world.FindGeometry("bin/start");
  front_ = world.FindGeometry("bin/end");
  if (rear_ < 0 || front_ < 0) throw InternalError("dem plant: the bin has no end walls");
  {
    geometry::Geometry g;
    g.name = kRoller;
    g.material = scene_->table().MaterialIndex(options_.roller_material);
    g.shape = geometry::Shape::InfiniteCylinder(radius_);
    g.orientation = scenario::OrientationFromAxis(Vec3::UnitY());
    g.motion = geometry::Motion(
        Vec3(x0_, 0.5 * tile_.width, BottomZ(setup.initial_roller_height_mm) + radius_));
    g.motion.AddSegment(0.0, Vec3(setup.speed_mps, 0, 0));
    g.motion.spin = (options_.rolling ? 1 : -1) * options_.rpm * 2 * kPi / 60 * Vec3::UnitY();
    roller_ = world.AddGeometry(std::move(g));
  }
  const int probe_material = scene_->table().MaterialIndex(options_.probe_material);
  slots_.clear();
  slot_probe_.assign(pool, -1);
  for (int i = 0; i < pool; ++i) {
    geometry::Geometry g;
    g.name = SlotName(i);
    g.material = probe_material;
    g.shape = geometry::Shape::ConeProbe(0.5 * options_.probe_diameter_m,
                                         options_.probe_tip_angle_deg * kPi / 180,
                                         options_.probe_length_m);
    g.motion = geometry::Motion(Vec3(0.5 * tile_.length, 0.5 * tile_.width, hi.at(2) + 1.0 + i));
    slots_.push_back(world.AddGeometry(std::move(g)));
  }
  tile_geometry_.assign(tile_.geometry_names.size(), -1);
  for (std::size_t i = 0; i < tile_.geometry_names.size(); ++i) {
    tile_geometry_[i] = world.FindGeometry(tile_.geometry_names[i]);
  }
  if (world.contact_setup().HistoryStride() != tile_.stride) {
    throw InternalError("dem plant: history stride differs from the bed's");
  }
  front_x_ = tile_.length;
  rear_x_ = 0;
  k_ = 0;
  tiles_ = 0;
  dropped_ = 0;
  next_probe_ = 0;
  steps_ = 0;
  wall_s_ = 0;
  finished_ = false;
  last_height_mm_ = setup.initial_roller_height_mm;
}

void DemPlant::LayTile() {
  dynamics::World& world = scene_->world();
  particles::ParticleStore& store = world.store();
  const std::int64_t k = tiles_;
  const bool mirrored = options_.mirror && k % 2 != 0;
  const double L = tile_.length;
  const double offset = static_cast<double>(k) * L;
  std::vector<std::uint64_t> new_id(tile_.clumps.size());
  auto new_id_of = [&](std::uint64_t old_id) {
    const auto it = std::lower_bound(tile_.ids.begin(), tile_.ids.end(), old_id);
    if (it == tile_.ids.end() || *it != old_id) return std::uint64_t{0} - 1;
    return new_id[static_cast<std::size_t>(it - tile_.ids.begin())];
  };
  for (std::size_t i = 0; i < tile_.clumps.size(); ++i) {
    particles::ClumpSpec c = tile_.clumps[i];
    Vec3 am = tile_.angular_momentum[i];
    if (mirrored) {
      // Reflection x -> -x: positions and velocities (polar) flip x; the rotation R becomes
      // M R M with body offsets reflected too (M = diag(-1, 1, 1)), i.e. the quaternion's y and
      // z flip; angular momentum (axial) flips y and z.
      c.position.x() = offset + L - c.position.x();
      c.velocity.x() = -c.velocity.x();
      for (auto& s : c.sphere_centres) s.x() = -s.x();
      c.orientation =
          Quat(c.orientation.w(), c.orientation.x(), -c.orientation.y(), -c.orientation.z());
      am = Vec3(am.x(), -am.y(), -am.z());
    } else {
      c.position.x() += offset;
    }
    const int index = world.AddClump(c);
    store.orientation[index] = c.orientation;
    store.angular_momentum[index] = am;
    store.angular_velocity[index] = store.AngularVelocityOf(index);
    new_id[i] = store.id[index];
  }
  store.UpdateSphereWorld();

  // History: the tile's contacts in their settled state, re-keyed to the new ids (ids keep their
  // order, so side a stays side a). Mirrored copies reflect the world-vector slots (size 3).
  const auto& setup = world.contact_setup();
  const int stride = tile_.stride;
  auto transform = [&](const collision::PairKey& key, const double* values,
                       std::vector<collision::PairKey>& keys, std::vector<double>& out,
                       std::uint64_t b) {
    const std::uint64_t a = new_id_of(key.a() >> 8);
    if (a == std::uint64_t{0} - 1) return;
    keys.push_back({key.pair_class(), collision::SphereKey(a, key.a() & 0xff), b});
    const std::size_t first = out.size();
    out.insert(out.end(), values, values + stride);
    if (mirrored && key.pair_class() < setup.models.size()) {
      int at = 0;
      for (const auto& slot : setup.models[key.pair_class()]->HistorySlots()) {
        if (slot.size == 3) out[first + at] = -out[first + at];
        at += slot.size;
      }
    }
  };
  for (std::size_t i = 0; i < tile_.sphere_keys.size(); ++i) {
    const auto& key = tile_.sphere_keys[i];
    const std::uint64_t b = new_id_of(key.b() >> 8);
    if (b == std::uint64_t{0} - 1) continue;
    transform(key, tile_.sphere_values.data() + i * stride, pending_sphere_keys_,
              pending_sphere_values_, collision::SphereKey(b, key.b() & 0xff));
  }
  // Geometry contacts: the floor, the face that becomes the front face (the end wall, or the
  // start wall of a mirrored tile) and, for the first tile, the start wall as the rear wall.
  const std::string front_face = mirrored ? "bin/start" : "bin/end";
  for (std::size_t i = 0; i < tile_.geometry_keys.size(); ++i) {
    const auto& key = tile_.geometry_keys[i];
    const auto g = static_cast<std::size_t>((key.b() & ~collision::kGeometryKeyBit) >> 8);
    if (g >= tile_.geometry_names.size()) continue;
    const std::string& name = tile_.geometry_names[g];
    int to = -1;
    if (name == front_face) {
      to = front_;
    } else if (k == 0 && name == "bin/start") {
      to = rear_;
    } else if (name != "bin/start" && name != "bin/end") {
      to = tile_geometry_[g];
    }
    if (to < 0) continue;
    transform(key, tile_.geometry_values.data() + i * stride, pending_geometry_keys_,
              pending_geometry_values_, collision::GeometryKey(static_cast<std::uint32_t>(to)));
  }
  history_dirty_ = true;

  front_x_ = offset + L;
  geometry::Geometry& front = world.geometries()[front_];
  const Vec3 p = front.motion.start_position();
  front.motion = geometry::Motion(Vec3(front_x_, p.y(), p.z()), world.time());
  world.InvalidateNeighborList();
  ++tiles_;
}

void DemPlant::FlushHistory() {
  if (!history_dirty_) return;
  dynamics::World& world = scene_->world();
  world.sphere_history().Restore(
      SortedEntries(pending_sphere_keys_, pending_sphere_values_, tile_.stride));
  world.geometry_history().Restore(
      SortedEntries(pending_geometry_keys_, pending_geometry_values_, tile_.stride));
  history_dirty_ = false;
}

void DemPlant::DropBehind(double roller_x) {
  double limit = roller_x - radius_ - options_.keep_behind_m;
  for (const Probe& p : probes_) {
    if (p.state != 2) {
      limit = std::min(limit, x0_ + p.x - options_.keep_behind_m);
      break;
    }
  }
  if (limit - rear_x_ < options_.drop_step_m) return;
  dynamics::World& world = scene_->world();
  const auto& s = world.store();
  std::vector<char> behind(s.NumClumps(), 0);
  std::int64_t count = 0;
  for (std::size_t i = 0; i < s.NumClumps(); ++i) {
    if (s.position[i].x() - s.bounding_radius[i] < limit) behind[i] = 1, ++count;
  }
  world.RemoveClumps([&](int i) { return behind[i] != 0; });
  dropped_ += count;
  rear_x_ = limit;
  geometry::Geometry& rear = world.geometries()[rear_];
  const Vec3 p = rear.motion.start_position();
  rear.motion = geometry::Motion(Vec3(rear_x_, p.y(), p.z()), world.time());
  world.InvalidateNeighborList();
}

void DemPlant::StartProbes(double roller_x) {
  dynamics::World& world = scene_->world();
  const double t = world.time();
  while (next_probe_ < probes_.size()) {
    Probe& p = probes_[next_probe_];
    const double xw = x0_ + p.x;
    if (xw > roller_x - radius_ - options_.probe_gap_m) break;
    int slot = -1;
    for (std::size_t i = 0; i < slot_probe_.size(); ++i) {
      if (slot_probe_[i] < 0) {
        slot = static_cast<int>(i);
        break;
      }
    }
    if (slot < 0) break;  // all probes busy: this one starts at a later sample
    p.surface =
        RestingSurfaceAt(world.store(), xw, p.y, surface_options_, options_.probe_resting_speed_mps,
                         scenario::SurfaceHeightAt(world.store(), xw, p.y, surface_options_));
    if (p.surface - options_.probe_depth_m < options_.min_floor_clearance_m) {
      log::Warning("dem plant: the probe at ", p.x, " m reaches within ",
                   (p.surface - options_.probe_depth_m) * 1e3, " mm of the floor");
    }
    p.slot = slot;
    p.state = 1;
    p.t_start = t;
    p.t_end = t + (options_.probe_clearance_m + options_.probe_depth_m) / options_.probe_speed_mps;
    p.sum = 0;
    p.max = 0;
    p.steps = 0;
    p.window = static_cast<std::int64_t>(std::floor(t * options_.probe_rate_hz + 1e-9)) + 1;
    geometry::Geometry& g = world.geometries()[slots_[slot]];
    g.motion = geometry::Motion(Vec3(xw, p.y, p.surface + options_.probe_clearance_m), t);
    g.motion.AddSegment(t, Vec3(0, 0, -options_.probe_speed_mps));
    g.motion.AddSegment(p.t_end, Vec3::Zero());
    slot_probe_[slot] = static_cast<int>(next_probe_);
    world.InvalidateNeighborList();
    ++next_probe_;
  }
}

void DemPlant::AfterStep() {
  dynamics::World& world = scene_->world();
  const auto& geoms = world.geometries();
  force_sum_ += geoms[roller_].wrench.force.z();
  ++force_steps_;
  const double t = world.time();
  const double half = 0.5 * world.dt();
  const double area = kPi * 0.25 * options_.probe_diameter_m * options_.probe_diameter_m;
  for (std::size_t i = 0; i < slot_probe_.size(); ++i) {
    if (slot_probe_[i] < 0) continue;
    Probe& p = probes_[slot_probe_[i]];
    p.sum += geoms[slots_[i]].wrench.force.z();
    ++p.steps;
    const bool end = t + half >= p.t_end;
    if (end || t + half >= static_cast<double>(p.window) / options_.probe_rate_hz) {
      p.max = std::max(p.max, p.sum / static_cast<double>(p.steps));
      p.sum = 0;
      p.steps = 0;
      ++p.window;
    }
    if (end) {
      p.state = 2;
      p.sc_kPa = p.max / area / 1e3;
      p.slot = -1;
      slot_probe_[i] = -1;
      geometry::Geometry& g = scene_->world().geometries()[slots_[i]];
      const Vec3 park(0.5 * tile_.length, 0.5 * tile_.width,
                      world.options().domain.hi.z() + 1.0 + static_cast<double>(i));
      g.motion = geometry::Motion(park, t);
      scene_->world().InvalidateNeighborList();
    }
  }
}

void DemPlant::RunSample(double height_from_mm, double height_to_mm, double& mean_force) {
  const auto wall0 = std::chrono::steady_clock::now();
  dynamics::World& world = scene_->world();
  const double dt_c = setup_.sample_period_s;
  const double t0 = static_cast<double>(k_) * dt_c;
  const double t1 = static_cast<double>(k_ + 1) * dt_c;
  const double clearance = std::min(BottomZ(height_from_mm), BottomZ(height_to_mm));
  if (clearance < options_.min_floor_clearance_m) {
    Fail("dem plant: the roller bottom was commanded to ", clearance * 1e3,
         " mm above the floor of the bed at t = ", t1, " s (height ",
         std::min(height_from_mm, height_to_mm), " mm; the bed's surface is ", tile_.surface * 1e3,
         " mm above the floor; min_floor_clearance_m = ", options_.min_floor_clearance_m, ")");
  }
  const double x_start = RollerXAt(k_);
  {
    geometry::Geometry& g = world.geometries()[roller_];
    const Vec3 spin = g.motion.spin;
    g.motion =
        geometry::Motion(Vec3(x_start, 0.5 * tile_.width, BottomZ(height_from_mm) + radius_), t0);
    g.motion.AddSegment(t0,
                        Vec3(setup_.speed_mps, 0, 1e-3 * (height_to_mm - height_from_mm) / dt_c));
    g.motion.spin = spin;
  }
  StartProbes(x_start);
  DropBehind(x_start);
  while (front_x_ < x_start + setup_.speed_mps * dt_c + radius_ + options_.lookahead_m) LayTile();
  FlushHistory();

  force_sum_ = 0;
  force_steps_ = 0;
  const std::int64_t target = std::llround(t1 / world.dt());
  while (world.step() < target) {
    world.Step();
    AfterStep();
    ++steps_;
  }
  pending_sphere_keys_.clear();
  pending_sphere_values_.clear();
  pending_geometry_keys_.clear();
  pending_geometry_values_.clear();
  world.store().CheckFinite();
  max_clumps_ = std::max(max_clumps_, world.store().NumClumps());
  max_spheres_ = std::max(max_spheres_, world.store().NumSpheres());
  mean_force = force_steps_ > 0 ? scale_ * force_sum_ / static_cast<double>(force_steps_) : 0.0;
  last_height_mm_ = height_to_mm;
  ++k_;
  wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
}

void DemPlant::Start(const PlantSetup& setup) {
  Build(setup);
  LayTile();
  while (front_x_ < x0_ + radius_ + options_.lookahead_m) LayTile();
  FlushHistory();
  scene_->FinishSetup();
  if (scene_->world().dt() != tile_.dt) throw InternalError("dem plant: time step changed");
  max_clumps_ = scene_->world().store().NumClumps();
  max_spheres_ = scene_->world().store().NumSpheres();
  log::Info("dem plant: tile ", options_.bed, " (", tile_.clumps.size(), " clumps, ", tile_.length,
            " x ", tile_.width, " m, surface ", tile_.surface * 1e3, " mm), ", probes_.size(),
            " probes, dt = ", scene_->world().dt(), " s");
}

PlantSample DemPlant::Advance(double height_from_mm, double height_to_mm) {
  if (!scene_ || finished_) throw InternalError("dem plant: Advance before Start or after probing");
  double force = 0;
  RunSample(height_from_mm, height_to_mm, force);
  PlantSample out;
  out.force_N = force;
  out.true_force_N = force;
  out.travel_m = RollerXAt(k_) - x0_;
  // Depth below the bed's initial local surface; before the bed, how far the roller reaches
  // below the surface at the bed's start face (negative while it is above it).
  const double x = RollerXAt(k_);
  const double bottom = BottomZ(height_to_mm);
  double reach = bottom;
  if (x < 0)
    reach = std::abs(x) < radius_ ? bottom + radius_ - std::sqrt(radius_ * radius_ - x * x)
                                  : bottom + radius_;
  out.depth_mm = 1e3 * (LocalSurface(x) - reach);
  return out;
}

std::vector<double> DemPlant::Compactness_kPa(const std::vector<double>& positions_m) {
  if (!scene_) throw InternalError("dem plant: Compactness_kPa before Start");
  // The pass goes on at the last height until every probe has finished.
  const double t_probe =
      (options_.probe_clearance_m + options_.probe_depth_m) / options_.probe_speed_mps;
  double last_x = probes_.empty() ? 0.0 : probes_.back().x;
  const double needed =
      (x0_ + last_x + radius_ + options_.probe_gap_m - RollerXAt(k_)) / setup_.speed_mps + t_probe;
  const std::int64_t limit =
      k_ + 10 +
      static_cast<std::int64_t>(std::ceil(std::max(needed, 0.0) / setup_.sample_period_s));
  auto pending = [&] {
    return std::any_of(probes_.begin(), probes_.end(), [](const Probe& p) { return p.state != 2; });
  };
  while (pending()) {
    if (k_ > limit) throw InternalError("dem plant: probes did not finish after the pass");
    double force = 0;
    RunSample(last_height_mm_, last_height_mm_, force);
  }
  finished_ = true;
  std::vector<double> out;
  out.reserve(positions_m.size());
  for (double x : positions_m) {
    if (probes_.empty()) {
      out.push_back(kNaN);
      continue;
    }
    const auto nearest = std::min_element(
        probes_.begin(), probes_.end(),
        [&](const Probe& a, const Probe& b) { return std::abs(a.x - x) < std::abs(b.x - x); });
    out.push_back(nearest->sc_kPa);
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> DemPlant::Info() const {
  const double travelled = setup_.speed_mps * static_cast<double>(k_) * setup_.sample_period_s;
  return {{"bed", options_.bed},
          {"tile_length_m", StrCat(tile_.length)},
          {"tile_width_m", StrCat(tile_.width)},
          {"tile_clumps", StrCat(tile_.clumps.size())},
          {"surface_height_m", StrCat(tile_.surface)},
          {"force_scale", StrCat(scale_)},
          {"mirror", options_.mirror ? "true" : "false"},
          {"tiles_laid", StrCat(tiles_)},
          {"max_clumps", StrCat(max_clumps_)},
          {"max_spheres", StrCat(max_spheres_)},
          {"clumps_dropped", StrCat(dropped_)},
          {"probes", StrCat(probes_.size())},
          {"probe_speed_mps", StrCat(options_.probe_speed_mps)},
          {"probe_depth_m", StrCat(options_.probe_depth_m)},
          {"dt_s", StrCat(scene_ ? scene_->world().dt() : 0.0)},
          {"steps", StrCat(steps_)},
          {"wall_s", StrCat(wall_s_)},
          {"travelled_m", StrCat(travelled)},
          {"wall_s_per_m", StrCat(travelled > 0 ? wall_s_ / travelled : 0.0)}};
}

void DemPlant::WriteCheckpoint(const std::string& path,
                               const std::function<void(io::Group&)>& extra) const {
  if (!scene_) throw InternalError("dem plant: checkpoint before Start");
  const dynamics::World& world = scene_->world();
  io::WriteCheckpoint(
      path, world, {scene_->config().Dump(), setup_.seed, "control"}, [&](io::Group& root) {
        io::Group g = root.CreateGroup("plant");
        g.SetAttribute("plant", "dem");
        g.SetAttribute("k", k_);
        g.SetAttribute("tiles", tiles_);
        g.SetAttribute("dropped", dropped_);
        g.SetAttribute("max_clumps", static_cast<std::int64_t>(max_clumps_));
        g.SetAttribute("max_spheres", static_cast<std::int64_t>(max_spheres_));
        g.SetAttribute("front_x", front_x_);
        g.SetAttribute("rear_x", rear_x_);
        g.SetAttribute("next_probe", static_cast<std::int64_t>(next_probe_));
        g.SetAttribute("last_height_mm", last_height_mm_);
        g.SetAttribute("steps", steps_);
        g.SetAttribute("wall_s", wall_s_);
        g.SetAttribute("speed_mps", setup_.speed_mps);
        g.SetAttribute("sample_period_s", setup_.sample_period_s);
        std::vector<double> x, y, t_start, t_end, surface, sum, max, sc;
        std::vector<std::int64_t> slot, state, steps, window;
        for (const Probe& p : probes_) {
          x.push_back(p.x), y.push_back(p.y), t_start.push_back(p.t_start);
          t_end.push_back(p.t_end), surface.push_back(p.surface), sum.push_back(p.sum);
          max.push_back(p.max), sc.push_back(p.sc_kPa), slot.push_back(p.slot);
          state.push_back(p.state), steps.push_back(p.steps), window.push_back(p.window);
        }
        io::Group pg = g.CreateGroup("probes");
        pg.WriteVector("x", x);
        pg.WriteVector("y", y);
        pg.WriteVector("t_start", t_start);
        pg.WriteVector("t_end", t_end);
        pg.WriteVector("surface", surface);
        pg.WriteVector("sum", sum);
        pg.WriteVector("max", max);
        pg.WriteVector("sc_kPa", sc);
        pg.WriteVector("slot", slot);
        pg.WriteVector("state", state);
        pg.WriteVector("steps", steps);
        pg.WriteVector("window", window);
        if (extra) extra(root);
      });
}

void DemPlant::Resume(const PlantSetup& setup, const std::string& path) {
  Build(setup);
  dynamics::World& world = scene_->world();
  {
    io::H5File f = io::H5File::OpenRead(path);
    if (!f.Exists("extra/plant") ||
        f.OpenGroup("extra/plant").Attribute<std::string>("plant") != "dem") {
      Fail(path, ": not a checkpoint of the DEM plant");
    }
    if (f.ReadScalar<double>("run/dt") != tile_.dt) {
      Fail(path, ": time step ", f.ReadScalar<double>("run/dt"), " s differs from the bed's ",
           tile_.dt, " s (bed file changed?)");
    }
  }
  scene_->FinishSetup();
  io::ReadCheckpoint(
      path, world,
      [&](const io::Group& x) {
        const io::Group g = x.OpenGroup("plant");
        if (g.Attribute<double>("speed_mps") != setup.speed_mps ||
            g.Attribute<double>("sample_period_s") != setup.sample_period_s) {
          Fail(path, ": written for another speed or sample period");
        }
        k_ = g.Attribute<std::int64_t>("k");
        tiles_ = g.Attribute<std::int64_t>("tiles");
        dropped_ = g.Attribute<std::int64_t>("dropped");
        max_clumps_ = static_cast<std::size_t>(g.Attribute<std::int64_t>("max_clumps"));
        max_spheres_ = static_cast<std::size_t>(g.Attribute<std::int64_t>("max_spheres"));
        front_x_ = g.Attribute<double>("front_x");
        rear_x_ = g.Attribute<double>("rear_x");
        next_probe_ = static_cast<std::size_t>(g.Attribute<std::int64_t>("next_probe"));
        last_height_mm_ = g.Attribute<double>("last_height_mm");
        steps_ = g.Attribute<std::int64_t>("steps");
        wall_s_ = g.Attribute<double>("wall_s");
        const io::Group pg = g.OpenGroup("probes");
        const std::size_t n = probes_.size();
        const auto x_p = pg.ReadVector<double>("x", n);
        const auto y_p = pg.ReadVector<double>("y", n);
        const auto t_start = pg.ReadVector<double>("t_start", n);
        const auto t_end = pg.ReadVector<double>("t_end", n);
        const auto surface = pg.ReadVector<double>("surface", n);
        const auto sum = pg.ReadVector<double>("sum", n);
        const auto max = pg.ReadVector<double>("max", n);
        const auto sc = pg.ReadVector<double>("sc_kPa", n);
        const auto slot = pg.ReadVector<std::int64_t>("slot", n);
        const auto state = pg.ReadVector<std::int64_t>("state", n);
        const auto steps = pg.ReadVector<std::int64_t>("steps", n);
        const auto window = pg.ReadVector<std::int64_t>("window", n);
        for (std::size_t j = 0; j < n; ++j) {
          Probe& p = probes_[j];
          if (x_p[j] != p.x || y_p[j] != p.y) Fail(path, ": the probes were placed elsewhere");
          p.t_start = t_start[j], p.t_end = t_end[j], p.surface = surface[j], p.sum = sum[j];
          p.max = max[j], p.sc_kPa = sc[j], p.slot = static_cast<int>(slot[j]);
          p.state = static_cast<int>(state[j]), p.steps = steps[j], p.window = window[j];
          if (p.slot >= static_cast<int>(slot_probe_.size())) Fail(path, ": probe pool differs");
          if (p.slot >= 0) slot_probe_[p.slot] = static_cast<int>(j);
        }
      },
      {.restore_clock = true, .same_geometry = true});
  // The history the checkpoint placed is pending until the next build: keep it, so that a tile
  // laid before that build adds to it instead of replacing it.
  io::H5File f = io::H5File::OpenRead(path);
  ReadRawHistory(f.OpenGroup("history/spheres"), tile_.stride, pending_sphere_keys_,
                 pending_sphere_values_);
  ReadRawHistory(f.OpenGroup("history/geometry"), tile_.stride, pending_geometry_keys_,
                 pending_geometry_values_);
  history_dirty_ = false;
  log::Info("dem plant: resumed at sample ", k_, " (t = ", world.time(), " s) from ", path);
}

std::unique_ptr<Plant> MakeDemPlant(const Config& node) {
  return std::make_unique<DemPlant>(DemPlantOptions::FromConfig(node));
}

}  // namespace seedbed::experiments
