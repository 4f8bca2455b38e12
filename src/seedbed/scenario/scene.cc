#include "seedbed/scenario/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "seedbed/core/log.h"
#include "seedbed/core/rng.h"
#include "seedbed/io/checkpoint.h"
#include "seedbed/io/csv.h"
#include "seedbed/particles/clump_template.h"

namespace seedbed::scenario {

namespace {

Vec3 ReadVec3(const Config& node, std::string_view key, const Vec3& fallback) {
  std::vector<double> v =
      node.Get<std::vector<double>>(key, {fallback.x(), fallback.y(), fallback.z()});
  if (v.size() != 3)
    Fail(node.Origin(), ": ", node.KeyPath(key), ": needs three numbers [x, y, z]");
  return Vec3(v[0], v[1], v[2]);
}

Vec3 RequireVec3(const Config& node, std::string_view key) {
  if (!node.Has(key)) Fail(node.Origin(), ": ", node.KeyPath(key), ": missing (required)");
  return ReadVec3(node, key, Vec3::Zero());
}

Vec3 ReadUnit(const Config& node, std::string_view key, const Vec3& fallback) {
  Vec3 v = ReadVec3(node, key, fallback);
  if (!(v.norm() > 0)) Fail(node.Origin(), ": ", node.KeyPath(key), ": must not be zero");
  return v.normalized();
}

int AxisIndex(const Config& node, std::string_view key, const std::string& value) {
  if (value == "x") return 0;
  if (value == "y") return 1;
  if (value == "z") return 2;
  if (value == "none") return -1;
  Fail(node.Origin(), ": ", node.KeyPath(key), " = '", value, "': must be x, y, z or none");
}

geometry::Motion ReadMotion(const Config& g, const Vec3& position, const Vec3& axis) {
  geometry::Motion motion(position);
  Config m = g.ChildOrEmpty("motion");
  if (m.Has("segments")) {
    Config segs = m.List("segments");
    for (std::size_t i = 0; i < segs.Size(); ++i) {
      Config s = segs.Element(i);
      motion.AddSegment(s.NonNegative("start_s", 0.0), ReadVec3(s, "velocity_mps", Vec3::Zero()));
    }
  } else {
    motion.AddSegment(0.0, ReadVec3(m, "velocity_mps", Vec3::Zero()));
  }
  const double rpm = m.Get<double>("spin_rpm", 0.0);
  motion.spin = rpm * 2 * kPi / 60 * axis;
  return motion;
}

}  // namespace

double RayleighTime(const contact::Material& m, double radius) {
  return kPi * radius * std::sqrt(m.density / m.ShearModulus()) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

Quat OrientationFromAxis(const Vec3& axis) {
  return Quat::FromTwoVectors(Vec3::UnitZ(), axis.normalized());
}

std::string TimeStepReport::Describe() const {
  return StrCat("dt = ", dt, " s = ", RayleighFraction(), " of the Rayleigh time ", rayleigh_time,
                " s (", rayleigh_material, ", r = ", rayleigh_radius * 1e3, " mm); ",
                StepsPerContact(), " steps per contact of ", contact_duration, " s (", contact_pair,
                " at ", reference_speed, " m/s)");
}

Scene::~Scene() = default;

std::unique_ptr<Scene> Scene::FromConfig(const Config& root, Particles particles) {
  std::unique_ptr<Scene> scene(new Scene());
  Scene& s = *scene;
  s.config_ = root;
  s.seed_ = static_cast<std::uint64_t>(root.Get<long>("seed", 1));
  s.table_ =
      std::make_unique<contact::InteractionTable>(contact::InteractionTable::FromConfig(root));

  dynamics::WorldOptions wo;
  Config domain = root.Child("domain");
  wo.domain.lo = RequireVec3(domain, "min");
  wo.domain.hi = RequireVec3(domain, "max");
  const std::string periodic = domain.Get<std::string>("periodic", "none");
  const int axis = AxisIndex(domain, "periodic", periodic);
  if (axis >= 0) wo.periodic = {axis, wo.domain.lo[axis], wo.domain.hi[axis]};
  wo.on_exit = domain.OneOf("on_exit", "remove", {"remove", "error"}) == "remove"
                   ? dynamics::WorldOptions::OnExit::kRemove
                   : dynamics::WorldOptions::OnExit::kError;
  wo.gravity = ReadVec3(root, "gravity", Vec3(0, 0, -9.81));
  Config collision = root.ChildOrEmpty("collision");
  wo.skin = collision.Positive("skin", 0.0015);
  wo.proxy_slack = collision.NonNegative("proxy_slack", wo.skin);
  wo.partial_rebuild = collision.Get<bool>("partial_rebuild", true);
  wo.broadphase = collision.OneOf("broadphase", "dynamic_tree",
                                  {"sweep_and_prune", "dynamic_tree"}) == "dynamic_tree"
                      ? collision::BroadphaseAlgorithm::kDynamicTree
                      : collision::BroadphaseAlgorithm::kSweepAndPrune;
  Config ts = root.ChildOrEmpty("time_step");
  if (ts.Has("dt") && (ts.Has("rayleigh_fraction") || ts.Has("steps_per_contact"))) {
    Fail(ts.Origin(),
         ": time_step: give either dt or rayleigh_fraction / steps_per_contact, not both");
  }
  if (ts.Has("dt")) {
    s.requested_dt_ = ts.RequirePositive("dt");
  } else {
    s.rayleigh_fraction_ =
        ts.InRange("rayleigh_fraction", kDefaultRayleighFraction, 1e-6, kMaxRayleighFraction);
    s.steps_per_contact_ =
        ts.InRange("steps_per_contact", kDefaultStepsPerContact, kMinStepsPerContact, 1e6);
  }
  s.reference_speed_ = ts.Positive("reference_speed_mps", 1.0);
  wo.dt = s.requested_dt_ > 0 ? s.requested_dt_ : 1e-5;  // provisional until FinishSetup

  dynamics::ContactSetup setup;
  const int nm = s.table_->MaterialCount();
  setup.classes.num_materials = nm;
  setup.classes.cls.assign(nm * nm, -1);
  for (int a = 0; a < nm; ++a) setup.materials.push_back(s.table_->GetMaterial(a));
  std::map<int, int> class_of_pair;
  for (int a = 0; a < nm; ++a) {
    for (int b = 0; b < nm; ++b) {
      const contact::ContactModel* m = s.table_->Model(a, b);
      if (!m) continue;
      const int pair = contact::InteractionTable::PairIndex(a, b);
      auto [it, inserted] = class_of_pair.emplace(pair, static_cast<int>(setup.models.size()));
      if (inserted) {
        setup.models.push_back(m);
        setup.class_names.push_back(setup.materials[std::min(a, b)].name + "-" +
                                    setup.materials[std::max(a, b)].name);
      }
      setup.classes.cls[a * nm + b] = it->second;
    }
  }
  s.world_ = std::make_unique<dynamics::World>(wo, std::move(setup));

  // Templates: the built-in fragment-soil clods unless a file is given.
  Config templates = root.ChildOrEmpty("templates");
  const std::string file = templates.Get<std::string>("file", "builtin");
  s.raw_templates_ =
      file == "builtin" ? particles::DefaultTemplates() : particles::LoadTemplates(file);

  if (root.Has("geometry")) s.ReadGeometry(root.List("geometry"));
  Config parts = root.ChildOrEmpty("particles");
  s.particle_material_ = s.table_->MaterialIndex(parts.Get<std::string>("material", "soil"));
  if (particles == Particles::kFromConfig) {
    s.ReadParticles(parts);
    s.FinishSetup();
  } else {
    parts.MarkUsed();
  }
  return scene;
}

const std::vector<particles::PreparedTemplate>& Scene::templates() const {
  if (templates_.empty()) templates_ = particles::PrepareTemplates(raw_templates_);
  return templates_;
}

int Scene::TemplateIndex(const std::string& name) const {
  for (std::size_t i = 0; i < raw_templates_.size(); ++i) {
    if (raw_templates_[i].name == name) return static_cast<int>(i);
  }
  std::string known;
  for (const auto& t : raw_templates_) known += (known.empty() ? "" : ", ") + t.name;
  Fail("unknown clump template '", name, "' (known: ", known, ")");
}

particles::ClumpSpec Scene::MakeClump(int t, double s, int material, const Vec3& position,
                                      const Quat& orientation) const {
  const particles::PreparedTemplate& tpl = templates().at(t);
  const double rho = table_->GetMaterial(material).density;
  particles::ClumpSpec c;
  for (const auto& sp : tpl.spheres) {
    c.sphere_centres.push_back(sp.center * s);
    c.sphere_radii.push_back(sp.radius * s);
  }
  c.mass = rho * tpl.volume * s * s * s;
  c.inertia = rho * tpl.principal_moments * std::pow(s, 5);
  c.type = t;
  c.material = material;
  c.scale = s;
  c.position = position;
  c.orientation = orientation;
  return c;
}

void Scene::ReadGeometry(const Config& list) {
  for (std::size_t i = 0; i < list.Size(); ++i) {
    Config g = list.Element(i);
    geometry::Geometry geo;
    geo.name = g.Require<std::string>("name");
    const std::string type = g.OneOf("type", "plane", {"plane", "box", "cylinder", "probe"});
    const int material = table_->MaterialIndex(g.Get<std::string>("material", "steel"));
    geo.material = material;
    if (type == "box") {
      // The inside of an axis-aligned box: one wall per face, each a half-space facing inwards.
      // Faces along the periodic axis and the lid are left out unless listed.
      const Vec3 lo = RequireVec3(g, "min"), hi = RequireVec3(g, "max");
      const int per = world_->options().periodic.axis;
      std::vector<std::string> faces = {"x-", "x+", "y-", "y+", "z-"};
      faces.erase(
          std::remove_if(faces.begin(), faces.end(),
                         [&](const std::string& f) { return per >= 0 && f[0] == "xyz"[per]; }),
          faces.end());
      faces = g.Get<std::vector<std::string>>("faces", faces);
      for (const auto& f : faces) {
        if (f.size() != 2 || f[0] < 'x' || f[0] > 'z' || (f[1] != '-' && f[1] != '+')) {
          Fail(g.Origin(), ": ", g.KeyPath("faces"), ": '", f,
               "' is not one of x-, x+, y-, y+, z-, z+");
        }
        const int ax = f[0] - 'x';
        if (ax == per)
          Fail(g.Origin(), ": ", g.KeyPath("faces"), ": no wall along the periodic axis");
        geometry::Geometry wall;
        wall.name = geo.name + "/" + f;
        wall.material = material;
        wall.shape = geometry::Shape::Plane();
        Vec3 normal = Vec3::Zero();
        normal[ax] = f[1] == '-' ? 1 : -1;
        Vec3 point = 0.5 * (lo + hi);
        point[ax] = f[1] == '-' ? lo[ax] : hi[ax];
        wall.orientation = OrientationFromAxis(normal);
        wall.motion = geometry::Motion(point);
        world_->AddGeometry(std::move(wall));
      }
      continue;
    }
    Vec3 axis = Vec3::UnitZ();
    Vec3 position = Vec3::Zero();
    if (type == "plane") {
      geo.shape = geometry::Shape::Plane();
      axis = ReadUnit(g, "normal", Vec3::UnitZ());
      position = RequireVec3(g, "point");
    } else if (type == "cylinder") {
      axis = ReadUnit(g, "axis", Vec3::UnitY());
      position = RequireVec3(g, "position");
      const double radius = g.RequirePositive("radius_m");
      const double length = g.Get<double>("length_m", 0.0);
      if (length < 0) Fail(g.Origin(), ": ", g.KeyPath("length_m"), ": must be >= 0 (0: infinite)");
      geo.shape = length > 0 ? geometry::Shape::Cylinder(radius, length)
                             : geometry::Shape::InfiniteCylinder(radius);
    } else {  // probe: apex at `position`, shaft along `axis`
      axis = ReadUnit(g, "axis", Vec3::UnitZ());
      position = RequireVec3(g, "position");
      geo.shape = geometry::Shape::ConeProbe(
          g.Positive("radius_m", 0.006), g.InRange("tip_angle_deg", 30.0, 1.0, 179.0) * kPi / 180,
          g.Positive("length_m", 0.3));
    }
    geo.orientation = OrientationFromAxis(axis);
    geo.motion = ReadMotion(g, position, axis);
    world_->AddGeometry(std::move(geo));
  }
}

void Scene::ReadParticles(const Config& node) {
  if (node.Has("import")) ImportParticles(node.Child("import"));
  if (node.Has("generate")) GenerateParticles(node.Child("generate"));
}

void Scene::ImportParticles(const Config& node) {
  // A CSV of spheres (x_m, y_m, z_m, radius_m), each a single-sphere clump; or of clumps
  // (x_m, y_m, z_m, qw, qx, qy, qz, template, scale) built from the templates.
  const std::string file = node.Require<std::string>("file");
  const std::string format = node.OneOf("format", "spheres", {"spheres", "clumps", "checkpoint"});
  if (format == "checkpoint") {
    // The clumps of a seedbed checkpoint or bed file, with their exact state.
    if (node.Has("material") || node.Has("offset")) {
      Fail(node.Origin(), ": ", node.KeyPath("format"),
           ": a checkpoint keeps its own materials and positions (no material or offset)");
    }
    io::ReadCheckpoint(file, *world_, {},
                       {.restore_clock = false, .same_geometry = false, .particles_only = true});
    return;
  }
  const int material = node.Has("material")
                           ? table_->MaterialIndex(node.Require<std::string>("material"))
                           : particle_material_;
  const Vec3 offset = ReadVec3(node, "offset", Vec3::Zero());
  const contact::Material& mat = table_->GetMaterial(material);
  if (format == "spheres") {
    io::CsvTable csv = io::ReadCsv(file, {.required = {"x_m", "y_m", "z_m", "radius_m"}});
    const auto& x = csv.Numbers("x_m");
    const auto& y = csv.Numbers("y_m");
    const auto& z = csv.Numbers("z_m");
    const auto& r = csv.Numbers("radius_m");
    world_->store().Reserve(x.size(), x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!(r[i] > 0)) Fail(file, ":", csv.LineOf(i), ": radius_m = ", r[i], ": must be > 0");
      particles::ClumpSpec c;
      c.sphere_centres = {Vec3::Zero()};
      c.sphere_radii = {r[i]};
      c.mass = mat.density * 4.0 / 3.0 * kPi * r[i] * r[i] * r[i];
      c.inertia = Vec3::Constant(0.4 * c.mass * r[i] * r[i]);
      c.material = material;
      c.type = -1;
      c.position = Vec3(x[i], y[i], z[i]) + offset;
      world_->AddClump(c);
    }
  } else {
    io::CsvTable csv = io::ReadCsv(
        file, {.string_columns = {"template"},
               .required = {"x_m", "y_m", "z_m", "qw", "qx", "qy", "qz", "template", "scale"}});
    const auto& x = csv.Numbers("x_m");
    const auto& y = csv.Numbers("y_m");
    const auto& z = csv.Numbers("z_m");
    const auto& qw = csv.Numbers("qw");
    const auto& qx = csv.Numbers("qx");
    const auto& qy = csv.Numbers("qy");
    const auto& qz = csv.Numbers("qz");
    const auto& scale = csv.Numbers("scale");
    const auto& names = csv.Strings("template");
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Quat q(qw[i], qx[i], qy[i], qz[i]);
      if (!(q.norm() > 0)) Fail(file, ":", csv.LineOf(i), ": the orientation quaternion is zero");
      if (!(scale[i] > 0)) Fail(file, ":", csv.LineOf(i), ": scale = ", scale[i], ": must be > 0");
      world_->AddClump(MakeClump(TemplateIndex(names[i]), scale[i], material,
                                 Vec3(x[i], y[i], z[i]) + offset, q.normalized()));
    }
  }
}

