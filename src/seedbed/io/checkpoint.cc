#include "seedbed/io/checkpoint.h"

#include <bit>
#include <cstring>

#include "seedbed/core/error.h"
#include "seedbed/core/version.h"

namespace seedbed::io {

namespace {

constexpr const char* kFormat = "seedbed-checkpoint";
constexpr std::int64_t kFormatVersion = 1;

template <class V>
std::vector<double> Flat3(const std::vector<V>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

std::vector<Vec3> Vec3s(const Matrix<double>& m) {
  std::vector<Vec3> out(m.rows);
  for (std::size_t i = 0; i < m.rows; ++i) out[i] = Vec3(m(i, 0), m(i, 1), m(i, 2));
  return out;
}

void WriteHistory(Group& group, const contact::HistoryStore& store,
                  const collision::KeyView& list_keys) {
  const auto entries = store.ActiveEntries(list_keys);
  std::vector<std::int64_t> keys;
  keys.reserve(3 * entries.keys.size());
  for (const auto& k : entries.keys) {
    keys.push_back(k.pair_class());
    keys.push_back(std::bit_cast<std::int64_t>(k.a()));
    keys.push_back(std::bit_cast<std::int64_t>(k.b()));
  }
  group.SetAttribute("stride", static_cast<std::int64_t>(store.stride()));
  group.WriteMatrix("keys", keys, entries.keys.size(), 3);
  group.WriteMatrix("values", entries.values, entries.keys.size(),
                    static_cast<std::size_t>(store.stride()));
}

void ReadHistory(const Group& group, contact::HistoryStore& store) {
  const auto stride = group.Attribute<std::int64_t>("stride");
  if (stride != store.stride()) {
    Fail(group.FileName(), ": ", group.Path(), ": contact history has ", stride,
         " slots per contact, the configured models have ", store.stride(),
         " (checkpoint from another contact model?)");
  }
  const Matrix<std::int64_t> keys = group.ReadMatrix<std::int64_t>("keys", 3);
  contact::HistoryStore::Entries e;
  for (std::size_t i = 0; i < keys.rows; ++i) {
    e.keys.push_back({static_cast<std::uint32_t>(keys(i, 0)),
                      std::bit_cast<std::uint64_t>(keys(i, 1)),
                      std::bit_cast<std::uint64_t>(keys(i, 2))});
  }
  if (stride > 0) {
    e.values = group.ReadMatrix<double>("values", static_cast<std::size_t>(stride), keys.rows).data;
  }
  store.Restore(std::move(e));
}

}  // namespace

void WriteCheckpoint(const std::string& path, const dynamics::World& world,
                     const CheckpointInfo& info, const std::function<void(Group&)>& extra) {
  WriteH5Atomically(path, [&](H5File& f) {
    f.SetAttribute("format", kFormat);
    f.SetAttribute("format_version", kFormatVersion);
    f.SetAttribute("seedbed_version", kVersion);
    f.SetAttribute("kind", info.kind);
    Group run = f.CreateGroup("run");
    run.WriteString("config", info.config_yaml);
    run.WriteScalar<std::int64_t>("seed", static_cast<std::int64_t>(info.seed));
    run.WriteScalar<std::int64_t>("step", world.step());
    run.WriteScalar<double>("start_time", world.start_time());
    run.WriteScalar<double>("time", world.time());
    run.WriteScalar<double>("dt", world.dt());
    run.WriteScalar<std::int64_t>("next_id", static_cast<std::int64_t>(world.store().NextId()));

    const auto& s = world.store();
    const std::size_t n = s.NumClumps();
    Group c = f.CreateGroup("clumps");
    std::vector<std::int64_t> ids(s.id.begin(), s.id.end());
    c.WriteVector("id", ids);
    c.WriteMatrix("position", Flat3(s.position), n, 3);
    std::vector<double> q;
    for (const auto& o : s.orientation) q.insert(q.end(), {o.w(), o.x(), o.y(), o.z()});
    c.WriteMatrix("orientation", q, n, 4);
    c.WriteMatrix("velocity", Flat3(s.velocity), n, 3);
    c.WriteMatrix("angular_momentum", Flat3(s.angular_momentum), n, 3);
    c.WriteVector("mass", s.mass);
    c.WriteMatrix("inertia", Flat3(s.inertia), n, 3);
    c.WriteVector("type", s.type);
    c.WriteVector("material", s.material);
    c.WriteVector("scale", s.scale);
    c.WriteVector("first_sphere",
                  s.first_sphere.empty() ? std::vector<std::int32_t>{0} : s.first_sphere);
    Group sp = f.CreateGroup("spheres");
    sp.WriteMatrix("offset", Flat3(s.sphere_offset), s.NumSpheres(), 3);
    sp.WriteVector("radius", s.sphere_radius);

    Group geo = f.CreateGroup("geometry");
    const auto& geoms = world.geometries();
    for (std::size_t i = 0; i < geoms.size(); ++i) {
      const auto& m = geoms[i].motion;
      Group g = geo.CreateGroup(std::to_string(i));
      g.WriteString("name", geoms[i].name);
      g.WriteVector("start_position", Flat3(std::vector<Vec3>{m.start_position()}));
      g.WriteScalar<double>("start_time", m.start_time());
      std::vector<double> t;
      std::vector<Vec3> v;
      for (const auto& seg : m.segments()) t.push_back(seg.start_time), v.push_back(seg.velocity);
      g.WriteVector("segment_start", t);
      g.WriteMatrix("segment_velocity", Flat3(v), v.size(), 3);
      g.WriteVector("spin", Flat3(std::vector<Vec3>{m.spin}));
    }
    Group h = f.CreateGroup("history");
    Group hs = h.CreateGroup("spheres");
    WriteHistory(hs, const_cast<dynamics::World&>(world).sphere_history(),
                 world.neighbor_list().SphereKeys(world.store()));
    Group hg = h.CreateGroup("geometry");
    WriteHistory(hg, const_cast<dynamics::World&>(world).geometry_history(),
                 world.neighbor_list().geometry_keys());

    Group e = f.CreateGroup("energy");
    const auto& ledger = world.energy_ledger();
    e.WriteScalar<std::int64_t>("started", ledger.started ? 1 : 0);
    e.WriteScalar<double>("initial_mechanical", ledger.initial_mechanical);
    e.WriteScalar<double>("geometry_work", ledger.geometry_work);
    e.WriteScalar<double>("initial_stored", ledger.initial_stored);

    Group x = f.CreateGroup("extra");
    if (extra) extra(x);
  });
}

CheckpointInfo ReadCheckpointInfo(const std::string& path) {
  H5File f = H5File::OpenRead(path);
  if (!f.HasAttribute("format") || f.Attribute<std::string>("format") != kFormat) {
    Fail(path, ": not a seedbed checkpoint");
  }
  const auto version = f.Attribute<std::int64_t>("format_version");
  if (version != kFormatVersion) {
    Fail(path, ": checkpoint format ", version, ", this seedbed reads format ", kFormatVersion);
  }
  CheckpointInfo info;
  info.kind = f.Attribute<std::string>("kind");
  info.config_yaml = f.ReadString("run/config");
  info.seed = static_cast<std::uint64_t>(f.ReadScalar<std::int64_t>("run/seed"));
  info.dt = f.ReadScalar<double>("run/dt");
  return info;
}

void ReadCheckpoint(const std::string& path, dynamics::World& world,
                    const std::function<void(const Group&)>& extra, const LoadOptions& options) {
  ReadCheckpointInfo(path);
  H5File f = H5File::OpenRead(path);
  if ((!options.particles_only && world.store().NumClumps() != 0) || world.step() != 0) {
    throw InternalError("ReadCheckpoint needs a world without particles that has not stepped");
  }
  const double dt = f.ReadScalar<double>("run/dt");
  if (options.restore_clock && dt != world.dt()) {
    Fail(path, ": time step ", dt, " s differs from the configured ", world.dt(), " s");
  }
  // Geometry: same names in the same order; the motion comes from the checkpoint.
  auto& geoms = world.geometries();
  const std::size_t stored = options.particles_only ? 0 : f.OpenGroup("geometry").Children().size();
  if (!options.particles_only) {
    Group geo = f.OpenGroup("geometry");
    if (options.same_geometry ? stored != geoms.size() : stored > geoms.size()) {
      Fail(path, ": ", stored, " geometries, the config defines ", geoms.size(),
           " (checkpoint from another config?)");
    }
    for (std::size_t i = 0; i < stored; ++i) {
      Group g = geo.OpenGroup(std::to_string(i));
      const std::string name = g.ReadString("name");
      if (name != geoms[i].name) {
        Fail(path, ": geometry ", i, " is '", name, "', the config has '", geoms[i].name, "'");
      }
      const auto p = g.ReadVector<double>("start_position", 3);
      geometry::Motion m(Vec3(p[0], p[1], p[2]), g.ReadScalar<double>("start_time"));
      const auto t = g.ReadVector<double>("segment_start");
      const auto v = Vec3s(g.ReadMatrix<double>("segment_velocity", 3, t.size()));
      for (std::size_t k = 0; k < t.size(); ++k) m.AddSegment(t[k], v[k]);
      const auto spin = g.ReadVector<double>("spin", 3);
      m.spin = Vec3(spin[0], spin[1], spin[2]);
      if (options.restore_clock) geoms[i].motion = m;
    }
  }

  Group c = f.OpenGroup("clumps");
  const auto ids = c.ReadVector<std::int64_t>("id");
  const std::size_t n = ids.size();
  const auto pos = Vec3s(c.ReadMatrix<double>("position", 3, n));
  const auto q = c.ReadMatrix<double>("orientation", 4, n);
  const auto vel = Vec3s(c.ReadMatrix<double>("velocity", 3, n));
  const auto am = Vec3s(c.ReadMatrix<double>("angular_momentum", 3, n));
  const auto mass = c.ReadVector<double>("mass", n);
  const auto inertia = Vec3s(c.ReadMatrix<double>("inertia", 3, n));
  const auto type = c.ReadVector<std::int32_t>("type", n);
  const auto material = c.ReadVector<std::int32_t>("material", n);
  const auto scale = c.ReadVector<double>("scale", n);
  const auto first = c.ReadVector<std::int32_t>("first_sphere", n + 1);
  Group sp = f.OpenGroup("spheres");
  const std::size_t m_spheres = static_cast<std::size_t>(first.back());
  const auto offset = Vec3s(sp.ReadMatrix<double>("offset", 3, m_spheres));
  const auto radius = sp.ReadVector<double>("radius", m_spheres);
  auto& store = world.store();
  store.Reserve(n, m_spheres);
  for (std::size_t i = 0; i < n; ++i) {
    particles::ClumpSpec spec;
    for (int s = first[i]; s < first[i + 1]; ++s) {
      spec.sphere_centres.push_back(offset[s]);
      spec.sphere_radii.push_back(radius[s]);
    }
    spec.mass = mass[i];
    spec.inertia = inertia[i];
    spec.type = type[i];
    spec.material = material[i];
    spec.scale = scale[i];
    spec.position = pos[i];
    spec.orientation = Quat(q(i, 0), q(i, 1), q(i, 2), q(i, 3));
    spec.velocity = vel[i];
    const int index = world.AddClump(spec);
    // Exact state: the stored angular momentum and id, not values recomputed from the spec.
    store.orientation[index] = spec.orientation;
    store.angular_momentum[index] = am[i];
    store.angular_velocity[index] = store.AngularVelocityOf(index);
    store.id[index] = static_cast<std::uint64_t>(ids[i]);
  }
  store.SetNextId(static_cast<std::uint64_t>(f.ReadScalar<std::int64_t>("run/next_id")));
  store.UpdateSphereWorld();

  if (!options.particles_only) {
    ReadHistory(f.OpenGroup("history/spheres"), world.sphere_history());
    ReadHistory(f.OpenGroup("history/geometry"), world.geometry_history());
  }
  if (options.restore_clock) {
    dynamics::World::EnergyLedger ledger;
    ledger.started = f.ReadScalar<std::int64_t>("energy/started") != 0;
    ledger.initial_mechanical = f.ReadScalar<double>("energy/initial_mechanical");
    ledger.geometry_work = f.ReadScalar<double>("energy/geometry_work");
    ledger.initial_stored = f.ReadScalar<double>("energy/initial_stored");
    world.RestoreEnergyLedger(ledger);
    world.RestoreClock(f.ReadScalar<double>("run/start_time"),
                       f.ReadScalar<std::int64_t>("run/step"));
  }
  world.UpdateGeometry(world.time());
  if (extra) extra(f.OpenGroup("extra"));
}

}  // namespace seedbed::io