void Scene::GenerateParticles(const Config& node) {
  // Clumps on a jittered lattice in a region, random template, orientation and scale: a loose
  // packing to let fall (pluviation) or to start a benchmark from.
  const Vec3 lo = RequireVec3(node, "min"), hi = RequireVec3(node, "max");
  const long count = node.Get<long>("count", 0);
  if (count < 0) Fail(node.Origin(), ": ", node.KeyPath("count"), ": must be >= 0");
  const particles::SizeDistribution size =
      particles::SizeDistribution::FromConfig(node.ChildOrEmpty("scale"));
  std::vector<std::string> names;
  for (const auto& t : templates()) names.push_back(t.name);
  names = node.Get<std::vector<std::string>>("templates", names);
  std::vector<int> which;
  for (const auto& n : names) which.push_back(TemplateIndex(n));
  if (which.empty()) Fail(node.Origin(), ": ", node.KeyPath("templates"), ": empty list");
  double reach = 0;
  for (int t : which) reach = std::max(reach, templates()[t].bounding_radius);
  const double spacing = node.Positive("spacing_m", 2 * reach * size.Max() * 1.02);
  Vec3 cells = ((hi - lo) / spacing).array().floor();
  const long capacity = static_cast<long>(cells.prod());
  const long n = count > 0 ? count : capacity;
  if (n > capacity) {
    Fail(node.Origin(), ": ", node.KeyPath("count"), " = ", count, ": the region holds only ",
         capacity, " clumps at spacing ", spacing, " m");
  }
  Rng rng = Rng::Stream(seed_, 1);
  const double jitter = node.NonNegative("jitter", 0.1) * spacing;
  const Vec3 vel = ReadVec3(node, "velocity_mps", Vec3::Zero());
  const int nx = static_cast<int>(cells.x()), ny = static_cast<int>(cells.y());
  for (long k = 0; k < n; ++k) {
    const long ix = k % nx, iy = (k / nx) % ny, iz = k / (static_cast<long>(nx) * ny);
    Vec3 p = lo + spacing * Vec3(ix + 0.5, iy + 0.5, iz + 0.5);
    p += Vec3(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)) * jitter;
    const int t = which[rng.Index(which.size())];
    const double s = size.Sample(rng);
    const Quat q = Quat(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    particles::ClumpSpec c = MakeClump(t, s, particle_material_, p, q);
    c.velocity = vel;
    world_->AddClump(c);
  }
}

TimeStepReport Scene::TimeStepLimits(double reference_speed) const {
  const auto& store = world_->store();
  const auto& setup = world_->contact_setup();
  const int nm = static_cast<int>(setup.materials.size());
  // Smallest sphere (and its clump's mass) of every material in use.
  std::vector<double> r_min(nm, std::numeric_limits<double>::infinity());
  std::vector<double> m_min(nm, std::numeric_limits<double>::infinity());
  for (std::size_t s = 0; s < store.NumSpheres(); ++s) {
    const int c = store.sphere_clump[s];
    const int m = store.material[c];
    r_min[m] = std::min(r_min[m], store.sphere_radius[s]);
    m_min[m] = std::min(m_min[m], store.mass[c]);
  }
  TimeStepReport rep;
  rep.dt = world_->dt();
  rep.reference_speed = reference_speed;
  rep.rayleigh_time = std::numeric_limits<double>::infinity();
  rep.contact_duration = std::numeric_limits<double>::infinity();
  std::vector<char> geometry_material(nm, 0);
  for (const auto& g : world_->geometries()) geometry_material[g.material] = 1;
  for (int a = 0; a < nm; ++a) {
    if (!std::isfinite(r_min[a])) continue;
    const double tr = RayleighTime(setup.materials[a], r_min[a]);
    if (tr < rep.rayleigh_time) {
      rep.rayleigh_time = tr;
      rep.rayleigh_material = setup.materials[a].name;
      rep.rayleigh_radius = r_min[a];
    }
    for (int b = 0; b < nm; ++b) {
      const bool particle_b = std::isfinite(r_min[b]);
      if (!particle_b && !geometry_material[b]) continue;
      const int cls = setup.classes.Of(a, b);
      if (cls < 0) {
        Fail("no contact law for materials '", setup.materials[a].name, "' and '",
             setup.materials[b].name, "', which meet in this scene (add a contact.pairs entry)");
      }
      const auto* model = setup.models[cls];
      auto check = [&](double r_eff, double m_eff) {
        const double tc = model->ContactDuration(r_eff, m_eff, reference_speed);
        if (tc < rep.contact_duration) {
          rep.contact_duration = tc;
          rep.contact_pair = setup.class_names[cls];
        }
      };
      if (particle_b)
        check(r_min[a] * r_min[b] / (r_min[a] + r_min[b]),
              m_min[a] * m_min[b] / (m_min[a] + m_min[b]));
      if (geometry_material[b]) check(r_min[a], m_min[a]);
    }
  }
  return rep;
}

double Scene::RuleTimeStep(const TimeStepReport& limits) const {
  if (requested_dt_ > 0) return requested_dt_;
  return std::min(rayleigh_fraction_ * limits.rayleigh_time,
                  limits.contact_duration / steps_per_contact_);
}

void Scene::FinishSetup(bool keep_time_step) {
  TimeStepReport rep = TimeStepLimits(reference_speed_);
  if (!std::isfinite(rep.rayleigh_time)) {
    // No particles yet: nothing to check.
    time_step_ = rep;
    return;
  }
  const double limit = std::min(kMaxRayleighFraction * rep.rayleigh_time,
                                rep.contact_duration / kMinStepsPerContact);
  if (keep_time_step) {
    rep.dt = world_->dt();
  } else {
    rep.dt = RuleTimeStep(rep);
    if (requested_dt_ > 0 && rep.dt > limit) {
      Fail(config_.Origin(), ": time_step.dt = ", rep.dt, " s is above the stable limit ", limit,
           " s (the smaller of the Rayleigh time ", rep.rayleigh_time,
           " s of the smallest sphere, r = ", rep.rayleigh_radius * 1e3, " mm of '",
           rep.rayleigh_material, "', and 1/", kMinStepsPerContact, " of the contact time ",
           rep.contact_duration, " s of ", rep.contact_pair, ")");
    }
  }
  if (rep.dt != world_->dt()) world_->SetTimeStep(rep.dt);  // equal after a restart
  time_step_ = rep;
  log::Info("time step: ", rep.Describe());
}

TimeStepReport Scene::ChangeReferenceSpeed(double reference_speed, double fastest_speed) {
  if (requested_dt_ > 0) return time_step_;  // a fixed time_step.dt holds in every phase
  TimeStepReport rep = TimeStepLimits(reference_speed);
  if (!std::isfinite(rep.rayleigh_time)) return time_step_;
  rep.dt = RuleTimeStep(rep);
  if (fastest_speed > reference_speed) {
    const TimeStepReport fast = TimeStepLimits(fastest_speed);
    rep.dt = std::min(rep.dt, fast.contact_duration / kMinStepsPerContact);
  }
  rep.dt = std::min(rep.dt, kMaxRayleighFraction * rep.rayleigh_time);
  if (rep.dt != world_->dt()) world_->ChangeTimeStep(rep.dt);
  time_step_ = rep;
  return rep;
}

}  // namespace seedbed::scenario
